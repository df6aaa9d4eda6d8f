/* figure.h - the paper's figures from hookswim's own computations.
 *
 * Each figure computes its data (steady sweeps in-process; runs through the study
 * machinery), writes OUT/NAME.png and OUT/NAME.svg (plots through plot.h, pictures through
 * the renderer), OUT/NAME.csv with the numbers drawn, and the resolved scenes that produced
 * them (OUT/NAME_*.ini), and returns a line comparing its numbers with the paper's.  quick:
 * coarse meshes and sweeps, for tests and a first look.  The module never prints: progress
 * goes to the callback.
 */
#ifndef HOOKSWIM_FIGURE_H
#define HOOKSWIM_FIGURE_H

#include "hookswim/error.h"

typedef struct hs_figure_opts {
    const char *out_dir; /* an existing directory */
    int quick;
    /* progress: what is being done and the fraction of the figure done (0..1); may be NULL */
    void (*progress)(void *user, const char *figure, const char *what, double fraction);
    void *user;
    /* runs the study in dir (study.h) to its end, resuming what an earlier call left:
     * the n_points points[] of it, or all when n_points is 0.  Figures made of runs need it
     * (the command line's `hookswim study`); returns 0 when those points are done */
    int (*run_study)(void *user, const char *dir, const int *points, int n_points);
    /* draw from the points a figure's studies have finished and run none (a look at a
     * study still running elsewhere); the figure's study must exist; figures drawn from
     * every point's trajectory (fig3, fig7, fig10) then fail on a point not yet done */
    int partial;
    /* draw again from the numbers an earlier drawing left in out_dir (NAME.csv and the
     * caches beside it) without the runs or their study: a new look for a figure whose
     * runs are gone; the figures that keep all they draw there (fig8, fig9) */
    int redraw;
} hs_figure_opts;

typedef struct hs_figure_result {
    char png[1024], csv[1024];
    double seconds;      /* wall time it took */
    char summary[1024];  /* its numbers against the paper's, one line */
} hs_figure_result;

typedef struct hs_figure_info {
    const char *name;    /* "fig5" */
    const char *what;    /* one line: what it shows */
} hs_figure_info;

/* The figures there are (n of them, in order). */
const hs_figure_info *hs_figure_list(int *n);

/* Makes figure `name`.  HS_EINPUT for an unknown name; the core's, plot's and I/O errors. */
hs_status hs_figure_make(const char *name, const hs_figure_opts *o, hs_figure_result *r, hs_error *err);

#endif

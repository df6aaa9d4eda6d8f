/* figure_impl.h - what the figures of fig_*.c share (private to src/figure). */
#ifndef HOOKSWIM_FIGURE_IMPL_H
#define HOOKSWIM_FIGURE_IMPL_H

#include "hookswim/figure.h"
#include "hookswim/plot.h"
#include "hookswim/scene.h"

#include <stddef.h>

typedef struct fig_ctx {
    const hs_figure_opts *o;
    const char *name;
    hs_figure_result *r;
} fig_ctx;

/* Progress to the caller's callback (fraction 0..1 of the figure). */
void fig_progress(fig_ctx *c, double fraction, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* OUT/NAME<suffix>, e.g. suffix ".svg" or "_A.ini". */
void fig_path(const fig_ctx *c, const char *suffix, char *buf, size_t n);

/* OUT/NAME<suffix> := text (written whole or not at all). */
hs_status fig_write_text(const fig_ctx *c, const char *suffix, const char *text, hs_error *err);

/* OUT/NAME<suffix> := the resolved scene, after a comment line. */
hs_status fig_write_scene(const fig_ctx *c, const char *suffix, const hs_scene *sc, const char *comment,
                          hs_error *err);

struct hs_study;
struct hs_sweep_point;

/* Converged steady psi* of sweeps, in increasing k (a sweep down from 1 and one up fill
 * one curve): fig_psi_keep is the sweeps' observer, fig_psi_at looks a value up (NAN if
 * absent). */
typedef struct fig_psi_curve {
    double k[64], psi[64];
    int n;
} fig_psi_curve;
int fig_psi_keep(const struct hs_sweep_point *p, void *user);
double fig_psi_at(const fig_psi_curve *c, double k);

/* Writes OUT/STEM.study/study.ini (OUT/STEM.quick.study with quick; the points already
 * done there are kept) and runs the study through the caller's run_study: the n_points
 * points[] of it the figure draws, or all when n_points is 0. */
hs_status fig_run_study(fig_ctx *c, const char *stem, const char *ini_text, const int *points, int n_points,
                        struct hs_study *s, hs_error *err);
/* Reads the columns names of point i's trajectory.csv (csv.h's flags); HS_EINPUT naming
 * the point unless it is done (a figure drawn --partial). */
struct hs_csv;
hs_status fig_point_trajectory(const fig_ctx *c, const struct hs_study *s, int i, const char *const *names, int n,
                               int flags, struct hs_csv *t, hs_error *err);

/* OUT/NAME<suffix> := the resolved scene of point i of study s, after a comment line. */
hs_status fig_write_point_scene(const fig_ctx *c, const struct hs_study *s, int i, const char *suffix,
                                const char *comment, hs_error *err);

/* The studies figures share: fig3's runs (also fig4's), the near-wall sweeps of fig8 and
 * fig9 (fig10 draws two of fig8's points; fig7's one run has their settings: 550 nodes,
 * from the free steady hook at h = 1 abar, the steps below). */
void fig3_study_ini(int quick, char *buf, size_t n);
void fig_wall_study_ini(const char *name, int quick, char shape, const double *ks, int nk, char *buf, size_t n);
/* The mesh and step lines (`set = ...`) every near-wall elastic study shares, into buf. */
void fig_wall_sets(int quick, char shape, char *buf, size_t n);
static inline int fig_wall_nodes(int quick) { return quick ? 200 : 550; }
/* The elastic hook's steps near the wall (scenes/README.md, "The time step near the wall"):
 * third order (bdf3, 10 ramp levels; --quick: BDF2 at 0.01), 0.0025 tau-bar for shape A
 * and 0.00125 for shape B, whose flagellum turns 2.4 times as fast.  BDF2 at 0.005, the
 * setting before, brought both to the wall too soon (k^H = 1 from 1 abar: A touched at
 * 6.3 tau-bar where finer steps pass it, B at 0.94 where the converged run touches at
 * 2.43). */
static inline const char *fig_wall_scheme(int quick) { return quick ? "" : "set = time.scheme=bdf3\nset = time.ramp=10\n"; }
static inline double fig_wall_dt(int quick, char shape) { return quick ? 0.01 : shape == 'B' ? 0.00125 : 0.0025; }
extern const double fig8_k_full[10], fig8_k_quick[1];
/* The outcome map's continued row of shape A or B (each k^H from its neighbour's final
 * state, outward from k^H = 1 for A, 2 for B): its study's stem (outcome-map_S_continued)
 * and study.ini; the figures fig8-continued and fig9-continued draw the same study. */
void fig_map_continued_study(int quick, char shape, char *stem, size_t ns, char *ini, size_t n);

hs_status hs_fig1(fig_ctx *c, hs_error *err);
hs_status hs_fig2(fig_ctx *c, hs_error *err);
hs_status hs_fig3(fig_ctx *c, hs_error *err);
hs_status hs_fig4(fig_ctx *c, hs_error *err);
hs_status hs_fig5(fig_ctx *c, hs_error *err);
hs_status hs_fig6(fig_ctx *c, hs_error *err);
hs_status hs_fig7(fig_ctx *c, hs_error *err);
hs_status hs_fig8(fig_ctx *c, hs_error *err);
hs_status hs_fig9(fig_ctx *c, hs_error *err);
hs_status hs_fig8_continued(fig_ctx *c, hs_error *err);
hs_status hs_fig9_continued(fig_ctx *c, hs_error *err);
hs_status hs_fig10(fig_ctx *c, hs_error *err);
hs_status hs_fig10_continued(fig_ctx *c, hs_error *err);
hs_status hs_fig_outcome_map(fig_ctx *c, hs_error *err);

#endif

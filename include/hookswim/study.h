/* study.h - a study: a directory of independent runs that differ in one scene key.
 *
 *   DIR/study.ini        what to run (below)
 *   DIR/points/NNN.ini   point NNN's resolved scene (written before it runs)
 *   DIR/points/NNN/      its `hookswim run` directory: trajectory.csv, summary.json,
 *                        checkpoint, scene.ini
 *   DIR/index.csv        one line per point: its value, state, outcome, times, and
 *                        the point it continued from
 *
 * study.ini:
 *   [study]
 *   scene = base.ini          ; the base scene, relative to DIR (default: built-in)
 *   vary = hook.stiffness     ; the key that differs between points
 *   values = 0.6, 0.7, 1      ; its values, one point each (at most HS_STUDY_MAX_POINTS)
 *   set = time.duration=40    ; overrides of every point (repeatable)
 *   continue = nearest        ; none (default): every point from the scene's start;
 *                             ; previous: point i from point i-1's final state;
 *                             ; nearest: from the earlier point whose value is nearest
 *
 * A continued point starts where its source ended (hs_study_source): the run's pose,
 * hook state and phase from the source's checkpoint, written into its scene as initial.*
 * keys, so the point's scene file alone says how it started.  A source that collided,
 * escaped or failed left no orbit to continue; the point then continues from the
 * source's own source, and from the scene's start at the head of the chain.
 *
 * A point's state follows from its directory alone (summary.json, checkpoint), so any
 * process (a worker, an MPI rank, a Slurm task) can tell what is left to do and the
 * index can be rebuilt at any time.  This module reads and writes those files; running
 * the points is the command line's (cmd_study.c).  It never prints.
 */
#ifndef HOOKSWIM_STUDY_H
#define HOOKSWIM_STUDY_H

#include "hookswim/error.h"
#include "hookswim/scene.h"

#include <stddef.h>

enum { HS_STUDY_MAX_POINTS = 1000, HS_STUDY_MAX_SETS = 32 };

typedef enum hs_study_continue {
    HS_CONTINUE_NONE = 0, /* every point from the base scene's start */
    HS_CONTINUE_PREVIOUS, /* point i from the final state of point i - 1 */
    HS_CONTINUE_NEAREST   /* from that of the earlier point in values whose value is nearest
                           * (the later one of two as near): a list 1, 0.9, 1.1, 0.8, 1.2
                           * runs outward from 1 both ways, the two sides side by side */
} hs_study_continue;

typedef struct hs_study {
    char dir[1024];
    char scene[1200];                 /* the base scene's path, "" for the built-in one */
    char key[128];                    /* the varied key */
    double values[HS_STUDY_MAX_POINTS];
    int n;                            /* points */
    char sets[HS_STUDY_MAX_SETS][256];
    int n_sets;
    hs_study_continue cont;
} hs_study;

/* Reads DIR/study.ini and checks every point's scene loads.  HS_EINPUT names the file,
 * line or point that is wrong, or says that study.ini is not the one the points were run
 * with (DIR/points/study.ini, hs_study_seal); HS_EIO when it cannot be read. */
hs_status hs_study_load(const char *dir, hs_study *s, hs_error *err);

/* Before the first point runs: DIR/points/study.ini := study.ini, unless it is there (then
 * hs_study_load has checked the two agree).  Later loads refuse a study.ini changed since. */
hs_status hs_study_seal(const hs_study *s, hs_error *err);
/* HS_EINPUT unless DIR's points have not run or ran with the settings ini_text (the text
 * of a study.ini, compared byte for byte with DIR/points/study.ini). */
hs_status hs_study_check_seal(const char *dir, const char *ini_text, hs_error *err);

/* Point i's resolved scene. */
hs_status hs_study_point_scene(const hs_study *s, int i, hs_scene *sc, hs_error *err);

/* DIR/points/NNN (the run directory) and DIR/points/NNN.ini (its scene). */
void hs_study_point_dir(const hs_study *s, int i, char *buf, size_t n);
void hs_study_point_ini(const hs_study *s, int i, char *buf, size_t n);

/* Writes point i's scene file (whole or not at all) and creates DIR/points.  A continued
 * point (s->cont) must have its source known (hs_study_source returned 1): the source's
 * final state is read from its checkpoint; HS_EIO or HS_EINPUT when that cannot be read. */
hs_status hs_study_write_point_scene(const hs_study *s, int i, hs_error *err);

typedef enum hs_point_state {
    HS_POINT_TODO = 0, /* nothing (or nothing usable) yet */
    HS_POINT_PARTIAL,  /* stopped with a checkpoint and its trajectory: continue with run --resume */
    HS_POINT_DONE,     /* summary.json says completed */
    HS_POINT_FAILED    /* summary.json says failed or io-error */
} hs_point_state;

typedef struct hs_point_status {
    hs_point_state state;
    char outcome[32];   /* summary.json's outcome (near a wall), else "" */
    double t_end;       /* tau-bar reached (NAN if unknown) */
    double wall_seconds;/* of computing (the last session's, NAN if unknown) */
    /* near a wall, summary.json's near_wall statistics over the last periods (NAN if absent) */
    double h_min, h_max, h_mean, psi_min, psi_max, gap_min, orbit_radius;
    /* near_wall.last_tau, in hs_run_last_tau's order: over the run's last tau-bar the least
     * and greatest h and psi and the least gap before its last 0.05 tau-bar (NAN if absent:
     * a run of an earlier version) */
    double last_tau[5];
} hs_point_status;

const char *hs_point_state_name(hs_point_state st);

/* Point i's state from its directory. */
hs_point_status hs_study_point_status(const hs_study *s, int i);

/* The point that point i continues (s->cont), before it in values: i - 1 or the nearest
 * earlier value; -1 for the first point and without continuation. */
int hs_study_parent(const hs_study *s, int i);

/* The point whose final state point i starts from: its parent, or, where the parent
 * collided, escaped or failed, the parent's source, and so on; -1 for the base scene's
 * start.  Returns 1 when *from is settled, 0 while the chain waits for point *from (not
 * done yet). */
int hs_study_source(const hs_study *s, int i, int *from);

/* Rewrites DIR/index.csv from the points' directories (temporary file and rename);
 * counts[state] receives how many points are in each state (may be NULL). */
hs_status hs_study_write_index(const hs_study *s, int counts[4], hs_error *err);

#endif

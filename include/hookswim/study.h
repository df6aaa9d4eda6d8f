/* study.h - a study: a directory of independent runs that differ in one scene key.
 *
 *   DIR/study.ini        what to run (below)
 *   DIR/points/NNN.ini   point NNN's resolved scene (written before it runs)
 *   DIR/points/NNN/      its `hookswim run` directory: trajectory.csv, summary.json,
 *                        checkpoint, scene.ini
 *   DIR/index.csv        one line per point: its value, state, outcome, times
 *
 * study.ini:
 *   [study]
 *   scene = base.ini          ; the base scene, relative to DIR (default: built-in)
 *   vary = hook.stiffness     ; the key that differs between points
 *   values = 0.6, 0.7, 1      ; its values, one point each (at most HS_STUDY_MAX_POINTS)
 *   set = time.duration=40    ; overrides of every point (repeatable)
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

typedef struct hs_study {
    char dir[1024];
    char scene[1200];                 /* the base scene's path, "" for the built-in one */
    char key[128];                    /* the varied key */
    double values[HS_STUDY_MAX_POINTS];
    int n;                            /* points */
    char sets[HS_STUDY_MAX_SETS][256];
    int n_sets;
} hs_study;

/* Reads DIR/study.ini and checks every point's scene loads.  HS_EINPUT names the file,
 * line or point that is wrong; HS_EIO when it cannot be read. */
hs_status hs_study_load(const char *dir, hs_study *s, hs_error *err);

/* Point i's resolved scene. */
hs_status hs_study_point_scene(const hs_study *s, int i, hs_scene *sc, hs_error *err);

/* DIR/points/NNN (the run directory) and DIR/points/NNN.ini (its scene). */
void hs_study_point_dir(const hs_study *s, int i, char *buf, size_t n);
void hs_study_point_ini(const hs_study *s, int i, char *buf, size_t n);

/* Writes point i's scene file (whole or not at all) and creates DIR/points. */
hs_status hs_study_write_point_scene(const hs_study *s, int i, hs_error *err);

typedef enum hs_point_state {
    HS_POINT_TODO = 0, /* nothing (or nothing usable) yet */
    HS_POINT_PARTIAL,  /* stopped with a checkpoint: continue with run --resume */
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
} hs_point_status;

const char *hs_point_state_name(hs_point_state st);

/* Point i's state from its directory. */
hs_point_status hs_study_point_status(const hs_study *s, int i);

/* Rewrites DIR/index.csv from the points' directories (temporary file and rename);
 * counts[state] receives how many points are in each state (may be NULL). */
hs_status hs_study_write_index(const hs_study *s, int counts[4], hs_error *err);

#endif

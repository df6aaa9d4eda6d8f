/* sweep.h - steady states of the elastic hook along one scene key, each point continued
 * from the last converged one (sweeps of k^H, Gamma, L^H or any geometry key).
 *
 * Above the core: it loads scenes (scene.h) for each value and drives steady.h.  The
 * caller sees each point through a callback as it is done (to print, write a CSV or
 * plot); it never prints. */
#ifndef HOOKSWIM_SWEEP_H
#define HOOKSWIM_SWEEP_H

#include "hookswim/scene.h"
#include "hookswim/steady.h"

typedef struct hs_sweep_spec {
    const char *scene;         /* scene file, NULL: the built-in default */
    const char *const *sets;   /* "section.key=value" overrides applied to every point */
    int n_sets;
    const char *key;           /* the swept key, e.g. "hook.stiffness" */
    double start, stop, step;  /* values start, start + step, ... up to stop */
} hs_sweep_spec;

typedef struct hs_sweep_point {
    int index, count;          /* this point, of count */
    double value;
    const hs_scene *scene;     /* the point's resolved scene */
    hs_steady steady;          /* its steady state (steady.converged may be 0) */
    double U_R;                /* the rigid-hook speed of the same geometry */
    int newton;                /* Newton iterations spent, the continuation's included */
    int nodes;                 /* BEM nodes */
} hs_sweep_point;

/* Called after every point; a non-zero return stops the sweep (hs_sweep_steady returns
 * HS_OK then). */
typedef int (*hs_sweep_observer)(const hs_sweep_point *p, void *user);

/* Number of values the spec gives (0 for a bad range: step 0 or pointing away from stop). */
int hs_sweep_count(const hs_sweep_spec *sp);

/* Runs the sweep.  Errors: HS_EINPUT for a bad range, a scene error, or a scene without
 * the Kirchhoff hook; the core's errors (a point whose Newton fails is reported through
 * the observer with steady.converged = 0, not as an error). */
hs_status hs_sweep_steady(const hs_sweep_spec *sp, hs_sweep_observer obs, void *user, hs_error *err);

/* The rigid-hook speed U_R of the geometry p (the same tube, the helix grown by E(z)). */
hs_status hs_sweep_rigid_speed(const hs_swimmer_params *p, const hs_layer_opts *q, double *U_R, hs_error *err);

#endif

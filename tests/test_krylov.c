/* The Krylov solve of the held geometry (dynamics.h, HS_SOLVER_GMRES) against the direct
 * one: the rates (U^B, Omega^B, ndot, mdot, omega_M) agree to 1e-8 relative at the default
 * mesh, in free space and above the wall at h = 1 abar, at a step's second placing (the
 * hook bent by about a Newton correction from the first, whose factors precondition it);
 * a run stopped and resumed with a fresh dynamics repeats the uninterrupted one bit for bit
 * (nothing of the solver is carried from step to step).  Prints the iterations and the
 * times of both solves. */
#include "hookswim/dynamics.h"
#include "hookswim/stepper.h"
#include "hookswim/vec3.h"
#include "test_util.h"
#include "test_swimmer.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* Largest difference of each rate relative to the largest of its group. */
static double rates_diff(const hs_rates *a, const hs_rates *b)
{
    double e = 0, su = fabs(b->omega_M), sz = 0;
    for (int k = 0; k < 3; k++) {
        su = fmax(su, fmax(fabs(b->U[k]), fabs(b->Omega[k])));
        sz = fmax(sz, fmax(fabs(b->ndot[k]), fabs(b->mdot[k])));
    }
    for (int k = 0; k < 3; k++) {
        e = fmax(e, fmax(fabs(a->U[k] - b->U[k]), fabs(a->Omega[k] - b->Omega[k])) / su);
        e = fmax(e, fmax(fabs(a->ndot[k] - b->ndot[k]), fabs(a->mdot[k] - b->mdot[k])) / sz);
    }
    return fmax(e, fabs(a->omega_M - b->omega_M) / su);
}

/* The wall pose: x^B at height hgt, e^B tilted by tilt about y. */
static void pose(double hgt, double tilt, double x[3], double Q[9])
{
    const double c = cos(tilt), s = sin(tilt), q[9] = {c, 0, -s, 0, 1, 0, s, 0, c};
    memcpy(Q, q, sizeof q);
    hs_v3_set(x, 0.1, -0.2, hgt);
}

static void check(hs_dynamics *d, const char *where)
{
    hs_error err;
    const hs_hook_state h0 = {{0.04, -0.02, -0.3}, {0.12, 0.05, -1}, 0.4};
    hs_hook_state h1 = h0; /* Newton's correction within a step: the phase is held */
    h1.m[0] += 4e-4;
    h1.n[1] += 2e-4;
    double x1[3], Q1[9];
    pose(1.0, 0.02, x1, Q1);
    hs_rates ref, kr;
    double t0, td, tk;
    int fails = 0;
    /* the direct solve at h1 */
    hs_dynamics_set_solver(d, HS_SOLVER_DIRECT);
    fails |= hs_dynamics_set_wall_pose(d, x1, Q1, &h1, &err) != HS_OK;
    t0 = now();
    fails |= hs_dynamics_hold_geometry(d, &h1, &err) != HS_OK;
    td = now() - t0;
    fails |= hs_dynamics_rates(d, &h1, &ref, &err) != HS_OK;
    /* GMRES: the step's first placing at h0 factorises, the second at h1 iterates */
    hs_dynamics_set_solver(d, HS_SOLVER_GMRES);
    hs_dynamics_renew_solver(d);
    t0 = now();
    fails |= hs_dynamics_hold_geometry(d, &h0, &err) != HS_OK;
    const double tf = now() - t0;
    hs_solver_stats s0, s1;
    hs_dynamics_solver_stats(d, &s0);
    double tt0[3], tt1[3];
    hs_dynamics_totals(d, tt0);
    t0 = now();
    fails |= hs_dynamics_hold_geometry(d, &h1, &err) != HS_OK;
    tk = now() - t0;
    hs_dynamics_totals(d, tt1);
    printf("%s: GMRES: the step's first placing %.3f s (a factorisation in single precision, %ld iterations from "
           "0); the second: assembly %.3f s, solve %.3f s\n", where, tf, s0.iterations, tt1[1] - tt0[1],
           tt1[2] - tt0[2]);
    fails |= hs_dynamics_rates(d, &h1, &kr, &err) != HS_OK;
    hs_dynamics_solver_stats(d, &s1);
    if (fails) {
        hs_test(0, "%s: the solves: %s", where, err.msg);
        return;
    }
    const long its = s1.iterations - s0.iterations, solves = s1.solves - s0.solves;
    double e = rates_diff(&kr, &ref);
    hs_test(solves == 1 && s1.fallbacks == 0 && its <= 5 && s0.iterations <= 5,
            "%s: solved by GMRES in at most 5 iterations (%ld at the first placing, %ld at the second; direct %.3f s, "
            "GMRES %.3f s)", where, s0.iterations, its, td, tk);
    hs_test(e < 1e-8, "%s: GMRES rates = direct rates to %.2e (<= 1e-8)", where, e);
    hs_dynamics_release_geometry(d);
}

static int stop_after(const hs_state *s, void *user) { return s->step >= *(const int *)user; }

/* Two runs with the Krylov solver: one straight through, one stopped half-way, its state
 * handed to a fresh dynamics (a new process), resumed: the same bits. */
static void resume(const hs_swimmer *s, const hs_bem_opts *o)
{
    hs_error err;
    hs_dynamics *a = NULL, *b = NULL;
    hs_state sa, sb;
    const double x0[3] = {0, 0, 1.0}, Q0[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const hs_hook_state h = {{0.01, 0, -0.2}, {0.05, 0.02, -1}, 0};
    hs_stepper_opts so = hs_stepper_opts_default();
    so.dt = 0.005;
    so.duration = 0.04;
    int ok = !hs_dynamics_create(s, o, &a, &err) && !hs_dynamics_create(s, o, &b, &err);
    if (ok) {
        hs_dynamics_set_solver(a, HS_SOLVER_GMRES);
        hs_dynamics_set_solver(b, HS_SOLVER_GMRES);
        ok = !hs_state_init(a, x0, Q0, &h, &sa, &err) && !hs_run(a, &sa, &so, NULL, NULL, &err);
        hs_state half;
        int stop_at = 5; /* as a checkpoint stops a run: after a step, by the observer */
        ok = ok && !hs_state_init(b, x0, Q0, &h, &sb, &err) && !hs_run(b, &sb, &so, stop_after, &stop_at, &err);
        ok = ok && sb.step == 5 && sb.t < so.duration;
        half = sb;
        hs_dynamics_free(b);
        b = NULL;
        ok = ok && !hs_dynamics_create(s, o, &b, &err);
        if (ok) hs_dynamics_set_solver(b, HS_SOLVER_GMRES);
        ok = ok && !hs_run(b, &half, &so, NULL, NULL, &err);
        sb = half;
    }
    if (!ok) {
        hs_test(0, "resume: %s", err.msg);
    } else {
        hs_solver_stats ka, kb;
        hs_dynamics_solver_stats(a, &ka);
        hs_dynamics_solver_stats(b, &kb);
        hs_test(ka.solves > 0 && kb.solves > 0 && !memcmp(sa.x, sb.x, sizeof sa.x) && !memcmp(sa.Q, sb.Q, sizeof sa.Q) &&
                    !memcmp(&sa.h, &sb.h, sizeof sa.h),
                "above the wall, GMRES: resumed with a fresh dynamics = straight through, bit for bit "
                "(h %.17g and %.17g)", sa.x[2], sb.x[2]);
    }
    hs_dynamics_free(a);
    hs_dynamics_free(b);
}

int main(void)
{
    hs_swimmer *s;
    hs_dynamics *d, *dw;
    if (test_swimmer(HS_HOOK_KIRCHHOFF, 0, &s, &d, &dw)) return 1; /* the default mesh, 550 nodes */
    check(d, "free space");
    check(dw, "above the wall at h = 1");
    hs_dynamics_free(d);
    hs_dynamics_free(dw);
    hs_bem_opts ow = hs_bem_opts_default();
    ow.wall = 1;
    resume(s, &ow);
    hs_swimmer_free(s);
    return hs_test_summary();
}

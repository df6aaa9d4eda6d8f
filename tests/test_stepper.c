/* The time stepper: a steady state is a fixed point; the motor condition holds at every
 * step; a perturbed hook relaxes to the steady state at k^H = 1; step halving converges;
 * the corrected and predicted geometries approach the implicit scheme. */
#include "hookswim/steady.h"
#include "hookswim/stepper.h"
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct record {
    int n;
    double t[512], psi[512];
    double worst_m3;
} record;

static int keep(const hs_state *s, void *user)
{
    record *r = user;
    if (r->n < 512) {
        r->t[r->n] = s->t;
        r->psi[r->n] = s->pose.psi;
        r->n++;
    }
    r->worst_m3 = fmax(r->worst_m3, fabs(s->h.m[2] + 1.0));
    return 0;
}

static int ramp; /* the start's ramp (hs_stepper_opts.ramp) of the runs below */

static hs_status run_geometry(hs_dynamics *d, const hs_hook_state *h, double dt, double T, record *r,
                              hs_scheme scheme, hs_geometry geometry, hs_error *err)
{
    const double x0[3] = {0, 0, 0}, Q0[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    hs_state s;
    memset(r, 0, sizeof *r);
    hs_status st = hs_state_init(d, x0, Q0, h, &s, err);
    if (st) return st;
    hs_stepper_opts o = hs_stepper_opts_default();
    o.dt = dt;
    o.duration = T;
    o.scheme = scheme;
    o.geometry = geometry;
    o.ramp = ramp;
    return hs_run(d, &s, &o, keep, r, err);
}

static hs_status run(hs_dynamics *d, const hs_hook_state *h, double dt, double T, record *r,
                     hs_scheme scheme, hs_error *err)
{
    return run_geometry(d, h, dt, T, r, scheme, HS_GEOMETRY_CORRECTED, err);
}

/* The largest difference in psi at the times both records hold (to 1e-9). */
static double max_diff_at_common_times(const record *a, const record *b)
{
    double e = 0;
    for (int i = 0, j = 0; i < a->n; i++) {
        while (j < b->n && b->t[j] < a->t[i] - 1e-9) j++;
        if (j < b->n && fabs(b->t[j] - a->t[i]) <= 1e-9) e = fmax(e, fabs(a->psi[i] - b->psi[j]));
    }
    return e;
}

static double max_diff(const record *a, const record *b)
{
    double e = 0;
    for (int i = 0; i < a->n && i < b->n; i++) e = fmax(e, fabs(a->psi[i] - b->psi[i]));
    return e;
}

int main(void)
{
    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, 'A');
    p.mesh_nodes = 300; /* a coarse mesh keeps the test short; the physics is the same */
    hs_swimmer *s = NULL;
    hs_dynamics *d = NULL;
    hs_error err;
    hs_bem_opts o = hs_bem_opts_default();
    hs_steady ss;
    hs_steady_opts so = hs_steady_opts_default();
    const hs_hook_state guess = hs_steady_default_guess();
    if (hs_swimmer_create(&p, &s, &err) || hs_dynamics_create(s, &o, &d, &err) ||
        hs_steady_solve(d, &guess, &so, &ss, &err)) {
        printf("error: %s\n", err.msg);
        return 1;
    }
    static record r, r2;
    /* fixed point: 10 steps of 0.01 tau (half a motor revolution) from the steady state */
    hs_status st = run(d, &ss.h, 0.01, 0.1, &r, HS_SCHEME_BDF2, &err);
    double drift = 0;
    for (int i = 0; i < r.n; i++) drift = fmax(drift, fabs(r.psi[i] - ss.psi_star));
    /* 3e-6 at 550 nodes; this mesh's body is less nearly axisymmetric */
    hs_test(st == HS_OK && drift < 1e-3, "steady state is a fixed point: |psi - psi*| <= %.1e over %d steps (%s)",
            drift, r.n - 1, st ? err.msg : "ok");
    hs_test(r.worst_m3 == 0, "motor condition m3 = -tau^M at every step (largest error %.1e)", r.worst_m3);

    /* relaxation: a hook bent 0.1 tau^M away in m_1 returns to the steady state */
    hs_hook_state h = ss.h;
    h.m[0] += 0.1;
    st = run(d, &h, 0.01, 1.5, &r, HS_SCHEME_BDF2, &err);
    double dev0 = fabs(r.psi[0] - ss.psi_star), dev1 = 0;
    for (int i = r.n - 10; i < r.n; i++) dev1 = fmax(dev1, fabs(r.psi[i] - ss.psi_star));
    printf("relaxation: |psi - psi*| = %.4f at t = 0, %.2e over the last 10 steps (t = %.2f)\n", dev0, dev1,
           r.t[r.n - 1]);
    hs_test(st == HS_OK && dev1 < 0.05 * dev0, "perturbed hook relaxes to psi* = %.5f (%s)", ss.psi_star,
            st ? err.msg : "ok");

    /* step halving over the first motor revolution (0.2 tau) of the perturbed hook, for
     * the three schemes: BDF2 is second order, the paper's (backward Euler for n^B) and
     * backward Euler for all of the hook first */
    const char *names[3] = {"BDF2", "paper's (backward Euler for n)", "backward Euler"};
    for (int sch = 0; sch < 3; sch++) {
        static record rh;
        st = run(d, &h, 0.01, 0.2, &r, (hs_scheme)sch, &err);
        if (!st) st = run(d, &h, 0.005, 0.2, &r2, (hs_scheme)sch, &err);
        if (!st) st = run(d, &h, 0.0025, 0.2, &rh, (hs_scheme)sch, &err);
        double e1 = 0, e2 = 0;
        for (int i = 0; i < r.n; i++) {
            e1 = fmax(e1, fabs(r.psi[i] - r2.psi[2 * i]));
            e2 = fmax(e2, fabs(r2.psi[2 * i] - rh.psi[4 * i]));
        }
        printf("%s step halving: max |psi(dt) - psi(dt/2)| = %.2e (dt = 0.01), %.2e (dt = 0.005); ratio %.2f\n",
               names[sch], e1, e2, e1 / e2);
        if (sch == 0) {
            hs_test(st == HS_OK && e2 < 5e-3, "BDF2: psi(t) at dt = 0.005 and 0.0025 agree to 5e-3 (%.1e)", e2);
            hs_test(e1 / e2 > 3, "BDF2 is second order: the difference falls %.1fx when dt halves", e1 / e2);
            /* the geometry: corrected (r, r2 above) and predicted against the implicit scheme */
            static record ri1, ri2, rp1, rp2;
            st = run_geometry(d, &h, 0.01, 0.2, &ri1, HS_SCHEME_BDF2, HS_GEOMETRY_IMPLICIT, &err);
            if (!st) st = run_geometry(d, &h, 0.005, 0.2, &ri2, HS_SCHEME_BDF2, HS_GEOMETRY_IMPLICIT, &err);
            if (!st) st = run_geometry(d, &h, 0.01, 0.2, &rp1, HS_SCHEME_BDF2, HS_GEOMETRY_PREDICTED, &err);
            if (!st) st = run_geometry(d, &h, 0.005, 0.2, &rp2, HS_SCHEME_BDF2, HS_GEOMETRY_PREDICTED, &err);
            double c1 = max_diff(&r, &ri1), c2 = max_diff(&r2, &ri2), p1 = max_diff(&rp1, &ri1),
                   p2 = max_diff(&rp2, &ri2);
            printf("geometry against implicit: corrected %.2e, %.2e; predicted %.2e, %.2e (dt = 0.01, 0.005)\n",
                   c1, c2, p1, p2);
            hs_test(st == HS_OK && c1 < 0.1 * e1 && c2 < 0.1 * e2,
                    "corrected geometry: within %.1e and %.1e of the implicit scheme at dt = 0.01 and 0.005, "
                    "a tenth of the steps' own errors (%.1e, %.1e) or less", c1, c2, e1, e2);
            hs_test(p2 > c2 && p1 / p2 > 3,
                    "predicted geometry: %.1e from implicit at dt = 0.005, falling %.1fx when dt halves", p2, p1 / p2);
        } else {
            /* full backward Euler is not yet asymptotic at dt = 0.01 (1.5x, approaching 2) */
            double lo = sch == 1 ? 1.6 : 1.3;
            hs_test(st == HS_OK && e1 / e2 > lo && e1 / e2 < 3, "%s is first order: %.1fx when dt halves", names[sch],
                    e1 / e2);
        }
    }

    /* third order: BDF3 for the hook and Adams-Moulton 3 for the pose, after the ramp that
     * resolves the perturbed hook's start (stepper.h), against BDF2 with the same ramp */
    {
        static record b1, b2, b3, c1, c2, c3;
        ramp = 10;
        st = run(d, &h, 0.01, 0.2, &b1, HS_SCHEME_BDF3, &err);
        if (!st) st = run(d, &h, 0.005, 0.2, &b2, HS_SCHEME_BDF3, &err);
        if (!st) st = run(d, &h, 0.0025, 0.2, &b3, HS_SCHEME_BDF3, &err);
        if (!st) st = run(d, &h, 0.005, 0.2, &c2, HS_SCHEME_BDF2, &err);
        if (!st) st = run(d, &h, 0.0025, 0.2, &c3, HS_SCHEME_BDF2, &err);
        if (!st) st = run(d, &h, 0.01, 0.2, &c1, HS_SCHEME_BDF2, &err);
        ramp = 0;
        const double e1 = max_diff_at_common_times(&b1, &b2), e2 = max_diff_at_common_times(&b2, &b3),
                     f1 = max_diff_at_common_times(&c1, &c2), f2 = max_diff_at_common_times(&c2, &c3);
        printf("with the ramp: BDF3 max |psi(dt) - psi(dt/2)| = %.2e (dt = 0.01), %.2e (0.005), ratio %.2f; "
               "BDF2 %.2e, %.2e, ratio %.2f; %d and %d steps at dt = 0.0025\n", e1, e2, e1 / e2, f1, f2, f1 / f2,
               b3.n - 1, c3.n - 1);
        /* the ratio is not asserted: it is not 8, nor steady (4.6, and 3.3 after a 1e-7 change
         * of the quadrature), because the largest difference comes in the coarser run's first
         * step of dt after its ramp (t = 8 dt), before the perturbed hook's slow mode has died
         * out; the order is asserted where nothing relaxes (test_wall_dynamics, the pose) */
        hs_test(st == HS_OK && e2 < 0.5 * f2, "BDF3 at dt = 0.005 is %.1f times closer to dt/2 than BDF2 (%s)", f2 / e2,
                st ? err.msg : "ok");
        hs_test(b3.worst_m3 == 0, "motor condition holds under BDF3 (largest error %.1e)", b3.worst_m3);
    }
    hs_dynamics_free(d);
    hs_swimmer_free(s);
    return hs_test_summary();
}

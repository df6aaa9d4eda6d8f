/* The swimmer above a wall: the rigid-hook model through hs_dynamics equals the
 * rigid-hook solve in free space; the wall's effect fades with height; the body-frame
 * rates do not depend on where over the wall, or in which horizontal direction, the
 * swimmer is (which checks the lab-to-body turn of the image part); the gap is the
 * spheroid's exact lowest point when the flagellum is higher. */
#include "hookswim/dynamics.h"
#include "hookswim/steady.h"
#include "hookswim/stepper.h"
#include "hookswim/vec3.h"
#include "test_util.h"
#include "wall_lab.h"

#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

static double seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* Q with e^B at `angle` above the wall plane and `azimuth` round the normal (radians). */
static void orientation(double angle, double azimuth, double Q[9])
{
    double eB[3] = {cos(angle) * cos(azimuth), cos(angle) * sin(azimuth), sin(angle)};
    double eP[3] = {-sin(azimuth), cos(azimuth), 0}, e3[3];
    hs_v3_cross(e3, eB, eP);
    for (int a = 0; a < 3; a++) {
        Q[3 * a] = eB[a];
        Q[3 * a + 1] = eP[a];
        Q[3 * a + 2] = e3[a];
    }
}

static double rates_diff(const hs_rates *a, const hs_rates *b)
{
    double num = 0, den = 0;
    for (int k = 0; k < 3; k++) {
        num += pow(a->U[k] - b->U[k], 2) + pow(a->Omega[k] - b->Omega[k], 2);
        den += pow(b->U[k], 2) + pow(b->Omega[k], 2);
    }
    num += pow(a->omega_M - b->omega_M, 2);
    den += pow(b->omega_M, 2);
    return sqrt(num / den);
}

static hs_status wall_rates(hs_dynamics *d, const double x[3], double angle, double azimuth,
                            const hs_hook_state *h, hs_rates *r, hs_error *err)
{
    double Q[9];
    orientation(angle, azimuth, Q);
    hs_status st = hs_dynamics_set_wall_pose(d, x, Q, h, err);
    return st ? st : hs_dynamics_rates(d, h, r, err);
}

int main(void)
{
    hs_error err;
    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, 'A');
    p.hook_model = HS_HOOK_RIGID;
    p.mesh_nodes = 300;
    hs_swimmer *s = NULL;
    hs_dynamics *free_d = NULL, *wall_d = NULL;
    hs_bem_opts o = hs_bem_opts_default(), ow = o;
    ow.wall = 1;
    if (hs_swimmer_create(&p, &s, &err) || hs_dynamics_create(s, &o, &free_d, &err) ||
        hs_dynamics_create(s, &ow, &wall_d, &err)) {
        printf("error: %s\n", err.msg);
        return 1;
    }
    /* 1. the rigid model through hs_dynamics = the rigid-hook solve */
    hs_rigid_state rs;
    hs_rates r, rw;
    const hs_hook_state h0 = {{0, 0, 0}, {0, 0, -1}, 0};
    if (hs_swimmer_rigid_solve(s, &o, &rs, &err) || hs_dynamics_rates(free_d, &h0, &r, &err)) {
        printf("error: %s\n", err.msg);
        return 1;
    }
    double e = 0;
    for (int k = 0; k < 3; k++) e = fmax(e, fmax(fabs(r.U[k] - rs.U[k]), fabs(r.Omega[k] - rs.Omega[k])));
    e = fmax(e, fabs(r.omega_M - rs.omega_M)) / fabs(rs.omega_M);
    hs_test(e < 1e-10, "rigid hook through hs_dynamics = hs_swimmer_rigid_solve: %.2e", e);
    hs_test(r.ndot[0] == 0 && r.mdot[0] == 0 && hs_dynamics_hook_unknowns(free_d) == 0,
            "rigid hook: no hook unknowns");

    /* 2. the wall's effect fades as 1/h (Stokeslet image) */
    double prev = INFINITY;
    const double heights[3] = {10, 20, 40};
    for (int k = 0; k < 3; k++) {
        const double x[3] = {0, 0, heights[k]};
        if (wall_rates(wall_d, x, 0, 0, &h0, &rw, &err)) {
            printf("error: %s\n", err.msg);
            return 1;
        }
        double dff = rates_diff(&rw, &r);
        printf("h = %g: relative change of the rates by the wall %.3e\n", heights[k], dff);
        hs_test(dff < prev && (k == 0 || dff < 0.7 * prev), "h = %g: wall effect %.3e falls with height",
                heights[k], dff);
        prev = dff;
    }

    /* 3. invariance over the wall: shifted and turned about the normal */
    const double x1[3] = {0, 0, 1.2}, x2[3] = {3.7, -2.1, 1.2};
    const hs_hook_state h1 = {{0, 0, 0}, {0, 0, -1}, 0.7};
    hs_rates ra, rb;
    double t0 = seconds();
    if (wall_rates(wall_d, x1, 0.2, 0, &h1, &ra, &err) || wall_rates(wall_d, x2, 0.2, 2.1, &h1, &rb, &err)) {
        printf("error: %s\n", err.msg);
        return 1;
    }
    double t1 = seconds();
    double inv = rates_diff(&ra, &rb);
    hs_test(inv < 1e-12, "body-frame rates at another place and azimuth over the wall: %.2e", inv);
    double dw = rates_diff(&ra, &r);
    hs_test(dw > 1e-2, "near the wall (h = 1.2, tilted) the rates differ from free space: %.3f", dw);
    double img_s;
    long n_img = hs_dynamics_wall_totals(wall_d, &img_s);
    printf("image part: %ld assemblies, %.3f s each (300 nodes); two wall solves %.3f s\n", n_img,
           img_s / n_img, t1 - t0);

    /* 3b. against the independent lab-frame solve, tilted and turned */
    {
        double Qt[9];
        orientation(0.2, 2.1, Qt);
        hs_rates rl = {0};
        lab_result lr;
        int bad = lab_solve_rigid(s, x2, Qt, h1.phi, LAB_IMAGE_ALL, &lr);
        lab_as_rates(&lr, &rl);
        if (bad) {
            printf("error in the lab-frame solve\n");
            return 1;
        }
        double dl = rates_diff(&rb, &rl);
        hs_test(dl < 1e-12, "rigid hook above the wall = the same swimmer solved in the lab frame: %.2e", dl);
    }

    /* 4. the gap: tilted nose-down towards the wall, the body's pole is lowest */
    double Q[9];
    orientation(0.3, 0, Q);
    hs_hook_pose pose;
    if (hs_dynamics_pose(wall_d, &h1, &pose, NULL, &err)) return 1;
    const double xb[3] = {0, 0, 2.0};
    double gap = hs_dynamics_wall_gap(wall_d, xb, Q, &pose);
    /* spheroid: centre at x^B - a e^B */
    double ez = sin(0.3), cz = 2.0 - s->a * ez;
    double expect = cz - sqrt(s->a * s->a * ez * ez + s->b * s->b * (1 - ez * ez));
    hs_test_rel(gap, expect, 1e-12, "gap of a body tilted towards the wall (spheroid's lowest point)");
    orientation(-0.3, 0, Q); /* flagellum down: its lowest point, below the body's */
    gap = hs_dynamics_wall_gap(wall_d, xb, Q, &pose);
    ez = sin(-0.3);
    cz = 2.0 - s->a * ez;
    double body = cz - sqrt(s->a * s->a * ez * ez + s->b * s->b * (1 - ez * ez));
    double lowest = INFINITY; /* the flagellum nodes sit on the tube: its lowest node is above the gap */
    hs_dynamics *dd = wall_d;
    (void)dd;
    for (int i = 0; i < s->flag.n_nodes; i++) {
        double y[3], z;
        const double *f = s->flag.x + 3 * i;
        hs_m3_apply(y, pose.R, f);
        hs_v3_add(y, y, pose.t);
        z = 2.0 + Q[6] * y[0] + Q[7] * y[1] + Q[8] * y[2];
        lowest = fmin(lowest, z);
    }
    hs_test(gap < body && gap <= lowest && lowest - gap < 0.01,
            "flagellum pointing down: gap %.4f below the body's %.4f, at most 0.01 under the lowest node %.4f",
            gap, body, lowest);
    /* 5. the predictor-corrector stepper is second order near the wall: the rigid hook
     * from a tilted start, x^B and e^B at t = 0.3 for dt = 0.02, 0.01, 0.005 against
     * dt = 0.0025 */
    double ref[6], errs[3], errs3[3];
    const double dts[4] = {0.0025, 0.02, 0.01, 0.005};
    for (int k = 0; k < 8; k++) { /* k >= 4: the third-order scheme (Adams-Moulton 3 for the pose) */
        double Q0[9];
        const double x0[3] = {0, 0, 1.3};
        orientation(0.15, 0, Q0);
        hs_state st;
        hs_stepper_opts so = hs_stepper_opts_default();
        so.dt = dts[k % 4];
        so.duration = 0.3;
        if (k >= 4) so.scheme = HS_SCHEME_BDF3;
        if (hs_state_init(wall_d, x0, Q0, &h0, &st, &err) || hs_run(wall_d, &st, &so, NULL, NULL, &err)) {
            printf("error: %s\n", err.msg);
            return 1;
        }
        const double v[6] = {st.x[0], st.x[1], st.x[2], st.Q[0], st.Q[3], st.Q[6]};
        if (k % 4 == 0) {
            memcpy(ref, v, sizeof ref);
            continue;
        }
        double *ek = k >= 4 ? &errs3[k - 5] : &errs[k - 1];
        *ek = 0;
        for (int a = 0; a < 6; a++) *ek = fmax(*ek, fabs(v[a] - ref[a]));
        printf("%s dt = %g: max error of x^B, e^B at t = 0.3: %.3e\n", k >= 4 ? "bdf3" : "bdf2", dts[k % 4], *ek);
    }
    /* over a quartering of dt a second-order scheme gains 16 (a first-order one 4); the
     * single halvings scatter about 4 (the phase of the flagellum at the sampled time) */
    double order = log2(errs[0] / errs[2]) / 2;
    hs_test(order > 1.8, "near the wall the stepper is second order: errors %.2e, %.2e, %.2e, observed order %.2f",
            errs[0], errs[1], errs[2], order);
    /* the third-order scheme against its own dt = 0.0025: a quartering gains 64.  Its error
     * constant is larger (measured: 30 dt^3 against bdf2's 0.13 dt^2, equal near dt =
     * 0.0045): it pays only below that */
    double order3 = log2(errs3[0] / errs3[2]) / 2;
    hs_test(order3 > 2.7, "near the wall bdf3's pose is third order: errors %.2e, %.2e, %.2e, observed order %.2f "
            "(bdf2 at dt = 0.005: %.2e)", errs3[0], errs3[1], errs3[2], order3, errs[2]);

    /* 6. the elastic hook above the wall, corrected geometry (the default), from its free
     * steady hook at h = 1.2: once four states lie one step apart the first placing is
     * the cubic extrapolation, close enough that a second placing settles the step (with
     * the linear one it took three) */
    hs_swimmer_params pk = p;
    pk.hook_model = HS_HOOK_KIRCHHOFF;
    hs_swimmer *sk = NULL;
    hs_dynamics *kf = NULL, *kw = NULL;
    hs_steady ss;
    hs_steady_opts sso = hs_steady_opts_default();
    const hs_hook_state guess = hs_steady_default_guess();
    if (hs_swimmer_create(&pk, &sk, &err) || hs_dynamics_create(sk, &o, &kf, &err) ||
        hs_dynamics_create(sk, &ow, &kw, &err) || hs_steady_solve(kf, &guess, &sso, &ss, &err)) {
        printf("error: %s\n", err.msg);
        return 1;
    }
    {
        double Q0[9];
        const double x0[3] = {0, 0, 1.2};
        orientation(0, 0, Q0);
        hs_state st;
        hs_stepper_opts so = hs_stepper_opts_default();
        so.dt = 0.005;
        so.duration = 0.05;
        long r0, r1, f0, f1;
        hs_status ks = hs_state_init(kw, x0, Q0, &ss.h, &st, &err);
        if (!ks) ks = hs_run(kw, &st, &so, NULL, NULL, &err);
        f0 = hs_dynamics_solver_counts(kw, &r0);
        int steps0 = st.step;
        so.duration = 0.15;
        if (!ks) ks = hs_run(kw, &st, &so, NULL, NULL, &err);
        f1 = hs_dynamics_solver_counts(kw, &r1);
        double per = (double)(f1 - f0) / (st.step - steps0);
        hs_test(!ks && per <= 2.3,
                "elastic hook above the wall: %.2f placings per step over steps %d-%d (3 before the cubic "
                "extrapolation) (%s)", per, steps0, st.step, ks ? err.msg : "ok");
    }
    hs_dynamics_free(kf);
    hs_dynamics_free(kw);
    hs_swimmer_free(sk);
    hs_dynamics_free(free_d);
    hs_dynamics_free(wall_d);
    hs_swimmer_free(s);
    return hs_test_summary();
}

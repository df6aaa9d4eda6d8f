/* The elastic hook above the wall against an independent solve in the lab frame
 * (wall_lab.h: the hook shot in the lab, the flagellum attached there, the whole Blake
 * matrix for the actual pose, the 3N + 12 unknowns and balances of the paper's Eqs. 2,
 * 14, 15 written afresh): the production rates (hs_dynamics_set_wall_pose, then
 * hs_dynamics_rates; and with the geometry held, by LU and by GMRES) agree to 1e-8 in U^B,
 * Omega^B, the hook rates and omega^M at poses 0.9-1.5 abar high, pitched e^B_z -0.12 ...
 * +0.05, at several azimuths and motor phases, for the free steady hook and bent ones.
 * What it can catch: a wrong frame or sign in the body-frame turn of the image part, the
 * flagellum's placement, the hook's columns or the balances.  What it cannot: the held
 * image part of a time step (the image assembled at the predicted hook state, used at
 * Newton's), which `time.wall_image = placing` measures (src/core/README.md). */
#include "hookswim/dynamics.h"
#include "hookswim/steady.h"
#include "hookswim/vec3.h"
#include "test_util.h"
#include "wall_lab.h"

#include <math.h>
#include <stdio.h>
#include <time.h>

typedef struct errs {
    double U, W, hook, M;
} errs;

/* Relative differences of r from the lab solve l: U^B, Omega^B, omega_M each over its own
 * size; the five hook rates (each in its scale of dynamics.h) over the largest of them. */
static errs compare(const hs_dynamics *d, const hs_hook_state *h, const hs_rates *r, const lab_result *l)
{
    errs e;
    double dU[3], dW[3];
    hs_v3_sub(dU, r->U, l->U);
    hs_v3_sub(dW, r->Omega, l->Omega);
    e.U = hs_v3_norm(dU) / hs_v3_norm(l->U);
    e.W = hs_v3_norm(dW) / hs_v3_norm(l->Omega);
    e.M = fabs(r->omega_M - l->omega_M) / fabs(l->omega_M);
    const double z[5] = {h->n[0], h->n[1], h->n[2], h->m[0], h->m[1]};
    const double zl[5] = {l->ndot[0], l->ndot[1], l->ndot[2], l->mdot[0], l->mdot[1]};
    const double zr[5] = {r->ndot[0], r->ndot[1], r->ndot[2], r->mdot[0], r->mdot[1]};
    double sc[5], num = 0, den = 0;
    hs_dynamics_scales(d, z, sc);
    for (int k = 0; k < 5; k++) {
        num = fmax(num, fabs(zr[k] - zl[k]) / sc[k]);
        den = fmax(den, fabs(zl[k]) / sc[k]);
    }
    e.hook = num / den;
    return e;
}

static double worst(errs e) { return fmax(fmax(e.U, e.W), fmax(e.hook, e.M)); }

int main(void)
{
    hs_error err;
    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, 'A');
    p.mesh_nodes = 200;
    hs_swimmer *s = NULL;
    hs_dynamics *d = NULL, *df = NULL;
    hs_bem_opts o = hs_bem_opts_default(), ow = o;
    ow.wall = 1;
    if (hs_swimmer_create(&p, &s, &err) || hs_dynamics_create(s, &ow, &d, &err) ||
        hs_dynamics_create(s, &o, &df, &err)) {
        printf("error: %s\n", err.msg);
        return 1;
    }
    const int steps = hs_dynamics_hook_steps(d);
    printf("%d nodes (body %d, flagellum %d), rod %d RK4 steps\n", s->body.n_nodes + s->flag.n_nodes,
           s->body.n_nodes, s->flag.n_nodes, steps);
    /* the free swimmer's steady hook at this mesh */
    hs_steady st;
    hs_hook_state g = hs_steady_default_guess();
    hs_steady_opts so = hs_steady_opts_default();
    if (hs_steady_solve(df, &g, &so, &st, &err)) {
        printf("error: steady state: %s\n", err.msg);
        return 1;
    }
    printf("free steady hook: n = (%.5f, %.5f, %.5f), m = (%.5f, %.5f), psi* = %.4f\n", st.h.n[0], st.h.n[1],
           st.h.n[2], st.h.m[0], st.h.m[1], st.psi_star);

    /* bent hook states: m_1, m_2 and the force moved off the steady state by 5-25 % of
     * their scales (dynamics.h: S = 1.2 tau^M for m, S/L^H = 6 for n) */
    hs_hook_state hooks[4] = {st.h, st.h, st.h, st.h};
    hooks[1].phi = 2.2;
    hooks[2].m[0] += 0.25; hooks[2].m[1] -= 0.15; hooks[2].n[0] += 0.4; hooks[2].phi = 4.0;
    hooks[3].m[0] -= 0.3; hooks[3].m[1] += 0.2; hooks[3].n[1] -= 0.3; hooks[3].n[2] += 0.4; hooks[3].phi = 0.9;
    const char *names[4] = {"steady", "steady, phi 2.2", "bent A", "bent B"};

    /* 0. free space: the lab solve without images = the production's free rates; and the
     * floor of the comparison: the lab solve against itself at two orientations that are
     * the same in free space (the rod's linearisation by central differences passes
     * rounding on, 1e-16 / HS_ROD_H_REL, and the stiff hook's rates magnify it) */
    double floor_hook = 0;
    for (int k = 2; k < 4; k++) {
        hs_rates r;
        lab_result l, l2;
        double Q[9], Q2[9];
        const double x[3] = {0.3, -0.2, 5};
        lab_orientation(0.3, 0.8, 0.4, Q);
        lab_orientation(-0.2, 2.5, -1.0, Q2);
        if (hs_dynamics_rates(df, &hooks[k], &r, &err) ||
            lab_solve(s, steps, x, Q, hooks[k].n, hooks[k].m, hooks[k].phi, 0, &l) ||
            lab_solve(s, steps, x, Q2, hooks[k].n, hooks[k].m, hooks[k].phi, 0, &l2)) {
            printf("error in free space\n");
            return 1;
        }
        errs e = compare(df, &hooks[k], &r, &l);
        hs_rates self = r; /* l2 in the production's form, for compare() */
        lab_as_rates(&l2, &self);
        errs f = compare(df, &hooks[k], &self, &l);
        floor_hook = fmax(floor_hook, fmax(f.hook, f.M));
        printf("free space, %s: the lab solve against itself turned: U %.1e, Omega %.1e, hook %.1e, omega_M %.1e\n",
               names[k], f.U, f.W, f.hook, f.M);
        hs_test(worst(e) < 1e-8, "free space, %s, tilted and rolled: U %.1e, Omega %.1e, hook %.1e, omega_M %.1e",
                names[k], e.U, e.W, e.hook, e.M);
    }

    /* the steady shape with the flagellum attached rigidly (lab_solve_frozen, which
     * bench_pitch_origin uses) moves as the coupled swimmer at its steady state */
    {
        lab_result l, lf;
        double Q[9];
        const double x[3] = {0.3, -0.2, 5};
        lab_orientation(0.3, 0.8, 0.4, Q);
        if (lab_solve(s, steps, x, Q, st.h.n, st.h.m, st.h.phi, 0, &l) ||
            lab_solve_frozen(s, steps, x, Q, st.h.n, st.h.m, st.h.phi, 0, &lf)) {
            printf("error in the frozen solve\n");
            return 1;
        }
        double dU[3];
        hs_v3_sub(dU, lf.U, l.U);
        double e = hs_v3_norm(dU) / hs_v3_norm(l.U);
        hs_test(e < 1e-6 && fabs(lf.omega_M - l.omega_M) < 1e-6 * fabs(l.omega_M),
                "free space, steady hook: frozen (flagellum attached rigidly) = coupled: U %.1e, omega_M %.1e", e,
                fabs(lf.omega_M - l.omega_M) / fabs(l.omega_M));
    }

    /* poses: height, e^B_z, azimuth, roll of the body; hook states: the steady one at two
     * phases and bent ones */
    const struct { double h, ez, az, roll; } poses[] = {
        {1.0, 0.0, 0.0, 0.0},   {0.9, -0.03, 0.0, 0.0},  {1.0, -0.08, 1.1, 0.0}, {1.2, -0.12, -2.3, 0.7},
        {1.5, -0.12, 0.5, 2.0}, {1.0, 0.05, 3.0, -1.2},  {0.9, 0.02, -0.6, 0.3},
    };
    const int np = sizeof poses / sizeof poses[0];
    double w_full = 0, w_held = 0, w_gmres = 0, w_UW = 0, w_labfd = 0, wall_effect = INFINITY;
    int cases = 0;
    double t0 = (double)clock() / CLOCKS_PER_SEC;
    for (int ip = 0; ip < np; ip++)
        for (int k = 0; k < 4; k++) {
            if ((ip + k) % 2 && k < 2) continue; /* the steady hook at every other pose */
            const hs_hook_state *h = &hooks[k];
            double Q[9];
            const double x[3] = {0.7 * ip - 1.0, 0.4 * k, poses[ip].h};
            lab_orientation(poses[ip].ez, poses[ip].az, poses[ip].roll, Q);
            hs_hook_pose pose;
            if (hs_dynamics_pose(d, h, &pose, NULL, &err)) return 1;
            double gap = hs_dynamics_wall_gap(d, x, Q, &pose);
            if (!(gap > 0.02)) {
                printf("h %.2f, e^B_z %+.2f, %s: through the wall (gap %.3f), skipped\n", poses[ip].h, poses[ip].ez,
                       names[k], gap);
                continue;
            }
            hs_rates full, held, gm, fr;
            lab_result l;
            if (lab_solve(s, steps, x, Q, h->n, h->m, h->phi, LAB_IMAGE_ALL, &l)) {
                printf("error in the lab-frame solve\n");
                return 1;
            }
            hs_dynamics_set_solver(d, HS_SOLVER_DIRECT);
            if (hs_dynamics_set_wall_pose(d, x, Q, h, &err) || hs_dynamics_rates(d, h, &full, &err) ||
                hs_dynamics_hold_geometry(d, h, &err) || hs_dynamics_rates(d, h, &held, &err)) {
                printf("error: %s\n", err.msg);
                return 1;
            }
            hs_dynamics_set_solver(d, HS_SOLVER_GMRES);
            hs_dynamics_renew_solver(d);
            if (hs_dynamics_set_wall_pose(d, x, Q, h, &err) || hs_dynamics_hold_geometry(d, h, &err) ||
                hs_dynamics_rates(d, h, &gm, &err) || hs_dynamics_rates(df, h, &fr, &err)) {
                printf("error: %s\n", err.msg);
                return 1;
            }
            lab_result ll; /* the rod's response differenced along the lab's axes instead */
            lab_rod_in_lab = 1;
            int bad = lab_solve(s, steps, x, Q, h->n, h->m, h->phi, LAB_IMAGE_ALL, &ll);
            lab_rod_in_lab = 0;
            if (bad) return 1;
            hs_rates lr = full;
            lab_as_rates(&ll, &lr);
            w_labfd = fmax(w_labfd, worst(compare(d, h, &lr, &l)));
            errs ef = compare(d, h, &full, &l), eh = compare(d, h, &held, &l), eg = compare(d, h, &gm, &l);
            errs ew = compare(d, h, &fr, &l);
            printf("h %.2f, e^B_z %+.2f, az %+.1f, %-15s gap %.3f: full U %.1e W %.1e hook %.1e wM %.1e | held "
                   "%.1e | gmres %.1e | wall's effect %.2f\n",
                   poses[ip].h, poses[ip].ez, poses[ip].az, names[k], gap, ef.U, ef.W, ef.hook, ef.M, worst(eh),
                   worst(eg), worst(ew));
            w_full = fmax(w_full, worst(ef));
            w_UW = fmax(w_UW, fmax(fmax(ef.U, ef.W), fmax(fmax(eh.U, eh.W), fmax(eg.U, eg.W))));
            w_held = fmax(w_held, worst(eh));
            w_gmres = fmax(w_gmres, worst(eg));
            wall_effect = fmin(wall_effect, worst(ew));
            cases++;
        }
    double t1 = (double)clock() / CLOCKS_PER_SEC;
    printf("%d cases, %.1f s of CPU\n", cases, t1 - t0);
    hs_test(cases >= 14, "poses and hook states compared: %d", cases);
    printf("the lab solve's floor (itself at two orientations, free space): %.2e in the hook rates and omega_M\n",
           floor_hook);
    printf("the rod's response differenced along the lab's axes moves the lab solve by %.2e (central "
           "differences are not covariant)\n", w_labfd);
    hs_test(w_UW < 1e-9, "U^B and Omega^B of all three paths = the lab-frame solve: %.2e", w_UW);
    hs_test(w_full < 1e-8, "set_wall_pose + rates = the lab-frame solve: worst relative difference %.2e", w_full);
    hs_test(w_held < 1e-8, "the held geometry (LU) = the lab-frame solve: %.2e", w_held);
    hs_test(w_gmres < 1e-8, "the held geometry (GMRES) = the lab-frame solve: %.2e", w_gmres);
    hs_test(wall_effect > 1e-3, "the wall changes every case's rates (least change %.2e): the test sees it",
            wall_effect);
    hs_dynamics_free(d);
    hs_dynamics_free(df);
    hs_swimmer_free(s);
    return hs_test_summary();
}

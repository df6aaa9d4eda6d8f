/* The surface velocity of export.h against the dynamics' own rates: at a bent hook state,
 * with the rates of hs_dynamics_rates (U, Omega, omega_M, ndot, mdot) handed to the
 * exporter as a trajectory row would, every flagellum node moves at dynamics.h's
 * kinematics u = U + (Omega + omega_M e^B) x x + dX + dTheta x (x - x^T) (the far end's
 * rates hook_dX, hook_dTheta, which the exporter never sees: it differentiates the pose;
 * measured 2.1e-8 of |U| + 3(|Omega| + omega_M), the error of the rod's linearisation
 * itself (rod.h: 1e-8), the same for the exporter's delta from 1e-4 to 1e-2 of its own);
 * body nodes at U + Omega x x; the hook's first ring turns with the rotor and its last
 * with the flagellum; the points are the BEM nodes, posed, in the dynamics' order. */
#include "hookswim/export.h"
#include "hookswim/vec3.h"
#include "test_swimmer.h"
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

int main(void)
{
    hs_swimmer *s;
    hs_dynamics *d, *dw;
    if (test_swimmer(HS_HOOK_KIRCHHOFF, 300, &s, &d, &dw)) return 1;
    hs_error err;
    const hs_hook_state h = {{0.04, -0.02, -0.3}, {0.12, 0.05, -1}, 0.4}; /* bent, off balance */
    hs_rates r;
    hs_hook_pose pose;
    hs_export *x = NULL;
    if (hs_dynamics_rates(d, &h, &r, &err) || hs_dynamics_pose(d, &h, &pose, NULL, &err) ||
        hs_export_create(d, &x, &err)) {
        printf("error: %s\n", err.msg);
        return 1;
    }
    /* a placed state: x^B and a turned body; rates in the lab frame as trajectory.csv has them */
    hs_export_state st = {.t = 1, .x = {0.3, -0.2, 2.5}, .h = h, .omega_M = r.omega_M};
    const double turn[3] = {0.3, -0.5, 0.8};
    hs_m3_rotation(st.Q, turn);
    hs_m3_apply(st.U, st.Q, r.U);
    hs_m3_apply(st.Omega, st.Q, r.Omega);
    for (int k = 0; k < 3; k++) {
        st.ndot[k] = r.ndot[k];
        st.mdot[k] = r.mdot[k];
    }
    const double *p, *u;
    if (hs_export_surfaces(x, &st, &p, &u, &err)) {
        printf("error: %s\n", err.msg);
        return 1;
    }
    int np, nt, nbem;
    hs_export_counts(x, &np, &nt, &nbem);
    int nb = s->body.n_nodes, nf = s->flag.n_nodes;
    hs_test(nbem == nb + nf && np == nbem + HS_EXPORT_HOOK_SIDES * HS_EXPORT_HOOK_RINGS + 2,
            "%d points: %d BEM nodes (%d body, %d flagellum) and the hook tube", np, nbem, nb, nf);
    double hook_scale = 0, scale = hs_v3_norm(r.U) + 3 * (hs_v3_norm(r.Omega) + fabs(r.omega_M));
    for (int k = 0; k < 3; k++) hook_scale += fabs(r.hook_dX[k]) + 3 * fabs(r.hook_dTheta[k]);
    printf("rates: |U| = %.4g, |Omega| = %.4g, omega_M = %.4g; hook |dX| = %.3g, |dTheta| = %.3g\n",
           hs_v3_norm(r.U), hs_v3_norm(r.Omega), r.omega_M, hs_v3_norm(r.hook_dX), hs_v3_norm(r.hook_dTheta));
    hs_test(hook_scale > 1e-3 * scale, "the hook's own rates are not negligible (%.3g of %.3g)", hook_scale, scale);
    const double eB[3] = {1, 0, 0};
    double wb[3], wrot[3]; /* body frame: Omega, Omega + omega_M e^B */
    hs_v3_copy(wb, r.Omega);
    hs_v3_copy(wrot, r.Omega);
    hs_v3_axpy(wrot, r.omega_M, eB);
    double e_pos = 0, e_body = 0, e_flag = 0, e_flag_rigid = 0;
    for (int i = 0; i < nb + nf; i++) {
        double b[3], want[3], got[3], c[3], lab[3];
        if (i < nb) {
            hs_v3_copy(b, s->body.x + 3 * i);
            hs_v3_cross(want, wb, b);
            hs_v3_add(want, want, r.U);
        } else {
            hs_m3_apply(b, pose.R, s->flag.x + 3 * (i - nb));
            hs_v3_add(b, b, pose.t);
            double rel[3], rigid[3];
            hs_v3_cross(want, wrot, b);
            hs_v3_add(want, want, r.U);
            hs_v3_copy(rigid, want);
            hs_v3_add(want, want, r.hook_dX);
            hs_v3_sub(rel, b, pose.XT);
            hs_v3_cross(c, r.hook_dTheta, rel);
            hs_v3_add(want, want, c);
            hs_m3_apply_t(got, st.Q, u + 3 * i);
            e_flag_rigid = fmax(e_flag_rigid, hs_v3_dist(got, rigid) / scale);
        }
        hs_m3_apply(lab, st.Q, b);
        hs_v3_add(lab, lab, st.x);
        e_pos = fmax(e_pos, hs_v3_dist(lab, p + 3 * i));
        hs_m3_apply_t(got, st.Q, u + 3 * i); /* back to the body frame */
        double e = hs_v3_dist(got, want) / scale;
        if (i < nb) e_body = fmax(e_body, e);
        else e_flag = fmax(e_flag, e);
    }
    hs_test(e_pos < 1e-13, "points: the BEM nodes posed, x^B + Q x (worst %.2e abar)", e_pos);
    hs_test(e_body < 1e-14, "body: U + Omega x x (worst %.2e of |U| + 3(|Omega| + omega_M))", e_body);
    hs_test(e_flag < 1e-7, "flagellum: U + (Omega + omega_M e^B) x x + dX + dTheta x (x - x^T) from the pose's "
            "difference (worst %.2e; without the hook's rates it would be off by %.2e)", e_flag, e_flag_rigid);
    hs_test(e_flag_rigid > 1e3 * e_flag, "the check sees the hook's rates (%.2e against %.2e)", e_flag_rigid, e_flag);
    /* the hook's ends: its first ring turns with the rotor, its last with the flagellum */
    int h0 = nb + nf, last = h0 + (HS_EXPORT_HOOK_RINGS - 1) * HS_EXPORT_HOOK_SIDES;
    double e0 = 0, e1 = 0;
    for (int k = 0; k < HS_EXPORT_HOOK_SIDES; k++) {
        double b[3], want[3], got[3], c[3], rel[3];
        hs_m3_apply_t(b, st.Q, p + 3 * (h0 + k)); /* from x^B, body frame */
        hs_m3_apply_t(rel, st.Q, st.x);
        hs_v3_sub(b, b, rel);
        hs_v3_cross(want, wrot, b);
        hs_v3_add(want, want, r.U);
        hs_m3_apply_t(got, st.Q, u + 3 * (h0 + k));
        e0 = fmax(e0, hs_v3_dist(got, want) / scale);
        hs_m3_apply_t(b, st.Q, p + 3 * (last + k));
        hs_v3_sub(b, b, rel);
        hs_v3_cross(want, wrot, b);
        hs_v3_add(want, want, r.U);
        hs_v3_add(want, want, r.hook_dX);
        hs_v3_sub(rel, b, pose.XT);
        hs_v3_cross(c, r.hook_dTheta, rel);
        hs_v3_add(want, want, c);
        hs_m3_apply_t(rel, st.Q, st.x);
        hs_m3_apply_t(got, st.Q, u + 3 * (last + k));
        e1 = fmax(e1, hs_v3_dist(got, want) / scale);
    }
    hs_test(e0 < 1e-12, "hook, first ring: turns with the rotor, U + (Omega + omega_M e^B) x x (worst %.2e)", e0);
    hs_test(e1 < 1e-7, "hook, last ring: moves with the flagellum (worst %.2e)", e1);
    hs_export_free(x);
    hs_dynamics_free(d);
    hs_dynamics_free(dw);
    hs_swimmer_free(s);
    return hs_test_summary();
}

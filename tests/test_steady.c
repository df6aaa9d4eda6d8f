/* Steady states of the elastic hook: Newton converges; at the steady state the coupled
 * BEM-hook system agrees with the rigid-swimmer solve of the same geometry (the hook
 * rates vanish, so the flagellum turns rigidly with the motor); the rates do not depend
 * on the hook's phase; Gamma leaves the steady state unchanged; hs_steady_find (the
 * command's solve) at k^H = 3 lands on the old continuation's steady state and on plain
 * Newton's from another start; shape B's continuation passes the steep rise of psi* near
 * k^H = 2.2 (along the arclength). */
#include "hookswim/steady.h"
#include "hookswim/vec3.h"
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static hs_swimmer *make(double kH, double gamma, int nodes)
{
    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, 'A');
    p.hook_model = HS_HOOK_KIRCHHOFF;
    p.hook_stiffness = kH;
    p.hook_gamma = gamma;
    p.mesh_nodes = nodes;
    hs_swimmer *s = NULL;
    hs_error err;
    if (hs_swimmer_create(&p, &s, &err)) printf("error: %s\n", err.msg);
    return s;
}

/* The rigid-swimmer system on the posed geometry of a steady state. */
static void rigid_check(const hs_swimmer *s, const hs_steady *st)
{
    hs_mesh m = {0};
    hs_error err;
    hs_mesh flag = {0};
    hs_mesh_append(&m, &s->body, &err);
    hs_mesh_append(&flag, &s->flag, &err);
    hs_mesh_transform(&flag, 1, st->pose.R, st->pose.t);
    hs_mesh_append(&m, &flag, &err);
    const int n = 3 * m.n_nodes + 7;
    double *A = malloc(sizeof(double) * n * n), *x = malloc(sizeof(double) * n);
    hs_bem_opts o = hs_bem_opts_default();
    hs_rigid_state r = {0};
    if (hs_swimmer_rigid_assemble(s, &o, &m, A, x, &err) || hs_bem_solve(n, 1, A, n, x, n, &err))
        printf("error: %s\n", err.msg);
    hs_swimmer_rigid_unpack(x, m.n_nodes, &r);
    double du = 0, dw = 0;
    for (int a = 0; a < 3; a++) {
        du = fmax(du, fabs(r.U[a] - st->r.U[a]));
        dw = fmax(dw, fabs(r.Omega[a] - st->r.Omega[a]));
    }
    hs_test(du < 1e-6 * hs_v3_norm(r.U) && dw < 1e-6 * hs_v3_norm(r.Omega),
            "steady state = rigid swimmer of the same shape: |dU| %.1e, |dOmega| %.1e", du, dw);
    hs_test_rel(st->r.omega_M, r.omega_M, 1e-6, "steady omega_M against the rigid solve");
    free(A);
    free(x);
    hs_mesh_clear(&m);
    hs_mesh_clear(&flag);
}

/* Shape B from k^H = 2 to 2.5, where psi* rises steeply (0.28 to 0.62) near k^H = 2.2:
 * Newton's method at fixed k^H needs ever shorter steps there (at 550 nodes they were cut
 * below 0.004 at 2.21 and the continuation failed), so hs_steady_continue goes on along the
 * arclength.  200 nodes, so that it takes seconds: the result is the steady state that the
 * earlier continuation in k^H alone reached from k^H = 1 in 270 iterations (psi* =
 * 0.62044), stable, and plain Newton from 1 % off returns to it. */
static void shape_b_steep(void)
{
    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, 'B');
    p.hook_model = HS_HOOK_KIRCHHOFF;
    p.hook_stiffness = 2;
    p.mesh_nodes = 200;
    hs_swimmer *s = NULL;
    hs_dynamics *d = NULL;
    hs_error err;
    hs_bem_opts o = hs_bem_opts_default();
    if (hs_swimmer_create(&p, &s, &err) || hs_dynamics_create(s, &o, &d, &err)) {
        hs_test(0, "shape B at 200 nodes: %s", err.msg);
        return;
    }
    double k2;
    hs_hook_state near, g = hs_steady_guess(&p, 2, &k2, &near);
    hs_steady st, pn;
    int newton = 0;
    hs_status rc = hs_steady_continue(d, p.hook_gamma, p.hook_length, 2.5, 2, &near, &st, &newton, &err);
    printf("shape B k^H = 2 -> 2.5: psi* = %.8f, Lambda = %.4f, %d iterations, %d solves, %d points along the "
           "arclength, residual %.1e\n", st.psi_star, st.Lambda, newton, st.evaluations, st.arclength, st.residual);
    hs_test(rc == HS_OK && st.converged, "shape B: the continuation reaches k^H = 2.5 (%s)", rc ? err.msg : "ok");
    hs_test(st.arclength > 0, "shape B: it went along the arclength (%d points)", st.arclength);
    hs_test(fabs(st.psi_star - 0.62044) < 2e-5, "shape B k^H = 2.5: psi* %.6f against the continuation in k^H "
            "alone (0.62044)", st.psi_star);
    hs_test(st.Lambda < 0, "shape B k^H = 2.5 is stable: Lambda = %.3f < 0", st.Lambda);
    g = st.h;
    for (int a = 0; a < 3; a++) g.n[a] *= 1.01;
    g.m[0] *= 0.99;
    g.m[1] *= 1.01;
    hs_steady_opts so = hs_steady_opts_default();
    rc = hs_steady_solve(d, &g, &so, &pn, &err);
    hs_test(rc == HS_OK && pn.converged, "shape B k^H = 2.5: plain Newton from 1 %% off converges");
    hs_test_rel(pn.psi_star, st.psi_star, 1e-6, "shape B k^H = 2.5: psi* against plain Newton");
    hs_dynamics_free(d);
    hs_swimmer_free(s);
}

int main(void)
{
    const int nodes = 550;
    hs_error err;
    hs_swimmer *s = make(1.0, 1.0, nodes);
    hs_dynamics *d = NULL;
    hs_bem_opts o = hs_bem_opts_default();
    if (!s || hs_dynamics_create(s, &o, &d, &err)) {
        printf("error: %s\n", err.msg);
        return 1;
    }
    /* rates in the hook frame do not depend on the hook's phase */
    hs_hook_state h = {{0.1, 0.2, -0.1}, {0.5, -0.2, -1.0}, 0.0}, h2 = h;
    h2.phi = 1.3;
    hs_rates r1, r2;
    hs_dynamics_rates(d, &h, &r1, &err);
    hs_dynamics_rates(d, &h2, &r2, &err);
    double dn = 0;
    for (int a = 0; a < 3; a++) dn = fmax(dn, fabs(r1.ndot[a] - r2.ndot[a]) / hs_v3_norm(r1.ndot));
    /* the discretised body is only nearly axisymmetric: the phase may matter no more than
     * the discretisation does, measured by the change under refinement (measured: ndot
     * 3e-4, omega_M 1.2e-4 at 550 nodes; 1.5e-3 at 300) */
    hs_swimmer *sf = make(1.0, 1.0, 2 * nodes);
    hs_dynamics *df = NULL;
    hs_rates rf;
    if (!sf || hs_dynamics_create(sf, &o, &df, &err) || hs_dynamics_rates(df, &h, &rf, &err))
        printf("error: %s\n", err.msg);
    double dref = 0;
    for (int a = 0; a < 3; a++) dref = fmax(dref, fabs(r1.ndot[a] - rf.ndot[a]) / hs_v3_norm(r1.ndot));
    double wref = fabs(rf.omega_M - r1.omega_M) / fabs(r1.omega_M);
    hs_dynamics_free(df);
    hs_swimmer_free(sf);
    hs_test(dn < dref, "hook rates: phase dependence %.1e below the refinement change %.1e", dn, dref);
    double dw = fabs(r2.omega_M - r1.omega_M) / fabs(r1.omega_M);
    hs_test(dw < wref, "omega_M: phase dependence %.1e below the refinement change %.1e", dw, wref);

    hs_steady st;
    hs_steady_opts so = hs_steady_opts_default();
    hs_hook_state guess = {{0.2, 0.25, -0.15}, {0.6, -0.25, -1}, 0}; /* 10-30 % off */
    hs_status rc = hs_steady_solve(d, &guess, &so, &st, &err);
    printf("k^H = 1: psi* = %.5f, U* = %.5f, Lambda = %.4f, %d iterations, %d solves, residual %.1e\n",
           st.psi_star, st.U_star, st.Lambda, st.iterations, st.evaluations, st.residual);
    hs_test(rc == HS_OK && st.converged, "Newton converges at k^H = 1 (%s)", rc ? err.msg : "ok");
    hs_test(st.Lambda < 0, "k^H = 1 is stable: Lambda = %.3f < 0", st.Lambda);
    hs_test(fabs(st.h.m[2] + 1.0) < 1e-15, "motor condition m3 = -tau^M exact");
    rigid_check(s, &st);

    /* Gamma: the paper finds no more than 0.002 % change from 0.5 to 32 (measured here:
     * 8e-6 in psi*, 1.3e-5 in U* from 1 to 32) */
    const double gammas[2] = {4, 32};
    for (int k = 0; k < 2; k++) {
        hs_swimmer *sg = make(1.0, gammas[k], nodes);
        hs_dynamics *dg = NULL;
        hs_steady sg_st;
        if (!sg || hs_dynamics_create(sg, &o, &dg, &err) || hs_steady_solve(dg, &st.h, &so, &sg_st, &err))
            printf("error: %s\n", err.msg);
        char what[96];
        snprintf(what, sizeof what, "psi* at Gamma = %g against Gamma = 1", gammas[k]);
        hs_test_rel(sg_st.psi_star, st.psi_star, 2e-5, what);
        snprintf(what, sizeof what, "U* at Gamma = %g against Gamma = 1", gammas[k]);
        hs_test_rel(sg_st.U_star, st.U_star, 2e-5, what);
        hs_dynamics_free(dg);
        hs_swimmer_free(sg);
    }
    /* hs_steady_find at k^H = 3 (what `hookswim steady --set hook.stiffness=3` runs) lands
     * on the steady state of the old continuation from k^H = 1 in steps of at most 0.1
     * (measured with it: psi* = 0.70771537, U* = -0.26856588, Lambda = -11.818253; 478
     * Newton iterations, 12.5 min) and on that of plain Newton from another start (the
     * kept state at k^H = 3 with n^B, m_1, m_2 2 % off; from the kept states interpolated at
     * k^H = 2.7 it did not converge in 40 iterations: the basin is narrow up here). */
    hs_swimmer_params p3 = s->p;
    p3.hook_stiffness = 3;
    hs_steady f3, n3;
    int newton = 0;
    rc = hs_dynamics_set_hook(d, p3.hook_length, 3, p3.hook_gamma, &err);
    if (!rc) rc = hs_steady_find(d, &p3, &f3, &newton, &err);
    printf("find k^H = 3: psi* = %.8f, U* = %.8f, Lambda = %.6f, %d iterations, %d solves\n", f3.psi_star,
           f3.U_star, f3.Lambda, newton, f3.evaluations);
    hs_test(rc == HS_OK && f3.converged, "hs_steady_find converges at k^H = 3 (%s)", rc ? err.msg : "ok");
    hs_test_rel(f3.psi_star, 0.70771537, 1e-6, "find k^H = 3: psi* against the old continuation");
    hs_test_rel(f3.U_star, -0.26856588, 1e-6, "find k^H = 3: U* against the old continuation");
    hs_test_rel(f3.Lambda, -11.818253, 1e-5, "find k^H = 3: Lambda against the old continuation");
    double kn;
    hs_hook_state near, g3 = hs_steady_guess(&p3, 3, &kn, &near);
    for (int a = 0; a < 3; a++) g3.n[a] *= 1.02;
    g3.m[0] *= 0.98;
    g3.m[1] *= 1.02;
    rc = hs_steady_solve(d, &g3, &so, &n3, &err);
    printf("Newton k^H = 3 from 2 %% off: psi* = %.8f, U* = %.8f, %d iterations\n", n3.psi_star, n3.U_star,
           n3.iterations);
    hs_test(rc == HS_OK && n3.converged, "plain Newton converges at k^H = 3 from 2 %% off");
    hs_test_rel(f3.psi_star, n3.psi_star, 1e-6, "find k^H = 3: psi* against plain Newton");
    hs_test_rel(f3.U_star, n3.U_star, 1e-6, "find k^H = 3: U* against plain Newton");
    hs_dynamics_free(d);
    hs_swimmer_free(s);
    shape_b_steep();
    return hs_test_summary();
}

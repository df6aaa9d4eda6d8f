/* The rigid-hook swimmer: U_star converged under mesh refinement, independent of the
 * helix phase (axisymmetric body), the motor condition met, force- and torque-free. */
#include "hookswim/swimmer.h"
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static hs_rigid_state solve_hand(int nodes, double phase, char shape, int hand)
{
    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, shape);
    p.hook_model = HS_HOOK_RIGID;
    p.mesh_nodes = nodes;
    p.flag_phase = phase;
    p.flag_hand = hand;
    hs_swimmer *s = NULL;
    hs_error err;
    hs_rigid_state r = {0};
    hs_bem_opts o = hs_bem_opts_default();
    if (hs_swimmer_create(&p, &s, &err) || hs_swimmer_rigid_solve(s, &o, &r, &err)) {
        printf("error: %s\n", err.msg);
        r.U_star = NAN;
    }
    hs_swimmer_free(s);
    return r;
}

static hs_rigid_state solve(int nodes, double phase, char shape)
{
    return solve_hand(nodes, phase, shape, -1);
}

/* Residuals of the balance equations, recomputed from the tractions. */
static void balances(void)
{
    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, 'A');
    p.hook_model = HS_HOOK_RIGID;
    hs_swimmer *s;
    hs_error err;
    hs_mesh m = {0};
    if (hs_swimmer_create(&p, &s, &err) || hs_swimmer_rigid_mesh(s, &m, &err)) {
        hs_test(0, "build the swimmer: %s", err.msg);
        return;
    }
    const int N = m.n_nodes, n = 3 * N + 7;
    double *A = malloc(sizeof(double) * n * n), *x = malloc(sizeof(double) * n);
    double *w = malloc(sizeof(double) * N), *mom = malloc(sizeof(double) * 3 * N);
    hs_bem_opts o = hs_bem_opts_default();
    hs_test(!hs_swimmer_rigid_assemble(s, &o, &m, A, x, &err) && !hs_bem_solve(n, 1, A, n, x, n, &err),
            "assemble and solve the rigid-hook system");
    hs_mesh_node_weights(&m, w, mom, NULL);
    double F[3] = {0, 0, 0}, T[3] = {0, 0, 0}, Tflag = 0, Fscale = 0;
    for (int j = 0; j < N; j++) {
        const double *q = x + 3 * j, *mj = mom + 3 * j;
        double t[3] = {mj[1] * q[2] - mj[2] * q[1], mj[2] * q[0] - mj[0] * q[2], mj[0] * q[1] - mj[1] * q[0]};
        for (int a = 0; a < 3; a++) {
            F[a] += w[j] * q[a];
            T[a] += t[a];
        }
        if (m.node_part[j] == 1) {
            Tflag += t[0];
            Fscale += fabs(w[j] * q[0]);
        }
    }
    hs_test_abs(Tflag, p.motor_torque, 1e-10, "motor torque on the flagellum along e^B");
    hs_test(fabs(F[0]) + fabs(F[1]) + fabs(F[2]) < 1e-10 * Fscale, "swimmer force-free (%.1e)",
            fabs(F[0]) + fabs(F[1]) + fabs(F[2]));
    hs_test(fabs(T[0]) + fabs(T[1]) + fabs(T[2]) < 1e-10, "swimmer torque-free (%.1e)",
            fabs(T[0]) + fabs(T[1]) + fabs(T[2]));
    free(A); free(x); free(w); free(mom);
    hs_mesh_clear(&m);
    hs_swimmer_free(s);
}

int main(void)
{
    hs_rigid_state r0 = solve(550, 0.0, 'A'), r1 = solve(1100, 0.0, 'A');
    printf("U_star: %.7f (%d nodes), %.7f (%d nodes)\n", r0.U_star, r0.nodes, r1.U_star, r1.nodes);
    hs_test(r0.U_star < 0, "shape A swims body first (U_star = %.5f < 0)", r0.U_star);
    hs_test_rel(r0.U_star, r1.U_star, 1e-2, "U_star at the default mesh against 2x the nodes");
    hs_test_rel(r0.omega_M, r1.omega_M, 1e-2, "omega_M at the default mesh against 2x the nodes");
    const double phases[2] = {1.0, 2.5};
    for (int k = 0; k < 2; k++) {
        hs_rigid_state rp = solve(550, phases[k], 'A');
        char what[96];
        snprintf(what, sizeof what, "U_star independent of the helix phase (%.1f rad)", phases[k]);
        hs_test_rel(rp.U_star, r0.U_star, 1e-4, what);
    }
    /* The mirror image (z -> -z) of the left-handed swimmer is right-handed and driven
     * by -tau^M along e^B; by linearity in tau^M the right-handed swimmer driven by
     * +tau^M swims the other way at the same speed, with the same motor rate.  The two
     * meshes are not exact mirror images (tube ring frames, body lattice), so they agree
     * to the discretisation error (measured 8e-4 in U_star, 6e-5 in omega_M). */
    hs_rigid_state rr = solve_hand(550, 0.0, 'A', +1);
    hs_test_rel(rr.U_star, -r0.U_star, 2e-3, "right-handed helix: U_star reversed");
    hs_test_rel(rr.omega_M, r0.omega_M, 2e-4, "right-handed helix: same omega_M");
    hs_rigid_state rb = solve(550, 0.0, 'B');
    hs_test(rb.U_star < 0 && rb.nodes > 500, "shape B swims body first (U_star = %.5f)", rb.U_star);
    balances();
    return hs_test_summary();
}

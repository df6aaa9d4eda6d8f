/* Error-controlled time steps (stepper.h, opts.adaptive).
 * 1. Free space from the steady hook: the steady state is still a fixed point: the hook
 *    stays as close to it as with fixed steps of 0.005 tau (the discretised body's small
 *    departure from axial symmetry makes it wobble with the motor's phase; the body's
 *    precession at the motor's rate sets the step).
 * 2. Above the wall (k^H = 1, from 1.2 abar, 300 nodes): tightening rtol by 4 changes h and
 *    psi at t = 1 tau by less than the sum of the coarser run's local tolerances (a weak
 *    bound: what the estimator promises if errors do not grow), and the number of steps
 *    grows by about 4^(1/3) (the estimate is third order in dt, as a second-order scheme's
 *    local error is: a wrong order would change the ratio).
 * 3. A step that cannot meet the tolerance is rejected and retried shorter.
 * 4. Free space from a straight hook, out of balance (its tension relaxes within about
 *    1e-10 tau): the run starts (the untested start step and the first step's twice-filtered
 *    estimate, stepper.h; before them the first step's estimate did not fall with dt and the
 *    run stopped at t = 0) and psi at t = 0.1 tau is as near fixed steps of dt/8 as fixed
 *    steps of dt are. */
#include "hookswim/steady.h"
#include "hookswim/stepper.h"
#include "test_util.h"
#include "test_swimmer.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct trace {
    double dt_min, dt_max, err_max, dev; /* dev: the hook's largest distance from z0 */
    const hs_dynamics *d;
    double z0[5];
} trace;

static int watch(const hs_state *s, void *user)
{
    trace *t = user;
    if (s->step > 0) {
        t->dt_min = fmin(t->dt_min, s->dt);
        t->dt_max = fmax(t->dt_max, s->dt);
        t->err_max = fmax(t->err_max, s->err);
    }
    const double z[5] = {s->h.n[0], s->h.n[1], s->h.n[2], s->h.m[0], s->h.m[1]};
    double sc[5];
    hs_dynamics_scales(t->d, t->z0, sc);
    for (int k = 0; k < 5; k++) t->dev = fmax(t->dev, fabs(z[k] - t->z0[k]) / sc[k]);
    return 0;
}

static int run(hs_dynamics *d, const double x0[3], const hs_hook_state *h, const hs_stepper_opts *o, hs_state *s,
               trace *t)
{
    hs_error err;
    const double Q0[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    *t = (trace){INFINITY, 0, 0, 0, d, {h->n[0], h->n[1], h->n[2], h->m[0], h->m[1]}};
    if (hs_state_init(d, x0, Q0, h, s, &err) || hs_run(d, s, o, watch, t, &err)) {
        printf("error: %s\n", err.msg);
        return 1;
    }
    return 0;
}

int main(void)
{
    hs_error err;
    hs_swimmer *s;
    hs_dynamics *d, *dw;
    if (test_swimmer(HS_HOOK_KIRCHHOFF, 300, &s, &d, &dw)) return 1;
    hs_dynamics_set_solver(d, HS_SOLVER_GMRES);
    hs_dynamics_set_solver(dw, HS_SOLVER_GMRES);
    hs_steady ss;
    hs_steady_opts sto = hs_steady_opts_default();
    hs_hook_state guess = hs_steady_default_guess();
    if (hs_steady_solve(d, &guess, &sto, &ss, &err)) {
        printf("error: %s\n", err.msg);
        return 1;
    }
    /* 1. the free steady state */
    hs_stepper_opts so = hs_stepper_opts_default();
    so.adaptive = 1;
    so.rtol = 1e-4;
    so.atol = 1e-6;
    so.dt_max = 0.05;
    so.duration = 1.0;
    hs_state st, sf;
    trace tr, tf;
    const double origin[3] = {0, 0, 0};
    if (run(d, origin, &ss.h, &so, &st, &tr)) return 1;
    hs_stepper_opts fo = hs_stepper_opts_default();
    fo.dt = 0.005;
    fo.duration = so.duration;
    if (run(d, origin, &ss.h, &fo, &sf, &tf)) return 1;
    hs_test(tr.dev < 1e-3 && tr.dev < 1.5 * tf.dev + 1e-5,
            "free space: the steady hook stays steady under adaptive steps (within %.2e of its scale; fixed steps "
            "of 0.005: %.2e)", tr.dev, tf.dev);
    printf("free space: %d adaptive steps (%.2e to %.2e tau), %d fixed\n", st.step, tr.dt_min, tr.dt_max, sf.step);
    /* 2. above the wall: rtol and rtol / 4 */
    const double x0[3] = {0, 0, 1.2};
    hs_state a, b;
    trace ta, tb;
    so.dt_max = 0.05;
    so.rtol = 1e-3;
    if (run(dw, x0, &ss.h, &so, &a, &ta)) return 1;
    so.rtol = 2.5e-4;
    if (run(dw, x0, &ss.h, &so, &b, &tb)) return 1;
    const double dh = fabs(a.x[2] - b.x[2]), dpsi = fabs(a.pose.psi - b.pose.psi);
    const double budget = a.step * (1e-3 + so.atol); /* the coarse run's local tolerances, summed */
    printf("wall: rtol 1e-3: %d steps (%d rejected, dt %.2e to %.2e), h %.6f psi %.6f\n", a.step, a.rejected,
           ta.dt_min, ta.dt_max, a.x[2], a.pose.psi);
    printf("wall: rtol 2.5e-4: %d steps (%d rejected, dt %.2e to %.2e), h %.6f psi %.6f\n", b.step, b.rejected,
           tb.dt_min, tb.dt_max, b.x[2], b.pose.psi);
    hs_test(dh < budget && dpsi < budget,
            "wall: rtol / 4 changes h by %.2e and psi by %.2e at t = 1, below the summed tolerance %.2e", dh, dpsi,
            budget);
    const double ratio = (double)b.step / a.step;
    hs_test(ratio > 1.3 && ratio < 2.0, "wall: rtol / 4 takes %.2f times the steps (4^(1/3) = 1.59)", ratio);
    printf("wall: the largest accepted error %.2f and %.2f of the tolerance\n", ta.err_max, tb.err_max);
    /* 3. a first step far too long is rejected, not taken */
    so.rtol = 1e-4;
    so.dt = 0.1;
    so.duration = 0.1;
    hs_state c;
    trace tc;
    if (run(dw, x0, &ss.h, &so, &c, &tc)) return 1;
    hs_test(c.rejected > 0 && tc.dt_max < 0.1 && tc.err_max <= 1,
            "wall: a first step of 0.1 tau is rejected (%d rejections) and the steps taken meet the tolerance "
            "(longest %.2e)", c.rejected, tc.dt_max);
    /* 4. from a straight hook */
    hs_swimmer_params pa; /* initial.hook = straight (run_dir.c): no loads but the motor's torque */
    hs_swimmer_params_preset(&pa, 'A');
    const hs_hook_state straight = {{0, 0, 0}, {1e-3, 0, -pa.motor_torque}, 0};
    so = hs_stepper_opts_default();
    so.adaptive = 1;
    so.rtol = 1e-4;
    so.dt = 0.00125;
    so.duration = 0.1;
    hs_state e, f1, f8;
    trace te, t1, t8;
    if (run(d, origin, &straight, &so, &e, &te)) return 1;
    fo.dt = 0.00125;
    fo.duration = so.duration;
    if (run(d, origin, &straight, &fo, &f1, &t1)) return 1;
    fo.dt = 0.00125 / 8;
    if (run(d, origin, &straight, &fo, &f8, &t8)) return 1;
    const double ea = fabs(e.pose.psi - f8.pose.psi), ef = fabs(f1.pose.psi - f8.pose.psi);
    printf("straight hook: %d adaptive steps (%d rejected), psi %.6f; fixed dt %.5f (%d steps) %.6f, dt/8 %.6f\n",
           e.step, e.rejected, e.pose.psi, 0.00125, f1.step, f1.pose.psi, f8.pose.psi);
    hs_test(fabs(e.t - so.duration) < 1e-12 && te.err_max <= 1 && ea < ef,
            "free space from a straight hook: adaptive steps reach t = %g (every step within the tolerance) with psi "
            "%.2e from fixed steps of dt/8, fixed steps of dt %.2e", e.t, ea, ef);
    hs_dynamics_free(d);
    hs_dynamics_free(dw);
    hs_swimmer_free(s);
    return hs_test_summary();
}

/* stepper.c - time stepping of the swimmer: implicit for the elastic hook, a
 * predictor-corrector for the pose above a wall. */
#include "hookswim/stepper.h"

#include "hookswim/vec3.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

hs_stepper_opts hs_stepper_opts_default(void)
{
    return (hs_stepper_opts){.dt = 0.005, .duration = 1.0, .tol = 1e-5, .max_newton = 12,
                              .scheme = HS_SCHEME_BDF2};
}

hs_status hs_state_init(hs_dynamics *d, const double x0[3], const double Q0[9],
                        const hs_hook_state *h, hs_state *s, hs_error *err)
{
    memset(s, 0, sizeof *s);
    hs_v3_copy(s->x, x0);
    memcpy(s->Q, Q0, sizeof s->Q);
    s->h = *h;
    s->h.m[2] = -hs_dynamics_swimmer(d)->p.motor_torque;
    hs_status st = hs_dynamics_set_wall_pose(d, s->x, s->Q, &s->h, err);
    if (!st) st = hs_dynamics_rates(d, &s->h, &s->r, err);
    if (!st) st = hs_dynamics_pose(d, &s->h, &s->pose, NULL, err);
    return st;
}

hs_status hs_state_check(const hs_dynamics *d, const hs_state *s, hs_error *err)
{
    const double tau = hs_dynamics_swimmer(d)->p.motor_torque;
    if (!(fabs(s->h.m[2] + tau) <= 1e-12 * tau))
        return hs_error_set(err, HS_EINPUT, "the hook's m_3 = %.17g, not -tau^M = %.17g as in every state", s->h.m[2],
                            -tau);
    if (hs_dynamics_wall(d) && !(s->x[2] > 0))
        return hs_error_set(err, HS_EINPUT, "x^B at height %g: not above the wall", s->x[2]);
    return HS_OK;
}

static void rates5(const hs_rates *r, double f[5])
{
    f[0] = r->ndot[0]; f[1] = r->ndot[1]; f[2] = r->ndot[2];
    f[3] = r->mdot[0]; f[4] = r->mdot[1];
}

/* HS_GEOMETRY_CORRECTED: at most this many placings of the geometry per step. */
#define GEOMETRY_MAX_PLACINGS 4

/* How a step treats the five hook unknowns. */
enum { STEP_PAPER, STEP_EULER, STEP_BDF2 };

/* The implicit residual of a step.  STEP_PAPER: backward Euler for n, G = z - z0 -
 * dt f(z), and the trapezoidal rule for m_1, m_2, G = z - z0 - dt (f0 + f(z))/2.
 * STEP_EULER: backward Euler for all five.  STEP_BDF2 (zp the state one step back, same
 * dt): G = z - (4 z0 - zp)/3 - (2/3) dt f(z) for all five. */
static void residual(const double z[5], const double z0[5], const double zp[5], int mode,
                     const double f0[5], const double f[5], double dt, double G[5])
{
    for (int k = 0; k < 5; k++) {
        if (mode == STEP_BDF2) G[k] = z[k] - (4 * z0[k] - zp[k]) / 3 - (2.0 / 3.0) * dt * f[k];
        else if (k < 3 || mode == STEP_EULER) G[k] = z[k] - z0[k] - dt * f[k];
        else G[k] = z[k] - z0[k] - 0.5 * dt * (f0[k] + f[k]);
    }
}

/* The factor of dt df/dz in the Newton matrix of component k. */
static double implicit_weight(int k, int mode)
{
    if (mode == STEP_BDF2) return 2.0 / 3.0;
    return (k < 3 || mode == STEP_EULER) ? 1.0 : 0.5;
}

static hs_status eval(hs_dynamics *d, const double z[5], double phi, hs_rates *r, hs_error *err)
{
    hs_hook_state h = {{z[0], z[1], z[2]}, {z[3], z[4], -hs_dynamics_swimmer(d)->p.motor_torque}, phi};
    return hs_dynamics_rates(d, &h, r, err);
}

/* df/dz by central differences (row-major 5 x 5). */
static hs_status rate_jacobian(hs_dynamics *d, const double z[5], double phi, double J[25], hs_error *err)
{
    double sc[5];
    hs_dynamics_scales(d, z, sc);
    for (int c = 0; c < 5; c++) {
        double zp[5], zm[5], fp[5], fm[5];
        hs_rates r;
        memcpy(zp, z, sizeof zp);
        memcpy(zm, z, sizeof zm);
        double h = 1e-4 * sc[c];
        zp[c] += h;
        zm[c] -= h;
        hs_status st = eval(d, zp, phi, &r, err);
        if (st) return st;
        rates5(&r, fp);
        if ((st = eval(d, zm, phi, &r, err))) return st;
        rates5(&r, fm);
        for (int k = 0; k < 5; k++) J[5 * k + c] = (fp[k] - fm[k]) / (2 * h);
    }
    return HS_OK;
}

/* Q <- Q R[w] (w a body-frame rotation vector) */
static void rotate_body(double Q[9], const double w[3])
{
    double R[9];
    hs_m3_rotation(R, w);
    hs_m3_mul(Q, Q, R);
}

/* The pose at t + dt by Adams-Bashforth 2 (Euler without a step before). */
static void predict_pose(const hs_state *s, double dt, double x[3], double Q[9])
{
    const hs_stepper_memory *M = &s->mem;
    double u0[3], u[3], w[3];
    hs_m3_apply(u0, s->Q, s->r.U);
    double c = M->have_vprev ? 0.5 * dt / M->dt_vprev : 0;
    for (int a = 0; a < 3; a++) {
        u[a] = u0[a] + c * (u0[a] - M->u_prev[a]);
        w[a] = dt * (s->r.Omega[a] + c * (s->r.Omega[a] - M->W_prev[a]));
        x[a] = s->x[a] + dt * u[a];
    }
    memcpy(Q, s->Q, sizeof(double) * 9);
    rotate_body(Q, w);
}

static hs_status run_steps(hs_dynamics *d, hs_state *s, const hs_stepper_opts *o, hs_observer obs,
                           void *user, hs_error *err);

hs_status hs_run(hs_dynamics *d, hs_state *s, const hs_stepper_opts *o, hs_observer obs,
                 void *user, hs_error *err)
{
    hs_status st = run_steps(d, s, o, obs, user, err);
    hs_dynamics_release_geometry(d); /* later calls get the rates of their own geometry */
    return st;
}

static hs_status run_steps(hs_dynamics *d, hs_state *s, const hs_stepper_opts *o, hs_observer obs,
                           void *user, hs_error *err)
{
    hs_stepper_memory *M = &s->mem;
    double *J = M->J;
    const int nz = hs_dynamics_hook_unknowns(d);
    const double tau = hs_dynamics_swimmer(d)->p.motor_torque;
    /* the step: o->dt, cut by 4 where Newton fails, doubled back after */
    M->h = M->h > 0 ? fmin(M->h, o->dt) : o->dt;
    if (s->step == 0 && obs && obs(s, user)) return HS_OK;
    while (s->t < o->duration - 1e-12 * o->duration) {
        double dt = fmin(M->h, o->duration - s->t);
        if (fabs(o->duration - s->t - M->h) <= 1e-9 * M->h)
            dt = M->h; /* the last step, t off by rounding: the same step (BDF2 goes on), so that
                        * a run continued past its old end matches one run straight through */
        else if (o->duration - s->t - dt < 0.01 * dt)
            dt = o->duration - s->t; /* no sliver at the end */
        const double z0[5] = {s->h.n[0], s->h.n[1], s->h.n[2], s->h.m[0], s->h.m[1]};
        /* the step before was this long: BDF2 applies, and the history goes on */
        const int same_dt = M->have_prev && fabs(M->dtprev - dt) <= 1e-12 * dt;
        double f0[5], z[5], f[5], G[5], sc[5];
        rates5(&s->r, f0);
        /* Newton from z0 (an explicit predictor is unstable for the stiff hook).  phi is
         * held at its explicit prediction during the iteration: the rates depend on it
         * only through the discretised body's small departure from axial symmetry (and,
         * near a wall, through the flagellum's phase, set with the pose below). */
        double zl[5]; /* the linear extrapolation: where the wall's image part is placed */
        memcpy(zl, z0, sizeof zl);
        if (M->have_prev) /* on the slow manifold the hook state is smooth: extrapolate */
            for (int k = 0; k < 5; k++) zl[k] = z0[k] + (z0[k] - M->zprev[k]) * dt / M->dtprev;
        memcpy(z, zl, sizeof z);
        if (same_dt && M->n_hist == 3)
            for (int k = 0; k < 5; k++) /* four states one step apart: cubic */
                z[k] = 4 * z0[k] - 6 * M->zprev[k] + 4 * M->zprev2[k] - M->zprev3[k];
        const double phi = s->h.phi + dt * s->r.omega_M;
        const int mode = o->scheme == HS_SCHEME_EULER      ? STEP_PAPER
                         : o->scheme == HS_SCHEME_BACKWARD ? STEP_EULER
                         : same_dt ? STEP_BDF2 : STEP_EULER;
        hs_dynamics_renew_solver(d); /* each step factorises once, whatever came before */
        if (hs_dynamics_wall(d)) { /* the image part at the predicted end of the step */
            double xp[3], Qp[9];
            predict_pose(s, dt, xp, Qp);
            const hs_hook_state hp = {{zl[0], zl[1], zl[2]}, {zl[3], zl[4], -tau}, phi};
            hs_status st = hs_dynamics_set_wall_pose(d, xp, Qp, &hp, err);
            if (st == HS_EWALL && dt > 1e-3 * o->dt) { /* predicted through the wall: a shorter step */
                M->have_prev = 0;
                M->h = dt / 4;
                s->cuts++;
                M->have_jacobian = 0;
                continue;
            }
            if (st) return st;
        }
        const int held = nz && o->geometry != HS_GEOMETRY_IMPLICIT;
        const int passes = held ? (o->geometry == HS_GEOMETRY_CORRECTED ? GEOMETRY_MAX_PLACINGS : 1) : 1;
        hs_rates r = s->r;
        int it = 0, converged = 0, fresh = 0, newton = 0;
        double zg[5] = {0, 0, 0, 0, 0}, off_before = 0; /* where the geometry was placed; see below */
        for (int pass = 0; pass < passes; pass++) {
            if (held) { /* the flagellum placed at the prediction, then at Newton's answer */
                memcpy(zg, z, sizeof zg);
                const hs_hook_state hp = {{z[0], z[1], z[2]}, {z[3], z[4], -tau}, phi};
                hs_status st = hs_dynamics_hold_geometry(d, &hp, err);
                if (st) return st;
            }
            it = converged = 0;
            hs_status st0 = eval(d, z, phi, &r, err);
            if (st0) return st0;
            if (nz == 0) converged = it = 1; /* the rigid hook: no hook unknowns */
            for (; !converged && it < o->max_newton; it++) {
                hs_status st = HS_OK;
                rates5(&r, f);
                residual(z, z0, M->zprev, mode, f0, f, dt, G);
                if (!M->have_jacobian || (it >= 8 && !fresh)) { /* slow convergence: renew J */
                    if ((st = rate_jacobian(d, z, phi, J, err))) return st;
                    M->have_jacobian = 1;
                    fresh = 1;
                    s->jacobians++;
                }
                double A[25], dz[5];
                lapack_int ipiv[5];
                for (int k = 0; k < 5; k++)
                    for (int c = 0; c < 5; c++)
                        A[5 * k + c] = (k == c) - dt * implicit_weight(k, mode) * J[5 * k + c];
                for (int k = 0; k < 5; k++) dz[k] = -G[k];
                if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, 5, 1, A, 5, ipiv, dz, 1))
                    return hs_error_set(err, HS_ESING, "stepper: singular Newton matrix at t = %g", s->t);
                hs_dynamics_scales(d, z, sc);
                double upd = 0;
                for (int k = 0; k < 5; k++) upd = fmax(upd, fabs(dz[k]) / sc[k]);
                /* damping: a far start (a hook out of its quasi-static balance) makes the
                 * linear model poor; accept a step only where the hook is valid and the
                 * residual falls, halving it otherwise */
                double gn = 0;
                for (int k = 0; k < 5; k++) gn += (G[k] / sc[k]) * (G[k] / sc[k]);
                double lam = upd > 0.2 ? 0.2 / upd : 1.0;
                const int small = upd < o->tol; /* the full Newton update is below the tolerance */
                int ok = 0;
                for (int ls = 0; ls < 12 && !ok; ls++, lam *= 0.5) {
                    double zt[5], ft[5], Gt[5];
                    hs_rates rt;
                    hs_error e2;
                    for (int k = 0; k < 5; k++) zt[k] = z[k] + lam * dz[k];
                    if (eval(d, zt, phi, &rt, &e2)) continue;
                    rates5(&rt, ft);
                    residual(zt, z0, M->zprev, mode, f0, ft, dt, Gt);
                    double gt = 0;
                    for (int k = 0; k < 5; k++) gt += (Gt[k] / sc[k]) * (Gt[k] / sc[k]);
                    if (gt < gn || small) {
                        /* Broyden's update of the rate Jacobian from the secant just taken */
                        double dzz = 0, sdz[5], res5[5];
                        for (int k = 0; k < 5; k++) {
                            sdz[k] = (zt[k] - z[k]) / sc[k];
                            dzz += sdz[k] * sdz[k];
                        }
                        for (int k = 0; k < 5; k++) {
                            res5[k] = ft[k] - f[k];
                            for (int c = 0; c < 5; c++) res5[k] -= J[5 * k + c] * (zt[c] - z[c]);
                        }
                        if (dzz > 0)
                            for (int k = 0; k < 5; k++)
                                for (int c = 0; c < 5; c++) J[5 * k + c] += res5[k] * sdz[c] / (dzz * sc[c]);
                        memcpy(z, zt, sizeof z);
                        r = rt;
                        ok = 1;
                        fresh = 0; /* the Jacobian is now from another point */
                    }
                }
                if (!ok) {
                    if (!fresh) { /* an old Jacobian may be the cause: renew it and retry */
                        if ((st = rate_jacobian(d, z, phi, J, err))) return st;
                        fresh = 1;
                        s->jacobians++;
                        continue;
                    }
                    break;
                }
                if (small) { /* converged: the last full update was below the tolerance */
                    converged = 1;
                    it++;
                    break;
                }
            }
            newton += it;
            if (!converged) break;
            if (held) {
                /* off: how far from the answer the geometry was placed (at a steady state the
                 * prediction is the answer: one placing); the placings contract (by about 10 per
                 * placing at dt = 0.005), by off / off_before as measured from the second placing
                 * on (it moved the geometry by off_before), so the next answer would move by
                 * about off^2 / off_before: stop when that, or off itself, is below the
                 * tolerance */
                hs_dynamics_scales(d, z, sc);
                double off = 0;
                for (int k = 0; k < 5; k++) off = fmax(off, fabs(z[k] - zg[k]) / sc[k]);
                if (off < o->tol || (pass > 0 && off * off < o->tol * off_before)) break;
                off_before = off;
            }
        }
        it = newton;
        if (!converged) {
            if (M->have_prev) { /* first retry without the extrapolation */
                M->have_prev = 0;
                continue;
            }
            if (dt > 1e-6 * o->dt) {
                M->h = dt / 4;
                s->cuts++;
                M->have_jacobian = 0;
                continue;
            }
            return hs_error_set(err, HS_EMAXITER,
                                "stepper: Newton did not converge at t = %g even with dt = %g: the hook "
                                "state is out of the model's reach (unstable hook?)", s->t, dt);
        }
        if (M->h < o->dt) M->h = fmin(2 * M->h, o->dt);
        hs_status st;
        /* the body: trapezoidal in the lab frame for x^B, body-frame rotation for Q */
        double w[3], u0[3], u1[3], Qn[9];
        for (int a = 0; a < 3; a++) w[a] = 0.5 * dt * (s->r.Omega[a] + r.Omega[a]);
        memcpy(Qn, s->Q, sizeof Qn);
        rotate_body(Qn, w);
        hs_m3_apply(u0, s->Q, s->r.U);
        hs_m3_apply(u1, Qn, r.U);
        for (int a = 0; a < 3; a++) s->x[a] += 0.5 * dt * (u0[a] + u1[a]);
        memcpy(s->Q, Qn, sizeof Qn);
        if (same_dt) { /* one more state dt apart */
            memcpy(M->zprev3, M->zprev2, sizeof M->zprev3);
            memcpy(M->zprev2, M->zprev, sizeof M->zprev2);
            M->n_hist = M->n_hist < 3 ? M->n_hist + 1 : 3;
        } else
            M->n_hist = 1;
        memcpy(M->zprev, z0, sizeof M->zprev);
        M->dtprev = dt;
        M->have_prev = 1;
        hs_v3_copy(M->u_prev, u0);
        hs_v3_copy(M->W_prev, s->r.Omega);
        M->dt_vprev = dt;
        M->have_vprev = 1;
        if (nz) {
            s->h.n[0] = z[0]; s->h.n[1] = z[1]; s->h.n[2] = z[2];
            s->h.m[0] = z[3]; s->h.m[1] = z[4];
        }
        s->h.phi += 0.5 * dt * (s->r.omega_M + r.omega_M);
        s->roll += 0.5 * dt * (s->r.omega_M + s->r.Omega[0] + r.omega_M + r.Omega[0]);
        s->r = r;
        s->t += dt;
        s->step++;
        s->newton = it;
        s->dt = dt;
        if ((st = hs_dynamics_pose(d, &s->h, &s->pose, NULL, err))) return st;
        if (obs && obs(s, user)) return HS_OK;
    }
    return HS_OK;
}

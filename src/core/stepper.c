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
                              .scheme = HS_SCHEME_BDF2, .ramp = 0};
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
enum { STEP_PAPER, STEP_EULER, STEP_BDF2, STEP_BDF3 };

/* The implicit residual of a step.  STEP_PAPER: backward Euler for n, G = z - z0 -
 * dt f(z), and the trapezoidal rule for m_1, m_2, G = z - z0 - dt (f0 + f(z))/2.
 * STEP_EULER: backward Euler for all five.  STEP_BDF2, variable-step BDF2 with w = dt over
 * the step before (zp the state one step back):
 *     G = z - ((w + 1)^2 z0 - w^2 zp)/(2w + 1) - dt (w + 1)/(2w + 1) f(z),
 * for w = 1 the constant-step z - (4 z0 - zp)/3 - (2/3) dt f(z) (the same numbers). */
static void residual(const double z[5], const double z0[5], const double zp[5], const double zpp[5], int mode,
                     double w, const double f0[5], const double f[5], double dt, double G[5])
{
    const double a0 = (w + 1) * (w + 1), ap = w * w, den = 2 * w + 1, b = (w + 1) / (2 * w + 1);
    for (int k = 0; k < 5; k++) {
        if (mode == STEP_BDF3) G[k] = z[k] - (18 * z0[k] - 9 * zp[k] + 2 * zpp[k]) / 11 - 6.0 / 11 * dt * f[k];
        else if (mode == STEP_BDF2) G[k] = z[k] - (a0 * z0[k] - ap * zp[k]) / den - b * dt * f[k];
        else if (k < 3 || mode == STEP_EULER) G[k] = z[k] - z0[k] - dt * f[k];
        else G[k] = z[k] - z0[k] - 0.5 * dt * (f0[k] + f[k]);
    }
}

/* The factor of dt df/dz in the Newton matrix of component k. */
static double implicit_weight(int k, int mode, double w)
{
    if (mode == STEP_BDF3) return 6.0 / 11;
    if (mode == STEP_BDF2) return (w + 1) / (2 * w + 1);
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

/* What one step solves for: the residual's data (residual above). */
typedef struct step_rule {
    int mode;      /* STEP_PAPER, STEP_EULER, STEP_BDF2 */
    double w;      /* STEP_BDF2: dt over the step before */
    double dt;
    double z0[5];  /* the hook state at the step's start */
    double zp[5];  /* one step back (STEP_BDF2) */
    double zpp[5]; /* two steps back (STEP_BDF3) */
    double f0[5];  /* the rates at the start */
} step_rule;

/* The pose and phase at a step's end (correct_pose below). */
typedef struct pose_end {
    double x[3], Q[9], phi, roll, u0[3];
} pose_end;
static void correct_pose(const hs_state *s, int third, const hs_rates *r, double dt, pose_end *e);

/* Newton's method for the step's hook state, starting from z (overwritten with the answer,
 * and r with its rates), the geometry placed as o->geometry says (stepper.h): a held
 * geometry is placed at the start, then again at Newton's answer until that settles.
 * *converged is 0 when Newton did not get there (the caller shortens the step);
 * *newton counts the iterations. */
static hs_status solve_hook(hs_dynamics *d, hs_state *s, const hs_stepper_opts *o, const step_rule *q,
                            double phi, double z[5], hs_rates *r, int *newton, int *converged, hs_error *err)
{
    hs_stepper_memory *M = &s->mem;
    double *J = M->J;
    const int nz = hs_dynamics_hook_unknowns(d);
    const double tau = hs_dynamics_swimmer(d)->p.motor_torque, dt = q->dt;
    const int held = nz && o->geometry != HS_GEOMETRY_IMPLICIT;
    const int passes = held ? (o->geometry == HS_GEOMETRY_CORRECTED ? GEOMETRY_MAX_PLACINGS : 1) : 1;
    int it = 0, fresh = 0;
    double zg[5] = {0, 0, 0, 0, 0}, off_before = 0, f[5], G[5], sc[5]; /* zg: where the geometry was placed */
    *newton = *converged = 0;
    for (int pass = 0; pass < passes; pass++) {
        if (held) { /* the flagellum placed at the prediction, then at Newton's answer */
            memcpy(zg, z, sizeof zg);
            const hs_hook_state hp = {{z[0], z[1], z[2]}, {z[3], z[4], -tau}, phi};
            hs_status st;
            if (o->wall_image == HS_WALL_IMAGE_PLACING && hs_dynamics_wall(d)) {
                /* the image part for this placing's own pose: the predicted one at the first,
                 * then the pose corrected from the last answer's rates (stepper.h) */
                pose_end e;
                if (pass == 0) predict_pose(s, dt, e.x, e.Q);
                else correct_pose(s, o->scheme == HS_SCHEME_BDF3, r, dt, &e);
                if ((st = hs_dynamics_set_wall_pose(d, e.x, e.Q, &hp, err))) return st;
            }
            if ((st = hs_dynamics_hold_geometry(d, &hp, err))) return st;
        }
        it = *converged = 0;
        hs_status st0 = eval(d, z, phi, r, err);
        if (st0) return st0;
        if (nz == 0) *converged = it = 1; /* the rigid hook: no hook unknowns */
        for (; !*converged && it < o->max_newton; it++) {
            hs_status st = HS_OK;
            rates5(r, f);
            residual(z, q->z0, q->zp, q->zpp, q->mode, q->w, q->f0, f, dt, G);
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
                    A[5 * k + c] = (k == c) - dt * implicit_weight(k, q->mode, q->w) * J[5 * k + c];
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
                residual(zt, q->z0, q->zp, q->zpp, q->mode, q->w, q->f0, ft, dt, Gt);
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
                    memcpy(z, zt, sizeof zt);
                    *r = rt;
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
                *converged = 1;
                it++;
                break;
            }
        }
        *newton += it;
        if (!*converged) return HS_OK;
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
    return HS_OK;
}

/* The corrected pose and phase at the step's end: the trapezoidal rule for x^B in the lab
 * frame, the body-frame rotation for Q, the trapezoidal rule for phi and the roll; with
 * `third` (and the rates one step back) Adams-Moulton 3 for all of them (stepper.h). */
static void correct_pose(const hs_state *s, int third, const hs_rates *r, double dt, pose_end *e)
{
    const hs_stepper_memory *M = &s->mem;
    double w[3], u1[3];
    hs_m3_apply(e->u0, s->Q, s->r.U);
    if (third && M->have_vprev) {
        /* Adams-Moulton 3 through the rates at t_{n-1}, t_n, t_{n+1} (steps k, h): weights
         * h(2h + 3k)/(6(h + k)), h(h + 3k)/(6k), -h^3/(6k(h + k)); for the rotation the
         * Magnus term (h^2/12) Omega_n x Omega_{n+1} too, so that Q is third order as well */
        const double h = dt, k = M->dt_vprev;
        const double a1 = h * (2 * h + 3 * k) / (6 * (h + k)), a0 = h * (h + 3 * k) / (6 * k),
                     am = -h * h * h / (6 * k * (h + k));
        double cr[3];
        hs_v3_cross(cr, s->r.Omega, r->Omega);
        for (int a = 0; a < 3; a++)
            w[a] = a1 * r->Omega[a] + a0 * s->r.Omega[a] + am * M->W_prev[a] + h * h / 12 * cr[a];
        memcpy(e->Q, s->Q, sizeof e->Q);
        rotate_body(e->Q, w);
        hs_m3_apply(u1, e->Q, r->U);
        for (int a = 0; a < 3; a++) e->x[a] = s->x[a] + a1 * u1[a] + a0 * e->u0[a] + am * M->u_prev[a];
        e->phi = s->h.phi + a1 * r->omega_M + a0 * s->r.omega_M + am * M->omega_prev;
        e->roll = s->roll + a1 * (r->omega_M + r->Omega[0]) + a0 * (s->r.omega_M + s->r.Omega[0]) +
                  am * (M->omega_prev + M->W_prev[0]);
        return;
    }
    for (int a = 0; a < 3; a++) w[a] = 0.5 * dt * (s->r.Omega[a] + r->Omega[a]);
    memcpy(e->Q, s->Q, sizeof e->Q);
    rotate_body(e->Q, w);
    hs_m3_apply(u1, e->Q, r->U);
    for (int a = 0; a < 3; a++) e->x[a] = s->x[a] + 0.5 * dt * (e->u0[a] + u1[a]);
    e->phi = s->h.phi + 0.5 * dt * (s->r.omega_M + r->omega_M);
    e->roll = s->roll + 0.5 * dt * (s->r.omega_M + s->r.Omega[0] + r->omega_M + r->Omega[0]);
}

/* An accepted step of length dt to hook state z with rates r and the pose e: the state and
 * the loop's memory move on. */
static void accept_step(hs_state *s, int nz, const double z0[5], double dt, int same_dt, const double z[5],
                        const hs_rates *r, const pose_end *e, int newton)
{
    hs_stepper_memory *M = &s->mem;
    if (same_dt) { /* one more state dt apart */
        memcpy(M->zprev3, M->zprev2, sizeof M->zprev3);
        memcpy(M->zprev2, M->zprev, sizeof M->zprev2);
        M->n_hist = M->n_hist < 3 ? M->n_hist + 1 : 3;
    } else
        M->n_hist = 1;
    memcpy(M->zprev, z0, sizeof M->zprev);
    M->dtprev = dt;
    M->have_prev = 1;
    hs_v3_copy(M->u_prev, e->u0);
    hs_v3_copy(M->W_prev, s->r.Omega);
    M->omega_prev = s->r.omega_M;
    M->dt_vprev = dt;
    M->have_vprev = 1;
    if (nz) {
        s->h.n[0] = z[0]; s->h.n[1] = z[1]; s->h.n[2] = z[2];
        s->h.m[0] = z[3]; s->h.m[1] = z[4];
    }
    hs_v3_copy(s->x, e->x);
    memcpy(s->Q, e->Q, sizeof s->Q);
    s->h.phi = e->phi;
    s->roll = e->roll;
    s->r = *r;
    s->t += dt;
    s->step++;
    s->newton = newton;
    s->dt = dt;
}


static hs_status run_fixed(hs_dynamics *d, hs_state *s, const hs_stepper_opts *o, hs_observer obs,
                           void *user, hs_error *err);
static hs_status run_adaptive(hs_dynamics *d, hs_state *s, const hs_stepper_opts *o, hs_observer obs,
                              void *user, hs_error *err);

hs_status hs_run(hs_dynamics *d, hs_state *s, const hs_stepper_opts *o, hs_observer obs,
                 void *user, hs_error *err)
{
    hs_status st = o->adaptive ? run_adaptive(d, s, o, obs, user, err) : run_fixed(d, s, o, obs, user, err);
    hs_dynamics_release_geometry(d); /* later calls get the rates of their own geometry */
    return st;
}

/* Sets the wall's image part at the pose predicted for the step's end (hook state zl,
 * phase phi).  *through: the prediction reached through the wall (the caller shortens the
 * step). */
static hs_status place_image(hs_dynamics *d, const hs_state *s, double dt, const double zl[5], double phi,
                             int *through, hs_error *err)
{
    *through = 0;
    if (!hs_dynamics_wall(d)) return HS_OK;
    const double tau = hs_dynamics_swimmer(d)->p.motor_torque;
    double xp[3], Qp[9];
    predict_pose(s, dt, xp, Qp);
    const hs_hook_state hp = {{zl[0], zl[1], zl[2]}, {zl[3], zl[4], -tau}, phi};
    hs_status st = hs_dynamics_set_wall_pose(d, xp, Qp, &hp, err);
    if (st == HS_EWALL) *through = 1;
    return st;
}

/* The ramp's step after n steps (stepper.h, "The start"): dt/2^ramp for the first 2m
 * steps (m = HS_STEPPER_RAMP_REPEATS), then doubled after every m, dt from step m (ramp + 1)
 * on, at t = m dt. */
static double ramp_step(const hs_stepper_opts *o, int n)
{
    const int m = HS_STEPPER_RAMP_REPEATS, level = n < 2 * m ? 0 : n / m - 1;
    return level >= o->ramp ? o->dt : ldexp(o->dt, level - o->ramp);
}

static hs_status run_fixed(hs_dynamics *d, hs_state *s, const hs_stepper_opts *o, hs_observer obs,
                           void *user, hs_error *err)
{
    hs_stepper_memory *M = &s->mem;
    const int nz = hs_dynamics_hook_unknowns(d);
    /* the step: o->dt, cut by 4 where Newton fails, doubled back after; shorter in the
     * ramp at the start (stepper.h) */
    if (o->ramp < 0 || o->ramp > HS_STEPPER_MAX_RAMP)
        return hs_error_set(err, HS_EINPUT, "stepper: ramp = %d, not in 0..%d", o->ramp, HS_STEPPER_MAX_RAMP);
    const int third = o->scheme == HS_SCHEME_BDF3;
    M->h = M->h > 0 ? fmin(M->h, o->dt) : o->dt;
    if (s->step == 0 && obs && obs(s, user)) return HS_OK;
    while (s->t < o->duration - 1e-12 * o->duration) {
        double dt = fmin(M->h, o->duration - s->t);
        if (o->ramp > 0 && !s->cuts) dt = fmin(dt, ramp_step(o, s->step));
        if (fabs(o->duration - s->t - M->h) <= 1e-9 * M->h)
            dt = M->h; /* the last step, t off by rounding: the same step (BDF2 goes on), so that
                        * a run continued past its old end matches one run straight through */
        else if (o->duration - s->t - dt < 0.01 * dt)
            dt = o->duration - s->t; /* no sliver at the end */
        step_rule q = {.dt = dt, .w = 1};
        const double z0[5] = {s->h.n[0], s->h.n[1], s->h.n[2], s->h.m[0], s->h.m[1]};
        memcpy(q.z0, z0, sizeof z0);
        memcpy(q.zp, M->zprev, sizeof q.zp);
        /* the step before was this long: BDF2 applies, and the history goes on */
        const int same_dt = M->have_prev && fabs(M->dtprev - dt) <= 1e-12 * dt;
        double z[5];
        rates5(&s->r, q.f0);
        /* Newton from z0 (an explicit predictor is unstable for the stiff hook).  phi is
         * held at its explicit prediction during the iteration: the rates depend on it
         * only through the discretised body's small departure from axial symmetry (and,
         * near a wall, through the flagellum's phase, set with the pose below). */
        double zl[5]; /* the extrapolated hook state: where the wall's image part is placed */
        memcpy(zl, z0, sizeof zl);
        if (third && same_dt && M->n_hist >= 2) /* three states one step apart: quadratic */
            for (int k = 0; k < 5; k++) zl[k] = 3 * z0[k] - 3 * M->zprev[k] + M->zprev2[k];
        else if (M->have_prev) /* on the slow manifold the hook state is smooth: extrapolate */
            for (int k = 0; k < 5; k++) zl[k] = z0[k] + (z0[k] - M->zprev[k]) * dt / M->dtprev;
        memcpy(z, zl, sizeof z);
        if (same_dt && M->n_hist == 3)
            for (int k = 0; k < 5; k++) /* four states one step apart: cubic */
                z[k] = 4 * z0[k] - 6 * M->zprev[k] + 4 * M->zprev2[k] - M->zprev3[k];
        double phi = s->h.phi + dt * s->r.omega_M;
        if (third && M->have_vprev) /* Adams-Bashforth 2 */
            phi += 0.5 * dt * dt / M->dt_vprev * (s->r.omega_M - M->omega_prev);
        /* third order: BDF3 with two states before, variable-step BDF2 where the step doubled */
        const int doubled = third && M->have_prev && fabs(dt - 2 * M->dtprev) <= 1e-12 * dt;
        q.mode = o->scheme == HS_SCHEME_EULER      ? STEP_PAPER
                 : o->scheme == HS_SCHEME_BACKWARD ? STEP_EULER
                 : same_dt ? (third && M->n_hist >= 2 ? STEP_BDF3 : STEP_BDF2)
                 : doubled ? STEP_BDF2 : STEP_EULER;
        if (doubled) q.w = 2;
        memcpy(q.zpp, M->zprev2, sizeof q.zpp);
        hs_dynamics_renew_solver(d); /* each step factorises once, whatever came before */
        int through;
        hs_status st = place_image(d, s, dt, zl, phi, &through, err);
        if (through && dt > 1e-3 * o->dt) { /* predicted through the wall: a shorter step */
            M->have_prev = 0;
            M->h = dt / 4;
            s->cuts++;
            M->have_jacobian = 0;
            continue;
        }
        if (st) return st;
        hs_rates r = s->r;
        int it, converged;
        if ((st = solve_hook(d, s, o, &q, phi, z, &r, &it, &converged, err))) return st;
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
        pose_end e;
        correct_pose(s, third, &r, dt, &e);
        accept_step(s, nz, z0, dt, same_dt, z, &r, &e, it);
        if ((st = hs_dynamics_pose(d, &s->h, &s->pose, NULL, err))) return st;
        if (obs && obs(s, user)) return HS_OK;
    }
    return HS_OK;
}

/* The local error of an adaptive step, as a multiple of the tolerance (the largest over the
 * components; stepper.h): the hook's from the variable-step BDF2 corrector z against the
 * quadratic through z_{n-1}, z_n with the slope f_n there (Milne's device: the error is
 * (w + 1)/(3w + 2) times their difference, w = dt/dt_{n-1}), the pose's and phase's from
 * the trapezoidal corrector against the Adams-Bashforth 2 predictor (w/(3(w + 1)) times
 * the difference, w = dt/dt_{n-1}).  Without a step before, both are first order: half the
 * difference from Euler's predictor.  q is the step's rule, phip the phase it predicted. */
static double step_error(const hs_dynamics *d, const hs_state *s, const hs_stepper_opts *o, const step_rule *q,
                         double phip, const double z[5], const pose_end *e)
{
    const hs_stepper_memory *M = &s->mem;
    const int nz = hs_dynamics_hook_unknowns(d);
    const double dt = q->dt, *z0 = q->z0, *f0 = q->f0;
    double sc[5];
    hs_dynamics_scales(d, z, sc);
    double worst = 0, eh[5];
    const double tol1 = o->atol + o->rtol; /* components of size 1 */
    for (int k = 0; k < nz; k++) {
        double zh = z0[k] + dt * f0[k], F = 0.5;
        if (M->have_prev) {
            const double hp = M->dtprev, w = dt / hp;
            zh += dt * dt * (M->zprev[k] - z0[k] + hp * f0[k]) / (hp * hp);
            F = (w + 1) / (3 * w + 2);
        }
        eh[k] = F * (z[k] - zh);
    }
    if (nz) {
        /* the stiff modes: the predictor misses their fast decay, which the L-stable corrector
         * damps; filtered by the Newton matrix, (I - b dt J)^-1 e (Hairer and Wanner, IV.8),
         * the estimate keeps the smooth modes' error and drops the stiff ones' */
        const double b = implicit_weight(0, q->mode, q->w);
        double A[25];
        lapack_int ipiv[5];
        for (int k = 0; k < 5; k++)
            for (int c = 0; c < 5; c++) A[5 * k + c] = (k == c) - dt * b * M->J[5 * k + c];
        double e2[5];
        memcpy(e2, eh, sizeof e2);
        /* without a step before, filtered twice (Shampine's remedy for the first step,
         * Hairer and Wanner IV.8): a stiff mode out of balance at t_n, y' = lambda (y - y*),
         * gives the filtered difference (y_n - y*) (lambda dt)^2/(1 - lambda dt)^2, about
         * y_n - y*, where backward Euler's true error is (y_n - y*)/(1 - lambda dt) */
        if (!LAPACKE_dgesv(LAPACK_ROW_MAJOR, 5, 1, A, 5, ipiv, e2, 1) &&
            (M->have_prev || !LAPACKE_dgetrs(LAPACK_ROW_MAJOR, 'N', 5, 1, A, 5, ipiv, e2, 1)))
            memcpy(eh, e2, sizeof eh);
        for (int k = 0; k < 5; k++) worst = fmax(worst, fabs(eh[k]) / sc[k] / tol1);
    }
    double xp[3], Qp[9], F = 0.5;
    predict_pose(s, dt, xp, Qp);
    if (M->have_vprev) {
        const double w = dt / M->dt_vprev;
        F = w / (3 * (w + 1));
    }
    for (int a = 0; a < 3; a++) {
        worst = fmax(worst, F * fabs(e->x[a] - xp[a]) / tol1);
        for (int b = 0; b < 2; b++) /* e^B and e^perp */
            worst = fmax(worst, F * fabs(e->Q[3 * a + b] - Qp[3 * a + b]) / tol1);
    }
    worst = fmax(worst, F * fabs(e->phi - phip) / tol1);
    return worst;
}

static hs_status run_adaptive(hs_dynamics *d, hs_state *s, const hs_stepper_opts *o, hs_observer obs,
                              void *user, hs_error *err)
{
    hs_stepper_memory *M = &s->mem;
    const int nz = hs_dynamics_hook_unknowns(d);
    const double dt_max = o->dt_max > 0 ? o->dt_max : INFINITY, dt_min = 1e-6 * o->dt;
    if (o->scheme != HS_SCHEME_BDF2)
        return hs_error_set(err, HS_EINPUT, "stepper: adaptive steps need the bdf2 scheme");
    if (!(o->rtol >= 0) || !(o->atol >= 0) || !(o->rtol + o->atol > 0))
        return hs_error_set(err, HS_EINPUT, "stepper: adaptive steps need rtol, atol >= 0, not both 0");
    if (!(M->h > 0)) M->h = o->dt; /* the first step tried */
    if (s->step == 0 && obs && obs(s, user)) return HS_OK;
    int retried = 0; /* this step was rejected or cut: do not grow the next one */
    while (s->t < o->duration - 1e-12 * o->duration) {
        const double left = o->duration - s->t;
        /* the start (stepper.h): a first step of HS_STEPPER_START_FRACTION dt, backward
         * Euler, not tested, lets the hook's stiffest modes reach their balance */
        const int start = nz && s->step == 0 && !M->have_prev;
        double dt = fmin(M->h, dt_max);
        if (start) dt = fmin(HS_STEPPER_START_FRACTION * o->dt, fmin(dt, left));
        else if (left <= 1.01 * dt) dt = left; /* the last step */
        else if (left < 2 * dt) dt = 0.5 * left; /* two even ones rather than a sliver */
        step_rule q = {.dt = dt, .w = M->have_prev ? dt / M->dtprev : 1};
        const double z0[5] = {s->h.n[0], s->h.n[1], s->h.n[2], s->h.m[0], s->h.m[1]};
        memcpy(q.z0, z0, sizeof z0);
        memcpy(q.zp, M->zprev, sizeof q.zp);
        rates5(&s->r, q.f0);
        q.mode = M->have_prev ? STEP_BDF2 : STEP_EULER;
        double zl[5], z[5]; /* Newton starts from, and the image is placed at, the linear extrapolation */
        for (int k = 0; k < 5; k++) zl[k] = M->have_prev ? z0[k] + (z0[k] - M->zprev[k]) * q.w : z0[k];
        memcpy(z, zl, sizeof z);
        /* phi held at its Adams-Bashforth 2 prediction during Newton's iterations */
        const double c = M->have_vprev ? 0.5 * dt / M->dt_vprev : 0;
        const double phi = s->h.phi + dt * (s->r.omega_M + c * (s->r.omega_M - M->omega_prev));
        hs_dynamics_renew_solver(d);
        int through, it, converged;
        hs_status st = place_image(d, s, dt, zl, phi, &through, err);
        hs_rates r = s->r;
        if (!st) st = solve_hook(d, s, o, &q, phi, z, &r, &it, &converged, err);
        if ((through || (!st && !converged)) && dt > dt_min) { /* through the wall, or Newton failed */
            M->h = dt / 4;
            s->cuts++;
            M->have_jacobian = 0;
            retried = 1;
            continue;
        }
        if (st) return st;
        if (!converged)
            return hs_error_set(err, HS_EMAXITER,
                                "stepper: Newton did not converge at t = %g even with dt = %g: the hook "
                                "state is out of the model's reach (unstable hook?)", s->t, dt);
        pose_end e;
        correct_pose(s, 0, &r, dt, &e);
        if (start) { /* accepted as it is; the next step starts afresh: no history, and a
                      * Jacobian of the balanced state (Broyden's updates across the stiff
                      * relaxation leave one that stops Newton at its first guess) */
            accept_step(s, nz, z0, dt, 0, z, &r, &e, it);
            M->have_prev = M->have_vprev = M->have_jacobian = 0;
            if ((st = hs_dynamics_pose(d, &s->h, &s->pose, NULL, err))) return st;
            if (obs && obs(s, user)) return HS_OK;
            continue;
        }
        const double en = step_error(d, s, o, &q, phi, z, &e);
        const int order = M->have_prev && M->have_vprev ? 2 : 1;
        /* the next step from the error's power law (error ~ dt^(order + 1)), safety 0.9,
         * within 0.2 and 2 times this one (variable-step BDF2 is zero-stable for ratios
         * below 1 + sqrt 2) */
        double fac = 0.9 * pow(fmax(en, 1e-10), -1.0 / (order + 1));
        fac = fmin(2, fmax(0.2, fac));
        if (en > 1) { /* rejected */
            if (!(dt > dt_min))
                return hs_error_set(err, HS_EMAXITER,
                                    "stepper: at t = %g even a step of %g tau misses the tolerance (error %.3g times "
                                    "time.rtol + time.atol)", s->t, dt, en);
            M->h = dt * fmin(fac, 0.9);
            s->rejected++;
            retried = 1;
            continue;
        }
        const int same_dt = M->have_prev && fabs(M->dtprev - dt) <= 1e-12 * dt;
        accept_step(s, nz, z0, dt, same_dt, z, &r, &e, it);
        s->err = en;
        /* a dead band: the step grows only where the error allows 1.5 times longer (after a
         * step that was not retried), and shrinks by rejections.  Near a wall the motion is
         * periodic in the motor's phase, and so is the error: steps that followed it would
         * sample the revolution unevenly, and the trapezoidal rule, exact to high order for
         * a periodic integrand sampled evenly, would lose that (measured: the mean drift
         * towards the wall then erred 3.6 times more than fixed steps of the same mean
         * length). */
        if (fac >= 1.5 && !retried) M->h = fmin(dt * fac, dt_max);
        else M->h = fmin(M->h, dt_max); /* the same step (M->h: not the one cut to end the run) */
        retried = 0;
        if ((st = hs_dynamics_pose(d, &s->h, &s->pose, NULL, err))) return st;
        if (obs && obs(s, user)) return HS_OK;
    }
    return HS_OK;
}

/* steady.c - Newton's method for steady hook states, and their stability. */
#include "hookswim/steady.h"

#include "hookswim/vec3.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

hs_steady_opts hs_steady_opts_default(void)
{
    return (hs_steady_opts){.tol = 1e-7, .max_iter = 40, .fd_rel = 1e-4};
}

static void to_state(const double z[5], double m3, hs_hook_state *h)
{
    h->n[0] = z[0]; h->n[1] = z[1]; h->n[2] = z[2];
    h->m[0] = z[3]; h->m[1] = z[4]; h->m[2] = m3;
    h->phi = 0;
}

static void to_vec(const hs_rates *r, double F[5])
{
    F[0] = r->ndot[0]; F[1] = r->ndot[1]; F[2] = r->ndot[2];
    F[3] = r->mdot[0]; F[4] = r->mdot[1];
}

static hs_status eval(hs_dynamics *d, const double z[5], double m3, double F[5], hs_rates *r,
                      int *count, hs_error *err)
{
    hs_hook_state h;
    to_state(z, m3, &h);
    hs_status st = hs_dynamics_rates(d, &h, r, err);
    (*count)++;
    if (!st) to_vec(r, F);
    return st;
}

/* The merit function of the line search: the 2-norm of the load rates over their scales,
 * per motor radian (Newton's direction descends it). */
static double merit(const double F[5], const double sc[5], double omega_M)
{
    double f = 0;
    for (int k = 0; k < 5; k++) f += (F[k] / sc[k]) * (F[k] / sc[k]);
    return sqrt(f) / fabs(omega_M);
}

/* How fast the hook changes shape, per motor radian: the far end's velocity relative to
 * the hook's base over L^H and its spin, both over |omega_M|.  The convergence test:
 * the loads themselves are a poor measure, since the axial force of the nearly straight,
 * inextensible hook changes fast for a slight change of shape. */
static double shape_rate(const hs_rates *r, double L)
{
    return fmax(hs_v3_norm(r->hook_dX) / L, hs_v3_norm(r->hook_dTheta)) / fabs(r->omega_M);
}

/* Central differences, steps h_rel times the scales. */
static hs_status jacobian(hs_dynamics *d, const double z[5], double m3, const double sc[5],
                          double h_rel, double Jm[25], int *count, hs_error *err)
{
    for (int c = 0; c < 5; c++) {
        double zp[5], zm[5], Fp[5], Fm[5];
        hs_rates r;
        memcpy(zp, z, sizeof zp);
        memcpy(zm, z, sizeof zm);
        double h = h_rel * sc[c];
        zp[c] += h;
        zm[c] -= h;
        hs_status st = eval(d, zp, m3, Fp, &r, count, err);
        if (!st) st = eval(d, zm, m3, Fm, &r, count, err);
        if (st) return st;
        for (int k = 0; k < 5; k++) Jm[5 * k + c] = (Fp[k] - Fm[k]) / (2 * h); /* row-major */
    }
    return HS_OK;
}

/* Solves J dz = -F (J row-major). */
static int newton_step(const double J[25], const double F[5], double dz[5])
{
    double M[25];
    lapack_int ipiv[5];
    memcpy(M, J, sizeof M);
    for (int k = 0; k < 5; k++) dz[k] = -F[k];
    return LAPACKE_dgesv(LAPACK_ROW_MAJOR, 5, 1, M, 5, ipiv, dz, 1) != 0;
}

/* Broyden's update of J after the step dz changed F by dF, in the scaled unknowns z/sc:
 * J += (dF - J dz) (dz/sc^2)^T / |dz/sc|^2. */
static void broyden(double J[25], const double dz[5], const double dF[5], const double sc[5])
{
    double w[5], ww = 0;
    for (int c = 0; c < 5; c++) {
        w[c] = dz[c] / (sc[c] * sc[c]);
        ww += w[c] * dz[c];
    }
    if (!(ww > 0)) return;
    for (int k = 0; k < 5; k++) {
        double rk = dF[k];
        for (int c = 0; c < 5; c++) rk -= J[5 * k + c] * dz[c];
        for (int c = 0; c < 5; c++) J[5 * k + c] += rk * w[c] / ww;
    }
}

/* Newton's method at the hook of d from z (updated in place) to shape rate tol, at most
 * max_iter iterations.  J (in/out, *have_J says whether it holds one): with broyden the
 * Jacobian is kept and corrected by Broyden updates, and differenced afresh only when a
 * step makes no progress or the merit falls by less than half; without, it is differenced
 * at every iteration (plain Newton).  *r, *res: the rates and shape rate at the end. */
typedef struct newton_run {
    double J[25];
    int have_J, broyden;
    int iterations, evaluations;
    double res0, res; /* shape rate at the start and at the end */
    hs_rates r0, r;   /* rates at the start and at the end */
} newton_run;

static hs_status newton(hs_dynamics *d, double z[5], double m3, double tol, int max_iter, double fd_rel,
                        newton_run *nr, hs_error *err)
{
    double F[5], sc[5];
    const double L = hs_dynamics_hook_length(d);
    hs_status st = eval(d, z, m3, F, &nr->r, &nr->evaluations, err);
    if (st) return st;
    hs_dynamics_scales(d, z, sc);
    double res = shape_rate(&nr->r, L), mer = merit(F, sc, nr->r.omega_M);
    nr->res0 = res;
    nr->r0 = nr->r;
    int it = 0, steps = 0, fresh = 0;
    for (; it < max_iter && res >= tol; it++) {
        hs_dynamics_scales(d, z, sc);
        if (!nr->have_J || !nr->broyden) {
            if ((st = jacobian(d, z, m3, sc, fd_rel, nr->J, &nr->evaluations, err))) return st;
            nr->have_J = fresh = 1;
        }
        double dz[5];
        if (newton_step(nr->J, F, dz)) {
            if (!fresh) { /* a stale Jacobian: difference it again */
                nr->have_J = 0;
                continue;
            }
            return hs_error_set(err, HS_ESING, "steady: singular Jacobian at iteration %d", it + 1);
        }
        /* backtracking: halve the step until the residual falls (twice with a Broyden
         * Jacobian, which is then differenced afresh instead) */
        double lam = 1.0, zn[5] = {0}, Fn[5] = {0}, mern = INFINITY;
        hs_rates rn;
        for (int ls = 0; ls < (fresh ? 8 : 2); ls++, lam *= 0.5) {
            for (int k = 0; k < 5; k++) zn[k] = z[k] + lam * dz[k];
            hs_error e2;
            if (eval(d, zn, m3, Fn, &rn, &nr->evaluations, &e2)) continue; /* e.g. into the body */
            mern = merit(Fn, sc, rn.omega_M);
            if (mern < mer) break;
        }
        if (!(mern < mer)) {
            if (fresh) break; /* no progress with a fresh Jacobian: stop, unconverged */
            nr->have_J = 0;
            continue;
        }
        if (nr->broyden) {
            double step[5], dF[5];
            for (int k = 0; k < 5; k++) step[k] = zn[k] - z[k], dF[k] = Fn[k] - F[k];
            broyden(nr->J, step, dF, sc);
            if (mern > 0.5 * mer) nr->have_J = 0; /* slow: a fresh Jacobian next */
        }
        fresh = 0;
        steps++;
        memcpy(z, zn, sizeof zn);
        memcpy(F, Fn, sizeof F);
        nr->r = rn;
        mer = mern;
        res = shape_rate(&nr->r, L);
    }
    nr->iterations += steps;
    nr->res = res;
    return HS_OK;
}

/* Fills out at the hook state z whose rates are r: pose, psi*, U*, and Lambda from a
 * central-difference Jacobian there. */
static hs_status finish(hs_dynamics *d, const double z[5], double m3, const hs_rates *r, double fd_rel,
                        hs_steady *out, hs_error *err)
{
    to_state(z, m3, &out->h);
    out->r = *r;
    hs_status st = hs_dynamics_pose(d, &out->h, &out->pose, NULL, err);
    if (st) return st;
    out->psi_star = out->pose.psi;
    const double eB[3] = {1, 0, 0};
    out->U_star = hs_mean_speed(r->U, r->Omega, r->omega_M, eB);
    /* stability: eigenvalues of the Jacobian at the last iterate */
    double sc[5], Jm[25];
    hs_dynamics_scales(d, z, sc);
    if ((st = jacobian(d, z, m3, sc, fd_rel, Jm, &out->evaluations, err))) return st;
    double wr[5], wi[5], vl[1], vr[1];
    if (LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', 5, Jm, 5, wr, wi, vl, 1, vr, 1))
        return hs_error_set(err, HS_EFAIL, "steady: eigenvalues did not converge");
    out->Lambda = -INFINITY;
    for (int k = 0; k < 5; k++) {
        out->eig_re[k] = wr[k];
        out->eig_im[k] = wi[k];
        if (wr[k] > out->Lambda) out->Lambda = wr[k];
    }
    return HS_OK;
}

hs_status hs_steady_solve(hs_dynamics *d, const hs_hook_state *guess, const hs_steady_opts *o,
                          hs_steady *out, hs_error *err)
{
    const double m3 = -hs_dynamics_swimmer(d)->p.motor_torque;
    double z[5] = {guess->n[0], guess->n[1], guess->n[2], guess->m[0], guess->m[1]};
    memset(out, 0, sizeof *out);
    newton_run nr = {.broyden = 0};
    hs_status st = newton(d, z, m3, o->tol, o->max_iter, o->fd_rel, &nr, err);
    out->evaluations = nr.evaluations;
    if (st) return st;
    out->iterations = nr.iterations;
    out->residual = nr.res;
    out->converged = nr.res < o->tol;
    if ((st = finish(d, z, m3, &nr.r, o->fd_rel, out, err))) return st;
    if (!out->converged)
        return hs_error_set(err, HS_EMAXITER, "steady: Newton stopped at residual %.2e after %d iterations",
                            nr.res, nr.iterations);
    return HS_OK;
}

hs_hook_state hs_steady_default_guess(void)
{
    return (hs_hook_state){{0.1369, 0.2635, -0.2144}, {0.6785, -0.2532, -1.0}, 0};
}

/* Continuation in k^H (steady.h): the first step is at most CONT_FIRST; a step that
 * converged in at most CONT_EASY iterations doubles the next (up to CONT_MAX); a step that
 * does not converge in CONT_ITER iterations is halved and tried again, down to CONT_MIN,
 * below which the branch is followed along its arclength instead (arclength() below: where
 * Newton's method at fixed k^H needs ever shorter steps, as for shape B from k^H = 2, the
 * bordered system of the arclength takes steps of 0.01-0.05 in k^H in 4-6 iterations).
 * The points between converge to CONT_TOL only (they only start the next), the last to
 * the default tol. */
enum { CONT_ITER = 8, CONT_EASY = 4, FIND_ITER = 10 };
static const double CONT_FIRST = 0.25, CONT_MAX = 1.0, CONT_MIN = 0.07, CONT_TOL = 1e-4;

/* Pseudo-arclength continuation (Keller's), where the continuation in k^H stalls although
 * the branch goes on: at 550 nodes shape B's steps were cut below 0.004 at k^H = 2.21,
 * where psi* rises steeply (0.28 at 2, 0.62 at 2.5; the branch has no fold there, dk^H/ds
 * >= 0.48, and every eigenvalue is negative).  The branch is a curve y(s) = (z/sc, k^H) in
 * the unknowns scaled once, at its start; each point is found by Newton's method on the
 * five load rates (over the scales, per motor radian) and the condition t.(y - y_pred) = 0,
 * with a fresh central-difference Jacobian and full steps, until the curve passes k_to;
 * then Newton's method with k^H held at k_to, from the point interpolated there.  At most
 * ARC_STEPS points: a branch that turns away from k_to ends in a failure, not a loop. */
enum { ARC_STEPS = 400, ARC_ITER = 8, ARC_EASY = 3, ARC_FINAL_ITER = 20 };
static const double ARC_DS = 0.05, ARC_DS_MAX = 0.4, ARC_DS_MIN = 1e-4, ARC_TOL = 1e-9;

typedef struct arc {
    hs_dynamics *d;
    double gamma, length, m3, L, sc[5], fd;
    int evaluations, iterations, points;
} arc;

static hs_status arc_eval(arc *a, const double y[6], double f[5], hs_rates *r, hs_error *err)
{
    double z[5], F[5];
    for (int c = 0; c < 5; c++) z[c] = y[c] * a->sc[c];
    hs_status st = hs_dynamics_set_hook(a->d, a->length, y[5], a->gamma, err);
    if (!st) st = eval(a->d, z, a->m3, F, r, &a->evaluations, err);
    if (st) return st;
    for (int c = 0; c < 5; c++) f[c] = F[c] / a->sc[c] / fabs(r->omega_M);
    return HS_OK;
}

/* J (5 x 6, row-major) = df/dy by central differences. */
static hs_status arc_jacobian(arc *a, const double y[6], double J[30], hs_error *err)
{
    for (int c = 0; c < 6; c++) {
        double yp[6], ym[6], fp[5], fm[5];
        hs_rates r;
        memcpy(yp, y, sizeof yp);
        memcpy(ym, y, sizeof ym);
        yp[c] += a->fd;
        ym[c] -= a->fd;
        hs_status st = arc_eval(a, yp, fp, &r, err);
        if (!st) st = arc_eval(a, ym, fm, &r, err);
        if (st) return st;
        for (int k = 0; k < 5; k++) J[6 * k + c] = (fp[k] - fm[k]) / (2 * a->fd);
    }
    return HS_OK;
}

/* Solves [J; c^T] x = b in place (6 x 6); nonzero when singular. */
static int bordered_solve(const double J[30], const double c[6], double b[6])
{
    double M[36];
    lapack_int ipiv[6];
    memcpy(M, J, 30 * sizeof *M);
    memcpy(M + 30, c, 6 * sizeof *M);
    return LAPACKE_dgesv(LAPACK_ROW_MAJOR, 6, 1, M, 6, ipiv, b, 1) != 0;
}

/* Newton's method on f(y) = 0, c.(y - y0) = 0 from y (in place), at most max_iter
 * iterations: *ok when |f| < ARC_TOL and, with shape_tol > 0, the shape rate is below it;
 * *r the rates at y.  A point reaching into the body (HS_EINPUT) is not converged. */
static hs_status arc_correct(arc *a, double y[6], const double c[6], const double y0[6], int max_iter,
                             double shape_tol, int *ok, hs_rates *r, hs_error *err)
{
    *ok = 0;
    for (int it = 0;; it++) {
        double f[5], J[30], b[6], g = 0, n2 = 0;
        hs_status st = arc_eval(a, y, f, r, err);
        if (st == HS_EINPUT) return HS_OK;
        if (st) return st;
        for (int k = 0; k < 5; k++) n2 += f[k] * f[k];
        if (sqrt(n2) < ARC_TOL && (shape_tol <= 0 || shape_rate(r, a->L) < shape_tol)) {
            *ok = 1;
            return HS_OK;
        }
        if (it == max_iter || !isfinite(n2)) return HS_OK;
        if ((st = arc_jacobian(a, y, J, err)) == HS_EINPUT) return HS_OK;
        if (st) return st;
        for (int k = 0; k < 6; k++) g += c[k] * (y[k] - y0[k]);
        for (int k = 0; k < 5; k++) b[k] = -f[k];
        b[5] = -g;
        if (bordered_solve(J, c, b)) return HS_OK;
        for (int k = 0; k < 6; k++) y[k] += b[k];
        a->iterations++;
    }
}

/* From the state z at stiffness *k (in place) along the branch to k_to; *ok when the state
 * at k_to converged to the shape rate tol; *r its rates. */
static hs_status arclength(arc *a, double z[5], double *k, double k_to, double tol, int *ok, hs_rates *r,
                           hs_error *err)
{
    double y[6], t[6] = {0, 0, 0, 0, 0, k_to > *k ? 1 : -1}, ds = ARC_DS;
    hs_dynamics_scales(a->d, z, a->sc);
    for (int c = 0; c < 5; c++) y[c] = z[c] / a->sc[c];
    y[5] = *k;
    hs_status st = HS_OK;
    *ok = 0;
    for (int n = 0; n < ARC_STEPS && !st; n++) {
        double J[30], b[6] = {0, 0, 0, 0, 0, 1}, nb = 0, yp[6], yn[6];
        if ((st = arc_jacobian(a, y, J, err))) break;
        if (bordered_solve(J, t, b)) break; /* the tangent: J t = 0, t_prev.t > 0 */
        for (int c = 0; c < 6; c++) nb += b[c] * b[c];
        for (int c = 0; c < 6; c++) t[c] = b[c] / sqrt(nb);
        int conv = 0, it0 = a->iterations;
        while (!conv && ds >= ARC_DS_MIN) {
            for (int c = 0; c < 6; c++) yn[c] = yp[c] = y[c] + ds * t[c];
            if ((st = arc_correct(a, yn, t, yp, ARC_ITER, 0, &conv, r, err))) break;
            if (!conv) ds *= 0.5;
        }
        if (st || !conv) break;
        if ((yn[5] - k_to) * (y[5] - k_to) <= 0) { /* passed k_to: hold k^H there */
            const double w = (k_to - y[5]) / (yn[5] - y[5]), e6[6] = {0, 0, 0, 0, 0, 1};
            for (int c = 0; c < 6; c++) y[c] += w * (yn[c] - y[c]);
            y[5] = k_to;
            memcpy(yp, y, sizeof yp);
            st = arc_correct(a, y, e6, yp, ARC_FINAL_ITER, tol, ok, r, err);
            a->points += *ok;
            break;
        }
        memcpy(y, yn, sizeof y);
        a->points++;
        if (a->iterations - it0 <= ARC_EASY) ds = fmin(2 * ds, ARC_DS_MAX);
    }
    for (int c = 0; c < 5; c++) z[c] = y[c] * a->sc[c];
    *k = y[5];
    return st;
}

hs_status hs_steady_continue(hs_dynamics *d, double gamma, double length, double k_to,
                             double k_from, const hs_hook_state *guess, hs_steady *out,
                             int *newton_total, hs_error *err)
{
    const hs_steady_opts so = hs_steady_opts_default();
    const double m3 = -hs_dynamics_swimmer(d)->p.motor_torque;
    double z[5] = {guess->n[0], guess->n[1], guess->n[2], guess->m[0], guess->m[1]}, zp[5] = {0}, zn[5];
    double k = k_from, kp = k_from, step = k_to - k_from;
    if (fabs(step) > CONT_FIRST) step = copysign(CONT_FIRST, step);
    int have_prev = 0, have_J_ok = 0, done = 0;
    double J_ok[25]; /* the Jacobian as it was at the last point reached */
    newton_run nr = {.broyden = 1};
    hs_status st;
    memset(out, 0, sizeof *out);
    for (;;) {
        const int last = fabs(k_to - k) <= fabs(step);
        const double kn = last ? k_to : k + step, tol = last ? so.tol : CONT_TOL;
        for (int c = 0; c < 5; c++) /* predictor: the secant through the last two points */
            zn[c] = have_prev ? z[c] + (z[c] - zp[c]) * (kn - k) / (k - kp) : z[c];
        if ((st = hs_dynamics_set_hook(d, length, kn, gamma, err))) return st;
        const int it0 = nr.iterations;
        st = newton(d, zn, m3, tol, last ? so.max_iter : CONT_ITER, so.fd_rel, &nr, err);
        if (st && st != HS_EINPUT) return st; /* HS_EINPUT: the predictor reached into the body */
        if (!st && nr.res < tol) {
            if (last) {
                done = 1;
                break;
            }
            memcpy(zp, z, sizeof z);
            memcpy(z, zn, sizeof z);
            kp = k;
            k = kn;
            have_prev = 1;
            memcpy(J_ok, nr.J, sizeof J_ok);
            have_J_ok = nr.have_J;
            if (nr.iterations - it0 <= CONT_EASY && fabs(2 * step) <= CONT_MAX) step *= 2;
            continue;
        }
        if (fabs(step) * 0.5 < CONT_MIN) break; /* stalled: along the arclength instead */
        step *= 0.5;
        memcpy(nr.J, J_ok, sizeof J_ok);
        nr.have_J = have_J_ok;
    }
    double k_stall = k;
    if (!done) {
        arc a = {.d = d, .gamma = gamma, .length = length, .m3 = m3, .L = hs_dynamics_hook_length(d),
                 .fd = so.fd_rel};
        memcpy(zn, z, sizeof zn);
        st = arclength(&a, zn, &k, k_to, so.tol, &done, &nr.r, err);
        nr.iterations += a.iterations;
        nr.evaluations += a.evaluations;
        nr.res = shape_rate(&nr.r, a.L);
        out->arclength = a.points;
        if (!st) st = hs_dynamics_set_hook(d, length, k, gamma, err); /* k_to when done */
    }
    *newton_total += nr.iterations;
    out->iterations = nr.iterations;
    out->evaluations = nr.evaluations;
    out->residual = nr.res;
    out->converged = done;
    if (st) return st;
    if ((st = finish(d, zn, m3, &nr.r, so.fd_rel, out, err))) return st;
    if (!done)
        return hs_error_set(err, HS_EMAXITER, "steady: continuation from k^H = %g stopped at %g, and along "
                            "the arclength at %g (residual %.2e)", k_from, k_stall, k, nr.res);
    return HS_OK;
}

/* Steady states of the two presets (Table I; 550 nodes, contour length, L^H and Gamma = 1
 * as preset) along k^H, as hs_steady_continue finds them from k^H = 1: z = (n_1, n_2, n_3,
 * m_1, m_2).  Starts for Newton, interpolated linearly in k^H. */
typedef struct steady_row {
    double k, z[5];
} steady_row;

static const steady_row ROWS_A[] = {
    {0.3, {0.02190938464, -0.2605824363, -0.2497887046, -0.07794801174, -0.3716621589}},
    {0.5, {0.2944889145, -0.001863077357, -0.2398471398, 0.2284293636, -0.3452048893}},
    {1.0, {0.1369235962, 0.2635372281, -0.2143745945, 0.6785366921, -0.2532239778}},
    {1.5, {0.01196334343, 0.2557243697, -0.1733635634, 1.029793023, -0.03184475553}},
    {1.75, {-0.0274380192, 0.205283596, -0.1402401709, 1.11796878, 0.1740095044}},
    {2.0, {-0.04160136691, 0.1173729521, -0.09784092222, 0.9701050017, 0.4658804157}},
    {2.5, {-0.0258511599, 0.05169513157, -0.07322536815, 0.6161168871, 0.6565975359}},
    {3.0, {-0.01665767309, 0.03733586815, -0.06843300472, 0.4650450718, 0.6984375089}},
};
static const steady_row ROWS_B[] = {
    {0.3, {0.03706319206, -0.4595619325, -0.4189518543, -0.05928824208, -0.3818719214}},
    {0.5, {0.4777812491, 0.01965922309, -0.3979121222, 0.2295864532, -0.340853635}},
    {1.0, {0.1713045649, 0.4030267937, -0.3627346828, 0.6816154791, -0.2861366304}},
    {1.5, {-0.01407531725, 0.3558290543, -0.3147993815, 1.079057498, -0.1405625731}},
    {1.75, {-0.0599535484, 0.2881175989, -0.2800544541, 1.25100046, -0.01685105387}},
    {2.0, {-0.0763517442, 0.1865958322, -0.2286328951, 1.369452196, 0.1807562093}},
};

static hs_hook_state row_state(const double z[5], double m3)
{
    hs_hook_state h;
    to_state(z, m3, &h);
    return h;
}

hs_hook_state hs_steady_guess(const hs_swimmer_params *p, double k, double *k_near, hs_hook_state *near)
{
    const int b = p->body_aspect < 0.5 * (2.0 + 1.625); /* shape B's body (aspect 1.625) */
    const steady_row *t = b ? ROWS_B : ROWS_A;
    const int n = b ? (int)(sizeof ROWS_B / sizeof *ROWS_B) : (int)(sizeof ROWS_A / sizeof *ROWS_A);
    const double m3 = -p->motor_torque;
    int i = 0; /* the interval [t[i].k, t[i+1].k] holding k, or the nearest one */
    while (i < n - 2 && k > t[i + 1].k) i++;
    double w = (k - t[i].k) / (t[i + 1].k - t[i].k), z[5];
    w = fmin(1, fmax(0, w));
    for (int c = 0; c < 5; c++) z[c] = (1 - w) * t[i].z[c] + w * t[i + 1].z[c];
    const steady_row *r = &t[w < 0.5 ? i : i + 1];
    *k_near = r->k;
    *near = row_state(r->z, m3);
    return row_state(z, m3);
}

hs_status hs_steady_find(hs_dynamics *d, const hs_swimmer_params *p, hs_steady *out, int *newton_total,
                         hs_error *err)
{
    double k_near;
    hs_hook_state near, g = hs_steady_guess(p, p->hook_stiffness, &k_near, &near);
    hs_status st = hs_dynamics_set_hook(d, p->hook_length, p->hook_stiffness, p->hook_gamma, err);
    if (st) return st;
    hs_steady_opts so = hs_steady_opts_default();
    so.max_iter = FIND_ITER;
    st = hs_steady_solve(d, &g, &so, out, err);
    *newton_total += out->iterations;
    const int ev = out->evaluations;
    if (st != HS_EMAXITER && st != HS_EINPUT) return st;
    st = hs_steady_continue(d, p->hook_gamma, p->hook_length, p->hook_stiffness, k_near, &near, out, newton_total,
                            err);
    out->evaluations += ev;
    return st;
}

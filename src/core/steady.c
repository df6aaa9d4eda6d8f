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

hs_status hs_steady_solve(hs_dynamics *d, const hs_hook_state *guess, const hs_steady_opts *o,
                          hs_steady *out, hs_error *err)
{
    const double m3 = -hs_dynamics_swimmer(d)->p.motor_torque;
    double z[5] = {guess->n[0], guess->n[1], guess->n[2], guess->m[0], guess->m[1]}, F[5], Jm[25];
    hs_rates r;
    memset(out, 0, sizeof *out);
    hs_status st = eval(d, z, m3, F, &r, &out->evaluations, err);
    if (st) return st;
    double sc[5];
    const double L = hs_dynamics_hook_length(d);
    hs_dynamics_scales(d, z, sc);
    double res = shape_rate(&r, L), mer = merit(F, sc, r.omega_M);
    int it = 0;
    for (; it < o->max_iter && res >= o->tol; it++) {
        hs_dynamics_scales(d, z, sc);
        if ((st = jacobian(d, z, m3, sc, o->fd_rel, Jm, &out->evaluations, err))) return st;
        double M[25], dz[5];
        lapack_int ipiv[5];
        memcpy(M, Jm, sizeof M);
        for (int k = 0; k < 5; k++) dz[k] = -F[k];
        if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, 5, 1, M, 5, ipiv, dz, 1))
            return hs_error_set(err, HS_ESING, "steady: singular Jacobian at iteration %d", it + 1);
        /* backtracking: halve the step until the residual falls */
        double lam = 1.0, zn[5] = {0}, Fn[5] = {0}, mern = INFINITY;
        hs_rates rn;
        for (int ls = 0; ls < 8; ls++, lam *= 0.5) {
            for (int k = 0; k < 5; k++) zn[k] = z[k] + lam * dz[k];
            hs_error e2;
            if (eval(d, zn, m3, Fn, &rn, &out->evaluations, &e2)) continue; /* e.g. into the body */
            mern = merit(Fn, sc, rn.omega_M);
            if (mern < mer) break;
        }
        if (!(mern < mer)) break; /* no progress: stop, report unconverged */
        memcpy(z, zn, sizeof z);
        memcpy(F, Fn, sizeof F);
        r = rn;
        mer = mern;
        res = shape_rate(&r, L);
    }
    out->iterations = it;
    out->residual = res;
    out->converged = res < o->tol;
    to_state(z, m3, &out->h);
    out->r = r;
    if ((st = hs_dynamics_pose(d, &out->h, &out->pose, NULL, err))) return st;
    out->psi_star = out->pose.psi;
    const double eB[3] = {1, 0, 0};
    out->U_star = hs_mean_speed(r.U, r.Omega, r.omega_M, eB);
    /* stability: eigenvalues of the Jacobian at the last iterate */
    hs_dynamics_scales(d, z, sc);
    if ((st = jacobian(d, z, m3, sc, o->fd_rel, Jm, &out->evaluations, err))) return st;
    double wr[5], wi[5], vl[1], vr[1];
    if (LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', 5, Jm, 5, wr, wi, vl, 1, vr, 1))
        return hs_error_set(err, HS_EFAIL, "steady: eigenvalues did not converge");
    out->Lambda = -INFINITY;
    for (int k = 0; k < 5; k++) {
        out->eig_re[k] = wr[k];
        out->eig_im[k] = wi[k];
        if (wr[k] > out->Lambda) out->Lambda = wr[k];
    }
    if (!out->converged)
        return hs_error_set(err, HS_EMAXITER, "steady: Newton stopped at residual %.2e after %d iterations",
                            res, it);
    return HS_OK;
}

hs_hook_state hs_steady_default_guess(void)
{
    return (hs_hook_state){{0.1369, 0.2635, -0.2144}, {0.6785, -0.2532, -1.0}, 0};
}

/* Newton at the hook of d, from guess (a steady state at stiffness k_from); where Newton
 * fails from there, k^H is walked from k_from in steps that halve on failure. */
hs_status hs_steady_continue(hs_dynamics *d, double gamma, double length, double k_to,
                             double k_from, const hs_hook_state *guess, hs_steady *out,
                             int *newton, hs_error *err)
{
    hs_steady_opts so = hs_steady_opts_default();
    hs_status st = hs_dynamics_set_hook(d, length, k_to, gamma, err);
    if (st) return st;
    st = hs_steady_solve(d, guess, &so, out, err);
    *newton += out->iterations;
    if (st != HS_EMAXITER || k_from == k_to) return st;
    hs_hook_state g = *guess;
    double k = k_from, step = (k_to - k_from) / ceil(fabs(k_to - k_from) / 0.1);
    while (k != k_to) {
        double kn = (fabs(k_to - k) <= fabs(step)) ? k_to : k + step;
        if ((st = hs_dynamics_set_hook(d, length, kn, gamma, err))) return st;
        st = hs_steady_solve(d, &g, &so, out, err);
        *newton += out->iterations;
        if (st == HS_OK) {
            g = out->h;
            k = kn;
        } else if (st == HS_EMAXITER && fabs(step) > 0.004) {
            step *= 0.5;
        } else {
            return st;
        }
    }
    return HS_OK;
}

/* The Kirchhoff rod: pure bending (circular arc, RK4 order 4), bending and twist (a
 * helix about m, independent of Gamma), the small- and large-deflection cantilever
 * (Bisshopp & Drucker 1945, elliptic integrals computed here), the linearisation
 * against its own finite differences, and bad input.  Every expected value is a closed
 * form evaluated in this file. */
#include "hookswim/quadrature.h"
#include "hookswim/rod.h"
#include "hookswim/vec3.h"
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static hs_rod_params params(double EI, double gamma, double L, int steps)
{
    hs_rod_params p = hs_rod_params_default();
    p.EI = EI;
    p.gamma = gamma;
    p.length = L;
    p.steps = steps;
    return p;
}

/* A generic right-handed frame: rows of the rotation by the vector u. */
static void frame(double d0[9], double ux, double uy, double uz)
{
    double u[3] = {ux, uy, uz};
    hs_m3_rotation(d0, u);
}

/* r = rotation by angle phi about unit axis a, applied to v. */
static void rotate(double r[3], const double a[3], double phi, const double v[3])
{
    double u[3], R[9];
    hs_v3_scale(u, phi, a);
    hs_m3_rotation(R, u);
    hs_m3_apply(r, R, v);
}

static hs_rod_end shoot(const hs_rod_params *p, const double d0[9], const double n[3],
                        const double m0[3])
{
    hs_rod_end e;
    hs_error err;
    hs_error_clear(&err);
    if (hs_rod_shoot(p, d0, n, m0, &e, NULL, NULL, &err) != HS_OK) {
        printf("FAIL: hs_rod_shoot: %s\n", err.msg);
        memset(&e, 0, sizeof e);
        hs_test_failed++;
    }
    return e;
}

/* 1. n = 0, m0 = M d1: a circular arc of radius EI/M bending towards -d2, tip angle
 *    theta = M L/EI: x(L) = R sin(theta) d3 - R (1 - cos theta) d2,
 *    d3(L) = cos(theta) d3 - sin(theta) d2, d1(L) = d1. */
static double arc_error(int steps, double *dir_err)
{
    const double EI = 1.7, L = 0.9, M = EI / L; /* tip angle 1 rad */
    hs_rod_params p = params(EI, 1.3, L, steps);
    double d0[9], n[3] = {0, 0, 0}, m0[3];
    frame(d0, 0.3, -0.7, 0.4);
    hs_v3_scale(m0, M, d0);
    hs_rod_end e = shoot(&p, d0, n, m0);
    const double R = EI / M, th = M * L / EI;
    double X[3] = {0, 0, 0}, D3[3] = {0, 0, 0};
    hs_v3_axpy(X, R * sin(th), d0 + 6);
    hs_v3_axpy(X, -R * (1 - cos(th)), d0 + 3);
    hs_v3_axpy(D3, cos(th), d0 + 6);
    hs_v3_axpy(D3, -sin(th), d0 + 3);
    *dir_err = fmax(hs_v3_dist(e.D + 6, D3), hs_v3_dist(e.D, d0));
    return hs_v3_dist(e.X, X) / L;
}

static void pure_bending(void)
{
    double de, ex = arc_error(64, &de);
    hs_test(ex < 1e-9, "pure bending, tip angle 1 rad, 64 steps: |X - X_arc|/L = %.2e (tol 1e-9)",
            ex);
    hs_test(de < 1e-9, "pure bending, 64 steps: |D3 - D3_arc|, |D1 - d1| up to %.2e (tol 1e-9)",
            de);
    /* RK4 on a rotation at rate w turns by w h - (w h)^5/120 + ...; the projection
     * removes the length error, so the angle error is theta^5/(120 steps^4). */
    const double lead = 1.0 / (120 * pow(64, 4));
    hs_test(fabs(de / lead - 1) < 0.05,
            "pure bending, 64 steps: D3 error / RK4's leading phase error "
            "theta^5/(120 N^4) = %.4f (expected 1 +- 0.05)",
            de / lead);
    double prev = 0, prevd = 0;
    for (int steps = 8; steps <= 64; steps *= 2) {
        double d, e = arc_error(steps, &d);
        if (steps > 8) {
            double rx = prev / e, rd = prevd / d;
            hs_test(
                rx > 13 && rx < 19 && rd > 13 && rd < 19,
                "pure bending, %d -> %d steps: X error %.2e -> %.2e (ratio %.2f), D3 error ratio "
                "%.2f (RK4: 16)",
                steps / 2, steps, prev, e, rx, rd);
        }
        prev = e;
        prevd = d;
    }
}

/* 2. n = 0, general m0: m is constant, d3 turns about m^ at w = |m|/EI whatever Gamma,
 *    and the frame is D(s) = R_m^(w s) R_t0(beta s) D(0), beta = -(Gamma - 1) k3,
 *    k3 = (m.t0)/(Gamma EI): kappa = m/EI + beta d3 (validation.md section 4). */
static void helix(void)
{
    const double EI = 0.8, L = 1.3;
    const double gammas[3] = {0.5, 1.0, 20.0};
    for (int g = 0; g < 3; g++) {
        hs_rod_params p = params(EI, gammas[g], L, 64);
        double d0[9], n[3] = {0, 0, 0}, m0[3] = {0.8 * EI / L, -0.5 * EI / L, 1.1 * EI / L};
        frame(d0, -0.2, 0.5, 0.9);
        hs_rod_end e = shoot(&p, d0, n, m0);
        const double *t0 = d0 + 6;
        double mh[3], tp[3], mxt[3], X[3] = {0, 0, 0};
        hs_v3_copy(mh, m0);
        const double w = hs_v3_normalize(mh) / EI, c = hs_v3_dot(t0, mh);
        hs_v3_copy(tp, t0);
        hs_v3_axpy(tp, -c, mh);
        hs_v3_cross(mxt, mh, tp);
        hs_v3_axpy(X, c * L, mh);
        hs_v3_axpy(X, sin(w * L) / w, tp);
        hs_v3_axpy(X, (1 - cos(w * L)) / w, mxt);
        const double k3 = hs_v3_dot(m0, t0) / (gammas[g] * EI), beta = -(gammas[g] - 1) * k3;
        double derr = 0;
        for (int i = 0; i < 3; i++) {
            double a[3], b[3];
            rotate(a, t0, beta * L, d0 + 3 * i);
            rotate(b, mh, w * L, a);
            derr = fmax(derr, hs_v3_dist(e.D + 3 * i, b));
        }
        double xerr = hs_v3_dist(e.X, X) / L, merr = hs_v3_dist(e.m, m0) / hs_v3_norm(m0);
        /* RK4's phase error ~ (|kappa| L)^5/(120 steps^4) ~ 3e-9 here */
        hs_test(
            xerr < 1e-8 && derr < 1e-8 && merr < 1e-8,
            "helix about m, Gamma = %g, |m| L/EI = %.3f, twist %.3f rad: |X - X_helix|/L = %.2e, "
            "|D_i - D_i,exact| up to %.2e, |m(L) - m0|/|m0| = %.2e (tol 1e-8)",
            gammas[g], w * L, beta * L, xerr, derr, merr);
    }
}

/* Solves the 3 x 3 system A x = b by Cramer's rule; returns the determinant. */
static double solve3(const double A[9], const double b[3], double x[3])
{
    double c0[3], c1[3], c2[3], cols[3][3];
    for (int i = 0; i < 3; i++) {
        cols[0][i] = A[3 * i];
        cols[1][i] = A[3 * i + 1];
        cols[2][i] = A[3 * i + 2];
    }
    hs_v3_cross(c0, cols[1], cols[2]);
    hs_v3_cross(c1, cols[2], cols[0]);
    hs_v3_cross(c2, cols[0], cols[1]);
    double det = hs_v3_dot(cols[0], c0);
    x[0] = hs_v3_dot(b, c0) / det;
    x[1] = hs_v3_dot(b, c1) / det;
    x[2] = hs_v3_dot(b, c2) / det;
    return det;
}

/* Newton on m(L)(m0) = 0 at fixed n: dm(L) = dm0 - dX x n = (I + [n x] J_Xm) dm0.
 * Returns the iterations taken (-1: no convergence); m0 holds the guess on entry. */
static int cantilever(const hs_rod_params *p, const double d0[9], const double n[3], double m0[3],
                      hs_rod_end *e)
{
    const double scale = hs_v3_norm(n) * p->length + p->EI / p->length;
    for (int it = 0; it < 30; it++) {
        *e = shoot(p, d0, n, m0);
        if (hs_v3_norm(e->m) < 1e-13 * scale) return it;
        double J[36], A[9], dm[3], rhs[3];
        hs_error err;
        if (hs_rod_linearize(p, d0, n, m0, HS_ROD_H_REL, J, &err) != HS_OK) {
            printf("FAIL: hs_rod_linearize: %s\n", err.msg);
            return -1;
        }
        for (int c = 0; c < 3; c++) {
            double col[3] = {J[3 + c], J[6 + 3 + c], J[12 + 3 + c]}, r[3];
            hs_v3_cross(r, n, col);
            for (int i = 0; i < 3; i++) A[3 * i + c] = (i == c ? 1.0 : 0.0) + r[i];
        }
        hs_v3_scale(rhs, -1, e->m);
        solve3(A, rhs, dm);
        hs_v3_add(m0, m0, dm);
    }
    return -1;
}

/* 3. Small deflection: d3(0) = e_z, tip force P e_x, m(L) = 0: deflection P L^3/(3 EI),
 *    slope P L^2/(2 EI), both to relative O((P L^2/EI)^2). */
static void small_cantilever(void)
{
    const double EI = 2.5, L = 0.7, alpha = 1e-3, P = alpha * EI / (L * L);
    hs_rod_params p = params(EI, 1.3, L, 64);
    double d0[9], n[3] = {P, 0, 0}, m0[3];
    hs_m3_identity(d0);
    double x0[3];
    hs_v3_scale(x0, L, d0 + 6);
    hs_v3_cross(m0, x0, n); /* straight-rod guess m0 = X x n */
    hs_rod_end e;
    int it = cantilever(&p, d0, n, m0, &e);
    hs_test(it >= 0,
            "small cantilever, P L^2/EI = 1e-3: Newton on m(L) = 0 converged in %d "
            "iterations, |m(L)| = %.1e",
            it, hs_v3_norm(e.m));
    const double tol = 10 * alpha * alpha;
    hs_test_rel(e.X[0], P * L * L * L / (3 * EI), tol,
                "small cantilever deflection vs P L^3/(3 EI)");
    hs_test_rel(atan2(e.D[6], e.D[8]), P * L * L / (2 * EI), tol,
                "small cantilever tip slope vs P L^2/(2 EI)");
    hs_test_rel(m0[1], P * L, 1e-6, "small cantilever root moment vs P L (about e_y)");
}

/* Incomplete elliptic integrals F(k, phi), E(k, phi) (first and second kind, modulus k
 * < 1) by 32 panels of 16-point Gauss-Legendre: the integrands are analytic in a strip
 * of half-width acosh(1/k) > 0.18 here, so this is exact to rounding. */
static void elliptic(double k, double phi, double *F, double *E)
{
    double gx[16], gw[16];
    hs_gauss_legendre(16, gx, gw);
    const int panels = 32;
    const double h = phi / panels;
    *F = *E = 0;
    for (int q = 0; q < panels; q++)
        for (int i = 0; i < 16; i++) {
            double s = sin((q + gx[i]) * h), r = sqrt(1 - k * k * s * s);
            *F += gw[i] * h / r;
            *E += gw[i] * h * r;
        }
}

/* Complete K(k) and E(k) by the arithmetic-geometric mean, to check elliptic(). */
static void elliptic_agm(double k, double *K, double *E)
{
    double a = 1, b = sqrt(1 - k * k), c = k, sum = 0.5 * c * c, pw = 0.5;
    for (int i = 0; i < 30 && fabs(c) > 1e-17; i++) {
        double an = 0.5 * (a + b);
        c = 0.5 * (a - b);
        b = sqrt(a * b);
        a = an;
        pw *= 2;
        sum += pw * c * c;
    }
    *K = M_PI / (2 * a);
    *E = *K * (1 - sum);
}

/* Bisshopp & Drucker: a cantilever clamped horizontally with a vertical dead tip load,
 * alpha = P L^2/EI.  With k^2 = (1 + sin phi0)/2 and sin t0 = 1/(sqrt 2 k):
 * sqrt(alpha) = F(k) - F(k, t0) gives k; then the tip angle phi0, the deflection
 * delta/L = 1 - 2 (E(k) - E(k, t0))/sqrt(alpha) and the horizontal reach
 * x_L/L = sqrt(2 sin(phi0)/alpha). */
static void bisshopp_drucker(double alpha, double *phi0, double *delta, double *shorten)
{
    double lo = sqrt(0.5), hi = 1 - 1e-15;
    for (int it = 0; it < 200 && hi - lo > 1e-16; it++) {
        double k = 0.5 * (lo + hi), F, E, F0, E0;
        elliptic(k, M_PI / 2, &F, &E);
        elliptic(k, asin(1 / (sqrt(2.0) * k)), &F0, &E0);
        if (F - F0 < sqrt(alpha))
            lo = k;
        else
            hi = k;
    }
    double k = 0.5 * (lo + hi), F, E, F0, E0;
    elliptic(k, M_PI / 2, &F, &E);
    elliptic(k, asin(1 / (sqrt(2.0) * k)), &F0, &E0);
    *phi0 = asin(2 * k * k - 1);
    *delta = 1 - 2 * (E - E0) / sqrt(alpha);
    *shorten = 1 - sqrt(2 * sin(*phi0) / alpha);
}

/* 4. Large deflection: d3(0) = e_x, load n = -P e_y, solved by Newton with load
 *    continuation from the straight rod. */
static void large_cantilever(void)
{
    {
        double K, E, F, Eq;
        elliptic_agm(0.97, &K, &E);
        elliptic(0.97, M_PI / 2, &F, &Eq);
        hs_test(
            fabs(F - K) < 1e-13 * K && fabs(Eq - E) < 1e-13 * E,
            "elliptic integrals by quadrature vs AGM, k = 0.97: K %.15f / %.15f, E %.15f / %.15f",
            F, K, Eq, E);
    }
    const double EI = 1.4, L = 0.6;
    hs_rod_params p = params(EI, 1.0, L, 256);
    double d0[9] = {0, 1, 0, 0, 0, 1, 1, 0, 0}; /* d1 = e_y, d2 = e_z, d3 = e_x */
    double m0[3] = {0, 0, 0}, alpha_prev = 0;
    const double alphas[3] = {1, 2, 5};
    for (int a = 0; a < 3; a++) {
        hs_rod_end e;
        int ok = 1, its = 0;
        const int sub = 4;
        for (int j = 1; j <= sub; j++) {
            double al = alpha_prev + (alphas[a] - alpha_prev) * j / sub;
            double n[3] = {0, -al * EI / (L * L), 0};
            if (alpha_prev == 0 && j == 1) m0[2] = -al * EI / L; /* straight-rod guess */
            int it = cantilever(&p, d0, n, m0, &e);
            if (it < 0) ok = 0;
            its += it;
        }
        alpha_prev = alphas[a];
        double phi0, delta, shorten;
        bisshopp_drucker(alphas[a], &phi0, &delta, &shorten);
        char what[160];
        hs_test(ok, "large cantilever P L^2/EI = %g: %d Newton iterations over %d load steps",
                alphas[a], its, sub);
        snprintf(what, sizeof what, "large cantilever P L^2/EI = %g, tip deflection delta/L",
                 alphas[a]);
        hs_test_rel(-e.X[1] / L, delta, 1e-8, what);
        snprintf(what, sizeof what, "large cantilever P L^2/EI = %g, shortening (L - x_L)/L",
                 alphas[a]);
        hs_test_rel(1 - e.X[0] / L, shorten, 1e-8, what);
        snprintf(what, sizeof what, "large cantilever P L^2/EI = %g, tip angle phi0 (rad)",
                 alphas[a]);
        hs_test_rel(atan2(-e.D[7], e.D[6]), phi0, 1e-8, what);
        if (a == 2) {
            /* the same cantilever at 64 steps: 4^4 = 256 times the error */
            hs_rod_params p64 = params(EI, 1.0, L, 64);
            double n[3] = {0, -alphas[a] * EI / (L * L), 0};
            hs_rod_end e64;
            int it = cantilever(&p64, d0, n, m0, &e64);
            double e1 = fabs(-e.X[1] / L - delta), e0 = fabs(-e64.X[1] / L - delta);
            hs_test(it >= 0 && e0 / e1 > 200 && e0 / e1 < 320,
                    "large cantilever P L^2/EI = 5, deflection error 64 -> 256 steps: %.2e -> %.2e "
                    "(ratio %.0f, RK4: 256)",
                    e0, e1, e0 / e1);
        }
    }
}

/* The test's own derivative of the far end along column c: 5-point stencil
 * (f(-2h) - 8 f(-h) + 8 f(h) - f(2h))/(12 h) of X, the rotation 1/2 sum D_i x dD_i, and
 * m(L); rot_res: |dD_i - dTheta x D_i| at most. */
static void fd_column(const hs_rod_params *p, const double d0[9], const double n[3],
                      const double m0[3], int c, double h, double dX[3], double dTh[3],
                      double dM[3], double *rot_res)
{
    static const double wts[4] = {1, -8, 8, -1}, offs[4] = {-2, -1, 1, 2};
    double dD[9] = {0};
    hs_v3_set(dX, 0, 0, 0);
    hs_v3_set(dM, 0, 0, 0);
    hs_rod_end e0 = shoot(p, d0, n, m0);
    for (int q = 0; q < 4; q++) {
        double nn[3], mm[3];
        hs_v3_copy(nn, n);
        hs_v3_copy(mm, m0);
        if (c < 3)
            nn[c] += offs[q] * h;
        else
            mm[c - 3] += offs[q] * h;
        hs_rod_end e = shoot(p, d0, nn, mm);
        const double w = wts[q] / (12 * h);
        hs_v3_axpy(dX, w, e.X);
        hs_v3_axpy(dM, w, e.m);
        for (int k = 0; k < 9; k++) dD[k] += w * e.D[k];
    }
    hs_v3_set(dTh, 0, 0, 0);
    for (int i = 0; i < 3; i++) {
        double r[3];
        hs_v3_cross(r, e0.D + 3 * i, dD + 3 * i);
        hs_v3_axpy(dTh, 0.5, r);
    }
    *rot_res = 0;
    for (int i = 0; i < 3; i++) {
        double r[3];
        hs_v3_cross(r, dTh, e0.D + 3 * i);
        *rot_res = fmax(*rot_res, hs_v3_dist(r, dD + 3 * i));
    }
}

/* 5. hs_rod_linearize: against a smaller step (Richardson), against the test's own
 *    5-point differences with another step, and dm(L) = dm0 - dX x n - X x dn. */
static void linearize(void)
{
    const double EI = 1.3, L = 1.1;
    hs_rod_params p = params(EI, 1.7, L, 64);
    double d0[9], n[3] = {0.4 * EI / (L * L), -0.7 * EI / (L * L), 0.9 * EI / (L * L)};
    double m0[3] = {0.3 * EI / L, 0.8 * EI / L, -0.5 * EI / L};
    frame(d0, 0.6, 0.1, -0.8);
    hs_rod_end e = shoot(&p, d0, n, m0);
    double Xn[3], mb[3];
    hs_v3_cross(Xn, e.X, n);
    hs_v3_sub(mb, m0, Xn);
    hs_test(hs_v3_dist(e.m, mb) < 1e-9 * hs_v3_norm(m0),
            "moment balance m(L) = m0 - X x n: |difference|/|m0| = %.2e (tol 1e-9)",
            hs_v3_dist(e.m, mb) / hs_v3_norm(m0));

    double J[36], J2[36];
    hs_error err;
    hs_status s1 = hs_rod_linearize(&p, d0, n, m0, HS_ROD_H_REL, J, &err);
    hs_status s2 = hs_rod_linearize(&p, d0, n, m0, HS_ROD_H_REL / 2, J2, &err);
    hs_test(s1 == HS_OK && s2 == HS_OK, "hs_rod_linearize returns HS_OK");
    double jmax = 0, rich = 0;
    for (int k = 0; k < 36; k++) jmax = fmax(jmax, fabs(J[k]));
    for (int k = 0; k < 36; k++) rich = fmax(rich, fabs(J[k] - (4 * J2[k] - J[k]) / 3));
    hs_test(rich < 1e-7 * jmax,
            "linearize: |J(h) - Richardson(J(h), J(h/2))| / max|J| = %.2e (tol 1e-7)", rich / jmax);

    const double S = fmax(fmax(hs_v3_norm(n) * L, hs_v3_norm(m0)), EI / L);
    double fd = 0, ident = 0, rres = 0, mscale = 0;
    for (int c = 0; c < 6; c++) {
        const double h = (c < 3 ? 3e-4 * S / L : 3e-4 * S);
        double dX[3], dTh[3], dM[3], rr;
        fd_column(&p, d0, n, m0, c, h, dX, dTh, dM, &rr);
        for (int r = 0; r < 3; r++) {
            fd = fmax(fd, fabs(J[6 * r + c] - dX[r]));
            fd = fmax(fd, fabs(J[6 * (r + 3) + c] - dTh[r]));
        }
        rres = fmax(rres, rr);
        /* dm(L) predicted from J's dX column: dm0 - dX x n - X x dn */
        double jX[3] = {J[c], J[6 + c], J[12 + c]}, dn[3] = {0, 0, 0}, dm0[3] = {0, 0, 0};
        if (c < 3)
            dn[c] = 1;
        else
            dm0[c - 3] = 1;
        double a[3], b[3], pred[3];
        hs_v3_cross(a, jX, n);
        hs_v3_cross(b, e.X, dn);
        hs_v3_sub(pred, dm0, a);
        hs_v3_sub(pred, pred, b);
        ident = fmax(ident, hs_v3_dist(pred, dM));
        mscale = fmax(mscale, hs_v3_norm(dM));
    }
    hs_test(fd < 1e-6 * jmax,
            "linearize vs 5-point differences of hs_rod_shoot (step 3e-4): max "
            "|difference| / max|J| = %.2e (tol 1e-6)",
            fd / jmax);
    hs_test(rres < 1e-6 * jmax,
            "dD_i = dTheta x D_i holds for every column: residual %.2e (tol 1e-6 max|J|)", rres);
    hs_test(ident < 1e-6 * mscale,
            "dm(L) = dm0 - dX x n - X x dn: max |difference| / max|dm(L)| = %.2e (tol 1e-6)",
            ident / mscale);
}

/* The optional centreline and frames agree with the end. */
static void samples(void)
{
    enum { STEPS = 16 };
    hs_rod_params p = params(1, 1, 1, STEPS);
    double d0[9], n[3] = {0.3, 0.2, -0.5}, m0[3] = {0.4, -0.3, 0.6};
    double xs[3 * (STEPS + 1)], ds[9 * (STEPS + 1)];
    frame(d0, 0.1, 0.2, 0.3);
    hs_rod_end e;
    hs_error err;
    hs_status st = hs_rod_shoot(&p, d0, n, m0, &e, xs, ds, &err);
    double worst = hs_v3_norm(xs);
    for (int k = 0; k < 9; k++) worst = fmax(worst, fabs(ds[k] - d0[k]));
    worst = fmax(worst, hs_v3_dist(xs + 3 * STEPS, e.X));
    for (int k = 0; k < 9; k++) worst = fmax(worst, fabs(ds[9 * STEPS + k] - e.D[k]));
    double chord = 1;
    for (int j = 0; j < STEPS; j++)
        chord = fmin(chord, hs_v3_dist(xs + 3 * j + 3, xs + 3 * j) * STEPS);
    hs_test(st == HS_OK && worst == 0 && chord > 0.99 && chord <= 1,
            "samples: xs[0] = 0, ds[0] = d0, last sample = end; shortest chord/ds = %.6f", chord);
}

/* 6. Bad input. */
static void expect_input(hs_status st, const hs_error *err, const char *what)
{
    hs_test(st == HS_EINPUT && err->msg[0] != '\0', "%s -> %s: \"%s\"", what, hs_status_name(st),
            err->msg);
}

static void bad_input(void)
{
    double d0[9], n[3] = {0, 0, 0}, m0[3] = {0.1, 0, 0}, J[36];
    hs_m3_identity(d0);
    hs_rod_end e;
    hs_error err;
    hs_rod_params p;
    p = params(0, 1, 1, 64);
    hs_error_clear(&err);
    expect_input(hs_rod_shoot(&p, d0, n, m0, &e, NULL, NULL, &err), &err, "EI = 0");
    p = params(-1, 1, 1, 64);
    hs_error_clear(&err);
    expect_input(hs_rod_shoot(&p, d0, n, m0, &e, NULL, NULL, &err), &err, "EI = -1");
    p = params(1, 0, 1, 64);
    hs_error_clear(&err);
    expect_input(hs_rod_shoot(&p, d0, n, m0, &e, NULL, NULL, &err), &err, "gamma = 0");
    p = params(1, 1, 0, 64);
    hs_error_clear(&err);
    expect_input(hs_rod_shoot(&p, d0, n, m0, &e, NULL, NULL, &err), &err, "length = 0");
    p = params(1, 1, 1, 0);
    hs_error_clear(&err);
    expect_input(hs_rod_shoot(&p, d0, n, m0, &e, NULL, NULL, &err), &err, "steps = 0");
    p = params(1, 1, 1, 64);
    double bad[9];
    hs_m3_identity(bad);
    bad[0] = 1.01;
    hs_error_clear(&err);
    expect_input(hs_rod_shoot(&p, bad, n, m0, &e, NULL, NULL, &err), &err, "d1 of length 1.01");
    hs_m3_identity(bad);
    bad[8] = -1;
    hs_error_clear(&err);
    expect_input(hs_rod_shoot(&p, bad, n, m0, &e, NULL, NULL, &err), &err, "left-handed d0");
    double nan_n[3] = {NAN, 0, 0};
    hs_error_clear(&err);
    expect_input(hs_rod_shoot(&p, d0, nan_n, m0, &e, NULL, NULL, &err), &err, "n = (nan, 0, 0)");
    hs_error_clear(&err);
    expect_input(hs_rod_linearize(&p, d0, n, m0, 0, J, &err), &err, "linearize, h_rel = 0");
    p = params(1, 1, 1, 0);
    hs_error_clear(&err);
    expect_input(hs_rod_linearize(&p, d0, n, m0, HS_ROD_H_REL, J, &err), &err,
                 "linearize, steps = 0");
    /* one step through 10 rad of bending: refused, not returned wrong */
    p = params(1, 1, 1, 1);
    double big[3] = {10, 0, 0};
    hs_error_clear(&err);
    hs_status st = hs_rod_shoot(&p, d0, n, big, &e, NULL, NULL, &err);
    hs_test(st == HS_EFAIL && err.msg[0] != '\0', "one step through 10 rad -> %s: \"%s\"",
            hs_status_name(st), err.msg);
}

int main(void)
{
    pure_bending();
    helix();
    small_cantilever();
    large_cantilever();
    linearize();
    samples();
    bad_input();
    return hs_test_summary();
}

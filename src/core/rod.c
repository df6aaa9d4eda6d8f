/* rod.c - the Kirchhoff rod as an initial-value problem in s: classical RK4 on
 * (x, d1, d2, d3, k1, k2, k3), directors projected back onto the rotations each step.
 *
 * Why projection of the nine director components rather than a quaternion or a
 * Lie-group integrator: the state stays the paper's variables (Eq. 3 as written), the
 * frames handed to the caller and the renderer are the integrated ones, and projecting
 * an order-4 one-step method onto the manifold after every step keeps order 4 (Hairer,
 * Lubich & Wanner, Geometric Numerical Integration, Sec. IV.4).  The projection is the
 * polar factor, the nearest rotation in the Frobenius norm: it treats d1, d2, d3 alike
 * (Gram-Schmidt would favour one) and moves the frame by only the O(ds^5) drift of the
 * step.  It is computed by the Newton-Schulz iteration D <- (3 I - D D^T) D / 2, which
 * converges quadratically from a frame that is already orthonormal to ~1e-10.
 */
#include "hookswim/rod.h"

#include "hookswim/vec3.h"

#include <math.h>
#include <stddef.h>

/* State layout: x[0..2], rows d1 d2 d3 [3..11], k1 k2 k3 [12..14]. */
enum { NY = 15, IX = 0, ID = 3, IK = 12 };

/* Largest |D D^T - I| entry accepted before projecting one step's frame.  RK4's drift
 * is ~(|kappa| ds)^6/72, so beyond it (|kappa| ds ~ 1.2 rad or more) the step is too
 * coarse to trust. */
static const double COARSE = 0.05;

/* Tolerance on the orthonormality of the caller's d0. */
static const double FRAME_TOL = 1e-9;

hs_rod_params hs_rod_params_default(void)
{
    hs_rod_params p;
    p.EI = 1.0;
    p.gamma = 1.0;
    p.length = 1.0;
    p.steps = 64;
    return p;
}

/* Largest entry of |D D^T - I| (rows of D as vectors). */
static double frame_defect(const double D[9])
{
    double e = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            e = fmax(e, fabs(hs_v3_dot(D + 3 * i, D + 3 * j) - (i == j ? 1.0 : 0.0)));
    return e;
}

/* Replaces D by its polar factor (Newton-Schulz); D must be near a rotation.  One
 * iteration takes a drift of 1e-8 to rounding; 1e-15 is just above rounding's floor, so
 * the loop stops there instead of running out its iterations. */
static void project(double D[9])
{
    for (int it = 0; it < 8 && frame_defect(D) > 1e-15; it++) {
        double G[9], T[9];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                G[3 * i + j] = (i == j ? 1.5 : 0.0) - 0.5 * hs_v3_dot(D + 3 * i, D + 3 * j);
        hs_m3_mul(T, G, D);
        for (int k = 0; k < 9; k++) D[k] = T[k];
    }
}

/* y' for the rod with constant force n (force) and stiffnesses EI, Gamma. */
static void deriv(double EI, double gamma, const double n[3], const double y[NY], double f[NY])
{
    const double *d1 = y + ID, *d2 = y + ID + 3, *d3 = y + ID + 6;
    const double k1 = y[IK], k2 = y[IK + 1], k3 = y[IK + 2];
    double kap[3];
    for (int j = 0; j < 3; j++) kap[j] = k1 * d1[j] + k2 * d2[j] + k3 * d3[j];
    hs_v3_copy(f + IX, d3);
    for (int i = 0; i < 3; i++) hs_v3_cross(f + ID + 3 * i, kap, y + ID + 3 * i);
    f[IK] = hs_v3_dot(n, d2) / EI - k2 * k3 * (gamma - 1);
    f[IK + 1] = -hs_v3_dot(n, d1) / EI + k1 * k3 * (gamma - 1);
    f[IK + 2] = 0;
}

static int finite3(const double v[3]) { return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]); }

static hs_status check_input(const hs_rod_params *p, const double d0[9], const double n[3],
                             const double m0[3], hs_error *err)
{
    if (!p || !d0 || !n || !m0)
        return hs_error_set(err, HS_EINPUT, "rod: parameters, d0, n and m0 must not be NULL");
    if (!(p->EI > 0) || !isfinite(p->EI))
        return hs_error_set(err, HS_EINPUT, "rod: EI = %g: expected a finite number > 0", p->EI);
    if (!(p->gamma > 0) || !isfinite(p->gamma))
        return hs_error_set(err, HS_EINPUT, "rod: gamma = %g: expected a finite number > 0",
                            p->gamma);
    if (!(p->length > 0) || !isfinite(p->length))
        return hs_error_set(err, HS_EINPUT, "rod: length = %g: expected a finite number > 0",
                            p->length);
    if (p->steps < 1 || p->steps > HS_ROD_MAX_STEPS)
        return hs_error_set(err, HS_EINPUT, "rod: steps = %d: expected 1 to %d", p->steps,
                            HS_ROD_MAX_STEPS);
    if (!finite3(n) || !finite3(m0))
        return hs_error_set(err, HS_EINPUT, "rod: the force n and moment m0 must be finite");
    for (int k = 0; k < 9; k++)
        if (!isfinite(d0[k])) return hs_error_set(err, HS_EINPUT, "rod: d0 must be finite");
    double c[3], e = frame_defect(d0);
    hs_v3_cross(c, d0, d0 + 3);
    double det = hs_v3_dot(c, d0 + 6);
    if (e > FRAME_TOL || det < 0)
        return hs_error_set(err, HS_EINPUT,
                            "rod: d0 (rows d1, d2, d3) is not a right-handed orthonormal frame "
                            "(|d_i.d_j - delta_ij| up to %.2e, det %.6g): expected 1e-9 and +1",
                            e, det);
    return HS_OK;
}

hs_status hs_rod_shoot(const hs_rod_params *p, const double d0[9], const double n[3],
                       const double m0[3], hs_rod_end *end, double *xs, double *ds, hs_error *err)
{
    hs_status st = check_input(p, d0, n, m0, err);
    if (st != HS_OK) return st;
    if (!end) return hs_error_set(err, HS_EINPUT, "rod: end must not be NULL");
    const double EI = p->EI, gam = p->gamma, h = p->length / p->steps;
    double y[NY];
    hs_v3_set(y + IX, 0, 0, 0);
    for (int k = 0; k < 9; k++) y[ID + k] = d0[k];
    y[IK] = hs_v3_dot(m0, d0) / EI;
    y[IK + 1] = hs_v3_dot(m0, d0 + 3) / EI;
    y[IK + 2] = hs_v3_dot(m0, d0 + 6) / (gam * EI);
    if (xs) hs_v3_copy(xs, y + IX);
    if (ds)
        for (int k = 0; k < 9; k++) ds[k] = y[ID + k];
    for (int step = 1; step <= p->steps; step++) {
        double k1[NY], k2[NY], k3[NY], k4[NY], t[NY];
        deriv(EI, gam, n, y, k1);
        for (int k = 0; k < NY; k++) t[k] = y[k] + 0.5 * h * k1[k];
        deriv(EI, gam, n, t, k2);
        for (int k = 0; k < NY; k++) t[k] = y[k] + 0.5 * h * k2[k];
        deriv(EI, gam, n, t, k3);
        for (int k = 0; k < NY; k++) t[k] = y[k] + h * k3[k];
        deriv(EI, gam, n, t, k4);
        for (int k = 0; k < NY; k++) y[k] += h / 6 * (k1[k] + 2 * k2[k] + 2 * k3[k] + k4[k]);
        double e = frame_defect(y + ID);
        if (!(e <= COARSE))
            return hs_error_set(
                err, HS_EFAIL,
                "rod: step %d of %d too coarse (frame drift %.2e, |kappa| ds = "
                "%.3g): expected more steps",
                step, p->steps, e,
                h * sqrt(y[IK] * y[IK] + y[IK + 1] * y[IK + 1] + y[IK + 2] * y[IK + 2]));
        project(y + ID);
        if (xs) hs_v3_copy(xs + 3 * (size_t)step, y + IX);
        if (ds)
            for (int k = 0; k < 9; k++) ds[9 * (size_t)step + (size_t)k] = y[ID + k];
    }
    hs_v3_copy(end->X, y + IX);
    for (int k = 0; k < 9; k++) end->D[k] = y[ID + k];
    for (int j = 0; j < 3; j++)
        end->m[j] =
            EI * (y[IK] * y[ID + j] + y[IK + 1] * y[ID + 3 + j] + gam * y[IK + 2] * y[ID + 6 + j]);
    if (!finite3(end->X) || !finite3(end->m))
        return hs_error_set(err, HS_EFAIL, "rod: the solution is not finite");
    return HS_OK;
}

hs_status hs_rod_linearize(const hs_rod_params *p, const double d0[9], const double n[3],
                           const double m0[3], double h_rel, double J[36], hs_error *err)
{
    hs_status st = check_input(p, d0, n, m0, err);
    if (st != HS_OK) return st;
    if (!J) return hs_error_set(err, HS_EINPUT, "rod: J must not be NULL");
    if (!(h_rel > 0 && h_rel <= 0.1))
        return hs_error_set(err, HS_EINPUT, "rod: h_rel = %g: expected 0 < h_rel <= 0.1", h_rel);
    hs_rod_end e0;
    st = hs_rod_shoot(p, d0, n, m0, &e0, NULL, NULL, err);
    if (st != HS_OK) return st;
    const double L = p->length;
    const double S = fmax(fmax(hs_v3_norm(n) * L, hs_v3_norm(m0)), p->EI / L);
    for (int c = 0; c < 6; c++) {
        const double step = c < 3 ? h_rel * S / L : h_rel * S;
        hs_rod_end e[2];
        for (int side = 0; side < 2; side++) {
            double nn[3], mm[3];
            hs_v3_copy(nn, n);
            hs_v3_copy(mm, m0);
            double *v = c < 3 ? nn + c : mm + (c - 3);
            *v += side ? -step : step;
            st = hs_rod_shoot(p, d0, nn, mm, &e[side], NULL, NULL, err);
            if (st != HS_OK) return st;
        }
        double th[3] = {0, 0, 0};
        for (int i = 0; i < 3; i++) {
            double dD[3], r[3];
            hs_v3_sub(dD, e[0].D + 3 * i, e[1].D + 3 * i);
            hs_v3_cross(r, e0.D + 3 * i, dD);
            hs_v3_axpy(th, 0.5 / (2 * step), r);
        }
        for (int r = 0; r < 3; r++) {
            J[6 * r + c] = (e[0].X[r] - e[1].X[r]) / (2 * step);
            J[6 * (r + 3) + c] = th[r];
        }
    }
    return HS_OK;
}

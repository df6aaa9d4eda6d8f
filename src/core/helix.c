/* helix.c - helical centreline, arc length, and the flagellum tube mesh. */
#include "hookswim/helix.h"

#include "hookswim/quadrature.h"
#include "hookswim/vec3.h"

#include <math.h>
#include <stdlib.h>

void hs_helix_eval(const hs_helix *h, double z, double c[3], double d1[3], double d2[3])
{
    double k = 2 * M_PI / h->pitch, th = k * z + h->phase;
    double E = 1, E1 = 0, E2 = 0;
    if (h->kE > 0) {
        double a = h->kE * h->kE, g = exp(-a * z * z);
        E = 1 - g;
        E1 = 2 * a * z * g;
        E2 = (2 * a - 4 * a * a * z * z) * g;
    }
    double A = h->amplitude, s = h->hand, cs = cos(th), sn = sin(th);
    if (c) hs_v3_set(c, z, A * E * cs, s * A * E * sn);
    if (d1) hs_v3_set(d1, 1, A * (E1 * cs - E * k * sn), s * A * (E1 * sn + E * k * cs));
    if (d2)
        hs_v3_set(d2, 0, A * (E2 * cs - 2 * E1 * k * sn - E * k * k * cs),
                  s * A * (E2 * sn + 2 * E1 * k * cs - E * k * k * sn));
}

static double speed(const hs_helix *h, double z)
{
    double d[3];
    hs_helix_eval(h, z, NULL, d, NULL);
    return hs_v3_norm(d);
}

double hs_helix_arclength(const hs_helix *h, double z)
{
    /* composite 8-point Gauss-Legendre, panels of at most pitch/16 */
    double gx[8], gw[8];
    hs_gauss_legendre(8, gx, gw);
    int panels = (int)ceil(fabs(z) / (h->pitch / 16)) + 1;
    double dz = z / panels, s = 0;
    for (int p = 0; p < panels; p++)
        for (int i = 0; i < 8; i++) s += gw[i] * dz * speed(h, (p + gx[i]) * dz);
    return s;
}

double hs_helix_z_at(const hs_helix *h, double s)
{
    double z = s / speed(h, 0.5 * h->pitch); /* a fair first guess */
    for (int it = 0; it < 50; it++) {
        double dz = (hs_helix_arclength(h, z) - s) / speed(h, z);
        z -= dz;
        if (fabs(dz) < 1e-14 * (1 + fabs(z))) break;
    }
    return z;
}

double hs_helix_max_curvature(const hs_helix *h)
{
    int n = (int)ceil(64 * h->z_end / h->pitch) + 2;
    double kmax = 0;
    for (int i = 0; i <= n; i++) {
        double d1[3], d2[3], x[3];
        hs_helix_eval(h, h->z_end * i / n, NULL, d1, d2);
        hs_v3_cross(x, d1, d2);
        double v = hs_v3_norm(d1), kap = hs_v3_norm(x) / (v * v * v);
        if (kap > kmax) kmax = kap;
    }
    return kmax;
}

/* Arc length from z0 to z1, one 16-point Gauss-Legendre panel (short spans only). */
static double span_length(const hs_helix *h, double z0, double z1)
{
    double gx[16], gw[16], s = 0;
    hs_gauss_legendre(16, gx, gw);
    for (int i = 0; i < 16; i++) s += gw[i] * (z1 - z0) * speed(h, z0 + gx[i] * (z1 - z0));
    return s;
}

/* The z beyond z0 at which the arc length from z0 is ds (ds a small step). */
static double advance(const hs_helix *h, double z0, double ds)
{
    double z = z0 + ds / speed(h, z0);
    for (int it = 0; it < 50; it++) {
        double dz = (span_length(h, z0, z) - ds) / speed(h, z);
        z -= dz;
        if (fabs(dz) < 1e-15 * (1 + fabs(z))) break;
    }
    return z;
}

/* Reflect v in the plane normal to u: v - 2 (u.v)/(u.u) u. */
static void reflect(double r[3], const double u[3], const double v[3])
{
    double c = 2 * hs_v3_dot(u, v) / hs_v3_dot(u, u);
    for (int k = 0; k < 3; k++) r[k] = v[k] - c * u[k];
}

hs_status hs_helix_tube(const hs_helix *h, double radius, int n_rings, int around, int part,
                        hs_mesh *m, hs_error *err)
{
    if (n_rings < 3 || n_rings % 2 == 0)
        return hs_error_set(err, HS_EINPUT, "helix: the tube needs an odd number >= 3 of rings");
    double *c = malloc(sizeof(double) * 9 * (size_t)n_rings);
    if (!c) return hs_error_set(err, HS_ENOMEM, "helix: out of memory");
    double *n1 = c + 3 * n_rings, *n2 = c + 6 * n_rings;
    const double L = hs_helix_arclength(h, h->z_end);
    const int sub = 16; /* transport sub-steps per ring spacing */
    double x[3], t[3], r[3];
    hs_helix_eval(h, 0, x, t, NULL);
    hs_v3_normalize(t);
    hs_v3_perp(r, t);
    double z = 0, ds = L / ((n_rings - 1) * sub);
    for (int ring = 0; ring < n_rings; ring++) {
        if (ring > 0) {
            for (int s = 1; s <= sub; s++) {
                double zn = advance(h, z, ds);
                double xn[3], tn[3], v1[3], rl[3], tl[3], v2[3];
                hs_helix_eval(h, zn, xn, tn, NULL);
                hs_v3_normalize(tn);
                hs_v3_sub(v1, xn, x);
                reflect(rl, v1, r);
                reflect(tl, v1, t);
                hs_v3_sub(v2, tn, tl);
                if (hs_v3_dot(v2, v2) > 0) reflect(r, v2, rl);
                else hs_v3_copy(r, rl);
                hs_v3_copy(x, xn);
                hs_v3_copy(t, tn);
                z = zn;
            }
        }
        /* re-orthonormalise against drift */
        double pr = hs_v3_dot(r, t);
        hs_v3_axpy(r, -pr, t);
        hs_v3_normalize(r);
        hs_v3_copy(c + 3 * ring, x);
        hs_v3_copy(n1 + 3 * ring, r);
        hs_v3_cross(n2 + 3 * ring, t, r);
    }
    hs_status st = hs_mesh_tube(c, n1, n2, n_rings, radius, around, part, m, err);
    free(c);
    return st;
}

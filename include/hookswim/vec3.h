/* vec3.h - small 3-vector and 3x3-matrix helpers (header only, double precision).
 *
 * Vectors are double[3]; matrices are double[9] stored row-major (m[3*i + j]).
 */
#ifndef HOOKSWIM_VEC3_H
#define HOOKSWIM_VEC3_H

#include <math.h>

static inline void hs_v3_set(double r[3], double x, double y, double z)
{
    r[0] = x; r[1] = y; r[2] = z;
}
static inline void hs_v3_copy(double r[3], const double a[3])
{
    r[0] = a[0]; r[1] = a[1]; r[2] = a[2];
}
static inline double hs_v3_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline double hs_v3_norm(const double a[3]) { return sqrt(hs_v3_dot(a, a)); }
static inline void hs_v3_add(double r[3], const double a[3], const double b[3])
{
    r[0] = a[0] + b[0]; r[1] = a[1] + b[1]; r[2] = a[2] + b[2];
}
static inline void hs_v3_sub(double r[3], const double a[3], const double b[3])
{
    r[0] = a[0] - b[0]; r[1] = a[1] - b[1]; r[2] = a[2] - b[2];
}
static inline void hs_v3_scale(double r[3], double s, const double a[3])
{
    r[0] = s * a[0]; r[1] = s * a[1]; r[2] = s * a[2];
}
/* r += s a */
static inline void hs_v3_axpy(double r[3], double s, const double a[3])
{
    r[0] += s * a[0]; r[1] += s * a[1]; r[2] += s * a[2];
}
/* r = a x b (r may alias neither a nor b) */
static inline void hs_v3_cross(double r[3], const double a[3], const double b[3])
{
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
}
static inline double hs_v3_dist(const double a[3], const double b[3])
{
    double d[3];
    hs_v3_sub(d, a, b);
    return hs_v3_norm(d);
}
/* Normalises a in place; returns its former length. */
static inline double hs_v3_normalize(double a[3])
{
    double n = hs_v3_norm(a);
    if (n > 0) {
        a[0] /= n; a[1] /= n; a[2] /= n;
    }
    return n;
}
/* r = m a */
static inline void hs_m3_apply(double r[3], const double m[9], const double a[3])
{
    double x = m[0] * a[0] + m[1] * a[1] + m[2] * a[2];
    double y = m[3] * a[0] + m[4] * a[1] + m[5] * a[2];
    double z = m[6] * a[0] + m[7] * a[1] + m[8] * a[2];
    r[0] = x; r[1] = y; r[2] = z;
}
/* r = m^T a */
static inline void hs_m3_apply_t(double r[3], const double m[9], const double a[3])
{
    double x = m[0] * a[0] + m[3] * a[1] + m[6] * a[2];
    double y = m[1] * a[0] + m[4] * a[1] + m[7] * a[2];
    double z = m[2] * a[0] + m[5] * a[1] + m[8] * a[2];
    r[0] = x; r[1] = y; r[2] = z;
}
/* r = a b (r may alias a or b) */
static inline void hs_m3_mul(double r[9], const double a[9], const double b[9])
{
    double t[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            t[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    for (int k = 0; k < 9; k++) r[k] = t[k];
}
/* r = a b^T (r may alias a or b) */
static inline void hs_m3_mul_t(double r[9], const double a[9], const double b[9])
{
    double t[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            t[3 * i + j] = a[3 * i] * b[3 * j] + a[3 * i + 1] * b[3 * j + 1] + a[3 * i + 2] * b[3 * j + 2];
    for (int k = 0; k < 9; k++) r[k] = t[k];
}
static inline void hs_m3_identity(double m[9])
{
    for (int k = 0; k < 9; k++) m[k] = (k % 4 == 0) ? 1.0 : 0.0;
}
/* Rotation matrix R[u]: rotation by the angle |u| about u/|u| (Rodrigues). */
static inline void hs_m3_rotation(double m[9], const double u[3])
{
    double th = hs_v3_norm(u);
    if (th < 1e-300) {
        hs_m3_identity(m);
        return;
    }
    double k[3] = {u[0] / th, u[1] / th, u[2] / th};
    double c = cos(th), s = sin(th), v = 1.0 - c;
    m[0] = c + k[0] * k[0] * v;
    m[1] = k[0] * k[1] * v - k[2] * s;
    m[2] = k[0] * k[2] * v + k[1] * s;
    m[3] = k[1] * k[0] * v + k[2] * s;
    m[4] = c + k[1] * k[1] * v;
    m[5] = k[1] * k[2] * v - k[0] * s;
    m[6] = k[2] * k[0] * v - k[1] * s;
    m[7] = k[2] * k[1] * v + k[0] * s;
    m[8] = c + k[2] * k[2] * v;
}
/* The rotation whose columns are e1 = a/|a|, e2 = b less its part along e1, normalised,
 * and e1 x e2 (axes read back from a file, orthonormal again). */
static inline void hs_m3_from_axes(double m[9], const double a[3], const double b[3])
{
    double e1[3] = {a[0], a[1], a[2]}, e2[3] = {b[0], b[1], b[2]}, e3[3];
    hs_v3_normalize(e1);
    hs_v3_axpy(e2, -hs_v3_dot(e1, e2), e1);
    hs_v3_normalize(e2);
    hs_v3_cross(e3, e1, e2);
    for (int k = 0; k < 3; k++) {
        m[3 * k] = e1[k];
        m[3 * k + 1] = e2[k];
        m[3 * k + 2] = e3[k];
    }
}
/* Some unit vector perpendicular to unit vector a. */
static inline void hs_v3_perp(double r[3], const double a[3])
{
    double t[3] = {0, 0, 0};
    int i = (fabs(a[0]) < fabs(a[1])) ? (fabs(a[0]) < fabs(a[2]) ? 0 : 2)
                                      : (fabs(a[1]) < fabs(a[2]) ? 1 : 2);
    t[i] = 1.0;
    hs_v3_cross(r, a, t);
    hs_v3_normalize(r);
}

#endif

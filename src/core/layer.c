/* layer.c - singular, near-singular and regular single-layer element integrals. */
#include "hookswim/layer.h"

#include "hookswim/greens.h"
#include "hookswim/mesh.h"
#include "hookswim/quadrature.h"
#include "hookswim/vec3.h"

#include <math.h>
#include <stddef.h>

hs_layer_opts hs_layer_opts_default(void)
{
    return (hs_layer_opts){
        .eta_far = 30.0, .eta_near = 1.0, .max_aspect = 3.5, .max_depth = 24, .n_duffy = 8};
}

/* The points of rule r on element g, laid out for vector loops (n_pad >= r->n; the
 * padding repeats point 0 with weight 0). */
static void cache_rule(const hs_elem_geom *g, const hs_tri_rule *r, int n_pad, double s[3][16],
                       double w[6][16])
{
    for (int p = 0; p < n_pad; p++) {
        int q = p < r->n ? p : 0;
        double x[3], N[6], xi = r->p[3 * q], eta = r->p[3 * q + 1];
        double J = hs_elem_map(g, xi, eta, x, NULL, NULL);
        double wJ = p < r->n ? r->p[3 * q + 2] * J : 0.0;
        hs_shape6(xi, eta, N);
        for (int d = 0; d < 3; d++) s[d][p] = x[d];
        for (int k = 0; k < 6; k++) w[k][p] = wJ * N[k];
    }
}

void hs_layer_elem_init(hs_layer_elem *E, const hs_elem_geom *g)
{
    E->g = *g;
    const double *X = g->X;
    hs_elem_map(g, 1.0 / 3, 1.0 / 3, E->centroid, NULL, NULL);
    double r = 0;
    for (int k = 0; k < 6; k++) {
        double d = hs_v3_dist(E->centroid, X + 3 * k);
        if (d > r) r = d;
    }
    E->size = 2 * r;
    cache_rule(g, hs_tri_rule7(), 8, E->s7, E->w7);
    cache_rule(g, hs_tri_rule16(), 16, E->s16, E->w16);
}

static inline void kernel_eval(hs_kernel kernel, const double x0[3], const double x[3], double G[9])
{
    if (kernel == HS_KERNEL_FREE) {
        double v[3] = {x0[0] - x[0], x0[1] - x[1], x0[2] - x[2]};
        hs_stokeslet(v, G);
    } else {
        hs_blake_image(x0, x, G);
    }
}

/* B_k += w N_k G.  The Stokeslet is symmetric: for it B holds 6 entries per k
 * (xx, yy, zz, xy, xz, yz), expanded at the end of hs_layer_integrate. */
static inline void accumulate(double *B, const double N[6], double w, const double G[9],
                              hs_kernel kernel)
{
    if (kernel == HS_KERNEL_FREE) {
        const double g[6] = {G[0], G[4], G[8], G[1], G[2], G[5]};
        for (int k = 0; k < 6; k++) {
            double c = w * N[k];
            double *b = B + 6 * k;
            for (int m = 0; m < 6; m++) b[m] += c * g[m];
        }
        return;
    }
    for (int k = 0; k < 6; k++) {
        double c = w * N[k];
        double *b = B + 9 * k;
        for (int m = 0; m < 9; m++) b[m] += c * G[m];
    }
}

/* The cached rule of n points (n = 8 or 16, a multiple of the vector width) for the
 * Stokeslet, in loops the compiler vectorises (with -fno-math-errno, CMakeLists.txt): the
 * six distinct components of G at every point, then B_k,m += sum_p w_kp G_m(p), point by
 * point into 36 accumulators at once (independent sums, each in the order of the points). */
static void cached_free(const double (*s)[16], const double (*w)[16], int n, const double x0[3],
                        double *B)
{
    double g[6][16];
    for (int p = 0; p < n; p++) {
        double dx = x0[0] - s[0][p], dy = x0[1] - s[1][p], dz = x0[2] - s[2][p];
        double ir = 1.0 / sqrt(dx * dx + dy * dy + dz * dz), ir3 = ir * ir * ir;
        g[0][p] = ir + dx * dx * ir3;
        g[1][p] = ir + dy * dy * ir3;
        g[2][p] = ir + dz * dz * ir3;
        g[3][p] = dx * dy * ir3;
        g[4][p] = dx * dz * ir3;
        g[5][p] = dy * dz * ir3;
    }
    double acc[6][6] = {{0}};
    for (int p = 0; p < n; p++)
        for (int k = 0; k < 6; k++)
            for (int m = 0; m < 6; m++) acc[k][m] += w[k][p] * g[m][p];
    for (int k = 0; k < 6; k++)
        for (int m = 0; m < 6; m++) B[6 * k + m] += acc[k][m];
}

/* The same for the wall image part of Blake's tensor (greens.h, hs_blake_image8: with
 * R = x0 - y*, h = y_3, its eight distinct components).  B holds all nine per k. */
static void cached_image(const double (*s)[16], const double (*w)[16], int n, const double x0[3],
                         double *B)
{
    double g[8][16];
    for (int p = 0; p < n; p++) {
        double gp[8];
        hs_blake_image8(x0[0] - s[0][p], x0[1] - s[1][p], x0[2], s[2][p], gp);
        for (int m = 0; m < 8; m++) g[m][p] = gp[m];
    }
    double acc[6][8] = {{0}};
    for (int p = 0; p < n; p++)
        for (int k = 0; k < 6; k++)
            for (int m = 0; m < 8; m++) acc[k][m] += w[k][p] * g[m][p];
    for (int k = 0; k < 6; k++) {
        const double *a = acc[k];
        double *b = B + 9 * k;
        b[0] += a[0]; b[4] += a[1]; b[8] += a[2];
        b[1] += a[3]; b[3] += a[3];
        b[2] += a[4]; b[5] += a[5];
        b[6] += a[6]; b[7] += a[7];
    }
}

/* A rule on the parametric sub-triangle P (3 points of 2). */
static void sub_rule(const hs_layer_elem *E, const double P[3][2], const hs_tri_rule *r,
                     hs_kernel kernel, const double x0[3], double *B)
{
    double a[2] = {P[1][0] - P[0][0], P[1][1] - P[0][1]};
    double b[2] = {P[2][0] - P[0][0], P[2][1] - P[0][1]};
    double det = fabs(a[0] * b[1] - a[1] * b[0]);
    for (int p = 0; p < r->n; p++) {
        double u = r->p[3 * p], v = r->p[3 * p + 1];
        double xi = P[0][0] + u * a[0] + v * b[0], eta = P[0][1] + u * a[1] + v * b[1];
        double x[3], N[6], G[9];
        double J = hs_elem_map(&E->g, xi, eta, x, NULL, NULL);
        hs_shape6(xi, eta, N);
        kernel_eval(kernel, x0, x, G);
        accumulate(B, N, r->p[3 * p + 2] * det * J, G, kernel);
    }
}

/* Sides whose lengths agree to TIE (relative) count as equally long, and the first in the
 * element's order is cut: the mesh's regular elements have exact ties, which rounding
 * would otherwise break by the frame the element is placed in, so that a part's matrix
 * assembled after a rotation differed from the rotated one by up to 2e-6 of its largest
 * entry (the near-singular rule's own error) instead of rounding (test_assembly). */
#define TIE 1e-9
static void mid2(double m[2], const double a[2], const double b[2])
{
    m[0] = 0.5 * (a[0] + b[0]);
    m[1] = 0.5 * (a[1] + b[1]);
}

/* Adaptive integration of a sub-triangle P not containing the singular point, its
 * corners mapped to xv; t is the point the kernel is near-singular at (x0, or its
 * mirror image).  Pieces closer to t than eta_near times their longest side are cut
 * in two across that side, which also undoes the elongation of the tube's elements. */
static void near_rec(const hs_layer_elem *E, const double P[3][2], const double xv[3][3],
                     const double t[3], hs_kernel kernel, const double x0[3],
                     const hs_layer_opts *o, int depth, double *B)
{
    double e[3], h = 0, c[3];
    int L = 0;
    for (int i = 0; i < 3; i++) {
        e[i] = hs_v3_dist(xv[i], xv[(i + 1) % 3]); /* side i joins corners i and i+1 */
        if (e[i] > h * (1 + TIE)) { h = e[i]; L = i; }
    }
    for (int k = 0; k < 3; k++) c[k] = (xv[0][k] + xv[1][k] + xv[2][k]) / 3;
    double rho = hs_v3_dist(c, t);
    if (rho >= o->eta_near * h || depth >= o->max_depth) {
        sub_rule(E, P, rho >= o->eta_far * h ? hs_tri_rule7() : hs_tri_rule16(), kernel, x0, B);
        return;
    }
    int a = L, b = (L + 1) % 3, d = (L + 2) % 3;
    double m[2], xm[3];
    mid2(m, P[a], P[b]);
    hs_elem_map(&E->g, m[0], m[1], xm, NULL, NULL);
    const double P1[3][2] = {{P[a][0], P[a][1]}, {m[0], m[1]}, {P[d][0], P[d][1]}};
    const double P2[3][2] = {{m[0], m[1]}, {P[b][0], P[b][1]}, {P[d][0], P[d][1]}};
    const double X1[3][3] = {{xv[a][0], xv[a][1], xv[a][2]}, {xm[0], xm[1], xm[2]},
                             {xv[d][0], xv[d][1], xv[d][2]}};
    const double X2[3][3] = {{xm[0], xm[1], xm[2]}, {xv[b][0], xv[b][1], xv[b][2]},
                             {xv[d][0], xv[d][1], xv[d][2]}};
    near_rec(E, P1, X1, t, kernel, x0, o, depth + 1, B);
    near_rec(E, P2, X2, t, kernel, x0, o, depth + 1, B);
}

/* near_rec on P, mapping its corners first. */
static void near_start(const hs_layer_elem *E, const double P[3][2], const double t[3],
                       hs_kernel kernel, const double x0[3], const hs_layer_opts *o, int depth,
                       double *B)
{
    double xv[3][3];
    for (int i = 0; i < 3; i++) hs_elem_map(&E->g, P[i][0], P[i][1], xv[i], NULL, NULL);
    near_rec(E, P, (const double (*)[3])xv, t, kernel, x0, o, depth, B);
}

/* Duffy's collapsed coordinates on a sub-triangle whose corner P[0] is x0. */
static void duffy(const hs_layer_elem *E, const double P[3][2], const double x0[3],
                  const hs_layer_opts *o, double *B)
{
    static _Thread_local double gx[64], gw[64];
    static _Thread_local int gn;
    int n = o->n_duffy;
    if (gn != n) {
        hs_gauss_legendre(n, gx, gw);
        gn = n;
    }
    double a[2] = {P[1][0] - P[0][0], P[1][1] - P[0][1]};
    double c[2] = {P[2][0] - P[1][0], P[2][1] - P[1][1]};
    double det = fabs(a[0] * c[1] - a[1] * c[0]);
    for (int i = 0; i < n; i++) {
        double u = gx[i];
        for (int j = 0; j < n; j++) {
            double v = gx[j];
            double xi = P[0][0] + u * (a[0] + v * c[0]), eta = P[0][1] + u * (a[1] + v * c[1]);
            double x[3], N[6], G[9];
            double J = hs_elem_map(&E->g, xi, eta, x, NULL, NULL);
            hs_shape6(xi, eta, N);
            kernel_eval(HS_KERNEL_FREE, x0, x, G);
            accumulate(B, N, gw[i] * gw[j] * u * det * J, G, HS_KERNEL_FREE);
        }
    }
}

static void sing_rec(const hs_layer_elem *E, const double P[3][2], const double x0[3],
                     const hs_layer_opts *o, int depth, double *B)
{
    double xv[3][3];
    for (int i = 0; i < 3; i++) hs_elem_map(&E->g, P[i][0], P[i][1], xv[i], NULL, NULL);
    double e01 = hs_v3_dist(xv[0], xv[1]), e12 = hs_v3_dist(xv[1], xv[2]),
           e20 = hs_v3_dist(xv[2], xv[0]);
    /* elongation: longest side over the height on it (2/sqrt 3 when equilateral) */
    double hi = fmax(e01, fmax(e12, e20)), d1[3], d2[3], cr[3];
    hs_v3_sub(d1, xv[1], xv[0]);
    hs_v3_sub(d2, xv[2], xv[0]);
    hs_v3_cross(cr, d1, d2);
    double twice_area = hs_v3_norm(cr);
    if (hi * hi <= o->max_aspect * twice_area || depth >= o->max_depth) {
        duffy(E, P, x0, o, B);
        return;
    }
    double m[2];
    if (e12 >= hi * (1 - TIE)) { /* split the side opposite x0: both halves keep x0 as a corner */
        mid2(m, P[1], P[2]);
        const double A[3][2] = {{P[0][0], P[0][1]}, {P[1][0], P[1][1]}, {m[0], m[1]}};
        const double C[3][2] = {{P[0][0], P[0][1]}, {m[0], m[1]}, {P[2][0], P[2][1]}};
        sing_rec(E, A, x0, o, depth + 1, B);
        sing_rec(E, C, x0, o, depth + 1, B);
    } else {
        int k = (e01 >= hi * (1 - TIE)) ? 1 : 2; /* the far end of the long side through x0 */
        int l = 3 - k;
        mid2(m, P[0], P[k]);
        const double A[3][2] = {{P[0][0], P[0][1]}, {m[0], m[1]}, {P[l][0], P[l][1]}};
        const double C[3][2] = {{m[0], m[1]}, {P[k][0], P[k][1]}, {P[l][0], P[l][1]}};
        sing_rec(E, A, x0, o, depth + 1, B);
        near_start(E, C, x0, HS_KERNEL_FREE, x0, o, depth + 1, B);
    }
}

static const double node_xi[6][2] = {{0, 0}, {1, 0}, {0, 1}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}};

static void integrate(const hs_layer_elem *E, const double x0[3], int singular_node,
                      hs_kernel kernel, const hs_layer_opts *o, double *B)
{
    if (kernel == HS_KERNEL_FREE && singular_node >= 0) {
        static const double corner[3][2] = {{0, 0}, {1, 0}, {0, 1}};
        const double *s = node_xi[singular_node];
        if (singular_node < 3) {
            int a = (singular_node + 1) % 3, b = (singular_node + 2) % 3;
            const double P[3][2] = {{s[0], s[1]}, {corner[a][0], corner[a][1]},
                                    {corner[b][0], corner[b][1]}};
            sing_rec(E, P, x0, o, 0, B);
        } else {
            /* midpoint of side (a, b): two pieces meeting at the opposite corner c */
            int a = singular_node - 3, b = (a + 1) % 3, c = (a + 2) % 3;
            const double P1[3][2] = {{s[0], s[1]}, {corner[b][0], corner[b][1]},
                                     {corner[c][0], corner[c][1]}};
            const double P2[3][2] = {{s[0], s[1]}, {corner[c][0], corner[c][1]},
                                     {corner[a][0], corner[a][1]}};
            sing_rec(E, P1, x0, o, 0, B);
            sing_rec(E, P2, x0, o, 0, B);
        }
        return;
    }
    double t[3] = {x0[0], x0[1], kernel == HS_KERNEL_IMAGE ? -x0[2] : x0[2]};
    double d = hs_v3_dist(t, E->centroid);
    if (d >= o->eta_far * E->size) {
        if (kernel == HS_KERNEL_FREE) cached_free((const double (*)[16])E->s7, (const double (*)[16])E->w7, 8, x0, B);
        else cached_image((const double (*)[16])E->s7, (const double (*)[16])E->w7, 8, x0, B);
    } else if (d >= o->eta_near * E->size) {
        if (kernel == HS_KERNEL_FREE) cached_free((const double (*)[16])E->s16, (const double (*)[16])E->w16, 16, x0, B);
        else cached_image((const double (*)[16])E->s16, (const double (*)[16])E->w16, 16, x0, B);
    } else {
        static const double P[3][2] = {{0, 0}, {1, 0}, {0, 1}};
        const double xv[3][3] = {{E->g.X[0], E->g.X[1], E->g.X[2]},
                                 {E->g.X[3], E->g.X[4], E->g.X[5]},
                                 {E->g.X[6], E->g.X[7], E->g.X[8]}};
        near_rec(E, P, xv, t, kernel, x0, o, 0, B);
    }
}

void hs_layer_integrate(const hs_layer_elem *E, const double x0[3], int singular_node,
                        hs_kernel kernel, const hs_layer_opts *o, double B[54])
{
    if (kernel != HS_KERNEL_FREE) {
        integrate(E, x0, singular_node, kernel, o, B);
        return;
    }
    double S[36] = {0};
    integrate(E, x0, singular_node, kernel, o, S);
    for (int k = 0; k < 6; k++) {
        const double *s = S + 6 * k;
        double *b = B + 9 * k;
        b[0] += s[0]; b[4] += s[1]; b[8] += s[2];
        b[1] += s[3]; b[3] += s[3];
        b[2] += s[4]; b[6] += s[4];
        b[5] += s[5]; b[7] += s[5];
    }
}

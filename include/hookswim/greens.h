/* greens.h - Green's functions of Stokes flow (viscosity mu = 1, factor 1/(8 pi) left out).
 *
 * Velocity at x due to a point force F at y:  u_i(x) = G_ij(x, y) F_j / (8 pi mu).
 *
 *   hs_stokeslet:   free-space Stokeslet (Oseen tensor) S_ij(v) = d_ij/|v| + v_i v_j/|v|^3,
 *                   v = x - y.
 *   hs_blake_image: the part Blake (1971) adds for a no-slip wall at z = 0 (fluid z > 0):
 *                   G = S(x - y) + image(x, y), with y* = (y1, y2, -y3), R = x - y*, h = y3,
 *                   image_ij = -S_ij(R) + 2 h M_jk D_ik,  M = diag(1, 1, -1),
 *                   D_ik = h(d_ik/R^3 - 3R_iR_k/R^5) + d_i3 R_k/R^3
 *                          - (d_ik R_3 + R_i d_k3)/R^3 + 3 R_i R_3 R_k/R^5.
 *   hs_blake:       the whole wall-bounded tensor.
 * Tensors are double[9], row-major G[3*i + j].  The functions are inline: they sit in the
 * innermost loop of matrix assembly.
 */
#ifndef HOOKSWIM_GREENS_H
#define HOOKSWIM_GREENS_H

static inline void hs_stokeslet(const double v[3], double G[9])
{
    double r2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    double ir = 1.0 / __builtin_sqrt(r2);
    double ir3 = ir * ir * ir;
    G[0] = ir + v[0] * v[0] * ir3;
    G[4] = ir + v[1] * v[1] * ir3;
    G[8] = ir + v[2] * v[2] * ir3;
    G[1] = G[3] = v[0] * v[1] * ir3;
    G[2] = G[6] = v[0] * v[2] * ir3;
    G[5] = G[7] = v[1] * v[2] * ir3;
}

/* Wall image part of Blake's tensor: x the field point, y the point force (y[2] > 0). */
static inline void hs_blake_image(const double x[3], const double y[3], double G[9])
{
    const double h = y[2];
    const double R[3] = {x[0] - y[0], x[1] - y[1], x[2] + y[2]};
    double R2 = R[0] * R[0] + R[1] * R[1] + R[2] * R[2];
    double iR = 1.0 / __builtin_sqrt(R2);
    double iR3 = iR * iR * iR, iR5 = iR3 * iR * iR;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            double dij = (i == j) ? 1.0 : 0.0;
            double S = dij * iR + R[i] * R[j] * iR3;
            /* D_ij, then the M factor of column j */
            double D = h * (dij * iR3 - 3.0 * R[i] * R[j] * iR5)
                     + ((i == 2) ? R[j] * iR3 : 0.0)
                     - (dij * R[2] + ((j == 2) ? R[i] : 0.0)) * iR3
                     + 3.0 * R[i] * R[2] * R[j] * iR5;
            double m = (j == 2) ? -1.0 : 1.0;
            G[3 * i + j] = -S + 2.0 * h * m * D;
        }
    }
}

/* The image part's eight distinct components for R = x - y* = (R0, R1, z0 + h), h = y_3,
 * z0 = x_3, in the form of layer.c's vector loops (and flow.c's): g = (xx, yy, zz,
 * xy = yx, xz, yz, zx, zy), g[3 a + b] of hs_blake_image rearranged.  With
 * alpha = 6h z0/R^5 - 1/R^3, beta = 1/R + 2h z0/R^3, gamma = 1/R^3 + 6h z0/R^5:
 *     G_ab = R_a R_b alpha - d_ab beta           (a, b in x, y)
 *     G_a3 = R_a (2h/R^3 - R_3 gamma),  G_3a = R_a (2h/R^3 + R_3 alpha)
 *     G_33 = 2h z0/R^3 - 1/R - R_3^2 gamma. */
static inline void hs_blake_image8(double R0, double R1, double z0, double h, double g[8])
{
    double R2 = z0 + h;
    double iR = 1.0 / __builtin_sqrt(R0 * R0 + R1 * R1 + R2 * R2), iR3 = iR * iR * iR;
    double th = 2.0 * h, ths = th * z0 * iR3, thq = 3.0 * th * z0 * iR3 * iR * iR;
    double alpha = thq - iR3, beta = iR + ths, gamma = iR3 + thq;
    double c3 = th * iR3 - R2 * gamma, c3t = th * iR3 + R2 * alpha;
    g[0] = R0 * R0 * alpha - beta;
    g[1] = R1 * R1 * alpha - beta;
    g[2] = ths - iR - R2 * R2 * gamma;
    g[3] = R0 * R1 * alpha;
    g[4] = R0 * c3;
    g[5] = R1 * c3;
    g[6] = R0 * c3t;
    g[7] = R1 * c3t;
}

static inline void hs_blake(const double x[3], const double y[3], double G[9])
{
    double v[3] = {x[0] - y[0], x[1] - y[1], x[2] - y[2]};
    double I[9];
    hs_stokeslet(v, G);
    hs_blake_image(x, y, I);
    for (int k = 0; k < 9; k++) G[k] += I[k];
}

#endif

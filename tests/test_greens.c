/* Blake's wall tensor: zero on the wall, divergence-free, reciprocal, and the known
 * point-particle mobility corrections; the Stokeslet is its free part. */
#include "hookswim/greens.h"
#include "test_util.h"

#include <math.h>

static double max_abs(const double *v, int n)
{
    double m = 0;
    for (int i = 0; i < n; i++) m = fmax(m, fabs(v[i]));
    return m;
}

int main(void)
{
    const double y[3] = {0.3, -0.2, 1.7}; /* the point force */
    double G[9], Gt[9];
    /* on the wall */
    double worst = 0;
    for (int k = 0; k < 10; k++) {
        double x[3] = {-2.0 + 0.45 * k, 1.0 - 0.3 * k, 0.0};
        hs_blake(x, y, G);
        worst = fmax(worst, max_abs(G, 9));
    }
    hs_test(worst < 1e-14, "Blake tensor vanishes on the wall (largest entry %.1e)", worst);

    /* divergence-free in x, by central differences of each column */
    const double x0[3] = {1.1, 0.4, 0.9}, d = 1e-4;
    double div[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++) {
        double xp[3] = {x0[0], x0[1], x0[2]}, xm[3] = {x0[0], x0[1], x0[2]}, Gp[9], Gm[9];
        xp[i] += d;
        xm[i] -= d;
        hs_blake(xp, y, Gp);
        hs_blake(xm, y, Gm);
        for (int j = 0; j < 3; j++) div[j] += (Gp[3 * i + j] - Gm[3 * i + j]) / (2 * d);
    }
    hs_blake(x0, y, G);
    hs_test(max_abs(div, 3) < 1e-7 * max_abs(G, 9), "Blake tensor divergence-free (|div| %.1e)",
            max_abs(div, 3));

    /* reciprocity G_ij(x, y) = G_ji(y, x) */
    hs_blake(x0, y, G);
    hs_blake(y, x0, Gt);
    double asym = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) asym = fmax(asym, fabs(G[3 * i + j] - Gt[3 * j + i]));
    hs_test(asym < 1e-14, "Blake tensor reciprocal (%.1e)", asym);

    /* the image part at x = y: mobility corrections -9a/(16h) and -9a/(8h) of a sphere */
    const double h = 2.5, a = 1.0, p[3] = {0, 0, h};
    double I[9];
    hs_blake_image(p, p, I);
    hs_test_rel(1 + 6 * M_PI * a / (8 * M_PI) * I[0], 1 - 9 * a / (16 * h), 1e-14,
                "parallel mobility correction 1 - 9a/16h");
    hs_test_rel(1 + 6 * M_PI * a / (8 * M_PI) * I[8], 1 - 9 * a / (8 * h), 1e-14,
                "normal mobility correction 1 - 9a/8h");
    hs_test(fabs(I[1]) + fabs(I[2]) + fabs(I[5]) < 1e-15, "image part diagonal at x = y");

    /* far from the wall the image part fades: Blake -> Stokeslet */
    const double yf[3] = {0, 0, 1e6}, xf[3] = {1.0, 0.5, 1e6 + 0.7};
    double S[9], v[3] = {xf[0] - yf[0], xf[1] - yf[1], xf[2] - yf[2]};
    hs_blake(xf, yf, G);
    hs_stokeslet(v, S);
    double dev = 0;
    for (int k = 0; k < 9; k++) dev = fmax(dev, fabs(G[k] - S[k]));
    hs_test(dev < 1e-5 * max_abs(S, 9), "Blake tends to the Stokeslet far from the wall (%.1e)", dev);
    return hs_test_summary();
}

/* quadrature.c - Gauss-Legendre and triangle rules. */
#include "hookswim/quadrature.h"

#include <assert.h>
#include <math.h>

/* Radon's 7-point rule: a = (6 - sqrt 15)/21, b = (6 + sqrt 15)/21. */
#define RA 0.10128650732345633880
#define RB 0.47014206410511508977
#define WA (0.5 * 0.12593918054482715260)
#define WB (0.5 * 0.13239415278850618074)
static const double r7[] = {
    1.0 / 3, 1.0 / 3, 0.5 * 0.225,
    RA, RA, WA, 1 - 2 * RA, RA, WA, RA, 1 - 2 * RA, WA,
    RB, RB, WB, 1 - 2 * RB, RB, WB, RB, 1 - 2 * RB, WB};

/* Dunavant's 16-point degree-8 rule (barycentric orbits). */
#define D1 0.459292588292723156
#define D2 0.170569307751760207
#define D3 0.050547228317030975
#define E1 0.008394777409957605
#define E2 0.263112829634638113
#define E3 0.728492392955404281
#define V0 (0.5 * 0.144315607677787168)
#define V1 (0.5 * 0.095091634267284625)
#define V2 (0.5 * 0.103217370534718250)
#define V3 (0.5 * 0.032458497623198080)
#define V4 (0.5 * 0.027230314174434994)
static const double r16[] = {
    1.0 / 3, 1.0 / 3, V0,
    D1, D1, V1, 1 - 2 * D1, D1, V1, D1, 1 - 2 * D1, V1,
    D2, D2, V2, 1 - 2 * D2, D2, V2, D2, 1 - 2 * D2, V2,
    D3, D3, V3, 1 - 2 * D3, D3, V3, D3, 1 - 2 * D3, V3,
    E1, E2, V4, E2, E1, V4, E1, E3, V4, E3, E1, V4, E2, E3, V4, E3, E2, V4};

const hs_tri_rule *hs_tri_rule7(void)
{
    static const hs_tri_rule r = {7, 5, r7};
    return &r;
}

const hs_tri_rule *hs_tri_rule16(void)
{
    static const hs_tri_rule r = {16, 8, r16};
    return &r;
}

void hs_gauss_legendre(int n, double *x, double *w)
{
    assert(n >= 1 && n <= 64);
    for (int i = 0; i < (n + 1) / 2; i++) {
        double z = cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 1;
        for (int it = 0; it < 100; it++) {
            double p0 = 1, p1 = 0;
            for (int k = 1; k <= n; k++) {
                double p2 = p1;
                p1 = p0;
                p0 = ((2 * k - 1) * z * p1 - (k - 1) * p2) / k;
            }
            dp = n * (z * p0 - p1) / (z * z - 1);
            double dz = p0 / dp;
            z -= dz;
            if (fabs(dz) < 1e-16) break;
        }
        double wi = 2 / ((1 - z * z) * dp * dp);
        x[i] = 0.5 * (1 - z);
        x[n - 1 - i] = 0.5 * (1 + z);
        w[i] = w[n - 1 - i] = 0.5 * wi;
    }
}

/* A sphere near a no-slip wall: normal translation against Brenner's (1961) exact series
 * and rotation about the wall normal against Jeffery (1915); parallel translation
 * follows the Faxen far-field trend.  The error must fall under refinement. */
#include "hookswim/bem.h"
#include "hookswim/mesh.h"
#include "test_util.h"

#include <math.h>
#include <stdio.h>

static double brenner(double h)
{
    double al = acosh(h), s = 0;
    for (int n = 1; n < 200; n++) {
        double t = n * (n + 1.0) / ((2 * n - 1.0) * (2 * n + 3.0)) *
                   ((2 * sinh((2 * n + 1) * al) + (2 * n + 1) * sinh(2 * al)) /
                        (4 * pow(sinh((n + 0.5) * al), 2) - pow((2 * n + 1) * sinh(al), 2)) - 1);
        s += t;
        if (fabs(t) < 1e-16 * fabs(s)) break;
    }
    return 4.0 / 3.0 * sinh(al) * s;
}

static double jeffery(double h)
{
    double al = acosh(h), s = 0;
    for (int n = 1; n < 400; n++) s += pow(1 / sinh(n * al), 3);
    return pow(sinh(al), 3) * s;
}

static void wall_resistance(double h, int level, double R[36])
{
    hs_mesh m = {0};
    hs_error err;
    const double c[3] = {0, 0, h};
    hs_mesh_spheroid(1, 1, c, level, 0, &m, &err);
    hs_bem_opts o = hs_bem_opts_default();
    o.wall = 1;
    if (hs_bem_resistance(&m, &o, c, R, &err)) {
        printf("error: %s\n", err.msg);
        for (int k = 0; k < 36; k++) R[k] = NAN; /* fail every check that reads it */
    }
    hs_mesh_clear(&m);
}

int main(void)
{
    char what[160];
    const double heights[3] = {1.5, 2.0, 4.0};
    for (int k = 0; k < 3; k++) {
        double h = heights[k], err[3];
        for (int L = 2; L <= 4; L++) {
            double R[36];
            wall_resistance(h, L, R);
            int n = hs_mesh_spheroid_nodes(L);
            snprintf(what, sizeof what, "sphere at h/a = %g, normal drag / 6 pi, %d nodes (Brenner)", h, n);
            hs_test_rel(R[14] / (6 * M_PI), brenner(h), 1e-3, what);
            err[L - 2] = fabs(R[14] / (6 * M_PI) - brenner(h)) / brenner(h);
            snprintf(what, sizeof what, "sphere at h/a = %g, torque about the normal / 8 pi, %d nodes (Jeffery)", h, n);
            hs_test_rel(R[35] / (8 * M_PI), jeffery(h), 1e-3, what);
            if (L == 3 && h >= 2.0) {
                double x = 1 / h, fax = 1 / (1 - 9 * x / 16 + x * x * x / 8 - 45 * pow(x, 4) / 256 - pow(x, 5) / 16);
                snprintf(what, sizeof what, "sphere at h/a = %g, parallel drag / 6 pi (Faxen far field)", h);
                hs_test_rel(R[0] / (6 * M_PI), fax, h >= 4 ? 2e-3 : 1e-2, what);
            }
        }
        hs_test(err[1] < err[0] && err[2] < err[1], "h/a = %g: Brenner error falls %.2e %.2e %.2e", h,
                err[0], err[1], err[2]);
    }
    return hs_test_summary();
}

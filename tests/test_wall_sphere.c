/* A sphere near a no-slip wall: normal translation against Brenner's (1961) exact series
 * and rotation about the wall normal against Jeffery (1915); parallel translation
 * follows the Faxen far-field trend.  The error must fall under refinement. */
#include "hookswim/bem.h"
#include "hookswim/mesh.h"
#include "test_util.h"
#include "wall_series.h"

#include <math.h>
#include <stdio.h>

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
            hs_test_rel(R[14] / (6 * M_PI), hs_brenner(h), 1e-3, what);
            err[L - 2] = fabs(R[14] / (6 * M_PI) - hs_brenner(h)) / hs_brenner(h);
            snprintf(what, sizeof what, "sphere at h/a = %g, torque about the normal / 8 pi, %d nodes (Jeffery)", h, n);
            hs_test_rel(R[35] / (8 * M_PI), hs_jeffery(h), 1e-3, what);
            if (L == 3 && h >= 2.0) {
                double fax = hs_faxen(h);
                snprintf(what, sizeof what, "sphere at h/a = %g, parallel drag / 6 pi (Faxen far field)", h);
                hs_test_rel(R[0] / (6 * M_PI), fax, h >= 4 ? 2e-3 : 1e-2, what);
            }
        }
        hs_test(err[1] < err[0] && err[2] < err[1], "h/a = %g: Brenner error falls %.2e %.2e %.2e", h,
                err[0], err[1], err[2]);
    }
    return hs_test_summary();
}

/* Rigid bodies in unbounded fluid against closed forms: the sphere (Stokes) and the
 * prolate spheroid (Chwang & Wu 1975), with the error falling under refinement. */
#include "hookswim/bem.h"
#include "hookswim/mesh.h"
#include "test_util.h"

#include <math.h>
#include <stdio.h>

static void resistance(double a, double b, int level, double R[36])
{
    hs_mesh m = {0};
    hs_error err;
    const double c[3] = {0, 0, 0};
    hs_mesh_spheroid(a, b, c, level, 0, &m, &err);
    hs_bem_opts o = hs_bem_opts_default();
    if (hs_bem_resistance(&m, &o, c, R, &err)) {
        printf("error: %s\n", err.msg);
        for (int k = 0; k < 36; k++) R[k] = NAN; /* fail every check that reads it */
    }
    hs_mesh_clear(&m);
}

/* Chwang & Wu (1975) for semi-axes a > b = c, axis along x: drag and torque factors. */
static void chwang_wu(double a, double b, double exact[4])
{
    double e = sqrt(1 - b * b / (a * a)), L = log((1 + e) / (1 - e)), e3 = e * e * e;
    exact[0] = 6 * M_PI * a * (8.0 / 3) * e3 / (-2 * e + (1 + e * e) * L);
    exact[1] = 6 * M_PI * a * (16.0 / 3) * e3 / (2 * e + (3 * e * e - 1) * L);
    exact[2] = 8 * M_PI * a * a * a * (4.0 / 3) * e3 * (1 - e * e) / (2 * e - (1 - e * e) * L);
    exact[3] = 8 * M_PI * a * a * a * (4.0 / 3) * e3 * (2 - e * e) / (-2 * e + (1 + e * e) * L);
}

int main(void)
{
    char what[160];
    /* Sphere: with the radial element geometry the uniform traction of translation is
     * represented exactly, so drag is a check of the quadrature; rotation is not. */
    double terr[3];
    for (int L = 2; L <= 4; L++) {
        double R[36];
        int n = hs_mesh_spheroid_nodes(L);
        resistance(1, 1, L, R);
        snprintf(what, sizeof what, "sphere drag, %d nodes", n);
        hs_test_rel(R[0], 6 * M_PI, 1e-6, what);
        snprintf(what, sizeof what, "sphere lateral drag, %d nodes", n);
        hs_test_rel(R[14], 6 * M_PI, 1e-6, what);
        snprintf(what, sizeof what, "sphere torque, %d nodes", n);
        hs_test_rel(R[21], 8 * M_PI, 1e-3, what);
        terr[L - 2] = fabs(R[21] - 8 * M_PI) / (8 * M_PI);
        double off = 0;
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++)
                if (i != j) off = fmax(off, fabs(R[6 * i + j]));
        snprintf(what, sizeof what, "sphere R diagonal, %d nodes (largest off-diagonal %.1e)", n, off);
        hs_test(off < 1e-5 * 6 * M_PI, "%s", what);
    }
    hs_test(terr[1] < terr[0] && terr[2] < terr[1], "sphere torque error falls: %.2e %.2e %.2e",
            terr[0], terr[1], terr[2]);

    /* Prolate spheroid of shape A's body: aspect 2, volume 4 pi/3. */
    const double b = pow(2.0, -1.0 / 3), a = 2 * b;
    double ex[4];
    chwang_wu(a, b, ex);
    const char *name[4] = {"axial drag", "transverse drag", "axial torque", "transverse torque"};
    const int idx[4] = {0, 7, 21, 28};
    double err[3][4];
    for (int L = 2; L <= 4; L++) {
        double R[36];
        resistance(a, b, L, R);
        for (int k = 0; k < 4; k++) {
            snprintf(what, sizeof what, "spheroid aspect 2 %s, %d nodes", name[k], hs_mesh_spheroid_nodes(L));
            hs_test_rel(R[idx[k]], ex[k], L == 2 ? 1e-3 : 5e-4, what);
            err[L - 2][k] = fabs(R[idx[k]] - ex[k]) / ex[k];
        }
    }
    for (int k = 0; k < 4; k++)
        hs_test(err[1][k] < err[0][k] && err[2][k] < err[1][k], "spheroid %s error falls: %.2e %.2e %.2e",
                name[k], err[0][k], err[1][k], err[2][k]);
    return hs_test_summary();
}

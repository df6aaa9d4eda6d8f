/* bench_bem - seconds per phase of the shape-A rigid-hook swimmer's BEM system at the
 * default resolution and at 2x and 4x the nodes, on one core; LU GFLOP/s next to this
 * machine's dgemm GFLOP/s.  A benchmark: it prints figures, it asserts nothing. */
#include "hookswim/swimmer.h"
#include "bench_util.h"

#include <cblas.h>
#include <lapacke.h>
#include <stdio.h>
#include <stdlib.h>

static double dgemm_gflops(int n)
{
    double *a = malloc(sizeof(double) * n * n), *b = malloc(sizeof(double) * n * n),
           *c = malloc(sizeof(double) * n * n);
    for (int i = 0; i < n * n; i++) a[i] = b[i] = 1.0 / (1 + i % 7), c[i] = 0;
    double t[5];
    for (int r = 0; r < 5; r++) {
        double t0 = now();
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0, a, n, b, n, 0.0, c, n);
        t[r] = now() - t0;
    }
    free(a); free(b); free(c);
    return 2.0 * n * n * (double)n / median(t, 5) / 1e9;
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 3;
    if (reps < 1) reps = 1;
    threads(1); /* the assembly and OpenBLAS */
    printf("hookswim BEM benchmark: shape-A rigid-hook swimmer, one core, median of %d\n", reps);
    printf("dgemm (n = 1500): %.1f GFLOP/s\n\n", dgemm_gflops(1500));
    printf("%7s %6s %10s %10s %10s %10s %9s %12s\n", "nodes", "n", "assemble/s", "LU/s",
           "solve/s", "total/s", "LU GF/s", "U_star");
    const int targets[3] = {550, 1100, 2200};
    for (int t = 0; t < 3; t++) {
        hs_swimmer_params p;
        hs_swimmer_params_preset(&p, 'A');
        p.hook_model = HS_HOOK_RIGID;
        p.mesh_nodes = targets[t];
        hs_swimmer *s;
        hs_error err;
        hs_mesh m = {0};
        if (hs_swimmer_create(&p, &s, &err) || hs_swimmer_rigid_mesh(s, &m, &err)) {
            fprintf(stderr, "bench_bem: %s\n", err.msg);
            return 1;
        }
        const hs_bem_opts o = hs_bem_opts_default();
        const int n = 3 * m.n_nodes + 7;
        double *A = malloc(sizeof(double) * (size_t)n * n), *rhs = malloc(sizeof(double) * n);
        lapack_int *ipiv = malloc(sizeof(lapack_int) * n);
        double ta[16], tl[16], ts[16];
        hs_rigid_state r = {0};
        int R = reps > 16 ? 16 : reps;
        for (int k = 0; k < R; k++) {
            double t0 = now();
            hs_swimmer_rigid_assemble(s, &o, &m, A, rhs, &err);
            double t1 = now();
            LAPACKE_dgetrf(LAPACK_COL_MAJOR, n, n, A, n, ipiv);
            double t2 = now();
            LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', n, 1, A, n, ipiv, rhs, n);
            double t3 = now();
            ta[k] = t1 - t0; tl[k] = t2 - t1; ts[k] = t3 - t2;
        }
        hs_swimmer_rigid_unpack(rhs, m.n_nodes, &r);
        double a = median(ta, R), l = median(tl, R), sv = median(ts, R);
        printf("%7d %6d %10.4f %10.4f %10.5f %10.4f %9.1f %12.7f\n", m.n_nodes, n, a, l, sv,
               a + l + sv, (2.0 / 3.0) * n * (double)n * n / l / 1e9, r.U_star);
        free(A); free(rhs); free(ipiv);
        hs_mesh_clear(&m);
        hs_swimmer_free(s);
    }
    return 0;
}

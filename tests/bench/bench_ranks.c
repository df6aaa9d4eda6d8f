/* bench_ranks - how compressible the blocks a near-wall time step assembles are: the
 * singular values of the wall's image part and of the body-flagellum cross blocks of the
 * free-space part, for the shape-A swimmer (rigid-hook mesh, default resolution) level
 * with x^B at HEIGHT above the wall, counted above 1e-4, 1e-6, 1e-8 and 1e-10 of each
 * block's largest (LAPACK's dgesdd).  A benchmark: it prints figures.
 * Usage: bench_ranks [HEIGHT] */
#include "hookswim/bem.h"
#include "hookswim/swimmer.h"
#include "bench_util.h"

#include <lapacke.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The singular values of the m x n block at A (leading dimension lda), counted. */
static int ranks(const char *what, const double *A, int m, int n, int lda)
{
    const int k = m < n ? m : n;
    double *B = malloc(sizeof(double) * (size_t)m * n), *S = malloc(sizeof(double) * k);
    if (!B || !S) return 1;
    for (int j = 0; j < n; j++) memcpy(B + (size_t)j * m, A + (size_t)j * lda, sizeof(double) * m);
    int bad = LAPACKE_dgesdd(LAPACK_COL_MAJOR, 'N', m, n, B, m, S, NULL, 1, NULL, 1) != 0;
    if (!bad) {
        printf("%-42s %5d x %-5d %10.3g", what, m, n, S[0]);
        const double tol[4] = {1e-4, 1e-6, 1e-8, 1e-10};
        for (int t = 0; t < 4; t++) {
            int r = 0;
            while (r < k && S[r] > tol[t] * S[0]) r++;
            printf(" %6d", r);
        }
        printf("\n");
    }
    free(B);
    free(S);
    return bad;
}

int main(int argc, char **argv)
{
    double height = argc > 1 ? atof(argv[1]) : 1.0;
    if (!(height > 0)) {
        fprintf(stderr, "usage: bench_ranks [HEIGHT (abar, > 0)]\n");
        return 2;
    }
    hs_swimmer *s;
    hs_error err = {0};
    hs_mesh m;
    bench_wall_mesh("bench_ranks", height, &s, &m);
    const int N = m.n_nodes, n = 3 * N;
    int nb = 0;
    for (int i = 0; i < N; i++) nb += m.node_part[i] == 0;
    const int b = 3 * nb, f = n - b;
    double *A = calloc((size_t)n * n, sizeof(double)), *C = calloc((size_t)n * n, sizeof(double));
    const hs_bem_opts o = hs_bem_opts_default();
    if (!A || !C || hs_bem_assemble_image(&m, &o.layer, A, n, &err) || hs_bem_assemble_parts(&m, &o, 0, 1, C, n, &err) ||
        hs_bem_assemble_parts(&m, &o, 1, 0, C, n, &err)) {
        fprintf(stderr, "bench_ranks: %s\n", A && C ? err.msg : "out of memory");
        return 1;
    }
    printf("hookswim block ranks: shape A (rigid-hook mesh), %d nodes (%d on the body), x^B at %g abar, level\n\n", N,
           nb, height);
    printf("%-42s %13s %10s %6s %6s %6s %6s\n", "block", "rows x cols", "largest", "1e-4", "1e-6", "1e-8", "1e-10");
    int bad = ranks("image part, whole", A, n, n, n) || ranks("image part, body x body", A, b, b, n) ||
              ranks("image part, flagellum x flagellum", A + (size_t)b * n + b, f, f, n) ||
              ranks("image part, body x flagellum", A + (size_t)b * n, b, f, n) ||
              ranks("free-space cross block, body x flagellum", C + (size_t)b * n, b, f, n) ||
              ranks("free-space cross block, flagellum x body", C + b, f, b, n);
    free(A);
    free(C);
    hs_mesh_clear(&m);
    hs_swimmer_free(s);
    return bad;
}

/* bench_assembly - milliseconds per call of the two assemblies a near-wall time step
 * repeats: the wall's image part of every node against every element
 * (hs_bem_assemble_image) and the body-flagellum cross blocks of the free-space part
 * (hs_bem_assemble_parts for body rows against flagellum elements and back), for the
 * shape-A swimmer (rigid-hook mesh, default resolution) level with x^B at 1 abar above the
 * wall, on 1 and on 2 assembly threads (the counts alternate from repeat to repeat; medians).
 * It checks that both thread counts give the same bytes and prints a checksum of the
 * matrices, so that builds can be compared.  A benchmark: it prints figures.
 * Usage: bench_assembly [REPEATS [HEIGHT]] */
#include "hookswim/bem.h"
#include "hookswim/swimmer.h"
#include "bench_util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static double checksum(const double *A, size_t n)
{
    double s = 0;
    for (size_t k = 0; k < n; k++) s += A[k] * (double)(1 + k % 17);
    return s;
}

enum { MAX_REPS = 64 };

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 5;
    double height = argc > 2 ? atof(argv[2]) : 1.0;
    if (reps < 1 || reps > MAX_REPS || !(height > 0)) {
        fprintf(stderr, "usage: bench_assembly [REPEATS (1..%d) [HEIGHT (abar, > 0)]]\n", MAX_REPS);
        return 2;
    }
    hs_swimmer *s;
    hs_error err = {0};
    hs_mesh m;
    bench_wall_mesh("bench_assembly", height, &s, &m);
    const int n = 3 * m.n_nodes;
    const size_t nn = (size_t)n * n;
    const hs_bem_opts o = hs_bem_opts_default();
    double *A[2] = {malloc(sizeof(double) * nn), malloc(sizeof(double) * nn)};
    double *C[2] = {malloc(sizeof(double) * nn), malloc(sizeof(double) * nn)};
    if (!A[0] || !A[1] || !C[0] || !C[1]) {
        fprintf(stderr, "bench_assembly: out of memory\n");
        return 1;
    }
    double ti[2][MAX_REPS], tc[2][MAX_REPS], ci[2][MAX_REPS], cc[2][MAX_REPS];
    int bad = 0;
    for (int r = 0; r < reps && !bad; r++)
        for (int k = 0; k < 2 && !bad; k++) {
            int t = r % 2 ? 1 - k : k; /* 1, 2, then 2, 1, ... */
            threads(t + 1);
            memset(A[t], 0, sizeof(double) * nn);
            memset(C[t], 0, sizeof(double) * nn);
            double t0 = now(), c0 = cpu_now();
            bad = hs_bem_assemble_image(&m, &o.layer, A[t], n, &err);
            double t1 = now(), c1 = cpu_now();
            bad = bad || hs_bem_assemble_parts(&m, &o, 0, 1, C[t], n, &err) ||
                  hs_bem_assemble_parts(&m, &o, 1, 0, C[t], n, &err);
            ti[t][r] = t1 - t0;
            tc[t][r] = now() - t1;
            ci[t][r] = c1 - c0;
            cc[t][r] = cpu_now() - c1;
        }
    if (bad) {
        fprintf(stderr, "bench_assembly: %s\n", err.msg);
        return 1;
    }
    printf("hookswim assembly benchmark: shape A (rigid-hook mesh), %d nodes, %d elements, x^B at "
           "%g abar, median of %d\n\n", m.n_nodes, m.n_elems, height, reps);
    printf("%7s %10s %10s %10s %10s\n", "threads", "image/ms", "cpu/ms", "cross/ms", "cpu/ms");
    double mi[2], mc[2];
    for (int t = 0; t < 2; t++) {
        mi[t] = median(ti[t], reps);
        mc[t] = median(tc[t], reps);
        printf("%7d %10.2f %10.2f %10.2f %10.2f\n", t + 1, 1e3 * mi[t], 1e3 * median(ci[t], reps),
               1e3 * mc[t], 1e3 * median(cc[t], reps));
    }
    printf("%7s %10.2f %10s %10.2f\n", "1/2", mi[0] / mi[1], "", mc[0] / mc[1]);
    int same = !memcmp(A[0], A[1], sizeof(double) * nn) && !memcmp(C[0], C[1], sizeof(double) * nn);
    printf("\n1 and 2 threads give the same bytes: %s\n", same ? "yes" : "NO");
    printf("checksums: image %.17g, cross %.17g\n", checksum(A[0], nn), checksum(C[0], nn));
    free(A[0]); free(A[1]); free(C[0]); free(C[1]);
    hs_mesh_clear(&m);
    hs_swimmer_free(s);
    return same ? 0 : 1;
}

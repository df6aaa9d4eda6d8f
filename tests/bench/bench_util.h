/* bench_util.h - what the benchmarks share: a wall clock, a median, the thread count (the
 * assembly's and OpenBLAS's, parallel.h), and an observer that counts Newton iterations. */
#ifndef HOOKSWIM_BENCH_UTIL_H
#define HOOKSWIM_BENCH_UTIL_H

#include "hookswim/parallel.h"
#include "hookswim/stepper.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static inline double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static inline int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median of v[0..n) (sorts v). */
static inline double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static inline void threads(int n) { hs_parallel_set_threads(n); }

static inline int count_newton(const hs_state *s, void *user)
{
    *(long *)user += s->newton;
    return 0;
}

#ifdef HOOKSWIM_BEM_H
/* The shape-A swimmer's rigid-hook mesh (default resolution), level with x^B at `height`
 * above the wall z = 0 (include bem.h and swimmer.h first).  Exits with a message when it
 * cannot be built. */
static inline void bench_wall_mesh(const char *prog, double height, hs_swimmer **s, hs_mesh *m)
{
    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, 'A');
    p.hook_model = HS_HOOK_RIGID;
    hs_error err = {0};
    *m = (hs_mesh){0};
    if (hs_swimmer_create(&p, s, &err) || hs_swimmer_rigid_mesh(*s, m, &err)) {
        fprintf(stderr, "%s: %s\n", prog, err.msg);
        exit(1);
    }
    const double id[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, up[3] = {0, 0, height};
    hs_mesh_transform(m, 0, id, up);
    hs_mesh_transform(m, 1, id, up);
}
#endif

#endif

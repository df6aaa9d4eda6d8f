/* bench_util.h - what the benchmarks share: a wall clock, a median, the thread count (the
 * assembly's and OpenBLAS's, parallel.h), and an observer that counts Newton iterations. */
#ifndef HOOKSWIM_BENCH_UTIL_H
#define HOOKSWIM_BENCH_UTIL_H

#include "hookswim/parallel.h"
#include "hookswim/stepper.h"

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

#endif

/* bench_util.h - what the benchmarks share: a wall clock, OpenBLAS's thread count (found
 * at run time, so that the benchmarks build against any BLAS), and an observer that
 * counts Newton iterations. */
#ifndef HOOKSWIM_BENCH_UTIL_H
#define HOOKSWIM_BENCH_UTIL_H

#include "hookswim/stepper.h"

#include <dlfcn.h>
#include <stdint.h>
#include <time.h>

static inline double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static inline void threads(int n)
{
    void (*set)(int) = (void (*)(int))(uintptr_t)dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
    if (set) set(n);
}

static inline int count_newton(const hs_state *s, void *user)
{
    *(long *)user += s->newton;
    return 0;
}

#endif

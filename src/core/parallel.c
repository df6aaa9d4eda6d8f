/* parallel.c - the thread count, and a parallel loop on threads started per call. */
#include "hookswim/parallel.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <unistd.h>

static atomic_int threads; /* 0: the default */

void hs_parallel_set_threads(int n)
{
    atomic_store(&threads, n > HS_PARALLEL_MAX ? HS_PARALLEL_MAX : n > 0 ? n : 0);
    if (n <= 0) return;
    /* looked up at run time, so that any BLAS links (OpenBLAS reads its environment at
     * start-up; this changes it later) */
    void (*set)(int) = (void (*)(int))(uintptr_t)dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
    if (set) set(n);
}

int hs_parallel_threads(void)
{
    int n = atomic_load(&threads);
    if (n > 0) return n;
    const char *env = getenv("OMP_NUM_THREADS");
    long v = env ? strtol(env, NULL, 10) : 0;
    if (v <= 0) v = sysconf(_SC_NPROCESSORS_ONLN);
    return v < 1 ? 1 : v > HS_PARALLEL_MAX ? HS_PARALLEL_MAX : (int)v;
}

typedef struct job {
    atomic_int next; /* the next task not yet taken */
    int n_tasks;
    hs_parallel_task *task;
    void *ctx;
} job;

typedef struct worker {
    job *j;
    int w;
} worker;

static void *work(void *arg)
{
    const worker *me = arg;
    for (int t; (t = atomic_fetch_add(&me->j->next, 1)) < me->j->n_tasks;)
        me->j->task(me->j->ctx, t, me->w);
    return NULL;
}

void hs_parallel_for(int n_tasks, int workers, hs_parallel_task *task, void *ctx)
{
    job j = {.n_tasks = n_tasks, .task = task, .ctx = ctx};
    atomic_init(&j.next, 0);
    if (workers > n_tasks) workers = n_tasks;
    if (workers > HS_PARALLEL_MAX) workers = HS_PARALLEL_MAX;
    pthread_t id[HS_PARALLEL_MAX];
    worker wk[HS_PARALLEL_MAX];
    int started = 1; /* the caller is worker 0 */
    for (; started < workers; started++) {
        wk[started] = (worker){&j, started};
        if (pthread_create(&id[started], NULL, work, &wk[started])) break;
    }
    wk[0] = (worker){&j, 0};
    work(&wk[0]);
    for (int w = 1; w < started; w++) pthread_join(id[w], NULL);
}

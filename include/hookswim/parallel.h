/* parallel.h - the threads hookswim computes with.
 *
 * The matrix assembly (bem.h) cuts its work into tasks (pieces of target nodes) and runs
 * them on threads started for the call and joined before it returns, none left waiting
 * or spinning between calls.  A task's result does not depend on the thread that runs
 * it, so results are bitwise the same on 1 or many threads.  The dense LU and solves run
 * on OpenBLAS's own threads.
 *
 * Default: OMP_NUM_THREADS when it is set to a positive number (hookswim study sets it
 * for each point), else one thread per online core.  OpenBLAS keeps its own default
 * (OPENBLAS_NUM_THREADS, else one per core) until hs_parallel_set_threads is called.
 */
#ifndef HOOKSWIM_PARALLEL_H
#define HOOKSWIM_PARALLEL_H

enum { HS_PARALLEL_MAX = 64 }; /* at most this many threads */

/* Sets the assembly's thread count (at most HS_PARALLEL_MAX) and OpenBLAS's (when the
 * OpenBLAS in the process has openblas_set_num_threads) to n; n <= 0 returns the
 * assembly to the default and leaves OpenBLAS as it is. */
void hs_parallel_set_threads(int n);

/* The assembly's thread count now (1 .. HS_PARALLEL_MAX). */
int hs_parallel_threads(void);

/* Runs task(ctx, t, w) for every t in 0 .. n_tasks - 1 on at most `workers` threads, the
 * caller's among them, each taking the next task not yet taken; w (0 .. workers - 1)
 * names the thread, for scratch space of its own.  Returns when all are done.  When a
 * thread cannot be started the others do its share. */
typedef void hs_parallel_task(void *ctx, int t, int w);
void hs_parallel_for(int n_tasks, int workers, hs_parallel_task *task, void *ctx);

#endif

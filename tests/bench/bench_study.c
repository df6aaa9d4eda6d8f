/* bench_study - the throughput of a study (points per hour) with one worker and with two,
 * and with each point's BLAS threads set by `hookswim study` or forced by the caller:
 *
 *   jobs 1, OPENBLAS_NUM_THREADS=1      (one core: the baseline)
 *   jobs 1, threads as study sets them (all cores to the one point)
 *   jobs 2, threads as study sets them (one core to each point)
 *   jobs 2, OPENBLAS_NUM_THREADS=<cores> (oversubscribed: each point's LU on every core)
 *
 * The points are short near-wall runs of the elastic hook (shape A from its free steady
 * hook at h = 1 abar, k^H = 0.8, 0.9, ..., dt = 0.01 tau), the kind of point Figs. 8 and 9
 * are made of.  Every variant runs the same points in a fresh directory, through the
 * hookswim executable, as a user would.  A benchmark: it prints figures, it asserts nothing.
 *
 * Usage: bench_study [POINTS [DURATION [NODES]]]   (defaults 6, 0.5 tau, 300) */
#include "bench_util.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef HS_HOOKSWIM_EXE
#define HS_HOOKSWIM_EXE "hookswim"
#endif

/* Writes DIR/study.ini for n points. */
static int write_study(const char *dir, int n, double duration, int nodes)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/study.ini", dir);
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    fprintf(f, "[study]\nvary = hook.stiffness\nvalues = ");
    for (int i = 0; i < n; i++) fprintf(f, "%s%g", i ? ", " : "", 0.8 + 0.1 * i);
    fprintf(f, "\nset = swimmer.shape=A\nset = wall.enabled=1\nset = initial.hook=steady\n"
               "set = initial.height=1.0\nset = mesh.nodes=%d\nset = time.duration=%g\n", nodes, duration);
    return fclose(f);
}

/* Runs `hookswim study DIR --jobs J` with OPENBLAS_NUM_THREADS=threads (0: unset); returns
 * its wall time in seconds, or -1. */
static double run_study(const char *dir, int jobs, int threads)
{
    fflush(stdout); /* or the child inherits what is buffered */
    double t0 = now();
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        char j[16], th[16];
        snprintf(j, sizeof j, "%d", jobs);
        unsetenv("OMP_NUM_THREADS");
        if (threads > 0) {
            snprintf(th, sizeof th, "%d", threads);
            setenv("OPENBLAS_NUM_THREADS", th, 1);
        } else {
            unsetenv("OPENBLAS_NUM_THREADS");
        }
        if (!freopen("/dev/null", "w", stdout)) _exit(127);
        execlp(HS_HOOKSWIM_EXE, HS_HOOKSWIM_EXE, "study", dir, "--jobs", j, (char *)NULL);
        _exit(127);
    }
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return -1;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? now() - t0 : -1;
}

int main(int argc, char **argv)
{
    int n = argc > 1 ? atoi(argv[1]) : 6, nodes = argc > 3 ? atoi(argv[3]) : 300;
    double duration = argc > 2 ? atof(argv[2]) : 0.5;
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    if (n < 1 || n > 40 || !(duration > 0) || nodes < 100) {
        fprintf(stderr, "usage: bench_study [POINTS (1-40) [DURATION (tau, > 0) [NODES (>= 100)]]]\n");
        return 2;
    }
    const char *tmp = getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
    printf("hookswim study throughput: %d near-wall points (shape A, k^H from 0.8, %d nodes, %.3g tau each), "
           "%ld cores, %s\n\n", n, nodes, duration, cores, HS_HOOKSWIM_EXE);
    printf("%-5s %-22s %9s %12s %9s\n", "jobs", "BLAS threads per point", "wall/s", "points/hour", "vs base");
    struct {
        int jobs, threads;
        const char *what;
    } v[4] = {{1, 1, "1 (forced)"},
              {1, 0, "study's share"},
              {2, 0, "study's share"},
              {2, (int)cores, "all cores (forced)"}};
    double base = 0;
    for (int k = 0; k < 4; k++) {
        char dir[1100];
        snprintf(dir, sizeof dir, "%.1000s/hookswim-bench-study.XXXXXX", tmp);
        if (!mkdtemp(dir) || write_study(dir, n, duration, nodes)) {
            fprintf(stderr, "bench_study: cannot make a study in %s: %s\n", tmp, strerror(errno));
            return 1;
        }
        double t = run_study(dir, v[k].jobs, v[k].threads);
        char cmd[1200];
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
        if (system(cmd)) fprintf(stderr, "bench_study: could not remove %s\n", dir);
        if (t < 0) {
            fprintf(stderr, "bench_study: the study failed (is %s built?)\n", HS_HOOKSWIM_EXE);
            return 1;
        }
        double rate = 3600.0 * n / t;
        if (k == 0) base = rate;
        char ratio[16] = "";
        if (base > 0) snprintf(ratio, sizeof ratio, "%.2f", rate / base);
        printf("%-5d %-22s %9.1f %12.1f %9s\n", v[k].jobs, v[k].what, t, rate, ratio);
        fflush(stdout);
    }
    printf("\n(\"vs base\": throughput over the first row's, one worker on one core)\n");
    return 0;
}

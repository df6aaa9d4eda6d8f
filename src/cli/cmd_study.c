/* cmd_study.c - `hookswim study DIR`: runs a study's points (study.h), each a
 * `hookswim run` process, --jobs at a time; under mpirun the ranks share the points;
 * --slurm writes a job-array script instead.  Finished points are skipped, interrupted
 * ones resumed from their checkpoints, so a study can be stopped and started again. */
#include "cli.h"

#include "hookswim/lock.h"
#include "hookswim/study.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#ifdef HS_HAVE_MPI
#include <mpi.h>
#endif

extern char **environ;

static volatile sig_atomic_t stop_signal;
static void on_signal(int sig) { stop_signal = sig; }

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

typedef struct child {
    pid_t pid;
    int point;
    double t0;
} child;

/* The points' environment: this one, plus OPENBLAS_NUM_THREADS and OMP_NUM_THREADS (unless
 * set) sharing the cores among the points running at once on this machine (jobs, times the
 * MPI ranks on this node).  Without it each point's LU takes every core, and two points on
 * two cores run four busy-waiting BLAS threads.  Returns NULL when out of memory. */
static char **point_environ(int jobs)
{
    int local = 1;
    const char *ls = getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
    if (ls && atoi(ls) > 0) local = atoi(ls);
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    long share = cores / ((long)jobs * local);
    if (share < 1) share = 1;
    static char blas[48], omp[48];
    snprintf(blas, sizeof blas, "OPENBLAS_NUM_THREADS=%ld", share);
    snprintf(omp, sizeof omp, "OMP_NUM_THREADS=%ld", share);
    size_t n = 0;
    while (environ[n]) n++;
    char **env = malloc(sizeof(char *) * (n + 3));
    if (!env) return NULL;
    memcpy(env, environ, sizeof(char *) * n);
    if (!getenv("OPENBLAS_NUM_THREADS")) env[n++] = blas;
    if (!getenv("OMP_NUM_THREADS")) env[n++] = omp;
    env[n] = NULL;
    return env;
}

/* Starts point i: `run POINT.ini --out POINTDIR --force` (the point's folder is the
 * study's: what an attempt killed before its first checkpoint left there goes), or
 * `run --resume POINTDIR` when it has a checkpoint; its stdout and stderr go to DIR/points/NNN.log.  The point's lock (lock_fd,
 * taken by the caller) passes to the run, which adopts it (lock.h).  Returns the pid or -1. */
static pid_t start_point(char *exe, const hs_study *s, int i, int resume, char **env, int lock_fd)
{
    /* the lock's descriptor without close-on-exec, for this child only: the study starts
     * its children one at a time and closes it at once, so no other child inherits it */
    int inherit = fcntl(lock_fd, F_DUPFD, 10);
    if (inherit < 0) return -1;
    size_t n_env = 0;
    while (env[n_env]) n_env++;
    char **child_env = malloc(sizeof(char *) * (n_env + 2)), lock_var[64];
    if (!child_env) {
        close(inherit);
        return -1;
    }
    snprintf(lock_var, sizeof lock_var, "%s=%d", HS_LOCK_FD_ENV, inherit);
    memcpy(child_env, env, sizeof(char *) * n_env);
    child_env[n_env] = lock_var;
    child_env[n_env + 1] = NULL;
    char ini[1200], dir[1100], log[1200], run[] = "run", out[] = "--out", res[] = "--resume", force[] = "--force";
    hs_study_point_ini(s, i, ini, sizeof ini);
    hs_study_point_dir(s, i, dir, sizeof dir);
    snprintf(log, sizeof log, "%s/points/%03d.log", s->dir, i);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log, O_WRONLY | O_CREAT | O_APPEND, 0666);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    char *argv_run[] = {exe, run, ini, out, dir, force, NULL}; /* what a point to do holds is an attempt's */
    char *argv_resume[] = {exe, run, res, dir, NULL};
    pid_t pid;
    int rc = posix_spawn(&pid, exe, &fa, NULL, resume ? argv_resume : argv_run, child_env);
    posix_spawn_file_actions_destroy(&fa);
    close(inherit);
    free(child_env);
    return rc ? -1 : pid;
}

/* The first of the points todo not started yet that can start: a stopped one (it resumes)
 * or one whose source is settled (study.h: hs_study_source); -1 if none can. */
static int next_ready(const hs_study *s, const int *todo, int n_todo, const unsigned char *started)
{
    for (int k = 0; k < n_todo; k++) {
        if (started[k]) continue;
        int from;
        if (hs_study_point_status(s, todo[k]).state != HS_POINT_TODO || hs_study_source(s, todo[k], &from)) return k;
    }
    return -1;
}

/* Whether one of the points left waits for a source another process runs (its lock
 * taken) or will run (another MPI rank's, of size ranks): then waiting makes sense.
 * Otherwise *point and *from name one that waits for nobody. */
static int waiting_elsewhere(const hs_study *s, const int *todo, int n_todo, const unsigned char *started, int rank,
                             int size, int *point, int *from)
{
    for (int k = 0; k < n_todo; k++) {
        if (started[k] || hs_study_source(s, todo[k], from)) continue;
        if (*from % size != rank) return 1;
        char dir[1100];
        int fd = -1;
        hs_error e = {0};
        hs_study_point_dir(s, *from, dir, sizeof dir);
        hs_status st = hs_lock_dir(dir, &fd, NULL, &e);
        if (st == HS_EBUSY) return 1;
        if (!st) hs_lock_release(fd);
        *point = todo[k];
    }
    return 0;
}

static void progress(const hs_study *s, int done, int failed, int running, int todo, double mean, int jobs, int final)
{
    double eta = mean > 0 ? mean * ceil((double)(todo + running) / (jobs > 0 ? jobs : 1)) : NAN;
    char e[32];
    fprintf(stderr, "\rhookswim: study %s: %d/%d done, %d running, %d failed, ETA %s   %s", s->dir, done, s->n,
            running, failed, hs_cli_eta(eta, e, sizeof e), final ? "\n" : "");
    fflush(stderr);
}

/* The first character of s that a job script cannot carry unquoted (white space, quotes,
 * a backslash, $, ` and those of extra), or 0. */
static char unsafe_char(const char *s, const char *extra)
{
    for (; *s; s++)
        if (isspace((unsigned char)*s) || strchr("'\"\\$`", *s) || strchr(extra, *s)) return *s;
    return 0;
}

/* Writes DIR/study.slurm: a job array of the points, with the study's directory and the
 * executable as absolute paths, so that the script runs from wherever it is submitted. */
static int write_slurm(const hs_study *s, const char *exe)
{
    char dir[PATH_MAX], path[PATH_MAX + 16];
    if (!realpath(s->dir, dir)) {
        fprintf(stderr, "hookswim: %s: %s\n", s->dir, strerror(errno));
        return HS_EXIT_INPUT;
    }
    /* #SBATCH lines take no quoting: a path they cannot carry is refused, not mangled */
    char c;
    if ((c = unsafe_char(dir, "%"))) {
        fprintf(stderr, "hookswim: study --slurm: the study's path '%s' holds '%c', which a job script's "
                "#SBATCH lines cannot carry; move the study to a path without spaces, quotes, $, ` or %%\n", dir, c);
        return HS_EXIT_INPUT;
    }
    if ((c = unsafe_char(exe, ""))) {
        fprintf(stderr, "hookswim: study --slurm: the executable's path '%s' holds '%c'; install hookswim "
                "where the path has no spaces or quotes\n", exe, c);
        return HS_EXIT_INPUT;
    }
    snprintf(path, sizeof path, "%s/study.slurm", dir);
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "hookswim: %s: %s\n", path, strerror(errno));
        return HS_EXIT_INPUT;
    }
    fprintf(f,
            "#!/bin/bash\n"
            "# Slurm job array for the study in %s: one task per point.\n"
            "# Submit from anywhere: sbatch %s\n"
            "# A task whose point is done returns at once; a stopped one resumes from its\n"
            "# checkpoint, so the array can be submitted again after a time limit.\n"
            "#SBATCH --job-name=hookswim-study\n"
            "%s"
            "#SBATCH --array=0-%d%s\n"
            "#SBATCH --ntasks=1\n"
            "#SBATCH --cpus-per-task=1\n"
            "#SBATCH --time=24:00:00\n"
            "#SBATCH --output=%s/points/slurm-%%a.out\n"
            "#SBATCH --signal=TERM@120\n"
            "export OPENBLAS_NUM_THREADS=1\n"
            "srun %s study %s --point \"$SLURM_ARRAY_TASK_ID\"\n",
            dir, path,
            s->cont ? "# The points continue from earlier ones (study.ini: continue), so they run one at a\n"
                      "# time, in order (%1).\n" : "",
            s->n - 1, s->cont ? "%1" : "", dir, exe, dir);
    int bad = fclose(f) != 0;
    if (bad) {
        fprintf(stderr, "hookswim: %s: writing failed\n", path);
        return HS_EXIT_COMPUTE;
    }
    printf("%s: a job array of %d tasks (sbatch %s)\n", path, s->n, path);
    return 0;
}

int hs_cli_study_run(const char *dir, int jobs, int jobs_given, int show, const int *only, int n_only, int slurm)
{
    hs_study s;
    hs_error err = {0};
    if (hs_cli_dry_run) { /* a study an earlier command would write need not exist yet */
        char ini[4096];
        struct stat sb;
        snprintf(ini, sizeof ini, "%s/study.ini", dir);
        if (stat(ini, &sb)) return 0;
    }
    if (hs_study_load(dir, &s, &err)) {
        fprintf(stderr, "hookswim: %s\n", err.msg);
        return HS_EXIT_INPUT;
    }
    unsigned char wanted[HS_STUDY_MAX_POINTS]; /* the points asked for (all without --point) */
    memset(wanted, !n_only, sizeof wanted);
    for (int k = 0; k < n_only; k++) {
        if (only[k] < 0 || only[k] >= s.n) {
            fprintf(stderr, "hookswim: study --point %d: the study has points 0 to %d\n", only[k], s.n - 1);
            return HS_EXIT_INPUT;
        }
        wanted[only[k]] = 1;
    }
    if (hs_cli_dry_run) return 0;
    char exe[1024];
    ssize_t l = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (l <= 0) {
        fprintf(stderr, "hookswim: study: cannot find its own executable\n");
        return HS_EXIT_COMPUTE;
    }
    exe[l] = 0;
    if (slurm) return write_slurm(&s, exe);
    if (hs_study_seal(&s, &err)) { /* the settings every point runs with, kept */
        fprintf(stderr, "hookswim: %s\n", err.msg);
        return HS_EXIT_COMPUTE;
    }
    if (jobs <= 0) jobs = (int)sysconf(_SC_NPROCESSORS_ONLN);

    int rank = 0, size = 1;
#ifdef HS_HAVE_MPI
    /* only under a launcher: a plain run stays a plain process */
    int mpi = !n_only && (getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK"));
    if (mpi) {
        MPI_Init(NULL, NULL);
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        MPI_Comm_size(MPI_COMM_WORLD, &size);
        if (!jobs_given) jobs = 1; /* a rank a core: mpirun -np sets the parallelism */
        if (rank != 0) show = 0;
    }
#endif
    (void)jobs_given;
    struct sigaction sa = {0};
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    /* this process's share: point i belongs to rank i mod size */
    int todo[HS_STUDY_MAX_POINTS], n_todo = 0, done = 0, failed = 0;
    for (int i = 0; i < s.n; i++) {
        hs_point_status ps = hs_study_point_status(&s, i);
        if (ps.state == HS_POINT_DONE) done++;
        else if (ps.state == HS_POINT_FAILED) failed++;
        else if (wanted[i] && i % size == rank) todo[n_todo++] = i;
    }
    child kids[256];
    int running = 0, left = n_todo, rc = 0, finished_here = 0, forwarded = 0, elsewhere = 0;
    unsigned char started[HS_STUDY_MAX_POINTS] = {0}; /* by the index into todo */
    double spent = 0;
    if (jobs > 256) jobs = 256;
    char **env = point_environ(jobs);
    while ((left && !stop_signal) || running) {
        int ready;
        while (!stop_signal && running < jobs && (ready = next_ready(&s, todo, n_todo, started)) >= 0) {
            int i = todo[ready], lock_fd = -1;
            started[ready] = 1;
            left--;
            /* one writer a point: a point another process runs (a second study, a rank,
             * a Slurm task) is left to it; the lock passes to this point's run */
            char pdir[1100];
            snprintf(pdir, sizeof pdir, "%s/points", s.dir);
            mkdir(pdir, 0777); /* its failure shows in the point's below */
            hs_study_point_dir(&s, i, pdir, sizeof pdir);
            if (mkdir(pdir, 0777) && errno != EEXIST) {
                fprintf(stderr, "\nhookswim: study: %s: cannot create: %s\n", pdir, strerror(errno));
                rc = HS_EXIT_COMPUTE;
                stop_signal = SIGTERM;
                break;
            }
            hs_status lst = hs_lock_dir(pdir, &lock_fd, NULL, &err);
            if (lst == HS_EBUSY) {
                elsewhere++;
                continue;
            }
            if (lst) {
                fprintf(stderr, "\nhookswim: study: %s\n", err.msg);
                rc = HS_EXIT_COMPUTE;
                stop_signal = SIGTERM;
                break;
            }
            hs_point_status ps = hs_study_point_status(&s, i);
            if (ps.state == HS_POINT_DONE || ps.state == HS_POINT_FAILED) { /* another worker did it */
                hs_lock_release(lock_fd);
                continue;
            }
            int resume = ps.state == HS_POINT_PARTIAL;
            if (!resume && hs_study_write_point_scene(&s, i, &err)) {
                hs_lock_release(lock_fd);
                fprintf(stderr, "\nhookswim: %s\n", err.msg);
                rc = HS_EXIT_COMPUTE;
                stop_signal = SIGTERM;
                break;
            }
            pid_t pid = env ? start_point(exe, &s, i, resume, env, lock_fd) : -1;
            hs_lock_release(lock_fd); /* the run holds it now */
            if (pid < 0) {
                fprintf(stderr, "\nhookswim: study: cannot start %s for point %d\n", exe, i);
                rc = HS_EXIT_COMPUTE;
                stop_signal = SIGTERM;
                break;
            }
            kids[running++] = (child){pid, i, now()};
        }
        if (show) progress(&s, done, failed, running, left, finished_here ? spent / finished_here : NAN, jobs, 0);
        if (!running) {
            if (!left || stop_signal) break;
            /* the points left continue from points this process does not run */
            int i = -1, from = -1;
            if (!waiting_elsewhere(&s, todo, n_todo, started, rank, size, &i, &from)) {
                fprintf(stderr, "\nhookswim: study: point %d continues from point %d, which is not done and not "
                        "running (run it first, or the whole study)\n", i, from);
                rc = HS_EXIT_INPUT;
                break;
            }
            sleep(2); /* another process (a rank, a task, a second study) runs it */
            continue;
        }
        if (stop_signal && !forwarded) { /* the running points checkpoint and stop */
            for (int k = 0; k < running; k++) kill(kids[k].pid, SIGTERM);
            forwarded = 1;
        }
        int status;
        pid_t pid = waitpid(-1, &status, 0);
        if (pid < 0) {
            if (errno == EINTR) continue;
            break;
        }
        for (int k = 0; k < running; k++) {
            if (kids[k].pid != pid) continue;
            hs_point_status ps = hs_study_point_status(&s, kids[k].point);
            if (ps.state == HS_POINT_DONE) {
                done++;
                finished_here++;
                spent += now() - kids[k].t0;
            } else if (ps.state == HS_POINT_FAILED ||
                       (!stop_signal && !(WIFEXITED(status) && WEXITSTATUS(status) == 0))) {
                failed += ps.state == HS_POINT_FAILED;
                if (ps.state != HS_POINT_FAILED)
                    fprintf(stderr, "\nhookswim: study: point %d ended with status %d (see %s/points/%03d.log)\n",
                            kids[k].point, WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), s.dir,
                            kids[k].point);
                rc = HS_EXIT_COMPUTE;
            }
            kids[k] = kids[--running];
            break;
        }
        if (hs_study_write_index(&s, NULL, &err)) fprintf(stderr, "\nhookswim: %s\n", err.msg);
    }
#ifdef HS_HAVE_MPI
    if (mpi) MPI_Barrier(MPI_COMM_WORLD);
#endif
    free(env);
    int counts[4];
    if (hs_study_write_index(&s, counts, &err)) {
        fprintf(stderr, "hookswim: %s\n", err.msg);
        rc = HS_EXIT_COMPUTE;
    }
    if (show) progress(&s, counts[HS_POINT_DONE], counts[HS_POINT_FAILED], 0, 0, NAN, jobs, 1);
    if (rank == 0)
        printf("%s: %d of %d points done, %d partial, %d to do, %d failed (%s/index.csv)\n", s.dir,
               counts[HS_POINT_DONE], s.n, counts[HS_POINT_PARTIAL], counts[HS_POINT_TODO], counts[HS_POINT_FAILED],
               s.dir);
    if (elsewhere)
        printf("%s: %d point%s left to another process that was running %s (its lock held)\n", s.dir, elsewhere,
               elsewhere > 1 ? "s" : "", elsewhere > 1 ? "them" : "it");
#ifdef HS_HAVE_MPI
    if (mpi) MPI_Finalize();
#endif
    if (stop_signal && rc == 0) rc = 128 + stop_signal;
    else if (!rc && counts[HS_POINT_FAILED]) rc = HS_EXIT_COMPUTE;
    return rc;
}

/* "K" or "K,K,...": point numbers into p (at most HS_STUDY_MAX_POINTS); their count, or -1 */
static int parse_points(const char *v, int *p)
{
    int n = 0;
    for (const char *c = v;; c++) {
        char *end;
        long k = strtol(c, &end, 10);
        if (end == c || k < 0 || k >= HS_STUDY_MAX_POINTS || n == HS_STUDY_MAX_POINTS || (*end && *end != ','))
            return -1;
        p[n++] = (int)k;
        if (!*end) return n;
        c = end;
    }
}

int hs_cmd_study(int argc, char **argv)
{
    const char *dir = NULL;
    int jobs = (int)sysconf(_SC_NPROCESSORS_ONLN), show = isatty(2), slurm = 0, jobs_given = 0;
    int only[HS_STUDY_MAX_POINTS], n_only = 0;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--jobs")) {
            char *end;
            long v = i + 1 < argc ? strtol(argv[i + 1], &end, 10) : -1;
            if (i + 1 >= argc || *end || v < 1 || v > 4096)
                return hs_cli_bad("study --jobs: expected a whole number >= 1, got", i + 1 < argc ? argv[i + 1] : "nothing");
            jobs = (int)v, jobs_given = 1;
            i++;
        } else if (!strcmp(a, "--point")) {
            if (i + 1 >= argc || (n_only = parse_points(argv[i + 1], only)) < 0)
                return hs_cli_bad("study --point: expected a point number or a comma-separated list of them, got",
                                  i + 1 < argc ? argv[i + 1] : "nothing");
            i++;
        } else if (!strcmp(a, "--progress")) {
            show = 1;
        } else if (!strcmp(a, "--slurm")) {
            slurm = 1;
        } else if (a[0] == '-') {
            return hs_cli_bad("study: unknown option", a);
        } else if (!dir) {
            dir = a;
        } else {
            return hs_cli_bad("study takes one directory; extra argument", a);
        }
    }
    if (!dir) return hs_cli_bad("usage: hookswim study DIR [--jobs N] [--point K[,K...]] [--progress] [--slurm]", NULL);
    return hs_cli_study_run(dir, jobs, jobs_given, show, only, n_only, slurm);
}

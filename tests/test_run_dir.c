/* test_run_dir.c - the run driver in-process (run_dir.h): a tiny scene run into a
 * directory straight, and again stopped through the API (opts.stop, raised by an
 * observer after a few states), then continued; the continued trajectory must be the
 * straight one byte for byte, the summaries say "interrupted" then "completed", a second
 * driver on a held directory gets HS_EBUSY, and a continuation of an edited scene is
 * refused as bad input with the directory left as it was. */
#include "hookswim/lock.h"
#include "hookswim/run_dir.h"
#include "test_util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char *slurp(const char *path, long *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    *len = ftell(f);
    rewind(f);
    char *b = malloc((size_t)*len + 1);
    if (b && fread(b, 1, (size_t)*len, f) != (size_t)*len) {
        free(b);
        b = NULL;
    }
    if (b) b[*len] = 0;
    fclose(f);
    return b;
}

static int same_file(const char *a, const char *b)
{
    long la = -1, lb = -2;
    char *x = slurp(a, &la), *y = slurp(b, &lb);
    int same = x && y && la == lb && !memcmp(x, y, (size_t)la);
    free(x);
    free(y);
    return same;
}

static int file_has(const char *path, const char *text)
{
    long n;
    char *b = slurp(path, &n);
    int has = b && strstr(b, text);
    free(b);
    return has;
}

typedef struct stopper {
    volatile sig_atomic_t *flag;
    int states, after;
} stopper;

/* Raises the stop flag after `after` states, as a signal handler would. */
static int stop_after(const hs_state *s, void *user)
{
    (void)s;
    stopper *st = user;
    if (++st->states == st->after) *st->flag = 1;
    return 0;
}

int main(void)
{
    char root[] = "/tmp/hs_test_run_dir.XXXXXX";
    if (!mkdtemp(root)) return 1;
    char straight[300], stopped[300], a[400], b[400];
    snprintf(straight, sizeof straight, "%s/straight", root);
    snprintf(stopped, sizeof stopped, "%s/stopped", root);
    mkdir(straight, 0777);
    mkdir(stopped, 0777);
    const char *sets[] = {"mesh.nodes=100", "time.duration=0.1", "run.checkpoint_every=0"};
    hs_scene sc;
    hs_error err;
    hs_test(!hs_scene_load(&sc, NULL, sets, 3, &err), "the scene loads");

    hs_run_report rep;
    hs_status st = hs_run_dir(&sc, &(hs_run_opts){.dir = straight}, &rep, &err);
    hs_test(!st && !strcmp(rep.status, "completed"), "straight run: %s, %d steps to t = %g", rep.status, rep.steps,
            rep.state.t);

    volatile sig_atomic_t flag = 0;
    stopper sp = {.flag = &flag, .after = 8};
    st = hs_run_dir(&sc, &(hs_run_opts){.dir = stopped, .stop = &flag, .observer = stop_after, .observer_user = &sp},
                    &rep, &err);
    snprintf(a, sizeof a, "%s/summary.json", stopped);
    hs_test(!st && !strcmp(rep.status, "interrupted") && rep.state.t < 0.1 && file_has(a, "\"interrupted\""),
            "stopped through opts.stop after %d states: %s at t = %g, summary says so", sp.after, rep.status,
            rep.state.t);

    int fd;
    hs_test(!hs_lock_dir(stopped, &fd, NULL, &err), "the test holds the stopped run's lock");
    st = hs_run_dir(&sc, &(hs_run_opts){.dir = stopped, .resume = 1}, &rep, &err);
    hs_test(st == HS_EBUSY, "a driver on a held directory: HS_EBUSY (%s)", err.msg);
    hs_lock_release(fd);

    hs_scene edited = sc;
    edited.swimmer.hook_stiffness = 0.6;
    snprintf(a, sizeof a, "%s/trajectory.csv", stopped);
    long before = -1, after = -1;
    free(slurp(a, &before));
    st = hs_run_dir(&edited, &(hs_run_opts){.dir = stopped, .resume = 1}, &rep, &err);
    free(slurp(a, &after));
    hs_test(st == HS_EINPUT && strstr(err.msg, "hook.stiffness") && before == after,
            "a continuation of another hook.stiffness: bad input, the trajectory untouched (%s)", err.msg);

    st = hs_run_dir(&sc, &(hs_run_opts){.dir = stopped, .resume = 1}, &rep, &err);
    hs_test(!st && !strcmp(rep.status, "completed") && rep.resumed, "continued from t = %g: %s", rep.resumed_at,
            rep.status);
    snprintf(b, sizeof b, "%s/trajectory.csv", straight);
    hs_test(same_file(a, b), "the continued trajectory is the straight one byte for byte");

    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", root);
    if (system(cmd)) fprintf(stderr, "cannot remove %s\n", root);
    return hs_test_summary();
}

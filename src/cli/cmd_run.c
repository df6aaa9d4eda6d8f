/* cmd_run.c - `hookswim run`: a scene run into DIR by the run driver (run_dir.h), or a
 * stopped run continued (`run --resume DIR`).  This file parses the arguments, takes the
 * directory's lock, opens the movie and stills the render.* keys ask for (fed as the
 * driver's observer), turns SIGINT and SIGTERM into the driver's stop flag, and reports:
 * a progress line, the last line, the exit status (0 done, 1 a computation or a write
 * failed, 2 bad input, 130/143 after SIGINT/SIGTERM). */
#include "cli.h"

#ifdef HS_HAVE_RENDER
#include "hookswim/movie.h"
#endif

#include "hookswim/lock.h"
#include "hookswim/run_dir.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static volatile sig_atomic_t stop_requested;

static void on_signal(int sig) { stop_requested = sig; }

#ifdef HS_HAVE_RENDER
static double wall_now(void) /* the movie's timings */
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}
#endif

/* What the CLI adds to a run: the movie, the progress line. */
typedef struct run_cli {
    const hs_scene *sc;
    const hs_run_report *rep; /* the driver's, for what it removed */
    int resume;
    const char *dir;
    int force;                /* --force: the earlier run's outputs go when this one starts */
    const char *scene_file;   /* the scene file given (kept when it is DIR/scene.ini) */
    int movie_open;           /* HS_KEEP_MOVIE, HS_KEEP_FRAMES: this run's movie.mp4.part, frames/ made */
    int progress_shown;       /* a progress line is on the terminal */
    struct sigaction old_int, old_term;
    int handlers;             /* SIGINT and SIGTERM are ours (started) */
#ifdef HS_HAVE_RENDER
    hs_movie *movie;          /* NULL: no movie or stills */
    hs_status movie_st;       /* the movie's first failure */
    hs_error movie_err;
#endif
} run_cli;

#ifdef HS_HAVE_RENDER
/* Opens the movie (DIR/movie.mp4) and stills (DIR/frames/) the render.* keys ask for. */
static hs_status open_movie(const hs_scene *sc, const char *dir, const hs_dynamics *d, hs_dynamics *flow_d,
                            hs_movie **m, hs_error *err)
{
    char mp4[4096], frames[4096];
    snprintf(mp4, sizeof mp4, "%s/movie.mp4", dir);
    snprintf(frames, sizeof frames, "%s/frames", dir);
    hs_movie_opts mo;
    hs_render_style style;
    hs_cli_movie_opts(sc, &mo, &style);
    mo.t_end = sc->time.duration;
    mo.cancel = &stop_requested; /* SIGINT/SIGTERM stop a long feed of frames between two frames */
    mo.movie_path = sc->render.movie ? mp4 : NULL;
    mo.flow_dynamics = flow_d;
    if (sc->render.png_every > 0) {
        mo.still_dir = frames; /* created once the options have passed */
        mo.png_every = sc->render.png_every;
    }
    hs_status st = hs_movie_create(&mo, d, m, err);
    if (!st && mo.still_dir && mkdir(frames, 0777) && errno != EEXIST) {
        st = hs_error_set(err, HS_EIO, "%s: cannot create: %s", frames, strerror(errno));
        hs_movie_close(*m, 0, NULL);
        *m = NULL;
    }
    return st;
}

/* The driver's observer: each state to the movie (its first failure stops the run). */
static int feed_movie(const hs_state *s, void *user)
{
    run_cli *rc = user;
    if (rc->movie_st) return 1;
    hs_movie_sample ms = {.t = s->t, .h = s->h};
    memcpy(ms.x, s->x, sizeof ms.x);
    memcpy(ms.Q, s->Q, sizeof ms.Q);
    rc->movie_st = hs_movie_feed(rc->movie, &ms, &rc->movie_err);
    return rc->movie_st != HS_OK;
}
#endif

/* Before the summary is written: the movie closed (so that the frames so far play after
 * an interruption) and described. */
static hs_status finish_movie(void *summary, void *user, hs_error *err)
{
    run_cli *rc = user;
    (void)rc;
    (void)summary;
    (void)err;
#ifdef HS_HAVE_RENDER
    cJSON *root = summary;
    const hs_scene *sc = rc->sc;
    if (rc->resume) { /* the movie of the first part, if any, does not cover this one */
        char mp4[4200];
        snprintf(mp4, sizeof mp4, "%s/movie.mp4", rc->dir);
        int have = access(mp4, F_OK) == 0;
        if (have || rc->rep->movie_part_removed || sc->render.movie || sc->render.png_every > 0) {
            cJSON *mv = cJSON_AddObjectToObject(root, "movie");
            if (have) cJSON_AddStringToObject(mv, "file", "movie.mp4");
            else cJSON_AddNullToObject(mv, "file");
            cJSON_AddBoolToObject(mv, "whole", 0);
            if (rc->rep->movie_part_removed)
                cJSON_AddStringToObject(mv, "removed", "movie.mp4.part: left by a run killed while writing it, no index");
            cJSON_AddStringToObject(mv, "note", "not continued by --resume; hookswim render DIR redraws the run");
        }
        return HS_OK;
    }
    if (!rc->movie) return HS_OK;
    long frames = hs_movie_frames(rc->movie), stills = hs_movie_stills(rc->movie);
    char codec[32];
    snprintf(codec, sizeof codec, "%s", hs_movie_codec(rc->movie));
    hs_error cerr;
    double t0 = wall_now();
    hs_movie_times mt = hs_movie_timings(rc->movie);
    hs_status cst = hs_movie_close(rc->movie, 1, &cerr); /* flushes the encoder */
    mt.encode += wall_now() - t0;
    rc->movie = NULL;
    if (cst && !rc->movie_st) {
        rc->movie_st = cst;
        rc->movie_err = cerr;
    }
    cJSON *mv = cJSON_AddObjectToObject(root, "movie");
    if (sc->render.movie) {
        cJSON_AddStringToObject(mv, "file", "movie.mp4");
        cJSON_AddStringToObject(mv, "codec", codec);
    }
    long expected = sc->render.movie ? hs_movie_frame_total(
        &(hs_movie_opts){.fps = sc->render.fps, .time_per_second = sc->render.time_per_second,
                         .t_end = sc->time.duration}, 0) : 0;
    cJSON_AddNumberToObject(mv, "frames", (double)frames);
    cJSON_AddNumberToObject(mv, "frames_expected", (double)expected);
    /* whole: every frame of the run's duration, the file closed and renamed */
    if (sc->render.movie) cJSON_AddBoolToObject(mv, "whole", !rc->movie_st && frames == expected);
    cJSON_AddNumberToObject(mv, "fps", sc->render.fps);
    cJSON_AddNumberToObject(mv, "seconds", sc->render.fps > 0 ? (double)frames / sc->render.fps : 0);
    cJSON_AddNumberToObject(mv, "stills", (double)stills);
    cJSON_AddNumberToObject(mv, "draw_seconds", mt.draw);
    cJSON_AddNumberToObject(mv, "encode_seconds", mt.encode);
    cJSON_AddNumberToObject(mv, "png_seconds", mt.png);
    if (rc->movie_st) {
        *err = rc->movie_err;
        return rc->movie_st;
    }
#endif
    return HS_OK;
}

/* The progress line on stderr. */
static void show_progress(const hs_run_progress *p, void *user)
{
    run_cli *rc = user;
    rc->progress_shown = 1;
    double frac = p->t / p->duration;
    double eta = frac > 0 ? p->elapsed * fmax(1 - frac, 0) / frac : NAN; /* not known before a step */
    char frames[48] = "", wall[64] = "", e[32];
#ifdef HS_HAVE_RENDER
    if (rc->movie) snprintf(frames, sizeof frames, ", %ld frames", hs_movie_frames(rc->movie));
#endif
    if (p->wall) snprintf(wall, sizeof wall, ", h = %.3f, gap = %.3f", p->h, p->gap);
    fprintf(stderr, "\rhookswim run: t = %.4f / %.4f tau (%3.0f%%), %d steps%s%s, ETA %s   ", p->t, p->duration,
            100 * frac, p->step, frames, wall, hs_cli_eta(eta, e, sizeof e));
}

/* The driver's start of the run: from here on SIGINT and SIGTERM stop it with a
 * checkpoint (before, during the set-up, they end the process at once, nothing changed,
 * not even with --force). */
static void catch_signals(void *user)
{
    run_cli *rc = user;
    /* --force: the set-up held, the earlier run's outputs go before anything of this one
     * is written (a failure is said and the run goes on: the driver replaces the rest) */
    if (rc->force) hs_cli_clear_run(rc->dir, rc->scene_file, rc->movie_open);
    struct sigaction sa = {0};
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESETHAND; /* a second signal stops at once, like kill -9 */
    sigaction(SIGINT, &sa, &rc->old_int);
    sigaction(SIGTERM, &sa, &rc->old_term);
    rc->handlers = 1;
}

/* The lock on dir (lock.h): inherited from a study that took it for this point
 * (HOOKSWIM_LOCK_FD), or taken here.  0 with *fd, or an exit status (message printed). */
static int lock_run_dir(const char *dir, int *fd)
{
    hs_error err;
    const char *inherited = getenv(HS_LOCK_FD_ENV);
    if (inherited && *inherited) {
        char *end;
        long v = strtol(inherited, &end, 10);
        if (*end || v < 0 || v > 1 << 20 || hs_lock_adopt(dir, (int)v, &err)) {
            fprintf(stderr, "hookswim: run: %s\n", *end || v < 0 || v > 1 << 20 ? "bad " HS_LOCK_FD_ENV : err.msg);
            return HS_EXIT_INPUT;
        }
        unsetenv(HS_LOCK_FD_ENV);
        *fd = (int)v;
        return 0;
    }
    hs_status st = hs_lock_dir(dir, fd, NULL, &err);
    if (!st) return 0;
    if (st == HS_EBUSY)
        fprintf(stderr, "hookswim: run: %s: one writer per run directory (wait for it, stop it, or choose "
                        "another --out)\n", err.msg);
    else fprintf(stderr, "hookswim: run: cannot write in %s: %s\n", dir, err.msg);
    return HS_EXIT_INPUT;
}

/* A new run's directory: refused (exit 2, nothing written) when it holds an earlier run
 * (hs_cli_run_outputs); 0 when the run may go on. */
static int refuse_old_run(const char *dir, const char *scene)
{
    char names[160];
    if (!hs_cli_run_outputs(dir, scene, names, sizeof names)) return 0;
    fprintf(stderr, "hookswim: run --out %s: holds a run already (%s): hookswim run --resume %s continues it, "
                    "--force replaces it (removing those files of hookswim's, nothing else), or choose another --out\n",
            dir, names, dir);
    return HS_EXIT_INPUT;
}

/* The new run's directory created (hs_cli_make_dir) and locked, an earlier run in it
 * refused unless force (then its outputs go when the run starts: catch_signals).  The
 * refusal comes before the lock, which writes its holder's pid, so that nothing is
 * written; and again after it (a run that ended in between).  0 with *fd, or an exit
 * status. */
static int new_run_dir(const char *dir, const char *scene, int force, int *fd)
{
    int rc = hs_cli_make_dir(dir);
    if (!rc && !force) rc = refuse_old_run(dir, scene);
    if (rc || (rc = lock_run_dir(dir, fd))) return rc;
    if (!force && (rc = refuse_old_run(dir, scene))) {
        hs_lock_release(*fd);
        *fd = -1;
    }
    return rc;
}

/* The value of the first line setting key (any section) of the scene file at path into val
 * (n bytes): 1 when there is one, 0 when not or unreadable (the load then reports it). */
static int scene_key_value(const char *path, const char *key, char *val, size_t n)
{
    FILE *f = fopen(path, "r");
    if (!f) return 0;
    char line[1024];
    int found = 0;
    const size_t k = strlen(key);
    while (!found && fgets(line, sizeof line, f)) {
        const char *c = line;
        while (*c == ' ' || *c == '\t') c++;
        if (!strncmp(c, key, k)) {
            c += k;
            while (*c == ' ' || *c == '\t') c++;
            if ((found = *c == '=')) {
                c++;
                while (*c == ' ' || *c == '\t') c++;
                snprintf(val, n, "%.*s", (int)strcspn(c, " \t\r\n;"), c);
            }
        }
    }
    fclose(f);
    return found;
}

/* The exit status and the last lines for the driver's answer st (report rep). */
static int report(const hs_scene *sc, const char *dir, int resume, hs_status st, const hs_run_report *rep,
                  const hs_error *err)
{
    if (rep->resume_unchecked)
        fprintf(stderr, "hookswim: --resume: warning: %s/checkpoint was written before checkpoints kept the scene: "
                        "%s/scene.ini is taken as the run's without a check\n", dir, dir);
    if (st == HS_EBUSY) {
        fprintf(stderr, "hookswim: run: %s: one writer per run directory\n", err->msg);
        return HS_EXIT_INPUT;
    }
    if (!strcmp(rep->status, "failed")) { /* not fit to run (nothing changed), or the computation failed */
        if (!rep->summary_written && rep->summary_error[0]) fprintf(stderr, "hookswim: %s\n", rep->summary_error);
        if (st == HS_EINPUT && resume) {
            fprintf(stderr, "hookswim: --resume: %s\n", err->msg);
            if (rep->trajectory_missing)
                fprintf(stderr, "hookswim: --resume: a run kept without its trajectory goes on with "
                                "--new-trajectory: run --resume %s --new-trajectory\n", dir);
            return HS_EXIT_INPUT;
        }
        return hs_cli_fail(sc, err);
    }
    if (!strcmp(rep->status, "io-error")) { /* the first failure first: the trajectory's */
        fprintf(stderr, "hookswim: writing the trajectory failed: %s; the run stopped at t = %.6g tau\n",
                rep->io_error, rep->last_row_t);
        if (rep->checkpoint_error[0]) fprintf(stderr, "hookswim: %s\n", rep->checkpoint_error);
        if (isfinite(rep->checkpoint_t))
            fprintf(stderr, "hookswim: the checkpoint at t = %.6g tau is kept: run --resume %s goes on from it\n",
                    rep->checkpoint_t, dir);
        if (!rep->summary_written) fprintf(stderr, "hookswim: %s/summary.json not written either\n", dir);
        return HS_EXIT_COMPUTE;
    }
    if (st) { /* completed or interrupted, but summary.json failed */
        fprintf(stderr, "hookswim: %s\n", err->msg);
        return HS_EXIT_COMPUTE;
    }
    char verdict[48] = "";
    if (rep->detect) snprintf(verdict, sizeof verdict, ", %s", hs_outcome_name(rep->verdict));
    fprintf(stderr, "hookswim: %s: %d steps to t = %.4g tau, %.2f motor revolutions, psi = %.4f, %s%s\n", dir,
            rep->state.step, rep->state.t, rep->state.h.phi / (2 * M_PI), rep->state.pose.psi, rep->status, verdict);
    if (rep->checkpoint_error[0]) fprintf(stderr, "hookswim: warning: %s\n", rep->checkpoint_error);
    return stop_requested ? 128 + stop_requested : 0; /* 130 after SIGINT, 143 after SIGTERM */
}

int hs_cmd_run(int argc, char **argv)
{
    hs_args a;
    hs_scene sc;
    int rc = hs_cli_parse(argc, argv, HS_OPT_OUT | HS_OPT_PROGRESS | HS_OPT_RESUME | HS_OPT_FORCE, &a);
    if (rc) return rc;
    char scene_path[4096], old_geometry[32] = "implicit";
    const char *new_geometry = NULL;
    if (a.new_trajectory && !a.resume)
        return hs_cli_bad("--new-trajectory goes with --resume DIR (a new run always begins its trajectory)", NULL);
    if (a.resume) {
        if (a.scene) return hs_cli_bad("run --resume DIR continues DIR/scene.ini; no scene file is taken, got", a.scene);
        if (a.out) return hs_cli_bad("run --resume DIR writes into DIR; --out is not taken", NULL);
        if (a.force) return hs_cli_bad("run --resume DIR continues the run in DIR; --force (a new run over it) is not taken", NULL);
        /* a continuation changes only the keys hs_run_resume_may_change names (the
         * detector's options come from the checkpoint); the driver holds an edited
         * scene.ini to the same rule */
        for (int k = 0; k < a.n_sets; k++) {
            char key[128];
            snprintf(key, sizeof key, "%.*s", (int)strcspn(a.sets[k], "="), a.sets[k]);
            if (!strcmp(key, "time.geometry")) new_geometry = a.sets[k] + 14;
            else if (!hs_run_resume_may_change(key)) {
                char keys[256], what[320];
                hs_run_resume_keys_text(keys, sizeof keys);
                snprintf(what, sizeof what, "run --resume: only %s may change; not", keys);
                return hs_cli_bad(what, a.sets[k]);
            }
        }
        struct stat rs;
        if (hs_cli_dry_run && stat(a.resume, &rs)) return 0; /* a run an earlier command would make */
        if (stat(a.resume, &rs) || !S_ISDIR(rs.st_mode)) {
            fprintf(stderr, "hookswim: run --resume %s: %s\n", a.resume,
                    stat(a.resume, &rs) ? strerror(errno) : "not a directory");
            return HS_EXIT_INPUT;
        }
        snprintf(scene_path, sizeof scene_path, "%s/scene.ini", a.resume);
        a.scene = scene_path;
        a.out = a.resume;
        /* a run saved before time.geometry existed was fully implicit: it goes on so */
        if (!scene_key_value(scene_path, "geometry", old_geometry, sizeof old_geometry) && !new_geometry) {
            if (a.n_sets == HS_MAX_SETS) return hs_cli_bad("run --resume: too many --set options", NULL);
            a.sets[a.n_sets++] = "time.geometry=implicit";
        }
        /* and one saved before solver.method existed solved directly */
        char old_method[32];
        if (!scene_key_value(scene_path, "method", old_method, sizeof old_method)) {
            if (a.n_sets == HS_MAX_SETS) return hs_cli_bad("run --resume: too many --set options", NULL);
            a.sets[a.n_sets++] = "solver.method=direct";
        }
        /* and one saved before time.ramp existed took its first step whole */
        char old_ramp[32];
        if (!scene_key_value(scene_path, "ramp", old_ramp, sizeof old_ramp)) {
            if (a.n_sets == HS_MAX_SETS) return hs_cli_bad("run --resume: too many --set options", NULL);
            a.sets[a.n_sets++] = "time.ramp=0";
        }
        if (new_geometry && !strcmp(new_geometry, old_geometry)) new_geometry = NULL; /* no change */
    }
    if ((rc = hs_cli_load(&a, &sc))) return rc;
#ifndef HS_HAVE_RENDER
    if (sc.render.movie || sc.render.png_every > 0)
        return hs_cli_bad("run: render.movie and render.png_every need the renderer (built with -DHS_RENDER=OFF)",
                          NULL);
#endif
    const char *dir = a.out ? a.out : "hookswim-run";
    struct stat ds;
    if (hs_cli_dry_run) /* the arguments and the scene hold; nothing is made */
        return !a.resume && !a.force && !stat(dir, &ds) ? refuse_old_run(dir, a.scene) : 0;
    /* one writer: the lock first, before anything of dir is read or written */
    int lock_fd = -1;
    if ((!a.resume && (rc = new_run_dir(dir, a.scene, a.force, &lock_fd))) ||
        (a.resume && (rc = lock_run_dir(dir, &lock_fd))))
        return rc;
    hs_error err;
    hs_run_report rep = {0};
    run_cli cli = {.sc = &sc, .rep = &rep, .resume = a.resume != NULL, .dir = dir, .force = a.force,
                   .scene_file = a.scene};
    hs_run_opts ro = {.dir = dir, .resume = a.resume != NULL, .have_lock = 1, .lock_fd = lock_fd,
                      .stop = &stop_requested, .geometry_before = new_geometry ? old_geometry : NULL,
                      .started = catch_signals, .started_user = &cli, .finish = finish_movie, .finish_user = &cli,
                      .progress_user = &cli, .resume_new_trajectory = a.new_trajectory};
    int progress = a.progress || isatty(STDERR_FILENO);
    if (progress) ro.progress = show_progress;
#ifdef HS_HAVE_RENDER
    /* the movie first: a GL or encoder failure stops the run before any work; it draws
     * with a pose-only dynamics of its own.  A resumed run does not continue the movie
     * (an MP4 cannot be appended to): `hookswim render DIR` redraws the whole run. */
    hs_swimmer *ms = NULL;
    hs_dynamics *pose_d = NULL, *flow_d = NULL; /* flow_d: render.flow's own BEM system */
    if (!a.resume && (sc.render.movie || sc.render.png_every > 0)) {
        if (hs_swimmer_create(&sc.swimmer, &ms, &err) || hs_dynamics_create_pose_only(ms, &pose_d, &err) ||
            hs_cli_flow_dynamics(&sc, ms, &flow_d, &err) || open_movie(&sc, dir, pose_d, flow_d, &cli.movie, &err)) {
            rc = hs_cli_fail(&sc, &err);
            goto end;
        }
        cli.movie_open = (sc.render.movie ? HS_KEEP_MOVIE : 0) | (sc.render.png_every > 0 ? HS_KEEP_FRAMES : 0);
        ro.observer = feed_movie;
        ro.observer_user = &cli;
    }
#endif
    hs_status st = hs_run_dir(&sc, &ro, &rep, &err);
    if (cli.handlers) {
        sigaction(SIGINT, &cli.old_int, NULL);
        sigaction(SIGTERM, &cli.old_term, NULL);
    }
    if (cli.progress_shown) fputc('\n', stderr);
    rc = report(&sc, dir, a.resume != NULL, st, &rep, &err);
#ifdef HS_HAVE_RENDER
end:
    hs_movie_close(cli.movie, 0, NULL); /* only on the early failures: NULL after a run */
    hs_dynamics_free(pose_d);
    hs_dynamics_free(flow_d);
    hs_swimmer_free(ms);
#endif
    hs_lock_release(lock_fd);
    return rc;
}

/* cmd_run.c - `hookswim run`: time stepping of the swimmer (elastic or rigid hook, free
 * or above a wall), streamed to DIR/trajectory.csv through the stepper's observer, with
 * DIR/scene.ini (the resolved scene, written first) and DIR/summary.json (written last,
 * whole).  With render.movie = 1 the same observer feeds DIR/movie.mp4 (and
 * render.png_every the stills in DIR/frames/) while the run goes on.
 *
 * Above a wall the observer also feeds the outcome detector (outcome.h), which ends the
 * run as collided, escaped or accumulating.  Every run.checkpoint_every seconds, when a
 * signal stops it, and at its end, the observer's last state goes to DIR/checkpoint
 * (checkpoint.h) with the length of the trajectory written so far; `run --resume DIR`
 * cuts the trajectory back to that length and continues from the state, which gives the
 * uninterrupted run's rows bit for bit. */
#include "cli.h"

#ifdef HS_HAVE_RENDER
#include "hookswim/movie.h"
#endif

#include "hookswim/checkpoint.h"
#include "hookswim/lock.h"
#include "hookswim/outcome.h"
#include "hookswim/steady.h"
#include "hookswim/stepper.h"
#include "hookswim/vec3.h"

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

static double wall_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

typedef struct run_log {
    FILE *csv;
    long csv_bytes;     /* bytes written up to the last row */
    double duration, t_start, last_report;
    int progress;
    int io_error;       /* a row could not be written: the run stops */
    char io_msg[300];   /* the first write error: file and reason */
    double newton_total;
    const hs_dynamics *d;
    const char *dir;
    int wall;
    double gap;         /* the last state's gap to the wall */
    int detect;         /* feed the outcome detector */
    hs_outcome outcome;
    hs_outcome_kind verdict;
    hs_state last;      /* the last state observed: what a checkpoint saves */
    int have_last;
    int skip_step;      /* resumed: the checkpoint's state is observed again; skip it */
    double checkpoint_every, last_checkpoint, wall_before;
    int checkpoints;
    double checkpoint_t; /* the time of the last checkpoint written; NAN: none */
    char *scene;        /* the resolved scene's "key = value" lines, for the checkpoint */
    hs_status ckpt_st;  /* the first checkpoint failure */
    hs_error ckpt_err;
#ifdef HS_HAVE_RENDER
    hs_movie *movie;    /* NULL: no movie or stills */
    hs_status movie_st; /* the movie's first failure */
    hs_error movie_err;
#endif
} run_log;

static void write_header(FILE *f)
{
    fputs("t,x,y,z,eB_x,eB_y,eB_z,eP_x,eP_y,eP_z,psi,U_x,U_y,U_z,Omega_x,Omega_y,Omega_z,omega_M,"
          "n1,n2,n3,m1,m2,m3,phi_H,revolutions,eT_x,eT_y,eT_z,dt,newton,h,gap,roll\n", f);
}

/* DIR/checkpoint from the last state observed. */
static void write_checkpoint(run_log *log)
{
    if (!log->have_last) return;
    char path[4096];
    snprintf(path, sizeof path, "%s/checkpoint", log->dir);
    int n = hs_outcome_state_size();
    double *extra = malloc(sizeof(double) * (size_t)n);
    hs_checkpoint c = {.state = log->last, .csv_bytes = log->csv_bytes,
                       .wall_seconds = log->wall_before + wall_now() - log->t_start,
                       .newton_total = log->newton_total, .n_extra = n, .extra = extra,
                       .scene = log->scene};
    hs_error e;
    hs_status st;
    if (!extra) {
        st = hs_error_set(&e, HS_ENOMEM, "checkpoint: out of memory");
    } else {
        hs_outcome_save(&log->outcome, extra);
        st = hs_checkpoint_write(path, &c, &e);
    }
    free(extra);
    if (st && !log->ckpt_st) {
        log->ckpt_st = st;
        log->ckpt_err = e;
    }
    if (!st) {
        log->checkpoints++;
        log->checkpoint_t = c.state.t;
    }
    log->last_checkpoint = wall_now();
}

/* One row per state: lab-frame position, axes and velocities; hook state; flagellum axis. */
static int observe(const hs_state *s, void *user)
{
    run_log *log = user;
    if (s->step == log->skip_step) { /* a resumed run starting at step 0: that row is written */
        log->skip_step = -1;
        return stop_requested;
    }
    double eB[3] = {s->Q[0], s->Q[3], s->Q[6]}, eP[3] = {s->Q[1], s->Q[4], s->Q[7]};
    double U[3], W[3], eT[3];
    hs_m3_apply(U, s->Q, s->r.U);
    hs_m3_apply(W, s->Q, s->r.Omega);
    hs_m3_apply(eT, s->Q, s->pose.eT);
    log->gap = log->wall ? hs_dynamics_wall_gap(log->d, s->x, s->Q, &s->pose) : NAN;
    int n = fprintf(log->csv,
                    "%.10g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.10g,%.10g,%.10g,%.10g,"
                    "%.10g,%.10g,%.10g,%.10g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.10g,%.10g,%.10g,"
                    "%.10g,%.6g,%d,%.12g,%.12g,%.12g\n",
                    s->t, s->x[0], s->x[1], s->x[2], eB[0], eB[1], eB[2], eP[0], eP[1], eP[2], s->pose.psi,
                    U[0], U[1], U[2], W[0], W[1], W[2], s->r.omega_M, s->h.n[0], s->h.n[1], s->h.n[2],
                    s->h.m[0], s->h.m[1], s->h.m[2], s->h.phi, s->h.phi / (2 * M_PI), eT[0], eT[1], eT[2],
                    s->dt, s->newton, log->wall ? s->x[2] : NAN, log->gap, s->roll);
    long pos = -1;
    if (n < 0 || fflush(log->csv) || (pos = ftell(log->csv)) < 0) {
        /* the run stops; its last whole row and that row's state are what it keeps */
        snprintf(log->io_msg, sizeof log->io_msg, "%s/trajectory.csv: %s", log->dir, strerror(errno));
        log->io_error = 1;
        return 1;
    }
    log->csv_bytes = pos;
    log->newton_total += s->newton;
    if (log->detect && log->verdict == HS_OUTCOME_RUNNING) {
        const hs_outcome_sample smp = {.t = s->t, .h = s->x[2], .gap = log->gap, .psi = s->pose.psi,
                                       .x = s->x[0], .y = s->x[1], .phase = s->roll};
        log->verdict = hs_outcome_feed(&log->outcome, &smp);
    }
    log->last = *s;
    log->have_last = 1;
#ifdef HS_HAVE_RENDER
    if (log->movie && !log->movie_st) {
        hs_movie_sample ms = {.t = s->t, .h = s->h};
        memcpy(ms.x, s->x, sizeof ms.x);
        memcpy(ms.Q, s->Q, sizeof ms.Q);
        log->movie_st = hs_movie_feed(log->movie, &ms, &log->movie_err);
    }
    int movie_failed = log->movie_st != HS_OK;
#else
    int movie_failed = 0;
#endif
    double now = wall_now();
    if (log->progress && (now - log->last_report > 1.0 || s->t >= log->duration)) {
        double frac = s->t / log->duration, el = now - log->t_start;
        double eta = frac > 0 ? el * (1 - frac) / frac : 0;
        char frames[48] = "";
#ifdef HS_HAVE_RENDER
        if (log->movie) snprintf(frames, sizeof frames, ", %ld frames", hs_movie_frames(log->movie));
#endif
        char wall[64] = "";
        if (log->wall) snprintf(wall, sizeof wall, ", h = %.3f, gap = %.3f", s->x[2], log->gap);
        fprintf(stderr, "\rhookswim run: t = %.4f / %.4f tau (%3.0f%%), %d steps%s%s, ETA %.0f s   ",
                s->t, log->duration, 100 * frac, s->step, frames, wall, eta);
        log->last_report = now;
    }
    /* one at t = 0 too: whatever fails later (a full disk), a whole checkpoint is there */
    if (s->step == 0 || (log->checkpoint_every > 0 && now - log->last_checkpoint >= log->checkpoint_every))
        write_checkpoint(log);
    return stop_requested || log->io_error || movie_failed || log->verdict != HS_OUTCOME_RUNNING;
}

/* Opens the movie (DIR/movie.mp4) and stills (DIR/frames/) the render.* keys ask for. */
#ifdef HS_HAVE_RENDER
static hs_status open_movie(const hs_scene *sc, const char *dir, const hs_dynamics *d, hs_movie **m,
                            hs_error *err)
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
#endif

/* The body orientation of initial.angle and initial.azimuth: columns e^B, e^perp (level),
 * e^B x e^perp. */
static void initial_orientation(const hs_scene *sc, double Q[9])
{
    double al = sc->initial.angle * M_PI / 180, az = sc->initial.azimuth * M_PI / 180;
    double eB[3] = {cos(al) * cos(az), cos(al) * sin(az), sin(al)}, eP[3] = {-sin(az), cos(az), 0}, e3[3];
    hs_v3_cross(e3, eB, eP);
    for (int a = 0; a < 3; a++) {
        Q[3 * a] = eB[a];
        Q[3 * a + 1] = eP[a];
        Q[3 * a + 2] = e3[a];
    }
}

/* The hook at t = 0 as initial.hook says (the steady state of the free swimmer). */
static hs_status initial_hook(const hs_scene *sc, const hs_swimmer *s, const hs_bem_opts *o,
                              hs_hook_state *h, hs_error *err)
{
    *h = (hs_hook_state){{0, 0, 0}, {1e-3, 0, -sc->swimmer.motor_torque}, 0};
    if (sc->swimmer.hook_model == HS_HOOK_RIGID) {
        h->m[0] = 0;
        return HS_OK;
    }
    if (sc->initial.hook == HS_INITIAL_GIVEN) {
        memcpy(h->n, sc->initial.force, sizeof h->n);
        h->m[0] = sc->initial.moment[0];
        h->m[1] = sc->initial.moment[1];
    } else if (sc->initial.hook == HS_INITIAL_STEADY) {
        hs_dynamics *fd = NULL; /* the steady state is the free swimmer's */
        hs_bem_opts fo = *o;
        fo.wall = 0;
        hs_steady res;
        int newton = 0;
        const hs_hook_state guess = hs_steady_default_guess();
        const hs_swimmer_params *p = &sc->swimmer;
        hs_status st = hs_dynamics_create(s, &fo, &fd, err);
        if (!st) st = hs_steady_continue(fd, p->hook_gamma, p->hook_length, p->hook_stiffness, 1.0, &guess,
                                         &res, &newton, err);
        hs_dynamics_free(fd);
        if (st) return st;
        *h = res.h;
    }
    return HS_OK;
}

/* Cuts DIR/trajectory.csv back to the checkpoint's length and opens it for appending. */
static FILE *reopen_trajectory(const char *path, long bytes)
{
    struct stat sb;
    if (stat(path, &sb)) {
        fprintf(stderr, "hookswim: --resume: %s: %s\n", path, strerror(errno));
        return NULL;
    }
    if (sb.st_size < bytes) {
        fprintf(stderr, "hookswim: --resume: %s has %lld bytes, fewer than the %ld of the checkpoint\n", path,
                (long long)sb.st_size, bytes);
        return NULL;
    }
    FILE *f = fopen(path, "r+");
    int last = EOF; /* the checkpoint's length must end a row of this file */
    if (f && bytes > 0 && !fseek(f, bytes - 1, SEEK_SET)) last = fgetc(f);
    if (f && last != '\n') {
        fprintf(stderr, "hookswim: --resume: %s does not end a row at byte %ld of the checkpoint: not this "
                "run's trajectory\n", path, bytes);
        fclose(f);
        return NULL;
    }
    if (!f || ftruncate(fileno(f), bytes) || fseek(f, 0, SEEK_END)) {
        fprintf(stderr, "hookswim: --resume: %s: %s\n", path, strerror(errno));
        if (f) fclose(f);
        return NULL;
    }
    return f;
}

static void add_outcome(cJSON *root, const run_log *log)
{
    hs_outcome_summary os;
    hs_outcome_summarize(&log->outcome, &os);
    cJSON_AddStringToObject(root, "outcome", hs_outcome_name(log->verdict));
    cJSON *o = cJSON_AddObjectToObject(root, "near_wall");
    cJSON_AddNumberToObject(o, "t_decided", os.t_decided);
    cJSON_AddNumberToObject(o, "periods", os.windows);
    cJSON_AddNumberToObject(o, "period", os.period);
    cJSON_AddNumberToObject(o, "h_min", os.h_min);
    cJSON_AddNumberToObject(o, "h_max", os.h_max);
    cJSON_AddNumberToObject(o, "h_mean", os.h_mean);
    cJSON_AddNumberToObject(o, "psi_min", os.psi_min);
    cJSON_AddNumberToObject(o, "psi_max", os.psi_max);
    cJSON_AddNumberToObject(o, "gap_min", os.gap_min);
    if (isfinite(os.orbit_radius)) cJSON_AddNumberToObject(o, "orbit_radius", os.orbit_radius);
    else cJSON_AddNullToObject(o, "orbit_radius");
    cJSON_AddNumberToObject(o, "h_end", log->last.x[2]);
    cJSON_AddNumberToObject(o, "gap_end", log->gap);
    cJSON_AddStringToObject(o, "over", "the last run.settle_windows periods (turns of the flagellum in the lab "
                                       "frame) before the verdict or the end");
}


/* a continuation that changed the scheme says so in DIR/scene.ini, after the scene */
#define RESUMED_MARK "; resumed at t = "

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

/* The "; resumed at" lines of the scene file at path (what earlier continuations changed),
 * as one string to append to the scene rewritten; "" when none. */
static char *resume_history(const char *path)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *out = open_memstream(&buf, &len), *f = fopen(path, "r");
    char line[1024];
    while (out && f && fgets(line, sizeof line, f))
        if (!strncmp(line, RESUMED_MARK, strlen(RESUMED_MARK))) fputs(line, out);
    if (f) fclose(f);
    if (out) fclose(out);
    return buf;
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

/* The keys a continuation may change: how long it runs, how often it saves, how it would
 * be drawn, and how the step holds the geometry (a scheme, not the model: the schemes
 * agree to about 1e-4, README).  Anything else would make it another run. */
static int resume_may_change(const char *key)
{
    return !strcmp(key, "time.duration") || !strcmp(key, "run.checkpoint_every") || !strcmp(key, "time.geometry") ||
           !strncmp(key, "render.", 7);
}

/* The resolved scene as "key = value" lines, every key (malloc'd; NULL: out of memory):
 * what the checkpoint keeps, so that a continuation can tell it goes on with the same model. */
static char *scene_lines(const hs_scene *sc)
{
    char *buf = NULL, v[128];
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return NULL;
    for (int i = 0; i < hs_scene_key_count(); i++) {
        hs_scene_value(sc, hs_scene_key_name(i), v, sizeof v);
        fprintf(f, "%s = %s\n", hs_scene_key_name(i), v);
    }
    fclose(f);
    return buf;
}

/* Whether the checkpoint ck of the run in dir belongs to the scene sc it is resumed with:
 * every key but those a continuation may change as the checkpoint's run had it, and the
 * checkpoint's time within that run's duration.  0, or an exit status (message printed). */
static int check_resume(const hs_checkpoint *ck, const hs_scene *sc, const char *dir)
{
    if (!ck->scene) {
        fprintf(stderr, "hookswim: --resume: warning: %s/checkpoint was written before checkpoints kept the scene: "
                        "%s/scene.ini is taken as the run's without a check\n", dir, dir);
        return 0;
    }
    double duration = NAN;
    for (const char *p = ck->scene; *p;) {
        size_t len = strcspn(p, "\n");
        char line[512], v[128];
        snprintf(line, sizeof line, "%.*s", (int)(len < sizeof line ? len : sizeof line - 1), p);
        p += len + (p[len] == '\n');
        char *eq = strstr(line, " = ");
        if (!eq) {
            fprintf(stderr, "hookswim: --resume: %s/checkpoint: scene record '%s': expected KEY = VALUE\n", dir, line);
            return HS_EXIT_INPUT;
        }
        *eq = 0;
        const char *key = line, *then = eq + 3;
        if (hs_scene_value(sc, key, v, sizeof v)) {
            fprintf(stderr, "hookswim: --resume: %s/checkpoint: the run had %s = %s, a key this build does not know\n",
                    dir, key, then);
            return HS_EXIT_INPUT;
        }
        if (!strcmp(key, "time.duration")) duration = strtod(then, NULL);
        if (strcmp(v, then) && !resume_may_change(key)) {
            fprintf(stderr, "hookswim: --resume: %s: %s = %s, but the checkpoint's run had %s = %s: a continuation goes "
                            "on with the same model (only time.duration, run.checkpoint_every, time.geometry and "
                            "render.* may change)\n", sc->source, key, v, key, then);
            return HS_EXIT_INPUT;
        }
    }
    if (!(ck->state.t <= duration * (1 + 1e-9))) {
        fprintf(stderr, "hookswim: --resume: %s/checkpoint: t = %.17g is past the time.duration = %.10g of the run "
                        "that wrote it: not this run's state\n", dir, ck->state.t, duration);
        return HS_EXIT_INPUT;
    }
    return 0;
}

/* Removes dir/name if it is there: 0, or -1 with the reason printed. */
static int remove_stale(const char *dir, const char *name)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (!remove(path) || errno == ENOENT) return 0;
    fprintf(stderr, "hookswim: cannot remove %s: %s\n", path, strerror(errno));
    return -1;
}

int hs_cmd_run(int argc, char **argv)
{
    hs_args a;
    hs_scene sc;
    int rc = hs_cli_parse(argc, argv, HS_OPT_OUT | HS_OPT_PROGRESS | HS_OPT_RESUME, &a);
    if (rc) return rc;
    char scene_path[4096], ckpt_path[4096], old_geometry[32] = "implicit", *history = NULL;
    const char *new_geometry = NULL;
    if (a.resume) {
        if (a.scene) return hs_cli_bad("run --resume DIR continues DIR/scene.ini; no scene file is taken, got", a.scene);
        if (a.out) return hs_cli_bad("run --resume DIR writes into DIR; --out is not taken", NULL);
        /* a continuation changes only the keys resume_may_change names (the detector's
         * options come from the checkpoint); check_resume holds an edited scene.ini to it */
        for (int k = 0; k < a.n_sets; k++) {
            char key[128];
            snprintf(key, sizeof key, "%.*s", (int)strcspn(a.sets[k], "="), a.sets[k]);
            if (!strcmp(key, "time.geometry")) new_geometry = a.sets[k] + 14;
            else if (!resume_may_change(key))
                return hs_cli_bad("run --resume: only time.duration, run.checkpoint_every, time.geometry and "
                                  "render.* may change; not", a.sets[k]);
        }
        struct stat rs;
        if (stat(a.resume, &rs) || !S_ISDIR(rs.st_mode)) {
            fprintf(stderr, "hookswim: run --resume %s: %s\n", a.resume,
                    stat(a.resume, &rs) ? strerror(errno) : "not a directory");
            return HS_EXIT_INPUT;
        }
        snprintf(scene_path, sizeof scene_path, "%s/scene.ini", a.resume);
        snprintf(ckpt_path, sizeof ckpt_path, "%s/checkpoint", a.resume);
        a.scene = scene_path;
        a.out = a.resume;
        /* a run saved before time.geometry existed was fully implicit: it goes on so */
        if (!scene_key_value(scene_path, "geometry", old_geometry, sizeof old_geometry) && !new_geometry) {
            if (a.n_sets == HS_MAX_SETS) return hs_cli_bad("run --resume: too many --set options", NULL);
            a.sets[a.n_sets++] = "time.geometry=implicit";
        }
        if (new_geometry && !strcmp(new_geometry, old_geometry)) new_geometry = NULL; /* no change */
        if (!(history = resume_history(scene_path))) return hs_cli_bad("run --resume: out of memory", NULL);
    }
    if ((rc = hs_cli_load(&a, &sc))) {
        free(history);
        return rc;
    }
#ifndef HS_HAVE_RENDER
    if (sc.render.movie || sc.render.png_every > 0) {
        free(history);
        return hs_cli_bad("run: render.movie and render.png_every need the renderer (built with -DHS_RENDER=OFF)",
                          NULL);
    }
#endif
    const char *dir = a.out ? a.out : "hookswim-run";
    /* one writer: the lock first, before anything of dir is read or written */
    int lock_fd = -1;
    if ((!a.resume && (rc = hs_cli_make_dir(dir))) || (rc = lock_run_dir(dir, &lock_fd))) {
        free(history);
        return rc;
    }
    char *lines = scene_lines(&sc);
    hs_error err;
    hs_swimmer *s = NULL;
    hs_dynamics *d = NULL;
    hs_checkpoint ck = {0};
    FILE *csv = NULL;
#ifdef HS_HAVE_RENDER
    hs_dynamics *pose_d = NULL;
    hs_movie *movie = NULL;
#endif
    hs_bem_opts o = hs_bem_opts_default();
    o.layer = sc.quad;
    o.wall = sc.wall.enabled;
    hs_outcome_opts oo = hs_outcome_opts_default();
    oo.collide_gap = sc.run.collide_gap;
    oo.escape_height = sc.run.escape_height;
    oo.settle_windows = sc.run.settle_windows;
    oo.settle_h = sc.run.settle_h;
    oo.settle_psi = sc.run.settle_psi;
    oo.min_time = sc.run.settle_after;
    oo.min_span = sc.run.settle_span;
    run_log log = {.duration = sc.time.duration, .t_start = wall_now(), .dir = dir, .wall = o.wall, .skip_step = -1,
                   .detect = o.wall, .checkpoint_every = sc.run.checkpoint_every, .scene = lines,
                   .checkpoint_t = NAN,
                   .progress = a.progress || isatty(STDERR_FILENO)};
    log.last_checkpoint = log.t_start;
    if (!lines) {
        rc = hs_cli_bad("run: out of memory", NULL);
        goto end;
    }
    if (hs_outcome_init(&log.outcome, &oo, &err)) {
        rc = hs_cli_fail(&sc, &err);
        goto end;
    }
    if (a.resume) {
        hs_status cst = hs_checkpoint_read(ckpt_path, &ck, &err);
        if (cst) {
            fprintf(stderr, "hookswim: --resume: %s\n", err.msg);
            rc = cst == HS_EINPUT || cst == HS_EIO ? HS_EXIT_INPUT : HS_EXIT_COMPUTE;
            goto end;
        }
        if (ck.n_extra != hs_outcome_state_size() || hs_outcome_load(&log.outcome, ck.extra, &err)) {
            fprintf(stderr, "hookswim: --resume: %s: the outcome detector's state (%d numbers, this build "
                    "takes %d): %s\n", ckpt_path, ck.n_extra, hs_outcome_state_size(),
                    ck.n_extra != hs_outcome_state_size() ? "wrong size" : err.msg);
            rc = HS_EXIT_INPUT;
            goto end;
        }
        if ((rc = check_resume(&ck, &sc, dir))) goto end;
        log.checkpoint_t = ck.state.t;
        /* the verdict so far (a run that ended decided stays decided) */
        hs_outcome_summary os;
        hs_outcome_summarize(&log.outcome, &os);
        log.verdict = os.kind == HS_OUTCOME_UNDECIDED ? HS_OUTCOME_RUNNING : os.kind;
    }
    if (hs_swimmer_create(&sc.swimmer, &s, &err)) {
        rc = hs_cli_fail(&sc, &err);
        goto end;
    }
    if (hs_dynamics_create(s, &o, &d, &err)) {
        rc = hs_cli_fail(&sc, &err);
        goto end;
    }
    log.d = d;
    if (a.resume && hs_state_check(d, &ck.state, &err)) {
        fprintf(stderr, "hookswim: --resume: %s: not a state of this run: %s\n", ckpt_path, err.msg);
        rc = HS_EXIT_INPUT;
        goto end;
    }
#ifdef HS_HAVE_RENDER
    /* the movie next: a GL or encoder failure stops the run before any work; it draws
     * with a pose-only dynamics of its own.  A resumed run does not continue the movie
     * (an MP4 cannot be appended to): `hookswim render DIR` redraws the whole run. */
    if (!a.resume && (sc.render.movie || sc.render.png_every > 0) &&
        (hs_dynamics_create_pose_only(s, &pose_d, &err) || open_movie(&sc, dir, pose_d, &movie, &err))) {
        rc = hs_cli_fail(&sc, &err);
        goto end;
    }
#endif
    char *text = hs_cli_scene_text(&sc);
    if (text && history) { /* the scene, then what the continuations changed */
        char line[256] = "";
        if (new_geometry)
            snprintf(line, sizeof line, RESUMED_MARK "%.10g with time.geometry = %s (it was %s before)\n", ck.state.t,
                     new_geometry, old_geometry);
        char *all = malloc(strlen(text) + strlen(history) + strlen(line) + 1);
        if (all) sprintf(all, "%s%s%s", text, history, line);
        free(text);
        text = all;
    }
    if (!text || hs_cli_write_file(dir, "scene.ini", text)) {
        if (!text) fprintf(stderr, "hookswim: out of memory\n");
        free(text);
        rc = HS_EXIT_COMPUTE;
        goto end;
    }
    free(text);
    hs_state state;
    char path[4096], mp4_part[4200];
    snprintf(path, sizeof path, "%s/trajectory.csv", dir);
    snprintf(mp4_part, sizeof mp4_part, "%s/movie.mp4.part", dir);
    int movie_part_removed = 0;
    if (a.resume) {
        state = ck.state;
        log.csv_bytes = ck.csv_bytes;
        log.wall_before = ck.wall_seconds;
        log.newton_total = ck.newton_total;
        log.last = state;
        log.have_last = 1;
        log.skip_step = state.step == 0 ? 0 : -1;
        if (o.wall) log.gap = hs_dynamics_wall_gap(d, state.x, state.Q, &state.pose);
        if (!(csv = reopen_trajectory(path, ck.csv_bytes))) { /* cut back to the checkpoint: no row lost */
            rc = HS_EXIT_INPUT;
            goto end;
        }
        /* from here on the trajectory grows: an old summary must not call it completed, and
         * a movie.mp4.part left by a killed run (no index: unplayable) goes */
        movie_part_removed = access(mp4_part, F_OK) == 0;
        if (remove_stale(dir, "summary.json") || remove_stale(dir, "movie.mp4.part")) {
            rc = HS_EXIT_COMPUTE;
            goto end;
        }
    } else {
        hs_hook_state h;
        double x0[3] = {sc.initial.position[0], sc.initial.position[1], sc.initial.position[2]}, Q0[9];
        if (o.wall) x0[2] = sc.initial.height;
        initial_orientation(&sc, Q0);
        if (initial_hook(&sc, s, &o, &h, &err)) {
            rc = hs_cli_fail(&sc, &err);
            goto end;
        }
        if (o.wall) { /* the swimmer must start clear of the wall */
            hs_hook_pose p0;
            if (hs_dynamics_pose(d, &h, &p0, NULL, &err)) {
                rc = hs_cli_fail(&sc, &err);
                goto end;
            }
            double gap0 = hs_dynamics_wall_gap(d, x0, Q0, &p0);
            if (!(gap0 > sc.run.collide_gap)) {
                fprintf(stderr, "hookswim: %s: at t = 0 the swimmer's gap to the wall is %.4g abar, not above "
                        "run.collide_gap = %g: raise initial.height (%g) or change initial.angle (%g degrees)\n",
                        sc.source, gap0, sc.run.collide_gap, sc.initial.height, sc.initial.angle);
                rc = HS_EXIT_INPUT;
                goto end;
            }
        }
        if (hs_state_init(d, x0, Q0, &h, &state, &err)) {
            rc = hs_cli_fail(&sc, &err);
            goto end;
        }
        /* an earlier run's outputs: its checkpoint must not be resumed into this run, nor
         * its summary or movie stand beside this run's trajectory */
        if (remove_stale(dir, "checkpoint") || remove_stale(dir, "summary.json") ||
            remove_stale(dir, "movie.mp4")) {
            rc = HS_EXIT_COMPUTE;
            goto end;
        }
        if (!(csv = fopen(path, "w"))) {
            fprintf(stderr, "hookswim: cannot write %s: %s\n", path, strerror(errno));
            rc = HS_EXIT_COMPUTE;
            goto end;
        }
        write_header(csv);
    }
    log.csv = csv;
#ifdef HS_HAVE_RENDER
    log.movie = movie;
#endif
    struct sigaction sa = {0}, old_int, old_term;
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESETHAND; /* a second signal stops at once, like kill -9 */
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    hs_stepper_opts so = hs_stepper_opts_default();
    so.dt = sc.time.dt;
    so.duration = sc.time.duration;
    so.scheme = (hs_scheme)sc.time.scheme;
    so.geometry = (hs_geometry)sc.time.geometry;
    double c0 = (double)clock() / CLOCKS_PER_SEC;
    const double x0[3] = {state.x[0], state.x[1], state.x[2]};
    hs_status st = log.verdict == HS_OUTCOME_RUNNING ? hs_run(d, &state, &so, observe, &log, &err) : HS_OK;
    /* the last state, whatever ended the run (before the verdict "undecided", so that a
     * resumed run with a longer time.duration goes on deciding) */
    write_checkpoint(&log);
    if (!st && log.detect && log.verdict == HS_OUTCOME_RUNNING && !stop_requested && !log.io_error &&
        state.t >= so.duration * (1 - 1e-12))
        log.verdict = hs_outcome_finish(&log.outcome);
    /* even a cut step's predicted pose reached through the wall: the swimmer hit it */
    int hit = st == HS_EWALL && log.detect;
    char hit_msg[sizeof err.msg] = "";
    if (hit) {
        log.verdict = HS_OUTCOME_COLLIDED;
        snprintf(hit_msg, sizeof hit_msg, "%s", err.msg);
        st = HS_OK;
    }
    double cpu = (double)clock() / CLOCKS_PER_SEC - c0, wall = wall_now() - log.t_start;
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    if (log.progress) fputc('\n', stderr);
    if (fclose(csv)) log.io_error = 1;
    csv = NULL;
#ifdef HS_HAVE_RENDER
    /* closed before the summary: the movie of the frames so far plays after an interruption */
    long movie_frames = 0, movie_stills = 0;
    hs_movie_times mt = {0, 0, 0};
    char codec[32] = "";
    if (log.movie) {
        movie_frames = hs_movie_frames(log.movie);
        movie_stills = hs_movie_stills(log.movie);
        snprintf(codec, sizeof codec, "%s", hs_movie_codec(log.movie));
        hs_error cerr;
        double t0 = wall_now();
        mt = hs_movie_timings(log.movie);
        hs_status cst = hs_movie_close(log.movie, 1, &cerr); /* flushes the encoder */
        mt.encode += wall_now() - t0;
        log.movie = movie = NULL;
        if (cst && !log.movie_st) {
            log.movie_st = cst;
            log.movie_err = cerr;
        }
    }
    if (!st && log.movie_st) {
        st = log.movie_st;
        err = log.movie_err;
    }
#endif
    const char *status = st ? "failed" : log.io_error ? "io-error" : stop_requested ? "interrupted" : "completed";
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "status", status);
    if (st) cJSON_AddStringToObject(root, "error", err.msg);
    else if (log.io_error) cJSON_AddStringToObject(root, "error", log.io_msg);
    if (log.detect) add_outcome(root, &log);
    if (hit) cJSON_AddStringToObject(root, "collision", hit_msg);
    cJSON_AddNumberToObject(root, "t_end", state.t);
    cJSON_AddNumberToObject(root, "steps", state.step);
    cJSON_AddNumberToObject(root, "step_cuts", state.cuts);
    cJSON_AddNumberToObject(root, "jacobians", state.jacobians);
    cJSON_AddNumberToObject(root, "newton_per_step", state.step ? log.newton_total / state.step : 0);
    cJSON_AddNumberToObject(root, "psi_end", state.pose.psi);
    double disp[3];
    hs_v3_sub(disp, state.x, x0);
    if (!a.resume) {
        cJSON_AddItemToObject(root, "displacement", cJSON_CreateDoubleArray(disp, 3));
        cJSON_AddNumberToObject(root, "mean_speed", state.t > 0 ? hs_v3_norm(disp) / state.t : 0);
    }
    double revs = state.h.phi / (2 * M_PI), wall_total = log.wall_before + wall;
    cJSON_AddNumberToObject(root, "motor_revolutions", revs);
    cJSON_AddNumberToObject(root, "cpu_seconds", cpu);
    cJSON_AddNumberToObject(root, "wall_seconds", wall_total);
    cJSON_AddNumberToObject(root, "wall_seconds_per_revolution", revs > 0 ? wall_total / revs : 0);
    cJSON_AddNumberToObject(root, "nodes", s->body.n_nodes + s->flag.n_nodes);
    cJSON_AddNumberToObject(root, "checkpoints", log.checkpoints);
    if (log.ckpt_st) cJSON_AddStringToObject(root, "checkpoint_error", log.ckpt_err.msg);
    if (a.resume) cJSON_AddNumberToObject(root, "resumed_at", ck.state.t);
    double tt[3], img_s;
    long calls = hs_dynamics_totals(d, tt), img = hs_dynamics_wall_totals(d, &img_s);
    cJSON *tm = cJSON_AddObjectToObject(root, "timing");
    cJSON_AddStringToObject(tm, "over", a.resume ? "this resumed part" : "the run");
    cJSON_AddNumberToObject(tm, "bem_solves", (double)calls);
    cJSON_AddNumberToObject(tm, "rod_seconds", tt[0]);
    cJSON_AddNumberToObject(tm, "assembly_seconds", tt[1]);
    cJSON_AddNumberToObject(tm, "lu_solve_seconds", tt[2]);
    long refined, factorised = hs_dynamics_solver_counts(d, &refined);
    cJSON_AddNumberToObject(tm, "factorisations", (double)factorised);
    cJSON_AddNumberToObject(tm, "refined_solves", (double)refined);
    cJSON_AddNumberToObject(tm, "wall_image_assemblies", (double)img);
    cJSON_AddNumberToObject(tm, "wall_image_seconds", img_s);
    int steps_here = state.step - (a.resume ? ck.state.step : 0);
    cJSON_AddNumberToObject(tm, "solves_per_step", steps_here > 0 ? (double)calls / steps_here : 0);
#ifdef HS_HAVE_RENDER
    if (a.resume) { /* the movie of the first part, if any, does not cover this one */
        char mp4[4200];
        snprintf(mp4, sizeof mp4, "%s/movie.mp4", dir);
        int have = access(mp4, F_OK) == 0;
        if (have || movie_part_removed || sc.render.movie || sc.render.png_every > 0) {
            cJSON *mv = cJSON_AddObjectToObject(root, "movie");
            if (have) cJSON_AddStringToObject(mv, "file", "movie.mp4");
            else cJSON_AddNullToObject(mv, "file");
            cJSON_AddBoolToObject(mv, "whole", 0);
            if (movie_part_removed)
                cJSON_AddStringToObject(mv, "removed", "movie.mp4.part: left by a run killed while writing it, no index");
            cJSON_AddStringToObject(mv, "note", "not continued by --resume; hookswim render DIR redraws the run");
        }
    }
    if (!a.resume && (sc.render.movie || sc.render.png_every > 0)) {
        cJSON *mv = cJSON_AddObjectToObject(root, "movie");
        if (sc.render.movie) {
            cJSON_AddStringToObject(mv, "file", "movie.mp4");
            cJSON_AddStringToObject(mv, "codec", codec);
        }
        long expected = sc.render.movie ? hs_movie_frame_total(
            &(hs_movie_opts){.fps = sc.render.fps, .time_per_second = sc.render.time_per_second,
                             .t_end = sc.time.duration}, 0) : 0;
        cJSON_AddNumberToObject(mv, "frames", (double)movie_frames);
        cJSON_AddNumberToObject(mv, "frames_expected", (double)expected);
        /* whole: every frame of the run's duration, the file closed and renamed */
        if (sc.render.movie) cJSON_AddBoolToObject(mv, "whole", !log.movie_st && movie_frames == expected);
        cJSON_AddNumberToObject(mv, "fps", sc.render.fps);
        cJSON_AddNumberToObject(mv, "seconds", sc.render.fps > 0 ? (double)movie_frames / sc.render.fps : 0);
        cJSON_AddNumberToObject(mv, "stills", (double)movie_stills);
        cJSON_AddNumberToObject(mv, "draw_seconds", mt.draw);
        cJSON_AddNumberToObject(mv, "encode_seconds", mt.encode);
        cJSON_AddNumberToObject(mv, "png_seconds", mt.png);
    }
#endif
    char *json = cJSON_Print(root);
    cJSON_Delete(root);
    /* the first failure first: a full disk fails the trajectory before the summary */
    if (log.io_error) {
        fprintf(stderr, "hookswim: writing the trajectory failed: %s; the run stopped at t = %.6g tau\n", log.io_msg,
                log.last.t);
        if (log.ckpt_st) fprintf(stderr, "hookswim: %s\n", log.ckpt_err.msg);
        if (isfinite(log.checkpoint_t))
            fprintf(stderr, "hookswim: the checkpoint at t = %.6g tau is kept: run --resume %s goes on from it\n",
                    log.checkpoint_t, dir);
        rc = HS_EXIT_COMPUTE;
    }
    if (!json || hs_cli_write_file(dir, "summary.json", json)) {
        if (!json) fprintf(stderr, "hookswim: out of memory for %s/summary.json\n", dir);
        rc = HS_EXIT_COMPUTE;
    } else if (st) {
        rc = hs_cli_fail(&sc, &err);
    } else if (log.io_error) {
        /* said above */
    } else {
        char verdict[48] = "";
        if (log.detect) snprintf(verdict, sizeof verdict, ", %s", hs_outcome_name(log.verdict));
        fprintf(stderr, "hookswim: %s: %d steps to t = %.4g tau, %.2f motor revolutions, psi = %.4f, %s%s\n",
                dir, state.step, state.t, revs, state.pose.psi, status, verdict);
        if (log.ckpt_st) fprintf(stderr, "hookswim: warning: %s\n", log.ckpt_err.msg);
    }
    free(json);
    if (rc == 0 && stop_requested) rc = 128 + stop_requested; /* 130 after SIGINT, 143 after SIGTERM */
end:
    if (csv) fclose(csv);
    free(history);
    free(lines);
    hs_lock_release(lock_fd);
    hs_checkpoint_clear(&ck);
#ifdef HS_HAVE_RENDER
    hs_movie_close(movie, 0, NULL); /* only on the early failures: NULL after a run */
    hs_dynamics_free(pose_d);
#endif
    hs_dynamics_free(d);
    hs_swimmer_free(s);
    return rc;
}

/* cmd_run.c - `hookswim run`: time stepping of the elastic-hook swimmer, streamed to
 * DIR/trajectory.csv through the stepper's observer, with DIR/scene.ini (the resolved
 * scene, written first) and DIR/summary.json (written last, whole).  With
 * render.movie = 1 the same observer feeds DIR/movie.mp4 (and render.png_every the
 * stills in DIR/frames/) while the run goes on. */
#include "cli.h"

#ifdef HS_HAVE_RENDER
#include "hookswim/movie.h"
#endif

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

static void on_signal(int sig)
{
    (void)sig;
    stop_requested = 1;
}

static double wall_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

typedef struct run_log {
    FILE *csv;
    double duration, t_start, last_report;
    int progress;
    int io_error;
    double newton_total;
    double timing[3];
#ifdef HS_HAVE_RENDER
    hs_movie *movie;    /* NULL: no movie or stills */
    hs_status movie_st; /* the movie's first failure */
    hs_error movie_err;
#endif
} run_log;

static void write_header(FILE *f)
{
    fputs("t,x,y,z,eB_x,eB_y,eB_z,eP_x,eP_y,eP_z,psi,U_x,U_y,U_z,Omega_x,Omega_y,Omega_z,omega_M,"
          "n1,n2,n3,m1,m2,m3,phi_H,revolutions,eT_x,eT_y,eT_z,dt,newton\n", f);
}

/* One row per state: lab-frame position, axes and velocities; hook state; flagellum axis. */
static int observe(const hs_state *s, void *user)
{
    run_log *log = user;
    double eB[3] = {s->Q[0], s->Q[3], s->Q[6]}, eP[3] = {s->Q[1], s->Q[4], s->Q[7]};
    double U[3], W[3], eT[3];
    hs_m3_apply(U, s->Q, s->r.U);
    hs_m3_apply(W, s->Q, s->r.Omega);
    hs_m3_apply(eT, s->Q, s->pose.eT);
    int n = fprintf(log->csv,
                    "%.10g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.10g,%.10g,%.10g,%.10g,"
                    "%.10g,%.10g,%.10g,%.10g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.10g,%.10g,%.10g,"
                    "%.10g,%.6g,%d\n",
                    s->t, s->x[0], s->x[1], s->x[2], eB[0], eB[1], eB[2], eP[0], eP[1], eP[2], s->pose.psi,
                    U[0], U[1], U[2], W[0], W[1], W[2], s->r.omega_M, s->h.n[0], s->h.n[1], s->h.n[2],
                    s->h.m[0], s->h.m[1], s->h.m[2], s->h.phi, s->h.phi / (2 * M_PI), eT[0], eT[1], eT[2],
                    s->dt, s->newton);
    if (n < 0 || fflush(log->csv)) log->io_error = 1;
    log->newton_total += s->newton;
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
        fprintf(stderr, "\rhookswim run: t = %.4f / %.4f tau (%3.0f%%), %d steps%s, %.2f steps/s, ETA %.0f s   ",
                s->t, log->duration, 100 * frac, s->step, frames, s->step / fmax(el, 1e-9), eta);
        log->last_report = now;
    }
    return stop_requested || log->io_error || movie_failed;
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
    hs_cli_movie_opts(sc, &mo);
    mo.t_end = sc->time.duration;
    mo.movie_path = sc->render.movie ? mp4 : NULL;
    if (sc->render.png_every > 0) {
        if (mkdir(frames, 0777) && errno != EEXIST)
            return hs_error_set(err, HS_EIO, "%s: cannot create: %s", frames, strerror(errno));
        mo.still_dir = frames;
        mo.png_every = sc->render.png_every;
    }
    return hs_movie_create(&mo, d, m, err);
}
#endif

int hs_cmd_run(int argc, char **argv)
{
    hs_args a;
    hs_scene sc;
    int rc = hs_cli_parse(argc, argv, HS_OPT_OUT | HS_OPT_PROGRESS, &a);
    if (rc || (rc = hs_cli_load(&a, &sc))) return rc;
    if (sc.swimmer.hook_model != HS_HOOK_KIRCHHOFF)
        return hs_cli_bad("run: the time stepper is for hook.model = kirchhoff; set it", NULL);
#ifndef HS_HAVE_RENDER
    if (sc.render.movie || sc.render.png_every > 0)
        return hs_cli_bad("run: render.movie and render.png_every need the renderer (built with -DHS_RENDER=OFF)",
                          NULL);
#endif
    const char *dir = a.out ? a.out : "hookswim-run";
    hs_error err;
    hs_swimmer *s = NULL;
    hs_dynamics *d = NULL;
#ifdef HS_HAVE_RENDER
    hs_dynamics *pose_d = NULL;
    hs_movie *movie = NULL;
#endif
    hs_bem_opts o = hs_bem_opts_default();
    o.layer = sc.quad;
    if (hs_swimmer_create(&sc.swimmer, &s, &err)) return hs_cli_fail(&sc, &err);
    if ((rc = hs_cli_make_dir(dir))) goto end;
#ifdef HS_HAVE_RENDER
    /* the movie first: a GL or encoder failure stops the run before any work; it draws
     * with a pose-only dynamics of its own */
    if ((sc.render.movie || sc.render.png_every > 0) &&
        (hs_dynamics_create_pose_only(s, &pose_d, &err) || open_movie(&sc, dir, pose_d, &movie, &err))) {
        rc = hs_cli_fail(&sc, &err);
        goto end;
    }
#endif
    char *text = hs_cli_scene_text(&sc);
    if (!text || hs_cli_write_file(dir, "scene.ini", text)) {
        free(text);
        fprintf(stderr, "hookswim: cannot write %s/scene.ini\n", dir);
        rc = HS_EXIT_COMPUTE;
        goto end;
    }
    free(text);
    if (hs_dynamics_create(s, &o, &d, &err)) {
        rc = hs_cli_fail(&sc, &err);
        goto end;
    }
    /* the initial hook */
    hs_hook_state h = {{0, 0, 0}, {1e-3, 0, -sc.swimmer.motor_torque}, 0};
    if (sc.initial.hook == HS_INITIAL_GIVEN) {
        memcpy(h.n, sc.initial.force, sizeof h.n);
        h.m[0] = sc.initial.moment[0];
        h.m[1] = sc.initial.moment[1];
    } else if (sc.initial.hook == HS_INITIAL_STEADY) {
        hs_steady res;
        int newton = 0;
        const hs_hook_state guess = hs_steady_default_guess();
        const hs_swimmer_params *p = &sc.swimmer;
        if (hs_steady_continue(d, p->hook_gamma, p->hook_length, p->hook_stiffness, 1.0, &guess, &res,
                               &newton, &err)) {
            rc = hs_cli_fail(&sc, &err);
            goto end;
        }
        h = res.h;
    }
    const double Q0[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    hs_state state;
    if (hs_state_init(d, sc.initial.position, Q0, &h, &state, &err)) {
        rc = hs_cli_fail(&sc, &err);
        goto end;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/trajectory.csv", dir);
    run_log log = {.duration = sc.time.duration, .t_start = wall_now(),
                   .progress = a.progress || isatty(STDERR_FILENO)};
    log.csv = fopen(path, "w");
    if (!log.csv) {
        fprintf(stderr, "hookswim: cannot write %s\n", path);
        rc = HS_EXIT_COMPUTE;
        goto end;
    }
    write_header(log.csv);
#ifdef HS_HAVE_RENDER
    log.movie = movie;
#endif
    struct sigaction sa = {0}, old_int, old_term;
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    hs_stepper_opts so = hs_stepper_opts_default();
    so.dt = sc.time.dt;
    so.duration = sc.time.duration;
    so.scheme = (hs_scheme)sc.time.scheme;
    double c0 = (double)clock() / CLOCKS_PER_SEC;
    const double x0[3] = {state.x[0], state.x[1], state.x[2]};
    hs_status st = hs_run(d, &state, &so, observe, &log, &err);
    double cpu = (double)clock() / CLOCKS_PER_SEC - c0, wall = wall_now() - log.t_start;
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    if (log.progress) fputc('\n', stderr);
    if (fclose(log.csv)) log.io_error = 1;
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
    const char *outcome = st ? "failed" : log.io_error ? "io-error" : stop_requested ? "interrupted" : "completed";
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "status", outcome);
    if (st) cJSON_AddStringToObject(root, "error", err.msg);
    cJSON_AddNumberToObject(root, "t_end", state.t);
    cJSON_AddNumberToObject(root, "steps", state.step);
    cJSON_AddNumberToObject(root, "step_cuts", state.cuts);
    cJSON_AddNumberToObject(root, "jacobians", state.jacobians);
    cJSON_AddNumberToObject(root, "newton_per_step", state.step ? log.newton_total / state.step : 0);
    cJSON_AddNumberToObject(root, "psi_end", state.pose.psi);
    double disp[3];
    hs_v3_sub(disp, state.x, x0);
    cJSON_AddItemToObject(root, "displacement", cJSON_CreateDoubleArray(disp, 3));
    cJSON_AddNumberToObject(root, "mean_speed", state.t > 0 ? hs_v3_norm(disp) / state.t : 0);
    double revs = state.h.phi / (2 * M_PI);
    cJSON_AddNumberToObject(root, "motor_revolutions", revs);
    cJSON_AddNumberToObject(root, "cpu_seconds", cpu);
    cJSON_AddNumberToObject(root, "wall_seconds", wall);
    cJSON_AddNumberToObject(root, "wall_seconds_per_revolution", revs > 0 ? wall / revs : 0);
    cJSON_AddNumberToObject(root, "nodes", s->body.n_nodes + s->flag.n_nodes);
    double tt[3];
    long calls = hs_dynamics_totals(d, tt);
    cJSON *tm = cJSON_AddObjectToObject(root, "timing");
    cJSON_AddNumberToObject(tm, "bem_solves", (double)calls);
    cJSON_AddNumberToObject(tm, "rod_seconds", tt[0]);
    cJSON_AddNumberToObject(tm, "assembly_seconds", tt[1]);
    cJSON_AddNumberToObject(tm, "lu_solve_seconds", tt[2]);
    cJSON_AddNumberToObject(tm, "solves_per_step", state.step ? (double)calls / state.step : 0);
#ifdef HS_HAVE_RENDER
    if (sc.render.movie || sc.render.png_every > 0) {
        cJSON *mv = cJSON_AddObjectToObject(root, "movie");
        if (sc.render.movie) {
            cJSON_AddStringToObject(mv, "file", "movie.mp4");
            cJSON_AddStringToObject(mv, "codec", codec);
        }
        cJSON_AddNumberToObject(mv, "frames", (double)movie_frames);
        cJSON_AddNumberToObject(mv, "frames_expected", sc.render.movie ? (double)hs_movie_frame_total(
            &(hs_movie_opts){.fps = sc.render.fps, .time_per_second = sc.render.time_per_second,
                             .t_end = sc.time.duration}, 0) : 0);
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
    if (!json || hs_cli_write_file(dir, "summary.json", json)) {
        fprintf(stderr, "hookswim: cannot write %s/summary.json\n", dir);
        rc = HS_EXIT_COMPUTE;
    } else if (st) {
        rc = hs_cli_fail(&sc, &err);
    } else if (log.io_error) {
        fprintf(stderr, "hookswim: writing %s failed\n", path);
        rc = HS_EXIT_COMPUTE;
    } else {
        fprintf(stderr, "hookswim: %s: %d steps to t = %.4g tau, %.2f motor revolutions, psi = %.4f, %s\n",
                dir, state.step, state.t, revs, state.pose.psi, outcome);
    }
    free(json);
end:
#ifdef HS_HAVE_RENDER
    hs_movie_close(movie, 0, NULL); /* only on the early failures: NULL after a run */
    hs_dynamics_free(pose_d);
#endif
    hs_dynamics_free(d);
    hs_swimmer_free(s);
    return rc;
}

/* cmd_render.c - `hookswim render DIR`: re-renders a saved run without simulating.
 *
 * The swimmer comes from DIR/scene.ini (with --set overrides of render.* keys only, e.g.
 * another camera, size or frame rate: any other key would draw another physics than the
 * run's, and is refused with exit 2, naming it and the run that would compute it), the states from DIR/trajectory.csv (the columns cmd_run.c writes; this
 * reads them by name: t, x, y, z, eB_*, eP_*, n1..n3, m1..m3, phi_H).  The hook's shape
 * follows from (n, m, phi) by hs_dynamics_pose, so the trajectory holds all a frame needs.
 * Output: DIR/movie.mp4, or the FILE.mp4 of -o FILE.mp4 (through its .part beside it,
 * renamed when complete or interrupted), or with --frame T OUT.png the still at time T
 * (-o is refused there: the still's path is given).  --from T0 / --to T1: the movie's frames
 * (and stills) only from T0 to T1, the path and drop-lines gathered from the run's start
 * (hs_movie_opts.frames_from, t_end).  Everything about the
 * input is checked before anything is written: also a movie of more frames than movie.h's
 * bound, or spanning less than one frame interval (hs_movie_create).  SIGINT and SIGTERM
 * stop it between two frames (hs_movie_opts.cancel). */
#include "cli.h"

#include "hookswim/lock.h"
#include "hookswim/movie.h"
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

void hs_cli_movie_opts(const hs_scene *sc, hs_movie_opts *mo, hs_render_style *style)
{
    memset(mo, 0, sizeof *mo);
    *style = hs_render_opts_default(2, 2).style;
    const double *from[7] = {sc->render.color_background, sc->render.color_body, sc->render.color_flagellum,
                             sc->render.color_hook, sc->render.color_path, sc->render.color_wall,
                             sc->render.color_text};
    float *to[7] = {style->background, style->body, style->flagellum, style->hook, style->path, style->wall,
                    style->text};
    const float wall0[3] = {style->wall[0], style->wall[1], style->wall[2]};
    for (int i = 0; i < 7; i++)
        for (int k = 0; k < 3; k++) to[i][k] = (float)from[i][k];
    if (memcmp(wall0, style->wall, sizeof wall0)) /* another wall colour: the grid half as bright */
        for (int k = 0; k < 3; k++) style->grid[k] = 0.5f * style->wall[k];
    mo->style = style;
    mo->axes = sc->render.axes;
    mo->drop_every = sc->render.drop_every;
    mo->width = sc->render.width;
    mo->height = sc->render.height;
    mo->fps = sc->render.fps;
    mo->time_per_second = sc->render.time_per_second;
    mo->camera = (hs_camera_mode)sc->render.camera;
    mo->gl = (hs_gl_backend)sc->render.gl;
    mo->path = sc->render.path;
    mo->overlay = sc->render.overlay;
    mo->no_trail = !sc->render.trail;
    mo->no_inset = !sc->render.inset;
    mo->no_scale_bar = !sc->render.scale_bar;
    mo->abar_um = sc->render.abar_um;
    mo->wall = sc->wall.enabled;
    mo->flow = sc->render.flow;
    mo->flow_resolution = sc->render.flow_resolution;
}

hs_status hs_cli_flow_dynamics(const hs_scene *sc, const hs_swimmer *s, hs_dynamics **out, hs_error *err)
{
    *out = NULL;
    if (!sc->render.flow) return HS_OK;
    hs_bem_opts bo = hs_bem_opts_default();
    bo.layer = sc->quad;
    bo.wall = sc->wall.enabled;
    return hs_dynamics_create(s, &bo, out, err);
}

static volatile sig_atomic_t stop_signal;

static void on_signal(int sig) { stop_signal = sig; }

static double wall_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

enum { NEED = HS_MOVIE_COLUMNS };
typedef hs_csv traj; /* NEED doubles per row, in the order of hs_movie_columns */

static void progress(long done, long total, double t0, int final)
{
    double el = wall_now() - t0, rate = el > 0 ? done / el : 0;
    double eta = rate > 0 ? fmax((double)(total - done), 0) / rate : NAN;
    char bar[31], e[32];
    int fill = total > 0 ? (int)(30.0 * done / total) : 30;
    for (int i = 0; i < 30; i++) bar[i] = i < fill ? '#' : '.';
    bar[30] = '\0';
    fprintf(stderr, "\rhookswim render: [%s] %ld/%ld frames, %.1f fps, ETA %s   %s", bar, done, total,
            rate, hs_cli_eta(eta, e, sizeof e), final ? "\n" : "");
}

int hs_cmd_render(int argc, char **argv)
{
    /* --frame T OUT takes two values: pulled out before the shared parser */
    char *args[HS_MAX_SETS * 2 + 8];
    int n = 0;
    const char *frame_t = NULL, *frame_out = NULL, *movie_out = NULL, *win[2] = {NULL, NULL};
    for (int i = 0; i < argc; i++) {
        int w = !strcmp(argv[i], "--from") ? 0 : !strcmp(argv[i], "--to") ? 1 : -1;
        if (w >= 0) {
            if (i + 1 >= argc) return hs_cli_bad(w ? "--to needs a time T (tau)" : "--from needs a time T (tau)", NULL);
            win[w] = argv[++i];
        } else if (!strcmp(argv[i], "--frame")) {
            if (i + 2 >= argc) return hs_cli_bad("--frame needs a time T (tau) and an output PNG", NULL);
            frame_t = argv[++i];
            frame_out = argv[++i];
        } else if (i >= 2 && (!strcmp(argv[i], "-o") || !strcmp(argv[i], "--out"))) {
            if (i + 1 >= argc || !*argv[i + 1]) return hs_cli_bad("render -o needs the movie's file (FILE.mp4)", NULL);
            movie_out = argv[++i];
        } else if (n < (int)(sizeof args / sizeof args[0])) {
            args[n++] = argv[i];
        } else {
            return hs_cli_bad("too many arguments", NULL);
        }
    }
    hs_args a;
    int rc = hs_cli_parse(n, args, HS_OPT_PROGRESS, &a);
    if (rc) return rc;
    const char *dir = a.scene;
    if (!dir) return hs_cli_bad("render needs the directory of a run (hookswim render DIR)", NULL);
    for (int i = 0; i < a.n_sets; i++) { /* the run's physics stays the run's */
        const char *eq = strchr(a.sets[i], '=');
        size_t len = eq ? (size_t)(eq - a.sets[i]) : strlen(a.sets[i]);
        if (strncmp(a.sets[i], "render.", 7) || len <= 7) {
            fprintf(stderr, "hookswim: render --set %.*s: only render.* keys may be set here: render redraws the "
                            "saved run (%s/scene.ini, %s/trajectory.csv) and changes only how it is drawn; for "
                            "another %.*s run a new run: hookswim run %s/scene.ini --set %.200s --out NEW_DIR\n",
                    (int)(len > 200 ? 200 : len), a.sets[i], dir, dir, (int)(len > 200 ? 200 : len), a.sets[i], dir,
                    a.sets[i]);
            return HS_EXIT_INPUT;
        }
    }
    struct stat sb;
    int pending = 0; /* --dry-run of a run an earlier command would make: its keys checked */
    if (hs_cli_dry_run && stat(dir, &sb)) {
        hs_scene sc0;
        hs_error err0;
        if (hs_scene_load(&sc0, NULL, a.sets, a.n_sets, &err0)) {
            fprintf(stderr, "hookswim: %s\n", err0.msg);
            return err0.status == HS_EINPUT ? HS_EXIT_INPUT : HS_EXIT_COMPUTE;
        }
        pending = 1;
    }
    if (!pending && (stat(dir, &sb) || !S_ISDIR(sb.st_mode))) {
        fprintf(stderr, "hookswim: render %s: %s\n", dir, stat(dir, &sb) ? strerror(errno) : "not a directory");
        return HS_EXIT_INPUT;
    }
    double T = 0;
    if (frame_t) {
        char *end;
        T = strtod(frame_t, &end);
        if (end == frame_t || *end || !isfinite(T))
            return hs_cli_bad("--frame: expected a time in tau, got", frame_t);
        size_t l = strlen(frame_out);
        if (l < 5 || strcmp(frame_out + l - 4, ".png"))
            return hs_cli_bad("--frame: the output must be a .png file, got", frame_out);
    }
    double win_t[2] = {-INFINITY, INFINITY}; /* --from, --to: the movie's window of the run */
    for (int w = 0; w < 2; w++) {
        if (!win[w]) continue;
        const char *opt = w ? "--to" : "--from";
        if (frame_t) {
            fprintf(stderr, "hookswim: render %s: a window of the movie; --frame T OUT.png draws one still, "
                            "%s is not taken with it\n", opt, opt);
            return HS_EXIT_INPUT;
        }
        char *end;
        win_t[w] = strtod(win[w], &end);
        if (end == win[w] || *end || !isfinite(win_t[w]))
            return hs_cli_bad(w ? "render --to: expected a time in tau, got" : "render --from: expected a time in tau, got",
                              win[w]);
    }
    if (!(win_t[0] < win_t[1])) {
        fprintf(stderr, "hookswim: render --from %s --to %s: the window's start must come before its end\n", win[0],
                win[1]);
        return HS_EXIT_INPUT;
    }
    if (movie_out) { /* the movie's file instead of DIR/movie.mp4 */
        size_t l = strlen(movie_out);
        if (frame_t)
            return hs_cli_bad("render: -o names the movie's file; --frame T OUT.png names the still's, -o is not "
                              "taken with it; got -o", movie_out);
        if (l < 5 || strcmp(movie_out + l - 4, ".mp4"))
            return hs_cli_bad("render -o: the movie must be a .mp4 file, got", movie_out);
        char parent[4096];
        const char *slash = strrchr(movie_out, '/');
        snprintf(parent, sizeof parent, "%.*s", slash ? (int)(slash - movie_out) + (slash == movie_out) : 1,
                 slash ? movie_out : ".");
        if (!pending && (stat(parent, &sb) || !S_ISDIR(sb.st_mode))) {
            fprintf(stderr, "hookswim: render -o %s: its folder %s: %s\n", movie_out, parent,
                    stat(parent, &sb) ? strerror(errno) : "not a directory");
            return HS_EXIT_INPUT;
        }
    }
    if (pending) return 0;
    char scene_path[4096], csv_path[4096], mp4[4096];
    snprintf(scene_path, sizeof scene_path, "%s/scene.ini", dir);
    snprintf(csv_path, sizeof csv_path, "%s/trajectory.csv", dir);
    if (movie_out) snprintf(mp4, sizeof mp4, "%s", movie_out);
    else snprintf(mp4, sizeof mp4, "%s/movie.mp4", dir);
    hs_scene sc;
    hs_error err;
    if (hs_scene_load(&sc, scene_path, a.sets, a.n_sets, &err)) {
        fprintf(stderr, "hookswim: %s\n", err.msg);
        return err.status == HS_EINPUT ? HS_EXIT_INPUT : HS_EXIT_COMPUTE;
    }
    traj tr = {0};
    hs_swimmer *s = NULL;
    hs_dynamics *d = NULL, *dflow = NULL;
    hs_movie *m = NULL;
    int lock_fd = -1;
    if ((rc = hs_cli_read_csv(csv_path, hs_movie_columns, NEED, HS_CSV_FINITE | HS_CSV_INCREASING, &tr))) goto end;
    double t_first = tr.v[0], t_last = tr.v[NEED * (tr.rows - 1)];
    if (!frame_t && !(t_last > t_first && t_last > 0)) { /* (t_end = 0 would be an open stream) */
        fprintf(stderr, "hookswim: %s: the run spans no time (t = %g to %g tau): no movie to make\n", csv_path,
                t_first, t_last);
        rc = HS_EXIT_INPUT;
        goto end;
    }
    if (frame_t && (T < t_first - 1e-12 || T > t_last + 1e-12)) {
        fprintf(stderr, "hookswim: --frame %s: outside the run's times [%g, %g] tau (%s)\n", frame_t, t_first,
                t_last, csv_path);
        rc = HS_EXIT_INPUT;
        goto end;
    }
    for (int w = 0; w < 2; w++) /* inside the run; the window's end may be the run's last time */
        if (win[w] && (win_t[w] < t_first - 1e-12 || win_t[w] > t_last + 1e-12 ||
                       (w == 0 && win_t[0] >= t_last) || (w == 1 && win_t[1] <= t_first))) {
            fprintf(stderr, "hookswim: render %s %s: outside the run's times [%g, %g] tau (%s)\n", w ? "--to" : "--from",
                    win[w], t_first, t_last, csv_path);
            rc = HS_EXIT_INPUT;
            goto end;
        }
    if (hs_cli_dry_run) goto end; /* rc = 0: checked, nothing drawn or written */
    if (hs_swimmer_create(&sc.swimmer, &s, &err) || hs_dynamics_create_pose_only(s, &d, &err) ||
        hs_cli_flow_dynamics(&sc, s, &dflow, &err)) {
        rc = hs_cli_fail(&sc, &err);
        goto end;
    }
    hs_movie_opts mo;
    hs_render_style style;
    hs_cli_movie_opts(&sc, &mo, &style);
    mo.cancel = &stop_signal; /* a signal stops a long feed between two frames */
    mo.flow_dynamics = dflow;
    char frames[4096];
    if (frame_t) {
        mo.still_path = frame_out;
        mo.still_time = fmin(fmax(T, t_first), t_last);
    } else {
        mo.movie_path = mp4;
        mo.t_start = t_first;
        mo.t_end = win[1] ? win_t[1] : t_last;
        if (win[0]) mo.frames_from = win_t[0]; /* the path and drop-lines from the run's start */
        if (sc.render.png_every > 0) {
            snprintf(frames, sizeof frames, "%s/frames", dir);
            mo.still_dir = frames; /* created below, once the options have passed */
            mo.png_every = sc.render.png_every;
        }
    }
    /* a movie writes into DIR: one writer at a time (lock.h), the run's or a render's */
    if (!frame_t) {
        hs_status lst = hs_lock_dir(dir, &lock_fd, NULL, &err);
        if (lst) {
            fprintf(stderr, "hookswim: render: %s%s\n", err.msg,
                    lst == HS_EBUSY ? ": one writer per run directory (render --frame T OUT.png writes elsewhere)" : "");
            rc = lst == HS_EBUSY || lst == HS_EIO ? HS_EXIT_INPUT : HS_EXIT_COMPUTE;
            goto end;
        }
    }
    if (hs_movie_create(&mo, d, &m, &err)) {
        rc = hs_cli_fail(&sc, &err);
        goto end;
    }
    if (mo.still_dir && mkdir(frames, 0777) && errno != EEXIST) {
        fprintf(stderr, "hookswim: %s: cannot create: %s\n", frames, strerror(errno));
        rc = HS_EXIT_COMPUTE;
        goto end;
    }
    long total = frame_t ? 0 : hs_movie_frame_total(&mo, t_last);
    int show = !frame_t && (a.progress || isatty(STDERR_FILENO));
    struct sigaction sa = {0}, old_int, old_term;
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    double t0 = wall_now(), last = 0;
    hs_status st = HS_OK;
    for (long i = 0; i < tr.rows && !st && !stop_signal; i++) {
        hs_movie_sample smp;
        hs_movie_sample_from_row(tr.v + (size_t)NEED * i, &smp);
        st = hs_movie_feed(m, &smp, &err);
        if (frame_t && hs_movie_stills(m) > 0) break; /* the still is written: no need to read on */
        if (tr.v[(size_t)NEED * i] >= mo.t_end && !frame_t) break; /* --to: the window's frames are drawn */
        double now = wall_now();
        if (show && now - last > 0.25) {
            progress(hs_movie_frames(m), total, t0, 0);
            last = now;
        }
    }
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    long done = hs_movie_frames(m);
    if (show) progress(done, total, t0, 1);
    double wall = wall_now() - t0;
    char codec[32];
    snprintf(codec, sizeof codec, "%s", hs_movie_codec(m));
    hs_movie_times mt = hs_movie_timings(m);
    double tc = wall_now();
    /* kept when complete or interrupted (the frames so far play); removed after a failure */
    hs_error cerr;
    hs_status cst = hs_movie_close(m, !st, &cerr);
    m = NULL;
    mt.encode += wall_now() - tc; /* the encoder's flush */
    wall += wall_now() - tc;
    if (!st && !cst && mt.flow_frames > 0) /* render.flow: what the flow cost a frame */
        fprintf(stderr, "hookswim: render.flow: %ld frames, %.3f s a frame (the BEM solve %.3f s, %d x %d points "
                        "%.3f s, the rest of the drawing %.3f s)\n", mt.flow_frames,
                (mt.flow_solve + mt.flow_eval) / mt.flow_frames, mt.flow_solve / mt.flow_frames,
                sc.render.flow_resolution, sc.render.flow_resolution / 2, mt.flow_eval / mt.flow_frames,
                (mt.draw - mt.flow_solve - mt.flow_eval) / (mt.flow_frames + mt.flow_skipped));
    if (!st && !cst && mt.flow_skipped > 0)
        fprintf(stderr, "hookswim: render.flow: %ld frames drawn without the flow: a node of the swimmer on the wall "
                        "(the collision)\n", mt.flow_skipped);
    if (st) {
        rc = hs_cli_fail(&sc, &err);
    } else if (cst) {
        rc = hs_cli_fail(&sc, &cerr);
    } else if (frame_t) {
        fprintf(stderr, "hookswim: %s: t = %g tau, %dx%d\n", frame_out, mo.still_time, mo.width, mo.height);
    } else if (stop_signal) {
        fprintf(stderr, "hookswim: %s: interrupted (%s) after %ld of %ld frames; the movie plays them\n", mp4,
                stop_signal == SIGINT ? "SIGINT" : "SIGTERM", done, total);
        rc = 128 + stop_signal;
    } else {
        double w0 = win[0] ? win_t[0] : t_first;
        fprintf(stderr, "hookswim: %s: %ld frames, %dx%d at %d fps (%s), %.2f s of movie for %g tau (t = %g to %g), "
                        "rendered in %.1f s (%.1f fps; drawing %.1f s, encoding %.1f s)\n",
                mp4, done, mo.width, mo.height, mo.fps, codec, (double)done / mo.fps, mo.t_end - w0, w0, mo.t_end,
                wall, wall > 0 ? done / wall : 0, mt.draw, mt.encode);
    }
end:
    hs_movie_close(m, 0, NULL);
    hs_lock_release(lock_fd);
    hs_dynamics_free(d);
    hs_dynamics_free(dflow);
    hs_swimmer_free(s);
    free(tr.v);
    return rc;
}

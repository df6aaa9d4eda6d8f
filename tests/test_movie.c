/* The movie module: interpolation between solver steps (the orientation turns about one
 * axis at a constant rate and stays a rotation; the rest is linear), the frame count of
 * a movie fed at uneven steps, and a movie closed early that keeps the frames so far;
 * drop-lines at their times, axes, and the scene's colours; counts past movie.h's bounds
 * and movies of less than one frame refused by hs_movie_create; a feed of 10^5 frames
 * stopped by a signal through opts.cancel, and going on after it. */
#include "hookswim/movie.h"
#include "hookswim/png.h"
#include "hookswim/scene.h"
#include "hookswim/vec3.h"
#include "test_util.h"

#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

static double orthonormality_error(const double Q[9])
{
    double e = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double d = 0;
            for (int k = 0; k < 3; k++) d += Q[3 * k + i] * Q[3 * k + j];
            e = fmax(e, fabs(d - (i == j)));
        }
    return e;
}

static double matrix_diff(const double A[9], const double B[9])
{
    double e = 0;
    for (int k = 0; k < 9; k++) e = fmax(e, fabs(A[k] - B[k]));
    return e;
}

static void test_interpolation(void)
{
    /* a = some rotation Q0; b = R[theta u] Q0 with theta = 2.5 rad (well past a step's turn) */
    hs_movie_sample a = {0}, b = {0}, c;
    const double u0[3] = {0.3, -0.7, 0.4}, axis[3] = {0.48, 0.6, -0.64};
    hs_m3_rotation(a.Q, u0);
    const double theta = 2.5, frac = 0.3;
    double Rb[9], Rs[9], expect[9], ut[3];
    hs_v3_scale(ut, theta, axis);
    hs_m3_rotation(Rb, ut);
    hs_m3_mul(b.Q, Rb, a.Q);
    a.t = 1.0;
    b.t = 1.5;
    hs_v3_set(a.x, 1, 2, 3);
    hs_v3_set(b.x, 2, 0, 3);
    hs_v3_set(a.h.n, 0.1, 0.2, 0.3);
    hs_v3_set(b.h.n, 0.3, 0.2, 0.1);
    hs_v3_set(a.h.m, 0.5, -0.2, -1);
    hs_v3_set(b.h.m, 0.7, -0.4, -1);
    a.h.phi = 10;
    b.h.phi = 12;
    hs_movie_interpolate(&a, &b, a.t + frac * (b.t - a.t), &c);
    hs_v3_scale(ut, frac * theta, axis);
    hs_m3_rotation(Rs, ut);
    hs_m3_mul(expect, Rs, a.Q);
    hs_test_abs(matrix_diff(c.Q, expect), 0, 1e-12, "orientation at 0.3 of the step = R[0.3 theta u] Q_a");
    hs_test_abs(orthonormality_error(c.Q), 0, 1e-14, "interpolated orientation is orthonormal");
    hs_test_abs(c.x[0], 1.3, 1e-14, "x^B linear");
    hs_test_abs(c.x[1], 1.4, 1e-14, "x^B linear (y)");
    hs_test_abs(c.h.n[0], 0.16, 1e-14, "n linear");
    hs_test_abs(c.h.m[1], -0.26, 1e-14, "m linear");
    hs_test_abs(c.h.m[2], -1, 1e-15, "m_3 = -tau^M kept");
    hs_test_abs(c.h.phi, 10.6, 1e-13, "phi linear");
    hs_movie_interpolate(&a, &b, a.t, &c);
    hs_test_abs(matrix_diff(c.Q, a.Q), 0, 1e-14, "start of the step: Q_a");
    hs_movie_interpolate(&a, &b, b.t, &c);
    hs_test_abs(matrix_diff(c.Q, b.Q), 0, 1e-14, "end of the step: Q_b");
    hs_movie_interpolate(&a, &b, b.t + 7, &c);
    hs_test_abs(c.t, b.t, 0, "times past the step are clamped");
}

static void test_frame_total(void)
{
    hs_movie_opts o = {.fps = 10, .time_per_second = 0.05, .t_end = 0.05};
    hs_test(hs_movie_frame_total(&o, 0) == 10, "0.05 tau at 0.05 tau/s and 10 fps: %ld frames (10)",
            hs_movie_frame_total(&o, 0));
    o.t_end = 0;
    hs_test(hs_movie_frame_total(&o, 0.05) == 11, "open stream to t = 0.05 including t = 0: %ld frames (11)",
            hs_movie_frame_total(&o, 0.05));
}

/* A movie fed at uneven steps gets one frame per dt_f, whatever the steps; closed after an
 * interruption the MP4 is renamed into place. */
static void test_feed(void)
{
    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, 'A');
    p.hook_model = HS_HOOK_KIRCHHOFF;
    p.mesh_nodes = 300;
    hs_swimmer *s = NULL;
    hs_dynamics *d = NULL;
    hs_movie *m = NULL;
    hs_error err = {0};
    hs_status st = hs_swimmer_create(&p, &s, &err);
    if (!st) st = hs_dynamics_create_pose_only(s, &d, &err);
    hs_movie_opts o = {.width = 96, .height = 54, .fps = 25, .time_per_second = 0.1, .path = 1,
                       .overlay = 0, .t_end = 0.2, .movie_path = "test_movie.mp4"};
    remove("test_movie.mp4");
    if (!st) st = hs_movie_create(&o, d, &m, &err);
    hs_test(st == HS_OK, "movie created%s%s", st ? ": " : "", st ? err.msg : "");
    if (st) goto end;
    /* uneven steps: 0.013, 0.001, 0.03, ... up to 0.2 */
    hs_movie_sample smp = {0};
    hs_m3_identity(smp.Q);
    smp.h.m[0] = 0.3;
    smp.h.m[2] = -1;
    double t = 0;
    int steps = 0;
    while (st == HS_OK) {
        smp.t = t;
        smp.x[0] = -1.2 * t;
        smp.h.phi = 38 * t;
        double u[3] = {6 * t, 0, 0};
        hs_m3_rotation(smp.Q, u);
        st = hs_movie_feed(m, &smp, &err);
        steps++;
        if (t >= 0.2) break;
        t = fmin(0.2, t + 0.001 + 0.03 * fabs(sin(7.0 * steps)));
    }
    hs_test(st == HS_OK, "fed %d uneven steps%s%s", steps, st ? ": " : "", st ? err.msg : "");
    long frames = hs_movie_frames(m);
    hs_test(frames == 50, "frames: %ld (0.2 tau at 0.1 tau/s, 25 fps: 50)", frames);
    st = hs_movie_close(m, 1, &err);
    hs_test(st == HS_OK, "closed%s%s", st ? ": " : "", st ? err.msg : "");
    FILE *f = fopen("test_movie.mp4", "rb"), *g = fopen("test_movie.mp4.part", "rb");
    hs_test(f && !g, "test_movie.mp4 renamed into place, no .part left");
    if (f) fclose(f);
    if (g) fclose(g);
end:
    hs_dynamics_free(d);
    hs_swimmer_free(s);
}

/* A wall run's movie keeps x^B at t = 0, 0.05, ... as the drop-lines' upper ends, at the
 * interpolated positions, whatever the steps; the still with drop-lines and axes differs
 * from the one without; the scene's default colours are the renderer's. */
static void test_drops_and_style(void)
{
    hs_scene sc;
    hs_scene_default(&sc);
    hs_render_style rs = hs_render_opts_default(2, 2).style;
    const double *sc_col[7] = {sc.render.color_background, sc.render.color_body, sc.render.color_flagellum,
                               sc.render.color_hook, sc.render.color_path, sc.render.color_wall,
                               sc.render.color_text};
    const float *r_col[7] = {rs.background, rs.body, rs.flagellum, rs.hook, rs.path, rs.wall, rs.text};
    int same = 1;
    for (int i = 0; i < 7; i++)
        for (int k = 0; k < 3; k++) same &= (float)sc_col[i][k] == r_col[i][k];
    hs_test(same, "the scene's default render.color_* are the renderer's house colours");

    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, 'A');
    p.hook_model = HS_HOOK_RIGID;
    p.mesh_nodes = 300;
    hs_swimmer *s = NULL;
    hs_dynamics *d = NULL;
    hs_error err = {0};
    hs_status st = hs_swimmer_create(&p, &s, &err);
    if (!st) st = hs_dynamics_create_pose_only(s, &d, &err);
    uint8_t *img[2] = {NULL, NULL};
    for (int with = 0; with < 2 && !st; with++) {
        const char *png = with ? "test_movie_drops.png" : "test_movie_nodrops.png";
        hs_movie_opts o = {.width = 160, .height = 90, .path = 1, .wall = 1, .axes = with,
                           .drop_every = with ? 0.05 : 0, .still_path = png, .still_time = 0.2};
        hs_movie *m = NULL;
        if ((st = hs_movie_create(&o, d, &m, &err))) break;
        hs_movie_sample smp = {0};
        double t = 0;
        for (int steps = 0; !st; steps++) {
            smp.t = t;
            smp.x[0] = -3 * t;
            smp.x[2] = 1.2 + 2 * t;
            double u[3] = {0, 0, 0.5 * t};
            hs_m3_rotation(smp.Q, u);
            st = hs_movie_feed(m, &smp, &err);
            if (t >= 0.2) break;
            t = fmin(0.2, t + 0.004 + 0.02 * fabs(sin(5.0 * steps)));
        }
        if (with && !st) {
            int n = 0;
            const double *q = hs_movie_drop_points(m, &n);
            double e = 0;
            for (int j = 0; j < n; j++) e = fmax(e, fabs(q[3 * j] + 3 * 0.05 * j) + fabs(q[3 * j + 2] - 1.2 - 0.1 * j));
            hs_test(n == 5 && e < 1e-12, "drop-lines at t = 0, 0.05, ..., 0.2: %d (5), x^B off by %.1e", n, e);
        }
        if (!st) st = hs_movie_close(m, 1, &err);
        else hs_movie_close(m, 0, NULL);
        int w = 0, h = 0, c = 0;
        if (!st) st = hs_png_read(png, &img[with], &w, &h, &c, &err);
    }
    hs_test(st == HS_OK, "stills with and without drop-lines and axes%s%s", st ? ": " : "", st ? err.msg : "");
    if (img[0] && img[1]) {
        int differ = 0;
        for (int i = 0; i < 160 * 90; i++) differ += memcmp(img[0] + 4 * i, img[1] + 4 * i, 3) != 0;
        hs_test(differ > 40, "drop-lines and axes change %d pixels of a 160x90 still", differ);
    }
    free(img[0]);
    free(img[1]);
    hs_dynamics_free(d);
    hs_swimmer_free(s);
}

static int exists(const char *path) { return access(path, F_OK) == 0; }

/* hs_movie_create with o: the status, and the message containing want (NULL: HS_OK). */
static void expect_create(const hs_movie_opts *o, const hs_dynamics *d, const char *want, const char *what)
{
    hs_movie *m = NULL;
    hs_error err = {0};
    hs_status st = hs_movie_create(o, d, &m, &err);
    if (want)
        hs_test(st == HS_EINPUT && !m && strstr(err.msg, want), "%s refused: %s", what, err.msg);
    else
        hs_test(st == HS_OK && m, "%s accepted%s%s", what, st ? ": " : "", st ? err.msg : "");
    hs_movie_close(m, 0, NULL);
}

static void test_bounds(const hs_dynamics *d)
{
    const char *mp4 = "test_movie_bound.mp4";
    remove(mp4);
    hs_movie_opts o = {.width = 16, .height = 16, .time_per_second = 1e-300, .t_end = 0.02, .movie_path = mp4};
    hs_test(hs_movie_frame_total(&o, 0) == LONG_MAX, "6e299 frames counted without overflow: %ld (LONG_MAX)",
            hs_movie_frame_total(&o, 0));
    expect_create(&o, d, "a movie has at most 1000000 frames", "time_per_second 1e-300 (6e299 frames)");
    hs_test(!exists(mp4) && !exists("test_movie_bound.mp4.part"), "nothing written for the refused movie");
    o.time_per_second = 5.9e-7; /* 0.02 tau at 30 fps: 1.017e6 frames */
    expect_create(&o, d, "at least 6e-07", "1.017e6 frames");
    o.time_per_second = 6.1e-7; /* 983607 frames */
    expect_create(&o, d, NULL, "983607 frames");
    o.time_per_second = 0.5; /* 1e5 tau: 6e6 frames */
    o.t_end = 1e5;
    expect_create(&o, d, "6e+06 frames", "a run to t = 1e5 at 0.5 tau/s");
    o.t_start = 1e5 - 1; /* its last tau only: 60 frames */
    expect_create(&o, d, NULL, "the last tau of it");
    /* less than one frame interval (1/60 tau): no frame or one, no movie */
    o.t_start = 0.501;
    o.t_end = 0.502;
    expect_create(&o, d, "0.001 tau to show (t = 0.501 to 0.502) is less than one frame interval, 0.01667 tau",
                  "0.001 tau from t = 0.501 (no frame in it)");
    o.t_start = 0;
    o.t_end = 0.01;
    expect_create(&o, d, "less than one frame interval", "0.01 tau from t = 0 (a single frame)");
    o.t_end = 0.5 / 30;
    expect_create(&o, d, NULL, "exactly one frame interval");
    hs_movie_opts q = {.width = 16, .height = 16, .t_end = 0.02, .still_dir = ".", .png_every = 1e-300};
    expect_create(&q, d, "a run writes at most 100000 stills", "png_every 1e-300");
    q.png_every = 0.02 / 99999; /* 100000 stills */
    expect_create(&q, d, NULL, "100000 stills");
    q = (hs_movie_opts){.width = 16, .height = 16, .t_end = 0.02, .wall = 1, .drop_every = 1e-300};
    expect_create(&q, d, "at most 100000 drop-lines", "drop_every 1e-300");
    /* render.flow: the full dynamics is needed, the wall's speed needs the wall */
    q = (hs_movie_opts){.width = 16, .height = 16, .flow = HS_MOVIE_FLOW_PLANE};
    expect_create(&q, d, "no dynamics", "the flow plane without the full dynamics");
    q.flow_dynamics = (hs_dynamics *)(uintptr_t)d; /* not used by create */
    q.flow_resolution = 2;
    expect_create(&q, d, "flow_resolution = 2", "a flow plane of 2 points");
    q.flow_resolution = 0;
    q.flow = HS_MOVIE_FLOW_WALL;
    expect_create(&q, d, "above a wall the wall (2)", "the near-wall speed without the wall");
    q.flow = 3;
    expect_create(&q, d, "flow = 3", "flow = 3");
    remove(mp4);
}

static volatile sig_atomic_t stop_flag;
static void on_alarm(int sig) { stop_flag = sig; }

static double seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* 10^5 frames between two samples; SIGALRM after 0.2 s stops the feed. */
static void test_cancel(const hs_dynamics *d)
{
    hs_movie_opts o = {.width = 16, .height = 16, .fps = 30, .time_per_second = 3e-4, .t_end = 1,
                       .movie_path = "test_movie_cancel.mp4", .cancel = &stop_flag};
    hs_movie *m = NULL;
    hs_error err = {0};
    hs_status st = hs_movie_create(&o, d, &m, &err);
    hs_test(st == HS_OK, "a movie of 10^5 frames%s%s", st ? ": " : "", st ? err.msg : "");
    if (st) return;
    hs_movie_sample a = {0}, b;
    hs_m3_identity(a.Q);
    a.h.m[2] = -1;
    b = a;
    b.t = 1;
    b.x[0] = -1;
    st = hs_movie_feed(m, &a, &err);
    struct sigaction sa = {0}, old;
    sa.sa_handler = on_alarm;
    sigaction(SIGALRM, &sa, &old);
    struct itimerval it = {.it_value = {0, 200000}};
    stop_flag = 0;
    setitimer(ITIMER_REAL, &it, NULL);
    double t0 = seconds();
    if (!st) st = hs_movie_feed(m, &b, &err);
    double el = seconds() - t0;
    sigaction(SIGALRM, &old, NULL);
    long f1 = hs_movie_frames(m);
    hs_test(st == HS_OK && hs_movie_cancelled(m) && f1 > 1 && f1 < 100000 && el < 2,
            "a signal stopped the feed after %.2f s, %ld of 100000 frames, HS_OK, cancelled", el, f1);
    /* going on: the sample was not taken; a nearer one gets the frames up to it, once */
    stop_flag = 0;
    b.t = 1e-5 * (f1 + 20); /* 20 frames on (the interval: 1e-5 tau) */
    if (!st) st = hs_movie_feed(m, &b, &err);
    hs_test(st == HS_OK && !hs_movie_cancelled(m) && hs_movie_frames(m) == f1 + 21,
            "fed on: %ld frames (%ld + 21: the frames to t = %g)", hs_movie_frames(m), f1, b.t);
    hs_movie_close(m, 0, NULL);
}

int main(void)
{
    test_interpolation();
    test_frame_total();
    test_feed();
    test_drops_and_style();
    {
        hs_swimmer_params p;
        hs_swimmer_params_preset(&p, 'A');
        p.hook_model = HS_HOOK_RIGID;
        p.mesh_nodes = 300;
        hs_swimmer *s = NULL;
        hs_dynamics *d = NULL;
        hs_error err = {0};
        hs_status st = hs_swimmer_create(&p, &s, &err);
        if (!st) st = hs_dynamics_create_pose_only(s, &d, &err);
        hs_test(st == HS_OK, "swimmer for the bounds%s%s", st ? ": " : "", st ? err.msg : "");
        if (!st) {
            test_bounds(d);
            test_cancel(d);
        }
        hs_dynamics_free(d);
        hs_swimmer_free(s);
    }
    return hs_test_summary();
}

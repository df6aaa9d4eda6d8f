/* The movie module: interpolation between solver steps (the orientation turns about one
 * axis at a constant rate and stays a rotation; the rest is linear), the frame count of
 * a movie fed at uneven steps, and a movie closed early that keeps the frames so far. */
#include "hookswim/movie.h"
#include "hookswim/vec3.h"
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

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

int main(void)
{
    test_interpolation();
    test_frame_total();
    test_feed();
    return hs_test_summary();
}

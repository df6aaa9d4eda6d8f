/* bench_render - frames per second of render + MP4 at 1280x720 (4x MSAA, libx264
 * veryfast CRF 23) end to end, with the time split between geometry, drawing, resolve,
 * readback, colour conversion and encoding; the process CPU time per frame (all threads:
 * what two cores have to share); and PNG writes.
 * Usage: bench_render [frames] [width height] [gl]
 * Environment: BENCH_SAMPLES=1: no MSAA; BENCH_INSET=0: without the close-up of the
 * junction; BENCH_NOWALL=1, BENCH_NOPATH=1: without the wall, the path; BENCH_PNG=0: no
 * PNG timings; BENCH_SERIAL=1: conversion and encoding on the drawing thread, one frame
 * after the other (as before the encoder got its own thread); BENCH_CULL=0: no back-face
 * culling; BENCH_PRESET=ultrafast...: the libx264 preset (default veryfast); BENCH_THREADS=N:
 * encoder threads (default libavcodec's choice); BENCH_SIDES=N: facets round the tubes
 * (default 16); BENCH_SAVE=DIR: frames 1, 11, 21, ... as DIR/frame_NNN.png (to compare the
 * pictures of two builds with `hookswim imgdiff`; their writing is not timed).  The last line, "bench_render:", holds the figures for
 * tests/bench/render_compare.sh. */
#include "hookswim/png.h"
#include "hookswim/render.h"
#include "hookswim/video.h"
#include "../render_scene.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int env_int(const char *name, int dflt)
{
    const char *s = getenv(name);
    return s && *s ? atoi(s) : dflt;
}

int main(int argc, char **argv)
{
    int n = argc > 1 ? atoi(argv[1]) : 90;
    int w = argc > 3 ? atoi(argv[2]) : 1280, h = argc > 3 ? atoi(argv[3]) : 720;
    hs_error err = {0};
    hs_render_opts o = hs_render_opts_default(w, h);
    o.samples = env_int("BENCH_SAMPLES", o.samples);
    o.inset = env_int("BENCH_INSET", o.inset); /* 0: without the close-up */
#ifdef HS_RENDER_HAS_CULL
    o.no_cull = !env_int("BENCH_CULL", 1);
#endif
    o.tube_sides = env_int("BENCH_SIDES", o.tube_sides);
    if (argc > 4 && hs_gl_backend_parse(argv[4], &o.gl, &err)) return 2;
    static test_scene s;
    hs_render *r = NULL;
    hs_video *v = NULL;
    uint8_t *px = malloc((size_t)4 * w * h);
    int rc = 1, serial = 1;
    double t0 = now();
    if (hs_render_create(&o, &r, &err)) goto fail;
    double t1 = now();
    hs_video_opts vo = {.width = w, .height = h, .fps = 30, .preset = getenv("BENCH_PRESET"),
                        .threads = env_int("BENCH_THREADS", 0)};
#ifdef HS_VIDEO_HAS_ASYNC
    vo.async = !env_int("BENCH_SERIAL", 0);
    serial = !vo.async;
#endif
    if (hs_video_open("bench_render.mp4", &vo, &v, &err)) goto fail;
    hs_render_times sum = {0};
    double tdraw = 0, tfirst = 0, tloop0 = now(), cpu0 = cpu_now();
    for (int i = 0; i < n; i++) {
        test_scene_make(&s, 1.6 + 0.3 * sin(0.05 * i), 0.01 * i, 0.4 * i); /* a turning flagellum */
        s.frame.time = 0.1 * i;
        if (getenv("BENCH_NOWALL")) s.frame.wall = 0;
        if (getenv("BENCH_NOPATH")) s.frame.n_path = 0;
        double a = now();
        if (hs_render_draw(r, &s.frame, NULL, px, &err)) goto fail;
        double b = now();
        if (i == 0) {
            tfirst = b - a;
            tloop0 = b; /* the first frame compiles shader variants: not counted */
            cpu0 = cpu_now();
        } else {
            tdraw += b - a;
            hs_render_times t = hs_render_last_times(r);
            sum.geometry += t.geometry, sum.draw += t.draw, sum.resolve += t.resolve, sum.readback += t.readback;
        }
        const char *save = getenv("BENCH_SAVE");
        if (save && i % 10 == 1) {
            char path[1024];
            snprintf(path, sizeof path, "%s/frame_%03d.png", save, i);
            double c = now();
            if (hs_png_write(path, px, w, h, 4, 0, 1, &err)) goto fail;
            tloop0 += now() - c; /* not counted */
        }
        if (hs_video_push(v, px, 0, &err)) goto fail;
    }
    double conv, enc;
    hs_video_times(v, &conv, &enc); /* (with its own thread: once it has caught up) */
    if (hs_video_close(v, &err)) {
        v = NULL;
        goto fail;
    }
    v = NULL;
    double tloop = now() - tloop0, tcpu = cpu_now() - cpu0; /* the encoder flushed: all frames done */
    double tp[3] = {0};
    const int levels[3] = {1, 6, 9};
    for (int k = 0; k < 3 && env_int("BENCH_PNG", 1); k++) {
        double a = now();
        for (int i = 0; i < 5; i++)
            if (hs_png_write("bench_render.png", px, w, h, 4, 0, levels[k], &err)) goto fail;
        tp[k] = (now() - a) / 5;
    }
    int m = n - 1;
    printf("%dx%d, %dx MSAA, %s (%s), %d frames, %s\n", w, h, o.samples,
           hs_gl_backend_name(hs_gl_context_backend(hs_render_context(r))),
           hs_gl_context_renderer(hs_render_context(r)), n,
           serial ? "serial loop" : "encoder on its own thread");
    printf("create %.0f ms, first frame %.0f ms\n", 1e3 * (t1 - t0), 1e3 * tfirst);
    printf("per frame (ms): render %.1f = geometry %.1f + draw %.1f + resolve %.1f + readback %.1f;"
           " RGBA->yuv420p %.1f; encode %.1f\n", 1e3 * tdraw / m, 1e3 * sum.geometry / m,
           1e3 * sum.draw / m, 1e3 * sum.resolve / m, 1e3 * sum.readback / m, 1e3 * conv / n, 1e3 * enc / n);
    printf("CPU time, all threads: %.1f ms a frame\n", 1e3 * tcpu / m);
    printf("end to end (render + encode): %.1f fps\n", m / tloop);
    if (env_int("BENCH_PNG", 1))
        printf("PNG write: level 1 %.1f ms, level 6 %.1f ms, level 9 %.1f ms\n", 1e3 * tp[0], 1e3 * tp[1],
               1e3 * tp[2]);
    printf("bench_render: fps %.2f render %.2f geometry %.2f draw %.2f resolve %.2f readback %.2f convert %.2f "
           "encode %.2f cpu %.2f\n", m / tloop, 1e3 * tdraw / m, 1e3 * sum.geometry / m, 1e3 * sum.draw / m,
           1e3 * sum.resolve / m, 1e3 * sum.readback / m, 1e3 * conv / n, 1e3 * enc / n, 1e3 * tcpu / m);
    rc = 0;
fail:
    if (rc) fprintf(stderr, "bench_render: %s\n", err.msg);
    hs_video_close(v, NULL);
    hs_render_free(r);
    free(px);
    remove("bench_render.png");
    return rc;
}

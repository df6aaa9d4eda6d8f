/* bench_render - frames per second of render + MP4 at 1280x720 (4x MSAA, libx264
 * veryfast CRF 23), a plain serial loop, with the time split between geometry, drawing,
 * resolve, readback, colour conversion and encoding; and PNG writes.
 * Usage: bench_render [frames] [width height] [gl]   (BENCH_SAMPLES=1: no MSAA;
 * BENCH_INSET=0: without the close-up of the junction) */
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

int main(int argc, char **argv)
{
    int n = argc > 1 ? atoi(argv[1]) : 90;
    int w = argc > 3 ? atoi(argv[2]) : 1280, h = argc > 3 ? atoi(argv[3]) : 720;
    hs_error err = {0};
    hs_render_opts o = hs_render_opts_default(w, h);
    if (getenv("BENCH_SAMPLES")) o.samples = atoi(getenv("BENCH_SAMPLES"));
    if (getenv("BENCH_INSET")) o.inset = atoi(getenv("BENCH_INSET")); /* 0: without the close-up */
    if (argc > 4 && hs_gl_backend_parse(argv[4], &o.gl, &err)) return 2;
    static test_scene s;
    hs_render *r = NULL;
    hs_video *v = NULL;
    uint8_t *px = malloc((size_t)4 * w * h);
    int rc = 1;
    double t0 = now();
    if (hs_render_create(&o, &r, &err)) goto fail;
    double t1 = now();
    hs_video_opts vo = {.width = w, .height = h, .fps = 30};
    if (hs_video_open("bench_render.mp4", &vo, &v, &err)) goto fail;
    hs_render_times sum = {0};
    double tdraw = 0, tfirst = 0, tloop0 = now();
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
        } else {
            tdraw += b - a;
            hs_render_times t = hs_render_last_times(r);
            sum.geometry += t.geometry, sum.draw += t.draw, sum.resolve += t.resolve, sum.readback += t.readback;
        }
        if (hs_video_push(v, px, 0, &err)) goto fail;
    }
    double tloop = now() - tloop0;
    double conv, enc;
    hs_video_times(v, &conv, &enc);
    if (hs_video_close(v, &err)) {
        v = NULL;
        goto fail;
    }
    v = NULL;
    double tp[3] = {0};
    const int levels[3] = {1, 6, 9};
    for (int k = 0; k < 3; k++) {
        double a = now();
        for (int i = 0; i < 5; i++)
            if (hs_png_write("bench_render.png", px, w, h, 4, 0, levels[k], &err)) goto fail;
        tp[k] = (now() - a) / 5;
    }
    int m = n - 1;
    printf("%dx%d, 4x MSAA, %s (%s), %d frames\n", w, h,
           hs_gl_backend_name(hs_gl_context_backend(hs_render_context(r))),
           hs_gl_context_renderer(hs_render_context(r)), n);
    printf("create %.0f ms, first frame %.0f ms\n", 1e3 * (t1 - t0), 1e3 * tfirst);
    printf("per frame (ms): render %.1f = geometry %.1f + draw %.1f + resolve %.1f + readback %.1f;"
           " RGBA->yuv420p %.1f; encode %.1f\n", 1e3 * tdraw / m, 1e3 * sum.geometry / m,
           1e3 * sum.draw / m, 1e3 * sum.resolve / m, 1e3 * sum.readback / m, 1e3 * conv / n, 1e3 * enc / n);
    printf("end to end (serial loop, render + encode): %.1f fps\n", m / tloop);
    printf("PNG write: level 1 %.1f ms, level 6 %.1f ms, level 9 %.1f ms\n", 1e3 * tp[0], 1e3 * tp[1], 1e3 * tp[2]);
    rc = 0;
fail:
    if (rc) fprintf(stderr, "bench_render: %s\n", err.msg);
    hs_video_close(v, NULL);
    hs_render_free(r);
    free(px);
    remove("bench_render.png");
    return rc;
}

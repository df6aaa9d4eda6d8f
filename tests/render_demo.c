/* render_demo - writes a PNG still of the default (shape A, rigid-hook) swimmer near
 * the wall.  Usage: render_demo [out.png] [width height] [gl: auto|osmesa|egl]
 * [camera: follow|top|orbit] [elevation in degrees]
 * The swimmer's centre is h = 1.6 abar above the wall, its axis parallel to it. */
#include "hookswim/png.h"
#include "hookswim/render.h"
#include "render_scene.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv)
{
    const char *out = argc > 1 ? argv[1] : "still.png";
    int w = argc > 3 ? atoi(argv[2]) : 1280, h = argc > 3 ? atoi(argv[3]) : 720;
    hs_error err = {0};
    hs_render_opts o = hs_render_opts_default(w, h);
    if (argc > 4 && hs_gl_backend_parse(argv[4], &o.gl, &err)) {
        fprintf(stderr, "render_demo: %s\n", err.msg);
        return 2;
    }
    if (argc > 5) o.camera.mode = !strcmp(argv[5], "top") ? HS_CAMERA_TOP
                                  : !strcmp(argv[5], "orbit") ? HS_CAMERA_ORBIT : HS_CAMERA_FOLLOW;
    if (argc > 6) o.camera.elevation = atof(argv[6]);
    static test_scene s;
    test_scene_make(&s, 1.6, 0.0, 0.0);
    /* a still of a configuration, not of a run: no path, no time, no psi */
    if (!getenv("DEMO_PATH")) s.frame.n_path = s.frame.n_drops = 0; /* DEMO_PATH=1: a made-up path */
    s.frame.time = NAN;
    s.frame.psi = NAN;
    hs_render *r = NULL;
    uint8_t *px = malloc((size_t)4 * w * h);
    int rc = 1;
    if (!px) goto end;
    if (hs_render_create(&o, &r, &err) || hs_render_draw(r, &s.frame, NULL, px, &err) ||
        hs_png_write(out, px, w, h, 4, 0, 6, &err)) {
        fprintf(stderr, "render_demo: %s\n", err.msg);
        goto end;
    }
    printf("%s: %dx%d, %s (%s)\n", out, w, h, hs_gl_backend_name(hs_gl_context_backend(hs_render_context(r))),
           hs_gl_context_renderer(hs_render_context(r)));
    rc = 0;
end:
    hs_render_free(r);
    free(px);
    return rc;
}

/* The renderer: every GL back end built in renders a 320x180 frame of the rigid-hook
 * swimmer above the wall with floating-point traps enabled (llvmpipe would otherwise
 * die of SIGFPE) and the image is not blank: body colour at the projected body centre,
 * flagellum pixels along it, wall and shadow present; OSMesa and EGL give identical
 * pixels on llvmpipe; a broken shader gives a clear error, not a crash. */
#define _GNU_SOURCE /* feenableexcept */
#include "hookswim/png.h"
#include "hookswim/render.h"
#include "render_scene.h"
#include "test_util.h"

#include <fenv.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

enum { W = 320, H = 180 };

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int is_body(const uint8_t *p) { return p[0] > 150 && p[0] > p[1] + 40 && p[1] > p[2] + 20; }
static int is_flag(const uint8_t *p) { return p[2] > p[0] + 50 && p[2] > p[1] + 15; }

/* Renders the scene with back end b into px; returns 0 if the back end is unavailable. */
static int render_with(hs_gl_backend b, const test_scene *s, uint8_t *px, int *is_llvmpipe)
{
    hs_render_opts o = hs_render_opts_default(W, H);
    o.gl = b;
    hs_render *r = NULL;
    hs_error err = {0};
    double t0 = now();
    hs_status st = hs_render_create(&o, &r, &err);
    if (st) {
        printf("info: back end %s: %s\n", hs_gl_backend_name(b), err.msg);
        hs_test(hs_gl_backend_built(b) == 0 || st == HS_EFAIL, "%s unavailable with a message",
                hs_gl_backend_name(b));
        return 0;
    }
    const hs_gl_context *c = hs_render_context(r);
    double t1 = now();
    st = hs_render_draw(r, &s->frame, NULL, px, &err);
    double t2 = now();
    hs_test(st == HS_OK, "%s draws%s%s", hs_gl_backend_name(b), st ? ": " : "", st ? err.msg : "");
    for (int i = 0; i < 3 && st == HS_OK; i++) st = hs_render_draw(r, &s->frame, NULL, px, &err);
    double t3 = now();
    printf("info: %s: %s, %s; create %.0f ms, first frame %.1f ms, next %.1f ms/frame (%dx%d, 4x MSAA)\n",
           hs_gl_backend_name(b), hs_gl_context_renderer(c), hs_gl_context_version(c), 1e3 * (t1 - t0),
           1e3 * (t2 - t1), 1e3 * (t3 - t2) / 3, W, H);
    *is_llvmpipe = strstr(hs_gl_context_renderer(c), "llvmpipe") != NULL;

    /* pixel statistics */
    double bc[2], fc[2], flag_mid[3];
    hs_render_project(r, &s->frame, NULL, s->frame.body_centre, bc);
    const uint8_t *centre = px + 4 * ((int)bc[1] * W + (int)bc[0]);
    hs_test(is_body(centre), "%s: body colour (%d,%d,%d) at the projected body centre (%.0f, %.0f)",
            hs_gl_backend_name(b), centre[0], centre[1], centre[2], bc[0], bc[1]);
    int nflag = 0, nbody = 0, ndark = 0;
    for (int i = 0; i < W * H; i++) {
        nflag += is_flag(px + 4 * i);
        nbody += is_body(px + 4 * i);
        ndark += px[4 * i] < 140 && px[4 * i + 1] < 140 && px[4 * i + 2] < 150 && !is_flag(px + 4 * i);
    }
    hs_test(nflag > 150, "%s: %d flagellum pixels", hs_gl_backend_name(b), nflag);
    hs_test(nbody > 300, "%s: %d body pixels", hs_gl_backend_name(b), nbody);
    hs_test(ndark > 200, "%s: %d shadow/grid pixels", hs_gl_backend_name(b), ndark);
    /* the flagellum is where its centreline projects: look near the middle point */
    for (int k = 0; k < 3; k++) flag_mid[k] = s->frame.flag[3 * (SCENE_FLAG_POINTS / 2) + k];
    hs_render_project(r, &s->frame, NULL, flag_mid, fc);
    int near = 0;
    for (int dy = -3; dy <= 3; dy++)
        for (int dx = -3; dx <= 3; dx++) {
            int x = (int)fc[0] + dx, y = (int)fc[1] + dy;
            if (x >= 0 && x < W && y >= 0 && y < H) near += is_flag(px + 4 * (y * W + x));
        }
    hs_test(near > 0, "%s: %d flagellum pixels within 3 px of its projected midpoint", hs_gl_backend_name(b), near);
    hs_render_free(r);
    return 1;
}

static void copy_file(const char *from, const char *to, const char *replace_with)
{
    FILE *o = fopen(to, "wb");
    if (replace_with) {
        fputs(replace_with, o);
    } else {
        FILE *i = fopen(from, "rb");
        int ch;
        while (i && (ch = fgetc(i)) != EOF) fputc(ch, o);
        if (i) fclose(i);
    }
    fclose(o);
}

static void broken_shader(void)
{
    const char *names[6] = {"scene.vert", "scene.frag", "wall.vert", "wall.frag", "flow.vert", "flow.frag"};
    mkdir("broken_shaders", 0777);
    for (int i = 0; i < 6; i++) {
        char from[1024], to[256];
        snprintf(from, sizeof from, "%s/%s", HS_SHADER_SRC_DIR, names[i]);
        snprintf(to, sizeof to, "broken_shaders/%s", names[i]);
        copy_file(from, to, i == 3 ? "#version 330 core\nout vec4 o;\nvoid main() { o = vec4(undeclared, 1.0); }\n"
                                   : NULL);
    }
    hs_render_opts o = hs_render_opts_default(W, H);
    o.shader_dir = "broken_shaders";
    o.font = "";
    hs_render *r = NULL;
    hs_error err = {0};
    hs_status st = hs_render_create(&o, &r, &err);
    printf("info: %s\n", err.msg);
    hs_test(st == HS_EFAIL && r == NULL && strstr(err.msg, "wall.frag") && strstr(err.msg, "compile failed") &&
                strstr(err.msg, "undeclared"),
            "a broken shader is a clear error naming the file and the compiler's complaint");
    /* the good copies from disk work (the edit-without-rebuilding path) */
    copy_file(NULL, "broken_shaders/wall.frag", NULL);
    char from[1024];
    snprintf(from, sizeof from, "%s/wall.frag", HS_SHADER_SRC_DIR);
    copy_file(from, "broken_shaders/wall.frag", NULL);
    st = hs_render_create(&o, &r, &err);
    hs_test(st == HS_OK, "shaders loaded from a directory%s%s", st ? ": " : "", st ? err.msg : "");
    hs_render_free(r);
    o.shader_dir = "no_such_dir";
    st = hs_render_create(&o, &r, &err);
    hs_test(st == HS_EIO && strstr(err.msg, "no_such_dir/scene.vert"), "a missing shader file: %s", err.msg);
    o = hs_render_opts_default(W, H);
    o.font = "no_such_font.ttf";
    st = hs_render_create(&o, &r, &err);
    hs_test(st == HS_EIO && strstr(err.msg, "no_such_font.ttf"), "a missing font: %s", err.msg);
    hs_render_free(NULL);
}

/* The camera modes: the eye where each one puts it. */
static void cameras(const test_scene *s)
{
    const hs_render_frame *f = &s->frame;
    hs_camera c = hs_render_opts_default(W, H).camera;
    double eye[3], tgt[3], up[3], eye2[3];
    hs_render_camera_resolve(&c, f, eye, tgt, up);
    double d[3];
    hs_v3_sub(d, eye, tgt);
    double el = asin(d[2] / hs_v3_norm(d)) * 180 / M_PI, az = atan2(d[1], d[0]) * 180 / M_PI;
    hs_test(fabs(el - c.elevation) < 1e-9 && fabs(az - c.azimuth) < 1e-9 && up[2] == 1,
            "follow: eye at azimuth %.3f, elevation %.3f degrees", az, el);
    hs_test(tgt[0] < f->body_centre[0] + 8 && tgt[0] > f->body_centre[0], "follow: target %.2f between the body "
            "and the flagellum's end", tgt[0]);
    c.mode = HS_CAMERA_TOP;
    hs_render_camera_resolve(&c, f, eye, tgt, up);
    hs_test(eye[0] == tgt[0] && eye[1] == tgt[1] && eye[2] > tgt[2] && up[1] == 1, "top: eye straight above");
    c.mode = HS_CAMERA_ORBIT;
    c.orbit_rate = 10;
    hs_render_frame g = *f;
    g.time = 0;
    hs_render_camera_resolve(&c, &g, eye, tgt, up);
    g.time = 9;
    hs_render_camera_resolve(&c, &g, eye2, tgt, up);
    double a0 = atan2(eye[1] - tgt[1], eye[0] - tgt[0]), a1 = atan2(eye2[1] - tgt[1], eye2[0] - tgt[0]);
    hs_test(fabs((a1 - a0) * 180 / M_PI - 90) < 1e-9, "orbit: 10 degrees per tau-bar, 9 tau-bar: %.3f degrees",
            (a1 - a0) * 180 / M_PI);
    c = (hs_camera){.mode = HS_CAMERA_FIXED, .eye = {1, 2, 3}, .target = {0, 0, 1}};
    hs_render_camera_resolve(&c, f, eye, tgt, up);
    hs_test(eye[1] == 2 && tgt[2] == 1 && up[2] == 1, "fixed: as given, up defaults to +z");
}

/* Arrows e^B and e^T: with axes on, pixels of their two colours appear near the projected
 * arrow tips; with axes off, none anywhere. */
static int is_axis_b(const uint8_t *p) { return p[0] > p[1] + 40 && p[2] > p[0] + 5; } /* purple */
static int is_axis_t(const uint8_t *p) { return p[1] > p[0] + 70 && abs(p[1] - p[2]) < 20; } /* teal */

static void axes(const test_scene *s)
{
    hs_render_opts o = hs_render_opts_default(W, H);
    o.inset = 0; /* the close-up's hook against the flagellum blends to purple at their edge */
    hs_render *r = NULL;
    hs_error err = {0};
    if (hs_render_create(&o, &r, &err)) {
        hs_test(0, "axes: renderer: %s", err.msg);
        return;
    }
    hs_render_frame f = s->frame;
    const double *xB = s->frame.hook; /* the hook starts at x^B */
    double eb[3] = {s->frame.body_R[0], s->frame.body_R[3], s->frame.body_R[6]}, et[3];
    hs_v3_copy(et, eb);
    et[2] += 0.35; /* e^T tilted up, clear of the flagellum */
    hs_v3_normalize(et);
    uint8_t *px = malloc(4 * W * H);
    int nb0 = 0, nt0 = 0, nb = 0, nt = 0;
    hs_render_draw(r, &f, NULL, px, &err);
    for (int i = 0; i < W * H; i++) nb0 += is_axis_b(px + 4 * i), nt0 += is_axis_t(px + 4 * i);
    hs_v3_copy(f.axes_origin, xB);
    hs_v3_copy(f.axis_body, eb);
    hs_v3_copy(f.axis_tail, et);
    f.axis_length = 4;
    hs_status st = hs_render_draw(r, &f, NULL, px, &err);
    hs_test(st == HS_OK, "axes: draws");
    hs_png_write("render_axes.png", px, W, H, 4, 0, 1, NULL);
    for (int i = 0; i < W * H; i++) nb += is_axis_b(px + 4 * i), nt += is_axis_t(px + 4 * i);
    /* near the tip of e^T (the cone), in the image */
    double tip[3], q[2];
    hs_v3_copy(tip, xB);
    hs_v3_axpy(tip, 3.9, et);
    hs_render_project(r, &f, NULL, tip, q);
    int near = 0;
    for (int dy = -3; dy <= 3; dy++)
        for (int dx = -3; dx <= 3; dx++) {
            int x = (int)q[0] + dx, y = (int)q[1] + dy;
            if (x >= 0 && x < W && y >= 0 && y < H) near += is_axis_t(px + 4 * (y * W + x));
        }
    hs_test(nb0 == 0 && nt0 == 0, "axes off: no arrow colours (%d, %d pixels)", nb0, nt0);
    hs_test(nb > 15 && nt > 15, "axes on: %d e^B and %d e^T pixels", nb, nt);
    hs_test(near > 3, "axes on: %d e^T pixels within 3 px of its projected tip", near);
    free(px);
    hs_render_free(r);
}

/* The close-up, the scale bar and the body's stripes: with the inset on, its frame (the
 * text colour) runs along the top-right box's edges, and the pixels there differ from the
 * frame drawn without it; the scale bar's ink lies in the bottom-left corner; the body
 * shows its stripe colour. */
static int is_ink(const uint8_t *p) { return p[0] < 40 && p[1] < 40 && p[2] < 50; }
/* the stripes' hue (green over red 0.52; the body's 0.62, which its shading keeps) */
static int is_mark(const uint8_t *p) { return p[0] > 60 && p[1] < 0.56 * p[0] && p[1] > 0.45 * p[0] && p[2] < 0.3 * p[0]; }

static void features(const test_scene *s)
{
    uint8_t *on = malloc(4 * W * H), *off = malloc(4 * W * H), *plain = malloc(4 * W * H);
    hs_error err = {0};
    int ok = 1;
    for (int k = 0; k < 3 && ok; k++) { /* k = 2: the stripes in the body's own colour */
        hs_render_opts o = hs_render_opts_default(W, H);
        o.inset = o.scale_bar = k == 0;
        if (k == 2) memcpy(o.style.body_mark, o.style.body, sizeof o.style.body);
        hs_render *r = NULL;
        ok = !hs_render_create(&o, &r, &err) &&
             !hs_render_draw(r, &s->frame, NULL, k == 0 ? on : k == 1 ? off : plain, &err);
        hs_render_free(r);
    }
    hs_test(ok, "features: draws (%s)", ok ? "ok" : err.msg);
    if (ok) {
        /* the inset's box as render.c places it: 0.3 W wide, 0.75 of that high, H/40 + 2 from the
         * top-right corner, framed by 2 px */
        const int w = (int)lround(0.3 * W), h = (int)lround(0.75 * w), m = H / 40 + 2, x0 = W - w - m, y0 = m;
        int edge = 0, edge_off = 0, n = 0;
        for (int x = x0; x < x0 + w; x++, n++) {
            edge += is_ink(on + 4 * ((y0 - 1) * W + x));
            edge_off += is_ink(off + 4 * ((y0 - 1) * W + x));
        }
        hs_test(edge > 0.95 * n && edge_off < 0.05 * n, "the close-up's frame: %d of %d pixels on its top edge with "
                "the inset, %d without", edge, n, edge_off);
        long diff = 0;
        for (int y = y0; y < y0 + h; y++)
            for (int x = x0; x < x0 + w; x++) diff += memcmp(on + 4 * (y * W + x), off + 4 * (y * W + x), 3) != 0;
        hs_test(diff > 0.5 * w * h, "the close-up shows a scene of its own: %ld of %d pixels differ", diff, w * h);
        int bar = 0, bar_off = 0, mark = 0, mark0 = 0;
        for (int y = H - H / 8; y < H; y++)
            for (int x = 0; x < W / 4; x++) bar += is_ink(on + 4 * (y * W + x)), bar_off += is_ink(off + 4 * (y * W + x));
        hs_test(bar > 30 && bar_off == 0, "the scale bar: %d ink pixels in the bottom-left corner (%d without)", bar,
                bar_off);
        for (int i = 0; i < W * H; i++) mark += is_mark(off + 4 * i), mark0 += is_mark(plain + 4 * i);
        hs_test(mark > 2 * mark0 + 20, "the body's stripes: %d pixels of their colour (%d with stripes of the "
                "body's colour)", mark, mark0);
    }
    free(on);
    free(off);
    free(plain);
}

/* The flow plane (render.flow, issue 20): a vertical plane along the swimmer's axis, its value
 * rising along x from 0.1 to 10 on a log scale, a hole of NAN values in one corner.  Drawn, it
 * changes the pixels where it projects and (beyond its edges' 2 px) nowhere else but the
 * colour bar's corner; a faster point is brighter (viridis' yellow end) than a slower one; the
 * hole shows what lies behind the plane; a bad plane is refused. */
static double luma(const uint8_t *p) { return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]; }

static void flow_plane(const test_scene *s)
{
    enum { NX = 48, NY = 16 };
    static double pts[3 * NX * NY], val[NX * NY];
    const double x0 = -7, x1 = 5, z0 = 0.2, z1 = 3.2; /* the swimmer: x^B at the origin, 1.6 up, along -x */
    for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) {
            double *p = pts + 3 * (j * NX + i);
            p[0] = x0 + (x1 - x0) * i / (NX - 1), p[1] = 0, p[2] = z0 + (z1 - z0) * j / (NY - 1);
            val[j * NX + i] = pow(10, -1 + 2.0 * i / (NX - 1));
            if (i >= 2 && i < 8 && j >= NY - 7 && j < NY - 1) val[j * NX + i] = NAN; /* the hole, top left */
        }
    hs_render_opts o = hs_render_opts_default(W, H);
    o.inset = 0;
    hs_render *r = NULL;
    hs_error err = {0};
    uint8_t *off = malloc(4 * W * H), *on = malloc(4 * W * H);
    hs_render_frame f = s->frame;
    int ok = !hs_render_create(&o, &r, &err) && !hs_render_draw(r, &f, NULL, off, &err);
    f.flow_pts = pts, f.flow_value = val, f.flow_nx = NX, f.flow_ny = NY;
    f.flow_lo = 0.01, f.flow_hi = 10, f.flow_log = 1, f.flow_label = "|u| (a/t)";
    ok = ok && !hs_render_draw(r, &f, NULL, on, &err);
    hs_test(ok, "flow plane: draws%s%s", ok ? "" : ": ", ok ? "" : err.msg);
    if (!ok) goto end;
    hs_png_write("render_flow.png", on, W, H, 4, 0, 1, NULL);
    /* the plane's outline in the image (a convex quadrilateral: its corners projected) */
    double c[4][2], q[3];
    const int corner[4] = {0, NX - 1, NX * NY - 1, NX * (NY - 1)};
    for (int k = 0; k < 4; k++) hs_render_project(r, &f, NULL, pts + 3 * corner[k], c[k]);
    long inside = 0, inside_diff = 0, outside_diff = 0, bar_diff = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            double cx = 0, cy = 0;
            for (int k = 0; k < 4; k++) cx += c[k][0] / 4, cy += c[k][1] / 4;
            double din = INFINITY; /* the distance to the outline, positive inside */
            for (int k = 0; k < 4; k++) {
                const double *a = c[k], *b = c[(k + 1) % 4];
                double ex = b[0] - a[0], ey = b[1] - a[1], L = hypot(ex, ey);
                double side = (ex * (cy - a[1]) - ey * (cx - a[0])) > 0 ? 1 : -1;
                din = fmin(din, side * (ex * (y + 0.5 - a[1]) - ey * (x + 0.5 - a[0])) / L);
            }
            const int differ = memcmp(on + 4 * (y * W + x), off + 4 * (y * W + x), 3) != 0;
            const int in_bar = x >= W - W / 4 - 40 && y >= H - 3 * H / 20 - 10;
            if (in_bar) bar_diff += differ;
            else if (din > 2) inside++, inside_diff += differ;
            else if (din < -2) outside_diff += differ;
        }
    hs_test(inside > 2000 && inside_diff > 0.75 * inside, "flow plane: %ld of the %ld pixels inside its outline change "
            "(the swimmer in front of it and the hole apart)",
            inside_diff, inside);
    hs_test(outside_diff == 0, "flow plane: %ld pixels change beyond 2 px of its outline (the colour bar's corner "
            "apart)", outside_diff);
    hs_test(bar_diff > 100, "flow plane: its colour bar: %ld pixels of the bottom-right corner change", bar_diff);
    /* slow (0.4) and fast (5) points near the top, clear of the swimmer and the hole */
    double ps[2], pf[2];
    const double slow[3] = {x0 + (x1 - x0) * 0.3, 0, 3.0}, fast[3] = {x0 + (x1 - x0) * 0.85, 0, 3.0};
    hs_render_project(r, &f, NULL, slow, ps);
    hs_render_project(r, &f, NULL, fast, pf);
    const uint8_t *as = on + 4 * ((int)ps[1] * W + (int)ps[0]), *af = on + 4 * ((int)pf[1] * W + (int)pf[0]);
    hs_test(luma(af) > luma(as) + 30 && af[0] > af[2] && as[2] > as[0],
            "flow plane: the faster point is the brighter, yellow end (%d,%d,%d) of viridis, the slower the darker, "
            "blue (%d,%d,%d)", af[0], af[1], af[2], as[0], as[1], as[2]);
    /* the hole: its middle as without the plane */
    hs_v3_copy(q, pts + 3 * ((NY - 4) * NX + 5));
    hs_render_project(r, &f, NULL, q, ps);
    const int hi = 4 * ((int)ps[1] * W + (int)ps[0]);
    hs_test(!memcmp(on + hi, off + hi, 3), "flow plane: a masked (NAN) point is transparent (%d,%d,%d as without "
            "the plane: %d,%d,%d)", on[hi], on[hi + 1], on[hi + 2], off[hi], off[hi + 1], off[hi + 2]);
    f.flow_lo = 0; /* a log scale needs lo > 0 */
    hs_status st = hs_render_draw(r, &f, NULL, on, &err);
    hs_test(st == HS_EINPUT && strstr(err.msg, "bad flow plane"), "flow plane: a log range from 0 is refused (%s)",
            err.msg);
end:
    hs_render_free(r);
    free(off);
    free(on);
}

/* The faces left out (behind their own silhouettes, and the shadow's as the light sees
 * it) change no pixel: each view drawn with and without them, at two sizes, from several
 * cameras (one close to the body, one from below the body's height, one inside the body,
 * where nothing is left out), with the arrows. */
static void hidden_faces(void)
{
    static test_scene sc;
    const struct {
        int w, h;
        double h0, heading, phase;
        hs_camera_mode mode;
        double az, el, dist;
    } cases[] = {{W, H, 1.6, 0.0, 0.0, HS_CAMERA_FOLLOW, -65, 22, 0},  {W, H, 1.2, 0.7, 1.3, HS_CAMERA_TOP, 0, 0, 0},
                 {640, 360, 2.0, -0.4, 2.1, HS_CAMERA_FOLLOW, 30, 60, 0}, {640, 360, 1.6, 0.2, 0.5, HS_CAMERA_FOLLOW, 120, 3, 0},
                 {W, H, 1.6, 0.0, 0.9, HS_CAMERA_FOLLOW, -20, 15, 3.5},
                 {W, H, 1.6, 0.0, 0.0, HS_CAMERA_FIXED, 0, 0, 0}}; /* the eye inside the body */
    for (int c = 0; c < (int)(sizeof cases / sizeof cases[0]); c++) {
        test_scene_make(&sc, cases[c].h0, cases[c].heading, cases[c].phase);
        hs_render_frame *f = &sc.frame;
        hs_v3_copy(f->axes_origin, sc.hook);
        const double eb[3] = {f->body_R[0], f->body_R[3], f->body_R[6]};
        hs_v3_copy(f->axis_body, eb);
        hs_v3_set(f->axis_tail, eb[0], eb[1] + 0.2, eb[2]);
        hs_v3_normalize(f->axis_tail);
        f->axis_length = 4;
        const int w = cases[c].w, h = cases[c].h;
        uint8_t *px[2] = {malloc((size_t)4 * w * h), malloc((size_t)4 * w * h)};
        hs_error err = {0};
        int ok = 1;
        for (int k = 0; k < 2 && ok; k++) {
            hs_render_opts o = hs_render_opts_default(w, h);
            o.no_cull = k;
            o.camera.mode = cases[c].mode;
            o.camera.azimuth = cases[c].az;
            o.camera.elevation = cases[c].el;
            o.camera.distance = cases[c].dist;
            if (cases[c].mode == HS_CAMERA_FIXED) { /* from the body's centre along its axis */
                hs_v3_copy(o.camera.eye, f->body_centre);
                for (int j = 0; j < 3; j++) o.camera.target[j] = f->body_centre[j] + f->body_R[3 * j];
            }
            hs_render *r = NULL;
            ok = !hs_render_create(&o, &r, &err) && !hs_render_draw(r, f, NULL, px[k], &err);
            hs_render_free(r);
        }
        long differ = 0;
        for (size_t i = 0; ok && i < (size_t)4 * w * h; i++) differ += px[0][i] != px[1][i];
        hs_test(ok && differ == 0, "hidden faces left out, case %d (%dx%d): %ld bytes differ from all faces drawn%s%s", c,
                w, h, differ, ok ? "" : ": ", ok ? "" : err.msg);
        free(px[0]);
        free(px[1]);
    }
}

int main(void)
{
    /* llvmpipe raises FP exceptions internally: the renderer must mask them */
    feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
    static test_scene s;
    test_scene_make(&s, 1.6, 0.0, 0.0);
    feclearexcept(FE_ALL_EXCEPT); /* the helix envelope exp(-kE^2 z^2) underflows, legitimately */
    uint8_t *a = malloc(4 * W * H), *b = malloc(4 * W * H);
    int la = 0, lb = 0;
    int have_osmesa = render_with(HS_GL_OSMESA, &s, a, &la);
    if (have_osmesa) hs_png_write("render_osmesa.png", a, W, H, 4, 0, 1, NULL);
    int have_egl = render_with(HS_GL_EGL, &s, b, &lb);
    if (have_egl) hs_png_write("render_egl.png", b, W, H, 4, 0, 1, NULL);
    hs_test(have_osmesa || have_egl, "at least one back end renders (osmesa %d, egl %d)", have_osmesa, have_egl);
    if (have_osmesa && have_egl && la && lb) {
        int differ = 0;
        for (int i = 0; i < 4 * W * H; i++) differ += a[i] != b[i];
        hs_test(differ == 0, "OSMesa and EGL give identical pixels on llvmpipe (%d bytes differ)", differ);
    } else {
        printf("SKIP: OSMesa vs EGL comparison (needs both, on llvmpipe)\n");
    }
    int fl = fetestexcept(FE_ALL_EXCEPT & ~FE_INEXACT);
    hs_test(fl == 0, "no FP exception flags left by GL (invalid %d, div-by-zero %d, overflow %d, underflow %d)",
            !!(fl & FE_INVALID), !!(fl & FE_DIVBYZERO), !!(fl & FE_OVERFLOW), !!(fl & FE_UNDERFLOW));
    broken_shader();
    cameras(&s);
    axes(&s);
    features(&s);
    flow_plane(&s);
    hidden_faces();
    free(a);
    free(b);
    return hs_test_summary();
}

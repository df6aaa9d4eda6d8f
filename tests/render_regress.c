/* render_regress.c - the image-diff regression suite of the renderer.
 *
 * Canonical 320x180 frames of fixed swimmer states, drawn through the movie module as a
 * run's stills are (the hook's pose from its state, the path, drop-lines, cameras,
 * overlay text), compared with the reference PNGs kept in tests/regress/.
 *
 *   render_regress check  REFDIR OUTDIR   render into OUTDIR and compare with REFDIR:
 *                                          identical pixels required when the renderer's
 *                                          identity (REFDIR/identity.txt) is this one's,
 *                                          the tolerant comparison (imgdiff.h) otherwise;
 *                                          OUTDIR/NAME.diff.png for each mismatch
 *   render_regress update REFDIR OUTDIR   render, show each change against the old
 *                                          reference (OUTDIR/NAME.diff.png), then make the
 *                                          new images and identity the references
 *   render_regress render OUTDIR [--samples 1]   only render (OUTDIR/NAME.png, identity.txt)
 *
 * Exit status: 0 all match (or rendered / updated), 1 a mismatch, 2 bad use or a failure
 * to render; a missing reference is a mismatch. */
#include "hookswim/dynamics.h"
#include "hookswim/imgdiff.h"
#include "hookswim/movie.h"
#include "hookswim/png.h"
#include "hookswim/swimmer.h"
#include "hookswim/vec3.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

enum { W = 320, H = 180 };
#define T_STILL 0.3 /* tau-bar: each case is the still at this time */

typedef struct regress_case {
    const char *name;
    hs_hook_model model;
    double m1, m2;        /* hook moment components m_1^B, m_2^B (tau^M); 0, 0: straight */
    int wall;             /* above the wall at height 1.1, else free space */
    hs_camera_mode camera;
    int overlay, axes, drops, colours;
} regress_case;

static const regress_case cases[] = {
    {"free_follow_bent", HS_HOOK_KIRCHHOFF, 0.35, 0.15, 0, HS_CAMERA_FOLLOW, 1, 0, 0, 0},
    {"free_follow_straight", HS_HOOK_KIRCHHOFF, 0, 0, 0, HS_CAMERA_FOLLOW, 1, 0, 0, 0},
    {"wall_follow_rigid", HS_HOOK_RIGID, 0, 0, 1, HS_CAMERA_FOLLOW, 1, 0, 1, 0},
    {"wall_top_bent", HS_HOOK_KIRCHHOFF, 0.35, 0.15, 1, HS_CAMERA_TOP, 1, 0, 1, 0},
    {"wall_orbit_bent", HS_HOOK_KIRCHHOFF, 0.35, 0.15, 1, HS_CAMERA_ORBIT, 1, 0, 0, 0},
    {"wall_fixed_rigid", HS_HOOK_RIGID, 0, 0, 1, HS_CAMERA_FIXED, 1, 0, 1, 0},
    {"wall_axes_colours", HS_HOOK_KIRCHHOFF, 0.35, 0.15, 1, HS_CAMERA_FOLLOW, 0, 1, 1, 1},
};
enum { N_CASES = (int)(sizeof cases / sizeof cases[0]) };

/* The swimmer moves body first along its curving axis, the motor turning; uneven steps
 * as a solver's are. */
static void state_at(const regress_case *c, double t, hs_movie_sample *s)
{
    memset(s, 0, sizeof *s);
    s->t = t;
    double turn = 1.2 * t, u[3] = {0, 0.08 * sin(9 * t), turn};
    hs_m3_rotation(s->Q, u);
    s->x[0] = -3.0 * sin(turn) / 1.2;
    s->x[1] = 3.0 * (1 - cos(turn)) / 1.2;
    s->x[2] = c->wall ? 1.1 + 0.05 * sin(20 * t) : 0.3 * sin(5 * t);
    s->h.m[0] = c->m1 * (1 + 0.2 * sin(30 * t));
    s->h.m[1] = c->m2;
    s->h.m[2] = -1;
    s->h.phi = 38 * t;
}

static int render_case(const regress_case *c, const char *outdir, int samples, char *err_msg, size_t n)
{
    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, 'A');
    p.hook_model = c->model;
    p.hook_stiffness = 1;
    p.mesh_nodes = 200;
    hs_swimmer *sw = NULL;
    hs_dynamics *d = NULL;
    hs_movie *m = NULL;
    hs_error err = {0};
    char dir[1024], still[1100], out[1100];
    snprintf(dir, sizeof dir, "%s/%s.frames", outdir, c->name);
    if (mkdir(dir, 0777) && errno != EEXIST) {
        snprintf(err_msg, n, "%s: cannot create: %s", dir, strerror(errno));
        return -1;
    }
    hs_render_style style = hs_render_opts_default(2, 2).style;
    if (c->colours) {
        const float bg[3] = {0.15f, 0.16f, 0.20f}, body[3] = {0.30f, 0.70f, 0.45f}, wall[3] = {0.35f, 0.36f, 0.40f};
        memcpy(style.background, bg, sizeof bg);
        memcpy(style.body, body, sizeof body);
        memcpy(style.wall, wall, sizeof wall);
        for (int k = 0; k < 3; k++) style.grid[k] = 0.5f * wall[k];
    }
    /* stills at t = 0 and T_STILL: the fixed camera takes its view from the first */
    hs_movie_opts o = {.width = W, .height = H, .time_per_second = 0.1, .camera = c->camera, .samples = samples,
                       .path = 1, .overlay = c->overlay, .wall = c->wall, .axes = c->axes,
                       .drop_every = c->drops ? 0.05 : 0, .style = &style, .still_dir = dir,
                       .png_every = T_STILL};
    hs_status st = hs_swimmer_create(&p, &sw, &err);
    if (!st) st = hs_dynamics_create_pose_only(sw, &d, &err);
    if (!st) st = hs_movie_create(&o, d, &m, &err);
    double t = 0;
    for (int k = 0; !st; k++) {
        hs_movie_sample s;
        state_at(c, t, &s);
        st = hs_movie_feed(m, &s, &err);
        if (t >= T_STILL) break;
        t = fmin(T_STILL, t + 0.004 + 0.012 * fabs(sin(3.0 * k)));
    }
    if (m) {
        hs_status st2 = hs_movie_close(m, 1, st ? NULL : &err);
        if (!st) st = st2;
    }
    hs_dynamics_free(d);
    hs_swimmer_free(sw);
    snprintf(still, sizeof still, "%s/still_00001.png", dir);
    snprintf(out, sizeof out, "%s/%s.png", outdir, c->name);
    if (!st && rename(still, out)) st = hs_error_set(&err, HS_EIO, "%s: cannot rename onto %s", still, out);
    snprintf(still, sizeof still, "%s/still_00000.png", dir);
    remove(still);
    rmdir(dir);
    if (st) snprintf(err_msg, n, "%s: %s", c->name, err.msg);
    return st ? -1 : 0;
}

/* The renderer's identity: GL_RENDERER, GL_VERSION and the samples, as identity.txt holds it. */
static int identity(int samples, char *buf, size_t n)
{
    hs_render_opts ro = hs_render_opts_default(16, 16);
    ro.samples = samples;
    ro.font = "";
    hs_render *r = NULL;
    hs_error err = {0};
    if (hs_render_create(&ro, &r, &err)) {
        snprintf(buf, n, "%s", err.msg);
        return -1;
    }
    const hs_gl_context *c = hs_render_context(r);
    snprintf(buf, n, "renderer: %s\nversion: %s\nsamples: %d\n", hs_gl_context_renderer(c),
             hs_gl_context_version(c), samples);
    hs_render_free(r);
    return 0;
}

static int read_text(const char *path, char *buf, size_t n)
{
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    size_t k = fread(buf, 1, n - 1, f);
    buf[k] = 0;
    fclose(f);
    return 0;
}

static int write_text(const char *path, const char *text)
{
    char tmp[1200];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (!f) return -1;
    int bad = fputs(text, f) < 0;
    bad |= fclose(f) != 0;
    if (bad || rename(tmp, path)) {
        remove(tmp);
        return -1;
    }
    return 0;
}

static int copy_file(const char *from, const char *to)
{
    FILE *f = fopen(from, "rb");
    if (!f) return -1;
    char tmp[1200];
    snprintf(tmp, sizeof tmp, "%s.tmp", to);
    FILE *g = fopen(tmp, "wb");
    if (!g) {
        fclose(f);
        return -1;
    }
    char buf[65536];
    size_t k;
    int bad = 0;
    while ((k = fread(buf, 1, sizeof buf, f)) > 0) bad |= fwrite(buf, 1, k, g) != k;
    bad |= ferror(f);
    fclose(f);
    bad |= fclose(g) != 0;
    if (bad || rename(tmp, to)) {
        remove(tmp);
        return -1;
    }
    return 0;
}

static int usage(void)
{
    fputs("usage: render_regress check REFDIR OUTDIR | update REFDIR OUTDIR | render OUTDIR [--samples 1|4]\n",
          stderr);
    return 2;
}

int main(int argc, char **argv)
{
    if (argc < 3) return usage();
    const char *mode = argv[1], *ref = NULL, *out = NULL;
    int samples = 4;
    if (!strcmp(mode, "check") || !strcmp(mode, "update")) {
        if (argc != 4) return usage();
        ref = argv[2];
        out = argv[3];
    } else if (!strcmp(mode, "render")) {
        out = argv[2];
        if (argc == 5 && !strcmp(argv[3], "--samples") && (!strcmp(argv[4], "1") || !strcmp(argv[4], "4")))
            samples = atoi(argv[4]);
        else if (argc != 3)
            return usage();
    } else {
        return usage();
    }
    if (mkdir(out, 0777) && errno != EEXIST) {
        fprintf(stderr, "render_regress: %s: cannot create: %s\n", out, strerror(errno));
        return 2;
    }
    char id[1024], ref_id[1024] = "", path[1100], msg[2400];
    if (identity(samples, id, sizeof id)) {
        fprintf(stderr, "render_regress: no renderer: %s\n", id);
        return 2;
    }
    printf("renderer identity:\n%s", id);
    snprintf(path, sizeof path, "%s/identity.txt", out);
    if (write_text(path, id)) {
        fprintf(stderr, "render_regress: %s: cannot write\n", path);
        return 2;
    }
    int same = 0;
    if (ref) {
        snprintf(path, sizeof path, "%s/identity.txt", ref);
        same = !read_text(path, ref_id, sizeof ref_id) && !strcmp(id, ref_id);
        printf("references' identity (%s): %s\n", path,
               same ? "the same: identical pixels required" : "differs: the tolerant comparison decides");
    }
    int mismatches = 0;
    for (int i = 0; i < N_CASES; i++) {
        const regress_case *c = &cases[i];
        if (render_case(c, out, samples, msg, sizeof msg)) {
            fprintf(stderr, "render_regress: %s\n", msg);
            return 2;
        }
        if (!ref) {
            printf("%-22s rendered\n", c->name);
            continue;
        }
        char a[1100], b[1100], d[1100];
        snprintf(a, sizeof a, "%s/%s.png", ref, c->name);
        snprintf(b, sizeof b, "%s/%s.png", out, c->name);
        snprintf(d, sizeof d, "%s/%s.diff.png", out, c->name);
        hs_imgdiff_opts o = hs_imgdiff_opts_default();
        if (same) o = (hs_imgdiff_opts){.threshold = 0, .shift = 0, .max_pixels = 0};
        hs_imgdiff_result r;
        hs_error err = {0};
        remove(d);
        if (hs_imgdiff_files(a, b, d, &o, &r, &err)) {
            printf("%-22s no usable reference: %s\n", c->name, err.msg);
            mismatches++;
        } else {
            printf("%-22s %s: %ld pixels differ, %ld changed in place, largest difference %.3f", c->name,
                   r.match ? "match" : "MISMATCH", r.differing, r.changed, r.max_distance);
            if (r.differing) printf(" (x %d..%d, y %d..%d; %s)", r.x0, r.x1, r.y0, r.y1, d);
            printf("\n");
            if (r.changed == 0) remove(d);
            mismatches += !r.match;
        }
        if (!strcmp(mode, "update") && copy_file(b, a)) {
            fprintf(stderr, "render_regress: cannot copy %s onto %s\n", b, a);
            return 2;
        }
    }
    if (!strcmp(mode, "update")) {
        snprintf(path, sizeof path, "%s/identity.txt", ref);
        if (write_text(path, id)) {
            fprintf(stderr, "render_regress: %s: cannot write\n", path);
            return 2;
        }
        printf("references in %s replaced (%d of %d had changed; review the diff images in %s)\n", ref,
               mismatches, N_CASES, out);
        return 0;
    }
    if (ref) printf("%d of %d cases match\n", N_CASES - mismatches, N_CASES);
    return mismatches ? 1 : 0;
}

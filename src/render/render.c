/* render.c - the off-screen renderer: geometry on the CPU (doubles), GL 3.3 core. */
#include "hookswim/render.h"

#include "hookswim/text.h"
#include "hookswim/vec3.h"

#include "gl_funcs.h"
#include "shaders.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { VERT_FLOATS = 7 };
enum { BODY_RINGS = 32, BODY_MERIDIANS = 48 }; /* the spheroid's facets: along and round its axis */

typedef struct range {
    size_t first, count; /* indices */
} range;

struct hs_render {
    hs_render_opts o;
    char shader_dir[512]; /* "" : embedded */
    hs_gl_context *ctx;
    hs_gl gl;
    GLuint fbo_ms, rb_colour_ms, rb_depth_ms, fbo_res, rb_colour_res;
    GLuint prog_scene, prog_wall, prog_flow;
    GLint uf_view_proj;
    struct {
        GLint view_proj, key, shadow, lift, colour, eye, fill, shininess, shadow_alpha;
    } us;
    struct {
        GLint view_proj, wall, grid, background, centre, fade, spacing, key;
    } uw;
    GLuint vao, vbo, ibo, wall_vao, wall_vbo, flow_vao, flow_vbo, flow_ibo;
    float *flow_vert; /* the flow plane: VERT_FLOATS a vertex, position and sRGB colour with opacity */
    GLuint *flow_idx;
    size_t cap_flow_vert, cap_flow_idx, n_flow_idx;
    float *vert; /* VERT_FLOATS a vertex: position, normal (world), opacity */
    size_t n_vert, cap_vert;
    GLuint *idx;
    size_t n_idx, cap_idx;
    uint8_t *readback; /* bottom-up rows from glReadPixels */
    hs_text *text;
    hs_render_times times;
};

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Lights, world frame: unit vectors towards the key (also casting the shadow) and fill. */
static const double KEY[3] = {-0.30, -0.45, 1.0};
static const double FILL[3] = {0.70, 0.45, 0.25};

hs_render_opts hs_render_opts_default(int width, int height)
{
    hs_render_opts o;
    memset(&o, 0, sizeof o);
    o.width = width;
    o.height = height;
    o.samples = 4;
    o.gl = HS_GL_AUTO;
    o.tube_sides = 16;
    o.inset = 1;
    o.scale_bar = 1;
    o.trail = 1;
    hs_render_style s = {
        .background = {0.72f, 0.78f, 0.85f},
        .body = {0.90f, 0.56f, 0.26f},
        .body_mark = {0.58f, 0.30f, 0.12f},
        .flagellum = {0.16f, 0.42f, 0.82f},
        .hook = {0.82f, 0.18f, 0.30f},
        .path = {0.20f, 0.58f, 0.32f},
        .drop = {0.45f, 0.50f, 0.56f},
        .wall = {0.88f, 0.89f, 0.90f},
        .grid = {0.42f, 0.46f, 0.52f},
        .text = {0.08f, 0.10f, 0.14f},
        .axis_body = {0.55f, 0.20f, 0.62f},
        .axis_tail = {0.10f, 0.62f, 0.62f},
        .grid_spacing = 1.0,
        .path_radius = 0.04,
        .shadow_alpha = 0.45,
    };
    o.style = s;
    o.camera.mode = HS_CAMERA_FOLLOW;
    o.camera.fov = 30;
    o.camera.azimuth = -65;
    o.camera.elevation = 22;
    return o;
}

/* ---------------------------------------------------------------- camera, matrices */

static void bounds(const hs_render_frame *f, double lo[3], double hi[3])
{
    double r = fmax(f->body_a, f->body_b);
    for (int k = 0; k < 3; k++) {
        lo[k] = f->body_centre[k] - r;
        hi[k] = f->body_centre[k] + r;
    }
    const double *sets[2] = {f->flag, f->hook};
    int ns[2] = {f->n_flag, f->n_hook};
    for (int s = 0; s < 2; s++)
        for (int i = 0; i < ns[s]; i++)
            for (int k = 0; k < 3; k++) {
                lo[k] = fmin(lo[k], sets[s][3 * i + k]);
                hi[k] = fmax(hi[k], sets[s][3 * i + k]);
            }
}

static double fov_of(const hs_camera *c) { return c->fov > 0 ? c->fov : 30.0; }

/* Eye distance for frame f: the camera's, or the one that fits the swimmer's bounding
 * sphere in the vertical field of view. */
static double distance_of(const hs_camera *c, const hs_render_frame *f)
{
    if (c->distance > 0) return c->distance;
    double lo[3], hi[3];
    bounds(f, lo, hi);
    double R = 0.5 * hs_v3_dist(lo, hi);
    return R / tan(0.5 * fov_of(c) * M_PI / 180);
}

void hs_render_camera_resolve(const hs_camera *c, const hs_render_frame *f, double eye[3],
                              double target[3], double up[3])
{
    if (c->mode == HS_CAMERA_FIXED) {
        hs_v3_copy(eye, c->eye);
        hs_v3_copy(target, c->target);
        hs_v3_copy(up, c->up);
        if (hs_v3_norm(up) == 0) hs_v3_set(up, 0, 0, 1);
        return;
    }
    double lo[3], hi[3];
    bounds(f, lo, hi);
    for (int k = 0; k < 3; k++) target[k] = 0.5 * (lo[k] + hi[k]);
    double d = distance_of(c, f);
    if (c->mode == HS_CAMERA_TOP) {
        hs_v3_set(eye, target[0], target[1], target[2] + d);
        hs_v3_set(up, 0, 1, 0);
        return;
    }
    double az = c->azimuth, el = c->elevation;
    if (c->mode == HS_CAMERA_ORBIT && isfinite(f->time)) az += c->orbit_rate * f->time;
    az *= M_PI / 180;
    el *= M_PI / 180;
    hs_v3_set(eye, target[0] + d * cos(el) * cos(az), target[1] + d * cos(el) * sin(az),
              target[2] + d * sin(el));
    hs_v3_set(up, 0, 0, 1);
}

/* Column-major view-projection matrix (GL convention) and the eye. */
/* shift: the image moved sideways by that much of its half-width (a lens shift: the
 * perspective stays the camera's) */
static void view_proj_aspect(const hs_render_frame *f, const hs_camera *c, double asp, double shift, double m[16],
                             double eye[3])
{
    double target[3], up[3];
    hs_render_camera_resolve(c, f, eye, target, up);
    double fw[3], s[3], u[3];
    hs_v3_sub(fw, target, eye);
    double d = hs_v3_normalize(fw);
    hs_v3_cross(s, fw, up);
    if (hs_v3_normalize(s) < 1e-12) hs_v3_perp(s, fw);
    hs_v3_cross(u, s, fw);
    double V[16] = {s[0], u[0], -fw[0], 0, s[1], u[1], -fw[1], 0, s[2], u[2], -fw[2], 0,
                    -hs_v3_dot(s, eye), -hs_v3_dot(u, eye), hs_v3_dot(fw, eye), 1};
    double n = fmax(0.01 * d, 1e-3), fa = 60 * d + 100;
    double t = 1 / tan(0.5 * fov_of(c) * M_PI / 180);
    double P[16] = {t / asp, 0, 0, 0, 0, t, 0, 0, -shift, 0, (fa + n) / (n - fa), -1, 0, 0,
                    2 * fa * n / (n - fa), 0};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double acc = 0;
            for (int k = 0; k < 4; k++) acc += P[4 * k + i] * V[4 * j + k];
            m[4 * j + i] = acc;
        }
}

static int inset_view(const hs_render *r, const hs_render_frame *f, const hs_camera *cam, int box[4],
                      hs_camera *in);

/* The main view; with the close-up, the swimmer moved left into the part of the frame the
 * close-up leaves free (its centre at 0.35 of the width). */
static void view_proj(const hs_render *r, const hs_render_frame *f, const hs_camera *c, double m[16],
                      double eye[3])
{
    int box[4];
    hs_camera in;
    const double shift = inset_view(r, f, c, box, &in) ? -0.3 : 0;
    view_proj_aspect(f, c, (double)r->o.width / r->o.height, shift, m, eye);
}

int hs_render_project(const hs_render *r, const hs_render_frame *f, const hs_camera *cam,
                      const double p[3], double px[2])
{
    double m[16], eye[3], c[4];
    view_proj(r, f, cam ? cam : &r->o.camera, m, eye);
    for (int i = 0; i < 4; i++) c[i] = m[i] * p[0] + m[4 + i] * p[1] + m[8 + i] * p[2] + m[12 + i];
    if (c[3] <= 0) return 0;
    px[0] = (0.5 * c[0] / c[3] + 0.5) * r->o.width;
    px[1] = (0.5 - 0.5 * c[1] / c[3]) * r->o.height;
    return 1;
}

int hs_render_project_inset(const hs_render *r, const hs_render_frame *f, const hs_camera *cam,
                            const double p[3], double px[2])
{
    int box[4];
    hs_camera in;
    if (!inset_view(r, f, cam ? cam : &r->o.camera, box, &in)) return 0;
    double m[16], eye[3], c[4];
    view_proj_aspect(f, &in, (double)box[2] / box[3], 0, m, eye);
    for (int i = 0; i < 4; i++) c[i] = m[i] * p[0] + m[4 + i] * p[1] + m[8 + i] * p[2] + m[12 + i];
    if (c[3] <= 0) return 0;
    px[0] = box[0] + (0.5 * c[0] / c[3] + 0.5) * box[2];
    px[1] = r->o.height - box[1] - (0.5 + 0.5 * c[1] / c[3]) * box[3];
    return 1;
}

/* ---------------------------------------------------------------- geometry */

static int reserve(hs_render *r, size_t nv, size_t ni)
{
    if (r->n_vert + nv > r->cap_vert) {
        size_t cap = 2 * (r->n_vert + nv);
        float *v = realloc(r->vert, cap * VERT_FLOATS * sizeof *v);
        if (!v) return -1;
        r->vert = v;
        r->cap_vert = cap;
    }
    if (r->n_idx + ni > r->cap_idx) {
        size_t cap = 2 * (r->n_idx + ni);
        GLuint *i = realloc(r->idx, cap * sizeof *i);
        if (!i) return -1;
        r->idx = i;
        r->cap_idx = cap;
    }
    return 0;
}

static void vertex(hs_render *r, const double p[3], const double n[3], float alpha)
{
    float *v = r->vert + VERT_FLOATS * r->n_vert++;
    for (int k = 0; k < 3; k++) {
        v[k] = (float)p[k];
        v[3 + k] = (float)n[k];
    }
    v[6] = alpha;
}

/* Joins the ring of `sides` vertices starting at a to the one starting at b. */
static void join(hs_render *r, size_t a, size_t b, int sides)
{
    for (int k = 0; k < sides; k++) {
        GLuint a0 = (GLuint)(a + k), a1 = (GLuint)(a + (k + 1) % sides);
        GLuint b0 = (GLuint)(b + k), b1 = (GLuint)(b + (k + 1) % sides);
        GLuint *q = r->idx + r->n_idx;
        q[0] = a0, q[1] = a1, q[2] = b1, q[3] = a0, q[4] = b1, q[5] = b0;
        r->n_idx += 6;
    }
}

/* Ring about centre c in the plane (n, b): points c + rho u, u = cos(phi) n + sin(phi) b,
 * normals nr u + nt t. */
static void ring(hs_render *r, const double c[3], const double t[3], const double n[3],
                 const double b[3], double rho, double nr, double nt, int sides, float alpha)
{
    for (int k = 0; k < sides; k++) {
        double ph = 2 * M_PI * k / sides, u[3], p[3], nn[3];
        for (int j = 0; j < 3; j++) {
            u[j] = cos(ph) * n[j] + sin(ph) * b[j];
            p[j] = c[j] + rho * u[j];
            nn[j] = nr * u[j] + nt * t[j];
        }
        vertex(r, p, nn, alpha);
    }
}

/* A tube of `radius` along the polyline pts[n] with hemispherical end caps; frames
 * transported along it (projection of the previous normal), so it does not twist.
 * alpha[n]: the opacity at each point (NULL: opaque). */
static int add_tube_faded(hs_render *r, const double *pts, const float *alpha, int n, double radius, int sides,
                          range *out)
{
    out->first = r->n_idx;
    out->count = 0;
    if (n < 2 || !(radius > 0)) return 0;
    const int K = sides / 4 > 2 ? sides / 4 : 2; /* rings per cap */
    if (reserve(r, (size_t)(n + 2 * K + 2) * sides, (size_t)(n + 2 * K + 2) * sides * 6)) return -1;
    double t[3], nv[3], bv[3], c[3];
    size_t prev = 0;
    int have_prev = 0, kept = 0;
    const double *last = NULL;
    float a = alpha ? alpha[0] : 1.0f;
    for (int i = 0; i < n; i++) {
        const double *p = pts + 3 * i;
        a = alpha ? alpha[i] : 1.0f;
        if (last && hs_v3_dist(p, last) < 1e-9 * radius) continue; /* repeated point */
        /* tangent: the mean of the neighbouring segments' directions */
        double d1[3] = {0, 0, 0}, d2[3] = {0, 0, 0};
        if (last) {
            hs_v3_sub(d1, p, last);
            hs_v3_normalize(d1);
        }
        for (int j = i + 1; j < n; j++) {
            hs_v3_sub(d2, pts + 3 * j, p);
            if (hs_v3_normalize(d2) > 1e-9 * radius) break;
            hs_v3_set(d2, 0, 0, 0);
        }
        hs_v3_add(t, d1, d2);
        if (hs_v3_normalize(t) < 1e-12) {
            if (!last) return 0; /* all points equal: nothing to draw */
            hs_v3_copy(t, d1);
        }
        if (!have_prev) {
            hs_v3_perp(nv, t);
        } else {
            hs_v3_axpy(nv, -hs_v3_dot(nv, t), t);
            if (hs_v3_normalize(nv) < 1e-9) hs_v3_perp(nv, t);
        }
        hs_v3_cross(bv, t, nv);
        if (!have_prev) { /* start cap, from its pole */
            for (int k = 0; k < K; k++) {
                double th = -0.5 * M_PI + 0.5 * M_PI * k / K;
                hs_v3_copy(c, p);
                hs_v3_axpy(c, radius * sin(th), t);
                size_t here = r->n_vert;
                ring(r, c, t, nv, bv, radius * cos(th), cos(th), sin(th), sides, a);
                if (k > 0) join(r, prev, here, sides);
                prev = here;
            }
        }
        size_t here = r->n_vert;
        ring(r, p, t, nv, bv, radius, 1, 0, sides, a);
        join(r, prev, here, sides);
        prev = here;
        have_prev = 1;
        last = p;
        kept++;
    }
    if (kept < 2) {
        r->n_idx = out->first;
        return 0;
    }
    for (int k = 1; k <= K; k++) { /* end cap, to its pole */
        double th = 0.5 * M_PI * k / K;
        hs_v3_copy(c, last);
        hs_v3_axpy(c, radius * sin(th), t);
        size_t here = r->n_vert;
        ring(r, c, t, nv, bv, radius * cos(th), cos(th), sin(th), sides, a);
        join(r, prev, here, sides);
        prev = here;
    }
    out->count = r->n_idx - out->first;
    return 0;
}

static int add_tube(hs_render *r, const double *pts, int n, double radius, int sides, range *out)
{
    return add_tube_faded(r, pts, NULL, n, radius, sides, out);
}

/* The spheroid: rings of latitude about its axis (column 0 of R). */
/* An arrow from p along the unit vector e, length L: a shaft of `radius` and a cone of
 * 2.5 radius and 5 radius long (shorter when L is short), closed at its base. */
static int add_arrow(hs_render *r, const double p[3], const double e[3], double L, double radius, int sides,
                     range *out)
{
    out->first = r->n_idx;
    out->count = 0;
    double t[3], nv[3], bv[3], base[3], tip[3];
    hs_v3_copy(t, e);
    if (!(L > 0) || !(radius > 0) || hs_v3_normalize(t) < 1e-12) return 0;
    double head = fmin(5 * radius, 0.5 * L), R = 2.5 * radius;
    hs_v3_copy(base, p);
    hs_v3_axpy(base, L - head, t);
    hs_v3_copy(tip, p);
    hs_v3_axpy(tip, L, t);
    double shaft[6] = {p[0], p[1], p[2], base[0], base[1], base[2]};
    range q;
    if (add_tube(r, shaft, 2, radius, sides, &q)) return -1;
    if (reserve(r, (size_t)4 * sides, (size_t)12 * sides)) return -1;
    hs_v3_perp(nv, t);
    hs_v3_cross(bv, t, nv);
    double s = sqrt(head * head + R * R);
    size_t a = r->n_vert;
    ring(r, base, t, nv, bv, 0, 0, -1, sides, 1); /* the base disc, facing back */
    size_t b = r->n_vert;
    ring(r, base, t, nv, bv, R, 0, -1, sides, 1);
    join(r, a, b, sides);
    a = r->n_vert;
    ring(r, base, t, nv, bv, R, head / s, R / s, sides, 1); /* the cone's side */
    b = r->n_vert;
    ring(r, tip, t, nv, bv, 0, head / s, R / s, sides, 1);
    join(r, a, b, sides);
    out->count = r->n_idx - out->first;
    return 0;
}

/* Whether the body's meridian segment j (of M) is in one of its two stripes: 6 and 2
 * segments wide on opposite sides, so that the body's turn about its axis shows, and
 * which way. */
static int body_stripe(int j, int M) { return j < M / 8 || (j >= M / 2 && j < M / 2 + M / 24); }

/* The spheroid: rings of latitude about its axis (column 0 of R); the triangles of the
 * two stripes along it in *mark, the rest in *out. */
static int add_body(hs_render *r, const hs_render_frame *f, range *out, range *mark)
{
    const int S = BODY_RINGS, M = BODY_MERIDIANS;
    if (reserve(r, (size_t)(S + 1) * M, (size_t)S * M * 6)) return -1;
    double a = f->body_a, b = f->body_b;
    const size_t v0 = r->n_vert;
    for (int k = 0; k <= S; k++) {
        double th = M_PI * k / S;
        for (int j = 0; j < M; j++) {
            double ph = 2 * M_PI * j / M;
            double pl[3] = {a * cos(th), b * sin(th) * cos(ph), b * sin(th) * sin(ph)};
            double nl[3] = {cos(th) / a, sin(th) * cos(ph) / b, sin(th) * sin(ph) / b};
            double p[3], n[3];
            hs_m3_apply(p, f->body_R, pl);
            hs_v3_add(p, p, f->body_centre);
            hs_m3_apply(n, f->body_R, nl);
            hs_v3_normalize(n);
            vertex(r, p, n, 1);
        }
    }
    range *ranges[2] = {out, mark};
    for (int m = 0; m < 2; m++) {
        ranges[m]->first = r->n_idx;
        for (int k = 1; k <= S; k++)
            for (int j = 0; j < M; j++) {
                if (body_stripe(j, M) != m) continue;
                GLuint a0 = (GLuint)(v0 + (size_t)(k - 1) * M + j), a1 = (GLuint)(v0 + (size_t)(k - 1) * M + (j + 1) % M);
                GLuint b0 = (GLuint)(v0 + (size_t)k * M + j), b1 = (GLuint)(v0 + (size_t)k * M + (j + 1) % M);
                GLuint *q = r->idx + r->n_idx;
                q[0] = a0, q[1] = a1, q[2] = b1, q[3] = a0, q[4] = b1, q[5] = b0;
                r->n_idx += 6;
            }
        ranges[m]->count = r->n_idx - ranges[m]->first;
    }
    return 0;
}

/* ---------------------------------------------------------------- hidden faces */

/* The least facing (cosine between a triangle's outward normal and the direction to the
 * eye or the light) a triangle of a closed surface may have and still be drawn, when
 * neighbouring facets' normals are `step` radians apart.  The facets at the silhouette and
 * the first ones behind it (at most one step past grazing) are kept: there the rasteriser
 * decides which samples the surface covers, and the front faces alone would give some edge
 * samples to what lies behind (1-2 pixels a frame at the body's rim, measured).  Facets
 * further behind cover only samples inside the silhouette, where the front faces are
 * nearer: the depth test would reject them, so leaving them out changes no pixel.  Steps of
 * 60 degrees and more (coarse tubes): everything is drawn. */
static double facing_limit(double step) { return step >= M_PI / 3 ? -2.0 : -(sin(step) + 0.1); }

/* The angle between neighbouring facets' normals of a tube of `sides` (its caps included). */
static double tube_step(int sides)
{
    const int K = sides / 4 > 2 ? sides / 4 : 2; /* as add_tube_faded */
    return fmax(2 * M_PI / sides, 0.5 * M_PI / K);
}

/* Whether faces may be left out for an eye `d` from where it looks: not when it is inside
 * the body or so near any vertex that the near plane (at 0.01 d, as view_proj_aspect puts
 * it) may cut the surfaces open, showing their insides. */
static int eye_clear(const hs_render *r, const hs_render_frame *f, const double eye[3], double d)
{
    double rel[3], loc[3];
    hs_v3_sub(rel, eye, f->body_centre);
    for (int k = 0; k < 3; k++) /* into the body frame: R^T rel */
        loc[k] = f->body_R[k] * rel[0] + f->body_R[3 + k] * rel[1] + f->body_R[6 + k] * rel[2];
    const double q = loc[0] * loc[0] / (f->body_a * f->body_a) + (loc[1] * loc[1] + loc[2] * loc[2]) / (f->body_b * f->body_b);
    if (q < 1.1) return 0;
    const double near = 2 * fmax(0.01 * d, 1e-3), near2 = near * near;
    for (size_t i = 0; i < r->n_vert; i++) {
        const float *p = r->vert + VERT_FLOATS * i;
        const double dx = p[0] - eye[0], dy = p[1] - eye[1], dz = p[2] - eye[2];
        if (dx * dx + dy * dy + dz * dz < near2) return 0;
    }
    return 1;
}

/* Copies the triangles of *in whose facing (towards eye, or along the unit vector `light`
 * when eye is NULL) is at least `limit` to the end of the index array, as *out.  cw: the
 * part's triangles turn clockwise seen from outside.  r->idx must have room for in->count
 * more indices. */
static void cull_range(hs_render *r, const range *in, range *out, const double *eye, const double *light, int cw,
                       double limit)
{
    out->first = r->n_idx;
    if (limit <= -1) {
        memmove(r->idx + r->n_idx, r->idx + in->first, in->count * sizeof *r->idx);
        r->n_idx += in->count;
        out->count = in->count;
        return;
    }
    const GLuint *t = r->idx + in->first;
    GLuint *o = r->idx + r->n_idx;
    for (size_t k = 0; k + 2 < in->count; k += 3, t += 3) {
        const float *a = r->vert + VERT_FLOATS * t[0], *b = r->vert + VERT_FLOATS * t[1],
                    *c = r->vert + VERT_FLOATS * t[2];
        double u[3], v[3], n[3], e[3];
        for (int j = 0; j < 3; j++) {
            u[j] = (double)b[j] - a[j];
            v[j] = (double)c[j] - a[j];
            e[j] = eye ? eye[j] - a[j] : light[j];
        }
        hs_v3_cross(n, u, v);
        double nn = hs_v3_norm(n), ne = hs_v3_norm(e), dot = hs_v3_dot(n, e);
        if (cw) dot = -dot;
        if (nn * ne > 0 && dot < limit * nn * ne) continue; /* hidden: behind the silhouette */
        o[0] = t[0], o[1] = t[1], o[2] = t[2];
        o += 3;
    }
    out->count = (size_t)(o - (r->idx + r->n_idx));
    r->n_idx += out->count;
}

/* ---------------------------------------------------------------- GL set-up */

static const char *gl_error_name(GLenum e)
{
    switch (e) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    }
    return "GL error";
}

static hs_status gl_check(hs_render *r, const char *where, hs_error *err)
{
    GLenum e = r->gl.GetError(), first = e;
    while (e != GL_NO_ERROR) e = r->gl.GetError(); /* drain */
    if (first != GL_NO_ERROR)
        return hs_error_set(err, HS_EFAIL, "render: %s: %s (0x%04x)", where, gl_error_name(first),
                            (unsigned)first);
    return HS_OK;
}

/* The source of shader `name`: from r->shader_dir or embedded; *owned is set when the
 * caller must free the result. */
static hs_status shader_source(hs_render *r, const char *name, char **text, hs_error *err)
{
    *text = NULL;
    if (!r->shader_dir[0]) {
        const char *s = hs_shader_embedded(name);
        if (!s) return hs_error_set(err, HS_EFAIL, "render: shader %s is not embedded", name);
        *text = strdup(s);
        return *text ? HS_OK : hs_error_set(err, HS_ENOMEM, "render: out of memory");
    }
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", r->shader_dir, name);
    FILE *f = fopen(path, "rb");
    if (!f) return hs_error_set(err, HS_EIO, "render: shader %s: %s", path, strerror(errno));
    hs_status st = HS_OK;
    long n = -1;
    if (fseek(f, 0, SEEK_END) == 0) n = ftell(f);
    rewind(f);
    char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (!s || fread(s, 1, (size_t)n, f) != (size_t)n) {
        st = hs_error_set(err, HS_EIO, "render: shader %s: cannot read it", path);
        free(s);
    } else {
        s[n] = '\0';
        *text = s;
    }
    fclose(f);
    return st;
}

/* Info logs are multi-line; error messages are one line. */
static void one_line(char *s)
{
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == '\n' || s[n - 1] == ' ')) s[--n] = '\0';
    for (char *p = s; *p; p++)
        if (*p == '\n') *p = '|';
}

static hs_status compile(hs_render *r, GLenum type, const char *name, GLuint *out, hs_error *err)
{
    char *src = NULL;
    hs_status st = shader_source(r, name, &src, err);
    if (st) return st;
    const char *from = r->shader_dir[0] ? r->shader_dir : "embedded";
    GLuint s = r->gl.CreateShader(type);
    const GLchar *srcs[1] = {src};
    r->gl.ShaderSource(s, 1, srcs, NULL);
    r->gl.CompileShader(s);
    free(src);
    GLint ok = 0;
    r->gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[768] = "";
        r->gl.GetShaderInfoLog(s, sizeof log, NULL, log);
        one_line(log);
        r->gl.DeleteShader(s);
        return hs_error_set(err, HS_EFAIL, "render: shader %s (%s): compile failed: %s", name, from, log);
    }
    *out = s;
    return HS_OK;
}

static hs_status program(hs_render *r, const char *vs_name, const char *fs_name, GLuint *out,
                         hs_error *err)
{
    GLuint vs = 0, fs = 0;
    hs_status st = compile(r, GL_VERTEX_SHADER, vs_name, &vs, err);
    if (!st) st = compile(r, GL_FRAGMENT_SHADER, fs_name, &fs, err);
    if (st) {
        if (vs) r->gl.DeleteShader(vs);
        return st;
    }
    GLuint p = r->gl.CreateProgram();
    r->gl.AttachShader(p, vs);
    r->gl.AttachShader(p, fs);
    r->gl.LinkProgram(p);
    r->gl.DeleteShader(vs); /* the program keeps them */
    r->gl.DeleteShader(fs);
    GLint ok = 0;
    r->gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[768] = "";
        r->gl.GetProgramInfoLog(p, sizeof log, NULL, log);
        one_line(log);
        r->gl.DeleteProgram(p);
        return hs_error_set(err, HS_EFAIL, "render: program %s + %s: link failed: %s", vs_name, fs_name,
                            log);
    }
    *out = p;
    return HS_OK;
}

static hs_status load_gl(hs_render *r, hs_error *err)
{
#define HS_GL_LOAD(type, name)                                                              \
    r->gl.name = (type)hs_gl_context_proc(r->ctx, "gl" #name);                              \
    if (!r->gl.name)                                                                        \
        return hs_error_set(err, HS_EFAIL, "render: the %s context has no gl%s",            \
                            hs_gl_backend_name(hs_gl_context_backend(r->ctx)), #name);
    HS_GL_FUNCS(HS_GL_LOAD)
#undef HS_GL_LOAD
    return HS_OK;
}

static hs_status framebuffers(hs_render *r, hs_error *err)
{
    hs_gl *g = &r->gl;
    GLint max_samples = 0;
    g->GetIntegerv(GL_MAX_SAMPLES, &max_samples);
    int samples = r->o.samples > 1 ? r->o.samples : 0;
    if (samples > max_samples)
        return hs_error_set(err, HS_EINPUT, "render: %d samples asked for, the renderer (%s) offers at most %d",
                            samples, hs_gl_context_renderer(r->ctx), (int)max_samples);
    GLsizei w = r->o.width, h = r->o.height;
    g->GenRenderbuffers(1, &r->rb_colour_ms);
    g->BindRenderbuffer(GL_RENDERBUFFER, r->rb_colour_ms);
    g->RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    g->GenRenderbuffers(1, &r->rb_depth_ms);
    g->BindRenderbuffer(GL_RENDERBUFFER, r->rb_depth_ms);
    g->RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, w, h);
    g->GenFramebuffers(1, &r->fbo_ms);
    g->BindFramebuffer(GL_FRAMEBUFFER, r->fbo_ms);
    g->FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, r->rb_colour_ms);
    g->FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, r->rb_depth_ms);
    GLenum s1 = g->CheckFramebufferStatus(GL_FRAMEBUFFER);
    g->GenRenderbuffers(1, &r->rb_colour_res);
    g->BindRenderbuffer(GL_RENDERBUFFER, r->rb_colour_res);
    g->RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    g->GenFramebuffers(1, &r->fbo_res);
    g->BindFramebuffer(GL_FRAMEBUFFER, r->fbo_res);
    g->FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, r->rb_colour_res);
    GLenum s2 = g->CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (s1 != GL_FRAMEBUFFER_COMPLETE || s2 != GL_FRAMEBUFFER_COMPLETE)
        return hs_error_set(err, HS_EFAIL, "render: framebuffer %dx%d with %d samples incomplete (0x%04x, 0x%04x)",
                            (int)w, (int)h, samples, (unsigned)s1, (unsigned)s2);
    return gl_check(r, "creating the framebuffers", err);
}

static void attribs(hs_render *r)
{
    const GLsizei stride = VERT_FLOATS * sizeof(float);
    r->gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, (const void *)0);
    r->gl.EnableVertexAttribArray(0);
    r->gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, (const void *)(3 * sizeof(float)));
    r->gl.EnableVertexAttribArray(1);
    r->gl.VertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, stride, (const void *)(6 * sizeof(float)));
    r->gl.EnableVertexAttribArray(2);
}

static hs_status create_gl(hs_render *r, hs_error *err)
{
    hs_status st;
    if ((st = hs_gl_context_create(r->o.gl, &r->ctx, err))) return st;
    if ((st = load_gl(r, err))) return st;
    hs_gl *g = &r->gl;
    g->GetError(); /* a context may start with a stale error */
    if ((st = framebuffers(r, err))) return st;
    if ((st = program(r, "scene.vert", "scene.frag", &r->prog_scene, err))) return st;
    if ((st = program(r, "wall.vert", "wall.frag", &r->prog_wall, err))) return st;
    if ((st = program(r, "flow.vert", "flow.frag", &r->prog_flow, err))) return st;
    r->uf_view_proj = g->GetUniformLocation(r->prog_flow, "u_view_proj");
    GLuint p = r->prog_scene;
    r->us.view_proj = g->GetUniformLocation(p, "u_view_proj");
    r->us.key = g->GetUniformLocation(p, "u_key");
    r->us.shadow = g->GetUniformLocation(p, "u_shadow");
    r->us.lift = g->GetUniformLocation(p, "u_lift");
    r->us.colour = g->GetUniformLocation(p, "u_colour");
    r->us.eye = g->GetUniformLocation(p, "u_eye");
    r->us.fill = g->GetUniformLocation(p, "u_fill");
    r->us.shininess = g->GetUniformLocation(p, "u_shininess");
    r->us.shadow_alpha = g->GetUniformLocation(p, "u_shadow_alpha");
    p = r->prog_wall;
    r->uw.view_proj = g->GetUniformLocation(p, "u_view_proj");
    r->uw.wall = g->GetUniformLocation(p, "u_wall");
    r->uw.grid = g->GetUniformLocation(p, "u_grid");
    r->uw.background = g->GetUniformLocation(p, "u_background");
    r->uw.centre = g->GetUniformLocation(p, "u_centre");
    r->uw.fade = g->GetUniformLocation(p, "u_fade");
    r->uw.spacing = g->GetUniformLocation(p, "u_spacing");
    r->uw.key = g->GetUniformLocation(p, "u_key");

    g->GenVertexArrays(1, &r->vao);
    g->BindVertexArray(r->vao);
    g->GenBuffers(1, &r->vbo);
    g->GenBuffers(1, &r->ibo);
    g->BindBuffer(GL_ARRAY_BUFFER, r->vbo);
    g->BindBuffer(GL_ELEMENT_ARRAY_BUFFER, r->ibo); /* recorded in the VAO */
    attribs(r);
    g->GenVertexArrays(1, &r->wall_vao);
    g->BindVertexArray(r->wall_vao);
    g->GenBuffers(1, &r->wall_vbo);
    g->BindBuffer(GL_ARRAY_BUFFER, r->wall_vbo);
    attribs(r);
    g->GenVertexArrays(1, &r->flow_vao); /* position and colour: VERT_FLOATS too */
    g->BindVertexArray(r->flow_vao);
    g->GenBuffers(1, &r->flow_vbo);
    g->GenBuffers(1, &r->flow_ibo);
    g->BindBuffer(GL_ARRAY_BUFFER, r->flow_vbo);
    g->BindBuffer(GL_ELEMENT_ARRAY_BUFFER, r->flow_ibo);
    const GLsizei stride = VERT_FLOATS * sizeof(float);
    g->VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, (const void *)0);
    g->EnableVertexAttribArray(0);
    g->VertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, stride, (const void *)(3 * sizeof(float)));
    g->EnableVertexAttribArray(1);
    g->BindVertexArray(0);
    return gl_check(r, "creating the renderer", err);
}

hs_status hs_render_create(const hs_render_opts *opts, hs_render **out, hs_error *err)
{
    *out = NULL;
    if (opts->width < 2 || opts->height < 2 || opts->width > 8192 || opts->height > 8192)
        return hs_error_set(err, HS_EINPUT, "render: size %dx%d: expected 2..8192 pixels each way",
                            opts->width, opts->height);
    if (opts->samples != 0 && opts->samples != 1 && opts->samples != 4)
        return hs_error_set(err, HS_EINPUT, "render: samples = %d: expected 1 or 4", opts->samples);
    hs_render *r = calloc(1, sizeof *r);
    if (!r) return hs_error_set(err, HS_ENOMEM, "render: out of memory");
    r->o = *opts;
    if (r->o.samples == 0) r->o.samples = 4;
    if (r->o.tube_sides < 3) r->o.tube_sides = 16;
    if (!(r->o.style.grid_spacing > 0)) r->o.style.grid_spacing = 1;
    if (!(r->o.style.path_radius > 0)) r->o.style.path_radius = 0.04;
    const char *dir = opts->shader_dir ? opts->shader_dir : getenv("HOOKSWIM_SHADER_DIR");
    snprintf(r->shader_dir, sizeof r->shader_dir, "%s", dir ? dir : "");
    r->o.shader_dir = NULL;
    r->o.font = NULL; /* not kept: the caller's string */

    hs_status st = HS_OK;
    r->readback = malloc((size_t)4 * opts->width * opts->height);
    if (!r->readback) {
        st = hs_error_set(err, HS_ENOMEM, "render: out of memory");
        goto fail;
    }
    const char *font = opts->font ? opts->font : HS_TEXT_DEFAULT_FONT;
    if (font[0]) {
        int px = opts->font_px > 0 ? opts->font_px : (opts->height + 14) / 28;
        if (px < 8) px = 8;
        if ((st = hs_text_create(font, px, &r->text, err))) goto fail;
    }
    hs_fp_guard g;
    hs_gl_fp_enter(&g);
    st = create_gl(r, err);
    hs_gl_fp_leave(&g);
    if (st) goto fail;
    *out = r;
    return HS_OK;
fail:
    hs_render_free(r);
    return st;
}

void hs_render_free(hs_render *r)
{
    if (!r) return;
    if (r->ctx) {
        hs_fp_guard fg;
        hs_gl_fp_enter(&fg);
        hs_gl *g = &r->gl;
        if (hs_gl_context_make_current(r->ctx, NULL) == HS_OK && g->DeleteBuffers) {
            GLuint bufs[5] = {r->vbo, r->ibo, r->wall_vbo, r->flow_vbo, r->flow_ibo},
                   vaos[3] = {r->vao, r->wall_vao, r->flow_vao};
            GLuint rbs[3] = {r->rb_colour_ms, r->rb_depth_ms, r->rb_colour_res}, fbos[2] = {r->fbo_ms, r->fbo_res};
            g->DeleteBuffers(5, bufs);
            g->DeleteVertexArrays(3, vaos);
            g->DeleteRenderbuffers(3, rbs);
            g->DeleteFramebuffers(2, fbos);
            if (r->prog_scene) g->DeleteProgram(r->prog_scene);
            if (r->prog_wall) g->DeleteProgram(r->prog_wall);
            if (r->prog_flow) g->DeleteProgram(r->prog_flow);
        }
        hs_gl_fp_leave(&fg);
        hs_gl_context_free(r->ctx);
    }
    hs_text_free(r->text);
    free(r->vert);
    free(r->idx);
    free(r->flow_vert);
    free(r->flow_idx);
    free(r->readback);
    free(r);
}

const hs_gl_context *hs_render_context(const hs_render *r) { return r->ctx; }

hs_render_times hs_render_last_times(const hs_render *r) { return r->times; }

/* ---------------------------------------------------------------- drawing */

static void set3(hs_render *r, GLint loc, const double v[3])
{
    GLfloat f[3] = {(GLfloat)v[0], (GLfloat)v[1], (GLfloat)v[2]};
    r->gl.Uniform3fv(loc, 1, f);
}

static void set3f(hs_render *r, GLint loc, const float v[3]) { r->gl.Uniform3fv(loc, 1, v); }

/* An sRGB colour as linear RGB (the shaders' gamma 2.2 model). */
static void set_linear(hs_render *r, GLint loc, const float v[3])
{
    GLfloat f[3] = {powf(v[0], 2.2f), powf(v[1], 2.2f), powf(v[2], 2.2f)};
    r->gl.Uniform3fv(loc, 1, f);
}

static void draw_range(hs_render *r, const range *q)
{
    if (q->count)
        r->gl.DrawElements(GL_TRIANGLES, (GLsizei)q->count, GL_UNSIGNED_INT,
                           (const void *)(q->first * sizeof(GLuint)));
}

static void overlay(hs_render *r, const hs_render_frame *f, uint8_t *rgba)
{
    char line[256] = "";
    size_t n = 0;
    if (isfinite(f->time)) n += (size_t)snprintf(line + n, sizeof line - n, "t = %.2f \xcf\x84\xcc\x84   ", f->time);
    if (isfinite(f->hook_stiffness) && n < sizeof line)
        n += (size_t)snprintf(line + n, sizeof line - n, "k\xe1\xb4\xb4 = %.3g   ", f->hook_stiffness);
    if (isfinite(f->psi) && n < sizeof line)
        n += (size_t)snprintf(line + n, sizeof line - n, "\xcf\x88 = %.3f rad   ", f->psi);
    if (isfinite(f->height) && n < sizeof line)
        n += (size_t)snprintf(line + n, sizeof line - n, "h = %.2f \xc4\x81", f->height);
    if (!line[0]) return;
    const float *c = r->o.style.text;
    uint8_t rgb[3] = {(uint8_t)lroundf(255 * c[0]), (uint8_t)lroundf(255 * c[1]), (uint8_t)lroundf(255 * c[2])};
    int lh = hs_text_line_height(r->text);
    hs_text_draw(r->text, rgba, r->o.width, r->o.height, lh / 2, lh, line, rgb);
}

/* What one frame draws, built once and drawn in each view. */
typedef struct parts {
    range body, mark, flag, hook, path, drops, eb, et;
} parts;

/* The wall, the swimmer's shadow on it (the triangles of S), the swimmer (of P) and (with_path) the translucent path,
 * its drop-lines and the arrows, into the bound framebuffer's viewport as seen from eye (view-projection vp; tgt and d:
 * where the camera looks and how far away). */
static void draw_view(hs_render *r, const hs_render_frame *f, const parts *P, const parts *S, const GLfloat vp[16],
                      const double eye[3], const double tgt[3], double d, const double key[3], const double fill[3],
                      int with_path)
{
    hs_gl *g = &r->gl;
    const hs_render_style *s = &r->o.style;
    g->Enable(GL_DEPTH_TEST);
    g->DepthFunc(GL_LESS);
    g->DepthMask(GL_TRUE);
    g->Disable(GL_CULL_FACE);
    if (f->wall) {
        double L = fmax(8 * d, 40), cx = tgt[0], cy = tgt[1];
        float q[4][VERT_FLOATS] = {{(float)(cx - L), (float)(cy - L), 0, 0, 0, 1, 1},
                                   {(float)(cx + L), (float)(cy - L), 0, 0, 0, 1, 1},
                                   {(float)(cx - L), (float)(cy + L), 0, 0, 0, 1, 1},
                                   {(float)(cx + L), (float)(cy + L), 0, 0, 0, 1, 1}};
        g->UseProgram(r->prog_wall);
        g->UniformMatrix4fv(r->uw.view_proj, 1, GL_FALSE, vp);
        set_linear(r, r->uw.wall, s->wall);
        set_linear(r, r->uw.grid, s->grid);
        set_linear(r, r->uw.background, s->background);
        set3(r, r->uw.centre, tgt);
        g->Uniform2f(r->uw.fade, (GLfloat)(1.5 * d), (GLfloat)(4.5 * d));
        g->Uniform1f(r->uw.spacing, (GLfloat)s->grid_spacing);
        set3(r, r->uw.key, key);
        g->BindVertexArray(r->wall_vao);
        g->BindBuffer(GL_ARRAY_BUFFER, r->wall_vbo);
        g->BufferData(GL_ARRAY_BUFFER, sizeof q, q, GL_STREAM_DRAW);
        g->DrawArrays(GL_TRIANGLE_STRIP, 0, 4);

        /* shadow: the swimmer flattened onto the wall along the key light, blended once
         * per pixel (stencil) so overlapping parts do not darken twice; nothing but the
         * wall is drawn yet, so it needs no depth test */
        g->UseProgram(r->prog_scene);
        g->UniformMatrix4fv(r->us.view_proj, 1, GL_FALSE, vp);
        set3(r, r->us.key, key);
        g->Uniform1i(r->us.shadow, 1);
        g->Uniform1f(r->us.lift, 0.0f);
        g->Uniform1f(r->us.shadow_alpha, (GLfloat)s->shadow_alpha);
        g->Disable(GL_DEPTH_TEST);
        g->Enable(GL_STENCIL_TEST);
        g->StencilFunc(GL_EQUAL, 0, 0xFF);
        g->StencilOp(GL_KEEP, GL_KEEP, GL_INCR);
        g->Enable(GL_BLEND);
        g->BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        g->BindVertexArray(r->vao);
        draw_range(r, &S->body);
        draw_range(r, &S->mark);
        draw_range(r, &S->flag);
        draw_range(r, &S->hook);
        g->Disable(GL_BLEND);
        g->Disable(GL_STENCIL_TEST);
        g->Enable(GL_DEPTH_TEST);
    }

    g->UseProgram(r->prog_scene);
    g->UniformMatrix4fv(r->us.view_proj, 1, GL_FALSE, vp);
    set3(r, r->us.key, key);
    set3(r, r->us.fill, fill);
    set3(r, r->us.eye, eye);
    g->Uniform1i(r->us.shadow, 0);
    g->BindVertexArray(r->vao);
    const struct {
        const range *q;
        const float *colour;
        float shininess;
    } opaque[7] = {{&P->body, s->body, 24},     {&P->mark, s->body_mark, 24}, {&P->flag, s->flagellum, 64},
                   {&P->hook, s->hook, 48},     {&P->drops, s->drop, 16},     {&P->eb, s->axis_body, 32},
                   {&P->et, s->axis_tail, 32}};
    for (int i = 0; i < 7; i++) {
        if (!with_path && (opaque[i].q == &P->drops || opaque[i].q == &P->eb || opaque[i].q == &P->et))
            continue; /* the path's drop-lines go with it, and the arrows: they would hide the hook */
        set3f(r, r->us.colour, opaque[i].colour);
        g->Uniform1f(r->us.shininess, opaque[i].shininess);
        draw_range(r, opaque[i].q);
    }
    /* the path, translucent where it fades (opts.trail): its depth first, then its colour
     * blended where it is the nearest surface, so that each pixel blends once */
    set3f(r, r->us.colour, s->path);
    g->Uniform1f(r->us.shininess, 16);
    if (with_path && r->o.trail) {
        g->ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        draw_range(r, &P->path);
        g->ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        g->DepthFunc(GL_LEQUAL);
        g->DepthMask(GL_FALSE);
        g->Enable(GL_BLEND);
        g->BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        draw_range(r, &P->path);
        g->Disable(GL_BLEND);
        g->DepthMask(GL_TRUE);
        g->DepthFunc(GL_LESS);
    } else if (with_path) {
        draw_range(r, &P->path);
    }
    g->BindVertexArray(0);
}

/* The close-up of the junction (opts.inset): its rectangle (pixels, x right and y up from
 * the bottom-left corner, as GL's viewport) and its camera, looking the main camera's way
 * at the middle of the hook from close by; 0 when the frame has no hook nor flagellum. */
static int inset_view(const hs_render *r, const hs_render_frame *f, const hs_camera *cam, int box[4],
                      hs_camera *in)
{
    const double *c = f->n_hook > 0 ? f->hook + 3 * (f->n_hook / 2) : f->n_flag > 0 ? f->flag : NULL;
    if (!r->o.inset || !c) return 0;
    double L = 0;
    for (int i = 1; i < f->n_hook; i++) L += hs_v3_dist(f->hook + 3 * i, f->hook + 3 * (i - 1));
    double eye[3], tgt[3], up[3], dir[3];
    hs_render_camera_resolve(cam, f, eye, tgt, up);
    hs_v3_sub(dir, eye, tgt);
    if (hs_v3_normalize(dir) < 1e-12) return 0;
    const int w = (int)lround(0.3 * r->o.width), h = (int)lround(0.75 * w), m = r->o.height / 40 + 2;
    if (w < 32 || h + 2 * m > r->o.height) return 0;
    box[0] = r->o.width - w - m, box[1] = r->o.height - h - m, box[2] = w, box[3] = h;
    /* the region shown: the hook and as much of the body's pole and the flagellum's start */
    const double R = fmax(2.5 * L, 0.6 * f->body_b);
    memset(in, 0, sizeof *in);
    in->mode = HS_CAMERA_FIXED;
    in->fov = fov_of(cam);
    const double d = R / tan(0.5 * fov_of(cam) * M_PI / 180);
    hs_v3_copy(in->target, c);
    hs_v3_copy(in->eye, c);
    hs_v3_axpy(in->eye, d, dir);
    hs_v3_copy(in->up, up);
    return 1;
}

static void fill_rect(uint8_t *rgba, int W, int H, int x, int y, int w, int h, const uint8_t rgb[3])
{
    for (int j = y > 0 ? y : 0; j < y + h && j < H; j++)
        for (int i = x > 0 ? x : 0; i < x + w && i < W; i++) memcpy(rgba + 4 * ((size_t)j * W + i), rgb, 3);
}

/* A scale bar (opts.scale_bar) with its left end at pixel (x, y) (y down from the top):
 * the longest of 0.1, 0.2, 0.5, 1, 2, 5, ... abar that fits in max_px at ppa pixels per
 * abar, labelled with its length (and in um when abar_um > 0) and `extra`. */
static void scale_bar(hs_render *r, uint8_t *rgba, int x, int y, double ppa, int max_px, double abar_um,
                      const char *extra, const uint8_t rgb[3])
{
    if (!r->text || !(ppa > 0)) return;
    double L = 0;
    for (double dec = 0.1; dec <= 1000; dec *= 10)
        for (int k = 0; k < 3; k++) {
            const double v = dec * (k == 0 ? 1 : k == 1 ? 2 : 5);
            if (v * ppa <= max_px) L = v;
        }
    if (!(L > 0)) return;
    const int len = (int)lround(L * ppa), th = r->o.height >= 360 ? 3 : 2, tick = 3 * th;
    fill_rect(rgba, r->o.width, r->o.height, x, y - th, len, th, rgb);
    fill_rect(rgba, r->o.width, r->o.height, x, y - tick, th, tick, rgb);
    fill_rect(rgba, r->o.width, r->o.height, x + len - th, y - tick, th, tick, rgb);
    char label[128];
    int n = snprintf(label, sizeof label, "%g \xc4\x81", L);
    if (abar_um > 0 && n < (int)sizeof label) n += snprintf(label + n, sizeof label - n, " = %.3g \xc2\xb5m", L * abar_um);
    if (extra && n < (int)sizeof label) snprintf(label + n, sizeof label - n, "%s", extra);
    hs_text_draw(r->text, rgba, r->o.width, r->o.height, x + len + tick, y, label, rgb);
}

void hs_render_viridis(double s, float rgb[3])
{
    static const float V[5][3] = {{0.267f, 0.005f, 0.329f}, {0.229f, 0.322f, 0.546f}, {0.128f, 0.567f, 0.551f},
                                  {0.369f, 0.789f, 0.383f}, {0.993f, 0.906f, 0.144f}}; /* plot_map.c's stops */
    s = isfinite(s) ? fmin(1, fmax(0, s)) : 0;
    int k = s >= 1 ? 3 : (int)(4 * s);
    float w = (float)(4 * s - k);
    for (int c = 0; c < 3; c++) rgb[c] = (1 - w) * V[k][c] + w * V[k + 1][c];
}

/* Where value v falls in the frame's flow colour range, 0..1. */
static double flow_scale(const hs_render_frame *f, double v)
{
    double lo = f->flow_lo, hi = f->flow_hi;
    if (f->flow_log) {
        lo = log10(lo), hi = log10(hi), v = v > 0 ? log10(v) : lo;
    }
    return hi > lo ? (v - lo) / (hi - lo) : 1;
}

/* The flow plane's vertices (coloured; NAN values transparent) and triangles. */
static int add_flow(hs_render *r, const hs_render_frame *f)
{
    r->n_flow_idx = 0;
    if (f->flow_nx < 2) return 0;
    const size_t nx = (size_t)f->flow_nx, ny = (size_t)f->flow_ny, nv = nx * ny, ni = 6 * (nx - 1) * (ny - 1);
    if (nv > r->cap_flow_vert) {
        float *v = realloc(r->flow_vert, sizeof *v * VERT_FLOATS * nv);
        if (!v) return 1;
        r->flow_vert = v, r->cap_flow_vert = nv;
    }
    if (ni > r->cap_flow_idx) {
        GLuint *q = realloc(r->flow_idx, sizeof *q * ni);
        if (!q) return 1;
        r->flow_idx = q, r->cap_flow_idx = ni;
    }
    const float alpha = (float)(f->flow_alpha > 0 ? f->flow_alpha : 0.8);
    for (size_t i = 0; i < nv; i++) {
        float *v = r->flow_vert + VERT_FLOATS * i, rgb[3];
        hs_render_viridis(flow_scale(f, f->flow_value[i]), rgb);
        for (int a = 0; a < 3; a++) v[a] = (float)f->flow_pts[3 * i + a], v[3 + a] = rgb[a];
        v[6] = isfinite(f->flow_value[i]) ? alpha : 0;
    }
    /* a masked point: transparent, in its drawn neighbours' mean colour, so that the cells
     * about it fade out towards it rather than towards another colour */
    for (size_t j = 0; j < ny; j++)
        for (size_t i = 0; i < nx; i++) {
            if (isfinite(f->flow_value[j * nx + i])) continue;
            float sum[3] = {0, 0, 0};
            int k = 0;
            for (size_t jj = j ? j - 1 : 0; jj <= j + 1 && jj < ny; jj++)
                for (size_t ii = i ? i - 1 : 0; ii <= i + 1 && ii < nx; ii++) {
                    if (!isfinite(f->flow_value[jj * nx + ii])) continue;
                    for (int a = 0; a < 3; a++) sum[a] += r->flow_vert[VERT_FLOATS * (jj * nx + ii) + 3 + a];
                    k++;
                }
            for (int a = 0; a < 3 && k; a++) r->flow_vert[VERT_FLOATS * (j * nx + i) + 3 + a] = sum[a] / k;
        }
    for (size_t j = 0; j + 1 < ny; j++)
        for (size_t i = 0; i + 1 < nx; i++) {
            const GLuint c[6] = {(GLuint)(j * nx + i), (GLuint)(j * nx + i + 1), (GLuint)((j + 1) * nx + i + 1),
                                 (GLuint)(j * nx + i), (GLuint)((j + 1) * nx + i + 1), (GLuint)((j + 1) * nx + i)};
            for (int k = 0; k < 6; k++) r->flow_idx[r->n_flow_idx++] = c[k];
        }
    return 0;
}

/* The flow plane over the drawn scene: translucent, behind what is in front of it (depth
 * test, no depth writes: one flat layer, each pixel blended once). */
static void draw_flow(hs_render *r, const GLfloat vp[16])
{
    if (!r->n_flow_idx) return;
    hs_gl *g = &r->gl;
    g->UseProgram(r->prog_flow);
    g->UniformMatrix4fv(r->uf_view_proj, 1, GL_FALSE, vp);
    g->BindVertexArray(r->flow_vao);
    g->Enable(GL_DEPTH_TEST);
    g->DepthFunc(GL_LESS);
    g->DepthMask(GL_FALSE);
    g->Enable(GL_BLEND);
    g->BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    g->DrawElements(GL_TRIANGLES, (GLsizei)r->n_flow_idx, GL_UNSIGNED_INT, (const void *)0);
    g->Disable(GL_BLEND);
    g->DepthMask(GL_TRUE);
    g->BindVertexArray(0);
}

/* The flow plane's colour bar at the bottom right: viridis from flow_lo to flow_hi, the two
 * ends' values and the label above it. */
static void flow_bar(hs_render *r, const hs_render_frame *f, uint8_t *rgba, const uint8_t ink[3])
{
    if (!r->text || f->flow_nx < 2 || !f->flow_label) return;
    const int W = r->o.width, H = r->o.height, lh = hs_text_line_height(r->text);
    const int w = W / 4, h = lh / 2 > 6 ? lh / 2 : 6, x = W - w - lh, y = H - lh - h, b = 1;
    fill_rect(rgba, W, H, x - b, y - b, w + 2 * b, h + 2 * b, ink);
    for (int i = 0; i < w; i++) {
        float c[3];
        hs_render_viridis((i + 0.5) / w, c);
        const uint8_t px[3] = {(uint8_t)lroundf(255 * c[0]), (uint8_t)lroundf(255 * c[1]), (uint8_t)lroundf(255 * c[2])};
        fill_rect(rgba, W, H, x + i, y, 1, h, px);
    }
    char lo[32], hi[32];
    snprintf(lo, sizeof lo, "%.2g", f->flow_lo);
    snprintf(hi, sizeof hi, "%.2g", f->flow_hi);
    hs_text_draw(r->text, rgba, W, H, x, y + h + lh * 3 / 4, lo, ink);
    int adv = hs_text_draw(r->text, rgba, W, H, W, H, hi, ink); /* off the image: its width */
    hs_text_draw(r->text, rgba, W, H, x + w - adv, y + h + lh * 3 / 4, hi, ink);
    char lab[160];
    snprintf(lab, sizeof lab, "%s%s", f->flow_label, f->flow_log ? " (log scale)" : "");
    const int la = hs_text_draw(r->text, rgba, W, H, W, H, lab, ink), lx = x + la > W - lh / 2 ? W - lh / 2 - la : x;
    hs_text_draw(r->text, rgba, W, H, lx > 0 ? lx : 0, y - lh / 3, lab, ink); /* kept in the frame */
}

/* Pixels per abar at distance d in a view h pixels high. */
static double pixels_per_abar(double h, double d, double fov) { return 0.5 * h / (d * tan(0.5 * fov * M_PI / 180)); }

hs_status hs_render_draw(hs_render *r, const hs_render_frame *f, const hs_camera *cam, uint8_t *rgba,
                         hs_error *err)
{
    if (!cam) cam = &r->o.camera;
    if (!(f->body_a > 0) || !(f->body_b > 0) || f->n_flag < 0 || f->n_hook < 0 || f->n_path < 0 ||
        f->n_drops < 0 || (f->n_flag > 0 && !f->flag) || (f->n_hook > 0 && !f->hook) ||
        (f->n_path > 0 && !f->path) || (f->n_drops > 0 && !f->drops))
        return hs_error_set(err, HS_EINPUT,
                            "render: bad frame (body semi-axes %g, %g; %d flagellum, %d hook, %d path "
                            "points): expected positive semi-axes and point arrays for the counts",
                            f->body_a, f->body_b, f->n_flag, f->n_hook, f->n_path);
    if (f->flow_nx != 0 &&
        (f->flow_nx < 2 || f->flow_ny < 2 || (double)f->flow_nx * f->flow_ny > 1 << 22 || !f->flow_pts ||
         !f->flow_value || !(f->flow_hi > f->flow_lo) || (f->flow_log && !(f->flow_lo > 0)) || !isfinite(f->flow_hi)))
        return hs_error_set(err, HS_EINPUT,
                            "render: bad flow plane (%d x %d points, range %g to %g%s): expected 2 or more points "
                            "each way, their arrays, and a range lo < hi (lo > 0 on a log scale)",
                            f->flow_nx, f->flow_ny, f->flow_lo, f->flow_hi, f->flow_log ? ", log" : "");
    hs_fp_guard fg;
    hs_gl_fp_enter(&fg);
    hs_status st = hs_gl_context_make_current(r->ctx, err);
    if (st) goto end;
    hs_gl *g = &r->gl;
    const hs_render_style *s = &r->o.style;
    double m[16], eye[3];
    view_proj(r, f, cam, m, eye);
    GLfloat vp[16];
    for (int i = 0; i < 16; i++) vp[i] = (GLfloat)m[i];
    double key[3], fill[3];
    hs_v3_copy(key, KEY);
    hs_v3_normalize(key);
    hs_v3_copy(fill, FILL);
    hs_v3_normalize(fill);

    /* geometry */
    double t0 = now();
    r->n_vert = r->n_idx = 0;
    parts P;
    memset(&P, 0, sizeof P);
    int sides = r->o.tube_sides, thin = sides / 2 > 6 ? sides / 2 : 6;
    /* the path's opacity: 0.15 at its start to 0.75 at x^B, by length (opts.trail) */
    float *alpha = NULL;
    if (r->o.trail && f->n_path > 1) {
        if (!(alpha = malloc(sizeof *alpha * (size_t)f->n_path))) {
            st = hs_error_set(err, HS_ENOMEM, "render: out of memory");
            goto end;
        }
        double total = 0;
        for (int i = 1; i < f->n_path; i++) total += hs_v3_dist(f->path + 3 * i, f->path + 3 * (i - 1));
        double run = 0;
        for (int i = 0; i < f->n_path; i++) {
            if (i > 0) run += hs_v3_dist(f->path + 3 * i, f->path + 3 * (i - 1));
            alpha[i] = (float)(0.15 + 0.6 * (total > 0 ? run / total : 1));
        }
    }
    int bad = add_body(r, f, &P.body, &P.mark) || add_tube(r, f->flag, f->n_flag, f->flag_radius, sides, &P.flag) ||
              add_tube(r, f->hook, f->n_hook, f->hook_radius, sides, &P.hook) ||
              add_tube_faded(r, f->path, alpha, f->n_path, s->path_radius, thin, &P.path);
    free(alpha);
    P.drops.first = r->n_idx;
    for (int i = 0; i < f->n_drops && !bad; i++) {
        const double *p = f->drops + 3 * i;
        double seg[6] = {p[0], p[1], p[2], p[0], p[1], 0}, r2 = 0.5 * s->path_radius;
        range q;
        if (p[2] > 2 * r2) bad = add_tube(r, seg, 2, r2, thin, &q);
    }
    P.drops.count = r->n_idx - P.drops.first;
    bad = bad || add_flow(r, f);
    double ar = 1.25 * s->path_radius;
    bad = bad || add_arrow(r, f->axes_origin, f->axis_body, f->axis_length, ar, thin, &P.eb) ||
          add_arrow(r, f->axes_origin, f->axis_tail, f->axis_length, 1.6 * ar, thin, &P.et); /* thicker: it
                                                   * shows round e^B where they overlap (psi is small) */
    if (bad) {
        st = hs_error_set(err, HS_ENOMEM, "render: out of memory");
        goto end;
    }
    double tgt[3], up[3], e2[3];
    hs_render_camera_resolve(cam, f, e2, tgt, up);
    const double d_main = hs_v3_dist(e2, tgt);
    /* the close-up's view */
    int box[4];
    hs_camera in;
    const int have_inset = inset_view(r, f, cam, box, &in);
    double mi[16], eyei[3];
    if (have_inset) view_proj_aspect(f, &in, (double)box[2] / box[3], 0, mi, eyei);
    /* hidden faces left out: for the shadow as the key light sees the swimmer, for each view
     * as its eye does (opts.no_cull: all drawn) */
    parts S = P, V = P, VI = P;
    if (!r->o.no_cull) {
        const double lb = facing_limit(fmax(2 * M_PI / BODY_MERIDIANS,
                                            fmax(f->body_a / f->body_b, f->body_b / f->body_a) * M_PI / BODY_RINGS));
        const double lt = facing_limit(tube_step(sides)), lp = facing_limit(tube_step(thin));
        const size_t need = 3 * (P.body.count + P.mark.count + P.flag.count + P.hook.count) + P.path.count + P.drops.count;
        if (reserve(r, 0, need)) {
            st = hs_error_set(err, HS_ENOMEM, "render: out of memory");
            goto end;
        }
        const int clear_main = eye_clear(r, f, eye, d_main),
                  clear_inset = have_inset && eye_clear(r, f, eyei, hs_v3_dist(in.eye, in.target));
        for (int v = 0; v < 2 + have_inset; v++) {
            parts *q = v == 0 ? &S : v == 1 ? &V : &VI;
            const double *e = v == 0 ? NULL : v == 1 ? eye : eyei;
            if (v > 0 && !(v == 1 ? clear_main : clear_inset)) continue; /* that view draws all */
            cull_range(r, &P.body, &q->body, e, key, 1, lb);
            cull_range(r, &P.mark, &q->mark, e, key, 1, lb);
            cull_range(r, &P.flag, &q->flag, e, key, 0, lt);
            cull_range(r, &P.hook, &q->hook, e, key, 0, lt);
        }
        if (clear_main) {
            cull_range(r, &P.path, &V.path, eye, NULL, 0, lp);
            cull_range(r, &P.drops, &V.drops, eye, NULL, 0, lp);
        }
    }
    double t1 = now();
    g->BindVertexArray(r->vao);
    g->BindBuffer(GL_ARRAY_BUFFER, r->vbo); /* not part of the VAO's state */
    g->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(r->n_vert * VERT_FLOATS * sizeof(float)), r->vert, GL_STREAM_DRAW);
    g->BufferData(GL_ELEMENT_ARRAY_BUFFER, (GLsizeiptr)(r->n_idx * sizeof(GLuint)), r->idx, GL_STREAM_DRAW);

    g->BindFramebuffer(GL_FRAMEBUFFER, r->fbo_ms);
    g->Viewport(0, 0, r->o.width, r->o.height); /* the context's own buffer is tiny */
    g->ClearColor(s->background[0], s->background[1], s->background[2], 1);
    g->ClearStencil(0);
    g->StencilMask(0xFF);
    g->DepthMask(GL_TRUE);
    g->Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    draw_view(r, f, &V, &S, vp, eye, tgt, d_main, key, fill, 1);
    if (r->n_flow_idx) {
        g->BindBuffer(GL_ARRAY_BUFFER, r->flow_vbo);
        g->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)((size_t)f->flow_nx * f->flow_ny * VERT_FLOATS * sizeof(float)),
                      r->flow_vert, GL_STREAM_DRAW);
        g->BindVertexArray(r->flow_vao);
        g->BufferData(GL_ELEMENT_ARRAY_BUFFER, (GLsizeiptr)(r->n_flow_idx * sizeof(GLuint)), r->flow_idx,
                      GL_STREAM_DRAW);
        g->BindVertexArray(0);
        draw_flow(r, vp);
    }

    /* the close-up, drawn over its corner of the frame */
    if (have_inset) {
        GLfloat vpi[16];
        for (int i = 0; i < 16; i++) vpi[i] = (GLfloat)mi[i];
        g->Enable(GL_SCISSOR_TEST);
        g->Scissor(box[0], box[1], box[2], box[3]);
        g->Viewport(box[0], box[1], box[2], box[3]);
        const float k = 0.12f; /* a lighter background sets the close-up apart */
        g->ClearColor(s->background[0] + k * (1 - s->background[0]), s->background[1] + k * (1 - s->background[1]),
                      s->background[2] + k * (1 - s->background[2]), 1);
        g->Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
        draw_view(r, f, &VI, &S, vpi, eyei, in.target, hs_v3_dist(in.eye, in.target), key, fill, 0); /* no path: it
                                                                                                  * would hide the hook */
        g->Disable(GL_SCISSOR_TEST);
        g->Viewport(0, 0, r->o.width, r->o.height);
    }

    g->Finish(); /* only to time drawing apart from the resolve */
    double t2 = now();
    /* resolve the samples, read back (rows bottom-up) */
    g->BindFramebuffer(GL_READ_FRAMEBUFFER, r->fbo_ms);
    g->BindFramebuffer(GL_DRAW_FRAMEBUFFER, r->fbo_res);
    g->BlitFramebuffer(0, 0, r->o.width, r->o.height, 0, 0, r->o.width, r->o.height, GL_COLOR_BUFFER_BIT,
                       GL_NEAREST);
    g->Finish();
    double t3 = now();
    g->BindFramebuffer(GL_FRAMEBUFFER, r->fbo_res);
    g->PixelStorei(GL_PACK_ALIGNMENT, 1);
    g->ReadPixels(0, 0, r->o.width, r->o.height, GL_RGBA, GL_UNSIGNED_BYTE, r->readback);
    if ((st = gl_check(r, "drawing the frame", err))) goto end;
    size_t row = (size_t)4 * r->o.width;
    for (int y = 0; y < r->o.height; y++)
        memcpy(rgba + row * y, r->readback + row * (r->o.height - 1 - y), row);
    for (size_t i = 3; i < row * r->o.height; i += 4) rgba[i] = 255;
    const float *tc = s->text;
    const uint8_t ink[3] = {(uint8_t)lroundf(255 * tc[0]), (uint8_t)lroundf(255 * tc[1]), (uint8_t)lroundf(255 * tc[2])};
    const int lh = r->text ? hs_text_line_height(r->text) : 0;
    if (have_inset) { /* its frame, top-down rows, and its magnification */
        const int x = box[0], y = r->o.height - box[1] - box[3], w = box[2], h = box[3], b = 2;
        fill_rect(rgba, r->o.width, r->o.height, x - b, y - b, w + 2 * b, b, ink);
        fill_rect(rgba, r->o.width, r->o.height, x - b, y + h, w + 2 * b, b, ink);
        fill_rect(rgba, r->o.width, r->o.height, x - b, y, b, h, ink);
        fill_rect(rgba, r->o.width, r->o.height, x + w, y, b, h, ink);
        if (r->text) {
            char lab[64];
            snprintf(lab, sizeof lab, "junction \xc3\x97%.0f", d_main / hs_v3_dist(in.eye, in.target));
            hs_text_draw(r->text, rgba, r->o.width, r->o.height, x + lh / 2, y + lh, lab, ink);
            if (r->o.scale_bar)
                scale_bar(r, rgba, x + lh / 2, y + h - lh / 2,
                          pixels_per_abar(h, hs_v3_dist(in.eye, in.target), fov_of(&in)), w / 3, f->abar_um, NULL,
                          ink);
        }
    }
    if (r->text && r->o.scale_bar) {
        char extra[64] = "";
        if (f->wall) snprintf(extra, sizeof extra, ";  grid %g \xc4\x81", s->grid_spacing);
        scale_bar(r, rgba, lh / 2, r->o.height - lh / 2, pixels_per_abar(r->o.height, d_main, fov_of(cam)),
                  r->o.width / 6, f->abar_um, extra, ink);
    }
    if (r->text) overlay(r, f, rgba);
    flow_bar(r, f, rgba, ink);
    r->times = (hs_render_times){t1 - t0, t2 - t1, t3 - t2, now() - t3};
end:
    hs_gl_fp_leave(&fg);
    return st;
}

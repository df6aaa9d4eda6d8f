/* movie.c - states to frames: interpolation, the frame's geometry, MP4 and PNG output. */
#include "hookswim/movie.h"

#include "hookswim/flow.h"
#include "hookswim/flow_plane.h"
#include "hookswim/helix.h"
#include "hookswim/png.h"
#include "hookswim/swimmer.h"
#include "hookswim/vec3.h"
#include "hookswim/video.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Points per pitch along the drawn flagellum centreline. */
enum { FLAG_POINTS_PER_PITCH = 48 };
/* The path gets a new point once x^B has moved this far (abar): long runs stay cheap to draw. */
#define PATH_SPACING 0.01
/* orbit camera: degrees of azimuth per second of movie */
#define ORBIT_DEG_PER_SECOND 30.0

struct hs_movie {
    hs_movie_opts o;
    const hs_dynamics *d;
    const hs_swimmer *s;
    hs_render *r;
    hs_video *v;
    hs_camera cam;
    hs_render_frame last;    /* the last frame drawn (its arrays are the buffers above) */
    int have_last;
    int cam_fixed;           /* the fixed/follow camera's view has been taken from a frame */
    char movie_path[4096], part_path[4200]; /* copies: the options' strings are borrowed */
    char still_dir[4096], still_path[4096];
    uint8_t *rgba;
    double *flag, *hook, *hook_body; /* centrelines: lab, lab, body frame */
    int n_flag, n_hook;
    double *path;            /* x^B so far, lab frame */
    int n_path, cap_path;
    double *drops;           /* x^B at the drop-line times up to prev.t, lab frame */
    int n_drops, cap_drops;
    long next_drop;          /* index of the first drop-line time after prev.t */
    hs_movie_sample prev;
    int have_prev;
    int started;             /* the first sample has set the first frame, still, drop-line */
    int cancelled;           /* the last feed stopped for opts.cancel */
    double dt_frame;
    long next_frame, next_still, frames, stills;
    long frame_end;          /* with t_end: the index of the first frame not drawn; else -1 */
    long dir_stills;         /* stills written into still_dir */
    int still_done;
    hs_movie_times times;
    int flow_nx, flow_ny;    /* render.flow: the plane's grid */
    double *flow_pts, *flow_u, *flow_value; /* its points (lab), velocities, speeds (NAN: masked) */
    unsigned char *flow_mask;
    double flow_lo, flow_hi; /* the colour range, set by the first frame with the flow */
};

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* ---- rotations as unit quaternions (w, x, y, z) ----------------------------------- */

static void quat_from_matrix(const double R[9], double q[4])
{
    double tr = R[0] + R[4] + R[8];
    if (tr > 0) {
        double s = 2 * sqrt(1 + tr);
        q[0] = 0.25 * s;
        q[1] = (R[7] - R[5]) / s;
        q[2] = (R[2] - R[6]) / s;
        q[3] = (R[3] - R[1]) / s;
    } else if (R[0] > R[4] && R[0] > R[8]) {
        double s = 2 * sqrt(1 + R[0] - R[4] - R[8]);
        q[0] = (R[7] - R[5]) / s;
        q[1] = 0.25 * s;
        q[2] = (R[1] + R[3]) / s;
        q[3] = (R[2] + R[6]) / s;
    } else if (R[4] > R[8]) {
        double s = 2 * sqrt(1 + R[4] - R[0] - R[8]);
        q[0] = (R[2] - R[6]) / s;
        q[1] = (R[1] + R[3]) / s;
        q[2] = 0.25 * s;
        q[3] = (R[5] + R[7]) / s;
    } else {
        double s = 2 * sqrt(1 + R[8] - R[0] - R[4]);
        q[0] = (R[3] - R[1]) / s;
        q[1] = (R[2] + R[6]) / s;
        q[2] = (R[5] + R[7]) / s;
        q[3] = 0.25 * s;
    }
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int k = 0; k < 4; k++) q[k] /= n;
}

static void matrix_from_quat(const double q[4], double R[9])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0] = 1 - 2 * (y * y + z * z);
    R[1] = 2 * (x * y - w * z);
    R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z);
    R[4] = 1 - 2 * (x * x + z * z);
    R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y);
    R[7] = 2 * (y * z + w * x);
    R[8] = 1 - 2 * (x * x + y * y);
}

static void slerp(const double a[4], const double b_in[4], double s, double q[4])
{
    double b[4], c = 0;
    for (int k = 0; k < 4; k++) c += a[k] * b_in[k];
    double sign = c < 0 ? -1 : 1; /* the shorter way round */
    for (int k = 0; k < 4; k++) b[k] = sign * b_in[k];
    c = fabs(c);
    double wa, wb;
    if (c > 1 - 1e-12) { /* nearly equal: linear, then normalised */
        wa = 1 - s;
        wb = s;
    } else {
        double th = acos(c), sn = sin(th);
        wa = sin((1 - s) * th) / sn;
        wb = sin(s * th) / sn;
    }
    double n = 0;
    for (int k = 0; k < 4; k++) {
        q[k] = wa * a[k] + wb * b[k];
        n += q[k] * q[k];
    }
    n = sqrt(n);
    for (int k = 0; k < 4; k++) q[k] /= n;
}

void hs_movie_interpolate(const hs_movie_sample *a, const hs_movie_sample *b, double t,
                          hs_movie_sample *out)
{
    double span = b->t - a->t;
    double s = span > 0 ? (t - a->t) / span : 1;
    s = fmin(1, fmax(0, s));
    out->t = a->t + s * span;
    for (int k = 0; k < 3; k++) {
        out->x[k] = a->x[k] + s * (b->x[k] - a->x[k]);
        out->h.n[k] = a->h.n[k] + s * (b->h.n[k] - a->h.n[k]);
        out->h.m[k] = a->h.m[k] + s * (b->h.m[k] - a->h.m[k]);
    }
    out->h.phi = a->h.phi + s * (b->h.phi - a->h.phi);
    double qa[4], qb[4], q[4];
    quat_from_matrix(a->Q, qa);
    quat_from_matrix(b->Q, qb);
    slerp(qa, qb, s, q);
    matrix_from_quat(q, out->Q);
}

const char *const hs_movie_columns[HS_MOVIE_COLUMNS] = {"t",    "x",    "y",    "z",  "eB_x", "eB_y",
                                                        "eB_z", "eP_x", "eP_y", "eP_z", "n1", "n2",
                                                        "n3",   "m1",   "m2",   "m3", "phi_H"};

void hs_movie_sample_from_row(const double *r, hs_movie_sample *s)
{
    memset(s, 0, sizeof *s);
    s->t = r[0];
    hs_v3_set(s->x, r[1], r[2], r[3]);
    hs_m3_from_axes(s->Q, r + 4, r + 7);
    hs_v3_set(s->h.n, r[10], r[11], r[12]);
    hs_v3_set(s->h.m, r[13], r[14], r[15]);
    s->h.phi = r[16];
}

/* ---- life cycle -------------------------------------------------------------------- */

/* A frame, still or drop-line index from a double, clamped so that every value converts
 * (indices that large are refused by the bounds before they matter). */
static long to_index(double x)
{
    x = fmax(-0x1p62, fmin(0x1p62, x)); /* NaN: the other argument */
    return (long)x;
}

/* The first index k with k step at or after t (eps: the tolerance in steps). */
static double first_index(double t, double step, double eps) { return ceil(t / step - eps); }

/* The time of the first frame and still: the stream's start, or frames_from after it. */
static double frames_t0(const hs_movie_opts *o) { return o->frames_from > o->t_start ? o->frames_from : o->t_start; }

long hs_movie_frame_total(const hs_movie_opts *o, double t)
{
    if (!(o->time_per_second > 0)) return 0;
    double dtf = o->time_per_second / (o->fps > 0 ? o->fps : 30);
    double end = o->t_end > 0 ? ceil(o->t_end / dtf - 1e-6) : floor(t / dtf + 1e-6) + 1;
    double n = end - first_index(frames_t0(o), dtf, 1e-6);
    if (!(n > 0)) return 0;
    return n < (double)LONG_MAX ? (long)n : LONG_MAX;
}

/* With t_end: the counts the options imply against the bounds, and at least one frame. */
static hs_status check_counts(const hs_movie_opts *o, hs_error *err)
{
    double t1 = o->t_end, t0 = frames_t0(o), span = t1 - t0, all = t1 - o->t_start;
    if (!(t1 > 0)) return HS_OK; /* an open stream: hs_movie_feed counts */
    if (!(span >= 0))
        return hs_error_set(err, HS_EINPUT, "movie: the frames' start t = %g after t_end = %g", t0, t1);
    if (o->movie_path) {
        int fps = o->fps > 0 ? o->fps : 30;
        double dtf = o->time_per_second / fps, n = span / dtf;
        if (!(n <= HS_MOVIE_MAX_FRAMES))
            return hs_error_set(err, HS_EINPUT,
                                "movie: %.3g frames (%g tau from t = %g to %g at render.time_per_second = %g tau "
                                "per second of movie, %d fps): a movie has at most %ld frames; a larger "
                                "render.time_per_second (at least %.3g) or a lower render.fps",
                                n, span, t0, t1, o->time_per_second, fps, HS_MOVIE_MAX_FRAMES,
                                span * fps / HS_MOVIE_MAX_FRAMES);
        double frames = ceil(t1 / dtf - 1e-6) - first_index(t0, dtf, 1e-6);
        if (span < dtf * (1 - 1e-9) || !(frames >= 1))
            return hs_error_set(err, HS_EINPUT,
                                "movie: %g tau to show (t = %g to %g) is less than one frame interval, %.4g tau "
                                "(render.time_per_second = %g / render.fps = %d): %s, no movie; a smaller "
                                "render.time_per_second (at most %.3g) or a longer span",
                                span, t0, t1, dtf, o->time_per_second, fps,
                                frames >= 1 ? "a single frame" : "not one frame falls in it", span * fps);
    }
    if (o->still_dir && !(span / o->png_every + 1 <= HS_MOVIE_MAX_STILLS))
        return hs_error_set(err, HS_EINPUT,
                            "movie: %.3g stills (t = %g to %g every render.png_every = %g tau): a run writes at "
                            "most %ld stills; a larger render.png_every (at least %.3g)",
                            span / o->png_every + 1, t0, t1, o->png_every, HS_MOVIE_MAX_STILLS,
                            span / (HS_MOVIE_MAX_STILLS - 1));
    if (o->wall && o->drop_every > 0 && !(all / o->drop_every + 1 <= HS_MOVIE_MAX_DROPS))
        return hs_error_set(err, HS_EINPUT,
                            "movie: %.3g drop-lines (t = %g to %g every render.drop_every = %g tau): a movie "
                            "draws at most %ld drop-lines; a larger render.drop_every (at least %.3g)",
                            all / o->drop_every + 1, o->t_start, t1, o->drop_every, HS_MOVIE_MAX_DROPS,
                            all / (HS_MOVIE_MAX_DROPS - 1));
    return HS_OK;
}

hs_status hs_movie_create(const hs_movie_opts *o, const hs_dynamics *d, hs_movie **out,
                          hs_error *err)
{
    *out = NULL;
    if (o->width <= 0 || o->height <= 0 || o->width % 2 || o->height % 2)
        return hs_error_set(err, HS_EINPUT, "movie: size %dx%d: expected positive even numbers", o->width,
                            o->height);
    if (o->movie_path && !(o->time_per_second > 0))
        return hs_error_set(err, HS_EINPUT, "movie: time_per_second = %g: expected > 0", o->time_per_second);
    if (o->still_dir && !(o->png_every > 0))
        return hs_error_set(err, HS_EINPUT, "movie: png_every = %g: expected > 0", o->png_every);
    if (!(o->drop_every >= 0) || !isfinite(o->t_start) || !isfinite(o->t_end) || !isfinite(o->frames_from))
        return hs_error_set(err, HS_EINPUT, "movie: drop_every = %g, t_start = %g, t_end = %g, frames_from = %g: "
                            "expected finite, drop_every >= 0", o->drop_every, o->t_start, o->t_end, o->frames_from);
    hs_status st = check_counts(o, err);
    if (st) return st;
    hs_movie *m = calloc(1, sizeof *m);
    if (!m) return hs_error_set(err, HS_ENOMEM, "movie: out of memory");
    m->o = *o;
    if (o->still_dir) {
        snprintf(m->still_dir, sizeof m->still_dir, "%s", o->still_dir);
        m->o.still_dir = m->still_dir;
    }
    if (o->still_path) {
        snprintf(m->still_path, sizeof m->still_path, "%s", o->still_path);
        m->o.still_path = m->still_path;
    }
    m->o.movie_path = NULL; /* m->movie_path from here on */
    m->o.style = NULL;      /* copied into the renderer's options below */
    if (!o->wall) m->o.drop_every = 0; /* drop-lines go down to the wall */
    if (m->o.fps <= 0) m->o.fps = 30;
    m->d = d;
    m->s = hs_dynamics_swimmer(d);
    m->dt_frame = m->o.time_per_second / m->o.fps;
    m->frame_end = o->t_end > 0 && o->movie_path ? to_index(ceil(o->t_end / m->dt_frame - 1e-6)) : -1;
    const hs_helix *hx = &m->s->helix;
    m->n_flag = (int)ceil(hx->z_end / hx->pitch * FLAG_POINTS_PER_PITCH) + 1;
    if (m->n_flag < 2) m->n_flag = 2;
    m->n_hook = hs_dynamics_hook_steps(d) + 1;
    m->rgba = malloc((size_t)4 * o->width * o->height);
    m->flag = malloc(sizeof(double) * 3 * (size_t)m->n_flag);
    m->hook = malloc(sizeof(double) * 3 * (size_t)m->n_hook);
    m->hook_body = malloc(sizeof(double) * 3 * (size_t)m->n_hook);
    m->cap_path = 1024;
    m->path = malloc(sizeof(double) * 3 * (size_t)m->cap_path);
    if (o->flow) {
        if ((o->flow != HS_MOVIE_FLOW_PLANE && (o->flow != HS_MOVIE_FLOW_WALL || !o->wall)) || !o->flow_dynamics ||
            o->flow_resolution < 0 ||
            o->flow_resolution > 1024 || (o->flow_resolution > 0 && o->flow_resolution < 4)) {
            st = hs_error_set(err, HS_EINPUT, "movie: flow = %d, flow_resolution = %d%s: expected the plane (1), or "
                              "above a wall the wall (2), with the full dynamics, 4 to 1024 points", o->flow, o->flow_resolution,
                              o->flow_dynamics ? "" : ", no dynamics");
            goto fail;
        }
        m->flow_nx = o->flow_resolution > 0 ? o->flow_resolution : 64;
        m->flow_ny = m->flow_nx / 2;
        size_t n = (size_t)m->flow_nx * m->flow_ny;
        m->flow_pts = malloc(sizeof(double) * 3 * n);
        m->flow_u = malloc(sizeof(double) * 3 * n);
        m->flow_value = malloc(sizeof(double) * n);
        m->flow_mask = malloc(n);
        if (!m->flow_pts || !m->flow_u || !m->flow_value || !m->flow_mask) {
            st = hs_error_set(err, HS_ENOMEM, "movie: out of memory for the flow plane");
            goto fail;
        }
    }
    if (!m->rgba || !m->flag || !m->hook || !m->hook_body || !m->path) {
        st = hs_error_set(err, HS_ENOMEM, "movie: out of memory for %dx%d frames", o->width, o->height);
        goto fail;
    }
    hs_render_opts ro = hs_render_opts_default(o->width, o->height);
    if (o->style) ro.style = *o->style;
    if (o->samples > 0) ro.samples = o->samples;
    ro.gl = o->gl;
    if (!o->overlay) ro.font = ""; /* no overlay */
    ro.trail = !o->no_trail;
    ro.inset = !o->no_inset;
    ro.scale_bar = !o->no_scale_bar;
    ro.camera.mode = o->camera == HS_CAMERA_FIXED ? HS_CAMERA_FOLLOW : o->camera;
    if (o->camera == HS_CAMERA_ORBIT && m->o.time_per_second > 0)
        ro.camera.orbit_rate = ORBIT_DEG_PER_SECOND / m->o.time_per_second;
    if (o->view) {
        ro.camera = *o->view;
        m->cam_fixed = 1; /* nothing to fit at the first frame */
    }
    m->cam = ro.camera;
    if ((st = hs_render_create(&ro, &m->r, err))) goto fail;
    if (o->movie_path) {
        snprintf(m->movie_path, sizeof m->movie_path, "%s", o->movie_path);
        snprintf(m->part_path, sizeof m->part_path, "%s.part", o->movie_path);
        /* encoded on the video's thread while the next frame is drawn */
        hs_video_opts vo = {.width = o->width, .height = o->height, .fps = m->o.fps, .async = 1};
        if ((st = hs_video_open(m->part_path, &vo, &m->v, err))) goto fail;
    }
    *out = m;
    return HS_OK;
fail:
    hs_movie_close(m, 0, NULL);
    return st;
}

hs_status hs_movie_close(hs_movie *m, int keep, hs_error *err)
{
    if (!m) return HS_OK;
    hs_status st = HS_OK;
    if (m->v) {
        double t0 = now();
        st = hs_video_close(m->v, err);
        m->times.encode += now() - t0;
        if (!st && keep) {
            if (rename(m->part_path, m->movie_path))
                st = hs_error_set(err, HS_EIO, "%s: cannot rename onto %s: %s", m->part_path, m->movie_path,
                                  strerror(errno));
        } else {
            remove(m->part_path);
        }
    }
    hs_render_free(m->r);
    free(m->rgba);
    free(m->flag);
    free(m->hook);
    free(m->hook_body);
    free(m->path);
    free(m->drops);
    free(m->flow_pts);
    free(m->flow_u);
    free(m->flow_value);
    free(m->flow_mask);
    free(m);
    return st;
}

long hs_movie_frames(const hs_movie *m) { return m->frames; }
int hs_movie_cancelled(const hs_movie *m) { return m->cancelled; }
long hs_movie_stills(const hs_movie *m) { return m->stills; }
const double *hs_movie_drop_points(const hs_movie *m, int *n)
{
    *n = m->n_drops;
    return m->drops;
}

hs_movie_times hs_movie_timings(const hs_movie *m) { return m->times; }
const char *hs_movie_codec(const hs_movie *m) { return m->v ? hs_video_codec(m->v) : ""; }

/* ---- frames ------------------------------------------------------------------------ */

/* lab = Q p + x^B */
static void to_lab(const hs_movie_sample *s, const double p[3], double out[3])
{
    hs_m3_apply(out, s->Q, p);
    hs_v3_add(out, out, s->x);
}

static hs_status add_path_point(hs_movie *m, const double x[3], hs_error *err)
{
    if (m->n_path && hs_v3_dist(m->path + 3 * (m->n_path - 1), x) < PATH_SPACING) return HS_OK;
    if (m->n_path + 2 > m->cap_path) { /* room for this point and a frame's current one */
        int cap = 2 * m->cap_path;
        double *p = realloc(m->path, sizeof(double) * 3 * (size_t)cap);
        if (!p) return hs_error_set(err, HS_ENOMEM, "movie: out of memory for the path");
        m->path = p;
        m->cap_path = cap;
    }
    hs_v3_copy(m->path + 3 * m->n_path++, x);
    return HS_OK;
}

/* Room for n more drop-line points. */
static hs_status reserve_drops(hs_movie *m, int n, hs_error *err)
{
    if (m->n_drops + n <= m->cap_drops) return HS_OK;
    int cap = 2 * (m->n_drops + n) + 16;
    double *p = realloc(m->drops, sizeof(double) * 3 * (size_t)cap);
    if (!p) return hs_error_set(err, HS_ENOMEM, "movie: out of memory for the drop-lines");
    m->drops = p;
    m->cap_drops = cap;
    return HS_OK;
}

/* Puts x^B at the drop-line times from m->next_drop up to t (between a and b, linear)
 * after the m->n_drops kept points; *out: how many. */
static hs_status drops_until(hs_movie *m, const hs_movie_sample *a, const hs_movie_sample *b, double t, int *out,
                             hs_error *err)
{
    *out = 0;
    if (!(m->o.drop_every > 0)) return HS_OK;
    double de = m->o.drop_every;
    double nd = floor(t / de + 1e-9) - (double)m->next_drop + 1; /* in double: no overflow */
    if (!(nd > 0)) return HS_OK;
    if (nd > HS_MOVIE_MAX_DROPS - m->n_drops)
        return hs_error_set(err, HS_EINPUT, "movie: more than %ld drop-lines (every %g tau to t = %g): a larger "
                            "render.drop_every", HS_MOVIE_MAX_DROPS, de, t);
    int n = (int)nd;
    hs_status st = reserve_drops(m, n, err);
    if (st) return st;
    for (int i = 0; i < n; i++) {
        double td = (m->next_drop + i) * de, s = b->t > a->t ? (td - a->t) / (b->t - a->t) : 1;
        s = fmin(1, fmax(0, s));
        double *p = m->drops + 3 * (m->n_drops + i);
        for (int k = 0; k < 3; k++) p[k] = a->x[k] + s * (b->x[k] - a->x[k]);
    }
    *out = n;
    return HS_OK;
}

/* The flow speed of state s on its symmetry plane into the frame (render.flow = plane). */
static hs_status flow_plane(hs_movie *m, const hs_movie_sample *s, const hs_hook_pose *pose, hs_render_frame *f,
                            hs_error *err)
{
    double t0 = now();
    hs_flow *fl = NULL;
    hs_status st = hs_flow_of_state(m->o.flow_dynamics, &s->h, s->x, s->Q, &fl, NULL, err);
    if (st == HS_EWALL) { /* a frame at the collision, a node on the wall: drawn without the flow */
        m->times.flow_skipped++;
        return HS_OK;
    }
    if (st) return st;
    hs_flow_plane pl;
    const int at_wall = m->o.flow == HS_MOVIE_FLOW_WALL;
    hs_flow_plane_make(at_wall ? HS_FLOW_PLANE_HORIZONTAL : HS_FLOW_PLANE_SYMMETRY, s, hs_flow_mesh(fl), pose,
                       HS_MOVIE_FLOW_WALL_HEIGHT, m->o.wall, &pl);
    const int n = m->flow_nx * m->flow_ny;
    hs_flow_plane_points(&pl, m->flow_nx, m->flow_ny, 1, m->flow_pts);
    double t1 = now();
    st = hs_flow_eval(fl, n, m->flow_pts, m->flow_u, m->flow_mask, err);
    hs_flow_free(fl);
    m->times.flow_solve += t1 - t0;
    m->times.flow_eval += now() - t1;
    if (st) return st;
    double vmax = 0;
    for (int i = 0; i < n; i++) {
        m->flow_value[i] = m->flow_mask[i] == HS_FLOW_FLUID ? hs_v3_norm(m->flow_u + 3 * i) : NAN;
        if (m->flow_mask[i] == HS_FLOW_FLUID) vmax = fmax(vmax, m->flow_value[i]);
    }
    if (!(m->flow_hi > 0) && vmax > 0) { /* the first frame's range, kept */
        m->flow_hi = vmax;
        m->flow_lo = 1e-3 * vmax;
    }
    m->times.flow_frames++;
    if (!(m->flow_hi > 0)) return HS_OK; /* no flow yet (a swimmer at rest): no plane */
    f->flow_pts = m->flow_pts, f->flow_value = m->flow_value; /* the grid, */
    f->flow_nx = m->flow_nx, f->flow_ny = m->flow_ny;
    f->flow_lo = m->flow_lo, f->flow_hi = m->flow_hi, f->flow_log = 1; /* its colours */
    f->flow_label = at_wall ? "|u| at z = 0.05 \xc4\x81 (\xc4\x81/\xcf\x84\xcc\x84)"
                            : "|u| (\xc4\x81/\xcf\x84\xcc\x84)";
    return HS_OK;
}

/* Draws state s into m->rgba. */
static hs_status draw(hs_movie *m, const hs_movie_sample *s, hs_error *err)
{
    double t0 = now();
    hs_hook_pose pose;
    hs_status st = hs_dynamics_pose(m->d, &s->h, &pose, m->hook_body, err);
    if (st) return st;
    for (int j = 0; j < m->n_hook; j++) to_lab(s, m->hook_body + 3 * j, m->hook + 3 * j);
    const hs_helix *hx = &m->s->helix;
    for (int i = 0; i < m->n_flag; i++) {
        double c[3], b[3];
        hs_helix_eval(hx, hx->z_end * i / (m->n_flag - 1), c, NULL, NULL);
        hs_m3_apply(b, pose.R, c); /* flagellum frame -> body frame */
        hs_v3_add(b, b, pose.t);
        to_lab(s, b, m->flag + 3 * i);
    }
    hs_render_frame f = {0};
    const double centre[3] = {-m->s->a, 0, 0};
    to_lab(s, centre, f.body_centre);
    f.body_a = m->s->a;
    f.body_b = m->s->b;
    memcpy(f.body_R, s->Q, sizeof f.body_R);
    f.flag = m->flag;
    f.n_flag = m->n_flag;
    f.flag_radius = m->s->p.flag_radius;
    f.hook = m->hook;
    f.n_hook = m->n_hook;
    f.hook_radius = m->s->p.flag_radius;
    if (m->o.path) { /* the path so far, ending at the current x^B */
        hs_v3_copy(m->path + 3 * m->n_path, s->x);
        f.path = m->path;
        f.n_path = m->n_path + 1;
    }
    f.wall = m->o.wall;
    if (m->o.drop_every > 0) { /* the kept drop-lines and those since the last sample */
        int n;
        if ((st = drops_until(m, m->have_prev ? &m->prev : s, s, s->t, &n, err))) return st;
        f.drops = m->drops;
        f.n_drops = m->n_drops + n;
    }
    if (m->o.axes) {
        hs_v3_copy(f.axes_origin, s->x);
        const double x1[3] = {1, 0, 0};
        double eT[3];
        hs_m3_apply(eT, pose.R, x1); /* the helix axis, body frame */
        hs_m3_apply(f.axis_tail, s->Q, eT);
        hs_m3_apply(f.axis_body, s->Q, x1);
        f.axis_length = hx->z_end; /* as long as the helix: psi shows at the tips */
    }
    f.time = s->t;
    /* the rigid hook has no k^H (NAN: not shown) */
    f.hook_stiffness = m->s->p.hook_model == HS_HOOK_RIGID ? NAN : hs_dynamics_hook_stiffness(m->d);
    f.psi = pose.psi;
    f.height = m->o.wall ? s->x[2] : NAN; /* NAN: unbounded fluid */
    f.abar_um = m->o.abar_um;
    if (m->o.flow && (st = flow_plane(m, s, &pose, &f, err))) return st;
    if (!m->cam_fixed) {
        /* the first frame sets the distance (no zoom pumping as the flagellum turns), and
         * for the fixed camera the whole view */
        double eye[3], target[3], up[3];
        hs_render_camera_resolve(&m->cam, &f, eye, target, up);
        if (m->o.camera == HS_CAMERA_FIXED) {
            m->cam.mode = HS_CAMERA_FIXED;
            hs_v3_copy(m->cam.eye, eye);
            hs_v3_copy(m->cam.target, target);
            hs_v3_copy(m->cam.up, up);
        } else if (m->cam.distance <= 0) {
            m->cam.distance = hs_v3_dist(eye, target);
        }
        m->cam_fixed = 1;
    }
    st = hs_render_draw(m->r, &f, &m->cam, m->rgba, err);
    m->last = f;
    m->have_last = !st;
    m->times.draw += now() - t0;
    return st;
}

static hs_status write_png(hs_movie *m, const char *path, hs_error *err)
{
    double t0 = now();
    hs_status st = hs_png_write(path, m->rgba, m->o.width, m->o.height, 4, 0, 6, err);
    m->times.png += now() - t0;
    if (!st) m->stills++;
    return st;
}

/* Has opts.cancel asked to stop?  Then the feed returns at once (HS_OK). */
static int cancel_now(hs_movie *m)
{
    if (m->o.cancel && *m->o.cancel) m->cancelled = 1;
    return m->cancelled;
}

/* Every frame and still due in (prev.t, s.t], or at s.t for the first sample. */
hs_status hs_movie_feed(hs_movie *m, const hs_movie_sample *s, hs_error *err)
{
    const hs_movie_sample *a = m->have_prev ? &m->prev : s;
    hs_movie_sample cur;
    hs_status st;
    m->cancelled = 0;
    if (!m->started) { /* a stream starting after t = 0 starts with the frames due then */
        double eps = 1e-6;
        double tf = fmax(s->t, m->o.frames_from); /* a window of the stream: frames from frames_from */
        if (m->v) m->next_frame = to_index(first_index(tf, m->dt_frame, eps));
        if (m->o.still_dir) m->next_still = to_index(first_index(tf, m->o.png_every, eps));
        if (m->o.drop_every > 0) m->next_drop = to_index(first_index(s->t, m->o.drop_every, 1e-9));
        m->started = 1;
    }
    if (m->v) {
        for (;;) {
            double tf = m->next_frame * m->dt_frame;
            if (tf > s->t + 1e-6 * m->dt_frame || (m->frame_end >= 0 && m->next_frame >= m->frame_end)) break;
            if (cancel_now(m)) return HS_OK;
            if (m->frames >= HS_MOVIE_MAX_FRAMES) /* an open stream: create could not count */
                return hs_error_set(err, HS_EINPUT, "movie: more than %ld frames (t = %g at %g tau per frame): "
                                    "a larger render.time_per_second", HS_MOVIE_MAX_FRAMES, tf, m->dt_frame);
            hs_movie_interpolate(a, s, tf, &cur);
            cur.t = tf;
            if ((st = draw(m, &cur, err))) return st;
            double t0 = now();
            st = hs_video_push(m->v, m->rgba, 0, err);
            m->times.encode += now() - t0;
            if (st) return st;
            m->frames++;
            m->next_frame++;
        }
    }
    if (m->o.still_dir) {
        for (;;) {
            double ts = m->next_still * m->o.png_every;
            if (ts > s->t + 1e-6 * m->o.png_every) break;
            if (m->o.t_end > 0 && ts > m->o.t_end + 1e-6 * m->o.png_every) break; /* the window's end */
            if (cancel_now(m)) return HS_OK;
            if (m->dir_stills >= HS_MOVIE_MAX_STILLS)
                return hs_error_set(err, HS_EINPUT, "movie: more than %ld stills (t = %g every %g tau): a larger "
                                    "render.png_every", HS_MOVIE_MAX_STILLS, ts, m->o.png_every);
            hs_movie_interpolate(a, s, ts, &cur);
            cur.t = ts;
            char path[4200];
            snprintf(path, sizeof path, "%s/still_%05ld.png", m->o.still_dir, m->next_still);
            if ((st = draw(m, &cur, err)) || (st = write_png(m, path, err))) return st;
            m->dir_stills++;
            m->next_still++;
        }
    }
    if (m->o.still_path && !m->still_done && m->o.still_time <= s->t + 1e-9 * fmax(1, fabs(s->t))) {
        if (cancel_now(m)) return HS_OK;
        hs_movie_interpolate(a, s, m->o.still_time, &cur);
        cur.t = m->o.still_time;
        if ((st = draw(m, &cur, err)) || (st = write_png(m, m->o.still_path, err))) return st;
        m->still_done = 1;
    }
    if ((st = add_path_point(m, s->x, err))) return st;
    if (m->o.drop_every > 0) {
        int n;
        if ((st = drops_until(m, a, s, s->t, &n, err))) return st;
        m->n_drops += n;
        m->next_drop += n;
    }
    m->prev = *s;
    m->have_prev = 1;
    return HS_OK;
}

int hs_movie_project(const hs_movie *m, const double p[3], int inset, double px[2])
{
    if (!m->have_last) return 0;
    return inset ? hs_render_project_inset(m->r, &m->last, &m->cam, p, px)
                 : hs_render_project(m->r, &m->last, &m->cam, p, px);
}

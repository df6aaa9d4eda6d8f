/* flow.c - the single layer of the surface tractions evaluated at points in the fluid. */
#include "hookswim/flow.h"

#include "hookswim/greens.h"
#include "hookswim/parallel.h"
#include "hookswim/swimmer.h"
#include "hookswim/vec3.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* One element: layer.h's, and its far rules' points contracted with q (the weight times
 * the Jacobian times the interpolated q, one 3-vector per point). */
typedef struct flow_elem {
    hs_layer_elem E;
    double q7[3][16], q16[3][16];
    double q[18]; /* q at its six nodes */
} flow_elem;

enum { SOLID_SPHEROID, SOLID_TUBE };
typedef struct solid {
    int kind;
    double c[3], axis[3], a, b; /* spheroid */
    double *line;               /* tube: n points, chunks of CHUNK segments in balls */
    int n;
    double radius;
    double *ball; /* per chunk: centre (3), radius */
    double sag;   /* how far the polyline may lie from the smooth curve it samples */
    double lo[3], hi[3]; /* bounding box, the radius included */
} solid;

enum { CHUNK = 16, POINTS_PER_TASK = 16 };
#define ON_SURFACE 1e-9 /* relative: within it of a solid's surface counts as outside */

struct hs_flow {
    hs_mesh m;
    double *q;
    int wall;
    hs_layer_opts lo;
    flow_elem *el;
    solid *solids;
    int n_solids;
};

void hs_flow_free(hs_flow *f)
{
    if (!f) return;
    hs_mesh_clear(&f->m);
    free(f->q);
    free(f->el);
    for (int k = 0; k < f->n_solids; k++) {
        free(f->solids[k].line);
        free(f->solids[k].ball);
    }
    free(f->solids);
    free(f);
}

const hs_mesh *hs_flow_mesh(const hs_flow *f) { return &f->m; }
const double *hs_flow_tractions(const hs_flow *f) { return f->q; }

static void contract(const double (*w)[16], const double *q, int n, double out[3][16])
{
    for (int p = 0; p < 16; p++)
        for (int a = 0; a < 3; a++) {
            double v = 0;
            if (p < n)
                for (int k = 0; k < 6; k++) v += w[k][p] * q[3 * k + a];
            out[a][p] = v;
        }
}

static void init_elem(void *ctx, int e, int w)
{
    (void)w;
    hs_flow *f = ctx;
    flow_elem *fe = &f->el[e];
    hs_elem_geom g;
    hs_mesh_elem_geom(&f->m, e, &g);
    hs_layer_elem_init(&fe->E, &g);
    for (int k = 0; k < 6; k++) hs_v3_copy(fe->q + 3 * k, f->q + 3 * f->m.elem[6 * e + k]);
    contract((const double (*)[16])fe->E.w7, fe->q, 8, fe->q7);
    contract((const double (*)[16])fe->E.w16, fe->q, 16, fe->q16);
}

hs_status hs_flow_create(const hs_mesh *m, const double *q, int wall, const hs_layer_opts *lo,
                         hs_flow **out, hs_error *err)
{
    *out = NULL;
    if (wall)
        for (int i = 0; i < m->n_nodes; i++)
            if (!(m->x[3 * i + 2] > 0))
                return hs_error_set(err, HS_EWALL, "flow: node %d is at z = %g, on or below the wall",
                                    i, m->x[3 * i + 2]);
    hs_flow *f = calloc(1, sizeof *f);
    if (!f) return hs_error_set(err, HS_ENOMEM, "flow: out of memory");
    f->wall = wall != 0;
    f->lo = lo ? *lo : hs_layer_opts_default();
    hs_status st = hs_mesh_append(&f->m, m, err);
    if (st) {
        hs_flow_free(f);
        return st;
    }
    f->q = malloc(sizeof(double) * 3 * ((size_t)m->n_nodes + 1));
    f->el = malloc(sizeof *f->el * ((size_t)m->n_elems + 1));
    if (!f->q || !f->el) {
        hs_flow_free(f);
        return hs_error_set(err, HS_ENOMEM, "flow: out of memory for %d elements", m->n_elems);
    }
    memcpy(f->q, q, sizeof(double) * 3 * (size_t)m->n_nodes);
    hs_parallel_for(m->n_elems, hs_parallel_threads(), init_elem, f);
    *out = f;
    return HS_OK;
}

/* ---- solids --------------------------------------------------------------------- */

static solid *new_solid(hs_flow *f, hs_error *err)
{
    solid *s = realloc(f->solids, sizeof *s * ((size_t)f->n_solids + 1));
    if (!s) {
        hs_error_set(err, HS_ENOMEM, "flow: out of memory");
        return NULL;
    }
    f->solids = s;
    s += f->n_solids;
    memset(s, 0, sizeof *s);
    return s;
}

hs_status hs_flow_add_spheroid(hs_flow *f, const double c[3], const double axis[3], double a,
                               double b, hs_error *err)
{
    double n = hs_v3_norm(axis);
    if (!(a > 0) || !(b > 0) || !(n > 0))
        return hs_error_set(err, HS_EINPUT, "flow: spheroid with semi-axes %g, %g and axis length %g",
                            a, b, n);
    solid *s = new_solid(f, err);
    if (!s) return HS_ENOMEM;
    s->kind = SOLID_SPHEROID;
    hs_v3_copy(s->c, c);
    hs_v3_scale(s->axis, 1 / n, axis);
    s->a = a;
    s->b = b;
    for (int k = 0; k < 3; k++) {
        s->lo[k] = c[k] - fmax(a, b);
        s->hi[k] = c[k] + fmax(a, b);
    }
    f->n_solids++;
    return HS_OK;
}

hs_status hs_flow_add_tube(hs_flow *f, const double *line, int n, double radius, hs_error *err)
{
    if (n < 2 || !(radius > 0))
        return hs_error_set(err, HS_EINPUT, "flow: tube of %d points and radius %g (needs >= 2, > 0)",
                            n, radius);
    solid *s = new_solid(f, err);
    if (!s) return HS_ENOMEM;
    const int chunks = (n - 2) / CHUNK + 1;
    s->line = malloc(sizeof(double) * 3 * (size_t)n);
    s->ball = malloc(sizeof(double) * 4 * (size_t)chunks);
    if (!s->line || !s->ball) {
        free(s->line);
        free(s->ball);
        return hs_error_set(err, HS_ENOMEM, "flow: out of memory for a tube of %d points", n);
    }
    memcpy(s->line, line, sizeof(double) * 3 * (size_t)n);
    s->kind = SOLID_TUBE;
    s->n = n;
    s->radius = radius;
    for (int k = 0; k < 3; k++) s->lo[k] = s->hi[k] = line[k];
    for (int i = 0; i < n; i++)
        for (int k = 0; k < 3; k++) {
            s->lo[k] = fmin(s->lo[k], line[3 * i + k]);
            s->hi[k] = fmax(s->hi[k], line[3 * i + k]);
        }
    for (int k = 0; k < 3; k++) {
        s->lo[k] -= radius;
        s->hi[k] += radius;
    }
    /* chunk j: segments CHUNK j .. CHUNK (j + 1) - 1, in the ball about their points'
     * mean that holds them all */
    for (int j = 0; j < chunks; j++) {
        int i0 = CHUNK * j, i1 = i0 + CHUNK < n - 1 ? i0 + CHUNK : n - 1;
        double *B = s->ball + 4 * j;
        hs_v3_set(B, 0, 0, 0);
        for (int i = i0; i <= i1; i++) hs_v3_axpy(B, 1.0 / (i1 - i0 + 1), line + 3 * i);
        B[3] = 0;
        for (int i = i0; i <= i1; i++) B[3] = fmax(B[3], hs_v3_dist(B, line + 3 * i));
    }
    /* a chord of length l turning by theta from the next lies within l theta / 8 of a
     * smooth curve through its ends; twice that is kept, so that the surface of the
     * sampled tube (its mesh's nodes) counts as outside */
    for (int i = 1; i + 1 < n; i++) {
        double d0[3], d1[3];
        hs_v3_sub(d0, line + 3 * i, line + 3 * i - 3);
        hs_v3_sub(d1, line + 3 * i + 3, line + 3 * i);
        double l = fmax(hs_v3_norm(d0), hs_v3_norm(d1)), c = hs_v3_dot(d0, d1) / (hs_v3_norm(d0) * hs_v3_norm(d1));
        double theta = acos(fmax(-1.0, fmin(1.0, c)));
        if (isfinite(theta)) s->sag = fmax(s->sag, l * theta / 4);
    }
    f->n_solids++;
    return HS_OK;
}

/* Squared distance from x to the segment p0 p1. */
static double seg_dist2(const double x[3], const double p0[3], const double p1[3])
{
    double d[3], v[3];
    hs_v3_sub(d, p1, p0);
    hs_v3_sub(v, x, p0);
    double dd = hs_v3_dot(d, d), t = dd > 0 ? hs_v3_dot(v, d) / dd : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    hs_v3_axpy(v, -t, d);
    return hs_v3_dot(v, v);
}

static int inside(const solid *s, const double x[3])
{
    for (int k = 0; k < 3; k++)
        if (x[k] < s->lo[k] || x[k] > s->hi[k]) return 0;
    if (s->kind == SOLID_SPHEROID) {
        double v[3];
        hs_v3_sub(v, x, s->c);
        double X = hs_v3_dot(v, s->axis), r2 = hs_v3_dot(v, v) - X * X;
        return X * X / (s->a * s->a) + r2 / (s->b * s->b) < 1 - 2 * ON_SURFACE;
    }
    const double r = s->radius * (1 - ON_SURFACE) - s->sag, r2 = r * r;
    const int chunks = (s->n - 2) / CHUNK + 1;
    for (int j = 0; j < chunks; j++) {
        const double *B = s->ball + 4 * j;
        if (hs_v3_dist(x, B) >= B[3] + r) continue;
        int i0 = CHUNK * j, i1 = i0 + CHUNK < s->n - 1 ? i0 + CHUNK : s->n - 1;
        for (int i = i0; i < i1; i++)
            if (seg_dist2(x, s->line + 3 * i, s->line + 3 * i + 3) < r2) return 1;
    }
    return 0;
}

int hs_flow_classify(const hs_flow *f, const double x[3])
{
    if (f->wall && x[2] < 0) return HS_FLOW_BELOW;
    for (int k = 0; k < f->n_solids; k++)
        if (inside(&f->solids[k], x)) return HS_FLOW_INSIDE;
    return HS_FLOW_FLUID;
}

/* ---- evaluation ----------------------------------------------------------------- */

/* u += sum_p S(x0 - y_p) w_p, the far rules' Stokeslet against the contracted q. */
static void far_free(const double (*s)[16], const double (*w)[16], int n, const double x0[3],
                     double u[3])
{
    double a0 = 0, a1 = 0, a2 = 0;
    for (int p = 0; p < n; p++) {
        double dx = x0[0] - s[0][p], dy = x0[1] - s[1][p], dz = x0[2] - s[2][p];
        double ir = 1.0 / sqrt(dx * dx + dy * dy + dz * dz), ir3 = ir * ir * ir;
        double vw = (dx * w[0][p] + dy * w[1][p] + dz * w[2][p]) * ir3;
        a0 += w[0][p] * ir + dx * vw;
        a1 += w[1][p] * ir + dy * vw;
        a2 += w[2][p] * ir + dz * vw;
    }
    u[0] += a0;
    u[1] += a1;
    u[2] += a2;
}

/* The same for the wall image part (greens.h). */
static void far_image(const double (*s)[16], const double (*w)[16], int n, const double x0[3],
                      double u[3])
{
    double a0 = 0, a1 = 0, a2 = 0;
    for (int p = 0; p < n; p++) {
        double g[8], w0 = w[0][p], w1 = w[1][p], w2 = w[2][p];
        hs_blake_image8(x0[0] - s[0][p], x0[1] - s[1][p], x0[2], s[2][p], g);
        a0 += g[0] * w0 + g[3] * w1 + g[4] * w2;
        a1 += g[3] * w0 + g[1] * w1 + g[5] * w2;
        a2 += g[6] * w0 + g[7] * w1 + g[2] * w2;
    }
    u[0] += a0;
    u[1] += a1;
    u[2] += a2;
}

/* u += B q for the element's integrals B (layer.h) near x0. */
static void near_elem(const flow_elem *fe, const double x0[3], hs_kernel kernel, const hs_layer_opts *lo,
                      double u[3])
{
    int sing = -1;
    if (kernel == HS_KERNEL_FREE)
        for (int k = 0; k < 6; k++)
            if (hs_v3_dist(x0, fe->E.g.X + 3 * k) <= 1e-12 * fe->E.size) sing = k;
    double B[54] = {0};
    hs_layer_integrate(&fe->E, x0, sing, kernel, lo, B);
    for (int k = 0; k < 6; k++)
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) u[a] += B[9 * k + 3 * a + b] * fe->q[3 * k + b];
}

/* The velocity at x0 (not masked), the rules chosen as layer.c's integrate() does: by
 * the distance from the element's centroid to x0 (to its mirror image for the image
 * part). */
static void velocity(const hs_flow *f, const double x0[3], double u[3])
{
    const hs_layer_opts *lo = &f->lo;
    const double mirror[3] = {x0[0], x0[1], -x0[2]};
    double uf[3] = {0, 0, 0}, ui[3] = {0, 0, 0};
    for (int e = 0; e < f->m.n_elems; e++) {
        const flow_elem *fe = &f->el[e];
        const double size = fe->E.size;
        double d = hs_v3_dist(x0, fe->E.centroid);
        if (d >= lo->eta_far * size) far_free((const double (*)[16])fe->E.s7, (const double (*)[16])fe->q7, 8, x0, uf);
        else if (d >= lo->eta_near * size) far_free((const double (*)[16])fe->E.s16, (const double (*)[16])fe->q16, 16, x0, uf);
        else near_elem(fe, x0, HS_KERNEL_FREE, lo, uf);
        if (!f->wall) continue;
        d = hs_v3_dist(mirror, fe->E.centroid);
        if (d >= lo->eta_far * size) far_image((const double (*)[16])fe->E.s7, (const double (*)[16])fe->q7, 8, x0, ui);
        else if (d >= lo->eta_near * size) far_image((const double (*)[16])fe->E.s16, (const double (*)[16])fe->q16, 16, x0, ui);
        else near_elem(fe, x0, HS_KERNEL_IMAGE, lo, ui);
    }
    for (int a = 0; a < 3; a++) u[a] = (uf[a] + ui[a]) / (8.0 * M_PI);
}

typedef struct eval_job {
    const hs_flow *f;
    int n;
    const double *x;
    double *u;
    unsigned char *mask;
} eval_job;

static void eval_points(void *ctx, int t, int w)
{
    (void)w;
    const eval_job *j = ctx;
    int i1 = POINTS_PER_TASK * (t + 1) < j->n ? POINTS_PER_TASK * (t + 1) : j->n;
    for (int i = POINTS_PER_TASK * t; i < i1; i++) {
        const double *x = j->x + 3 * i;
        double *u = j->u + 3 * i;
        int mk = hs_flow_classify(j->f, x);
        hs_v3_set(u, 0, 0, 0);
        if (mk == HS_FLOW_FLUID) {
            velocity(j->f, x, u);
            if (!isfinite(u[0]) || !isfinite(u[1]) || !isfinite(u[2])) {
                hs_v3_set(u, 0, 0, 0);
                mk = HS_FLOW_SURFACE;
            }
        }
        if (j->mask) j->mask[i] = (unsigned char)mk;
    }
}

hs_status hs_flow_eval(const hs_flow *f, int n, const double *x, double *u, unsigned char *mask,
                       hs_error *err)
{
    for (int i = 0; i < 3 * n; i++)
        if (!isfinite(x[i])) return hs_error_set(err, HS_EINPUT, "flow: point %d is not finite", i / 3);
    eval_job j = {.f = f, .n = n, .x = x, .u = u, .mask = mask};
    int tasks = (n + POINTS_PER_TASK - 1) / POINTS_PER_TASK;
    if (tasks > 0) hs_parallel_for(tasks, hs_parallel_threads(), eval_points, &j);
    return HS_OK;
}

/* ---- a swimmer's state ---------------------------------------------------------- */

hs_status hs_flow_of_state(hs_dynamics *d, const hs_hook_state *h, const double xB[3],
                           const double Q[9], hs_flow **out, hs_rates *r, hs_error *err)
{
    *out = NULL;
    const hs_swimmer *s = hs_dynamics_swimmer(d);
    const int wall = hs_dynamics_wall(d), samples = 2000;
    if (wall && (!xB || !Q))
        return hs_error_set(err, HS_EINPUT, "flow: a swimmer above the wall needs its pose");
    const double eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, origin[3] = {0, 0, 0};
    if (!Q) Q = eye;
    if (!xB) xB = origin;
    hs_mesh m = {0};
    hs_hook_pose p;
    const int N = s->body.n_nodes + s->flag.n_nodes;
    double *q = malloc(sizeof(double) * 3 * (size_t)N), *line = malloc(sizeof(double) * 3 * (samples + 1));
    hs_status st = HS_OK;
    if (!q || !line) {
        st = hs_error_set(err, HS_ENOMEM, "flow: out of memory");
        goto end;
    }
    if ((wall && (st = hs_dynamics_set_wall_pose(d, xB, Q, h, err))) ||
        (st = hs_dynamics_tractions(d, h, xB, Q, q, &m, r, err)) ||
        (st = hs_dynamics_pose(d, h, &p, NULL, err)))
        goto end;
    for (int i = 0; i < 3 * N; i++) q[i] *= HS_TAU_BAR;
    if ((st = hs_flow_create(&m, q, wall, NULL, out, err))) goto end;
    /* the body: the spheroid centred at -a e^B; the flagellum: its centreline placed */
    const double cb[3] = {-s->a, 0, 0}, ex[3] = {1, 0, 0};
    double c[3], axis[3];
    hs_m3_apply(c, Q, cb);
    hs_v3_add(c, c, xB);
    hs_m3_apply(axis, Q, ex);
    for (int k = 0; k <= samples; k++) {
        double y[3], z[3];
        hs_helix_eval(&s->helix, s->helix.z_end * k / samples, y, NULL, NULL);
        hs_m3_apply(z, p.R, y);
        hs_v3_add(z, z, p.t);
        hs_m3_apply(line + 3 * k, Q, z);
        hs_v3_add(line + 3 * k, line + 3 * k, xB);
    }
    if ((st = hs_flow_add_spheroid(*out, c, axis, s->a, s->b, err)) ||
        (st = hs_flow_add_tube(*out, line, samples + 1, s->p.flag_radius, err))) {
        hs_flow_free(*out);
        *out = NULL;
    }
end:
    hs_mesh_clear(&m);
    free(q);
    free(line);
    return st;
}

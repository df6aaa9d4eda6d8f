/* export.c - a run's states to VTK surfaces and path (export.h). */
#include "hookswim/export.h"

#include "hookswim/swimmer.h"
#include "hookswim/vec3.h"
#include "hookswim/vtk.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct hs_export {
    const hs_dynamics *d;
    const hs_swimmer *s;
    int nb, nf;            /* BEM nodes: body, flagellum */
    int steps, stride;     /* the hook centreline's steps; a ring every stride of them */
    int rings;             /* hook rings */
    int n_points, n_tris;
    double *pts, *vel, *part; /* n_points each (3, 3, 1 per point) */
    double *cpart;         /* n_tris */
    int *tris;             /* fixed: the topology does not change with the state */
    double *xs, *xs_p, *xs_m; /* hook centreline (body frame) at h, its rate, scratch */
    double *path, *path_t; /* the path kept so far (3 + 1 per point) */
    int n_path, cap_path;
};

const char *const hs_export_columns[HS_EXPORT_COLUMNS] = {
    "t",  "x",  "y",  "z",  "eB_x", "eB_y",  "eB_z", "eP_x", "eP_y", "eP_z", "n1", "n2",
    "n3", "m1", "m2", "m3", "phi_H", "U_x", "U_y", "U_z", "Omega_x", "Omega_y", "Omega_z", "omega_M"};

/* d/dt of column c at row i (see hs_export_state_at). */
static double rate(const double *rows, long n, long i, int c)
{
    const int W = HS_EXPORT_COLUMNS;
    double h1 = i > 0 ? rows[W * i] - rows[W * (i - 1)] : 0;
    double h2 = i + 1 < n ? rows[W * (i + 1)] - rows[W * i] : 0;
    double f0 = rows[W * i + c];
    if (h1 > 0 && h2 > 0) {
        double fm = rows[W * (i - 1) + c], fp = rows[W * (i + 1) + c];
        return -h2 / (h1 * (h1 + h2)) * fm + (h2 - h1) / (h1 * h2) * f0 + h1 / (h2 * (h1 + h2)) * fp;
    }
    if (h2 > 0) return (rows[W * (i + 1) + c] - f0) / h2;
    if (h1 > 0) return (f0 - rows[W * (i - 1) + c]) / h1;
    return 0;
}

void hs_export_state_at(const double *rows, long n, long i, hs_export_state *s)
{
    const double *r = rows + (size_t)HS_EXPORT_COLUMNS * i;
    memset(s, 0, sizeof *s);
    s->t = r[0];
    hs_v3_set(s->x, r[1], r[2], r[3]);
    hs_m3_from_axes(s->Q, r + 4, r + 7);
    for (int k = 0; k < 3; k++) {
        s->h.n[k] = r[10 + k];
        s->h.m[k] = r[13 + k];
        s->U[k] = r[17 + k];
        s->Omega[k] = r[20 + k];
        s->ndot[k] = rate(rows, n, i, 10 + k);
        s->mdot[k] = rate(rows, n, i, 13 + k);
    }
    s->h.phi = r[16];
    s->omega_M = r[23];
}

void hs_export_free(hs_export *x)
{
    if (!x) return;
    free(x->pts);
    free(x->vel);
    free(x->part);
    free(x->cpart);
    free(x->tris);
    free(x->xs);
    free(x->path);
    free(x->path_t);
    free(x);
}

/* The 4 flat triangles of each 6-node element of m (corners 0 1 2, midpoints 3 (0-1),
 * 4 (1-2), 5 (2-0)), their point indices offset by base; returns the triangles written. */
static int split_elements(const hs_mesh *m, int base, int *t)
{
    static const int sub[4][3] = {{0, 3, 5}, {3, 1, 4}, {5, 4, 2}, {3, 4, 5}};
    int n = 0;
    for (int e = 0; e < m->n_elems; e++)
        for (int k = 0; k < 4; k++, n++)
            for (int j = 0; j < 3; j++) t[3 * n + j] = base + m->elem[6 * e + sub[k][j]];
    return n;
}

hs_status hs_export_create(const hs_dynamics *d, hs_export **out, hs_error *err)
{
    *out = NULL;
    hs_export *x = calloc(1, sizeof *x);
    if (!x) return hs_error_set(err, HS_ENOMEM, "export: out of memory");
    x->d = d;
    x->s = hs_dynamics_swimmer(d);
    x->nb = x->s->body.n_nodes;
    x->nf = x->s->flag.n_nodes;
    x->steps = hs_dynamics_hook_steps(d);
    x->stride = (x->steps + HS_EXPORT_HOOK_RINGS - 2) / (HS_EXPORT_HOOK_RINGS - 1);
    x->rings = (x->steps + x->stride - 1) / x->stride + 1; /* every stride-th point and the last */
    const int S = HS_EXPORT_HOOK_SIDES;
    int hook_points = x->rings * S + 2;
    x->n_points = x->nb + x->nf + hook_points;
    x->n_tris = 4 * (x->s->body.n_elems + x->s->flag.n_elems) + 2 * S * (x->rings - 1) + 2 * S;
    size_t np = (size_t)x->n_points, nc = (size_t)(x->steps + 1) * 3;
    x->pts = malloc(sizeof(double) * 3 * np);
    x->vel = malloc(sizeof(double) * 3 * np);
    x->part = malloc(sizeof(double) * np);
    x->cpart = malloc(sizeof(double) * (size_t)x->n_tris);
    x->tris = malloc(sizeof(int) * 3 * (size_t)x->n_tris);
    x->xs = malloc(sizeof(double) * 3 * nc);
    x->cap_path = 1024;
    x->path = malloc(sizeof(double) * 3 * (size_t)x->cap_path);
    x->path_t = malloc(sizeof(double) * (size_t)x->cap_path);
    if (!x->pts || !x->vel || !x->part || !x->cpart || !x->tris || !x->xs || !x->path || !x->path_t) {
        int np_ = x->n_points;
        hs_export_free(x);
        return hs_error_set(err, HS_ENOMEM, "export: out of memory for %d points", np_);
    }
    x->xs_p = x->xs + nc;
    x->xs_m = x->xs + 2 * nc;
    int nt = split_elements(&x->s->body, 0, x->tris);
    for (int i = 0; i < nt; i++) x->cpart[i] = 0;
    int n2 = split_elements(&x->s->flag, x->nb, x->tris + 3 * nt);
    for (int i = nt; i < nt + n2; i++) x->cpart[i] = 1;
    nt += n2;
    int h0 = x->nb + x->nf, c0 = h0 + x->rings * S, c1 = c0 + 1; /* first ring point, the end centres */
    for (int r = 0; r + 1 < x->rings; r++)
        for (int k = 0; k < S; k++) {
            int a = h0 + r * S + k, b = h0 + r * S + (k + 1) % S, c = a + S, e = b + S;
            int q[6] = {a, b, e, a, e, c}; /* outward: the ring's turn is anticlockwise about the tangent */
            memcpy(x->tris + 3 * nt, q, sizeof q);
            nt += 2;
        }
    for (int k = 0; k < S; k++) { /* the fans: seen from outside, anticlockwise */
        int q[6] = {c0, h0 + (k + 1) % S, h0 + k, c1, h0 + (x->rings - 1) * S + k,
                    h0 + (x->rings - 1) * S + (k + 1) % S};
        memcpy(x->tris + 3 * nt, q, sizeof q);
        nt += 2;
    }
    for (int i = 4 * (x->s->body.n_elems + x->s->flag.n_elems); i < nt; i++) x->cpart[i] = 2;
    for (int i = 0; i < x->n_points; i++) x->part[i] = i < x->nb ? 0 : i < h0 ? 1 : 2;
    *out = x;
    return HS_OK;
}

void hs_export_counts(const hs_export *x, int *points, int *triangles, int *bem_nodes)
{
    *points = x->n_points;
    *triangles = x->n_tris;
    *bem_nodes = x->nb + x->nf;
}

hs_status hs_export_feed(hs_export *x, const hs_export_state *s, hs_error *err)
{
    if (x->n_path && hs_v3_dist(x->path + 3 * (x->n_path - 1), s->x) < HS_EXPORT_PATH_SPACING) return HS_OK;
    if (x->n_path + 2 > x->cap_path) { /* room for this point and a file's current one */
        int cap = 2 * x->cap_path;
        double *p = realloc(x->path, sizeof(double) * 3 * (size_t)cap);
        if (p) x->path = p;
        double *q = p ? realloc(x->path_t, sizeof(double) * (size_t)cap) : NULL;
        if (!q) return hs_error_set(err, HS_ENOMEM, "export: out of memory for the path (%d points)", cap);
        x->path_t = q;
        x->cap_path = cap;
    }
    hs_v3_copy(x->path + 3 * x->n_path, s->x);
    x->path_t[x->n_path++] = s->t;
    return HS_OK;
}

/* The pose's placement and hook centreline, and their rates along s's hook rates by the
 * fourth-order central difference at h + j delta hdot, j = -2, -1, 1, 2, delta changing
 * phi by 1e-3 rad or a hook unknown by 1e-3 of its scale (hs_dynamics_scales), whichever
 * is more.  Converged: the flagellum's velocity changes by less than 2e-9 of the
 * swimmer's speed for delta from 1e-4 to 1e-2 of that (test_export at an off-balance
 * hook, ndot ~ 1e5 per tau), and it matches hs_rates' hook_dX, hook_dTheta to 2e-8, the
 * error of their own central difference (rod.h, HS_ROD_H_REL); a second-order difference
 * here would leave 2e-6 at its best delta. */
typedef struct posed {
    hs_hook_pose p;
    double dR[9], dt[3]; /* rates of p.R and p.t, body frame */
    double wp[3];        /* angular velocity of the flagellum relative to the body, body frame */
} posed;

static hs_status pose_rates(hs_export *x, const hs_export_state *s, posed *o, hs_error *err)
{
    const double z[5] = {s->h.n[0], s->h.n[1], s->h.n[2], s->h.m[0], s->h.m[1]};
    const double zd[5] = {s->ndot[0], s->ndot[1], s->ndot[2], s->mdot[0], s->mdot[1]};
    double sc[5], fast = fmax(1, fabs(s->omega_M));
    hs_dynamics_scales(x->d, z, sc);
    for (int k = 0; k < 5; k++)
        if (sc[k] > 0) fast = fmax(fast, fabs(zd[k]) / sc[k]);
    double delta = 1e-3 / fast;
    hs_status st = hs_dynamics_pose(x->d, &s->h, &o->p, x->xs, err);
    if (st) return st;
    size_t nc = 3 * (size_t)(x->steps + 1);
    memset(o->dR, 0, sizeof o->dR);
    memset(o->dt, 0, sizeof o->dt);
    memset(x->xs_p, 0, sizeof(double) * nc);
    static const double off[4] = {-2, -1, 1, 2}, wt[4] = {1, -8, 8, -1}; /* / (12 delta) */
    for (int j = 0; j < 4; j++) {
        hs_hook_state hj = s->h;
        double e = off[j] * delta, w = wt[j] / (12 * delta);
        for (int k = 0; k < 3; k++) {
            hj.n[k] += e * s->ndot[k];
            hj.m[k] += e * s->mdot[k];
        }
        hj.phi += e * s->omega_M;
        hs_hook_pose pj;
        if ((st = hs_dynamics_pose(x->d, &hj, &pj, x->xs_m, err))) return st;
        for (int k = 0; k < 9; k++) o->dR[k] += w * pj.R[k];
        for (int k = 0; k < 3; k++) o->dt[k] += w * pj.t[k];
        for (size_t k = 0; k < nc; k++) x->xs_p[k] += w * x->xs_m[k];
    }
    double W[9]; /* dR R^T, skew to O(delta^4): its axial vector */
    hs_m3_mul_t(W, o->dR, o->p.R);
    hs_v3_set(o->wp, 0.5 * (W[7] - W[5]), 0.5 * (W[2] - W[6]), 0.5 * (W[3] - W[1]));
    return HS_OK;
}

/* Point i at body-frame position b moving at bdot relative to the body frame: its lab
 * position and velocity U + Omega x Q b + Q bdot. */
static void put_point(hs_export *x, int i, const hs_export_state *s, const double b[3], const double bdot[3])
{
    double qb[3], u[3], qd[3];
    hs_m3_apply(qb, s->Q, b);
    hs_v3_add(x->pts + 3 * i, qb, s->x);
    hs_v3_cross(u, s->Omega, qb);
    hs_v3_add(u, u, s->U);
    hs_m3_apply(qd, s->Q, bdot);
    hs_v3_add(x->vel + 3 * i, u, qd);
}

/* The hook tube: rings about the centreline x->xs (rates in x->xs_p), frames carried
 * along it without twist (projection of the last normal), the cross-section spinning
 * at (1 - s) omega_M e^B + s wp relative to the body. */
static void hook_points(hs_export *x, const hs_export_state *s, const posed *o)
{
    const int S = HS_EXPORT_HOOK_SIDES, h0 = x->nb + x->nf;
    const double rho = x->s->p.flag_radius, eB[3] = {1, 0, 0};
    double n1[3] = {0, 0, 0};
    for (int r = 0; r < x->rings; r++) {
        int j = r * x->stride < x->steps ? r * x->stride : x->steps;
        const double *c = x->xs + 3 * j, *cd = x->xs_p + 3 * j;
        const double *ca = x->xs + 3 * (j > 0 ? j - 1 : 0), *cb = x->xs + 3 * (j < x->steps ? j + 1 : j);
        double tan[3], n2[3];
        hs_v3_sub(tan, cb, ca);
        hs_v3_normalize(tan);
        if (r == 0) {
            hs_v3_perp(n1, tan);
        } else { /* carried: n1 less its part along the new tangent */
            hs_v3_axpy(n1, -hs_v3_dot(n1, tan), tan);
        }
        hs_v3_normalize(n1);
        hs_v3_cross(n2, tan, n1);
        double f = (double)j / x->steps, spin[3];
        hs_v3_scale(spin, (1 - f) * s->omega_M, eB);
        hs_v3_axpy(spin, f, o->wp);
        for (int k = 0; k < S; k++) {
            double th = 2 * M_PI * k / S, off[3], b[3], bd[3];
            hs_v3_scale(off, rho * cos(th), n1);
            hs_v3_axpy(off, rho * sin(th), n2);
            hs_v3_add(b, c, off);
            hs_v3_cross(bd, spin, off);
            hs_v3_add(bd, bd, cd);
            put_point(x, h0 + r * S + k, s, b, bd);
        }
    }
    put_point(x, h0 + x->rings * S, s, x->xs, x->xs_p);
    put_point(x, h0 + x->rings * S + 1, s, x->xs + 3 * x->steps, x->xs_p + 3 * x->steps);
}

hs_status hs_export_surfaces(hs_export *x, const hs_export_state *s, const double **points,
                             const double **velocity, hs_error *err)
{
    posed o;
    hs_status st = pose_rates(x, s, &o, err);
    if (st) return st;
    const double zero[3] = {0, 0, 0};
    for (int i = 0; i < x->nb; i++) put_point(x, i, s, x->s->body.x + 3 * i, zero);
    for (int i = 0; i < x->nf; i++) {
        const double *y = x->s->flag.x + 3 * i; /* flagellum frame */
        double b[3], bd[3];
        hs_m3_apply(b, o.p.R, y);
        hs_v3_add(b, b, o.p.t);
        hs_m3_apply(bd, o.dR, y);
        hs_v3_add(bd, bd, o.dt);
        put_point(x, x->nb + i, s, b, bd);
    }
    hook_points(x, s, &o);
    if (points) *points = x->pts;
    if (velocity) *velocity = x->vel;
    return HS_OK;
}

static hs_status write_surfaces(hs_export *x, const hs_export_state *s, const double *traction, const char *vtp,
                                hs_error *err)
{
    hs_status st = hs_export_surfaces(x, s, NULL, NULL, err);
    if (st) return st;
    hs_vtk_array pd[3] = {{"velocity", 3, x->vel, HS_VTK_FLOAT64}, {"part", 1, x->part, HS_VTK_INT32},
                          {"traction", 3, NULL, HS_VTK_FLOAT64}};
    int n_pd = 2;
    double *q = NULL;
    if (traction) { /* the BEM nodes are the first points, in hs_dynamics' order; the hook none */
        if (!(q = malloc(sizeof(double) * 3 * (size_t)x->n_points)))
            return hs_error_set(err, HS_ENOMEM, "export: out of memory for the traction");
        const int nq = 3 * (x->nb + x->nf);
        memcpy(q, traction, sizeof(double) * (size_t)nq);
        for (int i = nq; i < 3 * x->n_points; i++) q[i] = NAN;
        pd[2].data = q;
        n_pd = 3;
    }
    const hs_vtk_array cd[1] = {{"part", 1, x->cpart, HS_VTK_INT32}};
    const hs_vtk_polydata p = {.n_points = x->n_points, .points = x->pts, .n_tris = x->n_tris, .tris = x->tris,
                               .point_data = pd, .n_point_data = n_pd, .cell_data = cd, .n_cell_data = 1};
    st = hs_vtk_write_polydata(vtp, &p, err);
    free(q);
    return st;
}

static hs_status write_path(hs_export *x, const hs_export_state *s, const char *vtp, hs_error *err)
{
    int n = x->n_path;
    if (!n || hs_v3_dist(x->path + 3 * (n - 1), s->x) > 0) { /* the current x^B ends the line */
        hs_v3_copy(x->path + 3 * n, s->x);
        x->path_t[n++] = s->t;
    }
    int *idx = malloc(sizeof(int) * (size_t)n);
    if (!idx) return hs_error_set(err, HS_ENOMEM, "export: out of memory for the path");
    for (int i = 0; i < n; i++) idx[i] = i;
    const hs_vtk_array pd[1] = {{"t", 1, x->path_t, HS_VTK_FLOAT64}};
    const int sizes[1] = {n};
    const hs_vtk_polydata p = {.n_points = n, .points = x->path, .n_lines = n >= 2, .line_sizes = sizes,
                               .line_points = idx, .point_data = pd, .n_point_data = 1};
    hs_status st = hs_vtk_write_polydata(vtp, &p, err);
    free(idx);
    return st;
}

hs_status hs_export_write(hs_export *x, const hs_export_state *s, const double *traction, const char *surface_vtp,
                          const char *path_vtp, hs_error *err)
{
    hs_status st = surface_vtp ? write_surfaces(x, s, traction, surface_vtp, err) : HS_OK;
    if (!st && path_vtp) st = write_path(x, s, path_vtp, err);
    return st;
}

hs_status hs_export_write_wall(const char *path, double cx, double cy, double half, hs_error *err)
{
    const double p[12] = {cx - half, cy - half, 0, cx + half, cy - half, 0,
                          cx + half, cy + half, 0, cx - half, cy + half, 0};
    const int tris[6] = {0, 1, 2, 0, 2, 3}; /* normal +z, into the fluid */
    const double vel[12] = {0}, part[4] = {3, 3, 3, 3}, cpart[2] = {3, 3};
    const hs_vtk_array pd[2] = {{"velocity", 3, vel, HS_VTK_FLOAT64}, {"part", 1, part, HS_VTK_INT32}};
    const hs_vtk_array cd[1] = {{"part", 1, cpart, HS_VTK_INT32}};
    const hs_vtk_polydata w = {.n_points = 4, .points = p, .n_tris = 2, .tris = tris, .point_data = pd,
                               .n_point_data = 2, .cell_data = cd, .n_cell_data = 1};
    return hs_vtk_write_polydata(path, &w, err);
}

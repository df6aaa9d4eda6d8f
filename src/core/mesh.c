/* mesh.c - spheroid and tube meshes of quadratic triangles, element geometry. */
#include "hookswim/mesh.h"
#include "hookswim/quadrature.h"
#include "hookswim/vec3.h"

#include <stdlib.h>
#include <string.h>

void hs_mesh_clear(hs_mesh *m)
{
    if (!m) return;
    free(m->x);
    free(m->node_part);
    free(m->elem);
    free(m->elem_part);
    free(m->centre);
    memset(m, 0, sizeof *m);
}

static hs_status mesh_alloc(hs_mesh *m, int n_nodes, int n_elems, hs_error *err)
{
    hs_mesh_clear(m);
    m->x = malloc(sizeof(double) * 3 * (size_t)n_nodes);
    m->node_part = malloc(sizeof(int) * (size_t)n_nodes);
    m->elem = malloc(sizeof(int) * 6 * (size_t)n_elems);
    m->elem_part = malloc(sizeof(int) * (size_t)n_elems);
    m->centre = malloc(sizeof(double) * 3 * (size_t)n_nodes);
    if (!m->x || !m->node_part || !m->elem || !m->elem_part || !m->centre) {
        hs_mesh_clear(m);
        return hs_error_set(err, HS_ENOMEM, "mesh: out of memory for %d nodes", n_nodes);
    }
    m->n_nodes = n_nodes;
    m->n_elems = n_elems;
    return HS_OK;
}

hs_status hs_mesh_append(hs_mesh *dst, const hs_mesh *src, hs_error *err)
{
    int nn = dst->n_nodes + src->n_nodes, ne = dst->n_elems + src->n_elems;
    double *x = realloc(dst->x, sizeof(double) * 3 * (size_t)nn);
    if (x) dst->x = x;
    int *np = realloc(dst->node_part, sizeof(int) * (size_t)nn);
    if (np) dst->node_part = np;
    int *el = realloc(dst->elem, sizeof(int) * 6 * (size_t)ne);
    if (el) dst->elem = el;
    int *ep = realloc(dst->elem_part, sizeof(int) * (size_t)ne);
    if (ep) dst->elem_part = ep;
    if (!x || !np || !el || !ep)
        return hs_error_set(err, HS_ENOMEM, "mesh: out of memory appending a mesh");
    if (dst->n_nodes == 0 || dst->centre) {
        if (!src->centre) {
            free(dst->centre);
            dst->centre = NULL;
        } else {
            double *c = realloc(dst->centre, sizeof(double) * 3 * (size_t)nn);
            if (!c) return hs_error_set(err, HS_ENOMEM, "mesh: out of memory appending a mesh");
            dst->centre = c;
            memcpy(c + 3 * dst->n_nodes, src->centre, sizeof(double) * 3 * (size_t)src->n_nodes);
        }
    }
    memcpy(dst->x + 3 * dst->n_nodes, src->x, sizeof(double) * 3 * (size_t)src->n_nodes);
    memcpy(dst->node_part + dst->n_nodes, src->node_part, sizeof(int) * (size_t)src->n_nodes);
    for (int k = 0; k < 6 * src->n_elems; k++) dst->elem[6 * dst->n_elems + k] = src->elem[k] + dst->n_nodes;
    memcpy(dst->elem_part + dst->n_elems, src->elem_part, sizeof(int) * (size_t)src->n_elems);
    dst->n_nodes = nn;
    dst->n_elems = ne;
    return HS_OK;
}

/* ---- spheroid ---------------------------------------------------------------------- */

int hs_mesh_spheroid_nodes(int level) { return 40 * level * level + 2; }

static const int ico_faces[20][3] = {
    {0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
    {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
    {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};

/* Index of unit vector p among pts[0..*n), appending it if new. */
static int find_or_add(double *pts, int *n, const double p[3])
{
    for (int i = 0; i < *n; i++)
        if (hs_v3_dist(pts + 3 * i, p) < 1e-9) return i;
    hs_v3_copy(pts + 3 * *n, p);
    return (*n)++;
}

hs_status hs_mesh_spheroid(double a, double b, const double centre[3], int level, int part,
                           hs_mesh *m, hs_error *err)
{
    if (level < 1 || level > 64)
        return hs_error_set(err, HS_EINPUT, "mesh: spheroid level %d out of range 1..64", level);
    if (!(a > 0) || !(b > 0))
        return hs_error_set(err, HS_EINPUT, "mesh: spheroid semi-axes must be positive");
    const double g = (1.0 + sqrt(5.0)) / 2.0;
    const double v[12][3] = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0},
                             {0, -1, g}, {0, 1, g}, {0, -1, -g}, {0, 1, -g},
                             {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
    const int M = 2 * level; /* lattice steps per icosahedron edge */
    const int n_nodes = hs_mesh_spheroid_nodes(level), n_elems = 20 * level * level;
    const int per_face = (M + 1) * (M + 2) / 2;
    hs_status st = mesh_alloc(m, n_nodes, n_elems, err);
    if (st) return st;
    int *idx = malloc(sizeof(int) * (size_t)per_face);
    if (!idx) {
        hs_mesh_clear(m);
        return hs_error_set(err, HS_ENOMEM, "mesh: out of memory");
    }
    int n = 0, ne = 0;
#define LAT(i, j) idx[(j) * (M + 1) - (j) * ((j) - 1) / 2 + (i)]
    for (int f = 0; f < 20; f++) {
        const double *A = v[ico_faces[f][0]], *B = v[ico_faces[f][1]], *C = v[ico_faces[f][2]];
        double ab[3], ac[3], nrm[3];
        hs_v3_sub(ab, B, A);
        hs_v3_sub(ac, C, A);
        hs_v3_cross(nrm, ab, ac);
        int flip = hs_v3_dot(nrm, A) < 0; /* keep every face anticlockwise from outside */
        if (flip) {
            const double *t = B; B = C; C = t;
            hs_v3_sub(ab, B, A);
            hs_v3_sub(ac, C, A);
        }
        /* Corners: the level-n lattice projected on the sphere; edge midpoints: the
         * midpoints of the great-circle arcs between them, so no element is skewed. */
        for (int j = 0; j <= M; j++)
            for (int i = 0; i + j <= M; i++) {
                int i0 = i, j0 = j, i1 = i, j1 = j;
                if (i % 2 && j % 2) { i0 = i + 1; j0 = j - 1; i1 = i - 1; j1 = j + 1; }
                else if (i % 2) { i0 = i - 1; i1 = i + 1; }
                else if (j % 2) { j0 = j - 1; j1 = j + 1; }
                double p[3] = {0, 0, 0};
                for (int e = 0; e < 2; e++) {
                    int ii = e ? i1 : i0, jj = e ? j1 : j0;
                    double q[3];
                    for (int k = 0; k < 3; k++) q[k] = A[k] + (ii * ab[k] + jj * ac[k]) / M;
                    hs_v3_normalize(q);
                    hs_v3_add(p, p, q);
                }
                hs_v3_normalize(p);
                LAT(i, j) = find_or_add(m->x, &n, p);
            }
        for (int J = 0; J < level; J++)
            for (int I = 0; I + J < level; I++) {
                int *el = m->elem + 6 * ne;
                int i = 2 * I, j = 2 * J;
                el[0] = LAT(i, j); el[1] = LAT(i + 2, j); el[2] = LAT(i, j + 2);
                el[3] = LAT(i + 1, j); el[4] = LAT(i + 1, j + 1); el[5] = LAT(i, j + 1);
                ne++;
                if (I + J < level - 1) {
                    el = m->elem + 6 * ne;
                    el[0] = LAT(i + 2, j); el[1] = LAT(i + 2, j + 2); el[2] = LAT(i, j + 2);
                    el[3] = LAT(i + 2, j + 1); el[4] = LAT(i + 1, j + 2); el[5] = LAT(i + 1, j + 1);
                    ne++;
                }
            }
    }
#undef LAT
    free(idx);
    if (n != n_nodes || ne != n_elems) {
        hs_mesh_clear(m);
        return hs_error_set(err, HS_EFAIL, "mesh: spheroid lattice gave %d nodes, expected %d",
                            n, n_nodes);
    }
    for (int i = 0; i < n; i++) {
        double *p = m->x + 3 * i;
        p[0] = centre[0] + a * p[0];
        p[1] = centre[1] + b * p[1];
        p[2] = centre[2] + b * p[2];
        hs_v3_copy(m->centre + 3 * i, centre);
        m->node_part[i] = part;
    }
    for (int e = 0; e < ne; e++) m->elem_part[e] = part;
    return HS_OK;
}

/* ---- tube ------------------------------------------------------------------------- */

static void set_elem(int *el, int c0, int c1, int c2, int m01, int m12, int m20)
{
    el[0] = c0; el[1] = c1; el[2] = c2; el[3] = m01; el[4] = m12; el[5] = m20;
}

hs_status hs_mesh_tube(const double *c, const double *n1, const double *n2, int n_rings,
                       double radius, int around, int part, hs_mesh *m, hs_error *err)
{
    if (n_rings < 3 || n_rings % 2 == 0)
        return hs_error_set(err, HS_EINPUT, "mesh: tube needs an odd number >= 3 of rings, got %d",
                            n_rings);
    if (around < 3)
        return hs_error_set(err, HS_EINPUT, "mesh: tube needs >= 3 elements around, got %d", around);
    if (!(radius > 0)) return hs_error_set(err, HS_EINPUT, "mesh: tube radius must be positive");
    const int mr = 2 * around, ns = (n_rings - 1) / 2;
    const int n_body = mr * n_rings;
    const int n_nodes = n_body + 2 * (around + 1);
    const int n_elems = 2 * around * ns + 2 * around;
    hs_status st = mesh_alloc(m, n_nodes, n_elems, err);
    if (st) return st;
    for (int r = 0; r < n_rings; r++)
        for (int j = 0; j < mr; j++) {
            double th = 2.0 * M_PI * j / mr, cs = cos(th), sn = sin(th);
            double *p = m->x + 3 * (r * mr + j);
            for (int k = 0; k < 3; k++)
                p[k] = c[3 * r + k] + radius * (cs * n1[3 * r + k] + sn * n2[3 * r + k]);
            hs_v3_copy(m->centre + 3 * (r * mr + j), c + 3 * r);
        }
#define NODE(r, j) ((r) * mr + ((j) % mr))
    int ne = 0;
    for (int R = 0; R < ns; R++)
        for (int J = 0; J < around; J++) {
            int r = 2 * R, j = 2 * J;
            set_elem(m->elem + 6 * ne++, NODE(r, j), NODE(r, j + 2), NODE(r + 2, j),
                     NODE(r, j + 1), NODE(r + 1, j + 1), NODE(r + 1, j));
            set_elem(m->elem + 6 * ne++, NODE(r, j + 2), NODE(r + 2, j + 2), NODE(r + 2, j),
                     NODE(r + 1, j + 2), NODE(r + 2, j + 1), NODE(r + 1, j + 1));
        }
    /* Hemispherical caps: a pole and a half-way row (polar angle pi/4) of `around`
     * nodes, joined to the end ring in a fan of `around` elements. */
    for (int end = 0; end < 2; end++) {
        int r = end ? n_rings - 1 : 0;
        int base = n_body + end * (around + 1); /* pole, then the half-way row */
        double t[3];
        hs_v3_cross(t, n1 + 3 * r, n2 + 3 * r);
        if (!end) hs_v3_scale(t, -1.0, t); /* outward along the tube axis */
        for (int k = 0; k < 3; k++) m->x[3 * base + k] = c[3 * r + k] + radius * t[k];
        for (int J = 0; J <= around; J++) hs_v3_copy(m->centre + 3 * (base + J), c + 3 * r);
        const double sb = sin(M_PI / 4), cb = cos(M_PI / 4);
        for (int J = 0; J < around; J++) {
            double th = 2.0 * M_PI * (2 * J) / mr, cs = cos(th), sn = sin(th);
            double *p = m->x + 3 * (base + 1 + J);
            for (int k = 0; k < 3; k++)
                p[k] = c[3 * r + k] + radius * (sb * (cs * n1[3 * r + k] + sn * n2[3 * r + k]) + cb * t[k]);
        }
        for (int J = 0; J < around; J++) {
            int e0 = NODE(r, 2 * J), e1 = NODE(r, 2 * J + 2), em = NODE(r, 2 * J + 1);
            int h0 = base + 1 + J, h1 = base + 1 + (J + 1) % around, pole = base;
            if (end) /* ring runs anticlockwise seen from beyond the far end */
                set_elem(m->elem + 6 * ne++, e0, e1, pole, em, h1, h0);
            else
                set_elem(m->elem + 6 * ne++, e1, e0, pole, em, h0, h1);
        }
    }
#undef NODE
    for (int i = 0; i < n_nodes; i++) m->node_part[i] = part;
    for (int e = 0; e < ne; e++) m->elem_part[e] = part;
    return HS_OK;
}

/* ---- element geometry --------------------------------------------------------------- */

void hs_shape6(double xi, double eta, double N[6])
{
    double l0 = 1.0 - xi - eta, l1 = xi, l2 = eta;
    N[0] = l0 * (2 * l0 - 1);
    N[1] = l1 * (2 * l1 - 1);
    N[2] = l2 * (2 * l2 - 1);
    N[3] = 4 * l0 * l1;
    N[4] = 4 * l1 * l2;
    N[5] = 4 * l2 * l0;
}

/* Monomial coefficients of the quadratic interpolant of nodal values v[6]. */
static void poly6(const double v[6], double a[6])
{
    a[0] = v[0];
    a[1] = -3 * v[0] - v[1] + 4 * v[3];
    a[2] = -3 * v[0] - v[2] + 4 * v[5];
    a[3] = 2 * v[0] + 2 * v[1] - 4 * v[3];
    a[4] = 4 * (v[0] - v[3] + v[4] - v[5]);
    a[5] = 2 * v[0] + 2 * v[2] - 4 * v[5];
}

void hs_elem_geom_init(hs_elem_geom *g)
{
    for (int k = 0; k < 6; k++) g->r[k] = hs_v3_dist(g->X + 3 * k, g->C + 3 * k);
    for (int d = 0; d < 3; d++) {
        double base[6], diff[6];
        for (int k = 0; k < 6; k++) {
            base[k] = g->radial ? g->C[3 * k + d] : g->X[3 * k + d];
            diff[k] = g->X[3 * k + d] - g->C[3 * k + d];
        }
        poly6(base, g->poly[d]);
        poly6(diff, g->poly[3 + d]);
    }
    poly6(g->r, g->poly[6]);
}

/* value and the two derivatives of a quadratic in monomial form */
static inline void peval(const double a[6], double xi, double eta, double *f, double *fa, double *fb)
{
    *f = a[0] + xi * (a[1] + a[3] * xi + a[4] * eta) + eta * (a[2] + a[5] * eta);
    *fa = a[1] + 2 * a[3] * xi + a[4] * eta;
    *fb = a[2] + a[4] * xi + 2 * a[5] * eta;
}

double hs_elem_map(const hs_elem_geom *g, double xi, double eta, double x[3], double t1[3],
                   double t2[3])
{
    double p[3], a[3], b[3];
    for (int d = 0; d < 3; d++) peval(g->poly[d], xi, eta, &p[d], &a[d], &b[d]);
    if (g->radial) {
        /* x = C + rho u, u = D/|D|, D = X - C: dx = dC + drho u + rho (dD - u (u.dD))/|D| */
        double D[3], Da[3], Db[3], rho, ra, rb;
        for (int d = 0; d < 3; d++) peval(g->poly[3 + d], xi, eta, &D[d], &Da[d], &Db[d]);
        peval(g->poly[6], xi, eta, &rho, &ra, &rb);
        double il = 1.0 / sqrt(D[0] * D[0] + D[1] * D[1] + D[2] * D[2]), u[3];
        hs_v3_scale(u, il, D);
        double ua = hs_v3_dot(u, Da), ub = hs_v3_dot(u, Db), f = rho * il;
        for (int d = 0; d < 3; d++) {
            p[d] += rho * u[d];
            a[d] += ra * u[d] + f * (Da[d] - u[d] * ua);
            b[d] += rb * u[d] + f * (Db[d] - u[d] * ub);
        }
    }
    if (x) hs_v3_copy(x, p);
    if (t1) hs_v3_copy(t1, a);
    if (t2) hs_v3_copy(t2, b);
    double n[3];
    hs_v3_cross(n, a, b);
    return hs_v3_norm(n);
}

void hs_mesh_elem_geom(const hs_mesh *m, int e, hs_elem_geom *g)
{
    g->radial = m->centre != NULL;
    for (int k = 0; k < 6; k++) {
        int i = m->elem[6 * e + k];
        hs_v3_copy(g->X + 3 * k, m->x + 3 * i);
        if (m->centre) hs_v3_copy(g->C + 3 * k, m->centre + 3 * i);
        else hs_v3_copy(g->C + 3 * k, m->x + 3 * i);
    }
    hs_elem_geom_init(g);
}

/* Parametric coordinates of the six element nodes. */
static const double node_xi[6][2] = {{0, 0}, {1, 0}, {0, 1}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}};

void hs_mesh_node_normals(const hs_mesh *m, double *n)
{
    memset(n, 0, sizeof(double) * 3 * (size_t)m->n_nodes);
    for (int e = 0; e < m->n_elems; e++) {
        hs_elem_geom X;
        hs_mesh_elem_geom(m, e, &X);
        for (int k = 0; k < 6; k++) {
            double a[3], b[3], c[3];
            hs_elem_map(&X, node_xi[k][0], node_xi[k][1], NULL, a, b);
            hs_v3_cross(c, a, b);
            hs_v3_normalize(c);
            hs_v3_axpy(n + 3 * m->elem[6 * e + k], 1.0, c);
        }
    }
    for (int i = 0; i < m->n_nodes; i++) hs_v3_normalize(n + 3 * i);
}

void hs_mesh_node_weights(const hs_mesh *m, double *w, double *mom, double *nw)
{
    const hs_tri_rule *q = hs_tri_rule16();
    memset(w, 0, sizeof(double) * (size_t)m->n_nodes);
    if (mom) memset(mom, 0, sizeof(double) * 3 * (size_t)m->n_nodes);
    if (nw) memset(nw, 0, sizeof(double) * 3 * (size_t)m->n_nodes);
    for (int e = 0; e < m->n_elems; e++) {
        hs_elem_geom X;
        hs_mesh_elem_geom(m, e, &X);
        for (int p = 0; p < q->n; p++) {
            const double *qp = q->p + 3 * p;
            double x[3], a[3], b[3], nrm[3], N[6];
            double J = hs_elem_map(&X, qp[0], qp[1], x, a, b);
            hs_v3_cross(nrm, a, b);
            hs_v3_normalize(nrm);
            hs_shape6(qp[0], qp[1], N);
            double wq = qp[2] * J;
            for (int k = 0; k < 6; k++) {
                int j = m->elem[6 * e + k];
                w[j] += wq * N[k];
                if (mom) hs_v3_axpy(mom + 3 * j, wq * N[k], x);
                if (nw) hs_v3_axpy(nw + 3 * j, wq * N[k], nrm);
            }
        }
    }
}

double hs_mesh_area(const hs_mesh *m, int part)
{
    const hs_tri_rule *q = hs_tri_rule16();
    double A = 0;
    for (int e = 0; e < m->n_elems; e++) {
        if (part >= 0 && m->elem_part[e] != part) continue;
        hs_elem_geom X;
        hs_mesh_elem_geom(m, e, &X);
        for (int p = 0; p < q->n; p++)
            A += q->p[3 * p + 2] * hs_elem_map(&X, q->p[3 * p], q->p[3 * p + 1], NULL, NULL, NULL);
    }
    return A;
}

void hs_mesh_transform(hs_mesh *m, int part, const double Q[9], const double t[3])
{
    for (int i = 0; i < m->n_nodes; i++) {
        if (m->node_part[i] != part) continue;
        double *p = m->x + 3 * i;
        hs_m3_apply(p, Q, p);
        hs_v3_add(p, p, t);
        if (m->centre) {
            double *c = m->centre + 3 * i;
            hs_m3_apply(c, Q, c);
            hs_v3_add(c, c, t);
        }
    }
}

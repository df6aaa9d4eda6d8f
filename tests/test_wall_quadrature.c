/* Accuracy of the wall (Blake image) quadrature as the gap to the wall z = 0 shrinks.
 *
 * 1. Element level: curved 6-node elements of a body mesh (prolate spheroid, aspect 2,
 *    the swimmer's body resolution) and of a flagellum tube (shape A helix, radius
 *    0.05) are moved so that their lowest point is at a gap g above the wall; the image
 *    kernel integrated with the default options is compared with a strict reference
 *    (whose own convergence is checked against a stricter one) for targets at the
 *    element's nodes, at its neighbours' nodes and in the gap below it.
 * 2. Body level: resistance matrices of a sphere and of a spheroid near the wall with
 *    the default against the strict quadrature on the same mesh (the quadrature error
 *    alone), and the sphere's normal drag against Brenner's exact series (the
 *    discretisation error, reported).
 * 3. The parallel drag of a sphere follows Faxen's far-field series better as h grows. */
#include "hookswim/bem.h"
#include "hookswim/helix.h"
#include "hookswim/layer.h"
#include "hookswim/mesh.h"
#include "hookswim/swimmer.h"
#include "test_util.h"
#include "wall_series.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

/* Strict element quadrature: subdivide until pieces are eta times their size away from
 * the (mirror) point, the 16-point rule on every piece. */
static hs_layer_opts strict(double eta)
{
    hs_layer_opts o = hs_layer_opts_default();
    o.eta_near = eta;
    o.eta_far = 1e30;
    o.max_depth = 60;
    return o;
}

/* Lowest point of element g on an n x n parametric grid. */
static double lowest_point(const hs_elem_geom *g, int n, double xl[3])
{
    double zmin = INFINITY;
    memcpy(xl, g->X, 3 * sizeof *xl);
    for (int i = 0; i <= n; i++)
        for (int j = 0; i + j <= n; j++) {
            double x[3];
            hs_elem_map(g, (double)i / n, (double)j / n, x, NULL, NULL);
            if (x[2] < zmin) {
                zmin = x[2];
                memcpy(xl, x, sizeof x);
            }
        }
    return zmin;
}

/* The element of m with the lowest point (among those holding the lowest node). */
static int lowest_elem(const hs_mesh *m)
{
    int lo = 0;
    for (int i = 1; i < m->n_nodes; i++)
        if (m->x[3 * i + 2] < m->x[3 * lo + 2]) lo = i;
    int best = -1;
    double zb = INFINITY;
    for (int e = 0; e < m->n_elems; e++) {
        int has = 0;
        for (int k = 0; k < 6; k++) has |= m->elem[6 * e + k] == lo;
        if (!has) continue;
        hs_elem_geom g;
        double xl[3];
        hs_mesh_elem_geom(m, e, &g);
        double z = lowest_point(&g, 60, xl);
        if (z < zb) { zb = z; best = e; }
    }
    return best;
}

/* |A - R| / |R| (Frobenius) over n entries. */
static double rel_diff(const double *A, const double *R, int n)
{
    double d = 0, r = 0;
    for (int k = 0; k < n; k++) {
        d += (A[k] - R[k]) * (A[k] - R[k]);
        r += R[k] * R[k];
    }
    return sqrt(d / r);
}

typedef struct { double own, nbr, gap, ref; } elem_errs; /* largest over each kind */

/* Element e of m (moved so its lowest point is at z = gap): errors of the default
 * quadrature of the image kernel against the strict reference. */
static elem_errs element_errors(hs_mesh *m, int e, double gap)
{
    hs_elem_geom g;
    double xl[3];
    hs_mesh_elem_geom(m, e, &g);
    double z = lowest_point(&g, 400, xl);
    const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, t[3] = {0, 0, gap - z};
    hs_mesh_transform(m, m->node_part[m->elem[6 * e]], I, t);
    hs_mesh_elem_geom(m, e, &g);
    z = lowest_point(&g, 400, xl);
    if (fabs(z - gap) > 1e-12) printf("element moved to z = %g, not %g\n", z, gap);
    hs_layer_elem E;
    hs_layer_elem_init(&E, &g);
    const hs_layer_opts od = hs_layer_opts_default(), o1 = strict(16), o2 = strict(32);
    elem_errs r = {0, 0, 0, 0};
    const int *el = m->elem + 6 * e;
    /* targets: own nodes (kind 0), nodes of the elements sharing a corner (1), points
     * below the lowest point at heights gap/4, gap/2, 3 gap/4 (2) */
    double X[64][3];
    int kind[64], n = 0;
    for (int k = 0; k < 6; k++, n++) {
        memcpy(X[n], m->x + 3 * el[k], sizeof X[n]);
        kind[n] = 0;
    }
    for (int f = 0; f < m->n_elems && n < 58; f++) {
        int shares = 0;
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) shares |= m->elem[6 * f + a] == el[b];
        if (!shares || f == e) continue;
        for (int k = 0; k < 6 && n < 58; k++) {
            int j = m->elem[6 * f + k], dup = 0;
            for (int q = 0; q < 6; q++) dup |= j == el[q];
            for (int q = 6; q < n; q++) dup |= !memcmp(X[q], m->x + 3 * j, sizeof X[q]);
            if (dup) continue;
            memcpy(X[n], m->x + 3 * j, sizeof X[n]);
            kind[n++] = 1;
        }
    }
    for (int s = 1; s <= 3; s++, n++) {
        X[n][0] = xl[0];
        X[n][1] = xl[1];
        X[n][2] = 0.25 * s * z;
        kind[n] = 2;
    }
    for (int q = 0; q < n; q++) {
        double Bd[54] = {0}, B1[54] = {0}, B2[54] = {0};
        hs_layer_integrate(&E, X[q], -1, HS_KERNEL_IMAGE, &od, Bd);
        hs_layer_integrate(&E, X[q], -1, HS_KERNEL_IMAGE, &o1, B1);
        hs_layer_integrate(&E, X[q], -1, HS_KERNEL_IMAGE, &o2, B2);
        double ed = rel_diff(Bd, B2, 54), er = rel_diff(B1, B2, 54);
        double *w = kind[q] == 0 ? &r.own : kind[q] == 1 ? &r.nbr : &r.gap;
        if (ed > *w) *w = ed;
        if (er > r.ref) r.ref = er;
    }
    return r;
}

static double elem_worst[2][4], elem_ref[2][4];

static void element_level(void)
{
    const double gaps[4] = {0.3, 0.1, 0.03, 0.01};
    hs_error err;
    hs_mesh body = {0}, tube = {0};
    double a, b;
    hs_swimmer_body_axes(2.0, &a, &b);
    const double c[3] = {0, 0, 0};
    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, 'A');
    hs_mesh_plan plan = hs_swimmer_mesh_plan(&p);
    hs_helix hx = hs_swimmer_helix(&p);
    if (hs_mesh_spheroid(a, b, c, plan.body_level, 0, &body, &err) ||
        hs_helix_tube(&hx, p.flag_radius, plan.rings, plan.around, 1, &tube, &err)) {
        hs_test(0, "meshes: %s", err.msg);
        return;
    }
    hs_mesh *ms[2] = {&body, &tube};
    const char *name[2] = {"spheroid", "tube"};
    printf("\nimage kernel, one element, default vs strict (eta_near 32) quadrature:\n");
    printf("%-9s %6s %11s %11s %11s %11s\n", "element", "gap", "own nodes", "neighbours",
           "gap points", "ref 16 v 32");
    for (int s = 0; s < 2; s++) {
        int e = lowest_elem(ms[s]);
        for (int k = 0; k < 4; k++) {
            elem_errs r = element_errors(ms[s], e, gaps[k]);
            printf("%-9s %6.2f %11.2e %11.2e %11.2e %11.2e\n", name[s], gaps[k], r.own, r.nbr,
                   r.gap, r.ref);
            elem_worst[s][k] = fmax(r.own, fmax(r.nbr, r.gap));
            elem_ref[s][k] = r.ref;
        }
    }
    hs_mesh_clear(&body);
    hs_mesh_clear(&tube);
}

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* Resistance matrix of the spheroid (semi-axes a along x, b) centred at height h. */
static int resistance(double a, double b, double h, int level, const hs_layer_opts *lo, int wall,
                      double R[36])
{
    hs_mesh m = {0};
    hs_error err;
    const double c[3] = {0, 0, h};
    hs_bem_opts o = hs_bem_opts_default();
    o.wall = wall;
    o.layer = *lo;
    int st = hs_mesh_spheroid(a, b, c, level, 0, &m, &err) || hs_bem_resistance(&m, &o, c, R, &err);
    if (st) printf("error: %s\n", err.msg);
    hs_mesh_clear(&m);
    return st;
}

static double diag_diff(const double *A, const double *B)
{
    double w = 0;
    for (int k = 0; k < 6; k++) w = fmax(w, fabs(A[7 * k] - B[7 * k]) / fabs(B[7 * k]));
    return w;
}

static double body_worst[2][4], sphere_rzz[4]; /* the latter at level 3 */

static void body_level(void)
{
    const double gaps[4] = {0.5, 0.1, 0.05, 0.02};
    const hs_layer_opts od = hs_layer_opts_default(), os = strict(4);
    double a2, b2;
    hs_swimmer_body_axes(2.0, &a2, &b2);
    const double ax[2][2] = {{1, 1}, {a2, b2}};
    const char *name[2] = {"sphere", "spheroid"};
    const int level = 3;
    printf("\nresistance matrix near the wall, %d nodes, default vs strict (eta_near 4) quadrature:\n",
           hs_mesh_spheroid_nodes(level));
    printf("%-9s %6s %12s %12s\n", "body", "gap", "|dR|/|R|", "max diag");
    for (int s = 0; s < 2; s++) {
        double Rd[36], Rs[36];
        if (resistance(ax[s][0], ax[s][1], 10.0, level, &od, 0, Rd) ||
            resistance(ax[s][0], ax[s][1], 10.0, level, &os, 0, Rs))
            hs_test(0, "%s: resistance failed", name[s]);
        printf("%-9s %6s %12.2e %12.2e\n", name[s], "free", rel_diff(Rd, Rs, 36), diag_diff(Rd, Rs));
        for (int k = 0; k < 4; k++) {
            double h = ax[s][1] + gaps[k];
            if (resistance(ax[s][0], ax[s][1], h, level, &od, 1, Rd) ||
                resistance(ax[s][0], ax[s][1], h, level, &os, 1, Rs))
                hs_test(0, "%s: resistance failed", name[s]);
            double e = rel_diff(Rd, Rs, 36), w = diag_diff(Rd, Rs);
            printf("%-9s %6.2f %12.2e %12.2e\n", name[s], gaps[k], e, w);
            body_worst[s][k] = w;
            if (s == 0) sphere_rzz[k] = Rd[14];
        }
    }
}

/* Normal drag of the sphere against Brenner at levels 2-4: the discretisation error. */
static double brenner_err[3][4];

static void brenner_table(void)
{
    const double gaps[4] = {0.5, 0.1, 0.05, 0.02};
    const hs_layer_opts od = hs_layer_opts_default();
    printf("\nsphere normal drag against Brenner (default quadrature), relative error:\n%6s", "gap");
    for (int L = 2; L <= 4; L++) printf(" %9d n", hs_mesh_spheroid_nodes(L));
    printf(" %11s\n", "exact/6 pi");
    for (int k = 0; k < 4; k++) {
        double h = 1 + gaps[k], ex = hs_brenner(h);
        printf("%6.2f", gaps[k]);
        for (int L = 2; L <= 4; L++) {
            double R[36];
            if (L == 3) R[14] = sphere_rzz[k];
            else if (resistance(1, 1, h, L, &od, 1, R)) R[14] = NAN;
            brenner_err[L - 2][k] = fabs(R[14] / (6 * M_PI) - ex) / ex;
            printf(" %11.2e", brenner_err[L - 2][k]);
        }
        printf(" %11.5f\n", ex);
    }
}

/* Parallel drag of the sphere (362 nodes) against Faxen's far-field series. */
static void faxen_trend(void)
{
    const double hs[5] = {2, 3, 4, 6, 8};
    const hs_layer_opts od = hs_layer_opts_default();
    double e[5];
    printf("\nsphere parallel drag against Faxen (362 nodes):\n%6s %12s %12s %10s\n", "h/a", "drag/6 pi",
           "Faxen", "rel. err");
    for (int k = 0; k < 5; k++) {
        double R[36];
        if (resistance(1, 1, hs[k], 3, &od, 1, R)) R[0] = NAN;
        e[k] = fabs(R[0] / (6 * M_PI) - hs_faxen(hs[k])) / hs_faxen(hs[k]);
        printf("%6g %12.8f %12.8f %10.2e\n", hs[k], R[0] / (6 * M_PI), hs_faxen(hs[k]), e[k]);
    }
    /* measured 2.4e-3, 2.3e-4, 4.3e-5, 3.8e-6, 5.6e-7: the series' truncation error
     * falls like (a/h)^6 until the discretisation error is reached */
    int falls = 1;
    for (int k = 1; k < 5; k++) falls &= e[k] < e[k - 1];
    hs_test(falls, "Faxen: the error falls as h grows (%.1e %.1e %.1e %.1e %.1e)", e[0], e[1], e[2], e[3],
            e[4]);
    hs_test(e[0] < 5e-3, "Faxen at h/a = 2: %.1e < 5e-3 (the series is a far-field expansion)", e[0]);
    hs_test(e[4] < 1e-5, "Faxen at h/a = 8: %.1e < 1e-5", e[4]);
}

int main(void)
{
    double t0 = now();
    element_level();
    double t1 = now();
    body_level();
    double t2 = now();
    brenner_table();
    double t3 = now();
    faxen_trend();
    double t4 = now();
    printf("times: element %.2f s, body %.2f s, Brenner %.2f s, Faxen %.2f s\n", t1 - t0, t2 - t1,
           t3 - t2, t4 - t3);

    /* 1. The reference converged (eta_near 16 against 32) far below what is asserted, and
     * the default stays below 5e-4 at every gap down to 0.01: measured at most 1.8e-4
     * (the tube, where the 16-point rule meets the radial map of an element a third of
     * the way round; the kernel alone is resolved much better), and the error does not
     * grow as the gap shrinks (the subdivision about the mirror point follows it). */
    const double egaps[4] = {0.3, 0.1, 0.03, 0.01};
    const char *ename[2] = {"spheroid", "tube"};
    for (int s = 0; s < 2; s++)
        for (int k = 0; k < 4; k++) {
            hs_test(elem_ref[s][k] < 1e-6, "%s element at gap %g: reference converged, %.1e < 1e-6",
                    ename[s], egaps[k], elem_ref[s][k]);
            hs_test(elem_worst[s][k] < 5e-4, "%s element at gap %g: default image quadrature error %.1e < 5e-4",
                    ename[s], egaps[k], elem_worst[s][k]);
        }
    /* The discretisation error of the normal drag (Brenner) grows as the gap shrinks at
     * every level; it falls under refinement at gap 0.5 but not steadily at 0.1 and below
     * (362 nodes beat 642 there: how a vertex or a face meets the wall matters once the
     * lubrication region, of radius ~ sqrt(2 gap a), is about one element), so only the
     * robust parts are asserted.  Measured: 1.1e-3 to 1.7e-3 at gap 0.1, 1e-2 to 2.4e-2 at
     * 0.05, 0.19 to 0.67 at 0.02 (1002 nodes: 5.8e-2, the quadrature contributing 4e-5). */
    hs_test(brenner_err[2][0] < brenner_err[1][0] && brenner_err[1][0] < brenner_err[0][0] &&
                brenner_err[2][0] < 1e-5,
            "Brenner at gap 0.5: error falls with refinement %.1e %.1e %.1e, < 1e-5 at 642 nodes",
            brenner_err[0][0], brenner_err[1][0], brenner_err[2][0]);
    for (int L = 0; L < 3; L++) {
        int grows = 1;
        for (int k = 1; k < 4; k++) grows &= brenner_err[L][k] > brenner_err[L][k - 1];
        hs_test(grows, "Brenner, %d nodes: the error grows as the gap shrinks (%.1e %.1e %.1e %.1e)",
                hs_mesh_spheroid_nodes(L + 2), brenner_err[L][0], brenner_err[L][1], brenner_err[L][2],
                brenner_err[L][3]);
    }
    for (int L = 1; L < 3; L++)
        hs_test(brenner_err[L][1] < 3e-3, "Brenner at gap 0.1, %d nodes: %.1e < 3e-3",
                hs_mesh_spheroid_nodes(L + 2), brenner_err[L][1]);
    /* 2. Quadrature error of whole resistance matrices (same mesh): measured 3e-7 at gap
     * 0.5, 7e-6 at 0.1, 5e-5 at 0.02. */
    const double bgaps[4] = {0.5, 0.1, 0.05, 0.02};
    const char *bname[2] = {"sphere", "spheroid"};
    for (int s = 0; s < 2; s++)
        for (int k = 0; k < 4; k++) {
            double tol = bgaps[k] >= 0.1 ? 2e-5 : 2e-4;
            hs_test(body_worst[s][k] < tol, "%s at gap %g: resistance diagonal, default vs strict quadrature %.1e < %.0e",
                    bname[s], bgaps[k], body_worst[s][k], tol);
        }
    return hs_test_summary();
}

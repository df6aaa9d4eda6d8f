/* The flow around surfaces (flow.h) against closed forms: a translating and a rotating
 * sphere (Stokes), a sphere above the wall (Blake's Stokeslet of its force), the far
 * field of the free swimmer (r^-2), and the points that are not in the fluid.
 * Meshes: the sphere at 362 nodes (level 3; 162 near the wall), shape A's rigid-hook
 * swimmer at 300. */
#include "hookswim/bem.h"
#include "hookswim/flow.h"
#include "hookswim/greens.h"
#include "hookswim/parallel.h"
#include "hookswim/vec3.h"
#include "test_swimmer.h"
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Tractions of the unit sphere at c (mesh level L) moving rigidly with U, Omega about
 * c, with a wall or not: the deflated BEM solve (bem.h).  q[3N] allocated. */
static int sphere_solve(const double c[3], int level, int wall, const double U[3], const double Om[3],
                        hs_mesh *m, double **q)
{
    hs_error err;
    if (hs_mesh_spheroid(1, 1, c, level, 0, m, &err)) return printf("error: %s\n", err.msg), 1;
    const int n = 3 * m->n_nodes;
    double *A = malloc(sizeof(double) * (size_t)n * n);
    *q = malloc(sizeof(double) * n);
    hs_bem_opts o = hs_bem_opts_default();
    o.wall = wall;
    for (int i = 0; i < m->n_nodes; i++) {
        double r[3], w[3];
        hs_v3_sub(r, m->x + 3 * i, c);
        hs_v3_cross(w, Om, r);
        hs_v3_add(*q + 3 * i, U, w);
    }
    int bad = hs_bem_assemble(m, &o, A, n, &err) || hs_bem_solve(n, 1, A, n, *q, n, &err);
    if (bad) printf("error: %s\n", err.msg);
    free(A);
    return bad;
}

/* Stokes: the sphere of radius 1 at the origin, translating with U / rotating with Om. */
static void stokes_translation(const double x[3], const double U[3], double u[3])
{
    double r = hs_v3_norm(x), xu = hs_v3_dot(x, U) / (r * r);
    for (int a = 0; a < 3; a++)
        u[a] = 0.75 / r * (U[a] + xu * x[a]) + 0.25 / (r * r * r) * (U[a] - 3 * xu * x[a]);
}

static void stokes_rotation(const double x[3], const double Om[3], double u[3])
{
    double r = hs_v3_norm(x);
    hs_v3_cross(u, Om, x);
    hs_v3_scale(u, 1 / (r * r * r), u);
}

/* Points on the sphere of radius r in 26 directions (the cube's faces, edges, corners). */
static int shell(double r, double *x)
{
    int n = 0;
    for (int i = -1; i <= 1; i++)
        for (int j = -1; j <= 1; j++)
            for (int k = -1; k <= 1; k++) {
                if (!i && !j && !k) continue;
                double d[3] = {i + 0.1, j - 0.2, k + 0.3}; /* off the mesh's symmetry planes */
                hs_v3_normalize(d);
                hs_v3_scale(x + 3 * n++, r, d);
            }
    return n;
}

static void free_sphere(void)
{
    const double c[3] = {0, 0, 0}, U[3] = {0.3, -0.5, 0.8}, Om[3] = {-0.4, 0.7, 0.2}, zero[3] = {0, 0, 0};
    const double radii[] = {1.001, 1.01, 1.05, 1.1, 1.5, 2, 4, 10, 50}; /* 1e-3 asked from 1.05 on; nearer: the near-singular rules */
    hs_error err;
    for (int kind = 0; kind < 2; kind++) {
        hs_mesh m = {0};
        double *q = NULL;
        hs_flow *f = NULL;
        if (sphere_solve(c, 3, 0, kind ? zero : U, kind ? Om : zero, &m, &q) ||
            hs_flow_create(&m, q, 0, NULL, &f, &err) || hs_flow_add_spheroid(f, c, (double[3]){1, 0, 0}, 1, 1, &err)) {
            hs_test(0, "sphere setup");
            continue;
        }
        const char *name = kind ? "rotating" : "translating";
        char what[200];
        for (size_t k = 0; k < sizeof radii / sizeof *radii; k++) {
            double x[3 * 26], u[3 * 26];
            int n = shell(radii[k], x);
            hs_flow_eval(f, n, x, u, NULL, &err);
            double worst = 0;
            for (int i = 0; i < n; i++) {
                double ue[3], d[3];
                if (kind) stokes_rotation(x + 3 * i, Om, ue);
                else stokes_translation(x + 3 * i, U, ue);
                hs_v3_sub(d, u + 3 * i, ue);
                /* rotation: against the equator's speed |Om|/r^2 (the axis's is zero) */
                double scale = kind ? hs_v3_norm(Om) / (radii[k] * radii[k]) : hs_v3_norm(ue);
                worst = fmax(worst, hs_v3_norm(d) / scale);
            }
            snprintf(what, sizeof what, "%s sphere (362 nodes), r = %g: largest relative error %.2e of 26 points",
                     name, radii[k], worst);
            hs_test(worst <= 1e-3, "%s", what);
        }
        /* on the surface: the nodes move rigidly; and the flow there is the BEM's own
         * (undeflated) operator applied to q */
        const int N = m.n_nodes;
        double *u = malloc(sizeof(double) * 3 * N), *A = malloc(sizeof(double) * 9 * (size_t)N * N);
        unsigned char *mask = malloc((size_t)N);
        hs_flow_eval(f, N, m.x, u, mask, &err);
        hs_bem_opts o = hs_bem_opts_default();
        o.no_deflation = 1;
        hs_bem_assemble(&m, &o, A, 3 * N, &err);
        double worst = 0, op = 0, unorm = 0;
        int fluid = 0;
        for (int i = 0; i < N; i++) {
            double ue[3], w[3], Aq[3] = {0, 0, 0};
            hs_v3_cross(w, kind ? Om : zero, m.x + 3 * i);
            hs_v3_add(ue, kind ? zero : U, w);
            worst = fmax(worst, hs_v3_dist(u + 3 * i, ue) / (kind ? hs_v3_norm(Om) : hs_v3_norm(U)));
            for (int a = 0; a < 3; a++)
                for (int j = 0; j < 3 * N; j++) Aq[a] += A[(size_t)j * 3 * N + 3 * i + a] * q[j];
            op = fmax(op, hs_v3_dist(Aq, u + 3 * i));
            unorm = fmax(unorm, hs_v3_norm(u + 3 * i));
            fluid += mask[i] == HS_FLOW_FLUID;
        }
        snprintf(what, sizeof what, "%s sphere: the %d nodes are evaluated (on the surface, not inside)", name, N);
        hs_test(fluid == N, "%s: %d", what, fluid);
        snprintf(what, sizeof what, "%s sphere: velocity at the nodes = the rigid motion, largest error %.2e", name, worst);
        hs_test(worst <= 1e-3, "%s", what);
        snprintf(what, sizeof what, "%s sphere: flow at the nodes = the BEM matrix times q, to %.2e of |u|", name, op / unorm);
        hs_test(op <= 1e-12 * unorm, "%s", what);
        /* threads: the same numbers on 1 and 2 */
        double x[3 * 26], u1[3 * 26], u2[3 * 26];
        int n = shell(1.02, x);
        hs_parallel_set_threads(1);
        hs_flow_eval(f, n, x, u1, NULL, &err);
        hs_parallel_set_threads(2);
        hs_flow_eval(f, n, x, u2, NULL, &err);
        hs_parallel_set_threads(0);
        hs_test(!memcmp(u1, u2, sizeof u1), "%s sphere: bitwise the same on 1 and 2 threads", name);
        free(u); free(A); free(mask); free(q);
        hs_flow_free(f);
        hs_mesh_clear(&m);
    }
}

/* (1 + (1/6) Laplacian_y) G(x, y) F / (8 pi): a sphere's exact far field in free space
 * (the Laplacian by central differences), with Blake's tensor above the wall. */
static void sphere_far(const double x[3], const double y[3], const double F[3], double u[3])
{
    const double h = 1e-2;
    double G[9], Gs[9] = {0};
    hs_blake(x, y, G);
    for (int k = 0; k < 3; k++)
        for (int s = -1; s <= 1; s += 2) {
            double ys[3], Gk[9];
            hs_v3_copy(ys, y);
            ys[k] += s * h;
            hs_blake(x, ys, Gk);
            for (int l = 0; l < 9; l++) Gs[l] += (Gk[l] - G[l]) / (h * h);
        }
    for (int a = 0; a < 3; a++) {
        u[a] = 0;
        for (int b = 0; b < 3; b++) u[a] += (G[3 * a + b] + Gs[3 * a + b] / 6) * F[b] / (8 * M_PI);
    }
}

/* The sphere (362 nodes) at height H above the wall, translating along and towards it;
 * returns the largest difference from Blake's far field 40 radii away (relative to the
 * largest |u| there).  That difference is not the BEM's: a sphere is no point force, and
 * the wall's reflected flow strains it, which adds a stresslet of relative strength
 * (a/h)^3 (measured: 4.7e-3 at h = 4, 6.9e-4 at h = 8). */
static double wall_sphere(double H)
{
    const double c[3] = {0, 0, H}, U[3] = {1, 0, 0.5}, zero[3] = {0, 0, 0};
    hs_error err;
    hs_mesh m = {0};
    double *q = NULL;
    hs_flow *f = NULL;
    if (sphere_solve(c, 3, 1, U, zero, &m, &q) || hs_flow_create(&m, q, 1, NULL, &f, &err) ||
        hs_flow_add_spheroid(f, c, (double[3]){0, 0, 1}, 1, 1, &err)) {
        hs_test(0, "wall sphere setup");
        return NAN;
    }
    const int N = m.n_nodes;
    double *w = malloc(sizeof(double) * N), F[3] = {0, 0, 0}, x[3 * 64], u[3 * 64];
    hs_mesh_node_weights(&m, w, NULL, NULL);
    for (int j = 0; j < N; j++) hs_v3_axpy(F, w[j], q + 3 * j);
    free(w);
    /* on the wall under the sphere and around it */
    int n = 0;
    for (int i = 0; i < 8; i++) hs_v3_set(x + 3 * n++, 0.7 * i - 1.3, 0.4 * i - 0.9, 0);
    hs_flow_eval(f, n, x, u, NULL, &err);
    double worst = 0;
    for (int i = 0; i < n; i++) worst = fmax(worst, hs_v3_norm(u + 3 * i));
    hs_test(worst <= 1e-12 * hs_v3_norm(U), "sphere at h = %g above the wall: |u| on the wall <= %.2e |U|", H,
            worst / hs_v3_norm(U));
    /* towards the wall (no slip, incompressible): the tangential flow falls like z, the
     * normal flow like z^2 */
    n = 0;
    for (int i = 1; i <= 2; i++) hs_v3_set(x + 3 * n++, 1.5, 0.5, 0.005 * i);
    hs_flow_eval(f, n, x, u, NULL, &err);
    char what[200];
    snprintf(what, sizeof what, "sphere at h = %g: tangential |u| at z = 0.01 over z = 0.005 (u ~ z)", H);
    hs_test_rel(hypot(u[3], u[4]) / hypot(u[0], u[1]), 2, 0.015, what);
    snprintf(what, sizeof what, "sphere at h = %g: normal u at z = 0.01 over z = 0.005 (u ~ z^2)", H);
    hs_test_rel(u[5] / u[2], 4, 0.03, what);
    /* far field: Blake's Stokeslet of the sphere's force at its centre (with its
     * degenerate quadrupole), at the sphere's height and above it, 5 to 40 radii away */
    const double dist[] = {5, 10, 20, 40};
    double e = 0, um = 0;
    for (size_t k = 0; k < sizeof dist / sizeof *dist; k++) {
        n = 0;
        for (int i = 0; i < 8; i++) {
            double t = 2 * M_PI * (i + 0.3) / 8;
            hs_v3_set(x + 3 * n++, dist[k] * cos(t), dist[k] * sin(t), H);
            hs_v3_set(x + 3 * n++, dist[k] * cos(t) / M_SQRT2, dist[k] * sin(t) / M_SQRT2, H + dist[k] / M_SQRT2);
        }
        hs_flow_eval(f, n, x, u, NULL, &err);
        e = um = 0;
        for (int i = 0; i < n; i++) {
            double ue[3];
            sphere_far(x + 3 * i, c, F, ue);
            e = fmax(e, hs_v3_dist(u + 3 * i, ue));
            um = fmax(um, hs_v3_norm(ue));
        }
        hs_test(e <= (H < 6 ? 1.5e-2 : 3e-3) * um,
                "sphere at h = %g above the wall, %g radii away: Blake's far field to %.2e of the largest |u|", H,
                dist[k], e / um);
    }
    free(q);
    hs_flow_free(f);
    hs_mesh_clear(&m);
    return e / um;
}

/* The deflated system (bem.h) solved S q + n_i (nw . q)_p ell_p/S_p = u, so the single
 * layer of q at a node of part p is u less alpha[p] n_i: the normals n[3N] of m's nodes
 * and alpha[p] (parts 0 and 1) for tractions q. */
static void deflation_term(const hs_mesh *m, const double *q, double *n, double alpha[2])
{
    const int N = m->n_nodes;
    double *nw = malloc(sizeof(double) * 3 * N), *wt = malloc(sizeof(double) * N), flux[2] = {0, 0};
    hs_mesh_node_normals(m, n);
    hs_mesh_node_weights(m, wt, NULL, nw);
    for (int j = 0; j < N; j++) flux[m->node_part[j]] += hs_v3_dot(nw + 3 * j, q + 3 * j);
    for (int p = 0; p < 2; p++) {
        double S = hs_mesh_area(m, p);
        alpha[p] = S > 0 ? sqrt(S / (4 * M_PI)) / S * flux[p] : 0;
    }
    free(nw);
    free(wt);
}

/* The flow at the swimmer's nodes (body frame) against the rigid motion of the body and,
 * with flag, of the rigid hook's flagellum (U + (Omega + omega_M e^B) x x), less the
 * deflation's normal term of each part (bem.h; its size is printed: the part of the
 * boundary velocity the discrete operator misses, falling with the mesh: 1.9e-2, 1.2e-3,
 * 2.0e-4 of |U^B| on the elastic swimmer's body at 300, 548, 1000 nodes). */
static void nodes_rigid(const hs_flow *f, const hs_rates *r, int flag, double *u)
{
    const hs_mesh *m = hs_flow_mesh(f);
    const int N = m->n_nodes;
    hs_error err;
    hs_flow_eval(f, N, m->x, u, NULL, &err);
    double *nn = malloc(sizeof(double) * 3 * N), alpha[2], worst[2] = {0, 0}, Un = hs_v3_norm(r->U);
    deflation_term(m, hs_flow_tractions(f), nn, alpha);
    for (int i = 0; i < N; i++) {
        int part = m->node_part[i];
        if (part == 1 && !flag) continue;
        double w[3], ue[3];
        hs_v3_copy(w, r->Omega);
        if (part == 1) w[0] += r->omega_M;
        hs_v3_cross(ue, w, m->x + 3 * i);
        hs_v3_add(ue, ue, r->U);
        hs_v3_axpy(ue, -alpha[part], nn + 3 * i);
        worst[part] = fmax(worst[part], hs_v3_dist(ue, u + 3 * i) / Un);
    }
    const char *model = flag ? "rigid" : "elastic";
    hs_test(worst[0] <= 1e-8, "%s hook, 300 nodes: the flow at the body's nodes is its rigid motion less %.2e |U^B| n, to %.2e",
            model, fabs(alpha[0]) / Un, worst[0]);
    if (flag)
        hs_test(worst[1] <= 1e-8, "%s hook: the flow at the flagellum's nodes is its rigid motion less %.2e |U^B| n, to %.2e",
                model, fabs(alpha[1]) / Un, worst[1]);
    free(nn);
}

/* The free swimmer (300 nodes): its surfaces move rigidly (the elastic hook: a bent
 * one, its body); the rigid hook's also: u ~ r^-2 far away (force- and torque-free: a
 * stresslet), the exponent fitted over r = 20 .. 200, the masks, and above the wall. */
static void swimmer(hs_hook_model model)
{
    hs_error err;
    hs_swimmer *s = NULL;
    hs_dynamics *d = NULL, *wd = NULL;
    hs_flow *f = NULL;
    const int rigid = model == HS_HOOK_RIGID;
    const hs_hook_state h = {.n = {0.01, 0, 0}, .m = {0.05, 0.02, -1}, .phi = 0.3};
    hs_rates r;
    if (test_swimmer(model, 300, &s, &d, &wd) || hs_flow_of_state(d, &h, NULL, NULL, &f, &r, &err)) {
        printf("error: %s\n", err.msg);
        hs_test(0, "swimmer setup");
        goto end;
    }
    /* on the surfaces: the body and the flagellum move rigidly (abar/tau: the units of
     * the rates) */
    double *un = malloc(sizeof(double) * 3 * hs_flow_mesh(f)->n_nodes);
    nodes_rigid(f, &r, rigid, un);
    free(un);
    if (!rigid) goto end;
    /* the mean speed over a shell of radius r about the middle of the swimmer */
    const hs_mesh *m = hs_flow_mesh(f);
    double lo[3], hi[3], mid[3];
    for (int a = 0; a < 3; a++) lo[a] = hi[a] = m->x[a];
    for (int i = 0; i < m->n_nodes; i++)
        for (int a = 0; a < 3; a++) {
            lo[a] = fmin(lo[a], m->x[3 * i + a]);
            hi[a] = fmax(hi[a], m->x[3 * i + a]);
        }
    for (int a = 0; a < 3; a++) mid[a] = 0.5 * (lo[a] + hi[a]);
    const int nr = 7;
    double lr[7], lu[7];
    for (int k = 0; k < nr; k++) {
        double rad = 20 * pow(10.0, k / (nr - 1.0)), x[3 * 26], u[3 * 26], sum = 0;
        int n = shell(rad, x);
        for (int i = 0; i < n; i++) hs_v3_add(x + 3 * i, x + 3 * i, mid);
        hs_flow_eval(f, n, x, u, NULL, &err);
        for (int i = 0; i < n; i++) sum += hs_v3_dot(u + 3 * i, u + 3 * i);
        lr[k] = log(rad);
        lu[k] = 0.5 * log(sum / n);
    }
    double mx = 0, my = 0, sxy = 0, sxx = 0;
    for (int k = 0; k < nr; k++) {
        mx += lr[k] / nr;
        my += lu[k] / nr;
    }
    for (int k = 0; k < nr; k++) {
        sxy += (lr[k] - mx) * (lu[k] - my);
        sxx += (lr[k] - mx) * (lr[k] - mx);
    }
    hs_test_abs(sxy / sxx, -2, 0.05, "free swimmer (rigid hook, 300 nodes): exponent of the rms speed over r = 20 .. 200");
    /* masks: inside the body, inside the tube, and no NaN anywhere on a line through both */
    const hs_swimmer *sw = hs_dynamics_swimmer(d);
    hs_hook_pose pose;
    hs_dynamics_pose(d, &h, &pose, NULL, &err);
    double c[3], y[3];
    hs_helix_eval(&sw->helix, 0.5 * sw->helix.z_end, y, NULL, NULL);
    hs_m3_apply(c, pose.R, y);
    hs_v3_add(c, c, pose.t);
    double pts[3 * 4] = {-sw->a, 0, 0, -0.2, 0.1, 0.1, 0, 0, 0, 0, 0, 0}, u[3 * 4];
    hs_v3_copy(pts + 6, c);
    hs_v3_set(pts + 9, c[0] + 0.9 * sw->p.flag_radius, c[1], c[2]);
    unsigned char mask[4];
    hs_flow_eval(f, 4, pts, u, mask, &err);
    hs_test(mask[0] == HS_FLOW_INSIDE && mask[1] == HS_FLOW_INSIDE, "the body's centre and a point near its pole are masked (%d %d)",
            mask[0], mask[1]);
    hs_test(mask[2] == HS_FLOW_INSIDE && mask[3] == HS_FLOW_INSIDE,
            "the flagellum's centreline and a point 0.9 radii off it are masked (%d %d)", mask[2], mask[3]);
    enum { NL = 2001 };
    static double xl[3 * NL], ul[3 * NL];
    static unsigned char ml[NL];
    for (int i = 0; i < NL; i++) hs_v3_set(xl + 3 * i, -5 + 15.0 * i / (NL - 1), c[1], c[2]);
    hs_flow_eval(f, NL, xl, ul, ml, &err);
    int finite = 1, in = 0;
    for (int i = 0; i < 3 * NL; i++) finite &= isfinite(ul[i]) != 0;
    for (int i = 0; i < NL; i++) in += ml[i] != HS_FLOW_FLUID;
    hs_test(finite && in > 0, "a line of %d points through the body and the tube: no NaN, %d masked", NL, in);
    hs_flow_free(f);
    /* above the wall (x^B 3 abar up, e^B along x, tilted 0.2 rad down): u = 0 on the
     * wall, and the rates as hs_dynamics_rates gives them at that pose */
    const double xB[3] = {0, 0, 3}, c2 = cos(0.2), s2 = sin(0.2);
    const double Q[9] = {c2, 0, -s2, 0, 1, 0, s2, 0, c2};
    hs_rates rw, rd;
    double xw[3 * 8], uw[3 * 8];
    for (int i = 0; i < 8; i++) hs_v3_set(xw + 3 * i, -6 + 2.0 * i, 0.5, 0);
    if (hs_flow_of_state(wd, &h, xB, Q, &f, &rw, &err) || hs_dynamics_rates(wd, &h, &rd, &err) ||
        hs_flow_eval(f, 8, xw, uw, NULL, &err)) {
        printf("error: %s\n", err.msg);
        hs_test(0, "swimmer above the wall");
    } else {
        double um = 0;
        for (int i = 0; i < 8; i++) um = fmax(um, hs_v3_norm(uw + 3 * i));
        hs_test(um <= 1e-12 * hs_v3_norm(rw.U), "swimmer above the wall: |u| on the wall <= %.2e |U^B|",
                um / hs_v3_norm(rw.U));
        hs_test(hs_v3_dist(rw.U, rd.U) <= 1e-12 * hs_v3_norm(rd.U), "swimmer above the wall: the flow's rates are the dynamics'");
    }
end:
    hs_flow_free(f);
    hs_dynamics_free(d);
    hs_dynamics_free(wd);
    hs_swimmer_free(s);
}

/* A sphere (162 nodes) 0.1 radii above the wall: the flow at the nodes is the BEM's
 * operator with Blake's tensor (the image part's near-singular rules included), and the
 * points below the wall are masked. */
static void near_wall(void)
{
    const double c[3] = {0, 0, 1.1}, U[3] = {1, 0, 0.3}, zero[3] = {0, 0, 0};
    hs_error err;
    hs_mesh m = {0};
    double *q = NULL;
    hs_flow *f = NULL;
    if (sphere_solve(c, 2, 1, U, zero, &m, &q) || hs_flow_create(&m, q, 1, NULL, &f, &err)) {
        hs_test(0, "near-wall setup");
        return;
    }
    const int N = m.n_nodes;
    double *u = malloc(sizeof(double) * 3 * N), *A = malloc(sizeof(double) * 9 * (size_t)N * N);
    hs_flow_eval(f, N, m.x, u, NULL, &err);
    hs_bem_opts o = hs_bem_opts_default();
    o.no_deflation = o.wall = 1;
    hs_bem_assemble(&m, &o, A, 3 * N, &err);
    /* the velocity at the nodes less the deflation's term (zero to rounding for the free
     * sphere above, not so close to the wall) */
    double *n = malloc(sizeof(double) * 3 * N), al[2];
    deflation_term(&m, q, n, al);
    const double alpha = al[0];
    double op = 0, rigid = 0, normal = 0;
    for (int i = 0; i < N; i++) {
        double Aq[3] = {0, 0, 0}, r[3];
        for (int a = 0; a < 3; a++)
            for (int j = 0; j < 3 * N; j++) Aq[a] += A[(size_t)j * 3 * N + 3 * i + a] * q[j];
        op = fmax(op, hs_v3_dist(Aq, u + 3 * i));
        hs_v3_sub(r, U, u + 3 * i);
        hs_v3_axpy(r, -alpha, n + 3 * i);
        rigid = fmax(rigid, hs_v3_norm(r));
        normal = fmax(normal, fabs(alpha));
    }
    hs_test(op <= 1e-12 * hs_v3_norm(U), "sphere 0.1 above the wall: flow at the nodes = the BEM matrix times q, to %.2e",
            op / hs_v3_norm(U));
    hs_test(rigid <= 1e-12 * hs_v3_norm(U),
            "sphere 0.1 above the wall: velocity at the nodes = U less the deflation's normal term (%.2e |U|) to %.2e",
            normal / hs_v3_norm(U), rigid / hs_v3_norm(U));
    free(n);
    free(u);
    free(A);
    double x[6] = {0.5, 0.2, -0.3, 0.5, 0.2, -1e-300}, v[6] = {1, 1, 1, 1, 1, 1};
    unsigned char mask[2];
    hs_flow_eval(f, 2, x, v, mask, &err);
    int zero_u = 1;
    for (int i = 0; i < 6; i++) zero_u &= v[i] == 0;
    hs_test(mask[0] == HS_FLOW_BELOW && mask[1] == HS_FLOW_BELOW && zero_u,
            "points below the wall are masked (%d %d) with u = 0", mask[0], mask[1]);
    free(q);
    hs_flow_free(f);
    hs_mesh_clear(&m);
}

int main(void)
{
    free_sphere();
    double e4 = wall_sphere(4), e8 = wall_sphere(8), p = log2(e4 / e8);
    hs_test(p >= 2.5 && p <= 3.5, "the difference from Blake's far field falls like h^-%.2f (the stresslet's 3)", p);
    swimmer(HS_HOOK_RIGID);
    swimmer(HS_HOOK_KIRCHHOFF);
    near_wall();
    return hs_test_summary();
}

/* The matrix assembly's fast paths against plain ones.
 *
 * 1. The vectorised rules of the wall image kernel (layer.c) against the same 7- and
 *    16-point rules summed point by point with greens.h's hs_blake_image, for every
 *    element of the swimmer's mesh above the wall and targets at its nodes (every third),
 *    the lowest node 0.2 and 0.02 abar above the wall: equal to 1e-13 relative.
 * 2. Threads (parallel.h): the image part, the body-flagellum blocks and a whole
 *    hs_bem_assemble with the wall, on 1, 2 and 3 threads: the same bytes.
 * 3. Covariance: G(Q x, Q y) = Q G(x, y) Q^T, so the free-space matrix of a part assembled
 *    after a rotation equals the one assembled before it, turned block by block (what
 *    dynamics.c relies on for the body's and the flagellum's own blocks), to rounding: the
 *    subdivision of near-singular pieces must not depend on the frame (layer.c breaks the
 *    ties between equally long sides by their order, not by rounding; before that the
 *    flagellum's block differed by 5.5e-7 of its largest entry). */
#include "hookswim/bem.h"
#include "hookswim/greens.h"
#include "hookswim/layer.h"
#include "hookswim/parallel.h"
#include "hookswim/quadrature.h"
#include "hookswim/swimmer.h"
#include "hookswim/vec3.h"
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The rule r on element g for target x0, point by point: B_k += w J N_k image(x0, x). */
static void scalar_image_rule(const hs_elem_geom *g, const hs_tri_rule *r, const double x0[3],
                              double B[54])
{
    for (int p = 0; p < r->n; p++) {
        double x[3], N[6], G[9], xi = r->p[3 * p], eta = r->p[3 * p + 1];
        double wJ = r->p[3 * p + 2] * hs_elem_map(g, xi, eta, x, NULL, NULL);
        hs_shape6(xi, eta, N);
        hs_blake_image(x0, x, G);
        for (int k = 0; k < 6; k++)
            for (int c = 0; c < 9; c++) B[9 * k + c] += wJ * N[k] * G[c];
    }
}

/* Largest |B - R| / |R| (per element and target) of the vectorised image rule with n
 * points (7 or 16) against the scalar one, over the mesh's elements and the targets at
 * every node. */
static double image_rule_error(const hs_mesh *m, int n)
{
    hs_layer_opts o = hs_layer_opts_default();
    o.eta_near = 0; /* the cached rule for every pair */
    o.eta_far = n == 7 ? 0 : INFINITY;
    const hs_tri_rule *r = n == 7 ? hs_tri_rule7() : hs_tri_rule16();
    double worst = 0;
    for (int e = 0; e < m->n_elems; e++) {
        hs_elem_geom g;
        hs_layer_elem E;
        hs_mesh_elem_geom(m, e, &g);
        hs_layer_elem_init(&E, &g);
        for (int i = 0; i < m->n_nodes; i += 3) {
            double B[54] = {0}, R[54] = {0}, d = 0, s = 0;
            hs_layer_integrate(&E, m->x + 3 * i, -1, HS_KERNEL_IMAGE, &o, B);
            scalar_image_rule(&g, r, m->x + 3 * i, R);
            for (int k = 0; k < 54; k++) {
                d += (B[k] - R[k]) * (B[k] - R[k]);
                s += R[k] * R[k];
            }
            worst = fmax(worst, sqrt(d / s));
        }
    }
    return worst;
}

/* The swimmer's mesh (rigid-hook geometry, default resolution), level, its lowest node at
 * height h. */
static int swimmer_mesh(double h, hs_mesh *m)
{
    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, 'A');
    p.hook_model = HS_HOOK_RIGID;
    hs_swimmer *s;
    hs_error err;
    if (hs_swimmer_create(&p, &s, &err) || hs_swimmer_rigid_mesh(s, m, &err)) {
        printf("swimmer: %s\n", err.msg);
        return 1;
    }
    hs_swimmer_free(s);
    double zmin = INFINITY;
    for (int i = 0; i < m->n_nodes; i++) zmin = fmin(zmin, m->x[3 * i + 2]);
    const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, t[3] = {0, 0, h - zmin};
    hs_mesh_transform(m, 0, I, t);
    hs_mesh_transform(m, 1, I, t);
    return 0;
}

/* Largest |R A R^T - A'| over the largest |A| for the free-space matrix A of part `part` of
 * m (alone) and A' of the same part turned by R. */
static double covariance_error(const hs_mesh *m, int part, const double R[9])
{
    hs_mesh a = {0}, b = {0};
    hs_error err;
    double e = INFINITY;
    if (hs_mesh_append(&a, m, &err) || hs_mesh_append(&b, m, &err)) return e;
    const double t[3] = {0.3, -0.2, 0.1};
    hs_mesh_transform(&b, part, R, t);
    const int N = m->n_nodes, n = 3 * N;
    double *A = calloc((size_t)n * n, sizeof(double)), *B = calloc((size_t)n * n, sizeof(double));
    hs_bem_opts o = hs_bem_opts_default();
    o.no_deflation = 1;
    if (A && B && !hs_bem_assemble_parts(&a, &o, part, part, A, n, &err) &&
        !hs_bem_assemble_parts(&b, &o, part, part, B, n, &err)) {
        double num = 0, den = 0;
        for (int jb = 0; jb < N; jb++)
            for (int ib = 0; ib < N; ib++)
                for (int r = 0; r < 3; r++)
                    for (int c = 0; c < 3; c++) {
                        double v = 0; /* (R A_blk R^T)_rc */
                        for (int k = 0; k < 3; k++)
                            for (int l = 0; l < 3; l++)
                                v += R[3 * r + k] * A[(size_t)(3 * jb + l) * n + 3 * ib + k] * R[3 * c + l];
                        num = fmax(num, fabs(v - B[(size_t)(3 * jb + c) * n + 3 * ib + r]));
                        den = fmax(den, fabs(v));
                    }
        e = num / den;
    }
    free(A);
    free(B);
    hs_mesh_clear(&a);
    hs_mesh_clear(&b);
    return e;
}

enum { IMAGE, CROSS, WHOLE };

/* One of the three assemblies on `threads` threads into A (n x n, zeroed first). */
static hs_status assemble(const hs_mesh *m, int what, int threads, double *A, int n)
{
    hs_bem_opts o = hs_bem_opts_default();
    o.wall = 1;
    hs_error err;
    hs_parallel_set_threads(threads);
    memset(A, 0, sizeof(double) * (size_t)n * n);
    hs_status st = what == IMAGE ? hs_bem_assemble_image(m, &o.layer, A, n, &err)
                 : what == WHOLE ? hs_bem_assemble(m, &o, A, n, &err)
                                 : (hs_bem_assemble_parts(m, &o, 0, 1, A, n, &err) ||
                                    hs_bem_assemble_parts(m, &o, 1, 0, A, n, &err));
    if (st) printf("assembly: %s\n", err.msg);
    return st;
}

int main(void)
{
    static const double heights[2] = {0.2, 0.02}; /* the lowest node's */
    hs_mesh m[2] = {{0}, {0}};
    for (int k = 0; k < 2; k++)
        if (swimmer_mesh(heights[k], &m[k])) return 1;

    for (int k = 0; k < 2; k++)
        for (int n = 7; n <= 16; n += 9) {
            double e = image_rule_error(&m[k], n);
            hs_test(e < 1e-13, "image kernel, vectorised %d-point rule against the scalar one, "
                    "lowest node at %g: largest relative difference %.2e (< 1e-13)", n, heights[k], e);
        }

    const int n = 3 * m[1].n_nodes;
    double *A1 = malloc(sizeof(double) * (size_t)n * n), *A = malloc(sizeof(double) * (size_t)n * n);
    if (!A1 || !A) return 1;
    static const char *name[] = {"image part", "body-flagellum blocks", "whole matrix (wall)"};
    for (int what = IMAGE; what <= WHOLE; what++) {
        if (assemble(&m[1], what, 1, A1, n)) return 1;
        for (int t = 2; t <= 3; t++) {
            if (assemble(&m[1], what, t, A, n)) return 1;
            hs_test(!memcmp(A, A1, sizeof(double) * (size_t)n * n),
                    "%s, lowest node at %g: %d threads give the bytes of 1", name[what], heights[1], t);
        }
    }
    hs_parallel_set_threads(0);
    free(A1); free(A);
    static const double axes[2][3] = {{0.3, -0.5, 0.8}, {-1.9, 0.4, 0.2}};
    for (int part = 0; part < 2; part++)
        for (int k = 0; k < 2; k++) {
            double R[9];
            hs_m3_rotation(R, axes[k]);
            double e = covariance_error(&m[0], part, R);
            hs_test(e < 1e-11, "free-space block of the %s assembled turned = turned after assembly: %.2e "
                    "of its largest entry (< 1e-11)", part ? "flagellum" : "body", e);
        }
    for (int k = 0; k < 2; k++) hs_mesh_clear(&m[k]);
    return hs_test_summary();
}

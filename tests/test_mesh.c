/* Meshes and quadrature: rule exactness, the spheroid's and the tube's area and volume
 * (orientation outward everywhere), node counts, singular integrals converged. */
#include "hookswim/helix.h"
#include "hookswim/layer.h"
#include "hookswim/mesh.h"
#include "hookswim/quadrature.h"
#include "hookswim/swimmer.h"
#include "hookswim/vec3.h"
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static double fact(int n) { return n <= 1 ? 1 : n * fact(n - 1); }

static void rules(void)
{
    const hs_tri_rule *r[2] = {hs_tri_rule7(), hs_tri_rule16()};
    for (int k = 0; k < 2; k++) {
        double worst = 0;
        for (int i = 0; i <= r[k]->degree; i++)
            for (int j = 0; i + j <= r[k]->degree; j++) {
                double q = 0;
                for (int p = 0; p < r[k]->n; p++)
                    q += r[k]->p[3 * p + 2] * pow(r[k]->p[3 * p], i) * pow(r[k]->p[3 * p + 1], j);
                worst = fmax(worst, fabs(q - fact(i) * fact(j) / fact(i + j + 2)));
            }
        hs_test(worst < 1e-14, "%d-point triangle rule exact to degree %d (%.1e)", r[k]->n, r[k]->degree, worst);
    }
    double x[10], w[10], worst = 0;
    hs_gauss_legendre(10, x, w);
    for (int d = 0; d < 20; d++) {
        double q = 0;
        for (int i = 0; i < 10; i++) q += w[i] * pow(x[i], d);
        worst = fmax(worst, fabs(q - 1.0 / (d + 1)));
    }
    hs_test(worst < 1e-14, "10-point Gauss-Legendre exact to degree 19 (%.1e)", worst);
}

/* Volume by the divergence theorem, V = (1/3) int x.n dS, and the largest inward normal. */
static double volume(const hs_mesh *m, int *inward)
{
    const hs_tri_rule *q = hs_tri_rule16();
    double V = 0;
    *inward = 0;
    for (int e = 0; e < m->n_elems; e++) {
        hs_elem_geom g;
        hs_mesh_elem_geom(m, e, &g);
        double c[3], cen[3] = {0, 0, 0}, a[3], b[3], n[3];
        for (int k = 0; k < 6; k++) hs_v3_axpy(cen, 1.0 / 6, g.C + 3 * k);
        hs_elem_map(&g, 1.0 / 3, 1.0 / 3, c, a, b);
        hs_v3_cross(n, a, b);
        double d[3];
        hs_v3_sub(d, c, cen);
        if (hs_v3_dot(d, n) <= 0) (*inward)++;
        for (int p = 0; p < q->n; p++) {
            double x[3];
            hs_elem_map(&g, q->p[3 * p], q->p[3 * p + 1], x, a, b);
            hs_v3_cross(n, a, b);
            V += q->p[3 * p + 2] * hs_v3_dot(x, n) / 3;
        }
    }
    return V;
}

int main(void)
{
    rules();
    hs_error err;
    hs_mesh m = {0};
    const double b = pow(2.0, -1.0 / 3), a = 2 * b, c0[3] = {0.3, -0.1, 0.2};
    hs_mesh_spheroid(a, b, c0, 3, 0, &m, &err);
    hs_test(m.n_nodes == hs_mesh_spheroid_nodes(3) && m.n_elems == 180, "spheroid level 3: %d nodes, %d elements",
            m.n_nodes, m.n_elems);
    int inward;
    double V = volume(&m, &inward);
    hs_test_rel(V, 4 * M_PI / 3, 3e-4, "spheroid (a b^2 = 1) volume 4 pi/3");
    hs_test(inward == 0, "spheroid elements all face outward (%d inward)", inward);
    double e = sqrt(1 - b * b / (a * a)), S = 2 * M_PI * b * b * (1 + a / (b * e) * asin(e));
    hs_test_rel(hs_mesh_area(&m, -1), S, 1e-4, "spheroid area");

    /* A straight tube: exact cylinder with hemispherical caps */
    hs_helix h = {.amplitude = 0, .pitch = 2, .kE = 0, .phase = 0, .hand = 1, .z_end = 3};
    const double r = 0.05;
    hs_helix_tube(&h, r, 21, 4, 1, &m, &err);
    hs_test(m.n_nodes == 8 * 21 + 10, "tube node count %d", m.n_nodes);
    V = volume(&m, &inward);
    hs_test_rel(V, M_PI * r * r * 3 + 4 * M_PI * r * r * r / 3, 2e-3, "capped straight tube volume");
    hs_test(inward == 0, "tube elements all face outward (%d inward)", inward);
    hs_test_rel(hs_mesh_area(&m, -1), 2 * M_PI * r * 3 + 4 * M_PI * r * r, 2e-3, "capped straight tube area");

    /* Shape A's helix: the tube mesh is closed (int n dS = 0) and its contour length right */
    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, 'A');
    hs_helix hx = hs_swimmer_helix(&p);
    double k = 2 * M_PI / p.flag_pitch;
    hs_test_rel(hs_helix_arclength(&hx, hx.z_end), hx.z_end * sqrt(1 + pow(k * p.flag_amplitude, 2)), 1e-12,
                "constant-amplitude helix arc length");
    p.flag_length_measure = HS_LENGTH_CONTOUR;
    hx = hs_swimmer_helix(&p);
    hs_test_rel(hs_helix_arclength(&hx, hx.z_end), p.flag_length, 1e-12, "contour length measure");
    hs_helix_tube(&hx, p.flag_radius, 47, 4, 1, &m, &err);
    double *w = malloc(sizeof(double) * m.n_nodes), *nw = malloc(sizeof(double) * 3 * m.n_nodes);
    hs_mesh_node_weights(&m, w, NULL, nw);
    double flux[3] = {0, 0, 0}, area = 0;
    for (int i = 0; i < m.n_nodes; i++) {
        hs_v3_axpy(flux, 1, nw + 3 * i);
        area += w[i];
    }
    hs_test(hs_v3_norm(flux) < 1e-6 * area, "helical tube closed: |int n dS| = %.1e", hs_v3_norm(flux));
    V = volume(&m, &inward);
    hs_test(inward == 0, "helical tube elements all face outward (%d inward)", inward);
    hs_test_rel(V, M_PI * r * r * p.flag_length + 4 * M_PI * pow(p.flag_radius, 3) / 3, 2e-3,
                "helical tube volume (Pappus: pi r^2 times contour length)");

    /* Singular and near-singular integrals at the default settings against a strict
     * reference, for every node of the tube (the hardest elements) */
    hs_layer_opts def = hs_layer_opts_default(), ref = def;
    ref.n_duffy = 24;
    ref.max_aspect = 1.5;
    ref.eta_near = 3;
    ref.eta_far = 8;
    double worst = 0, scale = 0;
    for (int i = 0; i < m.n_nodes; i += 7) {
        for (int el = 0; el < m.n_elems; el++) {
            hs_elem_geom g;
            hs_layer_elem E;
            hs_mesh_elem_geom(&m, el, &g);
            hs_layer_elem_init(&E, &g);
            if (hs_v3_dist(E.centroid, m.x + 3 * i) > 1.0) continue;
            int loc = -1;
            for (int kk = 0; kk < 6; kk++)
                if (m.elem[6 * el + kk] == i) loc = kk;
            double B0[54] = {0}, B1[54] = {0};
            hs_layer_integrate(&E, m.x + 3 * i, loc, HS_KERNEL_FREE, &def, B0);
            hs_layer_integrate(&E, m.x + 3 * i, loc, HS_KERNEL_FREE, &ref, B1);
            for (int q = 0; q < 54; q++) {
                worst = fmax(worst, fabs(B0[q] - B1[q]));
                scale = fmax(scale, fabs(B1[q]));
            }
        }
    }
    hs_test(worst < 1e-4 * scale, "tube element integrals at default quadrature: largest error %.1e of %.2f",
            worst, scale);
    free(w);
    free(nw);
    hs_mesh_clear(&m);
    return hs_test_summary();
}

/* flow_plane.c - the planes through a swimmer on which its flow is shown (flow_plane.h). */
#include "hookswim/flow_plane.h"

#include "hookswim/vec3.h"

#include <math.h>
#include <string.h>

/* A unit horizontal vector along v (v's part normal to z), or fallback when v is vertical. */
static void horizontal_along(const double v[3], const double fallback[3], double out[3])
{
    hs_v3_set(out, v[0], v[1], 0);
    if (hs_v3_normalize(out) < 1e-9) hs_v3_copy(out, fallback);
}

/* The extent of the swimmer's nodes along a (for the default window). */
static double extent(const hs_mesh *m, const double a[3])
{
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < m->n_nodes; i++) {
        double s = hs_v3_dot(m->x + 3 * i, a);
        lo = fmin(lo, s);
        hi = fmax(hi, s);
    }
    return hi - lo;
}

/* The centre and axes. */
static void orient(hs_flow_plane_kind kind, const hs_movie_sample *smp, const hs_mesh *m, const hs_hook_pose *pose,
                   double height, hs_flow_plane *pl)
{
    const double ez[3] = {0, 0, 1}, ex[3] = {1, 0, 0};
    double eB[3] = {smp->Q[0], smp->Q[3], smp->Q[6]}, eP[3] = {smp->Q[1], smp->Q[4], smp->Q[7]};
    double lo[3], hi[3], mid[3], eT[3], flag[3] = {0, 0, 0};
    int nf = 0;
    for (int a = 0; a < 3; a++) lo[a] = hi[a] = m->x[a];
    for (int i = 0; i < m->n_nodes; i++) {
        for (int a = 0; a < 3; a++) {
            lo[a] = fmin(lo[a], m->x[3 * i + a]);
            hi[a] = fmax(hi[a], m->x[3 * i + a]);
        }
        if (m->node_part[i] == 1) {
            hs_v3_add(flag, flag, m->x + 3 * i);
            nf++;
        }
    }
    for (int a = 0; a < 3; a++) mid[a] = 0.5 * (lo[a] + hi[a]);
    if (kind == HS_FLOW_PLANE_ACROSS) {
        hs_m3_apply(eT, smp->Q, pose->eT);
        hs_v3_scale(pl->c, 1.0 / (nf > 0 ? nf : 1), flag); /* the flagellum's nodes' mean: on its axis */
        double h[3];
        hs_v3_cross(h, ez, eT);
        if (hs_v3_normalize(h) < 1e-9) hs_v3_copy(h, eP);
        hs_v3_copy(pl->a1, h);
        hs_v3_cross(pl->a2, eT, h);
        return;
    }
    horizontal_along(eB, ex, pl->a1);
    if (kind == HS_FLOW_PLANE_BOX) { /* along the swimmer, across it (horizontal), up */
        hs_v3_cross(pl->a3, ez, pl->a1);
        hs_v3_copy(pl->a2, pl->a3);
        hs_v3_copy(pl->a3, ez);
        hs_v3_copy(pl->c, mid);
    } else if (kind == HS_FLOW_PLANE_SYMMETRY) {
        double n[3], d[3];
        hs_v3_cross(n, pl->a1, ez);
        hs_v3_copy(pl->a2, ez);
        hs_v3_sub(d, mid, smp->x); /* the swimmer's middle, moved into the plane through x^B */
        hs_v3_copy(pl->c, mid);
        hs_v3_axpy(pl->c, -hs_v3_dot(d, n), n);
    } else {
        hs_v3_cross(pl->a2, ez, pl->a1);
        hs_v3_set(pl->c, mid[0], mid[1], height);
    }
}

void hs_flow_plane_make(hs_flow_plane_kind kind, const hs_movie_sample *smp, const hs_mesh *m,
                        const hs_hook_pose *pose, double height, int wall, hs_flow_plane *pl)
{
    memset(pl, 0, sizeof *pl);
    orient(kind, smp, m, pose, height, pl);
    double L = extent(m, pl->a1);
    pl->W = kind == HS_FLOW_PLANE_ACROSS ? 3.0 : 1.4 * L + 2;
    pl->H = kind == HS_FLOW_PLANE_ACROSS ? 3.0 : 0.5 * pl->W;
    pl->D = 0.5 * pl->W;
    double up = kind == HS_FLOW_PLANE_BOX ? pl->D : pl->H; /* the side view and the box: from the wall up */
    if ((kind == HS_FLOW_PLANE_SYMMETRY || kind == HS_FLOW_PLANE_BOX) && wall && pl->c[2] < up / 2) pl->c[2] = up / 2;
}

void hs_flow_plane_points(const hs_flow_plane *pl, int nx, int ny, int nz, double *x)
{
    for (int k = 0; k < nz; k++)
        for (int j = 0; j < ny; j++)
            for (int i = 0; i < nx; i++) {
                double *p = x + 3 * ((size_t)nx * ny * k + (size_t)nx * j + i);
                hs_v3_copy(p, pl->c);
                hs_v3_axpy(p, pl->W * ((double)i / (nx - 1) - 0.5), pl->a1);
                hs_v3_axpy(p, pl->H * ((double)j / (ny - 1) - 0.5), pl->a2);
                if (nz > 1) hs_v3_axpy(p, pl->D * ((double)k / (nz - 1) - 0.5), pl->a3);
            }
}

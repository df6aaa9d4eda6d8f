/* flow.h - the fluid velocity at points in the fluid, from the surface tractions.
 *
 * Owns: evaluating the single layer of bem.h away from (and on) the surfaces,
 *
 *     u(x) = (1/(8 pi mu)) sum_e int_e G(x, y) q(y) dS(y),      mu = 1,
 *
 * q the force per area each surface exerts on the fluid (bem.h's q = -f), interpolated
 * quadratically from its nodal values, G the Stokeslet or, with a wall, Blake's tensor
 * (wall z = 0, fluid z > 0; greens.h).  It is the operator the BEM collocates: evaluated
 * at a node it is that node's row of the undeflated matrix applied to q (to 1e-14,
 * test_flow), so it gives back the boundary velocity less the deflation term of bem.h,
 * n_i (int n.q dS) ell/S, which the solve leaves where the discrete operator misses the
 * rigid motion's zero flux (rounding for a free sphere; 6.6e-4 of |U|, along the
 * normal, for a sphere of 162 nodes 0.1 radii above the wall).  The normal mode that
 * deflation removes adds nothing off the surfaces (int G n dS = 0 at any point not on
 * a closed surface), and the flow is continuous onto them.  The element integrals are
 * layer.h's, with its thresholds: the 7-point rule beyond eta_far element sizes, the
 * 16-point rule beyond eta_near, nearer the near-singular subdivision (and Duffy's rule
 * where the point is a node of the element), so accuracy holds close to the surfaces;
 * the far rules are contracted with q first (one 3-vector per quadrature point instead
 * of the six shape functions' 3x3 blocks).
 *
 * Points that are not in the fluid are marked, not evaluated (u = 0 there): below the
 * wall (z < 0), or inside a solid described exactly: a spheroid, or a tube given as
 * the union of balls along a polyline (a tube with round end caps, which is how
 * mesh.h/helix.h build the flagellum).  Why the exact geometry and not the mesh's
 * winding number: the solid angle of a curved mesh needs the same near-singular
 * quadrature as the flow and is ambiguous within that quadrature's error of the
 * surface, while the distance to a spheroid or to a centreline is exact, cheap and
 * decides at any distance; the mesh nodes lie on these surfaces, so the two differ only
 * by the elements' interpolation (none for a sphere or the tube's round sections).
 * A point on a solid's surface (within 1e-9 of its size, and for a tube the sampling's
 * sag) counts as outside and is evaluated: that is where the boundary velocity is checked.
 *
 * The elastic hook has no surface in the model (the paper's hook carries no drag): the
 * flow is evaluated where the rendered hook is.
 *
 * Evaluation runs on hs_parallel_threads() threads (parallel.h), each point by one
 * thread in the same operations: results are bitwise the same on any number of them.
 */
#ifndef HOOKSWIM_FLOW_H
#define HOOKSWIM_FLOW_H

#include "hookswim/dynamics.h"
#include "hookswim/error.h"
#include "hookswim/layer.h"
#include "hookswim/mesh.h"

/* The mask of a point (hs_flow_eval's mask[]). */
enum {
    HS_FLOW_FLUID = 0,   /* evaluated */
    HS_FLOW_INSIDE = 1,  /* inside a solid (spheroid or tube): u = 0, not evaluated */
    HS_FLOW_BELOW = 2,   /* below the wall, z < 0: u = 0, not evaluated */
    HS_FLOW_SURFACE = 3  /* on a surface where the integral is not finite in floating point
                          * (a quadrature point hit exactly): u = 0 */
};

typedef struct hs_flow hs_flow;

/* The flow of tractions q (3 per node of m) on mesh m, with a wall at z = 0 when wall
 * is nonzero (then every node must be above it: HS_EWALL otherwise); lo: the element
 * quadrature (NULL: hs_layer_opts_default(), the BEM's).  Copies what it needs of m and
 * q; freed with hs_flow_free.  u is in the units of the BEM's velocities for tractions q
 * (bem.h: force per area over 8 pi mu, times a length). */
hs_status hs_flow_create(const hs_mesh *m, const double *q, int wall, const hs_layer_opts *lo,
                         hs_flow **out, hs_error *err);
void hs_flow_free(hs_flow *f);

/* Adds a solid whose inside is masked: the spheroid with centre c, semi-axis a along the
 * unit vector axis and b across it. */
hs_status hs_flow_add_spheroid(hs_flow *f, const double c[3], const double axis[3], double a,
                               double b, hs_error *err);

/* Adds a tube: the union of the balls of `radius` about the polyline line[3 n] (n >= 2;
 * copied), which samples a smooth centreline: a point counts as inside when it is
 * nearer to the polyline than the radius less the chords' greatest sag (a quarter of a
 * chord's length times its turn to the next: twice the sag's bound), so that the
 * surface of the smooth tube is outside (1e-5 abar for shape A's flagellum at 2000
 * points: chords of 0.005 abar, curvature 1.57/abar). */
hs_status hs_flow_add_tube(hs_flow *f, const double *line, int n, double radius, hs_error *err);

/* The mask of point x without evaluating it: HS_FLOW_FLUID, _INSIDE or _BELOW. */
int hs_flow_classify(const hs_flow *f, const double x[3]);

/* u[3 n] at the points x[3 n] and their mask[n] (mask may be NULL).  Never NaN. */
hs_status hs_flow_eval(const hs_flow *f, int n, const double *x, double *u, unsigned char *mask,
                       hs_error *err);

/* The flow of a swimmer's state, in the lab frame: x^B = xB, orientation Q (columns e^B,
 * e^perp, e^B x e^perp; NULL, NULL: the body frame, free space only), hook state h.  With
 * a wall it sets the pose (hs_dynamics_set_wall_pose) first.  Solves the system once
 * (hs_dynamics_tractions; r receives the rates, may be NULL), and masks the cell body
 * (the exact spheroid) and the flagellum (its tube about the centreline, sampled at
 * 2000 points).  u in abar/tau (the tractions scaled by HS_TAU_BAR). */
hs_status hs_flow_of_state(hs_dynamics *d, const hs_hook_state *h, const double xB[3],
                           const double Q[9], hs_flow **out, hs_rates *r, hs_error *err);

/* The flow's mesh (the lab frame for hs_flow_of_state) and its tractions, for drawing
 * and checks; owned by f. */
const hs_mesh *hs_flow_mesh(const hs_flow *f);
const double *hs_flow_tractions(const hs_flow *f);

#endif

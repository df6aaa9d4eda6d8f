/* rod.h - the quasi-static Kirchhoff rod of the flexible hook (paper Sec. II C, Eqs. 3,
 * 6, 7, 8), solved as an initial-value problem in arc length from the cell-body end.
 *
 * Model.  Arc length s in [0, L]; orthonormal right-handed directors d1, d2, d3 with
 * d3 = x' the unit tangent (inextensible, unshearable); twist vector
 * kappa = k1 d1 + k2 d2 + k3 d3, d_i' = kappa x d_i.  n is the contact force, the force
 * the material at s+ exerts on the material at s- (constant: n' = 0); m the contact
 * moment, m = EI (k1 d1 + k2 d2 + Gamma k3 d3), with m' + d3 x n = 0.  Hence
 *
 *     k1' = (n.d2)/EI - k2 k3 (Gamma - 1),  k2' = -(n.d1)/EI + k1 k3 (Gamma - 1),  k3' = 0,
 *
 * and m(L) = m(0) - X x n, X = x(L) - x(0) (the RK4 solution keeps this to its own
 * truncation error, 2e-10 relative at 64 steps in the test).  With these signs the hook
 * pulls the cell body with n and turns it with m(0) (paper Eq. 15: F^B = n^B,
 * tau^B = m^B), and the flagellum (or any load at s = L) applies n and m(L) to the rod's
 * far end: a free end loaded by a force f alone has n = f and m(L) = 0.
 *
 * Units.  Any consistent set: EI is force x length^2, n a force, m a moment, lengths
 * in the unit of `length`.  In the swimmer's scene units (swimmer.h) EI = k^H tau^M L^H.
 *
 * Layouts.  Vectors are double[3] in the fixed (lab) frame.  A frame is double[9]
 * row-major with rows d1, d2, d3 (D[3 i + j] = (d_{i+1})_j), the transpose of the
 * matrix whose columns are the directors.  All arrays are caller-owned; nothing here
 * allocates.
 */
#ifndef HOOKSWIM_ROD_H
#define HOOKSWIM_ROD_H

#include "hookswim/error.h"

/* Largest accepted number of RK4 steps. */
#define HS_ROD_MAX_STEPS 1000000

/* A suggested relative step for hs_rod_linearize: the central difference's truncation
 * error is then ~1e-8 relative and its rounding error ~1e-12. */
#define HS_ROD_H_REL 1e-4

typedef struct hs_rod_params {
    double EI;     /* bending stiffness, force x length^2, > 0 */
    double gamma;  /* Gamma = GJ/EI, twist/bend stiffness ratio, > 0 */
    double length; /* L, length, > 0 */
    int steps;     /* classical RK4 steps over [0, L] (equal, ds = L/steps), 1..HS_ROD_MAX_STEPS */
} hs_rod_params;

/* The rod at s = L. */
typedef struct hs_rod_end {
    double X[3]; /* x(L) - x(0), length (the paper's X) */
    double D[9]; /* rows d1, d2, d3 at s = L (the paper's D_i) */
    double m[3]; /* m(L), moment (the paper's M), from the constitutive law at s = L */
} hs_rod_end;

/* EI = 1, gamma = 1 (the paper's value), length = 1, steps = 64. */
hs_rod_params hs_rod_params_default(void);

/* Integrates the rod from s = 0 to L with p->steps classical RK4 steps, given the frame
 * d0 at s = 0 (rows d1, d2, d3; orthonormal and right-handed to 1e-9), the constant
 * contact force n and the moment m0 = m(0).  Fills *end.  If xs is not NULL it receives
 * the centreline x(s_j), s_j = j L/steps, j = 0..steps, 3 (steps + 1) doubles, x(0) = 0;
 * if ds is not NULL it receives the frames at s_j, 9 (steps + 1) doubles, rows d1, d2,
 * d3 each.  The directors are kept orthonormal by projecting onto the rotations after
 * every step (rod.c says why).
 * Errors: HS_EINPUT (bad parameter, non-finite load, d0 not a right-handed orthonormal
 * frame), HS_EFAIL (a step too coarse for the curvature, or a non-finite result:
 * increase steps; xs and ds hold the samples computed before the failure). */
hs_status hs_rod_shoot(const hs_rod_params *p, const double d0[9], const double n[3],
                       const double m0[3], hs_rod_end *end, double *xs, double *ds, hs_error *err);

/* The response of the far end to the loads at fixed d0: J (6 x 6 row-major,
 * J[6 r + c]) maps (dn, dm0) (columns 0-2: n, 3-5: m0) to (dX, dTheta) (rows 0-2: X,
 * 3-5: Theta), where dTheta is the small rotation of the far-end frame,
 * dD_i = dTheta x D_i (paper Eq. 13), dTheta = 1/2 sum_i D_i x dD_i.
 * Central differences, 12 shots.  The steps: with the load scale
 * S = max(|n| L, |m0|, EI/L) (a moment; EI/L is the moment that bends the rod by one
 * radian, so a straight unloaded rod still gets a sensible step) dm0 = h_rel S and
 * dn = h_rel S/L, so a force step and a moment step move the rod by comparable amounts.
 * h_rel in (0, 0.1]; HS_ROD_H_REL is a good choice.  dm(L) is not returned: it follows
 * from dm(L) = dm0 - dX x n - X x dn (to the RK4 error).  Errors as hs_rod_shoot, and
 * HS_EINPUT for h_rel or a NULL J. */
hs_status hs_rod_linearize(const hs_rod_params *p, const double d0[9], const double n[3],
                           const double m0[3], double h_rel, double J[36], hs_error *err);

#endif

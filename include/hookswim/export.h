/* export.h - a run's states as VTK surfaces for ParaView: the posed body, flagellum and
 * hook tube in the lab frame with their surface velocity, and the path of x^B.
 *
 * Owns what goes into each exported file (vtk.h writes the format); hookswim export
 * (src/cli/cmd_export.c) chooses which states and where.
 *
 * Surfaces.  One PolyData per state: the BEM nodes of the cell body, then those of the
 * flagellum (in the order of hs_dynamics' mesh: body nodes, then flagellum nodes, so that
 * a per-node array of the BEM, such as the traction, is the first nodes' point data),
 * each curved 6-node element split into 4 flat triangles through its nodes; then the
 * hook as a tube of HS_EXPORT_HOOK_SIDES points round each of up to HS_EXPORT_HOOK_RINGS
 * rings along the centreline of hs_dynamics_pose, closed by a fan at each end.  Point
 * data: "velocity" (3, abar/tau), "part" (0 body, 1 flagellum, 2 hook), and where the
 * caller gives it "traction" (3: the force per area the surface exerts on the fluid,
 * hs_dynamics_tractions, tau^M/abar^3; NAN on the hook); cell data "part".
 *
 * Velocity.  Body: U + Omega x (x - x^B), U and Omega from the trajectory row (lab frame,
 * the stepper's rates at that state).  Flagellum: the rate of its placed position,
 * d/dt [x^B + Q (R y + t)] = U + Omega x (x - x^B) + Q (dR/dt y + dt/dt), where R, t
 * place the flagellum in the body frame (hs_hook_pose) and their rates come from the
 * hook state's: phi at omega_M (the row's), n and m by finite differences of the rows
 * (hs_export_state_at), carried through the pose by a fourth-order central difference
 * in the hook state (to 2e-8 of the swimmer's speed, test_export).  For the rigid hook
 * this is U + (Omega + omega_M e^B) x (x - x^B).  Hook: its centreline point's velocity
 * by the same difference, plus the spin of the cross-section, interpolated linearly in
 * arc length from the rotor's (Omega + omega_M e^B) at the body to the flagellum's at the
 * far end; the hook carries no traction in the model, so its surface velocity is a
 * picture, not a boundary condition.
 *
 * Path.  Every state fed (hs_export_feed) adds x^B to the path once it has moved
 * HS_EXPORT_PATH_SPACING from the last point kept; a path file holds those points and the
 * current x^B as one polyline, with point data "t" (tau).
 */
#ifndef HOOKSWIM_EXPORT_H
#define HOOKSWIM_EXPORT_H

#include "hookswim/dynamics.h"
#include "hookswim/error.h"

enum { HS_EXPORT_HOOK_SIDES = 12, HS_EXPORT_HOOK_RINGS = 17 };
#define HS_EXPORT_PATH_SPACING 0.01 /* abar, as the movie's path */

/* A state with its rates, lab frame. */
typedef struct hs_export_state {
    double t;        /* tau */
    double x[3];     /* x^B, abar */
    double Q[9];     /* body orientation, row-major; columns e^B, e^perp, e^B x e^perp */
    hs_hook_state h;
    double U[3];     /* velocity of x^B, abar/tau */
    double Omega[3]; /* body angular velocity, rad/tau */
    double omega_M;  /* motor rate, rad/tau (phi^H's rate) */
    double ndot[3], mdot[3]; /* rates of h.n, h.m, per tau */
} hs_export_state;

/* The columns of trajectory.csv hs_export_state_at reads, in its order. */
enum { HS_EXPORT_COLUMNS = 24 };
extern const char *const hs_export_columns[HS_EXPORT_COLUMNS];

/* The state of row i of rows (n rows of HS_EXPORT_COLUMNS values, times not decreasing):
 * the axes re-orthonormalised (the CSV keeps 12 digits), ndot and mdot by the
 * three-point derivative over rows i - 1, i, i + 1 (uneven spacing), one-sided at the
 * ends and where two times are equal, zero for a single row. */
void hs_export_state_at(const double *rows, long n, long i, hs_export_state *s);

typedef struct hs_export hs_export;

/* d gives the swimmer and the pose (hs_dynamics_create_pose_only is enough); borrowed,
 * it must outlive the exporter.  Free with hs_export_free. */
hs_status hs_export_create(const hs_dynamics *d, hs_export **out, hs_error *err);
void hs_export_free(hs_export *x); /* NULL-safe */

/* Points and triangles of every surface file; BEM nodes among the points (the first). */
void hs_export_counts(const hs_export *x, int *points, int *triangles, int *bem_nodes);

/* The surfaces at s: *points and *velocity (3 per point, lab frame; either may be NULL)
 * point into the exporter's arrays, valid until its next call. */
hs_status hs_export_surfaces(hs_export *x, const hs_export_state *s, const double **points,
                             const double **velocity, hs_error *err);

/* Adds state s's x^B to the path (states in increasing time). */
hs_status hs_export_feed(hs_export *x, const hs_export_state *s, hs_error *err);

/* Writes the surfaces at s to surface_vtp and the path so far, ending at s's x^B, to
 * path_vtp (either may be NULL).  traction (3 per BEM node, lab frame, the order of
 * hs_dynamics' mesh; NULL: none) becomes the point data "traction", NAN on the hook's
 * points (the model's hook has no surface of the BEM). */
hs_status hs_export_write(hs_export *x, const hs_export_state *s, const double *traction, const char *surface_vtp,
                          const char *path_vtp, hs_error *err);

/* The wall z = 0 as a square (two triangles) of half-width `half` about (cx, cy), with
 * the surfaces' arrays (velocity 0, part 3), to path. */
hs_status hs_export_write_wall(const char *path, double cx, double cy, double half, hs_error *err);

#endif

/* dynamics.h - the swimmer's rates: the coupled system of the boundary integral equation
 * and the elastic (Kirchhoff) hook (paper Eqs. 1, 2, 12-15) with the motor condition
 * m_3^B = -tau^M, in unbounded fluid or above a wall; the rigid hook likewise.
 *
 * Everything here is in the body frame of swimmer.h (x^B at the origin, e^B = +x,
 * e^perp = +y).  The hook's frame at the body end is
 *     d3^B = e^B,  d1^B = cos(phi) e^perp + sin(phi) e^B x e^perp,  d2^B = d3^B x d1^B,
 * and the hook state is given by the components of n^B and m^B in that frame (the rod's
 * response depends on them only), so m[2] = -tau^M is the motor condition and the
 * unknown rates are ndot (3), mdot_1, mdot_2.
 *
 * The flagellum is attached rigidly to the hook's far end: its centreline starts at x^T
 * with tangent d3^T, and the helix's radial direction at its start is d1^T.
 *
 * Kinematics of a flagellum point x (paper Eq. 12 with the hook frame spinning at
 * omega^B = Omega^B + omega^M e^B):
 *     u = U^B + Omega^B x x + omega^M e^B x x + dX + dTheta x (x - x^T),
 * dX and dTheta the far end's displacement and rotation rates due to ndot and mdot
 * (rod.h's linearisation).  (Paper Eq. 14 writes Omega^T x (x^B - x^T) in U^T, which
 * would turn the flagellum about x^T instead of x^B under the motor; we follow the
 * kinematics: Omega^H in its place.)
 *
 * The rigid-hook model (hook.model = rigid) runs through the same code: the flagellum
 * (with the amplitude envelope) is the body frame turned by phi about e^B and moved by
 * L^H along it, the unknowns are U^B, Omega^B and omega_M only (3N + 7), and ndot = mdot
 * = 0.
 *
 * Cost: the free-space matrix blocks within the body and within the flagellum do not
 * change in their own frames (G(Qx, Qy) = Q G Q^T); they are assembled once and only
 * rotated; the body-flagellum blocks are assembled at every evaluation, or once per
 * placing when the geometry is held (hs_dynamics_hold_geometry below).
 *
 * The wall (opts.wall: the plane z = 0 of the lab frame, fluid above).  Blake's tensor
 * is the Stokeslet plus an image part; the image part depends on the swimmer's pose
 * relative to the wall, so it is assembled in the lab frame for a placed pose
 * (hs_dynamics_set_wall_pose), turned into the body frame block by block, and added to
 * every later evaluation until the pose is set again.  The stepper sets it once per
 * step, at the step's predicted end: the hook moves the flagellum during Newton's
 * iterations only by the small correction to that prediction.
 */
#ifndef HOOKSWIM_DYNAMICS_H
#define HOOKSWIM_DYNAMICS_H

#include "hookswim/bem.h"
#include "hookswim/error.h"
#include "hookswim/swimmer.h"

typedef struct hs_hook_state {
    double n[3]; /* n^B in the frame d_i^B, tau^M/abar */
    double m[3]; /* m^B in the frame d_i^B, tau^M; m[2] = -tau^M */
    double phi;  /* phi^H, rad */
} hs_hook_state;

/* The hook and flagellum placed by a hook state (body frame). */
typedef struct hs_hook_pose {
    double dB[9];  /* rows d1^B, d2^B, d3^B */
    double XT[3];  /* x^T - x^B, abar */
    double DT[9];  /* rows d_i^T */
    double mT[3];  /* m(L^H) */
    double R[9];   /* flagellum frame to body frame: x = R y + t (row-major) */
    double t[3];
    double eT[3];  /* axis of the helix, e^T */
    double psi;    /* alignment angle between e^B and e^T, rad */
} hs_hook_pose;

/* Instantaneous rates (body frame; per tau-bar). */
typedef struct hs_rates {
    double U[3];     /* U^B */
    double Omega[3]; /* Omega^B */
    double ndot[3];  /* d n_i / dt of the components in d_i^B */
    double mdot[3];  /* likewise; mdot[2] = 0 by the motor condition */
    double omega_M;  /* motor rate */
    double hook_dX[3];     /* velocity of x^T relative to the hook's base frame, abar/tau */
    double hook_dTheta[3]; /* spin of the far end relative to it, Omega^H, rad/tau */
} hs_rates;

typedef struct hs_dynamics hs_dynamics;

/* Builds the meshes and the fixed matrix blocks for swimmer s (either hook.model: the
 * swimmer's flagellum, with the envelope for the rigid hook).  *out is freed with
 * hs_dynamics_free. */
hs_status hs_dynamics_create(const hs_swimmer *s, const hs_bem_opts *o, hs_dynamics **out,
                             hs_error *err);
void hs_dynamics_free(hs_dynamics *d);

/* Only what hs_dynamics_pose (and the hook getters) need: the rod and the flagellum's
 * start frame, no meshes or matrix blocks (microseconds instead of the assembly), for
 * redrawing a saved run.  hs_dynamics_rates refuses it (HS_EINPUT).  Freed with
 * hs_dynamics_free. */
hs_status hs_dynamics_create_pose_only(const hs_swimmer *s, hs_dynamics **out, hs_error *err);

/* Solves the hook for state h and places the flagellum.  xs (3 (steps + 1) doubles, or
 * NULL) receives the hook centreline in the body frame. */
hs_status hs_dynamics_pose(const hs_dynamics *d, const hs_hook_state *h, hs_hook_pose *pose,
                           double *xs, hs_error *err);

/* The hook state that places the flagellum where `target` has it (its far-end frame D^T
 * and position X^T relative to the body): Newton's method on the five loads n^B, m_1^B,
 * m_2^B and the phase phi^H (six unknowns, six conditions), from *h, which it
 * overwrites.  For continuing a run at other hook parameters: the same loads bend a
 * stiffer hook less, and the fixed twist moment -tau^M makes even loads scaled with the
 * stiffness miss (study.h).  *miss receives the largest remaining difference (abar,
 * rad).  HS_EFAIL when Newton does not get within 1e-10; the rigid hook returns *h as
 * it is. */
hs_status hs_dynamics_match_pose(const hs_dynamics *d, const hs_hook_pose *target, hs_hook_state *h, double *miss,
                                 hs_error *err);

/* Number of RK4 steps along the hook (the length of xs is 3 (steps + 1)). */
int hs_dynamics_hook_steps(const hs_dynamics *d);

/* The rates at hook state h: one solve of the 3N + 12 system.  Fails with HS_EINPUT
 * when the flagellum would reach into the body. */
hs_status hs_dynamics_rates(hs_dynamics *d, const hs_hook_state *h, hs_rates *r, hs_error *err);

/* With a wall: places the swimmer at x^B = xB with orientation Q (lab frame, columns
 * e^B, e^perp, e^B x e^perp) and hook state h, and assembles the image part of the
 * matrix there; later hs_dynamics_rates use it.  HS_EWALL when a node is on or below
 * the wall.  Without a wall it does nothing. */
hs_status hs_dynamics_set_wall_pose(hs_dynamics *d, const double xB[3], const double Q[9],
                                    const hs_hook_state *h, hs_error *err);

/* Smallest distance between the swimmer's surfaces (the spheroid exactly; the flagellum
 * tube as the union of balls along its centreline, 2000 samples) and the wall z = 0,
 * for x^B, Q and the placed flagellum p (abar). */
double hs_dynamics_wall_gap(const hs_dynamics *d, const double xB[3], const double Q[9],
                            const hs_hook_pose *p);

/* 1 with a wall. */
int hs_dynamics_wall(const hs_dynamics *d);

/* 5 for the Kirchhoff hook (n_1..3, m_1, m_2), 0 for the rigid hook. */
int hs_dynamics_hook_unknowns(const hs_dynamics *d);

/* Seconds spent on the image part so far; returns the number of its assemblies. */
long hs_dynamics_wall_totals(const hs_dynamics *d, double *seconds);

/* The linear solver.  hs_dynamics_rates factorises the system and keeps the factors;
 * later calls whose matrix is close (the Newton iterations and Jacobian columns of one
 * time step) solve by iterative refinement with them, a few matrix-vector products
 * instead of a factorisation, to 1e-11; a matrix too far from the factorised one is
 * factorised afresh.  hs_dynamics_renew_solver forgets the factors (the stepper calls
 * it at every step, so that a step's numbers do not depend on the steps before it:
 * resumed runs repeat uninterrupted ones bit for bit). */
void hs_dynamics_renew_solver(hs_dynamics *d);

/* Holding the geometry (the stepper's default for the elastic hook, stepper.h).  The
 * rates depend on the hook state through the rod (its load n^B, m^B and its linearised
 * response) and through the geometry (where the flagellum's nodes are, and so the
 * single-layer matrix).  hs_dynamics_hold_geometry places the flagellum for hook state h
 * and factorises the single-layer part S (3N x 3N) with the columns of the 12 rigid-motion
 * and hook unknowns; until released, hs_dynamics_rates keeps that geometry and takes only
 * the rod's part from its hook state: a 12 x 12 solve instead of the 3N + 12 system, with
 * the same numbers as hs_dynamics_rates at the held state itself (to rounding).  The phase
 * phi must be the held one (HS_EINPUT otherwise).  Setting the wall pose or the hook
 * releases it.  A no-op for the rigid hook. */
hs_status hs_dynamics_hold_geometry(hs_dynamics *d, const hs_hook_state *h, hs_error *err);
void hs_dynamics_release_geometry(hs_dynamics *d);
int hs_dynamics_geometry_held(const hs_dynamics *d);

/* The linear solver of the held geometry (hs_dynamics_hold_geometry: the single-layer part
 * S with the 13 columns of the rigid-motion and hook unknowns).
 * HS_SOLVER_DIRECT: S is factorised at every placing (LU, about 2/3 (3N)^3 flops).
 * HS_SOLVER_GMRES: the first placing after hs_dynamics_renew_solver (the stepper's, at each
 * step) factorises S in single precision; every placing is then solved by flexible GMRES
 * in double for the 13 columns together (one matrix product and one solve with the factors
 * per iteration for all of them), preconditioned on the right by those factors with the
 * flagellum's blocks turned to where the flagellum is now (D P^-1 D^T, D turning each
 * flagellum node by R R_P^T), the first placing from zero, a later one (the same step's
 * corrected geometry: S changed by Newton's correction of the hook only) from the last
 * placing's answer.  Converged when GMRES's residual of every column is below
 * HS_GMRES_TOL of |C| and the true residual |C - S X| below 10 HS_GMRES_TOL; a solve that
 * does not get there in HS_GMRES_MAX iterations (or whose factors in single precision are
 * singular) is done by LU in double.  Measured (test_krylov, 548 nodes): 2 iterations a
 * placing, the rates as the direct solve's to 1.4e-10 (3 iterations and 4e-11 at 1e-12,
 * 5 % more time a step near the wall; at 1e-8 the rates differ by 2.4e-7).  A factor from
 * an earlier step as the preconditioner of the next needs 9-11 iterations, more than the
 * factorisation costs, so every step factorises once. */
typedef enum hs_solver { HS_SOLVER_DIRECT = 0, HS_SOLVER_GMRES } hs_solver;
#define HS_GMRES_MAX 30
#define HS_GMRES_TOL 1e-10

typedef struct hs_solver_stats {
    long solves;         /* held-geometry solves by GMRES */
    long iterations;     /* their iterations in all */
    long preconditioners;/* factorisations of S kept as a preconditioner */
    long fallbacks;      /* solves GMRES did not finish (solved directly) */
} hs_solver_stats;

void hs_dynamics_set_solver(hs_dynamics *d, hs_solver method);
hs_solver hs_dynamics_solver(const hs_dynamics *d);
void hs_dynamics_solver_stats(const hs_dynamics *d, hs_solver_stats *st);

/* Factorisations so far; *refined: solves by refinement. */
long hs_dynamics_solver_counts(const hs_dynamics *d, long *refined);

/* Changes the hook's length (abar), relative stiffness k^H and Gamma without rebuilding
 * the meshes: the flagellum and body do not depend on them. */
hs_status hs_dynamics_set_hook(hs_dynamics *d, double length, double stiffness, double gamma,
                               hs_error *err);

/* The hook's current length and k^H. */
double hs_dynamics_hook_length(const hs_dynamics *d);
double hs_dynamics_hook_stiffness(const hs_dynamics *d);

/* Seconds spent in hs_dynamics_rates so far, t = (rod, assembly, LU + solve); returns the
 * number of calls. */
long hs_dynamics_totals(const hs_dynamics *d, double t[3]);

/* Scales of the hook unknowns z = (n_1, n_2, n_3, m_1, m_2) for steps and tolerances: a
 * moment S = max(|n| L^H, |m|, EI/L^H) (EI/L^H bends the hook by a radian) for m, S/L^H
 * for n, so that equal scaled changes move the hook alike. */
void hs_dynamics_scales(const hs_dynamics *d, const double z[5], double sc[5]);

/* The swimmer it was built for. */
const hs_swimmer *hs_dynamics_swimmer(const hs_dynamics *d);

/* The surface tractions of hook state h (flow.h draws the flow from them): one solve of
 * the whole system, as hs_dynamics_rates without a held geometry (a held geometry is
 * released; r receives the rates, may be NULL).  q[3N]: the force per area each surface
 * exerts on the fluid at the nodes (body, then flagellum; bem.h's q, in the solver's
 * units tau^M/abar^2: its single layer gives velocities in abar/tau divided by
 * HS_TAU_BAR).  m (may be NULL; replaced): the mesh they sit on.  Both are turned into
 * the lab frame x = xB + Q y (xB and Q NULL: the body frame).  With a wall the pose must
 * have been set at the same xB, Q and h (hs_dynamics_set_wall_pose). */
hs_status hs_dynamics_tractions(hs_dynamics *d, const hs_hook_state *h, const double xB[3],
                                const double Q[9], double *q, hs_mesh *m, hs_rates *r,
                                hs_error *err);

#endif

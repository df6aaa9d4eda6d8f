/* stepper.h - time stepping of the elastic-hook swimmer (paper Sec. II F).
 *
 * State: x^B, the body orientation Q (columns e^B, e^perp, e^B x e^perp in the lab
 * frame), the hook state (n^B, m^B in the hook frame, phi^H).  Each step solves the
 * implicit equations
 *     n(t+dt)  = n(t) + dt ndot(t+dt)                          (backward Euler, Eq. 18)
 *     m12(t+dt) = m12(t) + dt (mdot12(t) + mdot12(t+dt))/2      (trapezoidal, Eq. 19)
 *     phi(t+dt) = phi(t) + dt (omega_M(t) + omega_M(t+dt))/2
 * (the paper's scheme; hs_scheme offers BDF2 instead) by damped Newton's method, the Jacobian of the hook rates by central differences, kept
 * over steps while Newton converges fast and renewed when it does not.  Where Newton
 * fails (a hook started far from its quasi-static balance) the step is cut by 4 and
 * grows back by doubling.  In unbounded fluid
 * with an axisymmetric body the rates depend on the hook state only, so the body then
 * follows explicitly with the trapezoidal rule: x^B with the lab-frame velocities, Q by
 * the rotation R[dt (Omega(t) + Omega(t+dt))/2] of the body-frame rates (Eq. 20, its
 * body-frame form; the two agree to second order).  m3 = -tau^M stays exact.
 *
 * Above a wall the rates depend on the body's pose too.  Each step first predicts the
 * pose at t + dt by the second-order Adams-Bashforth rule from the last two states'
 * velocities (Euler on the first step), sets the wall's image part there
 * (hs_dynamics_set_wall_pose), solves for the hook as above, and then corrects the pose
 * with the trapezoidal rule: a predictor-corrector, second order, with one assembly of
 * the image part per step.  The rigid-hook model has no hook unknowns: one solve per
 * step at the predicted pose and phase.
 *
 * Everything the loop carries from step to step is in hs_state (its `mem`), so a run
 * stopped after any step and continued from a saved copy of the state gives the same
 * numbers bit for bit.
 *
 * Adaptive steps (opts.adaptive).  Variable-step BDF2 for the hook,
 *     ((2w + 1)/(w + 1)) z_{n+1} - (w + 1) z_n + (w^2/(w + 1)) z_{n-1} = dt f(z_{n+1}),
 * w = dt_n/dt_{n-1} (backward Euler on the first step), with the same predictor-corrector
 * for the pose, and the phase predicted by Adams-Bashforth 2 too.  The local error of each
 * step is estimated by Milne's device for the whole state: the hook from the corrector
 * against the quadratic through z_{n-1} and z_n with the slope f_n at t_n; x^B, e^B, e^perp
 * and phi from the trapezoidal corrector against the Adams-Bashforth 2 predictor (the
 * factors in stepper.c; the stiff modes' share filtered by the Newton matrix).  Every
 * component is measured in its natural size (x^B in abar, e^B, e^perp and phi as they are,
 * the hook's loads over the scales of dynamics.h), and a step whose largest error exceeds
 * rtol + atol is rejected and retried shorter (dt (0.9/err)^(1/3), at least 0.2 dt).  A
 * step grows (to at most 2 dt and opts.dt_max) only where the error allows 1.5 times
 * longer: near a wall the motion and the error are periodic in the motor's phase, and
 * steps that followed the error within a revolution would sample it unevenly (stepper.c).
 * Newton's failure or a predicted pose through the wall cut the step by 4, down to 1e-6
 * of opts.dt; a step that misses the tolerance there ends the run (HS_EMAXITER).  The
 * start: a hook out of balance (a straight one) has loads whose stiffest mode relaxes
 * within about 1e-10 tau-bar, and the first step's estimate then stays at the offset
 * whatever dt (the rates at t = 0 belong to no state the motion passes through); so the
 * first step is backward Euler of HS_STEPPER_START_FRACTION opts.dt, untested, which
 * reaches that balance, and the next starts afresh from it (no history, a new Jacobian,
 * its estimate filtered twice: Shampine's remedy for the first step, Hairer and Wanner
 * IV.8).  Measured from the straight hook, k^H = 1, 300 nodes, rtol = 1e-4: 56 steps to
 * 0.1 tau-bar, psi 1.3e-4 from fixed steps of 0.00125/8, where fixed steps of 0.00125
 * (107 with the ramp) are 3.5e-3 from it (test_adaptive).  The
 * controller's state (the next step, the history) is in hs_state, so resumption stays bit
 * for bit; a run extended past its end goes on with the step before its last (which was
 * cut to end at time.duration), not as a run straight through would.
 *
 * The start (fixed steps).  A hook started out of its balance with the flow (a free
 * steady hook placed at a wall, a straight hook) relaxes on its stiff modes within
 * ~1e-4 tau-bar and on slower ones within ~1e-2 tau-bar; steps of dt across that
 * leave an offset that a smaller dt hardly changes (measured near the wall, k^H = 1 at
 * 300 nodes: psi off by 1.3e-3 at t = 0.01 tau-bar for dt = 0.02, 0.01 and 0.005 alike).
 * So the steps start at dt/2^ramp (2 HS_STEPPER_RAMP_REPEATS of them) and double after
 * every HS_STEPPER_RAMP_REPEATS steps, reaching dt at t = HS_STEPPER_RAMP_REPEATS dt
 * exactly, on the grid of dt; the lengths follow from the step count, so a resumed run
 * takes the same ones.  A step cut by Newton ends the ramp (the cut's doubling back
 * takes over).
 *
 * Third order (HS_SCHEME_BDF3, fixed steps).  Near the wall BDF2 and the trapezoidal rule
 * err mostly by following the motion's oscillation with the motor (about 30 steps a
 * revolution at dt = 0.005): psi's error grows by 4.6e-3 per tau-bar there.  BDF3
 *     z_{n+1} - (18 z_n - 9 z_{n-1} + 2 z_{n-2})/11 = (6/11) dt f(z_{n+1})
 * (stiffly stable for the hook's real negative eigenvalues), with x^B, Q, phi and the
 * roll by Adams-Moulton 3 through the rates at t_{n-1}, t_n, t_{n+1} (for Q with the
 * Magnus term (dt^2/12) Omega_n x Omega_{n+1}, so that the rotation is third order too),
 * the phase during Newton predicted by Adams-Bashforth 2 and the hook state for the wall's
 * image part extrapolated quadratically.  Steps without the history (the first, and
 * where the length changes) are BDF2 (variable-step where the step doubles) and the
 * trapezoidal rule.  Measured: the pose's order near the wall is 3.0 (rigid hook,
 * test_wall_dynamics) but its error constant is larger (30 dt^3 against 0.13 dt^2, equal
 * near dt = 0.0045); the elastic hook at k^H = 1 from 1 abar (300 nodes, 1 tau-bar) is 5
 * to 10 times closer to the converged path than bdf2 at dt = 0.005 and 0.0025, at 548
 * nodes over 3 tau-bar closer in psi (1.2e-2 against 1.8e-2) but not in h (3.6e-3
 * against 1.8e-3) at dt = 0.005.  Not the default: a check of a result's time error,
 * and the faster way to converge it by refining dt.
 *
 * The stepper hands every accepted step to an observer, which may stop the run.
 */
#ifndef HOOKSWIM_STEPPER_H
#define HOOKSWIM_STEPPER_H

#include "hookswim/dynamics.h"

/* What the loop carries between steps (for exact resumption; zero at the start). */
typedef struct hs_stepper_memory {
    double J[25];       /* the hook rates' Jacobian (row-major), valid when have_jacobian */
    int have_jacobian;
    int have_prev;      /* zprev, dtprev hold the step before (BDF2, extrapolation) */
    double zprev[5];
    double dtprev;
    int n_hist;         /* how many of zprev, zprev2, zprev3 lie dtprev apart (0-3): the
                         * cubic extrapolation that places the flagellum first */
    double zprev2[5], zprev3[5]; /* the hook state two and three steps back */
    double h;           /* the step size to try next (0: the options' dt) */
    int have_vprev;     /* u_prev, W_prev hold the velocities one step back */
    double u_prev[3];   /* lab-frame velocity of x^B one step back */
    double W_prev[3];   /* body-frame Omega^B one step back */
    double dt_vprev;    /* the step since then */
    double omega_prev;  /* omega_M one step back (adaptive steps: the phase's predictor) */
} hs_stepper_memory;

typedef struct hs_state {
    double t;         /* time, tau-bar */
    double x[3];      /* x^B, lab frame, abar */
    double Q[9];      /* body orientation, row-major; columns e^B, e^perp, e^B x e^perp */
    hs_hook_state h;  /* hook state */
    hs_rates r;       /* rates at this state (body frame; above a wall, with the image part
                       * of the step's predicted end, which the corrected pose differs from
                       * by O(dt^3)) */
    hs_hook_pose pose;/* hook and flagellum placed (body frame) */
    int step;         /* steps done */
    double dt;        /* the last step, tau-bar (o->dt unless Newton needed it cut) */
    int cuts;         /* step cuts so far */
    int newton;       /* Newton iterations of the last step */
    int jacobians;    /* Jacobians computed so far */
    int rejected;     /* adaptive steps: steps rejected by the error test so far */
    double err;       /* adaptive steps: the last step's error estimate over the tolerance (<= 1) */
    double roll;      /* the flagellum's turn about e^B in the lab frame: the integral of
                       * omega_M + Omega^B . e^B, rad (the period of the motion near a wall) */
    hs_stepper_memory mem;
} hs_state;

/* Called after the initial state (when s->step is 0) and after every step; a non-zero
 * return stops the run (hs_run then returns HS_OK). */
typedef int (*hs_observer)(const hs_state *s, void *user);

/* How the hook state is advanced.  HS_SCHEME_EULER is the paper's: backward Euler for
 * n^B, the trapezoidal rule for m_1^B, m_2^B (first order; and the trapezoidal rule,
 * A- but not L-stable, lets the stiff moment modes ring from step to step after a start
 * out of equilibrium).  HS_SCHEME_BDF2: BDF2 for all five (second order, L-stable;
 * backward Euler on the first step and after a change of step).  HS_SCHEME_BACKWARD:
 * backward Euler for all five (first order, L-stable; it damps the hook's slow,
 * oscillating mode by about its eigenvalue's |Im|^2 dt / 2 per unit time: a check of how
 * much a result owes to the integrator's damping).  HS_SCHEME_BDF3 (fixed steps only):
 * third order throughout ("Third order" above): BDF3 for the hook, Adams-Moulton 3 for
 * the pose and the phase, starting with the steps of BDF2 that the history allows. */
typedef enum hs_scheme { HS_SCHEME_BDF2 = 0, HS_SCHEME_EULER, HS_SCHEME_BACKWARD, HS_SCHEME_BDF3 } hs_scheme;

/* Where the elastic hook's geometry is taken within a step.  The rates depend on the
 * hook state through the rod (its load and linearised response, which carry the
 * stiffness) and through the geometry (where the flagellum is, which sets the
 * single-layer matrix); for a bend of the hook the geometry's share is large (about 40 %,
 * test_held_geometry).
 * HS_GEOMETRY_CORRECTED (default): the flagellum is placed at the predicted hook state
 * (the extrapolation that starts Newton: cubic in the last four states when they lie one
 * step apart, linear otherwise) and the geometry held there (hs_dynamics_hold_geometry)
 * while Newton solves the rod implicitly, a 12 x 12 system per evaluation; then placed
 * again at Newton's answer and Newton run again, until the next placing would move the
 * answer by less than the Newton tolerance (the placings contract by about 10 each at
 * dt = 0.005; at most 4, typically 2 near a wall: the cubic extrapolation lands within
 * 1.5e-4 of the answer where the linear one was 2.4e-3 off, and needed 3).  The wall's
 * image part is placed at the linear extrapolation whatever the placings do: it is part
 * of the scheme, and the placings only solve it.  That converges to
 * the implicit scheme's answer: above the wall (k^H = 1, 548 nodes, dt = 0.005) the two
 * agree to 1.7e-4 in h and 6.7e-4 in psi over 3 tau (1.5e-4 and 2.8e-4 with the linear
 * first placing), 12-30 times below the step's own error, at 0.4 of the cost (two
 * placings of the linear extrapolation, fixed: a drift of 3e-3 in h by t = 3).
 * HS_GEOMETRY_PREDICTED: the first placing only, one factorisation per step: the geometry
 * is explicit; second order, but it departs from the implicit answer by 3-10 times the
 * step's own error (the slow bend's damping is off by about 10 % at dt = 0.01), for quick
 * looks.
 * HS_GEOMETRY_IMPLICIT: every evaluation places the flagellum at its own hook state (the
 * full 3N + 12 system each time, solved by refinement with one step's factors): the
 * fully implicit scheme, which runs made before this choice existed used. */
typedef enum hs_geometry { HS_GEOMETRY_CORRECTED = 0, HS_GEOMETRY_PREDICTED, HS_GEOMETRY_IMPLICIT } hs_geometry;

/* Where a step above the wall takes the wall's image part (it depends on the pose and on
 * where the flagellum is).
 * HS_WALL_IMAGE_STEP (default): once per step, at the pose predicted for the step's end
 * (Adams-Bashforth 2) and the linearly extrapolated hook state; every placing of the
 * geometry and every Newton iterate of the step use it.
 * HS_WALL_IMAGE_PLACING: assembled again at every placing of the held geometry
 * (HS_GEOMETRY_CORRECTED or PREDICTED), for that placing's own pose: the first at the
 * predicted pose and the placing's hook state, each later one at the pose corrected
 * (trapezoidal rule, or Adams-Moulton 3) from the last placing's answer and its hook
 * state: the image part then follows the step's answer as the flagellum's free-space
 * part does (about two assemblies and factorisations more per step, 1.7 times the CPU): a
 * diagnostic of what the held image part costs in accuracy.  Measured (k^H = 1 from 1 abar,
 * 548 nodes, dt = 0.005): the means per tau-bar of h and e^B_z within 1.1e-3 and 7e-4 of
 * the held part's until contact, below the step's own error (tests/bench/README.md). */
typedef enum hs_wall_image { HS_WALL_IMAGE_STEP = 0, HS_WALL_IMAGE_PLACING } hs_wall_image;

typedef struct hs_stepper_opts {
    hs_scheme scheme;
    hs_geometry geometry;
    double dt;        /* tau-bar */
    double duration;  /* tau-bar */
    /* above a wall a step whose predicted pose reaches through it is cut by 4 (down to
     * dt / 1000); then hs_run returns HS_EWALL */
    double tol;       /* Newton: converged when the full update of the hook state is
                       * below tol times its scale (dynamics.h's scales); 1e-5 moves psi and
                       * x^B by ~2e-6 from 1e-7 near a wall, with two thirds of the solves */
    int max_newton;   /* iterations per step before the step fails */
    /* error-controlled steps (adaptive = 1; the scheme must be BDF2): each step's local
     * error is estimated, the step rejected when it exceeds the tolerance, and the next step
     * chosen from it (see "Adaptive steps" above); dt is then the first step tried */
    int adaptive;
    double rtol, atol; /* a step's largest local error (natural sizes) below rtol + atol */
    double dt_max;     /* the longest step, tau-bar (0: no bound) */
    /* fixed steps: the run's first dt is taken as ramp + 1 steps, dt/2^ramp twice and then
     * doubling, so that the fast relaxation of a hook started out of its balance (the
     * free hook placed at a wall, a straight hook) is resolved ("The start" above);
     * 0: one step of dt (runs made before this option existed) */
    int ramp;
    hs_wall_image wall_image; /* the image part once a step (default) or per placing */
} hs_stepper_opts;

#define HS_STEPPER_MAX_RAMP 30
#define HS_STEPPER_RAMP_REPEATS 8 /* steps of each length in the ramp (twice that of the first) */
#define HS_STEPPER_START_FRACTION 1e-4 /* adaptive steps: the untested first step, a fraction of opts.dt */

hs_stepper_opts hs_stepper_opts_default(void);

/* Fills s for time 0 at x^B = x0, orientation Q0 and hook state h (rates and pose
 * computed; with a wall, the image part is set at that pose). */
hs_status hs_state_init(hs_dynamics *d, const double x0[3], const double Q0[9],
                        const hs_hook_state *h, hs_state *s, hs_error *err);

/* Whether s (a state read back from a checkpoint) is one this dynamics could have made:
 * the hook's twist moment m_3^B equal to -tau^M as in every state, and with a wall x^B
 * above it.  HS_EINPUT names what is not. */
hs_status hs_state_check(const hs_dynamics *d, const hs_state *s, hs_error *err);

/* Advances s to o->duration (from s->t, which may be a state saved part-way), calling obs
 * (may be NULL) after every step. */
hs_status hs_run(hs_dynamics *d, hs_state *s, const hs_stepper_opts *o, hs_observer obs,
                 void *user, hs_error *err);

#endif

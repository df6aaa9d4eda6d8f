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
 * The stepper hands every accepted step to an observer, which may stop the run.
 */
#ifndef HOOKSWIM_STEPPER_H
#define HOOKSWIM_STEPPER_H

#include "hookswim/dynamics.h"

typedef struct hs_state {
    double t;         /* time, tau-bar */
    double x[3];      /* x^B, lab frame, abar */
    double Q[9];      /* body orientation, row-major; columns e^B, e^perp, e^B x e^perp */
    hs_hook_state h;  /* hook state */
    hs_rates r;       /* rates at this state (body frame) */
    hs_hook_pose pose;/* hook and flagellum placed (body frame) */
    int step;         /* steps done */
    double dt;        /* the last step, tau-bar (o->dt unless Newton needed it cut) */
    int cuts;         /* step cuts so far */
    int newton;       /* Newton iterations of the last step */
    int jacobians;    /* Jacobians computed so far */
} hs_state;

/* Called after the initial state and after every step; a non-zero return stops the
 * run (hs_run then returns HS_OK). */
typedef int (*hs_observer)(const hs_state *s, void *user);

/* How the hook state is advanced.  HS_SCHEME_EULER is the paper's: backward Euler for
 * n^B, the trapezoidal rule for m_1^B, m_2^B (first order; and the trapezoidal rule,
 * A- but not L-stable, lets the stiff moment modes ring from step to step after a start
 * out of equilibrium).  HS_SCHEME_BDF2: BDF2 for all five (second order, L-stable;
 * backward Euler on the first step and after a change of step). */
typedef enum hs_scheme { HS_SCHEME_BDF2 = 0, HS_SCHEME_EULER } hs_scheme;

typedef struct hs_stepper_opts {
    hs_scheme scheme;
    double dt;        /* tau-bar */
    double duration;  /* tau-bar */
    double tol;       /* Newton: converged when the update of the hook state is below
                       * tol times its scale (steady.h's scales) */
    int max_newton;   /* iterations per step before the step fails */
} hs_stepper_opts;

hs_stepper_opts hs_stepper_opts_default(void);

/* Fills s for time 0 at x^B = x0, orientation Q0 and hook state h (rates and pose
 * computed). */
hs_status hs_state_init(hs_dynamics *d, const double x0[3], const double Q0[9],
                        const hs_hook_state *h, hs_state *s, hs_error *err);

/* Advances s to o->duration (from s->t), calling obs (may be NULL) after every step. */
hs_status hs_run(hs_dynamics *d, hs_state *s, const hs_stepper_opts *o, hs_observer obs,
                 void *user, hs_error *err);

#endif

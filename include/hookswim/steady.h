/* steady.h - steady states of the elastic hook in unbounded fluid (paper Sec. II E).
 *
 * With an axisymmetric body in free space the hook rates in the hook frame depend only
 * on the hook state: z = (n_1, n_2, n_3, m_1, m_2) -> F(z) = (ndot_1..3, mdot_1, mdot_2)
 * (m_3 = -tau^M fixed).  Steady states are roots of F, found by Newton's method with a
 * central-difference Jacobian and a backtracking line search; their stability is the
 * largest real part Lambda of the Jacobian's eigenvalues (LAPACK dgeev): stable when
 * Lambda < 0.  At a steady state the flagellum turns rigidly about e^B and the mean
 * swimming speed is U* = U^B . W/|W|, W = Omega^B + omega^M e^B (Eq. 17).
 */
#ifndef HOOKSWIM_STEADY_H
#define HOOKSWIM_STEADY_H

#include "hookswim/dynamics.h"

typedef struct hs_steady_opts {
    double tol;      /* converged when the hook's shape changes by less than tol per motor
                      * radian: |dX^T/dt|/L^H and |Omega^H| over |omega_M| */
    int max_iter;    /* Newton iterations */
    double fd_rel;   /* central-difference step of the Jacobian, relative to the scales */
} hs_steady_opts;

hs_steady_opts hs_steady_opts_default(void);

typedef struct hs_steady {
    hs_hook_state h;    /* the steady hook state */
    hs_rates r;         /* rates there (hook rates ~ 0) */
    hs_hook_pose pose;
    double psi_star;    /* steady alignment angle, rad */
    double U_star;      /* Eq. (17), abar per tau-bar; < 0: body first */
    double Lambda;      /* largest real part of the Jacobian's eigenvalues, 1/tau-bar */
    double eig_re[5], eig_im[5];
    double residual;    /* shape change per motor radian at the end (see tol) */
    int iterations;
    int converged;
    int evaluations;    /* BEM solves used (of the whole continuation: hs_steady_continue) */
    int arclength;      /* hs_steady_continue: points of the branch traced along its arclength
                         * (0: the steps in k^H did not stall) */
} hs_steady;

/* Newton from guess (m[2] is forced to -tau^M).  Returns HS_EMAXITER when it does not
 * converge (out is still filled with the last iterate), other errors as hs_dynamics_rates. */
hs_status hs_steady_solve(hs_dynamics *d, const hs_hook_state *guess, const hs_steady_opts *o,
                          hs_steady *out, hs_error *err);

/* Shape A's steady hook at k^H = 1 (550 nodes, contour length): a start for Newton. */
hs_hook_state hs_steady_default_guess(void);

/* The steady state at hook length `length`, stiffness k_to and gamma by continuation in
 * k^H from guess (a steady state at stiffness k_from; k_from = k_to: Newton from guess):
 * the first step at most 0.25, a step that converged in at most 4 iterations doubles the
 * next (to at most 1), one that did not converge in 8 is halved and retried (down to
 * 0.07); the points before k_to are converged to 1e-4 only and start the next through
 * the secant of the last two; Newton's Jacobian is kept along the way and corrected by
 * Broyden updates, differenced afresh when a step makes too little progress.  Where the
 * steps stall (a step would be cut below 0.07), the branch is followed on by
 * pseudo-arclength continuation from the last point reached (at most 400 points, each by
 * Newton's method with a fresh Jacobian) until it passes k_to, and Newton's method at k_to
 * ends it (out->arclength counts those points).  *newton adds up the iterations;
 * out->iterations and out->evaluations count the whole continuation. */
hs_status hs_steady_continue(hs_dynamics *d, double gamma, double length, double k_to,
                             double k_from, const hs_hook_state *guess, hs_steady *out,
                             int *newton, hs_error *err);

/* A start for Newton at stiffness k for swimmer p: the steady states of shape A (or B,
 * by p's body aspect) kept in steady.c along k^H = 0.3 ... 3, interpolated linearly.
 * *k_near and *near: the nearest kept stiffness and its steady state. */
hs_hook_state hs_steady_guess(const hs_swimmer_params *p, double k, double *k_near, hs_hook_state *near);

/* The steady state of swimmer p (its hook's length, stiffness and Gamma set on d): Newton
 * (at most 10 iterations) from hs_steady_guess, and where that fails, hs_steady_continue
 * from the nearest kept state.  Errors as hs_steady_continue. */
hs_status hs_steady_find(hs_dynamics *d, const hs_swimmer_params *p, hs_steady *out, int *newton,
                         hs_error *err);

#endif

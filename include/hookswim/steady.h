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
    int evaluations;    /* BEM solves used */
} hs_steady;

/* Newton from guess (m[2] is forced to -tau^M).  Returns HS_EMAXITER when it does not
 * converge (out is still filled with the last iterate), other errors as hs_dynamics_rates. */
hs_status hs_steady_solve(hs_dynamics *d, const hs_hook_state *guess, const hs_steady_opts *o,
                          hs_steady *out, hs_error *err);

/* Shape A's steady hook at k^H = 1 (550 nodes, contour length): a start for Newton. */
hs_hook_state hs_steady_default_guess(void);

/* Newton at hook length `length`, stiffness k_to and gamma, from guess (a steady state at
 * stiffness k_from); where Newton fails from there, k^H is walked from k_from to k_to in
 * steps of at most 0.1 that halve on failure.  *newton adds up the iterations. */
hs_status hs_steady_continue(hs_dynamics *d, double gamma, double length, double k_to,
                             double k_from, const hs_hook_state *guess, hs_steady *out,
                             int *newton, hs_error *err);

#endif

/* bem.h - the boundary-element system of the single-layer equation (paper Eq. 1).
 *
 * With q = -f the force per area the surface exerts on the fluid, the velocity at a
 * collocation node x_i is
 *
 *     u(x_i) = (1/(8 pi mu)) sum_e int_e G(x_i, x) q(x) dS(x),   mu = 1,
 *
 * q interpolated by the quadratic shape functions from its nodal values.  The 3N x 3N
 * matrix of that map is assembled here.  On a closed surface the operator has the
 * normal n as a near-null vector (int G n dS = 0); the matrix is deflated with the
 * rank-one term n_i (int n N_j dS)^T ell/S for each rigid part (S its area, ell =
 * sqrt(S/4 pi)).  That changes nothing for velocities of rigid motion (their flux
 * through the part vanishes) and makes the traction unique and the system well
 * conditioned.
 *
 * The assemblies below run on hs_parallel_threads() threads (parallel.h); what they write
 * is bitwise the same on any number of them.
 */
#ifndef HOOKSWIM_BEM_H
#define HOOKSWIM_BEM_H

#include "hookswim/error.h"
#include "hookswim/layer.h"
#include "hookswim/mesh.h"

typedef struct hs_bem_opts {
    int wall;            /* nonzero: no-slip wall at z = 0, fluid in z > 0 (Blake) */
    int no_deflation;    /* nonzero: leave the near-null normal mode in */
    hs_layer_opts layer; /* element quadrature */
} hs_bem_opts;

hs_bem_opts hs_bem_opts_default(void);

/* Writes the 3N x 3N single-layer matrix of mesh m into A, column-major with leading
 * dimension lda >= 3N (A[row + col*lda]; row 3i+a is u_a at node i, column 3j+b is
 * q_b at node j). */
hs_status hs_bem_assemble(const hs_mesh *m, const hs_bem_opts *o, double *A, int lda,
                          hs_error *err);

/* Adds to A (layout as above) the integrals for the collocation nodes of part row_part
 * against the elements of part elem_part (-1: all), without deflation: a block of the
 * matrix, for callers that keep the blocks that do not change. */
hs_status hs_bem_assemble_parts(const hs_mesh *m, const hs_bem_opts *o, int row_part,
                                int elem_part, double *A, int lda, hs_error *err);

/* Adds to A (layout as above) only the wall-image part of Blake's tensor (wall z = 0 of
 * m's frame), every node against every element: the part of the matrix that changes
 * when the mesh moves relative to the wall while its free-space part stays. */
hs_status hs_bem_assemble_image(const hs_mesh *m, const hs_layer_opts *lo, double *A, int lda,
                                hs_error *err);

/* Adds the deflation term of part `part` (-1: every part) to A. */
hs_status hs_bem_deflate(const hs_mesh *m, int part, double *A, int lda, hs_error *err);

/* Solves A X = B in place (column-major, n x nrhs) with LAPACK's dgesv. */
hs_status hs_bem_solve(int n, int nrhs, double *A, int lda, double *B, int ldb, hs_error *err);

/* Resistance matrix of the rigid body meshed by m about `centre`: F = R U with
 * F = (force, torque) the body exerts on the fluid and U = (velocity, angular
 * velocity), R[6*row + col] row-major.  R is positive definite. */
hs_status hs_bem_resistance(const hs_mesh *m, const hs_bem_opts *o, const double centre[3],
                            double R[36], hs_error *err);

#endif

/* layer.h - integrals of the Stokes single-layer operator over one curved element.
 *
 * For a target x0 and an element e it adds to B[6][9]
 *
 *     B_k += int_e K(x0, x) N_k(x) dS(x),      k = 0..5 (row-major 3x3 per k),
 *
 * with K the free-space Stokeslet or the wall image part of Blake's tensor (greens.h).
 * How it integrates:
 *   - far from the element: the cached 7-point or 16-point rule;
 *   - near (the thin flagellum tube, small wall gaps): the parametric triangle is cut in
 *     two across its longest side, recursively, where a piece is closer to the
 *     near-singular point (x0, or its mirror image x0* for the image kernel) than
 *     eta_near times its longest side;
 *   - x0 a node of the element (the 1/r singularity): pieces with x0 at a corner,
 *     bisected along their longest side until their elongation (longest side over the
 *     height on it: 2/sqrt(3) for an equilateral triangle) is at most max_aspect, each
 *     integrated in Duffy's collapsed coordinates (the Jacobian cancels 1/r) with
 *     n_duffy^2 Gauss-Legendre points.
 */
#ifndef HOOKSWIM_LAYER_H
#define HOOKSWIM_LAYER_H

#include "hookswim/mesh.h"

typedef enum hs_kernel {
    HS_KERNEL_FREE = 0, /* Stokeslet */
    HS_KERNEL_IMAGE     /* wall image part of Blake's tensor (wall z = 0) */
} hs_kernel;

typedef struct hs_layer_opts {
    double eta_far;    /* 7-point rule when distance >= eta_far * size */
    double eta_near;   /* 16-point rule when distance >= eta_near * size, else subdivide */
    double max_aspect; /* singular pieces are bisected until this elongated at most */
    int max_depth;     /* bound on recursive subdivision */
    int n_duffy;       /* Gauss-Legendre points per direction in Duffy coordinates */
} hs_layer_opts;

/* Defaults (checked by the tests against a much stricter setting). */
hs_layer_opts hs_layer_opts_default(void);

/* One element with its far-field quadrature points cached. */
typedef struct hs_layer_elem {
    hs_elem_geom g;     /* geometry */
    double centroid[3]; /* x(1/3, 1/3) */
    double size;        /* twice the largest centroid-to-node distance */
    /* the points of the 7- and 16-point rules laid out for vector loops: coordinates,
     * then weight * Jacobian * shape function k of each point (k = 0..5) */
    double s7[3][16], w7[6][16]; /* 8 used: 7 points and a padding one of weight 0 */
    double s16[3][16], w16[6][16];
} hs_layer_elem;

void hs_layer_elem_init(hs_layer_elem *E, const hs_elem_geom *g);

/* Adds the integrals to B[54].  singular_node is the local index (0..5) of x0 in the
 * element when x0 is one of its nodes, else -1. */
void hs_layer_integrate(const hs_layer_elem *E, const double x0[3], int singular_node,
                        hs_kernel kernel, const hs_layer_opts *opts, double B[54]);

#endif

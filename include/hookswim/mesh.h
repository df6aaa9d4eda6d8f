/* mesh.h - surface meshes of curved quadratic (6-node) triangles.
 *
 * Owns: the hs_mesh type, the prolate spheroid (cell body) and the closed tube
 * (flagellum) builders, and the geometry of one element (map, tangents, Jacobian).
 *
 * Element node order: corners 0, 1, 2 then edge midpoints (0-1), (1-2), (2-0); corners
 * run anticlockwise seen from the fluid, so (dx/dxi x dx/deta) is the outward normal.
 * Reference triangle (xi, eta): (0,0), (1,0), (0,1).
 */
#ifndef HOOKSWIM_MESH_H
#define HOOKSWIM_MESH_H

#include "hookswim/error.h"

typedef struct hs_mesh {
    int n_nodes;
    double *x;      /* node positions, 3 per node */
    int *node_part; /* rigid part of each node (0 = cell body, 1 = flagellum, ...) */
    int n_elems;
    int *elem;      /* 6 node indices per element */
    int *elem_part; /* part of each element */
    double *centre; /* per node, the centre of the node's local cross-section (3 per
                     * node; NULL for plain isoparametric elements), see hs_elem_geom */
} hs_mesh;

/* Geometry of one element.  With `radial` set, the surface is
 *     x(xi) = C(xi) + rho(xi) (X(xi) - C(xi)) / |X(xi) - C(xi)|,
 * X, C and rho = |X_k - C_k| interpolated by the quadratic shape functions from the
 * nodes and their centres: circles (the tube's cross-sections, its caps, a sphere) are
 * then exact and other surfaces follow their nodes' radial distance.  Without it,
 * x(xi) = X(xi) (isoparametric). */
typedef struct hs_elem_geom {
    double X[18]; /* node positions */
    double C[18]; /* their centres */
    double r[6];  /* |X_k - C_k| */
    int radial;
    double poly[7][6]; /* monomial coefficients (1, xi, eta, xi^2, xi eta, eta^2) of the
                        * interpolated fields: C (or X) in 0..2, X - C in 3..5, rho in 6;
                        * filled by hs_elem_geom_init */
} hs_elem_geom;

/* Fills g->r and g->poly from g->X, g->C and g->radial. */
void hs_elem_geom_init(hs_elem_geom *g);


/* Frees what m holds and zeroes it (NULL-safe). */
void hs_mesh_clear(hs_mesh *m);

/* Appends a copy of src to dst. */
hs_status hs_mesh_append(hs_mesh *dst, const hs_mesh *src, hs_error *err);

/* Node count of hs_mesh_spheroid at this level: 40 level^2 + 2. */
int hs_mesh_spheroid_nodes(int level);

/* Prolate spheroid with semi-axis a along x and b along y and z, centred at `centre`,
 * from an icosahedron with each edge cut into `level` parts (level >= 1).  Replaces
 * whatever *m held. */
hs_status hs_mesh_spheroid(double a, double b, const double centre[3], int level, int part,
                           hs_mesh *m, hs_error *err);

/* Closed tube of `radius` about a centreline sampled at n_rings points (n_rings odd,
 * >= 3): c[3*r] are the ring centres, n1[3*r] and n2[3*r] orthonormal vectors normal
 * to the centreline with n1 x n2 along the direction of increasing r.  `around`
 * elements go round the tube (2*around nodes per ring).  Each end is closed with a
 * hemispherical cap.  Node count: 2*around*n_rings + 2*(around + 1). */
hs_status hs_mesh_tube(const double *c, const double *n1, const double *n2, int n_rings,
                       double radius, int around, int part, hs_mesh *m, hs_error *err);

/* Quadratic shape functions at (xi, eta). */
void hs_shape6(double xi, double eta, double N[6]);

/* Element geometry at (xi, eta): position x, the two tangents and the area Jacobian
 * |x_xi ^ x_eta|.  Any of x, t1, t2 may be NULL. */
double hs_elem_map(const hs_elem_geom *g, double xi, double eta, double x[3], double t1[3],
                   double t2[3]);

/* The geometry of element e. */
void hs_mesh_elem_geom(const hs_mesh *m, int e, hs_elem_geom *g);

/* Outward unit normal at every node (average of the normals of the elements that share
 * it), n[3*N]. */
void hs_mesh_node_normals(const hs_mesh *m, double *n);

/* Integrals of the shape function of every node: w[j] = int N_j dS, mom[3j..] =
 * int x N_j dS (mom may be NULL) and nw[3j..] = int n N_j dS (nw may be NULL).  With
 * them the integral of an interpolated field q is sum_j w_j q_j and its moment about c
 * is sum_j (mom_j - c w_j) ^ q_j, exactly. */
void hs_mesh_node_weights(const hs_mesh *m, double *w, double *mom, double *nw);

/* Total area of the elements of part `part` (all parts when part < 0). */
double hs_mesh_area(const hs_mesh *m, int part);

/* Rigidly moves the nodes of part `part`: x <- Q x + t (Q row-major 3x3). */
void hs_mesh_transform(hs_mesh *m, int part, const double Q[9], const double t[3]);

#endif

/* helix.h - the centreline of the helical flagellum and the tube built about it.
 *
 * In the flagellum's own frame (origin at the proximal end of the centreline, helix
 * axis along +x):
 *
 *     c(z) = (z, A E(z) cos(k z + phase), h A E(z) sin(k z + phase)),  0 <= z <= Z,
 *
 * k = 2 pi / pitch, h = +1 for a right-handed and -1 for a left-handed helix, and the
 * amplitude envelope E(z) = 1 - exp(-kE^2 z^2) of the rigid-hook model (Higdon 1979;
 * Shum et al. 2010) or E = 1 (kE = 0, the Kirchhoff-hook model).
 */
#ifndef HOOKSWIM_HELIX_H
#define HOOKSWIM_HELIX_H

#include "hookswim/error.h"
#include "hookswim/mesh.h"

typedef struct hs_helix {
    double amplitude; /* A, abar */
    double pitch;     /* abar */
    double kE;        /* envelope wavenumber, 1/abar; 0: constant amplitude */
    double phase;     /* rad */
    int hand;         /* +1 right-handed, -1 left-handed */
    double z_end;     /* axial length Z, abar */
} hs_helix;

/* c(z), c'(z) and c''(z); any output may be NULL. */
void hs_helix_eval(const hs_helix *h, double z, double c[3], double d1[3], double d2[3]);

/* Arc length of the centreline from 0 to z. */
double hs_helix_arclength(const hs_helix *h, double z);

/* The z at which the arc length from 0 equals s (s >= 0). */
double hs_helix_z_at(const hs_helix *h, double s);

/* Largest curvature of the centreline on [0, z_end]. */
double hs_helix_max_curvature(const hs_helix *h);

/* Tube of `radius` about the centreline, n_rings rings (odd) evenly spaced in arc
 * length and `around` elements round, capped at both ends (mesh.h); the nodes get part
 * `part`.  The ring frames are transported along the curve without twist (rotation
 * minimising, double reflection of Wang et al. 2008). */
hs_status hs_helix_tube(const hs_helix *h, double radius, int n_rings, int around, int part,
                        hs_mesh *m, hs_error *err);

#endif

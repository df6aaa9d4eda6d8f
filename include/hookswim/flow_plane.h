/* flow_plane.h - the planes through a swimmer on which its flow is shown: `hookswim field`'s
 * planes and box, and the translucent plane of a movie (render.flow = plane).  One place
 * for their geometry, so that the still, the movie and the field's CSV show the same plane.
 *
 * Lab frame, abar.  The window's first axis a1 runs along the swimmer (e^B's horizontal
 * part; for across, the horizontal normal to the flagellum's axis e^T), a2 up the plane:
 *   symmetry    the vertical plane through the body's axis (e^B and z) through x^B;
 *   horizontal  the plane z = height;
 *   across      the plane through the flagellum's middle normal to e^T;
 *   box         along the swimmer, across it (a2, horizontal) and up (a3).
 */
#ifndef HOOKSWIM_FLOW_PLANE_H
#define HOOKSWIM_FLOW_PLANE_H

#include "hookswim/dynamics.h"
#include "hookswim/mesh.h"
#include "hookswim/movie.h"

typedef enum {
    HS_FLOW_PLANE_SYMMETRY = 0,
    HS_FLOW_PLANE_HORIZONTAL,
    HS_FLOW_PLANE_ACROSS,
    HS_FLOW_PLANE_BOX
} hs_flow_plane_kind;

/* origin c (the window's centre), unit orthogonal axes a1, a2 (and a box's a3); the window's
 * size W along a1, H along a2, D along a3 (abar). */
typedef struct hs_flow_plane {
    double c[3], a1[3], a2[3], a3[3];
    double W, H, D;
} hs_flow_plane;

/* The plane of kind through the swimmer of sample smp whose lab-frame mesh is m (flow.h's
 * hs_flow_mesh: the flagellum's nodes have node_part 1) and hook pose `pose`; height: the
 * horizontal plane's z.  The window: the default size (symmetry and horizontal 1.4 L + 2
 * long, L the swimmer's extent along a1, half as high; across 3 x 3; a box as deep as
 * high), and with wall, a symmetry plane or box raised so that it starts at the wall. */
void hs_flow_plane_make(hs_flow_plane_kind kind, const hs_movie_sample *smp, const hs_mesh *m,
                        const hs_hook_pose *pose, double height, int wall, hs_flow_plane *pl);

/* The nx x ny (x nz, for a box) points of the window, evenly spaced corner to corner, x
 * fastest: x[3 nx ny nz]. */
void hs_flow_plane_points(const hs_flow_plane *pl, int nx, int ny, int nz, double *x);

#endif

/* swimmer.h - the model bacterium: parameters, geometry and meshes, and the
 * rigid-hook swimmer (the paper's reference model, its U_R).
 *
 * Frames.  The body frame has its origin at the body-hook junction x^B, e^B = +x
 * pointing from the cell body towards the hook and flagellum, and e^perp = +y.  The
 * cell body is the prolate spheroid of volume 4 pi/3 (a b^2 = 1) centred at (-a, 0, 0).
 * The flagellum mesh is built in its own frame (helix.h): origin at the proximal end of
 * its centreline, helix axis along +x.  In the rigid-hook model that frame is the body
 * frame moved by hook.length along e^B: a gap of one hook length separates the body's
 * pole from the start of the flagellum's centreline, where the envelope E(z) starts
 * the helix from zero amplitude.
 *
 * Units: lengths in abar, mu = 1, motor torque tau^M = 1, time in tau = 16 pi^2 abar^3
 * mu / tau^M.  Sign of the motor: the hook exerts -tau^M e^B on the body and +tau^M
 * e^B on the flagellum (paper: m_3^B = -tau^M), so the flagellum turns about +e^B.
 */
#ifndef HOOKSWIM_SWIMMER_H
#define HOOKSWIM_SWIMMER_H

#include "hookswim/bem.h"
#include "hookswim/error.h"
#include "hookswim/helix.h"
#include "hookswim/mesh.h"

#include <math.h>

/* The time unit tau = 16 pi^2 abar^3 mu / tau^M in the solver's natural unit
 * abar^3 mu / tau^M: the period of a sphere of radius abar turned by torque tau^M. */
#define HS_TAU_BAR (16.0 * M_PI * M_PI)

typedef enum hs_hook_model { HS_HOOK_KIRCHHOFF = 0, HS_HOOK_RIGID } hs_hook_model;
typedef enum hs_length_measure { HS_LENGTH_AXIAL = 0, HS_LENGTH_CONTOUR } hs_length_measure;

typedef struct hs_swimmer_params {
    double body_aspect;        /* length/width of the spheroid */
    hs_hook_model hook_model;
    double hook_length;        /* L^H, abar */
    double hook_stiffness;     /* k^H = EI/(tau^M L^H), dimensionless */
    double hook_gamma;         /* Gamma = GJ/EI, twist/bend stiffness ratio */
    double flag_length;        /* abar, contour or axial as flag_length_measure says */
    hs_length_measure flag_length_measure;
    double flag_radius;        /* tube radius, abar */
    double flag_pitch;         /* abar */
    double flag_amplitude;     /* abar */
    int flag_hand;             /* -1 left-handed, +1 right-handed */
    double flag_phase;         /* rad, turn of the helix about its axis */
    double envelope_k;         /* k_E of the rigid-hook envelope, 1/abar; 0: 2 pi/pitch */
    double motor_torque;       /* tau^M; 1 in scene units */
    int mesh_nodes;            /* target total node count, body + flagellum */
    double mesh_body_fraction; /* share of the nodes the body gets */
    int mesh_around;           /* elements round the tube; 0: chosen from mesh_nodes */
} hs_swimmer_params;

/* Table I preset: shape 'A' or 'B' (anything else is treated as 'A'). */
void hs_swimmer_params_preset(hs_swimmer_params *p, char shape);

/* Body semi-axes from the aspect ratio: a along e^B, b across. */
void hs_swimmer_body_axes(double aspect, double *a, double *b);

/* The flagellum centreline the parameters describe (flagellum frame). */
hs_helix hs_swimmer_helix(const hs_swimmer_params *p);

/* Mesh sizes chosen from the parameters. */
typedef struct hs_mesh_plan {
    int body_level; /* icosahedron subdivision of the body */
    int around;     /* elements round the tube */
    int rings;      /* rings along the tube (odd) */
    int nodes;      /* resulting total */
} hs_mesh_plan;
hs_mesh_plan hs_swimmer_mesh_plan(const hs_swimmer_params *p);

typedef struct hs_swimmer {
    hs_swimmer_params p;
    double a, b;      /* body semi-axes */
    hs_helix helix;   /* flagellum centreline, flagellum frame */
    hs_mesh_plan plan;
    hs_mesh body;     /* body frame, part 0 */
    hs_mesh flag;     /* flagellum frame, part 1 */
} hs_swimmer;

/* Checks the parameters (ranges and geometry: the flagellum tube must not fold on
 * itself nor reach into the body) and builds the meshes.  *out is freed with
 * hs_swimmer_free.  Bad parameters give HS_EINPUT naming the keys at fault. */
hs_status hs_swimmer_create(const hs_swimmer_params *p, hs_swimmer **out, hs_error *err);
void hs_swimmer_free(hs_swimmer *s);

/* The whole swimmer in the body frame with the rigid-hook geometry (part 0 body,
 * part 1 flagellum). */
hs_status hs_swimmer_rigid_mesh(const hs_swimmer *s, hs_mesh *m, hs_error *err);

/* Velocities of the free rigid-hook swimmer in unbounded fluid, body frame, in scene
 * units (abar per tau-bar, radians per tau-bar). */
typedef struct hs_rigid_state {
    double U[3];     /* U^B, velocity of x^B */
    double Omega[3]; /* Omega^B, body angular velocity */
    double omega_M;  /* motor rate: flagellum angular velocity relative to body, along e^B */
    double U_star;   /* Eq. (17): mean velocity along the axis of the helical path; < 0
                      * when the swimmer moves body first (against e^B) */
    int nodes;
} hs_rigid_state;

/* The linear system of the rigid-hook swimmer on mesh m (from hs_swimmer_rigid_mesh):
 * n = 3N + 7 unknowns (tractions q, U^B, Omega^B, omega_M) in A (column-major, n x n)
 * and the right-hand side rhs[n].  Rows: collocation (3N), force (3), torque about x^B
 * (3), motor torque on the flagellum along e^B = tau^M (1). */
hs_status hs_swimmer_rigid_assemble(const hs_swimmer *s, const hs_bem_opts *o, const hs_mesh *m,
                                    double *A, double *rhs, hs_error *err);

/* Reads the velocities out of the solution x of that system. */
void hs_swimmer_rigid_unpack(const double *x, int n_nodes, hs_rigid_state *out);

hs_status hs_swimmer_rigid_solve(const hs_swimmer *s, const hs_bem_opts *o, hs_rigid_state *out,
                                 hs_error *err);

/* Eq. (17): U* = U . W/|W| with W = Omega^B + omega_M e^B. */
double hs_mean_speed(const double U[3], const double Omega[3], double omega_M, const double eB[3]);

#endif

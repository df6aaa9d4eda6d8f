/* wall_lab.h - the swimmer above the wall solved independently of dynamics.c, entirely in
 * the lab frame, from the paper's equations (Eqs. 1, 2, 12-15): the body placed at x^B with
 * orientation Q, the hook shot in the lab frame from its base frame there, the flagellum
 * attached to the hook's far end, the whole single-layer matrix (free space and Blake's
 * image part, every node against every element) assembled for that placement, the 3N + 12
 * unknowns (tractions, U^B, Omega^B, ndot, mdot_1, mdot_2, omega^M) and the 12 balances
 * written out afresh (lab_solve); the rigid-hook model likewise (lab_solve_rigid, 3N + 7),
 * and the elastic shape with its flagellum attached rigidly (lab_solve_frozen).  Shared
 * with the library: the quadrature and kernels (hs_bem_assemble*), the meshes in their own
 * frames, and the rod's response (hs_rod_shoot, hs_rod_linearize).  Any part's wall image
 * can be left out (LAB_IMAGE_*).  Used by test_wall_elastic_lab and test_wall_dynamics
 * (against hs_dynamics_rates) and by bench_pitch_origin.
 */
#ifndef HOOKSWIM_WALL_LAB_H
#define HOOKSWIM_WALL_LAB_H

#include "hookswim/bem.h"
#include "hookswim/dynamics.h"
#include "hookswim/rod.h"
#include "hookswim/swimmer.h"
#include "hookswim/vec3.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Which elements' wall images enter the matrix: the body's, the flagellum's (both: Blake's
 * tensor; none: free space). */
enum { LAB_IMAGE_BODY = 1, LAB_IMAGE_FLAG = 2, LAB_IMAGE_ALL = 3 };

typedef struct lab_result {
    double U[3], Omega[3];       /* U^B, Omega^B in the body frame (columns of Q), per tau-bar */
    double Ulab[3], Wlab[3];     /* the same in the lab frame */
    double ndot[3], mdot[2], omega_M; /* hook rates (components in d_i^B), motor rate */
    double F[2][3], T[2][3];     /* force and torque about x^B the fluid exerts on the body (0)
                                  * and on the flagellum (1), lab frame, tau^M units */
    double gap;                  /* lowest node above the wall (abar) */
} lab_result;

/* r with the rates of l in their place (the rest of r kept). */
static inline void lab_as_rates(const lab_result *l, hs_rates *r)
{
    hs_v3_copy(r->U, l->U);
    hs_v3_copy(r->Omega, l->Omega);
    hs_v3_copy(r->ndot, l->ndot);
    r->mdot[0] = l->mdot[0];
    r->mdot[1] = l->mdot[1];
    r->omega_M = l->omega_M;
}

/* Q with e^B_z = ez (pitch; < 0 tail-down), e^B's horizontal part along `azimuth`, and the
 * body rolled by `roll` about e^B (columns e^B, e^perp, e^B x e^perp). */
static inline void lab_orientation(double ez, double azimuth, double roll, double Q[9])
{
    double c = sqrt(1 - ez * ez);
    double eB[3] = {c * cos(azimuth), c * sin(azimuth), ez};
    double p0[3] = {-sin(azimuth), cos(azimuth), 0}, q0[3], eP[3], e3[3];
    hs_v3_cross(q0, eB, p0);
    for (int a = 0; a < 3; a++) eP[a] = cos(roll) * p0[a] + sin(roll) * q0[a];
    hs_v3_cross(e3, eB, eP);
    for (int a = 0; a < 3; a++) {
        Q[3 * a] = eB[a];
        Q[3 * a + 1] = eP[a];
        Q[3 * a + 2] = e3[a];
    }
}

/* The hook's base frame in the lab (rows d1^B, d2^B, d3^B): d3 = e^B, d1 = cos(phi) e^perp +
 * sin(phi) e^B x e^perp (dynamics.h), from the columns of Q. */
static inline void lab_base_frame(const double Q[9], double phi, double dB[9])
{
    for (int a = 0; a < 3; a++) {
        double eB = Q[3 * a], eP = Q[3 * a + 1], e3 = Q[3 * a + 2];
        dB[a] = cos(phi) * eP + sin(phi) * e3;
        dB[3 + a] = cos(phi) * e3 - sin(phi) * eP; /* d3 x d1 */
        dB[6 + a] = eB;
    }
}

/* Whether the rod's response is differenced along the body frame's axes (the columns of
 * Q) or along the lab's: central differences are not covariant (their truncation error,
 * ~1e-8 relative at HS_ROD_H_REL, depends on the directions differenced), so the body
 * frame's, dynamics.c's choice, makes the comparison exact to rounding; the lab's measures
 * that truncation (test_wall_elastic_lab prints both). */
static int lab_rod_in_lab;

/* J (rod.h's 6 x 6 response, lab frame) differenced along the body axes or the lab's. */
static inline int lab_linearize(const hs_rod_params *rp, const double Q[9], const double dB[9],
                                const double nB[3], const double mB[3], double J[36])
{
    hs_error err;
    if (lab_rod_in_lab) return hs_rod_linearize(rp, dB, nB, mB, HS_ROD_H_REL, J, &err) != HS_OK;
    double d[9], n[3], m[3], Jb[36]; /* everything turned by Q^T, J turned back blockwise */
    for (int i = 0; i < 3; i++) hs_m3_apply_t(d + 3 * i, Q, dB + 3 * i);
    hs_m3_apply_t(n, Q, nB);
    hs_m3_apply_t(m, Q, mB);
    if (hs_rod_linearize(rp, d, n, m, HS_ROD_H_REL, Jb, &err)) return 1;
    for (int bi = 0; bi < 2; bi++)
        for (int bj = 0; bj < 2; bj++)
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++) {
                    double v = 0; /* (Q Jb Q^T)_ab of block (bi, bj) */
                    for (int k = 0; k < 3; k++)
                        for (int l = 0; l < 3; l++) v += Q[3 * a + k] * Jb[6 * (3 * bi + k) + 3 * bj + l] * Q[3 * b + l];
                    J[6 * (3 * bi + a) + 3 * bj + b] = v;
                }
    return 0;
}

/* The single-layer matrix of mesh m (lab frame; 3N x 3N in A, leading dimension n): free
 * space, deflated, and the wall image of the elements `images` (LAB_IMAGE_*): Blake's
 * tensor whole for LAB_IMAGE_ALL.  Returns 0, or nonzero on failure. */
static inline int lab_matrix(const hs_mesh *m, int images, double *A, int n)
{
    hs_error err;
    const int N = m->n_nodes;
    hs_bem_opts o = hs_bem_opts_default();
    o.wall = images == LAB_IMAGE_ALL;
    if (hs_bem_assemble(m, &o, A, n, &err)) return 1;
    if (!images || images == LAB_IMAGE_ALL) return 0;
    double *I = calloc((size_t)9 * N * N, sizeof(double));
    int bad = !I || hs_bem_assemble_image(m, &o.layer, I, 3 * N, &err) != HS_OK;
    for (int j = 0; !bad && j < N; j++) {
        int part = m->node_part[j], keep = (part == 0 && (images & LAB_IMAGE_BODY)) ||
                                          (part == 1 && (images & LAB_IMAGE_FLAG));
        for (int c = 3 * j; keep && c < 3 * j + 3; c++)
            for (int r = 0; r < 3 * N; r++) A[(size_t)c * n + r] += I[(size_t)c * 3 * N + r];
    }
    free(I);
    return bad;
}

/* The rows and columns both hook models share, in the lab frame about x^B (A n x n,
 * column-major): at every node the rigid motion -U - Omega x (x - x^B) (columns cU, cU + 3)
 * and at the flagellum's the motor's -omega^M e^B x (x - x^B) (column cM); the force and
 * torque rows of the body's nodes at rB and of the flagellum's at rT (the same row for one
 * total balance). */
static inline void lab_rigid_rows(const hs_mesh *m, const double *w, const double *mom, const double xB[3],
                                  const double eB[3], double *A, int n, int cU, int cM, int rB, int rT)
{
    for (int i = 0; i < m->n_nodes; i++) {
        double x[3], v[3], mj[3];
        hs_v3_sub(x, m->x + 3 * i, xB);
        for (int a = 0; a < 3; a++) mj[a] = mom[3 * i + a] - xB[a] * w[i];
        const int r0 = m->node_part[i] == 0 ? rB : rT;
        for (int a = 0; a < 3; a++) {
            double e[3] = {0, 0, 0}, c[3];
            e[a] = 1;
            A[(size_t)(cU + a) * n + 3 * i + a] = -1;
            hs_v3_cross(v, e, x); /* Omega x x, column by column */
            for (int r = 0; r < 3; r++) A[(size_t)(cU + 3 + a) * n + 3 * i + r] = -v[r];
            A[(size_t)(3 * i + a) * n + r0 + a] = w[i]; /* int q, int (x - x^B) ^ q */
            hs_v3_cross(c, mj, e);
            for (int r = 0; r < 3; r++) A[(size_t)(3 * i + a) * n + r0 + 3 + r] = c[r];
        }
        if (m->node_part[i] != 1) continue;
        hs_v3_cross(v, eB, x);
        for (int r = 0; r < 3; r++) A[(size_t)cM * n + 3 * i + r] = -v[r];
    }
}

/* The force and torque about x^B the fluid exerts on each part, from the tractions q. */
static inline void lab_part_loads(const hs_mesh *m, const double *w, const double *mom, const double xB[3],
                                  const double *q, lab_result *out)
{
    for (int j = 0; j < m->n_nodes; j++) { /* the fluid's force on a part is -int q */
        int p = m->node_part[j];
        double mj[3], c[3];
        for (int a = 0; a < 3; a++) mj[a] = mom[3 * j + a] - xB[a] * w[j];
        hs_v3_cross(c, mj, q + 3 * j);
        for (int a = 0; a < 3; a++) {
            out->F[p][a] -= w[j] * q[3 * j + a];
            out->T[p][a] -= c[a];
        }
    }
}

/* The rates and loads from the solution b (tractions, then U, Omega at cU, omega^M at cM). */
static inline void lab_unpack(const hs_mesh *m, const double *w, const double *mom, const double xB[3],
                              const double Q[9], const double *b, int cU, int cM, lab_result *out)
{
    for (int a = 0; a < 3; a++) {
        out->Ulab[a] = HS_TAU_BAR * b[cU + a];
        out->Wlab[a] = HS_TAU_BAR * b[cU + 3 + a];
    }
    out->omega_M = HS_TAU_BAR * b[cM];
    hs_m3_apply_t(out->U, Q, out->Ulab);
    hs_m3_apply_t(out->Omega, Q, out->Wlab);
    lab_part_loads(m, w, mom, xB, b, out);
}

/* The elastic hook and the flagellum placed in the lab (lab_place): the mesh, the hook's
 * base frame, loads, far end and response there. */
typedef struct lab_hook {
    double dB[9], nB[3], mB[3], xT[3], J[36];
    hs_rod_end end;
} lab_hook;

/* Places swimmer s (elastic hook: EI = k^H tau^M L^H, Gamma, L^H from s->p, rod_steps RK4
 * steps) at x^B = xB, orientation Q (columns e^B, e^perp, e^B x e^perp), hook state (n, m
 * components in d_i^B, phi): the hook shot in the lab from its base frame there, the
 * flagellum's centreline starting at x^T with tangent d3^T and the helix's radial direction
 * at its start along d1^T (a point y of the flagellum frame goes to x^T + sum_i ((y - c0) .
 * u_i) d_i^T, u_i the helix's start frame).  *m receives the mesh (freed with
 * hs_mesh_clear).  Returns 0, or nonzero on failure. */
static inline int lab_place(const hs_swimmer *s, int rod_steps, const double xB[3], const double Q[9],
                            const double hn[3], const double hm[3], double phi, hs_mesh *m, lab_hook *k)
{
    hs_error err;
    const double tau = s->p.motor_torque, L = s->p.hook_length;
    hs_rod_params rp = hs_rod_params_default();
    rp.EI = s->p.hook_stiffness * tau * L;
    rp.gamma = s->p.hook_gamma;
    rp.length = L;
    rp.steps = rod_steps;
    lab_base_frame(Q, phi, k->dB);
    for (int a = 0; a < 3; a++) {
        k->nB[a] = hn[0] * k->dB[a] + hn[1] * k->dB[3 + a] + hn[2] * k->dB[6 + a];
        k->mB[a] = hm[0] * k->dB[a] + hm[1] * k->dB[3 + a] + hm[2] * k->dB[6 + a];
    }
    if (hs_rod_shoot(&rp, k->dB, k->nB, k->mB, &k->end, NULL, NULL, &err) ||
        lab_linearize(&rp, Q, k->dB, k->nB, k->mB, k->J))
        return 1;
    hs_v3_add(k->xT, xB, k->end.X);
    double c0[3], u[9];
    hs_helix_eval(&s->helix, 0, c0, u + 6, NULL);
    hs_v3_normalize(u + 6);
    hs_v3_set(u, 0, c0[1], c0[2]);
    if (hs_v3_normalize(u) < 1e-12) hs_v3_perp(u, u + 6);
    hs_v3_axpy(u, -hs_v3_dot(u, u + 6), u + 6);
    hs_v3_normalize(u);
    hs_v3_cross(u + 3, u + 6, u);
    double R[9], t[3], Rc[3]; /* x = R y + t */
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            R[3 * a + b] = 0;
            for (int i = 0; i < 3; i++) R[3 * a + b] += k->end.D[3 * i + a] * u[3 * i + b];
        }
    hs_m3_apply(Rc, R, c0);
    hs_v3_sub(t, k->xT, Rc);
    *m = (hs_mesh){0};
    if (hs_mesh_append(m, &s->body, &err) || hs_mesh_append(m, &s->flag, &err)) return 1;
    hs_mesh_transform(m, 0, Q, xB);
    hs_mesh_transform(m, 1, R, t);
    return 0;
}

/* Solves the elastic-hook swimmer s placed by lab_place with the image part of the elements
 * `images` (LAB_IMAGE_*; 0: free space).  Returns 0, or nonzero on failure (a node on or
 * below the wall, the rod, the solve). */
static inline int lab_solve(const hs_swimmer *s, int rod_steps, const double xB[3], const double Q[9],
                            const double hn[3], const double hm[3], double phi, int images,
                            lab_result *out)
{
    hs_error err;
    memset(out, 0, sizeof *out);
    hs_mesh m;
    lab_hook hk;
    if (lab_place(s, rod_steps, xB, Q, hn, hm, phi, &m, &hk)) return 1;
    const double *J = hk.J, *dB = hk.dB, *nB = hk.nB, *mB = hk.mB, *xT = hk.xT;
    const hs_rod_end end = hk.end;
    const int N = m.n_nodes, n = 3 * N + 12, cU = 3 * N, cZ = cU + 6, cM = cU + 11;
    out->gap = INFINITY;
    for (int i = 0; i < N; i++) out->gap = fmin(out->gap, m.x[3 * i + 2]);
    double *A = calloc((size_t)n * n, sizeof(double)), *b = calloc(n, sizeof(double));
    double *w = malloc(sizeof(double) * N), *mom = malloc(sizeof(double) * 3 * N);
    int bad = !A || !b || !w || !mom || (images && !(out->gap > 0)) || lab_matrix(&m, images, A, n);
    if (!bad) {
        hs_mesh_node_weights(&m, w, mom, NULL);
        /* the far end's motion per unit rate of hook unknown k, at a fixed base frame */
        double dX[5][3], dT[5][3];
        for (int k = 0; k < 5; k++) {
            double dl[6] = {0, 0, 0, 0, 0, 0};
            hs_v3_copy(dl + (k < 3 ? 0 : 3), dB + 3 * (k < 3 ? k : k - 3));
            for (int a = 0; a < 3; a++) {
                dX[k][a] = dT[k][a] = 0;
                for (int c = 0; c < 6; c++) {
                    dX[k][a] += J[6 * a + c] * dl[c];
                    dT[k][a] += J[6 * (a + 3) + c] * dl[c];
                }
            }
        }
        const double *eB = dB + 6;
        /* Eq. 1 with Eq. 12: u = U + (Omega + omega^M e^B) x (x - x^B) + dX + dTheta x (x - x^T);
         * Eq. 2 with Eq. 15 (q = -f): int_B q = n^B, int_B x~ ^ q = m^B, int_T q = -n^B,
         * int_T x~ ^ q = -m^T - (x^T - x^B) ^ n^B */
        lab_rigid_rows(&m, w, mom, xB, eB, A, n, cU, cM, cU, cZ);
        for (int i = 0; i < N; i++) {
            if (m.node_part[i] != 1) continue;
            double xr[3], v[3];
            hs_v3_sub(xr, m.x + 3 * i, xT);
            for (int k = 0; k < 5; k++) {
                hs_v3_cross(v, dT[k], xr);
                for (int c = 0; c < 3; c++) A[(size_t)(cZ + k) * n + 3 * i + c] = -(dX[k][c] + v[c]);
            }
        }
        double XxN[3];
        hs_v3_cross(XxN, end.X, nB);
        for (int a = 0; a < 3; a++) {
            b[cU + a] = nB[a];
            b[cU + 3 + a] = mB[a];
            b[cZ + a] = -nB[a];
            b[cZ + 3 + a] = -end.m[a] - XxN[a];
        }
        bad = hs_bem_solve(n, 1, A, n, b, n, &err) != HS_OK;
        if (!bad) {
            lab_unpack(&m, w, mom, xB, Q, b, cU, cM, out);
            for (int a = 0; a < 3; a++) out->ndot[a] = HS_TAU_BAR * b[cZ + a];
            out->mdot[0] = HS_TAU_BAR * b[cZ + 3];
            out->mdot[1] = HS_TAU_BAR * b[cZ + 4];
        }
    }
    free(A);
    free(b);
    free(w);
    free(mom);
    hs_mesh_clear(&m);
    return bad;
}

/* A swimmer whose flagellum is attached rigidly, turning about e^B through x^B relative to
 * the body: mesh m placed in the lab (body part 0, flagellum part 1); 3N + 7 unknowns
 * (tractions, U^B, Omega^B, omega^M): collocation, the total force and torque about x^B
 * zero, the flagellum's torque on the fluid along e^B = tau^M.  Takes m (cleared). */
static inline int lab_solve_attached(hs_mesh *m, double tau, const double xB[3], const double Q[9], int images,
                                     lab_result *out)
{
    hs_error err;
    memset(out, 0, sizeof *out);
    const int N = m->n_nodes, n = 3 * N + 7, cU = 3 * N, cM = cU + 6;
    out->gap = INFINITY;
    for (int i = 0; i < N; i++) out->gap = fmin(out->gap, m->x[3 * i + 2]);
    double *A = calloc((size_t)n * n, sizeof(double)), *b = calloc(n, sizeof(double));
    double *w = malloc(sizeof(double) * N), *mom = malloc(sizeof(double) * 3 * N);
    int bad = !A || !b || !w || !mom || (images && !(out->gap > 0)) || lab_matrix(m, images, A, n);
    if (!bad) {
        const double eB[3] = {Q[0], Q[3], Q[6]};
        hs_mesh_node_weights(m, w, mom, NULL);
        lab_rigid_rows(m, w, mom, xB, eB, A, n, cU, cM, cU, cU);
        for (int j = 0; j < N; j++) { /* e^B . ((x - x^B) ^ q) over the flagellum */
            if (m->node_part[j] != 1) continue;
            double mj[3];
            for (int a = 0; a < 3; a++) mj[a] = mom[3 * j + a] - xB[a] * w[j];
            for (int a = 0; a < 3; a++) {
                double c[3], e[3] = {0, 0, 0};
                e[a] = 1;
                hs_v3_cross(c, mj, e);
                A[(size_t)(3 * j + a) * n + cM] = hs_v3_dot(eB, c);
            }
        }
        b[cM] = tau;
        bad = hs_bem_solve(n, 1, A, n, b, n, &err) != HS_OK;
        if (!bad) lab_unpack(m, w, mom, xB, Q, b, cU, cM, out);
    }
    free(A);
    free(b);
    free(w);
    free(mom);
    hs_mesh_clear(m);
    return bad;
}

/* The rigid-hook swimmer s (hook.model = rigid): its mesh (the flagellum with the envelope,
 * one hook length behind the pole) turned by phi about e^B and placed at x^B, Q. */
static inline int lab_solve_rigid(const hs_swimmer *s, const double xB[3], const double Q[9], double phi,
                                  int images, lab_result *out)
{
    hs_error err;
    hs_mesh m = {0};
    if (hs_swimmer_rigid_mesh(s, &m, &err)) return 1;
    const double t0[3] = {0, 0, 0}, Rx[9] = {1, 0, 0, 0, cos(phi), -sin(phi), 0, sin(phi), cos(phi)};
    hs_mesh_transform(&m, 1, Rx, t0);
    hs_mesh_transform(&m, 0, Q, xB);
    hs_mesh_transform(&m, 1, Q, xB);
    return lab_solve_attached(&m, s->p.motor_torque, xB, Q, images, out);
}

/* The elastic swimmer's shape at hook state (n, m, phi) with its flagellum attached rigidly:
 * the hook frozen (no hook unknowns), the flagellum turning with the motor as the rigid
 * hook's does.  Separates what the hook's compliance does from what its shape does. */
static inline int lab_solve_frozen(const hs_swimmer *s, int rod_steps, const double xB[3], const double Q[9],
                                   const double hn[3], const double hm[3], double phi, int images, lab_result *out)
{
    hs_mesh m;
    lab_hook hk;
    if (lab_place(s, rod_steps, xB, Q, hn, hm, phi, &m, &hk)) return 1;
    return lab_solve_attached(&m, s->p.motor_torque, xB, Q, images, out);
}

#endif

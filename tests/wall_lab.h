/* wall_lab.h - the elastic-hook swimmer above the wall solved independently of
 * dynamics.c, entirely in the lab frame, from the paper's equations (Eqs. 1, 2, 12-15):
 * the body placed at x^B with orientation Q, the hook shot in the lab frame from its base
 * frame there, the flagellum attached to the hook's far end, the whole single-layer matrix
 * (free space and Blake's image part, every node against every element) assembled for
 * that placement, the 3N + 12 unknowns (tractions, U^B, Omega^B, ndot, mdot_1, mdot_2,
 * omega^M) and the 12 balances written out afresh.  Shared with the library: the
 * quadrature and kernels (hs_bem_assemble*), the meshes in their own frames, and the
 * rod's response (hs_rod_shoot, hs_rod_linearize).  Used by test_wall_elastic_lab (against
 * hs_dynamics_rates) and bench_pitch_origin (which switches parts of the image off).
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

/* Solves the swimmer s (elastic hook: EI = k^H tau^M L^H, Gamma, L^H from s->p, rod_steps
 * RK4 steps) at x^B = xB, orientation Q (columns e^B, e^perp, e^B x e^perp) and hook state
 * (n, m components in d_i^B, phi), with the image part of the elements `images` (LAB_IMAGE_*)
 * and no wall at all when images = 0.  Returns 0, or nonzero on failure (a node on or
 * below the wall, the rod, the solve). */
static inline int lab_solve(const hs_swimmer *s, int rod_steps, const double xB[3], const double Q[9],
                            const double hn[3], const double hm[3], double phi, int images,
                            lab_result *out)
{
    hs_error err;
    memset(out, 0, sizeof *out);
    const double tau = s->p.motor_torque, L = s->p.hook_length;
    hs_rod_params rp = hs_rod_params_default();
    rp.EI = s->p.hook_stiffness * tau * L;
    rp.gamma = s->p.hook_gamma;
    rp.length = L;
    rp.steps = rod_steps;
    /* the hook, lab frame: n^B, m^B from their components, the far end, its response */
    double dB[9], nB[3], mB[3], J[36];
    lab_base_frame(Q, phi, dB);
    for (int a = 0; a < 3; a++) {
        nB[a] = hn[0] * dB[a] + hn[1] * dB[3 + a] + hn[2] * dB[6 + a];
        mB[a] = hm[0] * dB[a] + hm[1] * dB[3 + a] + hm[2] * dB[6 + a];
    }
    hs_rod_end end;
    if (hs_rod_shoot(&rp, dB, nB, mB, &end, NULL, NULL, &err) || lab_linearize(&rp, Q, dB, nB, mB, J)) return 1;
    double xT[3];
    hs_v3_add(xT, xB, end.X);
    /* the flagellum: its centreline starts at x^T with tangent d3^T, the helix's radial
     * direction at its start along d1^T; a point y of the flagellum frame goes to
     * x^T + sum_i ((y - c0) . u_i) d_i^T, u_i the helix's start frame */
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
            for (int i = 0; i < 3; i++) R[3 * a + b] += end.D[3 * i + a] * u[3 * i + b];
        }
    hs_m3_apply(Rc, R, c0);
    hs_v3_sub(t, xT, Rc);
    hs_mesh m = {0};
    if (hs_mesh_append(&m, &s->body, &err) || hs_mesh_append(&m, &s->flag, &err)) return 1;
    hs_mesh_transform(&m, 0, Q, xB);
    hs_mesh_transform(&m, 1, R, t);
    const int N = m.n_nodes, n = 3 * N + 12, cU = 3 * N, cO = cU + 3, cZ = cU + 6, cM = cU + 11;
    out->gap = INFINITY;
    for (int i = 0; i < N; i++) out->gap = fmin(out->gap, m.x[3 * i + 2]);
    double *A = calloc((size_t)n * n, sizeof(double)), *b = calloc(n, sizeof(double));
    double *w = malloc(sizeof(double) * N), *mom = malloc(sizeof(double) * 3 * N);
    int bad = !A || !b || !w || !mom || (images && !(out->gap > 0));
    hs_bem_opts o = hs_bem_opts_default();
    o.wall = 0;
    if (!bad && images == LAB_IMAGE_ALL) { /* Blake's tensor whole, deflated */
        o.wall = 1;
        bad = hs_bem_assemble(&m, &o, A, n, &err) != HS_OK;
    } else if (!bad) { /* free space, then the image of the elements asked for */
        bad = hs_bem_assemble(&m, &o, A, n, &err) != HS_OK;
        if (!bad && images) {
            double *I = calloc((size_t)9 * N * N, sizeof(double));
            bad = !I || hs_bem_assemble_image(&m, &o.layer, I, 3 * N, &err) != HS_OK;
            for (int j = 0; !bad && j < N; j++) {
                int part = m.node_part[j], keep = (part == 0 && (images & LAB_IMAGE_BODY)) ||
                                                  (part == 1 && (images & LAB_IMAGE_FLAG));
                for (int c = 3 * j; keep && c < 3 * j + 3; c++)
                    for (int r = 0; r < 3 * N; r++) A[(size_t)c * n + r] += I[(size_t)c * 3 * N + r];
            }
            free(I);
        }
    }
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
#define AT(row, col) A[(size_t)(col) * n + (row)]
        /* Eq. 1 with Eq. 12: u = U + (Omega + omega^M e^B) x (x - x^B) + dX + dTheta x (x - x^T) */
        for (int i = 0; i < N; i++) {
            double x[3], v[3];
            hs_v3_sub(x, m.x + 3 * i, xB);
            for (int a = 0; a < 3; a++) AT(3 * i + a, cU + a) = -1;
            for (int a = 0; a < 3; a++) { /* Omega x x, column by column */
                double e[3] = {0, 0, 0};
                e[a] = 1;
                hs_v3_cross(v, e, x);
                for (int c = 0; c < 3; c++) AT(3 * i + c, cO + a) = -v[c];
            }
            if (m.node_part[i] != 1) continue;
            hs_v3_cross(v, eB, x);
            for (int c = 0; c < 3; c++) AT(3 * i + c, cM) = -v[c];
            double xr[3];
            hs_v3_sub(xr, m.x + 3 * i, xT);
            for (int k = 0; k < 5; k++) {
                hs_v3_cross(v, dT[k], xr);
                for (int c = 0; c < 3; c++) AT(3 * i + c, cZ + k) = -(dX[k][c] + v[c]);
            }
        }
        /* Eq. 2 with Eq. 15 (q = -f): int_B q = n^B, int_B x~ ^ q = m^B, int_T q = -n^B,
         * int_T x~ ^ q = -m^T - (x^T - x^B) ^ n^B */
        for (int j = 0; j < N; j++) {
            int r0 = m.node_part[j] == 0 ? cU : cZ;
            double mj[3];
            for (int a = 0; a < 3; a++) mj[a] = mom[3 * j + a] - xB[a] * w[j];
            for (int a = 0; a < 3; a++) {
                double e[3] = {0, 0, 0}, c[3];
                e[a] = 1;
                AT(r0 + a, 3 * j + a) = w[j];
                hs_v3_cross(c, mj, e);
                for (int r = 0; r < 3; r++) AT(r0 + 3 + r, 3 * j + a) = c[r];
            }
        }
#undef AT
        double XxN[3];
        hs_v3_cross(XxN, end.X, nB);
        for (int a = 0; a < 3; a++) {
            b[cU + a] = nB[a];
            b[cU + 3 + a] = mB[a];
            b[cZ + a] = -nB[a];
            b[cZ + 3 + a] = -end.m[a] - XxN[a];
        }
        double *Ac = malloc(sizeof(double) * (size_t)n * n), *bc = malloc(sizeof(double) * n);
        bad = !Ac || !bc;
        if (!bad) {
            memcpy(Ac, A, sizeof(double) * (size_t)n * n);
            memcpy(bc, b, sizeof(double) * n);
            bad = hs_bem_solve(n, 1, Ac, n, bc, n, &err) != HS_OK;
        }
        if (!bad) {
            for (int a = 0; a < 3; a++) {
                out->Ulab[a] = HS_TAU_BAR * bc[cU + a];
                out->Wlab[a] = HS_TAU_BAR * bc[cO + a];
                out->ndot[a] = HS_TAU_BAR * bc[cZ + a];
            }
            out->mdot[0] = HS_TAU_BAR * bc[cZ + 3];
            out->mdot[1] = HS_TAU_BAR * bc[cZ + 4];
            out->omega_M = HS_TAU_BAR * bc[cM];
            hs_m3_apply_t(out->U, Q, out->Ulab);
            hs_m3_apply_t(out->Omega, Q, out->Wlab);
            for (int j = 0; j < N; j++) { /* the fluid's force on a part is -int q */
                int p = m.node_part[j];
                double mj[3], c[3];
                for (int a = 0; a < 3; a++) mj[a] = mom[3 * j + a] - xB[a] * w[j];
                hs_v3_cross(c, mj, bc + 3 * j);
                for (int a = 0; a < 3; a++) {
                    out->F[p][a] -= w[j] * bc[3 * j + a];
                    out->T[p][a] -= c[a];
                }
            }
        }
        free(Ac);
        free(bc);
    }
    free(A);
    free(b);
    free(w);
    free(mom);
    hs_mesh_clear(&m);
    return bad;
}

#endif

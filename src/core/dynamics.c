/* dynamics.c - the coupled BEM-hook system of the Kirchhoff-hook swimmer. */
#include "hookswim/dynamics.h"

#include "hookswim/rod.h"
#include "hookswim/vec3.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

struct hs_dynamics {
    const hs_swimmer *s;
    hs_bem_opts o;
    hs_rod_params rod;
    double hook_length, hook_stiffness; /* the hook's, which hs_dynamics_set_hook may change */
    hs_mesh mesh;    /* body (part 0) then flagellum (part 1), body frame; flagellum moved per call */
    double *yflag;   /* flagellum nodes in the flagellum frame, 3 per node */
    double *cflag;   /* their centres */
    int nb, nt;      /* nodes of the body and of the flagellum */
    double *Abb;     /* 3nb x 3nb, body frame (with deflation) */
    double *Att;     /* 3nt x 3nt, flagellum frame (with deflation) */
    double *A, *rhs; /* the system, n x n and n */
    double *w, *mom; /* node weights, first moments (body frame) */
    double c0[3], U[9]; /* helix start point and start frame (rows u1, u2, u3 = tangent) */
    double timing[3];
    double total[3]; /* sums of timing over all calls */
    long calls;
};

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

void hs_dynamics_free(hs_dynamics *d)
{
    if (!d) return;
    hs_mesh_clear(&d->mesh);
    free(d->yflag);
    free(d->cflag);
    free(d->Abb);
    free(d->Att);
    free(d->A);
    free(d->rhs);
    free(d->w);
    free(d->mom);
    free(d);
}

const hs_swimmer *hs_dynamics_swimmer(const hs_dynamics *d) { return d->s; }

hs_status hs_dynamics_set_hook(hs_dynamics *d, double length, double stiffness, double gamma,
                               hs_error *err)
{
    if (!(length > 0) || !(stiffness > 0) || !(gamma > 0))
        return hs_error_set(err, HS_EINPUT, "hook: length %g, stiffness %g and gamma %g must be > 0",
                            length, stiffness, gamma);
    d->hook_length = length;
    d->hook_stiffness = stiffness;
    d->rod.length = length;
    d->rod.EI = stiffness * d->s->p.motor_torque * length;
    d->rod.gamma = gamma;
    return HS_OK;
}

double hs_dynamics_hook_length(const hs_dynamics *d) { return d->hook_length; }

void hs_dynamics_scales(const hs_dynamics *d, const double z[5], double sc[5])
{
    double L = d->hook_length, EI = d->rod.EI, tau = d->s->p.motor_torque;
    double nn = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    double mm = sqrt(z[3] * z[3] + z[4] * z[4] + tau * tau);
    double S = fmax(nn * L, fmax(mm, EI / L));
    for (int k = 0; k < 5; k++) sc[k] = k < 3 ? S / L : S;
}
double hs_dynamics_hook_stiffness(const hs_dynamics *d) { return d->hook_stiffness; }
int hs_dynamics_hook_steps(const hs_dynamics *d) { return d->rod.steps; }

long hs_dynamics_totals(const hs_dynamics *d, double t[3])
{
    for (int k = 0; k < 3; k++) t[k] = d->total[k];
    return d->calls;
}

/* The single-layer matrix of one rigid part in its own frame, deflated. */
static hs_status self_block(const hs_mesh *part_mesh, const hs_bem_opts *o, double **A, hs_error *err)
{
    int n = 3 * part_mesh->n_nodes;
    *A = calloc((size_t)n * n, sizeof(double));
    if (!*A) return hs_error_set(err, HS_ENOMEM, "dynamics: out of memory");
    hs_status st = hs_bem_assemble_parts(part_mesh, o, -1, -1, *A, n, err);
    if (!st && !o->no_deflation) st = hs_bem_deflate(part_mesh, -1, *A, n, err);
    return st;
}

/* What the pose needs: the rod and the helix's frame at its start (radial direction,
 * binormal, tangent).  NULL when out of memory. */
static hs_dynamics *new_dynamics(const hs_swimmer *s)
{
    hs_dynamics *d = calloc(1, sizeof *d);
    if (!d) return NULL;
    d->s = s;
    d->rod = hs_rod_params_default();
    d->rod.EI = s->p.hook_stiffness * s->p.motor_torque * s->p.hook_length;
    d->rod.gamma = s->p.hook_gamma;
    d->rod.length = s->p.hook_length;
    d->hook_length = s->p.hook_length;
    d->hook_stiffness = s->p.hook_stiffness;
    double c0[3], t0[3], u1[3], u2[3];
    hs_helix_eval(&s->helix, 0, c0, t0, NULL);
    hs_v3_normalize(t0);
    hs_v3_set(u1, 0, c0[1], c0[2]);
    if (hs_v3_normalize(u1) < 1e-12) hs_v3_perp(u1, t0);
    hs_v3_axpy(u1, -hs_v3_dot(u1, t0), t0);
    hs_v3_normalize(u1);
    hs_v3_cross(u2, t0, u1);
    hs_v3_copy(d->c0, c0);
    hs_v3_copy(d->U, u1);
    hs_v3_copy(d->U + 3, u2);
    hs_v3_copy(d->U + 6, t0);
    return d;
}

hs_status hs_dynamics_create_pose_only(const hs_swimmer *s, hs_dynamics **out, hs_error *err)
{
    *out = NULL;
    if (s->p.hook_model != HS_HOOK_KIRCHHOFF)
        return hs_error_set(err, HS_EINPUT, "hook.model = rigid: the elastic-hook pose needs "
                                            "hook.model = kirchhoff");
    if (!(*out = new_dynamics(s))) return hs_error_set(err, HS_ENOMEM, "dynamics: out of memory");
    return HS_OK;
}

hs_status hs_dynamics_create(const hs_swimmer *s, const hs_bem_opts *o, hs_dynamics **out,
                             hs_error *err)
{
    *out = NULL;
    if (s->p.hook_model != HS_HOOK_KIRCHHOFF)
        return hs_error_set(err, HS_EINPUT, "hook.model = rigid: the elastic-hook dynamics need "
                                            "hook.model = kirchhoff");
    if (o->wall)
        return hs_error_set(err, HS_EINPUT, "dynamics: the wall is not supported here yet");
    hs_dynamics *d = new_dynamics(s);
    if (!d) return hs_error_set(err, HS_ENOMEM, "dynamics: out of memory");
    d->o = *o;
    d->nb = s->body.n_nodes;
    d->nt = s->flag.n_nodes;
    hs_status st;
    if ((st = hs_mesh_append(&d->mesh, &s->body, err)) || (st = hs_mesh_append(&d->mesh, &s->flag, err)))
        goto fail;
    const int N = d->mesh.n_nodes, n = 3 * N + 12;
    d->yflag = malloc(sizeof(double) * 3 * d->nt);
    d->cflag = malloc(sizeof(double) * 3 * d->nt);
    d->A = malloc(sizeof(double) * (size_t)n * n);
    d->rhs = malloc(sizeof(double) * n);
    d->w = malloc(sizeof(double) * N);
    d->mom = malloc(sizeof(double) * 3 * N);
    if (!d->yflag || !d->cflag || !d->A || !d->rhs || !d->w || !d->mom) {
        st = hs_error_set(err, HS_ENOMEM, "dynamics: out of memory for %d nodes", N);
        goto fail;
    }
    memcpy(d->yflag, s->flag.x, sizeof(double) * 3 * d->nt);
    memcpy(d->cflag, s->flag.centre, sizeof(double) * 3 * d->nt);
    if ((st = self_block(&s->body, o, &d->Abb, err)) || (st = self_block(&s->flag, o, &d->Att, err)))
        goto fail;
    *out = d;
    return HS_OK;
fail:
    hs_dynamics_free(d);
    return st;
}

static void hook_vectors(const hs_hook_state *h, const double dB[9], double n[3], double m[3])
{
    for (int a = 0; a < 3; a++) {
        n[a] = h->n[0] * dB[a] + h->n[1] * dB[3 + a] + h->n[2] * dB[6 + a];
        m[a] = h->m[0] * dB[a] + h->m[1] * dB[3 + a] + h->m[2] * dB[6 + a];
    }
}

hs_status hs_dynamics_pose(const hs_dynamics *d, const hs_hook_state *h, hs_hook_pose *p,
                           double *xs, hs_error *err)
{
    double c = cos(h->phi), s = sin(h->phi);
    const double dB[9] = {0, c, s, 0, -s, c, 1, 0, 0};
    memcpy(p->dB, dB, sizeof dB);
    double n[3], m[3];
    hook_vectors(h, dB, n, m);
    hs_rod_end end;
    hs_status st = hs_rod_shoot(&d->rod, dB, n, m, &end, xs, NULL, err);
    if (st) return st;
    hs_v3_copy(p->XT, end.X);
    memcpy(p->DT, end.D, sizeof p->DT);
    hs_v3_copy(p->mT, end.m);
    /* R maps the helix start frame u_i onto the hook's far-end frame d_i^T */
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            double r = 0;
            for (int i = 0; i < 3; i++) r += end.D[3 * i + a] * d->U[3 * i + b];
            p->R[3 * a + b] = r;
        }
    double Rc[3];
    hs_m3_apply(Rc, p->R, d->c0);
    hs_v3_sub(p->t, end.X, Rc);
    const double ax[3] = {1, 0, 0};
    hs_m3_apply(p->eT, p->R, ax);
    p->psi = acos(fmax(-1.0, fmin(1.0, p->eT[0])));
    return HS_OK;
}

/* Places the flagellum nodes for pose p; fails when one is inside the body. */
static hs_status place_flagellum(hs_dynamics *d, const hs_hook_pose *p, hs_error *err)
{
    const hs_swimmer *s = d->s;
    for (int i = 0; i < d->nt; i++) {
        double *x = d->mesh.x + 3 * (d->nb + i), *c = d->mesh.centre + 3 * (d->nb + i);
        hs_m3_apply(x, p->R, d->yflag + 3 * i);
        hs_v3_add(x, x, p->t);
        hs_m3_apply(c, p->R, d->cflag + 3 * i);
        hs_v3_add(c, c, p->t);
        double X = (x[0] + s->a) / s->a, Y = x[1] / s->b, Z = x[2] / s->b;
        if (X * X + Y * Y + Z * Z <= 1.0)
            return hs_error_set(err, HS_EINPUT,
                                "the flagellum reaches into the cell body (hook bent by psi = %.3f rad)",
                                p->psi);
    }
    return HS_OK;
}

hs_status hs_dynamics_rates(hs_dynamics *d, const hs_hook_state *h, hs_rates *r, hs_error *err)
{
    if (!d->A) return hs_error_set(err, HS_EINPUT, "dynamics: built for poses only (no matrices)");
    double t0 = now();
    hs_hook_pose p;
    hs_status st = hs_dynamics_pose(d, h, &p, NULL, err);
    if (st) return st;
    double nv[3], mv[3], J[36];
    hook_vectors(h, p.dB, nv, mv);
    if ((st = hs_rod_linearize(&d->rod, p.dB, nv, mv, HS_ROD_H_REL, J, err))) return st;
    if ((st = place_flagellum(d, &p, err))) return st;
    double t1 = now();
    const int nb = d->nb, nt = d->nt, N = nb + nt, n = 3 * N + 12;
    double *A = d->A;
    memset(A, 0, sizeof(double) * (size_t)n * n);
    /* the fixed blocks: body as it is, flagellum rotated blockwise, R B R^T */
    for (int j = 0; j < 3 * nb; j++) memcpy(A + (size_t)j * n, d->Abb + (size_t)j * 3 * nb, sizeof(double) * 3 * nb);
    for (int jb = 0; jb < nt; jb++)
        for (int ib = 0; ib < nt; ib++) {
            double B[9], T[9];
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++) B[3 * a + b] = d->Att[(size_t)(3 * jb + b) * 3 * nt + 3 * ib + a];
            for (int a = 0; a < 3; a++) /* T = R B */
                for (int b = 0; b < 3; b++)
                    T[3 * a + b] = p.R[3 * a] * B[b] + p.R[3 * a + 1] * B[3 + b] + p.R[3 * a + 2] * B[6 + b];
            for (int a = 0; a < 3; a++) /* A = T R^T */
                for (int b = 0; b < 3; b++)
                    A[(size_t)(3 * (nb + jb) + b) * n + 3 * (nb + ib) + a] =
                        T[3 * a] * p.R[3 * b] + T[3 * a + 1] * p.R[3 * b + 1] + T[3 * a + 2] * p.R[3 * b + 2];
        }
    if ((st = hs_bem_assemble_parts(&d->mesh, &d->o, 0, 1, A, n, err)) ||
        (st = hs_bem_assemble_parts(&d->mesh, &d->o, 1, 0, A, n, err)))
        return st;
    hs_mesh_node_weights(&d->mesh, d->w, d->mom, NULL);
    const int cU = 3 * N, cO = cU + 3, cZ = cU + 6, cM = cU + 11;
    /* columns of the five hook rates: the far end moves by dX and turns by dTheta */
    double dX[5][3], dT[5][3];
    for (int k = 0; k < 5; k++) {
        double dn[3] = {0, 0, 0}, dm[3] = {0, 0, 0};
        const double *dir = p.dB + 3 * (k < 3 ? k : k - 3);
        hs_v3_copy(k < 3 ? dn : dm, dir);
        for (int a = 0; a < 3; a++) {
            dX[k][a] = dT[k][a] = 0;
            for (int b = 0; b < 3; b++) {
                dX[k][a] += J[6 * a + b] * dn[b] + J[6 * a + 3 + b] * dm[b];
                dT[k][a] += J[6 * (a + 3) + b] * dn[b] + J[6 * (a + 3) + 3 + b] * dm[b];
            }
        }
    }
#define AT(row, col) A[(size_t)(col) * n + (row)]
    const double eB[3] = {1, 0, 0};
    for (int i = 0; i < N; i++) {
        const double *x = d->mesh.x + 3 * i;
        for (int a = 0; a < 3; a++) AT(3 * i + a, cU + a) = -1.0;
        AT(3 * i + 0, cO + 1) = -x[2]; AT(3 * i + 0, cO + 2) = x[1];
        AT(3 * i + 1, cO + 0) = x[2];  AT(3 * i + 1, cO + 2) = -x[0];
        AT(3 * i + 2, cO + 0) = -x[1]; AT(3 * i + 2, cO + 1) = x[0];
        if (i < nb) continue;
        double u[3], rel[3];
        hs_v3_cross(u, eB, x);
        for (int a = 0; a < 3; a++) AT(3 * i + a, cM) = -u[a];
        hs_v3_sub(rel, x, p.XT);
        for (int k = 0; k < 5; k++) {
            double v[3];
            hs_v3_cross(v, dT[k], rel);
            for (int a = 0; a < 3; a++) AT(3 * i + a, cZ + k) = -(dX[k][a] + v[a]);
        }
    }
    for (int j = 0; j < N; j++) {
        const double *mj = d->mom + 3 * j;
        int r0 = j < nb ? cU : cZ; /* body balance rows, then flagellum balance rows */
        for (int a = 0; a < 3; a++) AT(r0 + a, 3 * j + a) = d->w[j];
        AT(r0 + 3, 3 * j + 1) = -mj[2]; AT(r0 + 3, 3 * j + 2) = mj[1];
        AT(r0 + 4, 3 * j + 0) = mj[2];  AT(r0 + 4, 3 * j + 2) = -mj[0];
        AT(r0 + 5, 3 * j + 0) = -mj[1]; AT(r0 + 5, 3 * j + 1) = mj[0];
    }
#undef AT
    memset(d->rhs, 0, sizeof(double) * n);
    for (int a = 0; a < 3; a++) {
        d->rhs[cU + a] = nv[a];     /* int_B q = n^B */
        d->rhs[cU + 3 + a] = mv[a]; /* int_B x ^ q = m^B */
        d->rhs[cZ + a] = -nv[a];    /* int_T q = -n^B */
        d->rhs[cZ + 3 + a] = -mv[a];
    }
    double t2 = now();
    if ((st = hs_bem_solve(n, 1, A, n, d->rhs, n, err))) return st;
    const double *x = d->rhs;
    for (int a = 0; a < 3; a++) {
        r->U[a] = HS_TAU_BAR * x[cU + a];
        r->Omega[a] = HS_TAU_BAR * x[cO + a];
        r->ndot[a] = HS_TAU_BAR * x[cZ + a];
    }
    r->mdot[0] = HS_TAU_BAR * x[cZ + 3];
    r->mdot[1] = HS_TAU_BAR * x[cZ + 4];
    r->mdot[2] = 0;
    r->omega_M = HS_TAU_BAR * x[cM];
    for (int a = 0; a < 3; a++) {
        r->hook_dX[a] = r->hook_dTheta[a] = 0;
        for (int k = 0; k < 5; k++) {
            r->hook_dX[a] += HS_TAU_BAR * x[cZ + k] * dX[k][a];
            r->hook_dTheta[a] += HS_TAU_BAR * x[cZ + k] * dT[k][a];
        }
    }
    d->timing[0] = t1 - t0;
    d->timing[1] = t2 - t1;
    d->timing[2] = now() - t2;
    for (int k = 0; k < 3; k++) d->total[k] += d->timing[k];
    d->calls++;
    return HS_OK;
}

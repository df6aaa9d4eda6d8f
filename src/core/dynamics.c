/* dynamics.c - the swimmer's rates: the coupled BEM-hook system (elastic or rigid hook),
 * the wall's image part per pose, the linear solves. */
#include "hookswim/dynamics.h"

#include "hookswim/rod.h"
#include "hookswim/vec3.h"

#include <cblas.h>
#include <lapacke.h>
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
    int rigid;       /* hook.model = rigid: no hook unknowns, the flagellum turns about e^B */
    hs_mesh lab;     /* the mesh placed in the lab frame, for the wall's image part */
    double *Aimg;    /* 3N x 3N: the image part in the body frame (NULL without a wall) */
    int have_img;    /* Aimg holds the image part of a placed pose */
    double *LU;      /* n x n: LU factors of the system at the last factorisation */
    int *ipiv;
    int lu_n;        /* its size; 0: none (factorise at the next solve) */
    double *x0, *res; /* refinement work space */
    long factorisations, refinements;
    /* geometry held (hs_dynamics_hold_geometry): the single-layer part S (3N x 3N) factorised
     * in LU, W = S^-1 C for the 13 columns C of rigid motion (U, Omega), the motor, and the
     * far end's translation and rotation about x^T; Kh = the balance rows applied to W; phih
     * the phase it was placed at */
    int held;
    double *W, Kh[12 * 13], phih;
    /* the Krylov solve of the held geometry (hs_dynamics_set_solver): P the LU factors of the
     * single-layer part at the step's first placing (pipiv), Rp the flagellum's turn then;
     * work space for the Krylov bases */
    hs_solver method;
    float *P, *pw; /* P in single precision (pw: work space for its solves) */
    double Rp[9];
    int *pipiv, have_P;
    double *kv, *kz;
    double *kg, Rg[9]; /* the last answer within the step (a start for the next), its turn */
    int have_guess;
    hs_solver_stats stats;
    double timing[4];
    double total[4]; /* sums of timing over all calls (the fourth: image part) */
    long calls, img_calls;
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
    free(d->Aimg);
    free(d->LU);
    free(d->ipiv);
    free(d->x0);
    free(d->res);
    free(d->W);
    free(d->P);
    free(d->pw);
    free(d->pipiv);
    free(d->kv);
    free(d->kz);
    free(d->kg);
    hs_mesh_clear(&d->lab);
    free(d);
}

const hs_swimmer *hs_dynamics_swimmer(const hs_dynamics *d) { return d->s; }

hs_status hs_dynamics_set_hook(hs_dynamics *d, double length, double stiffness, double gamma,
                               hs_error *err)
{
    if (!(length > 0) || !(stiffness > 0) || !(gamma > 0))
        return hs_error_set(err, HS_EINPUT, "hook: length %g, stiffness %g and gamma %g must be > 0",
                            length, stiffness, gamma);
    d->held = 0; /* the far end moves */
    d->have_P = d->have_guess = 0;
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

long hs_dynamics_wall_totals(const hs_dynamics *d, double *seconds)
{
    *seconds = d->total[3];
    return d->img_calls;
}

int hs_dynamics_hook_unknowns(const hs_dynamics *d) { return d->rigid ? 0 : 5; }
int hs_dynamics_wall(const hs_dynamics *d) { return d->o.wall; }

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
    d->rigid = s->p.hook_model == HS_HOOK_RIGID;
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
    if (!(*out = new_dynamics(s))) return hs_error_set(err, HS_ENOMEM, "dynamics: out of memory");
    return HS_OK;
}

hs_status hs_dynamics_create(const hs_swimmer *s, const hs_bem_opts *o, hs_dynamics **out,
                             hs_error *err)
{
    *out = NULL;
    hs_dynamics *d = new_dynamics(s);
    if (!d) return hs_error_set(err, HS_ENOMEM, "dynamics: out of memory");
    d->o = *o;
    d->nb = s->body.n_nodes;
    d->nt = s->flag.n_nodes;
    hs_status st;
    if ((st = hs_mesh_append(&d->mesh, &s->body, err)) || (st = hs_mesh_append(&d->mesh, &s->flag, err)))
        goto fail;
    const int N = d->mesh.n_nodes, n = 3 * N + 12;
    if (o->wall) {
        if ((st = hs_mesh_append(&d->lab, &d->mesh, err))) goto fail;
        if (!(d->Aimg = malloc(sizeof(double) * 9 * (size_t)N * N))) {
            st = hs_error_set(err, HS_ENOMEM, "dynamics: out of memory for %d nodes", N);
            goto fail;
        }
    }
    d->yflag = malloc(sizeof(double) * 3 * d->nt);
    d->cflag = malloc(sizeof(double) * 3 * d->nt);
    d->A = malloc(sizeof(double) * (size_t)n * n);
    d->rhs = malloc(sizeof(double) * n);
    d->w = malloc(sizeof(double) * N);
    d->mom = malloc(sizeof(double) * 3 * N);
    d->LU = malloc(sizeof(double) * (size_t)n * n);
    d->ipiv = malloc(sizeof(int) * n);
    d->x0 = malloc(sizeof(double) * n);
    d->res = malloc(sizeof(double) * n);
    if (!d->rigid) d->W = malloc(sizeof(double) * 3 * (size_t)N * 13);
    if (!d->yflag || !d->cflag || !d->A || !d->rhs || !d->w || !d->mom || !d->LU || !d->ipiv || !d->x0 ||
        !d->res || (!d->rigid && !d->W)) {
        st = hs_error_set(err, HS_ENOMEM, "dynamics: out of memory for %d nodes", N);
        goto fail;
    }
    memcpy(d->yflag, s->flag.x, sizeof(double) * 3 * d->nt);
    memcpy(d->cflag, s->flag.centre, sizeof(double) * 3 * d->nt);
    hs_bem_opts fo = *o;
    fo.wall = 0; /* the self blocks are the free-space part; the wall's comes per pose */
    if ((st = self_block(&s->body, &fo, &d->Abb, err)) || (st = self_block(&s->flag, &fo, &d->Att, err)))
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

/* The rigid hook: the flagellum frame is the body frame turned by phi about e^B and
 * moved by L^H along it; the hook is the straight segment between. */
static void rigid_pose(const hs_dynamics *d, const hs_hook_state *h, hs_hook_pose *p, double *xs)
{
    double c = cos(h->phi), s = sin(h->phi), L = d->hook_length;
    const double R[9] = {1, 0, 0, 0, c, -s, 0, s, c};
    memcpy(p->R, R, sizeof R);
    hs_v3_set(p->t, L, 0, 0);
    hs_v3_set(p->XT, L, 0, 0);
    const double dB[9] = {0, c, s, 0, -s, c, 1, 0, 0};
    memcpy(p->dB, dB, sizeof dB);
    memcpy(p->DT, dB, sizeof dB);
    hs_v3_set(p->mT, 0, 0, -d->s->p.motor_torque);
    hs_v3_set(p->eT, 1, 0, 0);
    p->psi = 0;
    if (xs)
        for (int k = 0; k <= d->rod.steps; k++) hs_v3_set(xs + 3 * k, L * k / d->rod.steps, 0, 0);
}

/* The hook's base frame at motor phase phi (rows d1^B, d2^B, d3^B; dynamics.h). */
static void base_frame(double phi, double dB[9])
{
    double c = cos(phi), s = sin(phi);
    const double f[9] = {0, c, s, 0, -s, c, 1, 0, 0};
    memcpy(dB, f, sizeof f);
}

hs_status hs_dynamics_pose(const hs_dynamics *d, const hs_hook_state *h, hs_hook_pose *p,
                           double *xs, hs_error *err)
{
    if (d->rigid) {
        rigid_pose(d, h, p, xs);
        return HS_OK;
    }
    double dB[9];
    base_frame(h->phi, dB);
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

/* The miss of pose p against target q: X^T's difference and the rotation D^T q^T
 * (its axial vector, small-angle). */
static void pose_miss(const hs_hook_pose *p, const hs_hook_pose *q, double r[6])
{
    double M[9] = {0}; /* sum_i d_i d_i*^T: the rotation taking q's frame to p's */
    for (int i = 0; i < 3; i++)
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) M[3 * a + b] += p->DT[3 * i + a] * q->DT[3 * i + b];
    for (int a = 0; a < 3; a++) r[a] = p->XT[a] - q->XT[a];
    r[3] = 0.5 * (M[7] - M[5]);
    r[4] = 0.5 * (M[2] - M[6]);
    r[5] = 0.5 * (M[3] - M[1]);
}

static void hook_unknowns(hs_hook_state *h, const double z[6], int to_state, double zo[6])
{
    double *v[6] = {&h->n[0], &h->n[1], &h->n[2], &h->m[0], &h->m[1], &h->phi};
    for (int k = 0; k < 6; k++)
        if (to_state) *v[k] = z[k];
        else zo[k] = *v[k];
}

hs_status hs_dynamics_match_pose(const hs_dynamics *d, const hs_hook_pose *target, hs_hook_state *h, double *miss,
                                 hs_error *err)
{
    *miss = 0;
    if (d->rigid) return HS_OK;
    double z[6], r[6], norm = INFINITY;
    hs_hook_pose p;
    hook_unknowns(h, NULL, 0, z);
    for (int it = 0; it < 30; it++) {
        hs_status st = hs_dynamics_pose(d, h, &p, NULL, err);
        if (st) return st;
        pose_miss(&p, target, r);
        norm = 0;
        for (int k = 0; k < 6; k++) norm = fmax(norm, fabs(r[k]));
        if (norm < 1e-12) break;
        double J[36], y[6]; /* column-major, by forward differences */
        for (int c = 0; c < 6; c++) {
            double zc[6], rc[6], step = 1e-7 * fmax(1, fabs(z[c]));
            hs_hook_state hc = *h;
            memcpy(zc, z, sizeof zc);
            zc[c] += step;
            hook_unknowns(&hc, zc, 1, NULL);
            if ((st = hs_dynamics_pose(d, &hc, &p, NULL, err))) return st;
            pose_miss(&p, target, rc);
            for (int a = 0; a < 6; a++) J[6 * c + a] = (rc[a] - r[a]) / step;
        }
        for (int a = 0; a < 6; a++) y[a] = -r[a];
        int ipiv[6];
        if (LAPACKE_dgesv_work(LAPACK_COL_MAJOR, 6, 1, J, 6, ipiv, y, 6)) break;
        for (double lam = 1; lam > 1e-3; lam *= 0.5) { /* the full step, or less where it overshoots */
            double zt[6], rt[6], nt = 0;
            hs_hook_state ht = *h;
            for (int k = 0; k < 6; k++) zt[k] = z[k] + lam * y[k];
            hook_unknowns(&ht, zt, 1, NULL);
            if (hs_dynamics_pose(d, &ht, &p, NULL, NULL)) continue;
            pose_miss(&p, target, rt);
            for (int k = 0; k < 6; k++) nt = fmax(nt, fabs(rt[k]));
            if (nt < norm) {
                memcpy(z, zt, sizeof z);
                *h = ht;
                break;
            }
        }
    }
    *miss = norm;
    if (!(norm < 1e-10))
        return hs_error_set(err, HS_EFAIL, "dynamics: no hook state places the flagellum as asked (off by %.3g)", norm);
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

/* Turns every 3 x 3 block of the nblk x nblk blocks of src (column-major, leading
 * dimension lds) into dst (leading dimension ldd; may be src): R B R^T, or with inverse
 * R^T B R. */
static void turn_blocks(const double *src, size_t lds, double *dst, size_t ldd, int nblk, const double R[9],
                        int inverse)
{
    double M[9]; /* the matrix applied on the left */
    for (int a = 0; a < 3; a++)
        for (int k = 0; k < 3; k++) M[3 * a + k] = inverse ? R[3 * k + a] : R[3 * a + k];
    for (int jb = 0; jb < nblk; jb++)
        for (int ib = 0; ib < nblk; ib++) {
            double B[9], T[9];
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++) B[3 * a + b] = src[(3 * jb + b) * lds + 3 * ib + a];
            for (int a = 0; a < 3; a++) /* T = M B */
                for (int b = 0; b < 3; b++) T[3 * a + b] = M[3 * a] * B[b] + M[3 * a + 1] * B[3 + b] + M[3 * a + 2] * B[6 + b];
            for (int a = 0; a < 3; a++) /* T M^T */
                for (int b = 0; b < 3; b++)
                    dst[(3 * jb + b) * ldd + 3 * ib + a] =
                        T[3 * a] * M[3 * b] + T[3 * a + 1] * M[3 * b + 1] + T[3 * a + 2] * M[3 * b + 2];
        }
}

/* The 3N x 3N single-layer part of the system (leading dimension n) for the flagellum
 * placed by pose p (already in d->mesh): the fixed blocks (the flagellum's rotated), the
 * body-flagellum blocks, and the wall's image part when there is one. */
static hs_status fill_matrix(hs_dynamics *d, const hs_hook_pose *p, double *A, int n, hs_error *err)
{
    const int nb = d->nb, nt = d->nt, N = nb + nt;
    memset(A, 0, sizeof(double) * (size_t)n * n);
    /* the fixed blocks: body as it is, flagellum rotated blockwise, R B R^T */
    for (int j = 0; j < 3 * nb; j++) memcpy(A + (size_t)j * n, d->Abb + (size_t)j * 3 * nb, sizeof(double) * 3 * nb);
    turn_blocks(d->Att, 3 * (size_t)nt, A + (size_t)3 * nb * n + 3 * nb, (size_t)n, nt, p->R, 0);
    hs_bem_opts fo = d->o;
    fo.wall = 0; /* the image part comes from Aimg */
    hs_status st;
    if ((st = hs_bem_assemble_parts(&d->mesh, &fo, 0, 1, A, n, err)) ||
        (st = hs_bem_assemble_parts(&d->mesh, &fo, 1, 0, A, n, err)))
        return st;
    if (d->o.wall) {
        if (!d->have_img)
            return hs_error_set(err, HS_EINPUT, "dynamics: the pose relative to the wall is not set");
        for (int j = 0; j < 3 * N; j++) {
            double *col = A + (size_t)j * n;
            const double *img = d->Aimg + (size_t)j * 3 * N;
            for (int i = 0; i < 3 * N; i++) col[i] += img[i];
        }
    }
    return HS_OK;
}

void hs_dynamics_renew_solver(hs_dynamics *d)
{
    d->lu_n = 0;
    d->have_P = d->have_guess = 0; /* the next placing factorises */
}

long hs_dynamics_solver_counts(const hs_dynamics *d, long *refined)
{
    *refined = d->refinements;
    return d->factorisations;
}

static double max_abs(const double *v, int n)
{
    double m = 0;
    for (int i = 0; i < n; i++) m = fmax(m, fabs(v[i]));
    return m;
}

/* Solves A x = rhs (in place in d->rhs).  With factors of an earlier, nearby matrix it
 * refines x <- x + LU^-1 (rhs - A x) until the correction is below 1e-11 of x (max
 * norms; at most 12 times, about the cost of one factorisation); where it does not get
 * there, or a correction grows, it factorises A afresh and keeps the factors for the
 * next solves.  The back-substitutions skip LAPACKE's NaN check (dgetrs_work): it read
 * all of the factors on every call, 9 % of a near-wall step; A is checked once per
 * factorisation by LAPACKE_dgetrf, the right-hand side here. */
static hs_status solve_system(hs_dynamics *d, int n, hs_error *err)
{
    double *A = d->A, *b = d->rhs, *x = d->x0, *r = d->res;
    for (int i = 0; i < n; i++)
        if (!isfinite(b[i]))
            return hs_error_set(err, HS_EFAIL, "dynamics: right-hand side not finite (row %d)", i);
    if (d->lu_n == n) {
        const int max_it = 12; /* about the cost of a factorisation */
        memcpy(r, b, sizeof(double) * n);
        memset(x, 0, sizeof(double) * n);
        double last = INFINITY;
        for (int k = 0; k < max_it; k++) {
            if (LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', n, 1, d->LU, n, d->ipiv, r, n)) break;
            for (int i = 0; i < n; i++) x[i] += r[i];
            double dx = max_abs(r, n), xn = max_abs(x, n);
            if (dx <= 1e-11 * xn) {
                memcpy(b, x, sizeof(double) * n);
                d->refinements++;
                return HS_OK;
            }
            if (k > 0 && dx >= last) break; /* diverging: too far from the factorised matrix */
            last = dx;
            memcpy(r, b, sizeof(double) * n); /* r = b - A x */
            cblas_dgemv(CblasColMajor, CblasNoTrans, n, n, -1.0, A, n, x, 1, 1.0, r, 1);
        }
    }
    memcpy(d->LU, A, sizeof(double) * (size_t)n * n);
    if (LAPACKE_dgetrf(LAPACK_COL_MAJOR, n, n, d->LU, n, d->ipiv)) {
        d->lu_n = 0;
        return hs_error_set(err, HS_ESING, "dynamics: singular system (%d unknowns)", n);
    }
    d->lu_n = n;
    d->factorisations++;
    if (LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', n, 1, d->LU, n, d->ipiv, b, n))
        return hs_error_set(err, HS_ESING, "dynamics: solve failed (%d unknowns)", n);
    return HS_OK;
}

/* The rows and columns of rigid motion: -U + x ^ Omega at every node (Omega x x =
 * -[x]_x Omega), and the force and torque (about x^B) balance rows of the nodes from j0
 * to j1 at row r0. */
#define AT(row, col) A[(size_t)(col) * n + (row)]
static void rigid_motion_columns(const hs_dynamics *d, double *A, int n, int cU, int cO)
{
    for (int i = 0; i < d->mesh.n_nodes; i++) {
        const double *x = d->mesh.x + 3 * i;
        for (int a = 0; a < 3; a++) AT(3 * i + a, cU + a) = -1.0;
        AT(3 * i + 0, cO + 1) = -x[2]; AT(3 * i + 0, cO + 2) = x[1];
        AT(3 * i + 1, cO + 0) = x[2];  AT(3 * i + 1, cO + 2) = -x[0];
        AT(3 * i + 2, cO + 0) = -x[1]; AT(3 * i + 2, cO + 1) = x[0];
    }
}

static void balance_rows(const hs_dynamics *d, double *A, int n, int j0, int j1, int r0)
{
    for (int j = j0; j < j1; j++) {
        const double *mj = d->mom + 3 * j;
        for (int a = 0; a < 3; a++) AT(r0 + a, 3 * j + a) = d->w[j];
        AT(r0 + 3, 3 * j + 1) = -mj[2]; AT(r0 + 3, 3 * j + 2) = mj[1];
        AT(r0 + 4, 3 * j + 0) = mj[2];  AT(r0 + 4, 3 * j + 2) = -mj[0];
        AT(r0 + 5, 3 * j + 0) = -mj[1]; AT(r0 + 5, 3 * j + 1) = mj[0];
    }
}

/* The motor's column: the flagellum turns at omega_M about e^B through x^B. */
static void motor_column(const hs_dynamics *d, double *A, int n, int cM)
{
    const double eB[3] = {1, 0, 0};
    for (int i = d->nb; i < d->mesh.n_nodes; i++) {
        double u[3];
        hs_v3_cross(u, eB, d->mesh.x + 3 * i);
        for (int a = 0; a < 3; a++) AT(3 * i + a, cM) = -u[a];
    }
}

/* The rigid-hook swimmer: 3N + 7 unknowns (q, U^B, Omega^B, omega_M); rows: collocation,
 * total force and torque about x^B, motor torque on the flagellum along e^B = tau^M. */
static hs_status rigid_rates(hs_dynamics *d, const hs_hook_state *h, hs_rates *r, hs_error *err)
{
    double t0 = now();
    hs_hook_pose p;
    rigid_pose(d, h, &p, NULL);
    hs_status st = place_flagellum(d, &p, err);
    if (st) return st;
    const int N = d->mesh.n_nodes, n = 3 * N + 7, cU = 3 * N, cO = cU + 3, cM = cU + 6;
    double *A = d->A;
    if ((st = fill_matrix(d, &p, A, n, err))) return st;
    hs_mesh_node_weights(&d->mesh, d->w, d->mom, NULL);
    rigid_motion_columns(d, A, n, cU, cO);
    motor_column(d, A, n, cM);
    balance_rows(d, A, n, 0, N, cU);
    for (int j = d->nb; j < N; j++) { /* e^B . torque of the flagellum on the fluid */
        const double *mj = d->mom + 3 * j;
        AT(cM, 3 * j + 1) = -mj[2];
        AT(cM, 3 * j + 2) = mj[1];
    }
    memset(d->rhs, 0, sizeof(double) * n);
    d->rhs[cM] = d->s->p.motor_torque;
    double t2 = now();
    if ((st = solve_system(d, n, err))) return st;
    memset(r, 0, sizeof *r);
    for (int a = 0; a < 3; a++) {
        r->U[a] = HS_TAU_BAR * d->rhs[cU + a];
        r->Omega[a] = HS_TAU_BAR * d->rhs[cO + a];
    }
    r->omega_M = HS_TAU_BAR * d->rhs[cM];
    d->timing[0] = 0;
    d->timing[1] = t2 - t0;
    d->timing[2] = now() - t2;
    for (int k = 0; k < 3; k++) d->total[k] += d->timing[k];
    d->calls++;
    return HS_OK;
}

/* The far end's displacement dX[k] and rotation dT[k] per unit rate of the hook unknown
 * k (n_1..3, m_1, m_2 in the frame dB), from the rod's 6 x 6 linearisation J. */
static void hook_end_rates(const double J[36], const double dB[9], double dX[5][3], double dT[5][3])
{
    for (int k = 0; k < 5; k++) {
        double dn[3] = {0, 0, 0}, dm[3] = {0, 0, 0};
        const double *dir = dB + 3 * (k < 3 ? k : k - 3);
        hs_v3_copy(k < 3 ? dn : dm, dir);
        for (int a = 0; a < 3; a++) {
            dX[k][a] = dT[k][a] = 0;
            for (int b = 0; b < 3; b++) {
                dX[k][a] += J[6 * a + b] * dn[b] + J[6 * a + 3 + b] * dm[b];
                dT[k][a] += J[6 * (a + 3) + b] * dn[b] + J[6 * (a + 3) + 3 + b] * dm[b];
            }
        }
    }
}

/* The rates r from the solution y = (U, Omega, zdot (5), omega_M) of the 12 rigid-motion and
 * hook unknowns (model units). */
static void rates_from(const double *y, double dX[5][3], double dT[5][3], hs_rates *r)
{
    for (int a = 0; a < 3; a++) {
        r->U[a] = HS_TAU_BAR * y[a];
        r->Omega[a] = HS_TAU_BAR * y[3 + a];
        r->ndot[a] = HS_TAU_BAR * y[6 + a];
    }
    r->mdot[0] = HS_TAU_BAR * y[9];
    r->mdot[1] = HS_TAU_BAR * y[10];
    r->mdot[2] = 0;
    r->omega_M = HS_TAU_BAR * y[11];
    for (int a = 0; a < 3; a++) {
        r->hook_dX[a] = r->hook_dTheta[a] = 0;
        for (int k = 0; k < 5; k++) {
            r->hook_dX[a] += HS_TAU_BAR * y[6 + k] * dX[k][a];
            r->hook_dTheta[a] += HS_TAU_BAR * y[6 + k] * dT[k][a];
        }
    }
}

/* The right-hand side of the 12 balance rows: the hook's force and moment on the body
 * (n^B, m^B) and on the flagellum (their negatives). */
static void balance_rhs(const double nv[3], const double mv[3], double g[12])
{
    for (int a = 0; a < 3; a++) {
        g[a] = nv[a];
        g[3 + a] = mv[a];
        g[6 + a] = -nv[a];
        g[9 + a] = -mv[a];
    }
}

static hs_status held_rates(hs_dynamics *d, const hs_hook_state *h, hs_rates *r, hs_error *err);

hs_status hs_dynamics_rates(hs_dynamics *d, const hs_hook_state *h, hs_rates *r, hs_error *err)
{
    if (!d->A) return hs_error_set(err, HS_EINPUT, "dynamics: built for poses only (no matrices)");
    if (d->rigid) return rigid_rates(d, h, r, err);
    if (d->held) return held_rates(d, h, r, err);
    double t0 = now();
    hs_hook_pose p;
    hs_status st = hs_dynamics_pose(d, h, &p, NULL, err);
    if (st) return st;
    double nv[3], mv[3], J[36];
    hook_vectors(h, p.dB, nv, mv);
    if ((st = hs_rod_linearize(&d->rod, p.dB, nv, mv, HS_ROD_H_REL, J, err))) return st;
    if ((st = place_flagellum(d, &p, err))) return st;
    double t1 = now();
    const int nb = d->nb, N = nb + d->nt, n = 3 * N + 12;
    double *A = d->A;
    if ((st = fill_matrix(d, &p, A, n, err))) return st;
    hs_mesh_node_weights(&d->mesh, d->w, d->mom, NULL);
    const int cU = 3 * N, cO = cU + 3, cZ = cU + 6, cM = cU + 11;
    /* columns of the five hook rates: the far end moves by dX and turns by dTheta */
    double dX[5][3], dT[5][3];
    hook_end_rates(J, p.dB, dX, dT);
    rigid_motion_columns(d, A, n, cU, cO);
    motor_column(d, A, n, cM);
    for (int i = nb; i < N; i++) {
        double rel[3];
        hs_v3_sub(rel, d->mesh.x + 3 * i, p.XT);
        for (int k = 0; k < 5; k++) {
            double v[3];
            hs_v3_cross(v, dT[k], rel);
            for (int a = 0; a < 3; a++) AT(3 * i + a, cZ + k) = -(dX[k][a] + v[a]);
        }
    }
    balance_rows(d, A, n, 0, nb, cU); /* the body's balance rows, then the flagellum's */
    balance_rows(d, A, n, nb, N, cZ);
    memset(d->rhs, 0, sizeof(double) * n);
    /* int_B q = n^B, int_B x ^ q = m^B; int_T q = -n^B, int_T x ^ q = -m^B */
    balance_rhs(nv, mv, d->rhs + cU);
    double t2 = now();
    if ((st = solve_system(d, n, err))) return st;
    rates_from(d->rhs + cU, dX, dT, r);
    d->timing[0] = t1 - t0;
    d->timing[1] = t2 - t1;
    d->timing[2] = now() - t2;
    for (int k = 0; k < 3; k++) d->total[k] += d->timing[k];
    d->calls++;
    return HS_OK;
}

/* The 12 balance rows applied to a column q of 3N tractions: the body's force and torque
 * about x^B (0..5), then the flagellum's (6..11). */
static void balance_apply(const hs_dynamics *d, const double *q, double out[12])
{
    memset(out, 0, sizeof(double) * 12);
    for (int j = 0; j < d->mesh.n_nodes; j++) {
        double *o = out + (j < d->nb ? 0 : 6), t[3];
        const double *qj = q + 3 * j;
        hs_v3_cross(t, d->mom + 3 * j, qj);
        for (int a = 0; a < 3; a++) {
            o[a] += d->w[j] * qj[a];
            o[3 + a] += t[a];
        }
    }
}

/* ---- the Krylov solve of the held geometry (dynamics.h, hs_solver) ---------------- */

void hs_dynamics_set_solver(hs_dynamics *d, hs_solver method)
{
    d->method = method;
    d->have_P = 0;
}

hs_solver hs_dynamics_solver(const hs_dynamics *d) { return d->method; }
void hs_dynamics_solver_stats(const hs_dynamics *d, hs_solver_stats *st) { *st = d->stats; }

#define KR_NR 13 /* the columns solved together: rigid motion (6), motor, the far end's motions (6) */

/* P <- the LU factors of S (m x m) in single precision, the flagellum placed by p: half
 * the time of a factorisation in double, and as good a preconditioner (its error, about
 * 1e-7 times S's condition number, is far below what a placing's change of S does). */
static hs_status factor_preconditioner(hs_dynamics *d, const double *S, int m, const hs_hook_pose *p, hs_error *err)
{
    d->have_P = 0;
    if (!d->P) d->P = malloc(sizeof(float) * (size_t)m * m);
    if (!d->pw) d->pw = malloc(sizeof(float) * (size_t)m * KR_NR);
    if (!d->pipiv) d->pipiv = malloc(sizeof(int) * m);
    if (!d->P || !d->pw || !d->pipiv) return hs_error_set(err, HS_ENOMEM, "dynamics: out of memory for the preconditioner");
    for (size_t i = 0; i < (size_t)m * m; i++) d->P[i] = (float)S[i];
    if (LAPACKE_sgetrf(LAPACK_COL_MAJOR, m, m, d->P, m, d->pipiv))
        return hs_error_set(err, HS_ESING, "dynamics: singular single-layer matrix (%d unknowns)", m);
    memcpy(d->Rp, p->R, sizeof d->Rp);
    d->have_P = 1;
    d->factorisations++;
    d->stats.preconditioners++;
    return HS_OK;
}

/* Turns the flagellum's nodes of the nr columns of V (m rows) by R, or by R^T. */
static void turn_flagellum(const hs_dynamics *d, const double R[9], int transpose, double *V, int m, int nr)
{
    for (int c = 0; c < nr; c++)
        for (int i = d->nb; i < d->mesh.n_nodes; i++) {
            double *v = V + (size_t)c * m + 3 * i, u[3];
            if (transpose) hs_m3_apply_t(u, R, v);
            else hs_m3_apply(u, R, v);
            hs_v3_copy(v, u);
        }
}

/* V (m x nr, nr <= 13) <- D P^-1 D^T V: the flagellum's nodes turned back by Rrel^T to
 * where P had them, P's solve (in single precision), and turned by Rrel again. */
static void precondition(const hs_dynamics *d, const double Rrel[9], double *V, int m, int nr)
{
    const size_t n = (size_t)m * nr;
    turn_flagellum(d, Rrel, 1, V, m, nr);
    for (size_t i = 0; i < n; i++) d->pw[i] = (float)V[i];
    LAPACKE_sgetrs_work(LAPACK_COL_MAJOR, 'N', m, nr, d->P, m, d->pipiv, d->pw, m);
    for (size_t i = 0; i < n; i++) V[i] = d->pw[i];
    turn_flagellum(d, Rrel, 0, V, m, nr);
}

/* GMRES for S X = C (m x nr, the columns at once: one matrix product and one preconditioner
 * solve per iteration for all of them), right-preconditioned and flexible, from X0 (or 0),
 * classical Gram-Schmidt twice, until GMRES's residual of every column is below tol |C_c|;
 * the true residual is then checked against 10 tol |C_c|.  Returns the iterations, or -1 when a column did not get below
 * tol in HS_GMRES_MAX or its true residual says otherwise. */
static int gmres_columns(hs_dynamics *d, const double *S, int m, const double Rrel[9], const double *C,
                         const double *X0, double *X, double tol)
{
    enum { K = HS_GMRES_MAX, NR = KR_NR };
    const size_t blk = (size_t)m * NR; /* one basis vector of every column */
    double *V = d->kv, *Zb = d->kv + (size_t)(K + 1) * blk, *Y = d->kz + blk;
    static _Thread_local double H[NR][(K + 1) * K], cs[NR][K], sn[NR][K], g[NR][K + 1];
    double beta[NR], cn[NR];
    int done[NR], kc[NR], todo = 0, it = 0;
    memcpy(Y, C, sizeof(double) * blk); /* the residual of the start, C - S X0 */
    if (X0) cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, m, NR, m, -1.0, S, m, X0, m, 1.0, Y, m);
    for (int c = 0; c < NR; c++) {
        cn[c] = cblas_dnrm2(m, C + (size_t)c * m, 1);
        beta[c] = cblas_dnrm2(m, Y + (size_t)c * m, 1);
        done[c] = !(beta[c] > tol * cn[c]);
        kc[c] = 0;
        todo += !done[c];
        memset(g[c], 0, sizeof g[c]);
        g[c][0] = beta[c];
        for (int i = 0; i < m; i++) V[(size_t)c * m + i] = done[c] ? 0 : Y[(size_t)c * m + i] / beta[c];
    }
    for (int j = 0; j < K && todo; j++, it++) {
        double *Vj = V + j * blk, *Vn = V + (j + 1) * blk, *Z = Zb + j * blk;
        memcpy(Z, Vj, sizeof(double) * blk);
        precondition(d, Rrel, Z, m, NR); /* kept: the answer is made of them (flexible GMRES) */
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, m, NR, m, 1.0, S, m, Z, m, 0.0, Y, m);
        for (int c = 0; c < NR; c++) {
            if (done[c]) { /* finished: its next vectors are zero (the products stay finite) */
                memset(Vn + (size_t)c * m, 0, sizeof(double) * m);
                continue;
            }
            double *w = Y + (size_t)c * m, *h = H[c] + (size_t)j * (K + 1), hh[K + 1];
            const double *B = V + (size_t)c * m; /* column c's basis: stride blk */
            memset(h, 0, sizeof(double) * (K + 1));
            for (int pass = 0; pass < 2; pass++) {
                cblas_dgemv(CblasColMajor, CblasTrans, m, j + 1, 1.0, B, (int)blk, w, 1, 0.0, hh, 1);
                cblas_dgemv(CblasColMajor, CblasNoTrans, m, j + 1, -1.0, B, (int)blk, hh, 1, 1.0, w, 1);
                for (int i = 0; i <= j; i++) h[i] += hh[i];
            }
            double hn = cblas_dnrm2(m, w, 1);
            h[j + 1] = hn;
            for (int i = 0; i < m; i++) Vn[(size_t)c * m + i] = hn > 0 ? w[i] / hn : 0;
            for (int i = 0; i < j; i++) { /* the earlier rotations, then a new one */
                double a = h[i], b = h[i + 1];
                h[i] = cs[c][i] * a + sn[c][i] * b;
                h[i + 1] = -sn[c][i] * a + cs[c][i] * b;
            }
            double r = hypot(h[j], h[j + 1]);
            cs[c][j] = r > 0 ? h[j] / r : 1;
            sn[c][j] = r > 0 ? h[j + 1] / r : 0;
            h[j] = r;
            h[j + 1] = 0;
            g[c][j + 1] = -sn[c][j] * g[c][j];
            g[c][j] = cs[c][j] * g[c][j];
            if (fabs(g[c][j + 1]) <= tol * cn[c] || !(hn > 0)) {
                done[c] = 1;
                kc[c] = j + 1;
                todo--;
            }
        }
    }
    if (todo) return -1;
    /* X = X0 + Z y, y from the triangle H y = g of each column: with the preconditioned
     * vectors Z kept (flexible GMRES), an inexact preconditioner (single precision) costs
     * iterations, not accuracy */
    for (size_t i = 0; i < blk; i++) X[i] = X0 ? X0[i] : 0;
    for (int c = 0; c < NR; c++) {
        double y[K];
        for (int i = kc[c] - 1; i >= 0; i--) {
            double v = g[c][i];
            for (int l = i + 1; l < kc[c]; l++) v -= H[c][(size_t)l * (K + 1) + i] * y[l];
            y[i] = v / H[c][(size_t)i * (K + 1) + i];
        }
        if (kc[c]) cblas_dgemv(CblasColMajor, CblasNoTrans, m, kc[c], 1.0, Zb + (size_t)c * m, (int)blk, y, 1, 1.0,
                               X + (size_t)c * m, 1);
    }
    /* the true residual C - S X */
    memcpy(Y, C, sizeof(double) * blk);
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, m, NR, m, -1.0, S, m, X, m, 1.0, Y, m);
    for (int c = 0; c < NR; c++)
        if (!(cblas_dnrm2(m, Y + (size_t)c * m, 1) <= 10 * tol * cn[c])) return -1;
    return it;
}

/* W = S^-1 C for the held geometry (S, m x m, in d->LU): the step's first placing
 * factorises S in single precision, and every placing is solved by GMRES in double,
 * preconditioned by those factors: the first from zero, a later one (S changed by Newton's
 * correction) from the last placing's answer.  Where GMRES does not get there, S is
 * factorised in double (in place) and solved directly. */
static hs_status held_solve_krylov(hs_dynamics *d, const hs_hook_pose *p, double *S, double *C, int m,
                                   hs_error *err)
{
    const size_t blk = (size_t)m * KR_NR;
    if (!d->kv) d->kv = malloc(sizeof(double) * blk * (2 * HS_GMRES_MAX + 1)); /* V and Z */
    if (!d->kz) d->kz = malloc(sizeof(double) * blk * 3);
    if (!d->kg) d->kg = malloc(sizeof(double) * blk);
    if (!d->kv || !d->kz || !d->kg) return hs_error_set(err, HS_ENOMEM, "dynamics: out of memory for GMRES");
    hs_status st;
    int it = -1;
    if (!d->have_P && (st = factor_preconditioner(d, S, m, p, err)) && st != HS_ESING) return st;
    double Rrel[9], *X0 = NULL; /* R Rp^T */
    hs_m3_mul_t(Rrel, p->R, d->Rp);
    if (d->have_P && d->have_guess) {
        double Rg[9]; /* R Rg^T */
        hs_m3_mul_t(Rg, p->R, d->Rg);
        turn_flagellum(d, Rg, 0, d->kg, m, KR_NR); /* the last answer, its flagellum turned to here */
        X0 = d->kg;
    }
    double *X = d->kz + 2 * blk;
    if (d->have_P) it = gmres_columns(d, S, m, Rrel, C, X0, X, HS_GMRES_TOL); /* else singular in single precision */
    if (it >= 0) {
        memcpy(C, X, sizeof(double) * blk);
        d->stats.solves++;
        d->stats.iterations += it;
    } else {
        d->stats.fallbacks++;
        d->factorisations++;
        if (LAPACKE_dgetrf(LAPACK_COL_MAJOR, m, m, S, m, d->ipiv))
            return hs_error_set(err, HS_ESING, "dynamics: singular single-layer matrix (%d unknowns)", m);
        if (LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', m, KR_NR, S, m, d->ipiv, C, m))
            return hs_error_set(err, HS_ESING, "dynamics: solve failed (%d unknowns)", m);
    }
    memcpy(d->kg, C, sizeof(double) * blk);
    memcpy(d->Rg, p->R, sizeof d->Rg);
    d->have_guess = 1;
    return HS_OK;
}

/* The held system.  With the single-layer part S and the columns C of the 12 unknowns y
 * the system is S q + C y = 0, B q = g, so (B S^-1 C) y = -g.  The columns of the five
 * hook rates are combinations of six fixed ones (the far end's translations and rotations
 * about x^T), so B S^-1 C is a combination of the 13 columns of Kh. */
hs_status hs_dynamics_hold_geometry(hs_dynamics *d, const hs_hook_state *h, hs_error *err)
{
    d->held = 0;
    if (!d->A) return hs_error_set(err, HS_EINPUT, "dynamics: built for poses only (no matrices)");
    if (d->rigid) return HS_OK;
    double t0 = now();
    hs_hook_pose p;
    hs_status st = hs_dynamics_pose(d, h, &p, NULL, err);
    if (st || (st = place_flagellum(d, &p, err))) return st;
    const int nb = d->nb, N = nb + d->nt, m = 3 * N;
    double *S = d->LU, *C = d->W;
    d->lu_n = 0; /* the full system's factors are overwritten */
    if ((st = fill_matrix(d, &p, S, m, err))) return st;
    hs_mesh_node_weights(&d->mesh, d->w, d->mom, NULL);
    memset(C, 0, sizeof(double) * (size_t)m * 13);
    rigid_motion_columns(d, C, m, 0, 3);
    motor_column(d, C, m, 6);
    for (int i = nb; i < N; i++) {
        double rel[3];
        hs_v3_sub(rel, d->mesh.x + 3 * i, p.XT);
        for (int c = 0; c < 3; c++) {
            double e[3] = {0, 0, 0}, v[3];
            e[c] = 1;
            hs_v3_cross(v, e, rel);
            C[(size_t)(7 + c) * m + 3 * i + c] = -1.0;
            for (int a = 0; a < 3; a++) C[(size_t)(10 + c) * m + 3 * i + a] = -v[a];
        }
    }
    double t1 = now();
    if (d->method == HS_SOLVER_GMRES) {
        if ((st = held_solve_krylov(d, &p, S, C, m, err))) return st;
    } else {
        if (LAPACKE_dgetrf(LAPACK_COL_MAJOR, m, m, S, m, d->ipiv))
            return hs_error_set(err, HS_ESING, "dynamics: singular single-layer matrix (%d unknowns)", m);
        d->factorisations++;
        if (LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', m, 13, S, m, d->ipiv, C, m))
            return hs_error_set(err, HS_ESING, "dynamics: solve failed (%d unknowns)", m);
    }
    for (int c = 0; c < 13; c++) balance_apply(d, C + (size_t)c * m, d->Kh + 12 * c);
    d->phih = h->phi;
    d->held = 1;
    d->total[1] += t1 - t0;
    d->total[2] += now() - t1;
    return HS_OK;
}

void hs_dynamics_release_geometry(hs_dynamics *d) { d->held = 0; }

int hs_dynamics_geometry_held(const hs_dynamics *d) { return d->held; }

/* The rates with the geometry held: the rod's linearisation at h, a 12 x 12 solve. */
static hs_status held_rates(hs_dynamics *d, const hs_hook_state *h, hs_rates *r, hs_error *err)
{
    if (fabs(h->phi - d->phih) > 1e-12 * (1 + fabs(d->phih)))
        return hs_error_set(err, HS_EINPUT, "dynamics: rates asked at phi = %.17g, the geometry is held at %.17g",
                            h->phi, d->phih);
    double t0 = now();
    double dB[9], nv[3], mv[3], J[36], dX[5][3], dT[5][3];
    base_frame(h->phi, dB);
    hook_vectors(h, dB, nv, mv);
    hs_status st = hs_rod_linearize(&d->rod, dB, nv, mv, HS_ROD_H_REL, J, err);
    if (st) return st;
    hook_end_rates(J, dB, dX, dT);
    double t1 = now();
    const double *K = d->Kh;
    double M[144], y[12];
    lapack_int ipiv[12];
    for (int i = 0; i < 12; i++) { /* columns: U, Omega, zdot (5), omega_M */
        for (int c6 = 0; c6 < 6; c6++) M[12 * c6 + i] = K[12 * c6 + i];
        for (int k = 0; k < 5; k++) {
            double v = 0;
            for (int a = 0; a < 3; a++) v += dX[k][a] * K[12 * (7 + a) + i] + dT[k][a] * K[12 * (10 + a) + i];
            M[12 * (6 + k) + i] = v;
        }
        M[12 * 11 + i] = K[12 * 6 + i];
    }
    balance_rhs(nv, mv, y);
    for (int i = 0; i < 12; i++) y[i] = -y[i];
    if (LAPACKE_dgesv_work(LAPACK_COL_MAJOR, 12, 1, M, 12, ipiv, y, 12))
        return hs_error_set(err, HS_ESING, "dynamics: singular held system at phi = %g", h->phi);
    rates_from(y, dX, dT, r);
    d->timing[0] = t1 - t0;
    d->timing[1] = 0;
    d->timing[2] = now() - t1;
    for (int k = 0; k < 3; k++) d->total[k] += d->timing[k];
    d->calls++;
    return HS_OK;
}
#undef AT

hs_status hs_dynamics_set_wall_pose(hs_dynamics *d, const double xB[3], const double Q[9],
                                    const hs_hook_state *h, hs_error *err)
{
    if (!d->o.wall) return HS_OK;
    double t0 = now();
    hs_hook_pose p;
    hs_status st = hs_dynamics_pose(d, h, &p, NULL, err);
    if (st || (st = place_flagellum(d, &p, err))) return st;
    const int N = d->mesh.n_nodes;
    for (int i = 0; i < N; i++) {
        double *X = d->lab.x + 3 * i, *C = d->lab.centre + 3 * i;
        hs_m3_apply(X, Q, d->mesh.x + 3 * i);
        hs_v3_add(X, X, xB);
        hs_m3_apply(C, Q, d->mesh.centre + 3 * i);
        hs_v3_add(C, C, xB);
    }
    d->have_img = 0;
    d->held = 0; /* a held geometry had the old image part */
    d->have_P = d->have_guess = 0; /* and so had the preconditioner */
    d->lu_n = 0; /* the matrix changes: factorise afresh */
    memset(d->Aimg, 0, sizeof(double) * 9 * (size_t)N * N);
    if ((st = hs_bem_assemble_image(&d->lab, &d->o.layer, d->Aimg, 3 * N, err))) return st;
    turn_blocks(d->Aimg, 3 * (size_t)N, d->Aimg, 3 * (size_t)N, N, Q, 1); /* lab to body frame */
    d->have_img = 1;
    d->total[3] += now() - t0;
    d->img_calls++;
    return HS_OK;
}

double hs_dynamics_wall_gap(const hs_dynamics *d, const double xB[3], const double Q[9],
                            const hs_hook_pose *p)
{
    const hs_swimmer *s = d->s;
    /* the spheroid: centre x^B - a e^B, lowest point below it by |(a eB_z, b, b)|-norm */
    double ez = Q[6], cz = xB[2] - s->a * ez;
    double g = cz - sqrt(s->a * s->a * ez * ez + s->b * s->b * (1 - ez * ez));
    /* the tube (with its round caps) is the union of balls of its radius along the
     * centreline, so its lowest point is the centreline's less the radius */
    const int samples = 2000;
    for (int k = 0; k <= samples; k++) {
        double c[3], y[3], z;
        hs_helix_eval(&s->helix, s->helix.z_end * k / samples, c, NULL, NULL);
        hs_m3_apply(y, p->R, c);
        hs_v3_add(y, y, p->t);
        z = xB[2] + Q[6] * y[0] + Q[7] * y[1] + Q[8] * y[2];
        g = fmin(g, z - s->p.flag_radius);
    }
    return g;
}

hs_status hs_dynamics_tractions(hs_dynamics *d, const hs_hook_state *h, const double xB[3],
                                const double Q[9], double *q, hs_mesh *m, hs_rates *r,
                                hs_error *err)
{
    hs_rates own;
    d->held = 0; /* the full system's solution holds the tractions */
    hs_status st = hs_dynamics_rates(d, h, r ? r : &own, err);
    if (st) return st;
    const int N = d->mesh.n_nodes;
    for (int i = 0; i < N; i++)
        if (Q) hs_m3_apply(q + 3 * i, Q, d->rhs + 3 * i);
        else hs_v3_copy(q + 3 * i, d->rhs + 3 * i);
    if (!m) return HS_OK;
    hs_mesh_clear(m);
    if ((st = hs_mesh_append(m, &d->mesh, err))) return st;
    const double eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, origin[3] = {0, 0, 0};
    for (int part = 0; part < 2; part++) hs_mesh_transform(m, part, Q ? Q : eye, xB ? xB : origin);
    return HS_OK;
}

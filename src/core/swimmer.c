/* swimmer.c - swimmer geometry and the rigid-hook swimmer in unbounded fluid. */
#include "hookswim/swimmer.h"

#include "hookswim/vec3.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void hs_swimmer_params_preset(hs_swimmer_params *p, char shape)
{
    /* Table I of the paper; the rest are hookswim's defaults. */
    *p = (hs_swimmer_params){
        .body_aspect = 2.0, .hook_model = HS_HOOK_KIRCHHOFF, .hook_length = 0.2,
        .hook_stiffness = 1.0, .hook_gamma = 1.0, .flag_length = 10.0,
        .flag_length_measure = HS_LENGTH_CONTOUR, .flag_radius = 0.05, .flag_pitch = 2.0,
        .flag_amplitude = 0.318, .flag_hand = -1, .flag_phase = 0.0, .envelope_k = 0.0,
        .motor_torque = 1.0, .mesh_nodes = 550, .mesh_body_fraction = 0.3, .mesh_around = 0};
    if (shape == 'B' || shape == 'b') {
        p->body_aspect = 1.625;
        p->hook_length = 0.213;
        p->flag_length = 7.434;
        p->flag_radius = 0.021;
        p->flag_pitch = 1.770;
        p->flag_amplitude = 0.276;
    }
}

void hs_swimmer_body_axes(double aspect, double *a, double *b)
{
    *b = pow(aspect, -1.0 / 3.0);
    *a = aspect * *b;
}

hs_helix hs_swimmer_helix(const hs_swimmer_params *p)
{
    hs_helix h = {.amplitude = p->flag_amplitude, .pitch = p->flag_pitch, .kE = 0,
                  .phase = p->flag_phase, .hand = p->flag_hand < 0 ? -1 : 1, .z_end = p->flag_length};
    if (p->hook_model == HS_HOOK_RIGID)
        h.kE = p->envelope_k > 0 ? p->envelope_k : 2 * M_PI / p->flag_pitch;
    if (p->flag_length_measure == HS_LENGTH_CONTOUR) h.z_end = hs_helix_z_at(&h, p->flag_length);
    return h;
}

hs_mesh_plan hs_swimmer_mesh_plan(const hs_swimmer_params *p)
{
    hs_mesh_plan m;
    int N = p->mesh_nodes;
    double nb = p->mesh_body_fraction * N;
    m.body_level = (int)lround(sqrt(fmax(nb - 2, 40) / 40.0));
    if (m.body_level < 1) m.body_level = 1;
    m.around = p->mesh_around > 0 ? p->mesh_around : (int)lround(3.0 * sqrt(N / 550.0));
    if (m.around < 3) m.around = 3;
    int nf = N - hs_mesh_spheroid_nodes(m.body_level) - 2 * (m.around + 1);
    int rings = (int)lround((double)nf / (2 * m.around));
    if (rings % 2 == 0) rings += (rings * 2 * m.around < nf) ? 1 : -1;
    if (rings < 3) rings = 3;
    m.rings = rings;
    m.nodes = hs_mesh_spheroid_nodes(m.body_level) + 2 * m.around * rings + 2 * (m.around + 1);
    return m;
}

static hs_status check_params(const hs_swimmer_params *p, hs_error *err)
{
#define NEED(cond, ...) \
    if (!(cond)) return hs_error_set(err, HS_EINPUT, __VA_ARGS__)
    NEED(p->body_aspect >= 1.0 && p->body_aspect <= 20, "body.aspect = %g: must be in [1, 20] (a prolate spheroid)", p->body_aspect);
    NEED(p->hook_length > 0, "hook.length = %g: must be > 0", p->hook_length);
    NEED(p->hook_stiffness > 0, "hook.stiffness = %g: must be > 0", p->hook_stiffness);
    NEED(p->hook_gamma > 0, "hook.gamma = %g: must be > 0", p->hook_gamma);
    NEED(p->flag_length > 0, "flagellum.length = %g: must be > 0", p->flag_length);
    NEED(p->flag_radius > 0, "flagellum.radius = %g: must be > 0", p->flag_radius);
    NEED(p->flag_pitch > 0, "flagellum.pitch = %g: must be > 0", p->flag_pitch);
    NEED(p->flag_amplitude >= 0, "flagellum.amplitude = %g: must be >= 0", p->flag_amplitude);
    NEED(p->envelope_k >= 0, "flagellum.envelope_k = %g: must be >= 0", p->envelope_k);
    NEED(p->motor_torque > 0, "motor torque %g: must be > 0", p->motor_torque);
    NEED(p->mesh_nodes >= 100 && p->mesh_nodes <= 8000, "mesh.nodes = %d: must be in [100, 8000] (the dense matrix of 8000 nodes takes 4.6 GB)", p->mesh_nodes);
    NEED(p->mesh_body_fraction > 0.05 && p->mesh_body_fraction <= 0.95, "mesh.body_fraction = %g: must be in (0.05, 0.95]", p->mesh_body_fraction);
    NEED(p->mesh_around == 0 || (p->mesh_around >= 3 && p->mesh_around <= 32), "mesh.around = %d: must be 0 (automatic) or in [3, 32]", p->mesh_around);
    NEED(p->flag_pitch > 2 * p->flag_radius, "flagellum.pitch = %g is not more than twice flagellum.radius = %g: neighbouring turns of the tube would overlap", p->flag_pitch, p->flag_radius);
#undef NEED
    return HS_OK;
}

void hs_swimmer_free(hs_swimmer *s)
{
    if (!s) return;
    hs_mesh_clear(&s->body);
    hs_mesh_clear(&s->flag);
    free(s);
}

hs_status hs_swimmer_create(const hs_swimmer_params *p, hs_swimmer **out, hs_error *err)
{
    *out = NULL;
    hs_status st = check_params(p, err);
    if (st) return st;
    hs_swimmer *s = calloc(1, sizeof *s);
    if (!s) return hs_error_set(err, HS_ENOMEM, "swimmer: out of memory");
    s->p = *p;
    hs_swimmer_body_axes(p->body_aspect, &s->a, &s->b);
    s->helix = hs_swimmer_helix(p);
    s->plan = hs_swimmer_mesh_plan(p);
    double kmax = hs_helix_max_curvature(&s->helix);
    if (kmax * p->flag_radius >= 1.0) {
        st = hs_error_set(err, HS_EINPUT,
                          "flagellum.radius = %g is not less than the helix's smallest radius of "
                          "curvature %g (from flagellum.pitch and flagellum.amplitude): the tube "
                          "would fold on itself", p->flag_radius, 1 / kmax);
        goto fail;
    }
    const double centre[3] = {-s->a, 0, 0};
    if ((st = hs_mesh_spheroid(s->a, s->b, centre, s->plan.body_level, 0, &s->body, err))) goto fail;
    if ((st = hs_helix_tube(&s->helix, p->flag_radius, s->plan.rings, s->plan.around, 1, &s->flag, err)))
        goto fail;
    if (p->hook_model == HS_HOOK_RIGID) {
        /* every point of the flagellum surface must lie outside the body */
        for (int i = 0; i < s->flag.n_nodes; i++) {
            const double *x = s->flag.x + 3 * i;
            double X = (x[0] + p->hook_length + s->a) / s->a, Y = x[1] / s->b, Z = x[2] / s->b;
            if (X * X + Y * Y + Z * Z <= 1.0) {
                st = hs_error_set(err, HS_EINPUT,
                                  "the flagellum would intersect the cell body: with hook.length = %g, "
                                  "flagellum.radius = %g and flagellum.amplitude = %g its surface reaches "
                                  "into the body (hook.length must exceed the tube radius)",
                                  p->hook_length, p->flag_radius, p->flag_amplitude);
                goto fail;
            }
        }
    }
    *out = s;
    return HS_OK;
fail:
    hs_swimmer_free(s);
    return st;
}

hs_status hs_swimmer_rigid_mesh(const hs_swimmer *s, hs_mesh *m, hs_error *err)
{
    hs_mesh_clear(m);
    hs_mesh tmp = {0};
    hs_status st = hs_mesh_append(m, &s->body, err);
    if (!st) st = hs_mesh_append(&tmp, &s->flag, err);
    if (!st) {
        double I[9], t[3] = {s->p.hook_length, 0, 0};
        hs_m3_identity(I);
        hs_mesh_transform(&tmp, 1, I, t);
        st = hs_mesh_append(m, &tmp, err);
    }
    hs_mesh_clear(&tmp);
    if (st) hs_mesh_clear(m);
    return st;
}

double hs_mean_speed(const double U[3], const double Omega[3], double omega_M, const double eB[3])
{
    double W[3];
    for (int k = 0; k < 3; k++) W[k] = Omega[k] + omega_M * eB[k];
    double n = hs_v3_norm(W);
    return n > 0 ? hs_v3_dot(U, W) / n : hs_v3_norm(U);
}

hs_status hs_swimmer_rigid_assemble(const hs_swimmer *s, const hs_bem_opts *o, const hs_mesh *m,
                                    double *A, double *rhs, hs_error *err)
{
    const int N = m->n_nodes, n = 3 * N + 7;
    const double eB[3] = {1, 0, 0};
    double *w = malloc(sizeof(double) * N), *mom = malloc(sizeof(double) * 3 * N);
    hs_status st = HS_OK;
    if (!w || !mom) {
        st = hs_error_set(err, HS_ENOMEM, "swimmer: out of memory for %d nodes", N);
        goto end;
    }
    for (int c = 3 * N; c < n; c++) memset(A + (size_t)c * n, 0, sizeof(double) * n);
    if ((st = hs_bem_assemble(m, o, A, n, err))) goto end;
    for (int c = 0; c < 3 * N; c++) memset(A + (size_t)c * n + 3 * N, 0, sizeof(double) * 7);
    memset(rhs, 0, sizeof(double) * n);
    hs_mesh_node_weights(m, w, mom, NULL);
    const int cU = 3 * N, cO = 3 * N + 3, cM = 3 * N + 6;
#define AT(r, c) A[(size_t)(c) * n + (r)]
    for (int i = 0; i < N; i++) {
        const double *x = m->x + 3 * i; /* x^B is the origin */
        for (int a = 0; a < 3; a++) AT(3 * i + a, cU + a) = -1.0;
        /* -Omega ^ x = [x]_x Omega */
        AT(3 * i + 0, cO + 1) = -x[2]; AT(3 * i + 0, cO + 2) = x[1];
        AT(3 * i + 1, cO + 0) = x[2];  AT(3 * i + 1, cO + 2) = -x[0];
        AT(3 * i + 2, cO + 0) = -x[1]; AT(3 * i + 2, cO + 1) = x[0];
        if (m->node_part[i] == 1) {
            double u[3];
            hs_v3_cross(u, eB, x);
            for (int a = 0; a < 3; a++) AT(3 * i + a, cM) = -u[a];
        }
    }
    for (int j = 0; j < N; j++) {
        const double *mj = mom + 3 * j;
        for (int a = 0; a < 3; a++) AT(cU + a, 3 * j + a) = w[j]; /* total force */
        /* total torque about x^B: m_j ^ q_j */
        AT(cO + 0, 3 * j + 1) = -mj[2]; AT(cO + 0, 3 * j + 2) = mj[1];
        AT(cO + 1, 3 * j + 0) = mj[2];  AT(cO + 1, 3 * j + 2) = -mj[0];
        AT(cO + 2, 3 * j + 0) = -mj[1]; AT(cO + 2, 3 * j + 1) = mj[0];
        if (m->node_part[j] == 1) { /* motor: e^B . torque of the flagellum on the fluid */
            AT(cM, 3 * j + 1) = -mj[2];
            AT(cM, 3 * j + 2) = mj[1];
        }
    }
#undef AT
    rhs[cM] = s->p.motor_torque;
end:
    free(w);
    free(mom);
    return st;
}

void hs_swimmer_rigid_unpack(const double *x, int n_nodes, hs_rigid_state *out)
{
    const int cU = 3 * n_nodes, cO = cU + 3, cM = cU + 6;
    const double eB[3] = {1, 0, 0};
    for (int a = 0; a < 3; a++) { /* to scene units: per tau-bar */
        out->U[a] = HS_TAU_BAR * x[cU + a];
        out->Omega[a] = HS_TAU_BAR * x[cO + a];
    }
    out->omega_M = HS_TAU_BAR * x[cM];
    out->U_star = hs_mean_speed(out->U, out->Omega, out->omega_M, eB);
    out->nodes = n_nodes;
}

hs_status hs_swimmer_rigid_solve(const hs_swimmer *s, const hs_bem_opts *o, hs_rigid_state *out,
                                 hs_error *err)
{
    hs_mesh m = {0};
    double *A = NULL, *rhs = NULL;
    hs_status st = hs_swimmer_rigid_mesh(s, &m, err);
    if (st) return st;
    const int n = 3 * m.n_nodes + 7;
    A = malloc(sizeof(double) * (size_t)n * n);
    rhs = malloc(sizeof(double) * (size_t)n);
    if (!A || !rhs) {
        st = hs_error_set(err, HS_ENOMEM, "swimmer: out of memory for %d nodes", m.n_nodes);
        goto end;
    }
    if ((st = hs_swimmer_rigid_assemble(s, o, &m, A, rhs, err))) goto end;
    if ((st = hs_bem_solve(n, 1, A, n, rhs, n, err))) goto end;
    hs_swimmer_rigid_unpack(rhs, m.n_nodes, out);
end:
    free(A);
    free(rhs);
    hs_mesh_clear(&m);
    return st;
}

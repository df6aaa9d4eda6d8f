/* cmd_steady.c - `hookswim steady`: the free swimmer's steady state (rigid hook: its
 * velocities; elastic hook: Newton's steady hook state and its stability), and sweeps
 * of any scene key with continuation from the previous point. */
#include "cli.h"

#include "hookswim/steady.h"
#include "hookswim/sweep.h"
#include "hookswim/swimmer.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int rigid_steady(const hs_scene *sc)
{
    hs_error err;
    hs_swimmer *s;
    if (hs_swimmer_create(&sc->swimmer, &s, &err)) return hs_cli_fail(sc, &err);
    hs_bem_opts o = hs_bem_opts_default();
    o.layer = sc->quad;
    hs_rigid_state r;
    hs_status st = hs_swimmer_rigid_solve(s, &o, &r, &err);
    hs_mesh_plan plan = s->plan;
    hs_swimmer_free(s);
    if (st) return hs_cli_fail(sc, &err);
    cJSON *root = cJSON_CreateObject();
    cJSON_AddNumberToObject(root, "nodes", r.nodes);
    cJSON_AddStringToObject(root, "hook_model", "rigid");
    cJSON_AddNumberToObject(root, "U_star", r.U_star);
    cJSON_AddNumberToObject(root, "omega_M", r.omega_M);
    cJSON_AddItemToObject(root, "U_B", cJSON_CreateDoubleArray(r.U, 3));
    cJSON_AddItemToObject(root, "Omega_B", cJSON_CreateDoubleArray(r.Omega, 3));
    cJSON_AddNumberToObject(root, "motor_revolutions_per_tau", r.omega_M / (2 * M_PI));
    cJSON *mesh = cJSON_AddObjectToObject(root, "mesh");
    cJSON_AddNumberToObject(mesh, "body_level", plan.body_level);
    cJSON_AddNumberToObject(mesh, "around", plan.around);
    cJSON_AddNumberToObject(mesh, "rings", plan.rings);
    cJSON_AddStringToObject(root, "units", "abar, tau = 16 pi^2 abar^3 mu/tau^M; body frame: x^B at "
                                           "the origin, e^B = +x towards the flagellum");
    return hs_cli_emit(root, sc);
}

static int elastic_steady(const hs_scene *sc)
{
    hs_error err;
    hs_swimmer *s = NULL;
    hs_dynamics *d = NULL;
    hs_bem_opts o = hs_bem_opts_default();
    o.layer = sc->quad;
    hs_steady res;
    int newton = 0, rc;
    double U_R;
    const hs_swimmer_params *p = &sc->swimmer;
    hs_status st = hs_swimmer_create(p, &s, &err);
    if (!st) st = hs_dynamics_create(s, &o, &d, &err);
    if (!st) st = hs_steady_find(d, p, &res, &newton, &err);
    if (!st) st = hs_sweep_rigid_speed(p, &sc->quad, &U_R, &err);
    if (st) {
        rc = hs_cli_fail(sc, &err);
        goto end;
    }
    cJSON *root = cJSON_CreateObject();
    cJSON_AddNumberToObject(root, "nodes", s->body.n_nodes + s->flag.n_nodes);
    cJSON_AddStringToObject(root, "hook_model", "kirchhoff");
    cJSON_AddNumberToObject(root, "k_H", p->hook_stiffness);
    cJSON_AddNumberToObject(root, "psi_star", res.psi_star);
    cJSON_AddNumberToObject(root, "Lambda", res.Lambda);
    cJSON_AddBoolToObject(root, "stable", res.Lambda < 0);
    cJSON_AddNumberToObject(root, "U_star", res.U_star);
    cJSON_AddNumberToObject(root, "U_R", U_R);
    cJSON_AddNumberToObject(root, "U_star_over_U_R", res.U_star / U_R);
    cJSON_AddNumberToObject(root, "omega_M", res.r.omega_M);
    cJSON_AddItemToObject(root, "n_B", cJSON_CreateDoubleArray(res.h.n, 3));
    cJSON_AddItemToObject(root, "m_B", cJSON_CreateDoubleArray(res.h.m, 3));
    cJSON_AddItemToObject(root, "U_B", cJSON_CreateDoubleArray(res.r.U, 3));
    cJSON_AddItemToObject(root, "Omega_B", cJSON_CreateDoubleArray(res.r.Omega, 3));
    cJSON_AddItemToObject(root, "eigenvalues_re", cJSON_CreateDoubleArray(res.eig_re, 5));
    cJSON_AddItemToObject(root, "eigenvalues_im", cJSON_CreateDoubleArray(res.eig_im, 5));
    cJSON_AddBoolToObject(root, "converged", res.converged);
    cJSON_AddNumberToObject(root, "iterations", newton);
    cJSON_AddNumberToObject(root, "evaluations", res.evaluations);
    cJSON_AddNumberToObject(root, "residual", res.residual);
    cJSON_AddStringToObject(root, "units", "abar, tau = 16 pi^2 abar^3 mu/tau^M, tau^M = 1; n_B, m_B in "
                                           "the hook frame d_i^B; U_B, Omega_B in the body frame");
    rc = hs_cli_emit(root, sc);
end:
    hs_dynamics_free(d);
    hs_swimmer_free(s);
    return rc;
}

/* --sweep KEY=START:STOP:STEP */
static int parse_sweep(const char *spec, char *key, size_t n, double v[3])
{
    const char *eq = strchr(spec, '=');
    if (!eq || eq == spec || (size_t)(eq - spec) >= n) return -1;
    snprintf(key, n, "%.*s", (int)(eq - spec), spec);
    char *end;
    const char *p = eq + 1;
    for (int i = 0; i < 3; i++) {
        v[i] = strtod(p, &end);
        if (end == p || !isfinite(v[i])) return -1;
        p = end;
        if (i < 2 && *p++ != ':') return -1;
    }
    if (*p || v[2] == 0 || (v[1] - v[0]) / v[2] < -1e-9 || (v[1] - v[0]) / v[2] > 1e4) return -1;
    return 0;
}

typedef struct sweep_out {
    FILE *f;
} sweep_out;

static int sweep_point(const hs_sweep_point *pt, void *user)
{
    sweep_out *o = user;
    const hs_steady *r = &pt->steady;
    fprintf(o->f, "%.12g,%.10g,%.10g,%.10g,%.10g,%d,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d\n", pt->value,
            r->psi_star, r->Lambda, r->U_star, r->U_star / pt->U_R, r->converged, r->r.omega_M, r->h.n[0],
            r->h.n[1], r->h.n[2], r->h.m[0], r->h.m[1], pt->newton);
    fprintf(stderr, "hookswim: sweep %d/%d: %g: psi* = %.5f, Lambda = %.4g, U*/U_R = %.4f%s\n", pt->index + 1,
            pt->count, pt->value, r->psi_star, r->Lambda, r->U_star / pt->U_R, r->converged ? "" : " (not converged)");
    return 0;
}

/* --dry-run: the swept key exists and the scene takes its first and last values. */
static int dry_sweep(const hs_args *a, const char *key, const double v[3])
{
    if (!hs_scene_has_key(key)) {
        char hint[160];
        fprintf(stderr, "hookswim: --sweep: unknown key '%s'%s\n", key, hs_scene_unknown_key_hint(key, hint, sizeof hint));
        return HS_EXIT_INPUT;
    }
    if (a->n_sets >= HS_MAX_SETS) return hs_cli_bad("too many --set options", NULL);
    hs_args b = *a;
    char set[2][192];
    for (int k = 0; k < 2; k++) {
        snprintf(set[k], sizeof set[k], "%s=%.12g", key, v[k]);
        b.sets[a->n_sets] = set[k];
        b.n_sets = a->n_sets + 1;
        hs_scene sc;
        int rc = hs_cli_load(&b, &sc);
        if (rc) return rc;
    }
    return 0;
}

static int sweep(const hs_args *a, const hs_scene *base)
{
    char key[128];
    double v[3];
    if (parse_sweep(a->sweep, key, sizeof key, v))
        return hs_cli_bad("--sweep: expected KEY=START:STOP:STEP with STEP != 0 towards STOP, got", a->sweep);
    if (base->swimmer.hook_model != HS_HOOK_KIRCHHOFF)
        return hs_cli_bad("--sweep: steady states need hook.model = kirchhoff", NULL);
    int rc = 0;
    if (hs_cli_dry_run) return dry_sweep(a, key, v);
    if (a->out && (rc = hs_cli_make_dir(a->out))) return rc;
    char *csv = NULL;
    size_t csv_len = 0;
    sweep_out o = {open_memstream(&csv, &csv_len)};
    if (!o.f) return HS_EXIT_COMPUTE;
    fprintf(o.f, "%s,psi_star,Lambda,U_star,U_star/U_R,converged,omega_M,n1,n2,n3,m1,m2,iterations\n", key);
    hs_sweep_spec sp = {.scene = a->scene, .sets = a->sets, .n_sets = a->n_sets, .key = key,
                        .start = v[0], .stop = v[1], .step = v[2]};
    hs_error err;
    hs_status st = hs_sweep_steady(&sp, sweep_point, &o, &err);
    fclose(o.f);
    if (st) {
        rc = hs_cli_fail(base, &err);
    } else if (a->out) {
        char *text = hs_cli_scene_text(base);
        if (hs_cli_write_file(a->out, "sweep.csv", csv) || !text || hs_cli_write_file(a->out, "scene.ini", text)) {
            if (!text) fprintf(stderr, "hookswim: out of memory\n");
            rc = HS_EXIT_COMPUTE;
        }
        free(text);
    } else if (fputs(csv, stdout) < 0 || fflush(stdout)) {
        rc = HS_EXIT_COMPUTE;
    }
    free(csv);
    return rc;
}

int hs_cmd_steady(int argc, char **argv)
{
    hs_args a;
    hs_scene sc;
    int rc = hs_cli_parse(argc, argv, HS_OPT_SWEEP | HS_OPT_OUT, &a);
    if (rc || (rc = hs_cli_load(&a, &sc))) return rc;
    if (a.out && !a.sweep) return hs_cli_bad("--out goes with --sweep", NULL);
    if (a.sweep) return sweep(&a, &sc);
    if (hs_cli_dry_run) return 0;
    return sc.swimmer.hook_model == HS_HOOK_RIGID ? rigid_steady(&sc) : elastic_steady(&sc);
}

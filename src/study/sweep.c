/* sweep.c - steady-state sweeps along a scene key with continuation. */
#include "hookswim/sweep.h"

#include "hookswim/swimmer.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

hs_status hs_sweep_rigid_speed(const hs_swimmer_params *p0, const hs_layer_opts *q, double *U_R, hs_error *err)
{
    hs_swimmer_params p = *p0;
    p.hook_model = HS_HOOK_RIGID;
    hs_swimmer *s;
    hs_status st = hs_swimmer_create(&p, &s, err);
    if (st) return st;
    hs_bem_opts o = hs_bem_opts_default();
    o.layer = *q;
    hs_rigid_state r;
    st = hs_swimmer_rigid_solve(s, &o, &r, err);
    hs_swimmer_free(s);
    *U_R = r.U_star;
    return st;
}

int hs_sweep_count(const hs_sweep_spec *sp)
{
    double r = sp->step != 0 ? (sp->stop - sp->start) / sp->step : -1;
    if (!isfinite(sp->start) || !isfinite(sp->stop) || !(r > -1e-9) || r > 1e4) return 0;
    return (int)floor(r + 1e-9) + 1;
}

hs_status hs_sweep_steady(const hs_sweep_spec *sp, hs_sweep_observer obs, void *user, hs_error *err)
{
    int n = hs_sweep_count(sp);
    if (n < 1)
        return hs_error_set(err, HS_EINPUT, "sweep %s = %g:%g:%g: expected a step != 0 towards the end", sp->key,
                            sp->start, sp->stop, sp->step);
    const char *key = sp->key;
    if (!hs_scene_has_key(key)) {
        char hint[160];
        return hs_error_set(err, HS_EINPUT, "--sweep: unknown key '%s'%s", key,
                            hs_scene_unknown_key_hint(key, hint, sizeof hint));
    }
    /* keys of the hook alone keep the meshes and the BEM's fixed blocks */
    int hook_key = !strcmp(key, "hook.stiffness") || !strcmp(key, "hook.gamma") || !strcmp(key, "hook.length");
    hs_swimmer *s = NULL;
    hs_dynamics *d = NULL;
    hs_hook_state guess = hs_steady_default_guess();
    double k_from = 1.0, U_R = NAN;
    hs_scene sc;
    hs_status st = HS_OK;
    const char *sets[HS_SCENE_MAX_SETS + 1];
    if (sp->n_sets > HS_SCENE_MAX_SETS) return hs_error_set(err, HS_EINPUT, "sweep: too many --set");
    memcpy(sets, sp->sets, sizeof(char *) * (size_t)sp->n_sets);
    for (int i = 0; i < n && !st; i++) {
        double value = sp->start + i * sp->step;
        char set[160];
        snprintf(set, sizeof set, "%s=%.12g", key, value);
        sets[sp->n_sets] = set;
        if ((st = hs_scene_load(&sc, sp->scene, sets, sp->n_sets + 1, err))) break;
        const hs_swimmer_params *p = &sc.swimmer;
        if (p->hook_model != HS_HOOK_KIRCHHOFF) {
            st = hs_error_set(err, HS_EINPUT, "sweep: steady states need hook.model = kirchhoff");
            break;
        }
        if (!d || !hook_key) { /* the geometry changed: new meshes */
            hs_dynamics_free(d);
            hs_swimmer_free(s);
            d = NULL;
            s = NULL;
            hs_bem_opts o = hs_bem_opts_default();
            o.layer = sc.quad;
            st = hs_swimmer_create(p, &s, err);
            if (!st) st = hs_dynamics_create(s, &o, &d, err);
        }
        if (!st && (i == 0 || strcmp(key, "hook.stiffness"))) st = hs_sweep_rigid_speed(p, &sc.quad, &U_R, err);
        hs_sweep_point pt = {.index = i, .count = n, .value = value, .scene = &sc, .U_R = U_R};
        if (!st) st = hs_steady_continue(d, p->hook_gamma, p->hook_length, p->hook_stiffness, k_from, &guess,
                                         &pt.steady, &pt.newton, err);
        if (st == HS_EMAXITER) st = HS_OK; /* reported as not converged */
        if (st) break;
        pt.nodes = s->body.n_nodes + s->flag.n_nodes;
        if (pt.steady.converged) {
            guess = pt.steady.h;
            k_from = p->hook_stiffness;
        }
        if (obs && obs(&pt, user)) break;
    }
    hs_dynamics_free(d);
    hs_swimmer_free(s);
    return st;
}

/* fig_wall.c - Figs. 8 and 9: near-wall swimming after the transient against k^H, shapes
 * A and B: a study of runs above the wall (each ends by itself: collided, escaped,
 * accumulating) and the statistics of their last periods (summary.json's near_wall). */
#include "figure_impl.h"

#include "hookswim/csv.h"
#include "hookswim/study.h"
#include "hookswim/sweep.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_K = 32 };

void fig_wall_study_ini(const char *name, int quick, char shape, const double *ks, int nk, char *buf, size_t n)
{
    char values[512] = "";
    for (int i = 0; i < nk; i++)
        snprintf(values + strlen(values), sizeof values - strlen(values), "%s%g", i ? ", " : "", ks[i]);
    snprintf(buf, n,
             "; %s: shape %c above the wall from its free steady hook at h = 1, to a verdict.\n"
             "; dt = 0.005: at 0.01 the elastic hook's drift towards the wall runs too fast (README)\n[study]\n"
             "vary = hook.stiffness\nvalues = %s\nset = swimmer.shape=%c\nset = wall.enabled=1\n"
             "set = initial.hook=steady\nset = initial.height=1.0\nset = mesh.nodes=%d\nset = mesh.body_fraction=0.3\n"
             "set = time.dt=%g\nset = time.duration=%g\nset = run.checkpoint_every=120\n",
             name, shape, values, shape, fig_wall_nodes(quick), fig_wall_dt(quick), quick ? 0.05 : 60.0);
}

const double fig8_k_full[10] = {0.6, 0.65, 0.7, 0.8, 0.9, 1, 1.25, 1.5, 1.75, 2}, fig8_k_quick[1] = {1};

/* Over the last tau-bar of point i's run (one that ended without an orbit): the range of
 * h and psi and the least gap before the last 0.05 tau-bar (the contact itself; over the
 * whole run if it is shorter). */
static hs_status last_tau(const fig_ctx *c, const hs_study *s, int i, double *hmin, double *hmax, double *pmin,
                          double *pmax, double *gmin, hs_error *err)
{
    static const char *const names[4] = {"t", "h", "psi", "gap"};
    hs_csv t;
    hs_status st = fig_point_trajectory(c, s, i, names, 4, 0, &t, err);
    if (st) return st;
    *hmin = *pmin = *gmin = INFINITY;
    *hmax = *pmax = -INFINITY;
    double tend = t.rows ? t.v[4 * (t.rows - 1)] : 0;
    for (long r = 0; r < t.rows; r++) {
        const double *v = t.v + 4 * r;
        if (v[0] < tend - 1) continue;
        *hmin = fmin(*hmin, v[1]), *hmax = fmax(*hmax, v[1]);
        *pmin = fmin(*pmin, v[2]), *pmax = fmax(*pmax, v[2]);
        if (v[0] < tend - 0.05) *gmin = fmin(*gmin, v[3]);
    }
    if (isinf(*gmin)) /* a run shorter than that */
        for (long r = 0; r < t.rows; r++) *gmin = fmin(*gmin, t.v[4 * r + 3]);
    hs_csv_free(&t);
    return HS_OK;
}

/* The free swimmer's steady psi* of shape `shape` along k^H from 1 down to kmin and up to
 * kmax by step, at that many mesh nodes: read from OUT/NAME_free.csv when an earlier drawing
 * left it for the same sweep (its first line says which), else swept and saved there. */
static hs_status free_curve(fig_ctx *c, char shape, int nodes, double step, double kmin, double kmax,
                            fig_psi_curve *fp, hs_error *err)
{
    char sig[256], path[1200], line[256];
    snprintf(sig, sizeof sig, "# free-space psi*: shape %c, %d nodes, k^H from 1 to %.9g and %.9g by %.9g\n", shape,
             nodes, kmin, kmax, step);
    fig_path(c, "_free.csv", path, sizeof path);
    FILE *f = fopen(path, "r");
    if (f) {
        int ok = fgets(line, sizeof line, f) && !strcmp(line, sig) && fgets(line, sizeof line, f) &&
                 !strcmp(line, "k_H,psi_star\n");
        fp->n = 0;
        while (ok && fp->n < 64 && fgets(line, sizeof line, f)) {
            double k, psi;
            ok = sscanf(line, "%lf,%lf", &k, &psi) == 2 && isfinite(psi) && (fp->n == 0 || k > fp->k[fp->n - 1]);
            if (ok) fp->k[fp->n] = k, fp->psi[fp->n++] = psi;
        }
        fclose(f);
        if (ok && fp->n > 0) return HS_OK;
        *fp = (fig_psi_curve){0}; /* another sweep's, or damaged: sweep again */
    }
    fig_progress(c, 0.85, "free-space steady states");
    char shape_set[32], mesh[32];
    snprintf(shape_set, sizeof shape_set, "swimmer.shape=%c", shape);
    snprintf(mesh, sizeof mesh, "mesh.nodes=%d", nodes);
    const char *sets[2] = {shape_set, mesh};
    hs_sweep_spec down = {.sets = sets, .n_sets = 2, .key = "hook.stiffness", .start = 1, .stop = fmin(1, kmin), .step = -step};
    hs_sweep_spec up = {.sets = sets, .n_sets = 2, .key = "hook.stiffness", .start = 1 + step, .stop = kmax, .step = step};
    hs_status st = hs_sweep_steady(&down, fig_psi_keep, fp, err);
    if (!st && kmax >= 1 + step) st = hs_sweep_steady(&up, fig_psi_keep, fp, err);
    char *text = NULL;
    size_t len = 0;
    FILE *m = st ? NULL : open_memstream(&text, &len);
    if (st || !m) return st ? st : hs_error_set(err, HS_ENOMEM, "%s: out of memory", c->name);
    fputs(sig, m);
    fputs("k_H,psi_star\n", m);
    for (int i = 0; i < fp->n; i++) fprintf(m, "%.9g,%.17g\n", fp->k[i], fp->psi[i]);
    fclose(m);
    st = fig_write_text(c, "_free.csv", text, err);
    free(text);
    return st;
}

/* The near-wall study of shape `shape` at the stiffnesses ks, and its figure. */
static hs_status near_wall(fig_ctx *c, char shape, const double *ks, int nk, double h_paper, const char *paper,
                           hs_error *err)
{
    int quick = c->o->quick;
    char ini[2048];
    fig_wall_study_ini(c->name, quick, shape, ks, nk, ini, sizeof ini);
    hs_study s;
    hs_status st = fig_run_study(c, c->name, ini, NULL, 0, &s, err);
    if (st) return st;

    /* the free swimmer's psi* along k^H (the thick curve) */
    fig_psi_curve fp = {0};
    double kmin = ks[0], kmax = ks[0];
    for (int i = 1; i < nk; i++) kmin = fmin(kmin, ks[i]), kmax = fmax(kmax, ks[i]);
    if ((st = free_curve(c, shape, quick ? 200 : 550, quick ? 0.5 : 0.05, kmin, kmax, &fp, err))) return st;

    /* accumulating points: the statistics of their orbit; the others (collided, escaped,
     * undecided): over their last tau-bar, drawn apart (the paper draws only orbits) */
    double k[MAX_K], pmin[MAX_K], pmax[MAX_K], hmin[MAX_K], hmax[MAX_K], gmin[MAX_K];
    double lpmin[MAX_K], lpmax[MAX_K], lhmin[MAX_K], lhmax[MAX_K], lgmin[MAX_K];
    hs_plot_ref refs_a[MAX_K + 1], refs_b[MAX_K + 1];
    int nra = 0, nrb = 0;
    char outcomes[1024] = "", *csv = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&csv, &len);
    if (!f) return hs_error_set(err, HS_ENOMEM, "%s: out of memory", c->name);
    fprintf(f, "k_H,outcome,h_min,h_max,h_mean,psi_min,psi_max,gap_min,orbit_radius,t_end,last_tau_h_min,"
               "last_tau_h_max,last_tau_psi_min,last_tau_psi_max,last_tau_gap_min\n");
    static char labels[MAX_K][32];
    int done = 0;
    char prev_oc[32] = "";
    for (int i = 0; i < s.n && i < MAX_K; i++) {
        hs_point_status ps = hs_study_point_status(&s, i);
        const char *oc = ps.outcome[0] ? ps.outcome : hs_point_state_name(ps.state);
        k[i] = s.values[i];
        if (ps.state != HS_POINT_DONE) { /* drawn --partial: nothing yet, no dashed line */
            ps.h_min = ps.h_max = ps.h_mean = ps.psi_min = ps.psi_max = ps.gap_min = ps.orbit_radius = NAN;
            oc = hs_point_state_name(ps.state);
        } else {
            done++;
        }
        lpmin[i] = lpmax[i] = lhmin[i] = lhmax[i] = lgmin[i] = NAN;
        if (ps.state == HS_POINT_DONE && strcmp(oc, "accumulating")) {
            if ((st = last_tau(c, &s, i, &lhmin[i], &lhmax[i], &lpmin[i], &lpmax[i], &lgmin[i], err))) break;
            ps.h_min = ps.h_max = ps.psi_min = ps.psi_max = ps.gap_min = NAN; /* no orbit */
        }
        pmin[i] = ps.psi_min, pmax[i] = ps.psi_max, hmin[i] = ps.h_min, hmax[i] = ps.h_max, gmin[i] = ps.gap_min;
        fprintf(f, "%g,%s,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g\n", k[i], oc, ps.h_min,
                ps.h_max, ps.h_mean, ps.psi_min, ps.psi_max, ps.gap_min, ps.orbit_radius, ps.t_end, lhmin[i], lhmax[i],
                lpmin[i], lpmax[i], lgmin[i]);
        snprintf(outcomes + strlen(outcomes), sizeof outcomes - strlen(outcomes), "%s%g %s (t %.3g)", i ? ", " : "",
                 k[i], oc, ps.t_end);
        if (ps.state == HS_POINT_DONE && strcmp(oc, "accumulating")) { /* dashed verticals: no orbit there */
            /* a run of equal outcomes is labelled once, at its start */
            snprintf(labels[nra], sizeof labels[nra], "%s", strcmp(prev_oc, oc) ? oc : "");
            refs_a[nra] = (hs_plot_ref){k[i], 1, labels[nra]};
            nra++;
            refs_b[nrb++] = (hs_plot_ref){k[i], 1, ""};
        }
        snprintf(prev_oc, sizeof prev_oc, "%s", oc);
    }
    fclose(f);
    if (st) {
        free(csv);
        return st;
    }
    st = fig_write_text(c, ".csv", csv, err);
    free(csv);
    if (!st)
        st = fig_write_point_scene(c, &s, 0, "_point0.ini", "the study's point 0; the others differ in hook.stiffness",
                                   err);
    if (st) return st;
    refs_b[nrb++] = (hs_plot_ref){h_paper, 0, shape == 'A' ? "h*/ā ≈ 0.94 (rigid)" : "h*/ā ≈ 0.92 (rigid)"};
    int n = s.n < MAX_K ? s.n : MAX_K;
    hs_plot_series sa[5] = {{fp.k, fp.psi, fp.n, "ψ* (free space)", HS_PLOT_LINE, 6, 0},
                            {k, pmin, n, "ψ min (orbit)", HS_PLOT_LINE_POINTS, 0, 0},
                            {k, pmax, n, "ψ max (orbit)", HS_PLOT_LINE_POINTS, 1, 0},
                            {k, lpmin, n, "ψ min, last τ̄ (no orbit)", HS_PLOT_POINTS, 5, 0},
                            {k, lpmax, n, "ψ max, last τ̄ (no orbit)", HS_PLOT_POINTS, 3, 0}};
    hs_plot_series sb[6] = {{k, hmin, n, "h min (orbit)", HS_PLOT_LINE_POINTS, 0, 0},
                            {k, hmax, n, "h max (orbit)", HS_PLOT_LINE_POINTS, 1, 0},
                            {k, gmin, n, "least gap (orbit)", HS_PLOT_POINTS, 2, 0},
                            {k, lhmin, n, "h min, last τ̄", HS_PLOT_POINTS, 5, 0},
                            {k, lhmax, n, "h max, last τ̄", HS_PLOT_POINTS, 3, 0},
                            {k, lgmin, n, "least gap, last τ̄", HS_PLOT_POINTS, 4, 0}};
    /* both panels over the whole sweep and a little beyond (the end points whole),
     * whatever has been computed (--partial), and tall enough that the legend sits above
     * the data */
    double pad = 0.03 * (kmax - kmin);
    double x0 = kmin < kmax ? kmin - pad : NAN, x1 = kmin < kmax ? kmax + pad : NAN, ya = 0, yb = h_paper;
    for (int j = 0; j < fp.n; j++) ya = fmax(ya, fp.psi[j]);
    for (int j = 0; j < n; j++) {
        const double va[4] = {pmin[j], pmax[j], lpmin[j], lpmax[j]}, vb[4] = {hmin[j], hmax[j], lhmin[j], lhmax[j]};
        for (int q = 0; q < 4; q++) {
            if (isfinite(va[q])) ya = fmax(ya, va[q]);
            if (isfinite(vb[q])) yb = fmax(yb, vb[q]);
        }
    }
    hs_plot_panel p[2] = {{"k#uH#d", "ψ (rad)", "(a)", sa, 5, refs_a, nra, x0, x1, 0, 1.7 * ya, HS_LEGEND_TOP_LEFT},
                          {"k#uH#d", "h, gap (ā)", "(b)", sb, 6, refs_b, nrb, x0, x1, 0, 1.8 * yb, HS_LEGEND_TOP_LEFT}};
    char svg[1100];
    fig_path(c, ".svg", svg, sizeof svg);
    hs_plot_opts po = {.width = 1200, .height = 500, .cols = 2, .svg_path = svg};
    if ((st = hs_plot_write(c->r->png, p, 2, &po, err))) return st;
    snprintf(c->r->summary, sizeof c->r->summary, "shape %c above the wall%s, k^H: %s; paper: %s", shape,
             done < s.n ? " (partial: not every point done)" : "", outcomes, paper);
    return HS_OK;
}

hs_status hs_fig8(fig_ctx *c, hs_error *err)
{
    const char *paper = "accumulation for 0.65 <= k^H <= 2, collision at 0.6";
    return c->o->quick ? near_wall(c, 'A', fig8_k_quick, 1, 0.94, paper, err)
                       : near_wall(c, 'A', fig8_k_full, 10, 0.94, paper, err);
}

hs_status hs_fig9(fig_ctx *c, hs_error *err)
{
    static const double full[] = {0.9, 0.975, 1, 1.25, 1.5, 2, 2.25, 2.5}, quick[] = {1};
    const char *paper = "accumulation only for about 1 < k^H < 2.5, escape at k^H <= 0.975 and >= 2.5";
    return c->o->quick ? near_wall(c, 'B', quick, 1, 0.92, paper, err) : near_wall(c, 'B', full, 8, 0.92, paper, err);
}

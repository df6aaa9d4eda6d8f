/* fig_steady.c - the figures of steady hook states: Fig. 5 (against k^H, shapes A and B)
 * and Fig. 6 (against the hook length). */
#include "figure_impl.h"

#include "hookswim/sweep.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_POINTS = 256 };

typedef struct curve {
    double k[MAX_POINTS], psi[MAX_POINTS], Lambda[MAX_POINTS], U[MAX_POINTS], UR[MAX_POINTS], ratio[MAX_POINTS];
    int conv[MAX_POINTS], nodes;
    int n;
    hs_scene scene; /* the first point's resolved scene */
} curve;

typedef struct collect {
    curve *c;
    fig_ctx *ctx;
    double done, share; /* progress: fraction done before this sweep, this sweep's share */
    const char *label;
} collect;

static int on_point(const hs_sweep_point *p, void *user)
{
    collect *cl = user;
    curve *c = cl->c;
    if (c->n == 0) c->scene = *p->scene;
    if (c->n < MAX_POINTS) {
        int i = c->n++;
        c->k[i] = p->value;
        c->psi[i] = p->steady.psi_star;
        c->Lambda[i] = p->steady.Lambda;
        c->U[i] = p->steady.U_star;
        c->UR[i] = p->U_R;
        c->ratio[i] = p->steady.U_star / p->U_R;
        c->conv[i] = p->steady.converged;
        c->nodes = p->nodes;
    }
    fig_progress(cl->ctx, cl->done + cl->share * (p->index + 1) / p->count, "%s: %g: psi* = %.4f, Lambda = %.3g",
                 cl->label, p->value, p->steady.psi_star, p->steady.Lambda);
    return 0;
}

/* Sorts the curve's points by k (the sweeps go down and up from 1); drops unconverged ones. */
static void sort_curve(curve *c)
{
    int m = 0;
    for (int i = 0; i < c->n; i++) {
        if (!c->conv[i]) continue;
        c->k[m] = c->k[i], c->psi[m] = c->psi[i], c->Lambda[m] = c->Lambda[i], c->U[m] = c->U[i];
        c->UR[m] = c->UR[i], c->ratio[m] = c->ratio[i], c->conv[m] = 1;
        m++;
    }
    c->n = m;
    for (int i = 1; i < c->n; i++)
        for (int j = i; j > 0 && c->k[j] < c->k[j - 1]; j--) {
            double *cols[6] = {c->k, c->psi, c->Lambda, c->U, c->UR, c->ratio};
            for (int q = 0; q < 6; q++) {
                double t = cols[q][j];
                cols[q][j] = cols[q][j - 1];
                cols[q][j - 1] = t;
            }
        }
    /* the sweeps down and up both hold k = 1: keep one */
    int w = 0;
    for (int i = 0; i < c->n; i++) {
        if (w && fabs(c->k[i] - c->k[w - 1]) < 1e-9) continue;
        double *cols[6] = {c->k, c->psi, c->Lambda, c->U, c->UR, c->ratio};
        for (int q = 0; q < 6; q++) cols[q][w] = cols[q][i];
        w++;
    }
    c->n = w;
}

static hs_status sweep_into(fig_ctx *ctx, const char *const *sets, int n_sets, const char *key, double a, double b,
                            double step, curve *c, double done, double share, const char *label, hs_error *err)
{
    hs_sweep_spec sp = {.sets = sets, .n_sets = n_sets, .key = key, .start = a, .stop = b, .step = step};
    collect cl = {c, ctx, done, share, label};
    return hs_sweep_steady(&sp, on_point, &cl, err);
}

/* The k^H where Lambda changes sign from + (soft) to - (stiffer), interpolated; NAN if none. */
static double sign_change(const curve *c)
{
    for (int i = 0; i + 1 < c->n; i++)
        if (c->Lambda[i] > 0 && c->Lambda[i + 1] <= 0)
            return c->k[i] + (c->k[i + 1] - c->k[i]) * c->Lambda[i] / (c->Lambda[i] - c->Lambda[i + 1]);
    return NAN;
}

/* The steepest rise of psi* between neighbours above k^H = 1.2 (the onset of the wobble):
 * the midpoint of that interval; NAN without points there. */
static double wobble_onset(const curve *c)
{
    double best = -INFINITY, at = NAN;
    for (int i = 0; i + 1 < c->n; i++) {
        if (c->k[i] < 1.2) continue;
        double slope = (c->psi[i + 1] - c->psi[i]) / (c->k[i + 1] - c->k[i]);
        if (slope > best) best = slope, at = 0.5 * (c->k[i] + c->k[i + 1]);
    }
    return at;
}

static double at_k(const curve *c, const double *v, double k)
{
    for (int i = 0; i < c->n; i++)
        if (fabs(c->k[i] - k) < 1e-9) return v[i];
    return NAN;
}

hs_status hs_fig5(fig_ctx *ctx, hs_error *err)
{
    int quick = ctx->o->quick;
    static curve cv[2]; /* large: not on the stack */
    const char *shapes[2] = {"A", "B"};
    char mesh[64];
    snprintf(mesh, sizeof mesh, "mesh.nodes=%d", quick ? 300 : 550);
    double lo = quick ? 0.4 : 0.3, hi = quick ? 1.6 : 3.0, down = quick ? 0.3 : 0.05, up = quick ? 0.3 : 0.05;
    hs_status st = HS_OK;
    for (int s = 0; s < 2 && !st; s++) {
        memset(&cv[s], 0, sizeof cv[s]);
        char shape[32];
        snprintf(shape, sizeof shape, "swimmer.shape=%s", shapes[s]);
        const char *sets[2] = {shape, mesh};
        char label[16];
        snprintf(label, sizeof label, "shape %s", shapes[s]);
        st = sweep_into(ctx, sets, 2, "hook.stiffness", 1.0, lo, -down, &cv[s], 0.5 * s, 0.2, label, err);
        if (!st) st = sweep_into(ctx, sets, 2, "hook.stiffness", 1.0, hi, up, &cv[s], 0.5 * s + 0.2, 0.3, label, err);
        sort_curve(&cv[s]);
        if (!st && cv[s].n < 2) st = hs_error_set(err, HS_EFAIL, "fig5: shape %s: fewer than 2 converged points", shapes[s]);
    }
    if (st) return st;

    /* the numbers drawn */
    char *csv = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&csv, &len);
    if (!f) return hs_error_set(err, HS_ENOMEM, "fig5: out of memory");
    fprintf(f, "shape,k_H,psi_star,Lambda,U_star,U_R,U_star_over_U_R\n");
    for (int s = 0; s < 2; s++)
        for (int i = 0; i < cv[s].n; i++)
            fprintf(f, "%s,%.6g,%.10g,%.10g,%.10g,%.10g,%.10g\n", shapes[s], cv[s].k[i], cv[s].psi[i],
                    cv[s].Lambda[i], cv[s].U[i], cv[s].UR[i], cv[s].ratio[i]);
    fclose(f);
    if (!st) st = fig_write_text(ctx, ".csv", csv, err);
    free(csv);
    for (int s = 0; s < 2 && !st; s++) {
        char suffix[16], note[200];
        snprintf(suffix, sizeof suffix, "_%s.ini", shapes[s]);
        snprintf(note, sizeof note, "fig5, shape %s: this scene with hook.stiffness swept %g..%g (fig5.csv)",
                 shapes[s], lo, hi);
        st = fig_write_scene(ctx, suffix, &cv[s].scene, note, err);
    }
    if (st) return st;

    /* (a) psi*, (b) Lambda, (c) U* over U_R; shape A solid, B dashed */
    hs_plot_series sa[2], sb[2], sc[2];
    for (int s = 0; s < 2; s++) {
        const char *lab = s ? "shape B" : "shape A";
        hs_plot_style style = cv[s].n < 8 ? HS_PLOT_LINE_POINTS : HS_PLOT_LINE;
        sa[s] = (hs_plot_series){cv[s].k, cv[s].psi, cv[s].n, lab, style, s, s, NULL};
        sb[s] = (hs_plot_series){cv[s].k, cv[s].Lambda, cv[s].n, lab, style, s, s, NULL};
        sc[s] = (hs_plot_series){cv[s].k, cv[s].ratio, cv[s].n, lab, style, s, s, NULL};
    }
    hs_plot_ref ra[1] = {{0.13, 0, "0.13 (paper)"}};
    hs_plot_ref rb[3] = {{0, 0, ""}, {0.5, 1, "0.5"}, {2.0, 1, "2"}};
    hs_plot_ref rc[1] = {{1.0, 0, "U#dR#u"}};
    hs_plot_panel p[3] = {
        {"k#uH#d", "ψ* (rad)", "(a)", sa, 2, ra, 1, NAN, NAN, NAN, NAN, HS_LEGEND_TOP_LEFT, NULL, 0, 0},
        {"k#uH#d", "Λ (1/τ̄)", "(b)", sb, 2, rb, 3, NAN, NAN, NAN, NAN, HS_LEGEND_BOTTOM_RIGHT, NULL, 0, 0},
        {"k#uH#d", "U*/U#dR#u", "(c)", sc, 2, rc, 1, NAN, NAN, NAN, NAN, HS_LEGEND_BOTTOM_RIGHT, NULL, 0, 0}};
    char svg[1100];
    fig_path(ctx, ".svg", svg, sizeof svg);
    hs_plot_opts po = {.width = 1500, .height = 520, .cols = 3, .svg_path = svg};
    if ((st = hs_plot_write(ctx->r->png, p, 3, &po, err))) return st;

    double kA = sign_change(&cv[0]), kB = sign_change(&cv[1]);
    snprintf(ctx->r->summary, sizeof ctx->r->summary,
             "psi* at k^H = 1: %.4f (A), %.4f (B) (paper: ~0.13 for A); Lambda = 0 at k^H = %.3g (A), %.3g (B) "
             "(paper ~0.5); steepest rise of psi* (wobble) at k^H ~ %.3g (A), %.3g (B) (paper ~2); "
             "U*/U_R at k^H = 1: %.3f (A) (paper: near 1); %d nodes",
             at_k(&cv[0], cv[0].psi, 1.0), at_k(&cv[1], cv[1].psi, 1.0), kA, kB, wobble_onset(&cv[0]),
             wobble_onset(&cv[1]), at_k(&cv[0], cv[0].ratio, 1.0), cv[0].nodes);
    return HS_OK;
}

hs_status hs_fig6(fig_ctx *ctx, hs_error *err)
{
    int quick = ctx->o->quick;
    static curve c;
    memset(&c, 0, sizeof c);
    char mesh[64];
    snprintf(mesh, sizeof mesh, "mesh.nodes=%d", quick ? 300 : 550);
    const char *sets[1] = {mesh};
    double a = quick ? 0.2 : 0.1, b = quick ? 1.0 : 1.4, step = quick ? 0.4 : 0.05;
    hs_status st = sweep_into(ctx, sets, 1, "hook.length", a, b, step, &c, 0, 1, "shape A", err);
    if (st) return st;
    sort_curve(&c);
    double psi0 = at_k(&c, c.psi, 0.2), U0 = at_k(&c, c.U, 0.2);
    if (!isfinite(psi0) || !isfinite(U0)) return hs_error_set(err, HS_EFAIL, "fig6: no converged point at L^H = 0.2");
    static double rp[MAX_POINTS], ru[MAX_POINTS];
    double dpsi = 0, dU = 0;
    for (int i = 0; i < c.n; i++) {
        rp[i] = c.psi[i] / psi0;
        ru[i] = c.U[i] / U0;
        dpsi = fmax(dpsi, fabs(rp[i] - 1));
        dU = fmax(dU, fabs(ru[i] - 1));
    }
    char *csv = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&csv, &len);
    if (!f) return hs_error_set(err, HS_ENOMEM, "fig6: out of memory");
    fprintf(f, "hook.length,psi_star,U_star,psi_star_over_psi0,U_star_over_U0\n");
    for (int i = 0; i < c.n; i++)
        fprintf(f, "%.6g,%.10g,%.10g,%.10g,%.10g\n", c.k[i], c.psi[i], c.U[i], rp[i], ru[i]);
    fclose(f);
    st = fig_write_text(ctx, ".csv", csv, err);
    free(csv);
    if (!st) st = fig_write_scene(ctx, "_A.ini", &c.scene, "fig6: this scene with hook.length swept (fig6.csv)", err);
    if (st) return st;
    hs_plot_series s[2] = {{c.k, rp, c.n, "ψ*/ψ#d0#u", HS_PLOT_LINE_POINTS, 0, 0, NULL},
                           {c.k, ru, c.n, "U*/U#d0#u", HS_PLOT_LINE_POINTS, 1, 1, NULL}};
    hs_plot_ref r[3] = {{1.1, 0, "±10 % (paper)"}, {0.9, 0, ""}, {0.2, 1, "shape A"}};
    hs_plot_panel p = {"L#uH#d/ā", "relative to L#uH#d = 0.2 ā", NULL, s, 2, r, 3, NAN, NAN, NAN, NAN,
                       HS_LEGEND_BOTTOM_LEFT, NULL, 0, 0};
    char svg[1100];
    fig_path(ctx, ".svg", svg, sizeof svg);
    hs_plot_opts po = {.width = 1000, .height = 700, .svg_path = svg};
    if ((st = hs_plot_write(ctx->r->png, &p, 1, &po, err))) return st;
    snprintf(ctx->r->summary, sizeof ctx->r->summary,
             "L^H = %.3g..%.3g abar at k^H = 1: psi* within %.1f %% and U* within %.1f %% of L^H = 0.2 "
             "(paper: both within 10 %%); psi0 = %.4f, U0 = %.4f; %d nodes",
             c.k[0], c.k[c.n - 1], 100 * dpsi, 100 * dU, psi0, U0, c.nodes);
    return HS_OK;
}

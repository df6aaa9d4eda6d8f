/* fig_outcome.c - the map of near-wall outcomes (issue 19): for shapes A and B, each k^H
 * of the paper's range against the start (the free steady hook at h0 = 1, 1.25, 1.5, 2 abar,
 * body level, and a continuation: each k^H from the settled state of its neighbour,
 * outward from k^H = 1 for shape A and 2 for B), every run to its verdict or to 120
 * tau-bar.  One study a row (OUT/outcome-map_S_ROW.study), the map drawn as categorical
 * cells (plot.h: hs_plot_cells), the accumulating ones coloured by their mean height, the
 * paper's ranges marked above; OUT/outcome-map.csv has every point's verdict and
 * statistics. */
#include "figure_impl.h"

#include "hookswim/study.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_COLS = 12, MAX_ROWS = 6 };

/* The paper's range of k^H with the points where it reports a change (0.65, 0.975, 2, 2.5). */
static const double K_FULL[] = {0.6, 0.65, 0.8, 0.975, 1, 1.25, 1.5, 2, 2.5}, K_QUICK[] = {0.8, 1, 1.25};
static const double H_FULL[] = {1, 1.25, 1.5, 2}, H_QUICK[] = {1};

/* The map's mesh and steps are the near-wall figures' (fig_wall_sets).  A coarser mesh is
 * not a first pass worth having: at 300 nodes k^H = 1's near miss comes to 0.027 abar of
 * the wall where 548 and 800 nodes agree on 0.069 (scenes/README.md). */
static double map_duration(int quick) { return quick ? 0.05 : 120; }

/* Where a continued row starts.  Shape A: k^H = 1, as the paper's wording has it.  Shape B:
 * k^H = 2, because from the level start at 1 abar every stiffness of B up to 1.5 collides
 * within 2-4 tau-bar, leaving no orbit to continue, and 2 is the first that passes its
 * first approach (scenes/README.md); its row runs outward from there. */
static double continued_head(int quick, char shape) { return !quick && shape == 'B' ? 2 : 1; }

/* values in the order a continuation outward from the one nearest head takes them: each
 * then continues from its nearest earlier neighbour (study.h, continue = nearest). */
static void outward(const double *k, int n, double head, double *out)
{
    int c = 0;
    for (int i = 1; i < n; i++)
        if (fabs(k[i] - head) < fabs(k[c] - head)) c = i;
    int lo = c - 1, hi = c + 1, m = 0;
    out[m++] = k[c];
    while (lo >= 0 || hi < n) { /* alternately down and up, each side in its order */
        if (lo >= 0) out[m++] = k[lo--];
        if (hi < n) out[m++] = k[hi++];
    }
}

static void row_ini(int quick, char shape, double h0, int continued, const double *k, int nk, char *buf, size_t n)
{
    char values[512] = "", sets[256], how[96];
    double order[MAX_COLS];
    fig_wall_sets(quick, shape, sets, sizeof sets);
    if (continued) outward(k, nk, continued_head(quick, shape), order);
    snprintf(how, sizeof how, "each k^H from its neighbour's final state, outward from k^H = %g",
             continued_head(quick, shape));
    for (int i = 0; i < nk; i++)
        snprintf(values + strlen(values), sizeof values - strlen(values), "%s%g", i ? ", " : "",
                 continued ? order[i] : k[i]);
    snprintf(buf, n,
             "; outcome-map: shape %c above the wall, %s, to a verdict or t = %g.\n[study]\n"
             "vary = hook.stiffness\nvalues = %s\n%s"
             "set = swimmer.shape=%c\nset = wall.enabled=1\nset = initial.hook=steady\nset = initial.height=%g\n"
             "%sset = time.duration=%g\nset = run.checkpoint_every=120\n",
             shape, continued ? how : "from the free steady hook, body level", map_duration(quick), values,
             continued ? "continue = nearest\n" : "", shape, h0, sets, map_duration(quick));
}

void fig_map_continued_study(int quick, char shape, char *stem, size_t ns, char *ini, size_t n)
{
    snprintf(stem, ns, "outcome-map_%c_continued", shape);
    row_ini(quick, shape, 1.0, 1, quick ? K_QUICK : K_FULL, quick ? 3 : 9, ini, n);
}

enum { CAT_COLLIDED, CAT_ESCAPED, CAT_UNDECIDED, CAT_ACCUMULATING, N_CATS };

static int category(const char *outcome)
{
    if (!strcmp(outcome, "collided")) return CAT_COLLIDED;
    if (!strcmp(outcome, "escaped")) return CAT_ESCAPED;
    if (!strcmp(outcome, "accumulating")) return CAT_ACCUMULATING;
    return CAT_UNDECIDED;
}

typedef struct shape_map {
    int cat[MAX_ROWS * MAX_COLS];
    double value[MAX_ROWS * MAX_COLS];
    int counts[N_CATS];
    int unsourced; /* continued points with no settled neighbour: the same run as from h0 = 1 */
} shape_map;

/* Runs (or, --partial, reads) the rows of one shape, fills its cells and its CSV lines. */
static hs_status shape_rows(fig_ctx *c, char shape, const double *k, int nk, const double *h0, int nh, int row0,
                            int n_rows_all, shape_map *m, FILE *csv, hs_error *err)
{
    const int quick = c->o->quick;
    for (int r = 0; r <= nh; r++) {
        const int continued = r == nh;
        char ini[2048], stem[64];
        if (continued) {
            fig_map_continued_study(quick, shape, stem, sizeof stem, ini, sizeof ini);
        } else {
            row_ini(quick, shape, h0[r], 0, k, nk, ini, sizeof ini);
            snprintf(stem, sizeof stem, "outcome-map_%c_h%g", shape, h0[r]);
        }
        fig_progress(c, (double)(row0 + r) / n_rows_all, "shape %c, %s", shape, stem + strlen("outcome-map_A_"));
        hs_study s;
        hs_status st = fig_run_study(c, stem, ini, NULL, 0, &s, err);
        char suffix[64];
        snprintf(suffix, sizeof suffix, "%s.ini", stem + strlen("outcome-map"));
        if (!st)
            st = fig_write_point_scene(c, &s, 0, suffix, "the row's study point 0 (scene of its start); the others "
                                       "differ in hook.stiffness (continued: in initial.*, see the study's points/)", err);
        if (st) return st;
        for (int i = 0; i < s.n; i++) {
            int col = 0;
            while (col < nk && fabs(k[col] - s.values[i]) > 1e-12) col++;
            if (col == nk) continue;
            hs_point_status ps = hs_study_point_status(&s, i);
            const int cell = r * nk + col;
            m->cat[cell] = -1; /* not done (a map drawn --partial) */
            m->value[cell] = NAN;
            if (ps.state == HS_POINT_DONE) {
                m->cat[cell] = category(ps.outcome);
                /* written in the cell: an orbit's mean height; when a run collided or
                 * escaped; and for one undecided at the end, its last 100 turns' mean height */
                m->value[cell] = m->cat[cell] == CAT_ACCUMULATING || m->cat[cell] == CAT_UNDECIDED ? ps.h_mean
                                                                                                   : ps.t_end;
                m->counts[m->cat[cell]]++;
            }
            int from = -1;
            if (hs_study_source(&s, i, &from) && continued && i > 0 && from < 0) m->unsourced++;
            char fk[32] = "";
            if (continued && from >= 0) snprintf(fk, sizeof fk, "%g", s.values[from]);
            char start[32] = "continued";
            if (!continued) snprintf(start, sizeof start, "%g", h0[r]);
            fprintf(csv, "%c,%s,%g,%s,%s,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%s\n", shape, start, s.values[i], hs_point_state_name(ps.state), ps.outcome,
                    ps.t_end, ps.h_mean, ps.h_min, ps.h_max, ps.psi_min, ps.psi_max, ps.gap_min, ps.orbit_radius, fk);
        }
    }
    return HS_OK;
}

hs_status hs_fig_outcome_map(fig_ctx *c, hs_error *err)
{
    const int quick = c->o->quick;
    const double *k = quick ? K_QUICK : K_FULL, *h0 = quick ? H_QUICK : H_FULL;
    const int nk = quick ? 3 : 9, nh = quick ? 1 : 4;
    char *csv = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&csv, &len);
    if (!f) return hs_error_set(err, HS_ENOMEM, "%s: out of memory", c->name);
    fprintf(f, "shape,start_h0,k_H,state,outcome,t_end,h_mean,h_min,h_max,psi_min,psi_max,gap_min,orbit_radius,"
               "continued_from_k_H\n");
    static shape_map maps[2];
    memset(maps, 0, sizeof maps);
    hs_status st = HS_OK;
    for (int sh = 0; sh < 2 && !st; sh++)
        st = shape_rows(c, sh ? 'B' : 'A', k, nk, h0, nh, sh * (nh + 1), 2 * (nh + 1), &maps[sh], f, err);
    fclose(f);
    if (!st) st = fig_write_text(c, ".csv", csv, err);
    free(csv);
    if (st) return st;

    static char xt[MAX_COLS][16], yt[MAX_ROWS][16];
    const char *xtick[MAX_COLS], *ytick[MAX_ROWS];
    for (int i = 0; i < nk; i++) snprintf(xt[i], sizeof xt[i], "%g", k[i]), xtick[i] = xt[i];
    for (int r = 0; r < nh; r++) snprintf(yt[r], sizeof yt[r], "%g", h0[r]), ytick[r] = yt[r];
    snprintf(yt[nh], sizeof yt[nh], "cont.");
    ytick[nh] = yt[nh];
    const hs_plot_category cats[N_CATS] = {{"collided at t (τ̄)", 1, "C"},
                                           {"escaped at t (τ̄)", 0, "E"},
                                           {"undecided: last h̄ (ā)", 7, "?"},
                                           {"accumulating: h̄ (ā)", -1, NULL}};
    const hs_plot_span span_a[1] = {{0.65, 2, "paper: accumulates, 0.65 ≲ k#uH#d ≲ 2"}};
    const hs_plot_span span_b[3] = {{1, 2.5, "paper: accumulates, 1 < k#uH#d < 2.5"},
                                    {0.5, 0.975, "paper: escapes"},
                                    {2.5, 3, "escapes"}};
    char ylabel[64];
    snprintf(ylabel, sizeof ylabel, "start height h#d0#u (ā)");
    /* one colour scale for both shapes, so that a colour is one height in either panel */
    double vlo = INFINITY, vhi = -INFINITY;
    for (int sh = 0; sh < 2; sh++)
        for (int i = 0; i < nk * (nh + 1); i++)
            if (maps[sh].cat[i] == CAT_ACCUMULATING && isfinite(maps[sh].value[i]))
                vlo = fmin(vlo, maps[sh].value[i]), vhi = fmax(vhi, maps[sh].value[i]);
    if (!(vhi - vlo >= 0.02)) { /* one height, or none: a scale 0.1 abar wide about it (or about 1) */
        const double mid = isfinite(vlo) ? 0.5 * (vlo + vhi) : 1;
        vlo = mid - 0.05, vhi = mid + 0.05;
    }
    hs_plot_cells pm[2] = {
        {"k#uH#d", ylabel, "(a) shape A", nk, nh + 1, k, xtick, ytick, maps[0].cat, maps[0].value, cats, N_CATS,
         vlo, vhi, "h̄ (ā)", span_a, 1},
        {"k#uH#d", ylabel, "(b) shape B", nk, nh + 1, k, xtick, ytick, maps[1].cat, maps[1].value, cats, N_CATS,
         vlo, vhi, "h̄ (ā)", span_b, 3},
    };
    char svg[1100];
    fig_path(c, ".svg", svg, sizeof svg);
    hs_plot_opts po = {.width = 1000, .height = 1300, .cols = 1, .svg_path = svg};
    if ((st = hs_plot_cells_write(c->r->png, pm, 2, &po, err))) return st;
    char sum[2][240];
    for (int sh = 0; sh < 2; sh++) {
        const int *n = maps[sh].counts;
        snprintf(sum[sh], sizeof sum[sh], "shape %c: %d collided, %d escaped, %d undecided, %d accumulating (%d "
                 "continued without a settled neighbour, so as from h0 = 1)", sh ? 'B' : 'A', n[CAT_COLLIDED],
                 n[CAT_ESCAPED], n[CAT_UNDECIDED], n[CAT_ACCUMULATING], maps[sh].unsourced);
    }
    snprintf(c->r->summary, sizeof c->r->summary, "%d nodes, %s at dt = %g (A) and %g (B), to a verdict or %g "
             "tau-bar: %s; %s; paper: A accumulates for 0.65 <= k^H <= 2, B for 1 < k^H < 2.5", fig_wall_nodes(quick),
             quick ? "bdf2" : "bdf3",
             fig_wall_dt(quick, 'A'), fig_wall_dt(quick, 'B'), map_duration(quick), sum[0], sum[1]);
    return HS_OK;
}

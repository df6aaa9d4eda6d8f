/* fig_wall.c - Figs. 8 and 9: near-wall swimming after the transient against k^H, shapes
 * A and B: a study of runs above the wall (each ends by itself: collided, escaped,
 * accumulating) and the statistics of their last periods (summary.json's near_wall). */
#include "figure_impl.h"

#include "hookswim/run_dir.h"
#include "hookswim/study.h"
#include "hookswim/sweep.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_K = 32 };

void fig_wall_sets(int quick, char shape, char *buf, size_t n)
{
    snprintf(buf, n, "set = mesh.nodes=%d\nset = mesh.body_fraction=0.3\n%sset = time.dt=%g\n", fig_wall_nodes(quick),
             fig_wall_scheme(quick), fig_wall_dt(quick, shape));
}

void fig_wall_study_ini(const char *name, int quick, char shape, const double *ks, int nk, char *buf, size_t n)
{
    char values[512] = "", sets[256];
    for (int i = 0; i < nk; i++)
        snprintf(values + strlen(values), sizeof values - strlen(values), "%s%g", i ? ", " : "", ks[i]);
    fig_wall_sets(quick, shape, sets, sizeof sets);
    snprintf(buf, n,
             "; %s: shape %c above the wall from its free steady hook at h = 1, to a verdict.\n"
             "; bdf3 at dt = %g: BDF2 at 0.005 brought the swimmer to the wall too soon (scenes/README.md)\n[study]\n"
             "vary = hook.stiffness\nvalues = %s\nset = swimmer.shape=%c\nset = wall.enabled=1\n"
             "set = initial.hook=steady\nset = initial.height=1.0\n%sset = time.duration=%g\nset = run.checkpoint_every=120\n",
             name, shape, fig_wall_dt(quick, shape), values, shape, sets, quick ? 0.05 : 60.0);
}

const double fig8_k_full[10] = {0.6, 0.65, 0.7, 0.8, 0.9, 1, 1.25, 1.5, 1.75, 2}, fig8_k_quick[1] = {1};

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

/* One point of the figure: its verdict, the statistics of its orbit (accumulating), or,
 * without one, its ranges over the last tau-bar. */
typedef struct wall_row {
    double k;
    char outcome[32];
    double h_min, h_max, h_mean, psi_min, psi_max, gap_min, orbit_radius, t_end;
    double l_hmin, l_hmax, l_pmin, l_pmax, l_gmin; /* last tau-bar (no orbit) */
} wall_row;

/* The runs of equal verdicts other than accumulating among consecutive points, each a
 * labelled range reaching a third of the way to its neighbours (the paper's dashed
 * ranges). */
static int verdict_spans(const wall_row *r, int n, hs_plot_span *sp)
{
    int ns = 0;
    for (int i = 0; i < n && ns < HS_PLOT_MAX_SPANS;) {
        int j = i;
        while (j + 1 < n && !strcmp(r[j + 1].outcome, r[i].outcome)) j++;
        if (strcmp(r[i].outcome, "accumulating") && (!strcmp(r[i].outcome, "collided") ||
            !strcmp(r[i].outcome, "escaped") || !strcmp(r[i].outcome, "undecided"))) {
            double lo = i > 0 ? (r[i].k - r[i - 1].k) / 3 : j > i ? (r[i + 1].k - r[i].k) / 3 : 0.05;
            double hi = j + 1 < n ? (r[j + 1].k - r[j].k) / 3 : j > i ? (r[j].k - r[j - 1].k) / 3 : 0.05;
            sp[ns++] = (hs_plot_span){r[i].k - lo, r[j].k + hi, r[i].outcome};
        }
        i = j + 1;
    }
    return ns;
}

/* The figure of rows r (increasing k), as the paper draws Figs. 8 and 9: (a) psi, (b) h,
 * the orbits' minimum and maximum as curves with dots over the accumulating points, the
 * least gap as crosses, the ranges of the other verdicts as labelled dashed bars, the
 * points without an orbit as rings (their ranges over the last tau-bar); the free
 * swimmer's psi* (a) and the rigid hook's height (b) for reference. */
static hs_status draw_wall(fig_ctx *c, const wall_row *r, int n, const fig_psi_curve *fp, double h_paper,
                           char shape, hs_error *err)
{
    static double k[MAX_K], pmin[MAX_K], pmax[MAX_K], hmin[MAX_K], hmax[MAX_K], gmin[MAX_K];
    static double k2[2 * MAX_K], lp[2 * MAX_K], lh[2 * MAX_K];
    double kmin = INFINITY, kmax = -INFINITY;
    for (int i = 0; i < n; i++) {
        const int orbit = !strcmp(r[i].outcome, "accumulating");
        k[i] = k2[2 * i] = k2[2 * i + 1] = r[i].k;
        kmin = fmin(kmin, r[i].k), kmax = fmax(kmax, r[i].k);
        pmin[i] = orbit ? r[i].psi_min : NAN, pmax[i] = orbit ? r[i].psi_max : NAN;
        hmin[i] = orbit ? r[i].h_min : NAN, hmax[i] = orbit ? r[i].h_max : NAN, gmin[i] = orbit ? r[i].gap_min : NAN;
        lp[2 * i] = orbit ? NAN : r[i].l_pmin, lp[2 * i + 1] = orbit ? NAN : r[i].l_pmax;
        lh[2 * i] = orbit ? NAN : r[i].l_hmin, lh[2 * i + 1] = orbit ? NAN : r[i].l_hmax;
    }
    hs_plot_span spans[HS_PLOT_MAX_SPANS];
    int ns = verdict_spans(r, n, spans);
    const hs_plot_series sa[4] = {
        {fp->k, fp->psi, fp->n, "ψ* (free space)", HS_PLOT_LINE, 6, 0, NULL},
        {k, pmin, n, "ψ min (orbit)", HS_PLOT_LINE_POINTS, 0, 0, NULL},
        {k, pmax, n, "ψ max (orbit)", HS_PLOT_LINE_POINTS, 1, 0, NULL},
        {k2, lp, 2 * n, "no orbit: ψ range over the last τ̄", HS_PLOT_POINTS, 6, 0, "○"}};
    const hs_plot_series sb[4] = {
        {k, hmin, n, "h min (orbit)", HS_PLOT_LINE_POINTS, 0, 0, NULL},
        {k, hmax, n, "h max (orbit)", HS_PLOT_LINE_POINTS, 1, 0, NULL},
        {k, gmin, n, "least gap (orbit)", HS_PLOT_POINTS, 2, 0, "×"},
        {k2, lh, 2 * n, "no orbit: h range over the last τ̄", HS_PLOT_POINTS, 6, 0, "○"}};
    const hs_plot_ref rb[1] = {{h_paper, 0, shape == 'A' ? "h*/ā ≈ 0.94 (rigid)" : "h*/ā ≈ 0.92 (rigid)"}};
    /* both panels over the whole sweep and a little beyond (the end points whole), from 0
     * up: the plot leaves the verdicts' bars and the legend room above the data */
    double pad = kmin < kmax ? 0.04 * (kmax - kmin) : 0.1;
    double x0 = isfinite(kmin) ? kmin - pad : NAN, x1 = isfinite(kmax) ? kmax + pad : NAN;
    hs_plot_panel p[2] = {
        {"k#uH#d", "ψ (rad)", "(a)", sa, 4, NULL, 0, x0, x1, 0, NAN, HS_LEGEND_TOP_LEFT, spans, ns, 0},
        {"k#uH#d", "h, gap (ā)", "(b)", sb, 4, rb, 1, x0, x1, 0, NAN, HS_LEGEND_TOP_LEFT, spans, ns, 0}};
    char svg[1100];
    fig_path(c, ".svg", svg, sizeof svg);
    hs_plot_opts po = {.width = 1200, .height = 500, .cols = 2, .svg_path = svg};
    return hs_plot_write(c->r->png, p, 2, &po, err);
}

/* The rows and the free-space curve an earlier drawing left in OUT/NAME.csv and
 * OUT/NAME_free.csv (hs_figure_opts.redraw). */
static hs_status read_drawn(fig_ctx *c, wall_row *rows, int *n, fig_psi_curve *fp, hs_error *err)
{
    char path[1200], line[1024];
    fig_path(c, ".csv", path, sizeof path);
    FILE *f = fopen(path, "r");
    if (!f) return hs_error_set(err, HS_EINPUT, "--redraw: %s: %s (draw the figure once first)", path, strerror(errno));
    *n = 0;
    int ln = 1, bad = !fgets(line, sizeof line, f) || strncmp(line, "k_H,outcome,h_min,", 18);
    while (!bad && *n < MAX_K && fgets(line, sizeof line, f)) {
        wall_row *r = &rows[*n];
        ln++;
        char *comma = strchr(line, ',');
        char *rest = comma ? strchr(comma + 1, ',') : NULL;
        bad = !rest || rest - comma - 1 >= (long)sizeof r->outcome;
        if (bad) break;
        snprintf(r->outcome, sizeof r->outcome, "%.*s", (int)(rest - comma - 1), comma + 1);
        double *v[13] = {&r->h_min, &r->h_max, &r->h_mean, &r->psi_min, &r->psi_max, &r->gap_min, &r->orbit_radius,
                         &r->t_end, &r->l_hmin, &r->l_hmax, &r->l_pmin, &r->l_pmax, &r->l_gmin};
        char *p = rest + 1, *end;
        r->k = strtod(line, &end);
        bad = end != comma || (*n > 0 && !(r->k > rows[*n - 1].k));
        for (int k = 0; k < 13 && !bad; k++) {
            *v[k] = strtod(p, &end);
            bad = end == p || (k < 12 ? *end != ',' : (*end != '\n' && *end));
            p = end + 1;
        }
        if (!bad) (*n)++;
    }
    fclose(f);
    if (bad || *n == 0) return hs_error_set(err, HS_EINPUT, "--redraw: %s:%d: not a row of this figure's CSV", path, ln);
    fig_path(c, "_free.csv", path, sizeof path);
    f = fopen(path, "r");
    fp->n = 0;
    int ok = f && fgets(line, sizeof line, f) && fgets(line, sizeof line, f) && !strcmp(line, "k_H,psi_star\n");
    while (ok && fp->n < 64 && fgets(line, sizeof line, f)) { /* rows of k_H increasing */
        double k, psi;
        ok = sscanf(line, "%lf,%lf", &k, &psi) == 2 && (fp->n == 0 || k > fp->k[fp->n - 1]);
        if (ok) {
            fp->k[fp->n] = k;
            fp->psi[fp->n] = psi;
            fp->n++;
        }
    }
    if (f) fclose(f);
    if (!ok || fp->n == 0)
        return hs_error_set(err, HS_EINPUT, "--redraw: %s: missing or damaged (the free-space psi* the figure draws)",
                            path);
    return HS_OK;
}

/* The figure of the near-wall study OUT/STEM.study (study.ini := ini) of shape `shape`,
 * its points drawn in increasing k^H whatever order the study runs them in. */
static hs_status near_wall(fig_ctx *c, char shape, const char *stem, const char *ini, double h_paper,
                           const char *paper, hs_error *err)
{
    const int quick = c->o->quick;
    if (c->o->redraw) {
        static wall_row rows[MAX_K];
        fig_psi_curve fp = {0};
        int n = 0;
        hs_status st = read_drawn(c, rows, &n, &fp, err);
        if (!st) st = draw_wall(c, rows, n, &fp, h_paper, shape, err);
        if (!st)
            snprintf(c->r->summary, sizeof c->r->summary, "shape %c above the wall: redrawn from %s.csv (%d points); "
                     "paper: %s", shape, c->name, n, paper);
        return st;
    }
    hs_study s;
    hs_status st = fig_run_study(c, stem, ini, NULL, 0, &s, err);
    if (st) return st;
    if (s.n < 1) return hs_error_set(err, HS_EINPUT, "figure %s: the study %s has no points", c->name, stem);
    int n = s.n < MAX_K ? s.n : MAX_K, order[MAX_K];
    for (int i = 0; i < n; i++) { /* the points by increasing k^H */
        int j = i;
        for (; j > 0 && s.values[order[j - 1]] > s.values[i]; j--) order[j] = order[j - 1];
        order[j] = i;
    }

    /* the free swimmer's psi* along k^H (the thick curve) */
    fig_psi_curve fp = {0};
    const double kmin = s.values[order[0]], kmax = s.values[order[n - 1]];
    if ((st = free_curve(c, shape, quick ? 200 : 550, quick ? 0.5 : 0.05, kmin, kmax, &fp, err))) return st;

    /* accumulating points: the statistics of their orbit; the others (collided, escaped,
     * undecided): over their last tau-bar, drawn apart (the paper draws only orbits) */
    static wall_row rows[MAX_K];
    char outcomes[1024] = "", *csv = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&csv, &len);
    if (!f) return hs_error_set(err, HS_ENOMEM, "%s: out of memory", c->name);
    fprintf(f, "k_H,outcome,h_min,h_max,h_mean,psi_min,psi_max,gap_min,orbit_radius,t_end,last_tau_h_min,"
               "last_tau_h_max,last_tau_psi_min,last_tau_psi_max,last_tau_gap_min\n");
    int done = 0;
    for (int j = 0; j < n; j++) {
        const int i = order[j];
        hs_point_status ps = hs_study_point_status(&s, i);
        wall_row *r = &rows[j];
        snprintf(r->outcome, sizeof r->outcome, "%s", ps.outcome[0] ? ps.outcome : hs_point_state_name(ps.state));
        r->k = s.values[i];
        if (ps.state != HS_POINT_DONE) { /* drawn --partial: nothing yet */
            ps.h_min = ps.h_max = ps.h_mean = ps.psi_min = ps.psi_max = ps.gap_min = ps.orbit_radius = NAN;
            snprintf(r->outcome, sizeof r->outcome, "%s", hs_point_state_name(ps.state));
        } else {
            done++;
        }
        r->l_pmin = r->l_pmax = r->l_hmin = r->l_hmax = r->l_gmin = NAN;
        if (ps.state == HS_POINT_DONE && strcmp(r->outcome, "accumulating")) {
            const double *lt = ps.last_tau;
            if (isnan(lt[4])) { /* a run of an earlier version, without them in its summary */
                char dir[1100], path[1200];
                hs_study_point_dir(&s, i, dir, sizeof dir);
                snprintf(path, sizeof path, "%s/trajectory.csv", dir);
                if ((st = hs_run_last_tau(path, ps.last_tau, err))) break;
            }
            r->l_hmin = lt[0], r->l_hmax = lt[1], r->l_pmin = lt[2], r->l_pmax = lt[3], r->l_gmin = lt[4];
            ps.h_min = ps.h_max = ps.psi_min = ps.psi_max = ps.gap_min = NAN; /* no orbit */
        }
        r->h_min = ps.h_min, r->h_max = ps.h_max, r->h_mean = ps.h_mean, r->psi_min = ps.psi_min;
        r->psi_max = ps.psi_max, r->gap_min = ps.gap_min, r->orbit_radius = ps.orbit_radius, r->t_end = ps.t_end;
        fprintf(f, "%g,%s,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g\n", r->k, r->outcome,
                r->h_min, r->h_max, r->h_mean, r->psi_min, r->psi_max, r->gap_min, r->orbit_radius, r->t_end,
                r->l_hmin, r->l_hmax, r->l_pmin, r->l_pmax, r->l_gmin);
        snprintf(outcomes + strlen(outcomes), sizeof outcomes - strlen(outcomes), "%s%g %s (t %.3g)", j ? ", " : "",
                 r->k, r->outcome, r->t_end);
    }
    fclose(f);
    if (st) {
        free(csv);
        return st;
    }
    st = fig_write_text(c, ".csv", csv, err);
    free(csv);
    if (!st)
        st = fig_write_point_scene(c, &s, 0, "_point0.ini", s.cont == HS_CONTINUE_NONE ?
                                   "the study's point 0; the others differ in hook.stiffness" :
                                   "the study's point 0; the others differ in hook.stiffness and, continued, in "
                                   "initial.* (see the study's points/)", err);
    if (!st) st = draw_wall(c, rows, n, &fp, h_paper, shape, err);
    if (st) return st;
    snprintf(c->r->summary, sizeof c->r->summary, "shape %c above the wall%s, k^H: %s; paper: %s", shape,
             done < s.n ? " (partial: not every point done)" : "", outcomes, paper);
    return HS_OK;
}

static const char PAPER_A[] = "accumulation for 0.65 <= k^H <= 2, collision at 0.6",
                  PAPER_B[] = "accumulation only for about 1 < k^H < 2.5, escape at k^H <= 0.975 and >= 2.5";

hs_status hs_fig8(fig_ctx *c, hs_error *err)
{
    const int quick = c->o->quick;
    char ini[2048];
    fig_wall_study_ini(c->name, quick, 'A', quick ? fig8_k_quick : fig8_k_full, quick ? 1 : 10, ini, sizeof ini);
    return near_wall(c, 'A', c->name, ini, 0.94, PAPER_A, err);
}

hs_status hs_fig9(fig_ctx *c, hs_error *err)
{
    static const double full[] = {0.9, 0.975, 1, 1.25, 1.5, 2, 2.25, 2.5}, quick[] = {1};
    char ini[2048];
    fig_wall_study_ini(c->name, c->o->quick, 'B', c->o->quick ? quick : full, c->o->quick ? 1 : 8, ini, sizeof ini);
    return near_wall(c, 'B', c->name, ini, 0.92, PAPER_B, err);
}

/* Figs. 8 and 9 as the paper's wording has them run ("decreasing the relative hook
 * stiffness from the intermediate value k^H = 1"): the outcome map's continued row, each
 * k^H started from its neighbour's settled orbit, the same study as the map's. */
static hs_status near_wall_continued(fig_ctx *c, char shape, double h_paper, const char *paper, hs_error *err)
{
    char stem[64], ini[2048];
    fig_map_continued_study(c->o->quick, shape, stem, sizeof stem, ini, sizeof ini);
    return near_wall(c, shape, stem, ini, h_paper, paper, err);
}

hs_status hs_fig8_continued(fig_ctx *c, hs_error *err) { return near_wall_continued(c, 'A', 0.94, PAPER_A, err); }
hs_status hs_fig9_continued(fig_ctx *c, hs_error *err) { return near_wall_continued(c, 'B', 0.92, PAPER_B, err); }

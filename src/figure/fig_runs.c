/* fig_runs.c - the figures made of time-stepped runs, each a study in OUT/NAME.study
 * (resumable: an interrupted figure continues where it stopped): Fig. 3 (free-space
 * transients of psi) and Fig. 7 (h and psi of the k^H = 1 swimmer above the wall). */
#include "figure_impl.h"

#include "hookswim/csv.h"
#include "hookswim/study.h"
#include "hookswim/sweep.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Column k of t as a fresh array. */
static double *column(const hs_csv *t, int k)
{
    double *v = malloc(sizeof(double) * (size_t)(t->rows ? t->rows : 1));
    if (v)
        for (long i = 0; i < t->rows; i++) v[i] = t->v[(size_t)t->ncols * i + k];
    return v;
}

/* min and max of y over t >= t0 */
static void range_after(const double *t, const double *y, long n, double t0, double *lo, double *hi)
{
    *lo = INFINITY, *hi = -INFINITY;
    for (long i = 0; i < n; i++)
        if (t[i] >= t0 && isfinite(y[i])) *lo = fmin(*lo, y[i]), *hi = fmax(*hi, y[i]);
}

void fig3_study_ini(int quick, char *buf, size_t n)
{
    snprintf(buf, n,
             "; fig3 (and fig4): psi from the straight hook, shape A, unbounded fluid\n"
             "; dt = 0.00125: the soft hook's relaxation from straight is not converged at the scenes' 0.01\n"
             "; (k^H = 0.5, 300 nodes: psi at t = 1 is 0.399, 0.549, 0.652, 0.665, 0.667 at dt = 0.01 ...\n"
             "; 0.000625; src/figure/README.md)\n[study]\n"
             "vary = hook.stiffness\nvalues = 0.5, 0.6, 1\nset = mesh.nodes=%d\nset = initial.hook=straight\n"
             "set = time.dt=%g\nset = time.duration=%g\nset = run.checkpoint_every=%d\n",
             quick ? 200 : 300, quick ? 0.01 : 0.00125, quick ? 0.05 : 4.0, quick ? 60 : 480);
}

hs_status hs_fig3(fig_ctx *c, hs_error *err)
{
    int quick = c->o->quick;
    const double ks[3] = {0.5, 0.6, 1.0};
    const char *mesh = quick ? "mesh.nodes=200" : "mesh.nodes=300";
    char ini[1024];
    fig3_study_ini(quick, ini, sizeof ini);
    hs_study s;
    hs_status st = fig_run_study(c, "fig3", ini, NULL, 0, &s, err);
    if (st) return st;
    /* the steady angles (dashed lines): k^H = 1, 0.9, ..., 0.5 continued */
    fig_progress(c, 0.8, "steady states for the dashed lines");
    fig_psi_curve sa = {0};
    const char *sets[1] = {mesh};
    hs_sweep_spec sp = {.sets = sets, .n_sets = 1, .key = "hook.stiffness", .start = 1, .stop = 0.5, .step = -0.1};
    if ((st = hs_sweep_steady(&sp, fig_psi_keep, &sa, err))) return st;

    hs_csv tr[3] = {{0}};
    double *t[3] = {0}, *psi[3] = {0}, ref[3][2], lo[3], hi[3];
    const char *names[2] = {"t", "psi"};
    for (int i = 0; i < 3 && !st; i++) {
        if ((st = fig_point_trajectory(c, &s, i, names, 2, 0, &tr[i], err))) break;
        t[i] = column(&tr[i], 0);
        psi[i] = column(&tr[i], 1);
        if (!t[i] || !psi[i]) st = hs_error_set(err, HS_ENOMEM, "fig3: out of memory");
    }
    char *csv = NULL;
    size_t len = 0;
    FILE *f = st ? NULL : open_memstream(&csv, &len);
    if (!st && !f) st = hs_error_set(err, HS_ENOMEM, "fig3: out of memory");
    if (f) {
        fprintf(f, "k_H,t,psi,psi_star\n");
        for (int i = 0; i < 3; i++)
            for (long r = 0; r < tr[i].rows; r++)
                fprintf(f, "%g,%.10g,%.10g,%.10g\n", ks[i], t[i][r], psi[i][r], fig_psi_at(&sa, ks[i]));
        fclose(f);
        st = fig_write_text(c, ".csv", csv, err);
    }
    free(csv);
    for (int i = 0; i < 3 && !st; i++) {
        char suffix[32], note[128];
        snprintf(suffix, sizeof suffix, "_kH%g.ini", ks[i]);
        snprintf(note, sizeof note, "fig3 (%c): point %d of %s.study", 'a' + i, i, c->name);
        st = fig_write_point_scene(c, &s, i, suffix, note, err);
    }
    if (!st) {
        hs_plot_series ser[3];
        hs_plot_ref refs[3][1];
        hs_plot_panel p[3];
        static const char *titles[3] = {"(a) k#uH#d = 0.5", "(b) k#uH#d = 0.6", "(c) k#uH#d = 1"};
        for (int i = 0; i < 3; i++) {
            double t_end = t[i][tr[i].rows - 1];
            range_after(t[i], psi[i], tr[i].rows, fmax(0, t_end - 1), &lo[i], &hi[i]);
            ref[i][0] = fig_psi_at(&sa, ks[i]);
            ser[i] = (hs_plot_series){t[i], psi[i], (int)tr[i].rows, NULL, HS_PLOT_LINE, 0, 0, NULL};
            refs[i][0] = (hs_plot_ref){ref[i][0], 0, "ψ*"};
            p[i] = (hs_plot_panel){"t (τ̄)", "ψ (rad)", titles[i], &ser[i], 1, refs[i], 1, 0, NAN, 0, NAN,
                                   HS_LEGEND_NONE, NULL, 0, 0};
        }
        char svg[1100];
        fig_path(c, ".svg", svg, sizeof svg);
        hs_plot_opts po = {.width = 1500, .height = 480, .cols = 3, .svg_path = svg};
        st = hs_plot_write(c->r->png, p, 3, &po, err);
        if (!st)
            snprintf(c->r->summary, sizeof c->r->summary,
                     "from the straight hook (psi(0) = %.2f), %s; psi over the last tau: k^H = 0.5: %.3f-%.3f "
                     "(psi* %.4f), 0.6: %.3f-%.3f (psi* %.4f), 1: %.3f-%.3f (psi* %.4f); paper: 0.5 grows (unstable), "
                     "0.6 and 1 settle on psi*",
                     psi[0][0], mesh, lo[0], hi[0], ref[0][0], lo[1], hi[1], ref[1][0], lo[2], hi[2], ref[2][0]);
    }
    for (int i = 0; i < 3; i++) {
        free(t[i]);
        free(psi[i]);
        hs_csv_free(&tr[i]);
    }
    return st;
}

hs_status hs_fig7(fig_ctx *c, hs_error *err)
{
    int quick = c->o->quick;
    char ini[2048];
    const double k1[1] = {1};
    fig_wall_study_ini("fig7", quick, 'A', k1, 1, ini, sizeof ini); /* as fig8's points */
    hs_study s;
    hs_status st = fig_run_study(c, "fig7", ini, NULL, 0, &s, err);
    if (st) return st;
    hs_csv tr = {0};
    const char *names[3] = {"t", "h", "psi"};
    if ((st = fig_point_trajectory(c, &s, 0, names, 3, 0, &tr, err))) return st;
    double *t = column(&tr, 0), *h = column(&tr, 1), *psi = column(&tr, 2);
    hs_point_status ps = hs_study_point_status(&s, 0);
    if (!t || !h || !psi) st = hs_error_set(err, HS_ENOMEM, "fig7: out of memory");
    char *csv = NULL;
    size_t len = 0;
    FILE *f = st ? NULL : open_memstream(&csv, &len);
    if (f) {
        fprintf(f, "t,h,psi\n");
        for (long r = 0; r < tr.rows; r++) fprintf(f, "%.10g,%.10g,%.10g\n", t[r], h[r], psi[r]);
        fclose(f);
        st = fig_write_text(c, ".csv", csv, err);
    }
    free(csv);
    if (!st) st = fig_write_point_scene(c, &s, 0, "_kH1.ini", "fig7: point 0 of fig7.study", err);
    if (!st) {
        hs_plot_series sh = {t, h, (int)tr.rows, NULL, HS_PLOT_LINE, 0, 0, NULL};
        hs_plot_series sp = {t, psi, (int)tr.rows, NULL, HS_PLOT_LINE, 1, 0, NULL};
        hs_plot_ref rh = {0.94, 0, "h*/ā ≈ 0.94 (rigid hook, paper)"}, rp = {0.13, 0, "ψ* ≈ 0.13 (free space)"};
        hs_plot_panel p[2] = {{"t (τ̄)", "h (ā)", "(a)", &sh, 1, &rh, 1, 0, NAN, NAN, NAN, HS_LEGEND_NONE, NULL, 0, 0},
                              {"t (τ̄)", "ψ (rad)", "(b)", &sp, 1, &rp, 1, 0, NAN, NAN, NAN, HS_LEGEND_NONE, NULL, 0, 0}};
        char svg[1100];
        fig_path(c, ".svg", svg, sizeof svg);
        hs_plot_opts po = {.width = 1200, .height = 480, .cols = 2, .svg_path = svg};
        st = hs_plot_write(c->r->png, p, 2, &po, err);
    }
    if (!st) {
        double t_end = t[tr.rows - 1], hl, hh, pl, ph;
        range_after(t, h, tr.rows, fmax(0, t_end - 1), &hl, &hh);
        range_after(t, psi, tr.rows, fmax(0, t_end - 1), &pl, &ph);
        snprintf(c->r->summary, sizeof c->r->summary,
                 "k^H = 1 above the wall from h = 1: %s at t = %.3g tau; over its last tau h %.3f-%.3f, psi %.3f-%.3f "
                 "(paper: accumulation, h near the rigid model's 0.94, psi near 0.13); %d nodes, dt = %g tau",
                 ps.outcome[0] ? ps.outcome : "no verdict", t_end, hl, hh, pl, ph, fig_wall_nodes(quick),
                 fig_wall_dt(quick, 'A'));
    }
    free(t);
    free(h);
    free(psi);
    hs_csv_free(&tr);
    return st;
}

/* Plots (plot.h): a two-panel figure of fixed data drawn to PNG and SVG, the PNG the size
 * asked and matching the reference tests/regress/plot_fixed.png under the image
 * comparator; bad panels and an unwritable place are refused, leaving no file.
 * `test_plot REFDIR --update` rewrites the reference after an intended change. */
#include "hookswim/imgdiff.h"
#include "hookswim/plot.h"
#include "hookswim/png.h"
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

enum { N = 200 };

int main(int argc, char **argv)
{
    const char *refdir = argc > 1 ? argv[1] : "../../tests/regress";
    int update = argc > 2 && !strcmp(argv[2], "--update");
    static double t[N], a[N], b[N], k[12], p[12], q[12];
    for (int i = 0; i < N; i++) {
        t[i] = 4.0 * i / (N - 1);
        a[i] = 0.13 + 0.1 * exp(-t[i]) * cos(30 * t[i]);
        b[i] = i == 120 ? NAN : 0.94 - 0.05 * exp(-2 * t[i]) * sin(25 * t[i]); /* a gap in the line */
    }
    for (int i = 0; i < 12; i++) {
        k[i] = 0.4 + 0.2 * i;
        p[i] = 0.05 + 0.1 * k[i] * k[i] / (1 + 0.2 * k[i] * k[i]);
        q[i] = 0.04 * (0.5 - k[i]) * (k[i] + 1);
    }
    hs_plot_series s1[2] = {{.x = t, .y = a, .n = N, .label = "ψ", .colour = -1},
                            {.x = t, .y = b, .n = N, .label = "h (ā)", .colour = -1, .dashed = 1}};
    hs_plot_series s2[2] = {{.x = k, .y = p, .n = 12, .label = "ψ*", .style = HS_PLOT_LINE_POINTS, .colour = 0},
                            {.x = k, .y = q, .n = 12, .label = "Λ/10", .style = HS_PLOT_POINTS, .colour = 1}};
    hs_plot_ref r1[2] = {{0.13, 0, "ψ* ≈ 0.13"}, {0.94, 0, "h*/ā ≈ 0.94"}};
    hs_plot_ref r2[1] = {{0.5, 1, "k#uH#d ≈ 0.5"}};
    hs_plot_panel panels[2] = {
        {.xlabel = "t (τ̄)", .ylabel = "", .title = "(a)", .series = s1, .n_series = 2, .refs = r1, .n_refs = 2,
         .xmin = 0, .xmax = 4, .ymin = NAN, .ymax = NAN, .legend = HS_LEGEND_BOTTOM_RIGHT},
        {.xlabel = "k#uH#d", .ylabel = "", .title = "(b)", .series = s2, .n_series = 2, .refs = r2, .n_refs = 1,
         .xmin = NAN, .xmax = NAN, .ymin = NAN, .ymax = NAN, .legend = HS_LEGEND_TOP_LEFT}};
    hs_plot_opts o = {.width = 1000, .height = 420, .cols = 2, .svg_path = "plot_fixed.svg"};
    hs_error err = {0};
    hs_status st = hs_plot_write("plot_fixed.png", panels, 2, &o, &err);
    hs_test(st == HS_OK, "two panels drawn%s%s", st ? ": " : "", st ? err.msg : "");
    uint8_t *px = NULL;
    int w = 0, h = 0, c = 0;
    if (!st) st = hs_png_read("plot_fixed.png", &px, &w, &h, &c, &err);
    hs_test(st == HS_OK && w == 1000 && h == 420, "plot_fixed.png reads back, %dx%d (1000x420)", w, h);
    free(px);
    FILE *f = fopen("plot_fixed.svg", "r");
    char head[64] = "";
    if (f) {
        size_t n = fread(head, 1, sizeof head - 1, f);
        head[n] = 0;
        fclose(f);
    }
    hs_test(strstr(head, "<?xml") || strstr(head, "<svg"), "plot_fixed.svg is an SVG file");

    char ref[4096];
    snprintf(ref, sizeof ref, "%s/plot_fixed.png", refdir);
    if (update) {
        hs_test(rename("plot_fixed.png", ref) == 0, "reference %s replaced", ref);
    } else {
        hs_imgdiff_result r;
        st = hs_imgdiff_files(ref, "plot_fixed.png", "plot_fixed.diff.png", NULL, &r, &err);
        hs_test(st == HS_OK && r.match, "matches %s: %ld pixels differ, %ld changed in place%s%s", ref,
                st ? 0 : r.differing, st ? 0 : r.changed, st ? ": " : "", st ? err.msg : "");
        if (!st && r.changed == 0) remove("plot_fixed.diff.png");
    }

    /* refusals */
    remove("plot_never.png");
    hs_plot_panel empty = panels[0];
    empty.n_series = 0;
    st = hs_plot_write("plot_never.png", &empty, 1, NULL, &err);
    hs_test(st == HS_EINPUT, "a panel without series is refused: %s", err.msg);
    double nan_y[3] = {NAN, NAN, NAN};
    hs_plot_series sn = {.x = t, .y = nan_y, .n = 3, .colour = -1};
    hs_plot_panel pn = panels[0];
    pn.series = &sn;
    pn.n_series = 1;
    st = hs_plot_write("plot_refs_only.png", &pn, 1, NULL, &err);
    hs_test(st == HS_OK, "a panel of no finite point but reference lines is drawn%s%s", st ? ": " : "", st ? err.msg : "");
    pn.n_refs = 0;
    st = hs_plot_write("plot_never.png", &pn, 1, NULL, &err);
    hs_test(st == HS_EINPUT, "a panel with nothing finite is refused: %s", err.msg);
    st = hs_plot_write("no_such_dir/plot.png", panels, 1, NULL, &err);
    hs_test(st == HS_EIO && strstr(err.msg, "no_such_dir"), "an unwritable place: %s", err.msg);
    struct stat sb;
    hs_test(stat("plot_never.png", &sb) != 0, "nothing written for refused plots");
    return hs_test_summary();
}

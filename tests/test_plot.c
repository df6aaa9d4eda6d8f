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

/* Whether box b (world coordinates, grown by pad of the axes' spans) covers a point of
 * the series as drawn: its markers, or its line sampled finely.  An independent check of
 * the plot module's own crossing count. */
static int covers(const hs_plot_box *b, const hs_plot_series *s, const hs_plot_layout *l, double pad)
{
    double px = pad * (l->xmax - l->xmin), py = pad * (l->ymax - l->ymin);
    for (int i = 0; i < s->n; i++) {
        int last = i + 1 >= s->n || s->style == HS_PLOT_POINTS;
        for (int k = 0; k <= (last ? 0 : 400); k++) {
            double f = k / 400.0, x = last ? s->x[i] : s->x[i] + f * (s->x[i + 1] - s->x[i]),
                   y = last ? s->y[i] : s->y[i] + f * (s->y[i + 1] - s->y[i]);
            if (!isfinite(x) || !isfinite(y) || (s->style == HS_PLOT_LINE && last)) continue;
            if (x >= b->x0 - px && x <= b->x1 + px && y >= b->y0 - py && y <= b->y1 + py) return 1;
        }
    }
    return 0;
}

/* Every legend and label box of panel p (drawn as l says) clear of every series, and the
 * labels inside the frame; returns how many boxes fail. */
static int layout_bad(const char *name, const hs_plot_panel *p, const hs_plot_layout *l)
{
    int bad = 0;
    for (int j = -1; j < l->n_labels; j++) {
        const hs_plot_box *b = j < 0 ? &l->legend_box : &l->label_box[j];
        if (j < 0 && l->legend == HS_LEGEND_NONE) continue;
        for (int i = 0; i < p->n_series; i++)
            if (covers(b, &p->series[i], l, 0.0)) {
                printf("  %s: the %s box [%g, %g] x [%g, %g] lies over series %d\n", name,
                       j < 0 ? "legend's" : p->refs[l->label_ref[j]].label, b->x0, b->x1, b->y0, b->y1, i + 1);
                bad++;
            }
        if (j >= 0 && !(b->x0 >= l->xmin && b->x1 <= l->xmax && b->y0 >= l->ymin && b->y1 <= l->ymax)) {
            printf("  %s: label '%s' [%g, %g] x [%g, %g] leaves the frame [%g, %g] x [%g, %g]\n", name,
                   p->refs[l->label_ref[j]].label, b->x0, b->x1, b->y0, b->y1, l->xmin, l->xmax, l->ymin, l->ymax);
            bad++;
        }
    }
    return bad;
}

/* Panels whose asked corner and a label's first place lie over the data (fig. 5's
 * defects): the layout moves them; and a panel full of data: the legend goes outside. */
static void layout_checks(void)
{
    static double k[5] = {0.4, 0.7, 1.0, 1.3, 1.6}, a[5] = {0.06, 0.09, 0.133, 0.187, 0.264},
                  b[5] = {0.036, 0.067, 0.099, 0.134, 0.177}, la[5] = {1, -1.7, -3.9, -6.3, -9.4},
                  lb[5] = {2.2, -1.8, -5.1, -8.5, -12.5}, ua[5] = {0.885, 0.854, 0.803, 0.726, 0.607},
                  ub[5] = {0.853, 0.822, 0.786, 0.738, 0.671};
    enum { M = 400 };
    static double t[M], w1[M], w2[M];
    for (int i = 0; i < M; i++) { /* two curves over the whole panel */
        t[i] = i / (M - 1.0);
        w1[i] = 0.5 + 0.48 * sin(40 * t[i]);
        w2[i] = 0.5 + 0.48 * cos(37 * t[i]);
    }
    hs_plot_series sa[2] = {{k, a, 5, "shape A", HS_PLOT_LINE_POINTS, 0, 0, NULL}, {k, b, 5, "shape B", HS_PLOT_LINE_POINTS, 1, 1, NULL}};
    hs_plot_series sb[2] = {{k, la, 5, "shape A", HS_PLOT_LINE_POINTS, 0, 0, NULL}, {k, lb, 5, "shape B", HS_PLOT_LINE_POINTS, 1, 1, NULL}};
    hs_plot_series sc[2] = {{k, ua, 5, "shape A", HS_PLOT_LINE_POINTS, 0, 0, NULL}, {k, ub, 5, "shape B", HS_PLOT_LINE_POINTS, 1, 1, NULL}};
    hs_plot_series sf[2] = {{t, w1, M, "sin", HS_PLOT_LINE, 0, 0, NULL}, {t, w2, M, "cos", HS_PLOT_LINE, 1, 1, NULL}};
    hs_plot_ref ra[1] = {{0.13, 0, "0.13 (paper)"}}, rb[3] = {{0, 0, ""}, {0.5, 1, "0.5"}, {2.0, 1, "2"}},
                rc[1] = {{1.0, 0, "U#dR#u"}};
    hs_plot_panel p[4] = {
        {"k#uH#d", "ψ* (rad)", "(a)", sa, 2, ra, 1, NAN, NAN, NAN, NAN, HS_LEGEND_TOP_RIGHT, NULL, 0, 0},
        {"k#uH#d", "Λ (1/τ̄)", "(b)", sb, 2, rb, 3, NAN, NAN, NAN, NAN, HS_LEGEND_BOTTOM_RIGHT, NULL, 0, 0},
        {"k#uH#d", "U*/U#dR#u", "(c)", sc, 2, rc, 1, NAN, NAN, NAN, NAN, HS_LEGEND_BOTTOM_RIGHT, NULL, 0, 0},
        {"t", "", "(d)", sf, 2, NULL, 0, 0, 1, 0, 1, HS_LEGEND_TOP_LEFT, NULL, 0, 0}};
    hs_plot_layout l[4];
    hs_plot_opts o = {.width = 1600, .height = 520, .cols = 4, .layout = l};
    hs_error err = {0};
    hs_status st = hs_plot_write("plot_layout.png", p, 4, &o, &err);
    hs_test(st == HS_OK, "four panels laid out%s%s", st ? ": " : "", st ? err.msg : "");
    if (st) return;
    for (int i = 0; i < 4; i++) {
        int bad = layout_bad(p[i].title, &p[i], &l[i]);
        hs_test(!bad && l[i].crossings == 0 && l[i].legend != HS_LEGEND_NONE,
                "%s: legend (at %d, asked %d) and %d labels over no curve or marker, labels inside the frame (%d "
                "boxes over data; %d crossings counted)",
                p[i].title, l[i].legend, p[i].legend, l[i].n_labels, bad, l[i].crossings);
    }
    hs_test(l[1].xmax == 1.6 && l[1].n_labels == 1, "(b): the x-axis ends with the data (%g), the line at 2 not drawn",
            l[1].xmax);
    for (int i = 0; i < 3; i++)
        hs_test(l[i].legend != p[i].legend, "%s: the corner asked (%d), on the data, was not taken", p[i].title,
                p[i].legend);
    hs_test(l[0].n_labels == 1 && l[0].label_box[0].x1 < 1.3, "(a): '0.13 (paper)' moved off the curves' crossing "
            "at its right end (x up to %g)", l[0].label_box[0].x1);
    hs_test(l[3].legend == HS_LEGEND_OUTSIDE && l[3].legend_box.x0 > l[3].xmax,
            "(d): data everywhere: the legend outside the frame, right of it (x from %g, the axis ends at %g)",
            l[3].legend_box.x0, l[3].xmax);
}

/* Spans: labelled dashed bars near the top of a panel; overlapping ones in separate rows;
 * the legend and the labels keep clear of them. */
static void span_checks(void)
{
    static double x[20], y[20];
    for (int i = 0; i < 20; i++) x[i] = 0.5 + 0.1 * i, y[i] = 0.3 + 0.02 * i;
    const hs_plot_series s[1] = {{x, y, 20, "data", HS_PLOT_LINE_POINTS, 0, 0, "×"}};
    const hs_plot_span sp[3] = {{0.6, 1.0, "collided"}, {0.9, 1.6, "undecided"}, {2.0, 2.3, "collided"}};
    const hs_plot_ref r[1] = {{0.35, 0, "a reference"}};
    hs_plot_panel p = {"k", "h", "(s)", s, 1, r, 1, NAN, NAN, 0, NAN, HS_LEGEND_TOP_RIGHT, sp, 3, 0};
    hs_plot_layout L;
    hs_plot_opts o = {.width = 700, .height = 500, .layout = &L};
    hs_error err = {0};
    hs_status st = hs_plot_write("plot_spans.png", &p, 1, &o, &err);
    hs_test(st == HS_OK && L.n_spans == 3, "three spans drawn (%d)%s%s", L.n_spans, st ? ": " : "", st ? err.msg : "");
    if (st) return;
    const hs_plot_box *a = &L.span_box[0], *b = &L.span_box[1], *c = &L.span_box[2];
    hs_test(b->y1 <= a->y0 || a->y1 <= b->y0, "overlapping spans in two rows (y %.3g-%.3g and %.3g-%.3g)", a->y0, a->y1,
            b->y0, b->y1);
    hs_test(fabs(c->y0 - a->y0) < 1e-9, "a span clear of the others stays in the first row");
    const hs_plot_box *g = &L.legend_box;
    int clear = 1;
    for (int k = 0; k < 3; k++) {
        const hs_plot_box *q = &L.span_box[k];
        clear &= !(g->x0 < q->x1 && q->x0 < g->x1 && g->y0 < q->y1 && q->y0 < g->y1);
    }
    hs_test(L.legend != HS_LEGEND_NONE && clear, "the legend (%.3g-%.3g, %.3g-%.3g) over no span", g->x0, g->x1, g->y0,
            g->y1);
    double ymax_data = y[19];
    hs_test(a->y0 > ymax_data && b->y0 > ymax_data, "the spans above the data (from y %.3g and %.3g; data up to %.3g)",
            a->y0, b->y0, ymax_data);

    /* verdicts alternating point by point (a study drawn in part): five spans in rows
     * and a long legend that fits neither beside them nor right of the frame (the frame
     * would keep a sliver): the y-axis gets the headroom for both above the data */
    const hs_plot_span sq[5] = {{0.55, 0.62, "collided"},  {0.63, 0.67, "undecided"}, {0.68, 0.73, "collided"},
                                {0.74, 0.8, "undecided"}, {1.9, 2.05, "collided"}};
    static double yv[20]; /* a zigzag over the whole width: no free place among the data */
    for (int i = 0; i < 20; i++) yv[i] = i % 2 ? 0.68 : 0.38;
    const hs_plot_series s2[1] = {{x, yv, 20, "no orbit: the range over the last period of the run",
                                   HS_PLOT_LINE_POINTS, 0, 0, "○"}};
    hs_plot_panel q = {"k", "h", "(q)", s2, 1, NULL, 0, NAN, NAN, NAN, NAN, HS_LEGEND_TOP_LEFT, sq, 5, 0};
    o.width = 600, o.height = 500;
    st = hs_plot_write("plot_spans.png", &q, 1, &o, &err);
    hs_test(st == HS_OK && L.n_spans == 5, "five spans drawn (%d)%s%s", L.n_spans, st ? ": " : "", st ? err.msg : "");
    if (st) return;
    double lowest = INFINITY;
    clear = 1;
    for (int k = 0; k < 5; k++) {
        const hs_plot_box *sb = &L.span_box[k];
        lowest = fmin(lowest, sb->y0);
        clear &= !(g->x0 < sb->x1 && sb->x0 < g->x1 && g->y0 < sb->y1 && sb->y0 < g->y1);
    }
    hs_test(lowest > ymax_data, "the rows of spans above the data (the lowest from y %.3g; data up to %.3g)", lowest,
            ymax_data);
    hs_test(L.legend != HS_LEGEND_OUTSIDE && L.legend != HS_LEGEND_NONE && L.crossings == 0 && clear,
            "the long legend inside (at %d), over no span or data (y %.3g-%.3g; the y-axis to %.3g)", L.legend, g->y0,
            g->y1, L.ymax);
}

/* Equal scales: a wide and a tall data set get axes of one ratio, the frame's (wider
 * than tall on a 1000 x 700 page), each covering its data; without them a wide set's
 * axes follow the data. */
static void equal_checks(void)
{
    static double x[40], y[40];
    double ratio[3];
    for (int k = 0; k < 3; k++) {
        double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
        for (int i = 0; i < 40; i++) {
            double a = 2 * M_PI * i / 39;
            x[i] = (k == 1 ? 0.1 : 3) * cos(a) + 5, y[i] = (k == 1 ? 1 : 0.1) * sin(a) - 2;
            lo[0] = fmin(lo[0], x[i]), hi[0] = fmax(hi[0], x[i]), lo[1] = fmin(lo[1], y[i]), hi[1] = fmax(hi[1], y[i]);
        }
        const hs_plot_series s = {.x = x, .y = y, .n = 40, .colour = -1};
        hs_plot_panel p = {.xlabel = "x", .ylabel = "y", .series = &s, .n_series = 1, .xmin = NAN, .xmax = NAN,
                           .ymin = NAN, .ymax = NAN, .equal_scales = k < 2};
        hs_plot_layout L;
        hs_plot_opts o = {.layout = &L};
        hs_error err = {0};
        hs_status st = hs_plot_write("plot_equal.png", &p, 1, &o, &err);
        hs_test(st == HS_OK && L.xmin <= lo[0] && L.xmax >= hi[0] && L.ymin <= lo[1] && L.ymax >= hi[1], "equal scales %d: the axes (%.3g..%.3g, %.3g..%.3g) cover the data%s%s", k,
                L.xmin, L.xmax, L.ymin, L.ymax, st ? ": " : "", st ? err.msg : "");
        ratio[k] = (L.xmax - L.xmin) / (L.ymax - L.ymin);
    }
    hs_test(fabs(ratio[0] / ratio[1] - 1) < 1e-6 && ratio[0] > 1 && ratio[0] < 1000 / 700. * 1.3,
            "equal scales: one ratio of the axes for wide and tall data (%.6g, %.6g), the frame's", ratio[0], ratio[1]);
    hs_test(ratio[2] > 20, "without equal scales the axes follow the data (ratio %.3g)", ratio[2]);
    remove("plot_equal.png");
    remove("plot_equal.svg");
}

/* The map of outcomes: each cell's colour where the layout puts it (read back from the
 * PNG), the shaded cells darker for larger values, and bad maps refused. */
static void map_checks(void)
{
    static const double kv[3] = {0.6, 1, 2};
    static const char *const xt[3] = {"0.6", "1", "2"}, *const yt[2] = {"1", "cont."};
    const hs_plot_category cats[3] = {{"collided", 1, "C"}, {"escaped", 0, "E"}, {"accumulating", -1, NULL}};
    int cat[6] = {0, 2, 1, 2, 2, -1};
    double val[6] = {NAN, 0.9, NAN, 1.0, 1.1, NAN};
    const hs_plot_span span[1] = {{0.65, 2, "paper"}};
    hs_plot_cells m = {"k#uH#d", "h#d0#u", "(a)", 3, 2, kv, xt, yt, cat, val, cats, 3, NAN, NAN, "h̄", span, 1};
    hs_plot_opts o = {.width = 800, .height = 600};
    hs_error err = {0};
    hs_status st = hs_plot_cells_write("plot_cells.png", &m, 1, &o, &err);
    hs_test(st == HS_OK, "a map drawn%s%s", st ? ": " : "", st ? err.msg : "");
    uint8_t *px = NULL;
    int w = 0, h = 0, c = 0;
    if (!st) st = hs_png_read("plot_cells.png", &px, &w, &h, &c, &err);
    if (st) return;
    /* cell (col, row) centred at the grid's viewport (0.17-0.80 across, 0.27 to 0.86 -
     * 0.065 per span up), sampled a third of a cell above its centre, clear of its text */
    double top = 0.86 - 0.065, lum[6];
    int rgb[6][3];
    for (int r = 0; r < 2; r++)
        for (int col = 0; col < 3; col++) {
            double fx = 0.17 + 0.63 * (col + 0.5) / 3, fy = 0.27 + (top - 0.27) * (r + 0.8) / 2;
            int x = (int)(fx * w), y = (int)((1 - fy) * h);
            const uint8_t *q = px + ((size_t)y * w + x) * c;
            for (int a = 0; a < 3; a++) rgb[3 * r + col][a] = q[a];
            lum[3 * r + col] = 0.2126 * q[0] + 0.7152 * q[1] + 0.0722 * q[2];
        }
    hs_test(abs(rgb[0][0] - 213) < 8 && abs(rgb[0][1] - 94) < 8 && abs(rgb[0][2]) < 8,
            "collided cell vermillion (%d, %d, %d)", rgb[0][0], rgb[0][1], rgb[0][2]);
    hs_test(abs(rgb[2][0]) < 8 && abs(rgb[2][1] - 114) < 8 && abs(rgb[2][2] - 178) < 8,
            "escaped cell blue (%d, %d, %d)", rgb[2][0], rgb[2][1], rgb[2][2]);
    hs_test(rgb[1][1] > rgb[1][0] && rgb[3][1] > rgb[3][0] && rgb[4][1] > rgb[4][0],
            "accumulating cells green (%d, %d, %d)", rgb[3][0], rgb[3][1], rgb[3][2]);
    hs_test(lum[1] > lum[3] && lum[3] > lum[4], "darker for larger h: luminance %.0f, %.0f, %.0f at 0.9, 1.0, 1.1",
            lum[1], lum[3], lum[4]);
    hs_test(rgb[5][0] == 255 && rgb[5][1] == 255 && rgb[5][2] == 255, "an empty cell stays white (%d, %d, %d)",
            rgb[5][0], rgb[5][1], rgb[5][2]);
    /* a marked cell with a value shows it below the mark ("C" over "12.8"): more text drawn there */
    int text_px[2] = {0, 0};
    double val2[6] = {12.8, 0.9, NAN, 1.0, 1.1, NAN};
    for (int pass = 0; pass < 2 && !st; pass++) {
        hs_plot_cells m2 = m;
        m2.value = pass ? val2 : val;
        uint8_t *q = px;
        if (pass) {
            st = hs_plot_cells_write("plot_cells_value.png", &m2, 1, &o, &err);
            if (!st) st = hs_png_read("plot_cells_value.png", &q, &w, &h, &c, &err);
            if (st) break;
        }
        /* cell (0, 0): its inner box, the pixels far from its fill colour (the text) */
        const double x0 = 0.17 + 0.63 * 0.05 / 3, x1 = 0.17 + 0.63 * 0.95 / 3, y0 = 0.27 + (top - 0.27) * 0.05 / 2,
                     y1 = 0.27 + (top - 0.27) * 0.95 / 2;
        for (int y = (int)((1 - y1) * h); y < (int)((1 - y0) * h); y++)
            for (int x = (int)(x0 * w); x < (int)(x1 * w); x++) {
                const uint8_t *e = q + ((size_t)y * w + x) * c;
                text_px[pass] += abs(e[0] - rgb[0][0]) + abs(e[1] - rgb[0][1]) + abs(e[2] - rgb[0][2]) > 120;
            }
        if (pass) free(q);
    }
    hs_test(!st && text_px[0] > 20 && text_px[1] > 2 * text_px[0],
            "a marked cell's value drawn below its mark: %d text pixels against %d for the mark alone", text_px[1],
            text_px[0]);
    free(px);
    hs_plot_cells bad = m;
    const double kb[3] = {0.6, 0.6, 2};
    bad.xval = kb;
    st = hs_plot_cells_write("plot_never.png", &bad, 1, &o, &err);
    hs_test(st == HS_EINPUT, "columns not increasing: refused: %s", err.msg);
    bad = m;
    int cb[6] = {0, 3, 1, 2, 2, -1};
    bad.cat = cb;
    st = hs_plot_cells_write("plot_never.png", &bad, 1, &o, &err);
    hs_test(st == HS_EINPUT, "a category out of range: refused: %s", err.msg);
}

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
         .xmin = 0, .xmax = 4, .ymin = NAN, .ymax = NAN, .legend = HS_LEGEND_BOTTOM_RIGHT, NULL, 0, 0},
        {.xlabel = "k#uH#d", .ylabel = "", .title = "(b)", .series = s2, .n_series = 2, .refs = r2, .n_refs = 1,
         .xmin = NAN, .xmax = NAN, .ymin = NAN, .ymax = NAN, .legend = HS_LEGEND_TOP_LEFT, NULL, 0, 0}};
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

    /* the layout: legends and labels over no data, from the plot's own geometry */
    layout_checks();

    /* refusals */
    remove("plot_never.png");
    map_checks();
    span_checks();
    equal_checks();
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

/* plot_cells.c - maps of outcomes (plot.h: hs_plot_cells): a grid of categorical cells, the
 * shaded ones coloured by a value on a colour bar, labelled columns and rows, marked
 * ranges above the grid, a legend of the categories below it. */
#include "hookswim/plot.h"
#include "plot_impl.h"

#include <plplot.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The shaded cells' sequential colour map (light to dark green, ColorBrewer's Greens):
 * far from the palette's vermillion, blue and yellow of the other categories. */
static const double GREENS[5][3] = {{229, 245, 224}, {161, 217, 155}, {65, 171, 93}, {0, 109, 44}, {0, 68, 27}};
enum { COL_SHADE_MID = 10 }; /* cmap0: the colour map's middle, for the legend */

static void greens(double f, double rgb[3])
{
    f = fmax(0, fmin(1, f)) * 4;
    int k = f >= 4 ? 3 : (int)f;
    double u = f - k;
    for (int a = 0; a < 3; a++) rgb[a] = (1 - u) * GREENS[k][a] + u * GREENS[k + 1][a];
}

/* Black text on light colours, white on dark (relative luminance). */
static int dark(const double rgb[3]) { return 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2] < 140; }

static hs_status check_map(const hs_plot_cells *m, int k, hs_error *err)
{
    if (m->nx < 1 || m->ny < 1 || !m->xval || !m->cat || !m->xtick || !m->ytick || (m->n_cats > 0 && !m->cats))
        return hs_error_set(err, HS_EINPUT, "plot map %d: needs cells (nx, ny >= 1), their values and labels", k);
    for (int i = 1; i < m->nx; i++)
        if (!(m->xval[i] > m->xval[i - 1]))
            return hs_error_set(err, HS_EINPUT, "plot map %d: column values not increasing at %d", k, i);
    for (int c = 0; c < m->n_cats; c++)
        if (m->cats[c].colour < -1 || m->cats[c].colour > 7)
            return hs_error_set(err, HS_EINPUT, "plot map %d: category %d: palette index %d (0..7 or -1)", k, c,
                                m->cats[c].colour);
    for (int i = 0; i < m->nx * m->ny; i++) {
        if (m->cat[i] < -1 || m->cat[i] >= m->n_cats)
            return hs_error_set(err, HS_EINPUT, "plot map %d: cell %d: category %d of %d", k, i, m->cat[i], m->n_cats);
        if (m->cat[i] >= 0 && m->cats[m->cat[i]].colour < 0 && !m->value)
            return hs_error_set(err, HS_EINPUT, "plot map %d: shaded cells need values", k);
    }
    return HS_OK;
}

/* A value of x in the grid's coordinates (column c centred at c). */
static double column_of(const hs_plot_cells *m, double v)
{
    if (m->nx == 1 || v <= m->xval[0]) return v < m->xval[0] ? -0.5 : 0;
    for (int i = 1; i < m->nx; i++)
        if (v <= m->xval[i]) return i - 1 + (v - m->xval[i - 1]) / (m->xval[i] - m->xval[i - 1]);
    return v > m->xval[m->nx - 1] ? m->nx - 0.5 : m->nx - 1;
}

static void bar_range(const hs_plot_cells *m, double *v0, double *v1)
{
    *v0 = m->vmin, *v1 = m->vmax;
    if (isfinite(*v0) && isfinite(*v1) && *v1 > *v0) return;
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < m->nx * m->ny; i++)
        if (m->cat[i] >= 0 && m->cats[m->cat[i]].colour < 0 && isfinite(m->value[i]))
            lo = fmin(lo, m->value[i]), hi = fmax(hi, m->value[i]);
    if (!isfinite(lo)) lo = 0, hi = 1;
    if (hi - lo < 1e-9) lo -= 0.05, hi += 0.05;
    *v0 = isfinite(m->vmin) ? m->vmin : lo;
    *v1 = isfinite(m->vmax) ? m->vmax : hi;
}

static void box(double x0, double x1, double y0, double y1)
{
    PLFLT x[4] = {x0, x1, x1, x0}, y[4] = {y0, y0, y1, y1};
    plfill(4, x, y);
}

static void one_map(const hs_plot_cells *m, double scale)
{
    const double top = 0.86 - 0.065 * m->n_spans;
    double v0, v1;
    bar_range(m, &v0, &v1);
    pladv(0);
    plschr(0, scale);
    /* the grid */
    plvpor(0.17, 0.80, 0.27, top);
    plwind(-0.5, m->nx - 0.5, -0.5, m->ny - 0.5);
    for (int r = 0; r < m->ny; r++)
        for (int c = 0; c < m->nx; c++) {
            int k = m->cat[r * m->nx + c];
            if (k < 0) continue;
            const hs_plot_category *cat = &m->cats[k];
            double rgb[3], v = m->value ? m->value[r * m->nx + c] : NAN;
            if (cat->colour < 0) greens((v - v0) / (v1 - v0), rgb);
            else
                for (int a = 0; a < 3; a++) rgb[a] = plot_palette[cat->colour][a];
            plscol0(COL_SHADE_MID + 1, (PLINT)rgb[0], (PLINT)rgb[1], (PLINT)rgb[2]);
            plcol0(COL_SHADE_MID + 1);
            box(c - 0.47, c + 0.47, r - 0.47, r + 0.47);
            char txt[32] = "", below[32] = ""; /* a mark's value goes on a line below it */
            if (cat->mark) snprintf(txt, sizeof txt, "%s", cat->mark);
            else if (cat->colour < 0 && isfinite(v)) snprintf(txt, sizeof txt, "%.2f", v);
            if (cat->mark && isfinite(v)) snprintf(below, sizeof below, "%.3g", v);
            plcol0(dark(rgb) ? COL_BG : COL_FG);
            plschr(0, 0.8 * scale);
            if (*txt) plptex(c, *below ? r + 0.06 : r - 0.12, 1, 0, 0.5, txt);
            plschr(0, 0.65 * scale);
            if (*below) plptex(c, r - 0.32, 1, 0, 0.5, below);
            plschr(0, scale);
        }
    plcol0(COL_FG);
    plwidth(1.0);
    plbox("bc", 0, 0, "bc", 0, 0);
    for (int c = 0; c < m->nx; c++) plmtex("b", 1.3, (c + 0.5) / m->nx, 0.5, m->xtick[c]);
    for (int r = 0; r < m->ny; r++) plmtex("lv", 0.8, (r + 0.5) / m->ny, 1.0, m->ytick[r]);
    if (m->xlabel) plmtex("b", 3.0, 0.5, 0.5, m->xlabel);
    if (m->ylabel) plmtex("l", 7.0, 0.5, 0.5, m->ylabel);
    /* the marked ranges: dashed bars above the grid, each labelled at its left end */
    if (m->n_spans > 0) {
        plvpor(0.17, 0.80, top, top + 0.065 * m->n_spans);
        plwind(-0.5, m->nx - 0.5, 0, m->n_spans);
        PLINT mark = 400, space = 250;
        for (int s = 0; s < m->n_spans; s++) {
            const hs_plot_span *sp = &m->spans[s];
            double a = column_of(m, sp->x0), b = column_of(m, sp->x1), y = m->n_spans - s - 0.62;
            if (!(b > a)) continue; /* outside the columns */
            PLFLT xs[2] = {a, b}, ys[2] = {y, y};
            plcol0(COL_FG);
            plwidth(2.0);
            plstyl(1, &mark, &space);
            plline(2, xs, ys);
            plstyl(0, NULL, NULL);
            PLFLT ex[2] = {a, a}, ey[2] = {y - 0.18, y + 0.18}, fx[2] = {b, b};
            plline(2, ex, ey);
            plline(2, fx, ey);
            plwidth(1.0);
            plschr(0, 0.75 * scale);
            /* the label over its bar, kept inside the grid's width near either edge */
            const double mid = 0.5 * (a + b), just = mid > 0.7 * m->nx - 0.5 ? 1.0 : mid < 0.3 * m->nx - 0.5 ? 0.0 : 0.5;
            plptex(just == 1.0 ? b : just == 0.0 ? a : mid, y + 0.25, 1, 0, just, sp->label ? sp->label : "");
            plschr(0, scale);
        }
    }
    if (m->title && *m->title) {
        plvpor(0.17, 0.80, 0.27, 0.93);
        plmtex("t", 0.2, 0.0, 0.0, m->title);
    }
    /* the colour bar of the shaded cells */
    int shaded = -1;
    for (int c = 0; c < m->n_cats; c++)
        if (m->cats[c].colour < 0) shaded = c;
    if (shaded >= 0) {
        plvpor(0.83, 0.855, 0.27, top);
        plwind(0, 1, v0, v1);
        for (int k = 0; k < 64; k++) {
            double rgb[3];
            greens((k + 0.5) / 64, rgb);
            plscol0(COL_SHADE_MID + 1, (PLINT)rgb[0], (PLINT)rgb[1], (PLINT)rgb[2]);
            plcol0(COL_SHADE_MID + 1);
            box(0, 1, v0 + (v1 - v0) * k / 64.0, v0 + (v1 - v0) * (k + 1) / 64.0);
        }
        plcol0(COL_FG);
        plschr(0, 0.8 * scale);
        plbox("bc", 0, 0, "bcmstv", 0, 0);
        if (m->vlabel) plmtex("r", 5.0, 0.5, 0.5, m->vlabel);
        plschr(0, scale);
    }
    /* the legend, below the grid */
    if (m->n_cats > 0) {
        double mid[3];
        greens(0.5, mid);
        plscol0(COL_SHADE_MID, (PLINT)mid[0], (PLINT)mid[1], (PLINT)mid[2]);
        PLINT opt[16], tcol[16], bcol[16], bpat[16];
        PLFLT bscl[16], bwid[16];
        const char *text[16];
        int n = m->n_cats < 16 ? m->n_cats : 16;
        for (int c = 0; c < n; c++) {
            opt[c] = PL_LEGEND_COLOR_BOX;
            tcol[c] = COL_FG;
            bcol[c] = m->cats[c].colour < 0 ? COL_SHADE_MID : COL_FIRST + m->cats[c].colour;
            bpat[c] = 0;
            bscl[c] = 0.8;
            bwid[c] = 1;
            text[c] = m->cats[c].name ? m->cats[c].name : "";
        }
        plvpor(0.17, 0.80, 0.27, top);
        PLFLT w, h;
        plschr(0, 0.8 * scale);
        const int ncol = n > 2 ? (n + 1) / 2 : n, nrow = (n + ncol - 1) / ncol;
        pllegend(&w, &h, 0, PL_POSITION_BOTTOM | PL_POSITION_OUTSIDE, 0.0, 0.30, 0.03, COL_BG, COL_FG, 1, nrow, ncol,
                 n, opt, 0.8, 1.0, 1.8, 0.0, tcol, text, bcol, bpat, bscl, bwid, NULL, NULL, NULL, NULL, NULL, NULL,
                 NULL);
        plschr(0, scale);
    }
}

typedef struct maps_job {
    const hs_plot_cells *m;
    int n;
} maps_job;

static void paint_maps(void *ctx, double scale, int measuring)
{
    const maps_job *j = ctx;
    if (measuring) return; /* nothing to measure: the layout is fixed */
    for (int k = 0; k < j->n; k++) one_map(&j->m[k], scale);
}

hs_status hs_plot_cells_write(const char *png_path, const hs_plot_cells *maps, int n_maps, const hs_plot_opts *opts,
                            hs_error *err)
{
    hs_plot_opts o = opts ? *opts : (hs_plot_opts){0};
    if (o.width <= 0) o.width = 1000;
    if (o.height <= 0) o.height = 700;
    if (o.cols <= 0) o.cols = 1;
    if (n_maps < 1) return hs_error_set(err, HS_EINPUT, "plot map: no maps");
    for (int k = 0; k < n_maps; k++) {
        hs_status st = check_map(&maps[k], k, err);
        if (st) return st;
    }
    maps_job job = {maps, n_maps};
    int rows = (n_maps + o.cols - 1) / o.cols;
    hs_status st = plot_draw_file("pngcairo", png_path, o.width, o.height, o.cols, rows, paint_maps, &job, err);
    if (!st && o.svg_path) st = plot_draw_file("svgcairo", o.svg_path, o.width, o.height, o.cols, rows, paint_maps, &job, err);
    return st;
}

/* plot.c - figures through PLplot's cairo driver: panels of lines and points, reference
 * lines, a legend; PNG and SVG, each written under a temporary name and renamed. */
#include "hookswim/plot.h"

#include <plplot.h>

#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Okabe & Ito's colour-blind safe palette, in the order series take it. */
static const unsigned char PALETTE[8][3] = {{0, 114, 178},  {213, 94, 0},   {0, 158, 115}, {230, 159, 0},
                                            {204, 121, 167}, {86, 180, 233}, {0, 0, 0},     {240, 228, 66}};
enum { COL_BG = 0, COL_FIRST = 1, COL_GREY = 9, COL_FG = 15 };

/* PLplot ends the process on a fatal error unless its exit handler does not return: it
 * jumps back here.  PLplot keeps global state, so plotting is not reentrant anyway. */
static jmp_buf pl_jump;
static char pl_message[256];

static int on_plplot_exit(PLCHAR_VECTOR msg)
{
    snprintf(pl_message, sizeof pl_message, "%s", msg ? msg : "");
    longjmp(pl_jump, 1);
    return 0; /* not reached */
}

static int finite_points(const hs_plot_series *s)
{
    int k = 0;
    for (int i = 0; i < s->n; i++) k += isfinite(s->x[i]) && isfinite(s->y[i]);
    return k;
}

static hs_status check(const hs_plot_panel *p, int n, hs_error *err)
{
    if (n < 1) return hs_error_set(err, HS_EINPUT, "plot: no panels");
    for (int k = 0; k < n; k++) {
        if (p[k].n_series < 1 || !p[k].series || p[k].n_refs < 0 || (p[k].n_refs && !p[k].refs))
            return hs_error_set(err, HS_EINPUT, "plot: panel %d has no series", k + 1);
        int any = 0;
        for (int i = 0; i < p[k].n_series; i++) {
            const hs_plot_series *s = &p[k].series[i];
            if (s->n < 0 || (s->n && (!s->x || !s->y)) || s->colour < -1 || s->colour > 7)
                return hs_error_set(err, HS_EINPUT, "plot: panel %d, series %d: bad points or colour %d", k + 1,
                                    i + 1, s->colour);
            any |= finite_points(s) > 0;
        }
        for (int i = 0; i < p[k].n_refs; i++) any |= isfinite(p[k].refs[i].value) && !p[k].refs[i].vertical;
        if (!any) return hs_error_set(err, HS_EINPUT, "plot: panel %d has no finite point", k + 1);
    }
    return HS_OK;
}

/* Data limits of panel p (the refs included); a margin of 5 % in y. */
static void limits(const hs_plot_panel *p, double *x0, double *x1, double *y0, double *y1)
{
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (int i = 0; i < p->n_series; i++)
        for (int j = 0; j < p->series[i].n; j++) {
            double v[2] = {p->series[i].x[j], p->series[i].y[j]};
            if (!isfinite(v[0]) || !isfinite(v[1])) continue;
            for (int k = 0; k < 2; k++) lo[k] = fmin(lo[k], v[k]), hi[k] = fmax(hi[k], v[k]);
        }
    for (int i = 0; i < p->n_refs; i++) {
        int k = p->refs[i].vertical ? 0 : 1;
        if (isfinite(p->refs[i].value) && (k == 1 || isnan(p->xmin)))
            lo[k] = fmin(lo[k], p->refs[i].value), hi[k] = fmax(hi[k], p->refs[i].value);
    }
    for (int k = 0; k < 2; k++)
        if (!(hi[k] > lo[k])) {
            double c = isfinite(lo[k]) ? lo[k] : 0, d = fmax(1e-3, 0.05 * fabs(c));
            lo[k] = c - d, hi[k] = c + d;
        }
    double m = 0.05 * (hi[1] - lo[1]);
    *x0 = isnan(p->xmin) ? lo[0] : p->xmin;
    *x1 = isnan(p->xmax) ? hi[0] : p->xmax;
    *y0 = isnan(p->ymin) ? lo[1] - m : p->ymin;
    *y1 = isnan(p->ymax) ? hi[1] + m : p->ymax;
}

/* The series' finite runs as lines. */
static void line_runs(const hs_plot_series *s)
{
    int start = -1;
    for (int i = 0; i <= s->n; i++) {
        int ok = i < s->n && isfinite(s->x[i]) && isfinite(s->y[i]);
        if (ok && start < 0) start = i;
        if (!ok && start >= 0) {
            if (i - start > 1) plline(i - start, s->x + start, s->y + start);
            start = -1;
        }
    }
}

static void points(const hs_plot_series *s, double text_scale)
{
    plschr(0, 0.55 * text_scale); /* the marker is a glyph: its size is the text's */
    for (int i = 0; i < s->n; i++)
        if (isfinite(s->x[i]) && isfinite(s->y[i])) plstring(1, s->x + i, s->y + i, "●");
    plschr(0, text_scale);
}

/* whether the series has a point to draw (a series of NaNs gets no legend entry) */
static int any_finite(const hs_plot_series *s)
{
    for (int i = 0; i < s->n; i++)
        if (isfinite(s->x[i]) && isfinite(s->y[i])) return 1;
    return 0;
}

static void panel(const hs_plot_panel *p, double text_scale)
{
    double x0, x1, y0, y1;
    limits(p, &x0, &x1, &y0, &y1);
    pladv(0);
    plschr(0, text_scale);
    plvsta();
    plwind(x0, x1, y0, y1);
    plcol0(COL_FG);
    pllsty(1);
    plwidth(1.0);
    plbox("bcnst", 0, 0, "bcnstv", 0, 0);
    pllab(p->xlabel ? p->xlabel : "", p->ylabel ? p->ylabel : "", "");
    if (p->title && *p->title) plmtex("t", 1.0, 0.0, 0.0, p->title);
    /* the paper's values: thin dashed grey, labelled at the end */
    PLINT mark = 300, space = 300;
    for (int i = 0; i < p->n_refs; i++) {
        const hs_plot_ref *r = &p->refs[i];
        if (!isfinite(r->value)) continue;
        double xs[2], ys[2];
        if (r->vertical) xs[0] = xs[1] = r->value, ys[0] = y0, ys[1] = y1;
        else xs[0] = x0, xs[1] = x1, ys[0] = ys[1] = r->value;
        plcol0(COL_GREY);
        plwidth(0.8);
        plstyl(1, &mark, &space);
        plline(2, xs, ys);
        plstyl(0, NULL, NULL);
        if (r->label && *r->label) {
            plschr(0, 0.75 * text_scale);
            if (r->vertical && r->value > x0 + 0.85 * (x1 - x0)) /* near the right edge: upwards, on its left */
                plptex(r->value - 0.012 * (x1 - x0), y0 + 0.03 * (y1 - y0), 0, 1, 0.0, r->label);
            else if (r->vertical) /* right of the line */
                plptex(r->value + 0.01 * (x1 - x0), y0 + 0.04 * (y1 - y0), 1, 0, 0.0, r->label);
            else plptex(x1 - 0.01 * (x1 - x0), r->value + 0.02 * (y1 - y0), 1, 0, 1.0, r->label);
            plschr(0, text_scale);
        }
    }
    PLINT opt[64], tcol[64], lcol[64], lsty[64], scol[64], snum[64];
    PLFLT lwid[64], sscl[64];
    const char *text[64], *sym[64];
    int nl = 0;
    for (int i = 0; i < p->n_series; i++) {
        const hs_plot_series *s = &p->series[i];
        int c = COL_FIRST + (s->colour >= 0 ? s->colour : i % 8);
        plcol0(c);
        plwidth(2.0);
        pllsty(s->dashed ? 2 : 1);
        if (s->style != HS_PLOT_POINTS) line_runs(s);
        pllsty(1);
        if (s->style != HS_PLOT_LINE) points(s, text_scale);
        if (s->label && *s->label && nl < 64 && any_finite(s)) {
            opt[nl] = (s->style != HS_PLOT_POINTS ? PL_LEGEND_LINE : 0) | (s->style != HS_PLOT_LINE ? PL_LEGEND_SYMBOL : 0);
            tcol[nl] = COL_FG, lcol[nl] = c, scol[nl] = c;
            lsty[nl] = s->dashed ? 2 : 1;
            lwid[nl] = 2.0, sscl[nl] = 0.6, snum[nl] = 1;
            text[nl] = s->label, sym[nl] = "●";
            nl++;
        }
    }
    if (nl && p->legend != HS_LEGEND_NONE) {
        PLINT pos = PL_POSITION_INSIDE | (p->legend == HS_LEGEND_TOP_RIGHT || p->legend == HS_LEGEND_TOP_LEFT
                                              ? PL_POSITION_TOP
                                              : PL_POSITION_BOTTOM) |
                    (p->legend == HS_LEGEND_TOP_RIGHT || p->legend == HS_LEGEND_BOTTOM_RIGHT ? PL_POSITION_RIGHT
                                                                                            : PL_POSITION_LEFT);
        PLFLT w, h;
        plschr(0, 0.85 * text_scale);
        plwidth(1.0);
        pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, pos, 0.02, 0.02, 0.08, COL_BG, COL_FG, 1,
                 0, 0, nl, opt, 1.0, 0.8, 1.8, 0.0, tcol, text, NULL, NULL, NULL, NULL, lcol, lsty, lwid, scol, sscl,
                 snum, sym);
        plschr(0, text_scale);
    }
}

/* Draws all panels with device dev into file. */
static hs_status draw(const char *dev, const char *file, const hs_plot_panel *p, int n, int w, int h, int cols,
                      hs_error *err)
{
    volatile int started = 0;
    if (setjmp(pl_jump)) {
        if (started) plend();
        return hs_error_set(err, HS_EFAIL, "plot %s: PLplot failed: %s", file, pl_message);
    }
    plsexit(on_plplot_exit);
    plsdev(dev);
    plsfnam(file);
    plspage(0, 0, w, h, 0, 0);
    plscolbg(255, 255, 255);
    int rows = (n + cols - 1) / cols;
    plssub(cols, rows);
    started = 1;
    plinit();
    plscol0(COL_FG, 0, 0, 0);
    plscol0(COL_GREY, 110, 110, 110);
    for (int i = 0; i < 8; i++) plscol0(COL_FIRST + i, PALETTE[i][0], PALETTE[i][1], PALETTE[i][2]);
    plfont(1);
    /* text grows with the page, shrinks with the panels (PLplot scales by subpage too) */
    double scale = 1.0 * w / (800.0 * cols) * (cols > 1 ? 1.3 : 1.0);
    for (int k = 0; k < n; k++) panel(&p[k], fmax(0.6, fmin(2.5, scale)));
    plend();
    plsexit(NULL);
    return HS_OK;
}

/* Draws into a temporary file beside path, then renames it onto path. */
static hs_status draw_file(const char *dev, const char *path, const hs_plot_panel *p, int n, int w, int h, int cols,
                           hs_error *err)
{
    size_t len = strlen(path);
    char *tmp = malloc(len + 16);
    if (!tmp) return hs_error_set(err, HS_ENOMEM, "plot: out of memory");
    snprintf(tmp, len + 16, "%s.XXXXXX", path);
    int fd = mkstemp(tmp);
    if (fd < 0) {
        hs_status st = hs_error_set(err, HS_EIO, "plot %s: cannot write there: %s", path, strerror(errno));
        free(tmp);
        return st;
    }
    close(fd);
    hs_status st = draw(dev, tmp, p, n, w, h, cols, err);
    struct stat sb;
    if (!st && (stat(tmp, &sb) || sb.st_size == 0))
        st = hs_error_set(err, HS_EIO, "plot %s: PLplot wrote nothing (is plplot-driver-cairo installed?)", path);
    if (!st) {
        mode_t um = umask(0);
        umask(um);
        chmod(tmp, 0666 & ~um);
        if (rename(tmp, path)) st = hs_error_set(err, HS_EIO, "plot %s: cannot rename: %s", path, strerror(errno));
    }
    if (st) unlink(tmp);
    free(tmp);
    return st;
}

hs_status hs_plot_write(const char *png_path, const hs_plot_panel *panels, int n_panels,
                        const hs_plot_opts *opts, hs_error *err)
{
    hs_plot_opts o = opts ? *opts : (hs_plot_opts){0};
    if (o.width <= 0) o.width = 1000;
    if (o.height <= 0) o.height = 700;
    if (o.cols <= 0) o.cols = 1;
    hs_status st = check(panels, n_panels, err);
    if (!st) st = draw_file("pngcairo", png_path, panels, n_panels, o.width, o.height, o.cols, err);
    if (!st && o.svg_path) st = draw_file("svgcairo", o.svg_path, panels, n_panels, o.width, o.height, o.cols, err);
    return st;
}

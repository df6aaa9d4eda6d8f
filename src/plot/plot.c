/* plot.c - figures through PLplot's cairo driver: panels of lines and points, reference
 * lines, a legend; PNG and SVG, each written under a temporary name and renamed. */
#include "hookswim/plot.h"
#include "plot_impl.h"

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
const unsigned char plot_palette[8][3] = {{0, 114, 178},  {213, 94, 0},   {0, 158, 115}, {230, 159, 0},
                                            {204, 121, 167}, {86, 180, 233}, {0, 0, 0},     {240, 228, 66}};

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

/* Data limits of panel p (the horizontal refs included: the paper's values stay in
 * view; a vertical one does not widen the x-axis); a margin of 5 % in y. */
static void limits(const hs_plot_panel *p, double *x0, double *x1, double *y0, double *y1)
{
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (int i = 0; i < p->n_series; i++)
        for (int j = 0; j < p->series[i].n; j++) {
            double v[2] = {p->series[i].x[j], p->series[i].y[j]};
            if (!isfinite(v[0]) || !isfinite(v[1])) continue;
            for (int k = 0; k < 2; k++) lo[k] = fmin(lo[k], v[k]), hi[k] = fmax(hi[k], v[k]);
        }
    for (int i = 0; i < p->n_refs; i++)
        if (isfinite(p->refs[i].value) && !p->refs[i].vertical)
            lo[1] = fmin(lo[1], p->refs[i].value), hi[1] = fmax(hi[1], p->refs[i].value);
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
    if (p->n_spans > 0 && isnan(p->ymax)) *y1 = *y0 + (*y1 - *y0) / 0.80; /* the top fifth for the spans */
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
        if (isfinite(s->x[i]) && isfinite(s->y[i])) plstring(1, s->x + i, s->y + i, s->marker ? s->marker : "●");
    plschr(0, text_scale);
}

/* whether the series has a point to draw (a series of NaNs gets no legend entry) */
static int any_finite(const hs_plot_series *s)
{
    for (int i = 0; i < s->n; i++)
        if (isfinite(s->x[i]) && isfinite(s->y[i])) return 1;
    return 0;
}

/* ---- layout: boxes in the panel's normalised viewport coordinates (0..1 over the frame) */

typedef struct nbox {
    double u0, u1, v0, v1;
} nbox;

/* The sizes PLplot gives a panel's legend and reference labels (normalised viewport
 * units of the frame plvsta makes), measured in a first pass. */
typedef struct sizes {
    double lw, lh;
    double rw[HS_PLOT_MAX_LABELS], rh[HS_PLOT_MAX_LABELS];
    double sw[HS_PLOT_MAX_SPANS], sh[HS_PLOT_MAX_SPANS]; /* the spans' labels */
} sizes;

/* Whether the segment a-b meets box b (Liang-Barsky). */
static int segment_meets(double ax, double ay, double bx, double by, nbox b)
{
    double t0 = 0, t1 = 1, d[2] = {bx - ax, by - ay};
    const double lo[2] = {b.u0 - ax, b.v0 - ay}, hi[2] = {b.u1 - ax, b.v1 - ay};
    for (int k = 0; k < 2; k++) {
        if (d[k] == 0) {
            if (lo[k] > 0 || hi[k] < 0) return 0;
            continue;
        }
        double ta = lo[k] / d[k], tb = hi[k] / d[k];
        if (ta > tb) {
            double t = ta;
            ta = tb, tb = t;
        }
        t0 = fmax(t0, ta), t1 = fmin(t1, tb);
        if (t0 > t1) return 0;
    }
    return 1;
}

/* How many of the panel's drawn segments and markers meet box b (lim: the axes). */
static int crossings(const hs_plot_panel *p, const double lim[4], nbox b)
{
    const double pl = 0.006, pm = 0.014; /* half a line's width, a marker's radius */
    nbox bl = {b.u0 - pl, b.u1 + pl, b.v0 - pl, b.v1 + pl}, bm = {b.u0 - pm, b.u1 + pm, b.v0 - pm, b.v1 + pm};
    int n = 0;
    for (int i = 0; i < p->n_series; i++) {
        const hs_plot_series *s = &p->series[i];
        double pu = NAN, pv = NAN;
        for (int j = 0; j < s->n; j++) {
            double u = (s->x[j] - lim[0]) / (lim[1] - lim[0]), v = (s->y[j] - lim[2]) / (lim[3] - lim[2]);
            if (!isfinite(u) || !isfinite(v)) {
                pu = pv = NAN;
                continue;
            }
            if (s->style != HS_PLOT_LINE && u >= bm.u0 && u <= bm.u1 && v >= bm.v0 && v <= bm.v1) n++;
            if (s->style != HS_PLOT_POINTS && isfinite(pu) && segment_meets(pu, pv, u, v, bl)) n++;
            pu = u, pv = v;
        }
    }
    return n;
}

static int overlaps(nbox a, nbox b) { return a.u0 < b.u1 && b.u0 < a.u1 && a.v0 < b.v1 && b.v0 < a.v1; }

static int inside_frame(nbox b) { return b.u0 >= 0.004 && b.u1 <= 0.996 && b.v0 >= 0.004 && b.v1 <= 0.996; }

/* The first of the candidates c[0..n) inside the frame, meeting none of the boxes taken[]
 * and the fewest of the data (none if any can); *hit: how many it meets.  -1: none inside. */
static int choose(const hs_plot_panel *p, const double lim[4], const nbox *c, int n, const nbox *taken, int n_taken,
                  int *hit)
{
    int best = -1, best_hits = 0;
    for (int i = 0; i < n; i++) {
        if (!inside_frame(c[i])) continue;
        int bad = 0;
        for (int j = 0; j < n_taken && !bad; j++) bad = overlaps(c[i], taken[j]);
        int h = bad ? 1 << 20 : crossings(p, lim, c[i]);
        if (best < 0 || h < best_hits) best = i, best_hits = h;
        if (!h) break;
    }
    *hit = best_hits;
    return best;
}

/* The candidate boxes of reference r's label (w x h) beside its line. */
static int label_candidates(const hs_plot_ref *r, const double lim[4], double w, double h, nbox *c)
{
    const double g = 0.012, m = 0.015;
    if (r->vertical) {
        double u = (r->value - lim[0]) / (lim[1] - lim[0]);
        c[0] = (nbox){u + g, u + g + w, m, m + h};
        c[1] = (nbox){u - g - w, u - g, m, m + h};
        c[2] = (nbox){u + g, u + g + w, 1 - m - h, 1 - m};
        c[3] = (nbox){u - g - w, u - g, 1 - m - h, 1 - m};
        return 4;
    }
    double v = (r->value - lim[2]) / (lim[3] - lim[2]);
    const double us[3][2] = {{1 - m - w, 1 - m}, {m, m + w}, {0.5 - 0.5 * w, 0.5 + 0.5 * w}};
    for (int k = 0; k < 3; k++) {
        c[2 * k] = (nbox){us[k][0], us[k][1], v + g, v + g + h};
        c[2 * k + 1] = (nbox){us[k][0], us[k][1], v - g - h, v - g};
    }
    return 6;
}

/* The legend's candidate boxes (w x h) in the order of the positions tried: the corner
 * asked first.  pos[] receives the hs_plot_legend of each. */
static int legend_candidates(hs_plot_legend asked, double w, double h, double top_off, nbox *c, hs_plot_legend *pos)
{
    const double o = 0.02;
    hs_plot_legend order[8] = {HS_LEGEND_TOP_RIGHT, HS_LEGEND_TOP_LEFT, HS_LEGEND_BOTTOM_RIGHT,
                               HS_LEGEND_BOTTOM_LEFT, HS_LEGEND_TOP, HS_LEGEND_BOTTOM, HS_LEGEND_RIGHT, HS_LEGEND_LEFT};
    int n = 0;
    if (asked >= HS_LEGEND_TOP_RIGHT && asked <= HS_LEGEND_LEFT && asked != HS_LEGEND_OUTSIDE) pos[n++] = asked;
    for (int i = 0; i < 8; i++)
        if (order[i] != asked) pos[n++] = order[i];
    for (int i = 0; i < n; i++) {
        int top = pos[i] == HS_LEGEND_TOP_RIGHT || pos[i] == HS_LEGEND_TOP_LEFT || pos[i] == HS_LEGEND_TOP;
        int side = pos[i] == HS_LEGEND_RIGHT || pos[i] == HS_LEGEND_LEFT;
        double v0 = side ? 0.5 - 0.5 * h : top ? 1 - o - top_off - h : o, u0 = 0.5 - 0.5 * w;
        if (pos[i] == HS_LEGEND_TOP_RIGHT || pos[i] == HS_LEGEND_BOTTOM_RIGHT || pos[i] == HS_LEGEND_RIGHT)
            u0 = 1 - o - w;
        if (pos[i] == HS_LEGEND_TOP_LEFT || pos[i] == HS_LEGEND_BOTTOM_LEFT || pos[i] == HS_LEGEND_LEFT) u0 = o;
        c[i] = (nbox){u0, u0 + w, v0, v0 + h};
    }
    return n;
}

static hs_plot_box to_world(nbox b, const double lim[4])
{
    double sx = lim[1] - lim[0], sy = lim[3] - lim[2];
    return (hs_plot_box){lim[0] + b.u0 * sx, lim[0] + b.u1 * sx, lim[2] + b.v0 * sy, lim[2] + b.v1 * sy};
}

/* The legend's entries: returns how many. */
typedef struct legend_entries {
    PLINT opt[64], tcol[64], lcol[64], lsty[64], scol[64], snum[64];
    PLFLT lwid[64], sscl[64];
    const char *text[64], *sym[64];
} legend_entries;

static int entries(const hs_plot_panel *p, legend_entries *e)
{
    int nl = 0;
    for (int i = 0; i < p->n_series && nl < 64; i++) {
        const hs_plot_series *s = &p->series[i];
        if (!(s->label && *s->label && any_finite(s))) continue;
        int c = COL_FIRST + (s->colour >= 0 ? s->colour : i % 8);
        e->opt[nl] = (s->style != HS_PLOT_POINTS ? PL_LEGEND_LINE : 0) | (s->style != HS_PLOT_LINE ? PL_LEGEND_SYMBOL : 0);
        e->tcol[nl] = COL_FG, e->lcol[nl] = c, e->scol[nl] = c;
        e->lsty[nl] = s->dashed ? 2 : 1;
        e->lwid[nl] = 2.0, e->sscl[nl] = 0.6, e->snum[nl] = 1;
        e->text[nl] = s->label, e->sym[nl] = s->marker ? s->marker : "●";
        nl++;
    }
    return nl;
}

/* Draws the legend at pos (an hs_plot_legend); its size into *w, *h. */
static void legend_at(const legend_entries *e, int nl, hs_plot_legend pos, double top_off, double text_scale, PLFLT *w,
                      PLFLT *h)
{
    PLINT where = pos == HS_LEGEND_OUTSIDE ? PL_POSITION_OUTSIDE | PL_POSITION_RIGHT : PL_POSITION_INSIDE;
    if (pos == HS_LEGEND_TOP_RIGHT || pos == HS_LEGEND_TOP_LEFT || pos == HS_LEGEND_TOP) where |= PL_POSITION_TOP;
    if (pos == HS_LEGEND_BOTTOM_RIGHT || pos == HS_LEGEND_BOTTOM_LEFT || pos == HS_LEGEND_BOTTOM)
        where |= PL_POSITION_BOTTOM;
    if (pos == HS_LEGEND_TOP_RIGHT || pos == HS_LEGEND_BOTTOM_RIGHT || pos == HS_LEGEND_RIGHT) where |= PL_POSITION_RIGHT;
    if (pos == HS_LEGEND_TOP_LEFT || pos == HS_LEGEND_BOTTOM_LEFT || pos == HS_LEGEND_LEFT) where |= PL_POSITION_LEFT;
    double x = pos == HS_LEGEND_TOP || pos == HS_LEGEND_BOTTOM ? 0 : 0.02,
           y = pos == HS_LEGEND_OUTSIDE || pos == HS_LEGEND_LEFT || pos == HS_LEGEND_RIGHT ? 0 : 0.02;
    if (pos == HS_LEGEND_TOP_RIGHT || pos == HS_LEGEND_TOP_LEFT || pos == HS_LEGEND_TOP) y += top_off;
    plschr(0, 0.85 * text_scale);
    plwidth(1.0);
    pllegend(w, h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, where, x, y, 0.08, COL_BG, COL_FG, 1, 0, 0, nl,
             e->opt, 1.0, 0.8, 1.8, 0.0, e->tcol, e->text, NULL, NULL, NULL, NULL, e->lcol, e->lsty, e->lwid, e->scol,
             e->sscl, e->snum, e->sym);
    plschr(0, text_scale);
}

/* The frame of a panel (its subpage, the standard viewport) and its text scale. */
static void frame(double text_scale)
{
    pladv(0);
    plschr(0, text_scale);
    plvsta();
}

/* The size of a label (0 for none) at 0.75 of the text, in the frame's normalised units. */
static void text_size(const char *t, double text_scale, double *w, double *h)
{
    *w = *h = 0;
    if (!t || !*t) return;
    PLINT opt = PL_LEGEND_NONE, col = COL_FG;
    PLFLT lw = 0, lh = 0;
    plschr(0, 0.75 * text_scale); /* the label's size, as pllegend's text_scale sets it too */
    pllegend(&lw, &lh, 0, PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_LEFT, 0, 0, 0, COL_BG, COL_FG, 1, 0, 0, 1,
             &opt, 0, 0.75 * text_scale, 1.0, 0.0, &col, &t, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL,
             NULL);
    *w = lw, *h = lh;
    plschr(0, text_scale);
}

/* The first pass: the sizes of p's legend and reference labels, as PLplot draws them. */
static void measure(const hs_plot_panel *p, double text_scale, sizes *sz)
{
    frame(text_scale);
    plwind(0, 1, 0, 1);
    legend_entries e;
    int nl = entries(p, &e);
    PLFLT w = 0, h = 0;
    if (nl && p->legend != HS_LEGEND_NONE) legend_at(&e, nl, HS_LEGEND_TOP_RIGHT, 0, text_scale, &w, &h);
    sz->lw = w, sz->lh = h;
    for (int i = 0; i < p->n_refs && i < HS_PLOT_MAX_LABELS; i++)
        text_size(p->refs[i].label, text_scale, &sz->rw[i], &sz->rh[i]);
    for (int i = 0; i < p->n_spans && i < HS_PLOT_MAX_SPANS; i++)
        text_size(p->spans[i].label, text_scale, &sz->sw[i], &sz->sh[i]);
}

/* The spans' places (normalised frame units): each a bar from u(x0) to u(x1) at height v,
 * its label centred above it and kept inside the frame, rows from the top, each span in
 * the first row where it meets no earlier one.  bar[k] = {u0, u1, v}; box[k] holds the
 * bar and the label.  Returns the spans placed. */
static int layout_spans(const hs_plot_panel *p, const double lim[4], const sizes *sz, double stretch, double bar[][3],
                        nbox *box)
{
    int n = p->n_spans < HS_PLOT_MAX_SPANS ? p->n_spans : HS_PLOT_MAX_SPANS, row[HS_PLOT_MAX_SPANS];
    for (int k = 0; k < n; k++) {
        const hs_plot_span *sp = &p->spans[k];
        double a = (sp->x0 - lim[0]) / (lim[1] - lim[0]), b = (sp->x1 - lim[0]) / (lim[1] - lim[0]);
        if (a > b) {
            double t = a;
            a = b, b = t;
        }
        a = fmax(0.01, fmin(0.99, a)), b = fmax(0.01, fmin(0.99, b));
        const double w = sz->sw[k] * stretch, h = sz->sh[k], c = 0.5 * (a + b);
        const double l0 = fmax(0.005, fmin(c - 0.5 * w, 0.995 - w));
        for (int r = 0;; r++) {
            const double v = 0.93 - 0.085 * r;
            nbox bx = {fmin(a, l0) - 0.005, fmax(b, l0 + w) + 0.005, v - 0.02, v + 0.01 + h};
            int meets = 0;
            for (int j = 0; j < k && !meets; j++) meets = row[j] == r && overlaps(bx, box[j]);
            if (meets && r < 4) continue;
            row[k] = r, box[k] = bx;
            bar[k][0] = a, bar[k][1] = b, bar[k][2] = v;
            break;
        }
    }
    return n;
}

/* Widens [x0, x1] or [y0, y1] about its middle so that a unit of x is as long on the page
 * as a unit of y in the current viewport (hs_plot_panel.equal_scales). */
static void equal_scales(double *x0, double *x1, double *y0, double *y1)
{
    PLFLT a, b, c, d, xp, yp;
    PLINT xl, yl, xo, yo;
    plgvpd(&a, &b, &c, &d);
    plgpage(&xp, &yp, &xl, &yl, &xo, &yo);
    double w = (b - a) * xl, h = (d - c) * yl, ux = (*x1 - *x0) / w, uy = (*y1 - *y0) / h;
    if (!(w > 0 && h > 0 && ux > 0 && uy > 0)) return;
    double *lo = ux > uy ? y0 : x0, *hi = ux > uy ? y1 : x1, half = 0.5 * (ux > uy ? ux * h : uy * w);
    double mid = 0.5 * (*lo + *hi);
    *lo = mid - half, *hi = mid + half;
}

/* Raises the top of the y-axis so that the data's top, now at *v_data of the frame's
 * height, comes to v (if v is between 0.3 and *v_data): room above the data for the spans
 * and the legend.  Returns whether it did. */
static int make_headroom(double *v_data, double v, double *y0, double *y1, double lim[4], hs_plot_layout *L)
{
    if (!(v > 0.3 && v < *v_data)) return 0;
    *y1 = *y0 + *v_data * (*y1 - *y0) / v;
    *v_data = v;
    lim[3] = L->ymax = *y1;
    return 1;
}

static void panel(const hs_plot_panel *p, int index, int cols, int rows, double text_scale, const sizes *sz,
                  hs_plot_layout *L)
{
    double x0, x1, y0, y1;
    limits(p, &x0, &x1, &y0, &y1);
    frame(text_scale);
    if (p->equal_scales) equal_scales(&x0, &x1, &y0, &y1);
    double lim[4] = {x0, x1, y0, y1};
    legend_entries e;
    int nl = p->legend != HS_LEGEND_NONE ? entries(p, &e) : 0;
    memset(L, 0, sizeof *L);
    L->xmin = x0, L->xmax = x1, L->ymin = y0, L->ymax = y1;
    /* the labels first (each beside its line), then the legend clear of data and labels;
     * with no free place inside, a panel with spans whose top is the data's gets the
     * headroom that puts the legend between the spans and the data; failing that the
     * legend goes right of a narrower frame (if the frame keeps half its width), and the
     * labels are placed again in it */
    nbox taken[HS_PLOT_MAX_SPANS + HS_PLOT_MAX_LABELS + 1];
    double stretch = 1, bar[HS_PLOT_MAX_SPANS][3], top_off = 0;
    hs_plot_legend where = HS_LEGEND_NONE;
    nbox lbox = {0, 0, 0, 0};
    int n_sp = 0, may_grow = p->n_spans > 0 && isnan(p->ymax) && !p->equal_scales;
    double v_data = 0.80; /* where the data's top is (limits), while it may be lowered */
    for (int pass = 0; pass < 3; pass++) {
        L->n_labels = 0;
        L->crossings = 0;
        n_sp = layout_spans(p, lim, sz, stretch, bar, taken); /* first: the labels and legend keep clear */
        top_off = 0; /* a legend at the top goes below the spans */
        for (int k = 0; k < n_sp; k++) top_off = fmax(top_off, 1 - taken[k].v0);
        if (may_grow) make_headroom(&v_data, 1 - top_off - 0.03, &y0, &y1, lim, L);
        for (int i = 0; i < p->n_refs && L->n_labels < HS_PLOT_MAX_LABELS; i++) {
            const hs_plot_ref *r = &p->refs[i];
            if (!isfinite(r->value) || !r->label || !*r->label || i >= HS_PLOT_MAX_LABELS) continue;
            if (r->vertical ? !(r->value >= fmin(x0, x1) && r->value <= fmax(x0, x1))
                            : !(r->value >= fmin(y0, y1) && r->value <= fmax(y0, y1)))
                continue;
            nbox c[6];
            int nc = label_candidates(r, lim, sz->rw[i] * stretch, sz->rh[i], c), hit;
            int k = choose(p, lim, c, nc, taken, n_sp + L->n_labels, &hit);
            if (k < 0) continue; /* no room inside the frame: no label */
            L->crossings += hit;
            L->label_ref[L->n_labels] = i;
            taken[n_sp + L->n_labels++] = c[k];
        }
        if (!nl || where == HS_LEGEND_OUTSIDE) break;
        nbox c[8];
        hs_plot_legend pos[8];
        int nc = legend_candidates(p->legend, sz->lw * stretch, sz->lh, top_off, c, pos), hit;
        int k = choose(p, lim, c, nc, taken, n_sp + L->n_labels, &hit);
        if (k >= 0 && !hit) {
            where = pos[k], lbox = c[k];
            break;
        }
        if (may_grow) { /* the data's top lowered to below a legend under the spans */
            may_grow = 0;
            if (make_headroom(&v_data, 1 - 0.02 - top_off - sz->lh - 0.03, &y0, &y1, lim, L)) continue;
        }
        if (k >= 0 && hit < 1 << 20 && sz->lw + 0.05 > 0.5) { /* outside, a sliver of frame: inside */
            where = pos[k], lbox = c[k];
            L->crossings += hit;
            break;
        }
        /* outside, on the right: the frame loses the legend's width and a margin (plvpor
         * takes the subpage's normalised coordinates, plgvpd gives the page's) */
        PLFLT a, b, cc, d;
        plgvpd(&a, &b, &cc, &d);
        double sx0 = (double)(index % cols) / cols, sy0 = 1 - (double)(index / cols + 1) / rows;
        a = (a - sx0) * cols, b = (b - sx0) * cols, cc = (cc - sy0) * rows, d = (d - sy0) * rows;
        double nb = b - (sz->lw + 0.05) * (b - a);
        plvpor(a, nb, cc, d);
        stretch = (b - a) / (nb - a);
        where = HS_LEGEND_OUTSIDE;
    }
    if (p->equal_scales && where == HS_LEGEND_OUTSIDE) { /* the narrower frame: widened again in y */
        equal_scales(&x0, &x1, &y0, &y1);
        lim[0] = x0, lim[1] = x1, lim[2] = y0, lim[3] = y1;
        L->xmin = x0, L->xmax = x1, L->ymin = y0, L->ymax = y1;
    }
    plwind(x0, x1, y0, y1);
    plcol0(COL_FG);
    pllsty(1);
    plwidth(1.0);
    plbox("bcnst", 0, 0, "bcnstv", 0, 0);
    pllab(p->xlabel ? p->xlabel : "", p->ylabel ? p->ylabel : "", "");
    if (p->title && *p->title) plmtex("t", 1.0, 0.0, 0.0, p->title);
    /* the paper's values: thin dashed grey, labelled where the layout put them */
    PLINT mark = 300, space = 300;
    for (int i = 0; i < p->n_refs; i++) {
        const hs_plot_ref *r = &p->refs[i];
        if (!isfinite(r->value) || (r->vertical && !(r->value >= fmin(x0, x1) && r->value <= fmax(x0, x1))))
            continue;
        double xs[2], ys[2];
        if (r->vertical) xs[0] = xs[1] = r->value, ys[0] = y0, ys[1] = y1;
        else xs[0] = x0, xs[1] = x1, ys[0] = ys[1] = r->value;
        plcol0(COL_GREY);
        plwidth(0.8);
        plstyl(1, &mark, &space);
        plline(2, xs, ys);
        plstyl(0, NULL, NULL);
    }
    plschr(0, 0.75 * text_scale);
    plcol0(COL_GREY);
    for (int j = 0; j < L->n_labels; j++) {
        L->label_box[j] = to_world(taken[n_sp + j], lim);
        const hs_plot_box *b = &L->label_box[j];
        /* the reference point: the left end of the text, half its height up */
        plptex(b->x0 + 0.02 * (b->x1 - b->x0), 0.5 * (b->y0 + b->y1), 1, 0, 0.0, p->refs[L->label_ref[j]].label);
    }
    plschr(0, text_scale);
    /* the spans: dashed bars with end ticks, labelled above */
    L->n_spans = n_sp;
    for (int k = 0; k < n_sp; k++) {
        L->span_box[k] = to_world(taken[k], lim);
        const double du = lim[1] - lim[0], dv = lim[3] - lim[2];
        PLFLT xs[2] = {lim[0] + bar[k][0] * du, lim[0] + bar[k][1] * du}, ys[2] = {lim[2] + bar[k][2] * dv,
                                                                                  lim[2] + bar[k][2] * dv};
        PLFLT ty[2] = {ys[0] - 0.015 * dv, ys[0] + 0.015 * dv}, ta[2] = {xs[0], xs[0]}, tb[2] = {xs[1], xs[1]};
        PLINT dash = 1500, gap = 900;
        plcol0(COL_FG);
        plwidth(1.5);
        plstyl(1, &dash, &gap);
        plline(2, xs, ys);
        plstyl(0, NULL, NULL);
        plline(2, ta, ty);
        plline(2, tb, ty);
        const char *t = p->spans[k].label;
        if (t && *t) {
            const nbox *b = &taken[k];
            plschr(0, 0.75 * text_scale);
            plptex(lim[0] + 0.5 * (fmax(b->u0, 0) + fmin(b->u1, 1)) * du, lim[2] + (bar[k][2] + 0.01 + 0.5 * sz->sh[k]) * dv,
                   1, 0, 0.5, t);
            plschr(0, text_scale);
        }
    }
    for (int i = 0; i < p->n_series; i++) {
        const hs_plot_series *s = &p->series[i];
        int c = COL_FIRST + (s->colour >= 0 ? s->colour : i % 8);
        plcol0(c);
        plwidth(2.0);
        pllsty(s->dashed ? 2 : 1);
        if (s->style != HS_PLOT_POINTS) line_runs(s);
        pllsty(1);
        if (s->style != HS_PLOT_LINE) points(s, text_scale);
    }
    if (nl) {
        PLFLT w, h;
        legend_at(&e, nl, where, top_off, text_scale, &w, &h);
        L->legend = where;
        /* the box pllegend drew, from its own size */
        if (where == HS_LEGEND_OUTSIDE) lbox = (nbox){1.02, 1.02 + w, 0.5 - 0.5 * h, 0.5 + 0.5 * h};
        else {
            hs_plot_legend pos[8];
            nbox c[8];
            int nc = legend_candidates(where, w, h, top_off, c, pos);
            (void)nc;
            lbox = c[0];
        }
        L->legend_box = to_world(lbox, lim);
    }
}

/* Draws with device dev into file (w x h pixels, cols x rows subpages): PLplot set up in
 * the house look, then paint(ctx, text scale, measuring). */
static hs_status draw(const char *dev, const char *file, int w, int h, int cols, int rows, plot_painter *paint,
                      void *ctx, int measuring, hs_error *err)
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
    plssub(cols, rows);
    started = 1;
    plinit();
    plscol0(COL_FG, 0, 0, 0);
    plscol0(COL_GREY, 110, 110, 110);
    for (int i = 0; i < 8; i++) plscol0(COL_FIRST + i, plot_palette[i][0], plot_palette[i][1], plot_palette[i][2]);
    plfont(1);
    /* text grows with the page, shrinks with the panels (PLplot scales by subpage too) */
    double scale = fmax(0.6, fmin(2.5, 1.0 * w / (800.0 * cols) * (cols > 1 ? 1.3 : 1.0)));
    paint(ctx, scale, measuring);
    plend();
    plsexit(NULL);
    return HS_OK;
}

hs_status plot_draw_file(const char *dev, const char *path, int w, int h, int cols, int rows, plot_painter *paint,
                         void *ctx, hs_error *err)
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
    hs_status st = draw(dev, tmp, w, h, cols, rows, paint, ctx, 1, err);
    if (!st) st = draw(dev, tmp, w, h, cols, rows, paint, ctx, 0, err);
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

/* The panels' painter: a first pass measures what each panel's legend and labels take
 * (sz), the second lays them out and draws (layout). */
typedef struct panels_job {
    const hs_plot_panel *p;
    int n, cols, rows;
    sizes *sz;
    hs_plot_layout *layout;
} panels_job;

static void paint_panels(void *ctx, double scale, int measuring)
{
    panels_job *j = ctx;
    for (int k = 0; k < j->n; k++)
        if (measuring) measure(&j->p[k], scale, &j->sz[k]);
        else panel(&j->p[k], k, j->cols, j->rows, scale, &j->sz[k], &j->layout[k]);
}

hs_status hs_plot_write(const char *png_path, const hs_plot_panel *panels, int n_panels,
                        const hs_plot_opts *opts, hs_error *err)
{
    hs_plot_opts o = opts ? *opts : (hs_plot_opts){0};
    if (o.width <= 0) o.width = 1000;
    if (o.height <= 0) o.height = 700;
    if (o.cols <= 0) o.cols = 1;
    hs_status st = check(panels, n_panels, err);
    if (st) return st;
    sizes *sz = calloc((size_t)n_panels, sizeof *sz);
    hs_plot_layout *lay = o.layout ? o.layout : calloc((size_t)n_panels, sizeof *lay);
    if (!sz || !lay) st = hs_error_set(err, HS_ENOMEM, "plot: out of memory");
    panels_job job = {panels, n_panels, o.cols, (n_panels + o.cols - 1) / o.cols, sz, lay};
    if (!st) st = plot_draw_file("pngcairo", png_path, o.width, o.height, job.cols, job.rows, paint_panels, &job, err);
    if (!st && o.svg_path)
        st = plot_draw_file("svgcairo", o.svg_path, o.width, o.height, job.cols, job.rows, paint_panels, &job, err);
    free(sz);
    if (lay != o.layout) free(lay);
    return st;
}

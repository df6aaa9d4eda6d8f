/* plot.h - line and point plots for figures and quick looks, through PLplot's cairo
 * driver (PNG for the page, SVG beside it for print).
 *
 * Plain data in (arrays, labels), a file out: no knowledge of the swimmer.  The look is a
 * journal's: a box with ticks on all sides, labelled axes, a legend, the colour-blind
 * safe palette of Okabe & Ito (2008), reference values as thin dashed grey lines, the
 * sans-serif font the renders use (DejaVu Sans through fontconfig).  Text is UTF-8 with
 * PLplot's escapes: "#u" up (superscript), "#d" down, e.g. "k#uH#d", "ψ*", "τ̄".
 * Non-finite points break a line instead of being drawn.
 */
#ifndef HOOKSWIM_PLOT_H
#define HOOKSWIM_PLOT_H

#include "hookswim/error.h"

typedef enum hs_plot_style {
    HS_PLOT_LINE = 0,   /* a line through the points */
    HS_PLOT_POINTS,     /* a marker at each point */
    HS_PLOT_LINE_POINTS /* both */
} hs_plot_style;

typedef struct hs_plot_series {
    const double *x, *y;
    int n;
    const char *label;   /* legend entry; NULL or "": none (nor when no point is finite) */
    hs_plot_style style;
    int colour;          /* palette index 0..7 (blue, vermillion, green, orange, purple, sky,
                          * black, yellow); -1: the series' place in the panel */
    int dashed;
    const char *marker;  /* the points' glyph: NULL for "●", or e.g. "×", "○", "+" */
} hs_plot_series;

/* A reference value from the paper: a thin dashed grey line y = value (or x = value when
 * vertical; one outside the x-axis, which the data set, is not drawn), its label beside
 * it inside the frame where it crosses no curve: a horizontal line's at its right end,
 * above or below, else at its left end or middle; a vertical line's at its foot or top,
 * right or left of it. */
typedef struct hs_plot_ref {
    double value;
    int vertical;
    const char *label;
} hs_plot_ref;

/* Where the legend goes: the place asked when its box lies over no curve, marker or
 * reference label, else the first such corner, then the middle of the top, bottom, right
 * and left edges, else outside the frame on its right (the axes narrowed to make room). */
typedef enum hs_plot_legend {
    HS_LEGEND_NONE = 0, HS_LEGEND_TOP_RIGHT, HS_LEGEND_TOP_LEFT, HS_LEGEND_BOTTOM_RIGHT, HS_LEGEND_BOTTOM_LEFT,
    HS_LEGEND_TOP, HS_LEGEND_BOTTOM, HS_LEGEND_OUTSIDE, HS_LEGEND_RIGHT, HS_LEGEND_LEFT
} hs_plot_legend;

/* A labelled range of x: in a panel, a dashed bar with end ticks near the top of the
 * frame, its label above it (a verdict over a run of points, say); in a map (below),
 * above the grid, the columns' values placed between column centres by interpolation
 * and beyond the first or last column half a column further. */
typedef struct hs_plot_span {
    double x0, x1;
    const char *label;
} hs_plot_span;

enum { HS_PLOT_MAX_SPANS = 16 };

typedef struct hs_plot_panel {
    const char *xlabel, *ylabel, *title; /* title: a panel letter such as "(a)", or NULL */
    const hs_plot_series *series;
    int n_series;
    const hs_plot_ref *refs;
    int n_refs;
    double xmin, xmax, ymin, ymax;       /* axis limits; NAN: from the data (with a margin in y, and
                                          * with spans the top fifth of the frame left to them,
                                          * more if the legend needs it to fit between spans
                                          * and data) */
    hs_plot_legend legend;
    const hs_plot_span *spans;           /* ranges marked near the top (the first
                                          * HS_PLOT_MAX_SPANS), overlapping ones in rows below
                                          * each other; the legend and labels keep clear of them */
    int n_spans;
    int equal_scales;                    /* 1: a unit of x as long on the page as a unit of y (a
                                          * path seen from above): the range of one axis widened
                                          * about its middle; limits given are widened too */
} hs_plot_panel;

/* A rectangle in a panel's axis (world) coordinates. */
typedef struct hs_plot_box {
    double x0, x1, y0, y1;
} hs_plot_box;

enum { HS_PLOT_MAX_LABELS = 32 };

/* What hs_plot_write decided for a panel, from the sizes PLplot gives the legend and the
 * labels (for tests and callers that place more on the figure). */
typedef struct hs_plot_layout {
    double xmin, xmax, ymin, ymax; /* the axes */
    hs_plot_legend legend;         /* where it went (NONE: no legend drawn) */
    hs_plot_box legend_box;        /* its box as pllegend drew it (outside: x beyond xmax) */
    int n_labels;                  /* reference labels drawn (the first HS_PLOT_MAX_LABELS) */
    hs_plot_box label_box[HS_PLOT_MAX_LABELS];
    int label_ref[HS_PLOT_MAX_LABELS]; /* the index of each one's reference line */
    int crossings;                 /* curve segments and markers under the legend and labels
                                    * where no free place was found (0 when every one was) */
    int n_spans;                   /* spans drawn, and each one's bar and label */
    hs_plot_box span_box[HS_PLOT_MAX_SPANS];
} hs_plot_layout;

typedef struct hs_plot_opts {
    int width, height;    /* pixels of the PNG; 0: 1000 x 700 */
    int cols;             /* panels side by side (rows follow); 0: 1 */
    const char *svg_path; /* also an SVG of the same figure; NULL: none */
    hs_plot_layout *layout; /* NULL, or one per panel: filled with what was drawn */
} hs_plot_opts;

/* Draws the panels into png_path (written under a temporary name in its directory and
 * renamed when complete, like the SVG).  A panel needs a finite point or a horizontal
 * reference line (a figure of runs that have no statistics yet still draws).  Errors:
 * HS_EINPUT for bad panels (no series, n < 0, nothing finite, a bad palette index), HS_EIO when a file cannot be written,
 * HS_EFAIL when PLplot fails. */
hs_status hs_plot_write(const char *png_path, const hs_plot_panel *panels, int n_panels,
                        const hs_plot_opts *opts, hs_error *err);

/* A map of outcomes: a grid of nx columns (ordered values such as k^H, drawn evenly
 * spaced, each labelled) by ny rows (labelled, bottom row first), each cell of one
 * category: a palette colour with a short mark, or, for a shaded category, a colour from
 * its value on a colour bar (the value written in the cell); the legend lists the
 * categories; marked ranges of x (the paper's) run as labelled bars above the grid. */
typedef struct hs_plot_category {
    const char *name;  /* legend entry */
    int colour;        /* palette index 0..7; -1: shaded by the cell's value (the colour bar) */
    const char *mark;  /* text in each cell of the category ("C", "?"), with the cell's value
                        * (3 digits) below it where it is finite; NULL: none (a shaded cell shows
                        * its value, two decimals) */
} hs_plot_category;

typedef struct hs_plot_cells {
    const char *xlabel, *ylabel, *title;
    int nx, ny;
    const double *xval;       /* nx increasing values of the columns */
    const char *const *xtick; /* nx labels */
    const char *const *ytick; /* ny labels, bottom row first */
    const int *cat;           /* nx * ny: cat[row * nx + col], an index into cats; -1: empty */
    const double *value;      /* nx * ny: the values of shaded cells (may be NULL without any) */
    const hs_plot_category *cats;
    int n_cats;
    double vmin, vmax;        /* the colour bar's range; NAN: from the shaded cells' values */
    const char *vlabel;       /* the colour bar's label */
    const hs_plot_span *spans;
    int n_spans;
} hs_plot_cells;

/* Draws the maps (opts->cols side by side; width, height, svg_path as for hs_plot_write;
 * layout unused) into png_path, whole or not at all.  HS_EINPUT for a bad map (no cells,
 * a category index out of range, xval not increasing, a bad palette index), else as
 * hs_plot_write. */
hs_status hs_plot_cells_write(const char *png_path, const hs_plot_cells *maps, int n_maps, const hs_plot_opts *opts,
                            hs_error *err);

#endif

/* plot_map.h - a map of a plane through PLplot's cairo driver (PNG): a scalar on a grid
 * as filled colour shades with a colour bar, arrows of an in-plane vector field, and the
 * grid's masked cells painted over (the section of what the plane cuts).
 *
 * Plain data in (plot.h's manner: no knowledge of the swimmer), one file out, written
 * under a temporary name beside it and renamed when complete.  Text is UTF-8 with
 * PLplot's escapes ("#u" up, "#d" down).  The colour map is viridis (perceptually
 * uniform, colour-blind safe); masked cells are grey, shade 1 mid grey and shade 2 a
 * lighter one.  The axes keep one scale: a unit in x is as long as one in y.
 */
#ifndef HOOKSWIM_PLOT_MAP_H
#define HOOKSWIM_PLOT_MAP_H

#include "hookswim/error.h"

typedef struct hs_plot_map {
    int nx, ny;                 /* grid points, >= 2 each */
    double x0, x1, y0, y1;      /* point (i, j) is at (x0 + i (x1 - x0)/(nx - 1), y0 + ...) */
    const double *value;        /* nx * ny, i fastest: the colour (ignored where masked) */
    const unsigned char *mask;  /* nx * ny or NULL: 0 drawn, 1 and 2 painted grey */
    const double *vx, *vy;      /* nx * ny in-plane vectors, or NULL: no arrows */
    int arrows;                 /* arrows along x (about; along y as the aspect gives), of
                                 * equal length (their direction only: the colour gives the
                                 * size; none where below 1e-9 of the largest); 0: 24 */
    int log_scale;              /* colour by log10 of value (value > 0; others as the lowest) */
    double vmin, vmax;          /* the colour bar's range; NAN: the drawn values' */
    const char *xlabel, *ylabel, *title, *bar_label;
} hs_plot_map;

/* Draws m into png_path, width x height pixels (0: 1200 wide, the height from the map's
 * aspect).  HS_EINPUT for a bad map (sizes, no value drawn), HS_EIO when the file
 * cannot be written, HS_EFAIL when PLplot fails. */
hs_status hs_plot_map_write(const char *png_path, const hs_plot_map *m, int width, int height,
                            hs_error *err);

#endif

/* plot_impl.h - what the plots of src/plot share (private): the house look's colours and
 * the drawing of a file through PLplot, whole or not at all. */
#ifndef HOOKSWIM_PLOT_IMPL_H
#define HOOKSWIM_PLOT_IMPL_H

#include "hookswim/error.h"

/* PLplot's colour map 0 as plot_draw_file sets it: the background, the palette of
 * plot.h (COL_FIRST + 0..7), a grey for reference lines, the foreground. */
enum { COL_BG = 0, COL_FIRST = 1, COL_GREY = 9, COL_FG = 15 };

/* Okabe & Ito's colour-blind safe palette (blue, vermillion, green, orange, purple, sky,
 * black, yellow), in the order series take it. */
extern const unsigned char plot_palette[8][3];

/* Paints a whole page with PLplot (its subpages, cols x rows, set up); text_scale is the
 * character height to use; measuring is 1 on a first pass whose drawing is thrown away
 * (for layouts that measure text), 0 on the one that counts. */
typedef void plot_painter(void *ctx, double text_scale, int measuring);

/* Draws with device dev ("pngcairo", "svgcairo") into a temporary file beside path, w x h
 * pixels, and renames it onto path.  HS_EIO, HS_EFAIL (PLplot's message). */
hs_status plot_draw_file(const char *dev, const char *path, int w, int h, int cols, int rows, plot_painter *paint,
                         void *ctx, hs_error *err);

#endif

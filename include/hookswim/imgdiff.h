/* imgdiff.h - a tolerant image comparator for image-diff regression tests.
 *
 * The metric.  The colour distance of two pixels is the YIQ distance of pixelmatch
 * (Kotsarenko & Ramos 2010: differences in luma weigh more than in chroma), scaled to
 * 0..1 (0: equal, 1: black against white); pixels with alpha below 255 are first
 * composited over white.  A pixel p differs when
 *     max( min_{q in N(p)} d(A_p, B_q),  min_{q in N(p)} d(B_p, A_q) )  >  threshold,
 * N(p) the (2 shift + 1)^2 pixels about p: each image must find the other's colour
 * within `shift` pixels.  An anti-aliased edge that moved by a pixel (llvmpipe against
 * softpipe, another rasteriser's coverage rule) passes; a missing thin feature, a colour
 * change or an object moved by more than `shift` pixels leaves differing pixels along it.
 * The images match when at most max_pixels pixels differ.  (VTK's regression images use
 * the same idea with a per-channel threshold; pixelmatch adds anti-aliasing detection
 * instead of the shift.)
 *
 * This is the library function the test suite calls; `hookswim imgdiff` is its command.
 */
#ifndef HOOKSWIM_IMGDIFF_H
#define HOOKSWIM_IMGDIFF_H

#include "hookswim/error.h"

#include <stdint.h>

typedef struct hs_imgdiff_opts {
    double threshold; /* colour distance, 0..1, above which a pixel differs */
    int shift;        /* pixels each way a colour may be found at: 0 (exact place) .. 3 */
    long max_pixels;  /* differing pixels allowed for a match */
    long max_image_pixels; /* hs_imgdiff_files: larger images are refused from their PNG
                            * header, before decoding (png.h); 0: HS_PNG_MAX_PIXELS */
} hs_imgdiff_opts;

/* threshold 0.03 (about 8 grey levels), shift 1, max_pixels 10, max_image_pixels 0.  Measured on the
 * regression frames (tests/regress, 320x180, no MSAA): llvmpipe against softpipe differ
 * in place in up to 3200 pixels, after the shift by at most 0.0062 in all but one pixel
 * (the end of a one-pixel-wide drop-line, 0.069); a removed flagellum leaves about 430
 * differing pixels, the body moved by 3 pixels about 240. */
hs_imgdiff_opts hs_imgdiff_opts_default(void);

typedef struct hs_imgdiff_result {
    long differing;       /* pixels that differ (after the shift) */
    long changed;         /* pixels whose colours are not identical in place */
    long pixels;          /* width * height */
    double max_distance;  /* the largest distance after the shift, 0..1 */
    int max_x, max_y;     /* where it is */
    int x0, y0, x1, y1;   /* bounding box of the differing pixels, inclusive; -1 if none */
    int match;            /* differing <= max_pixels */
} hs_imgdiff_result;

/* Compares a and b (w x h, rows top to bottom, channels 3 or 4 each).  diff: NULL, or
 * w*h*3 bytes that receive the difference picture: a faded grey copy of a, pixels that
 * differ in red, pixels changed in place but within tolerance in yellow.  HS_EINPUT for
 * bad sizes, channels or options. */
hs_status hs_imgdiff(const uint8_t *a, int channels_a, const uint8_t *b, int channels_b, int w, int h,
                     const hs_imgdiff_opts *o, hs_imgdiff_result *r, uint8_t *diff, hs_error *err);

/* The same for two PNG files; diff_png: NULL, or where to write the difference picture
 * (written only when both images were read and have one size).  Errors, each naming the
 * file(s): HS_EINPUT for bad input: a missing, unreadable, damaged or non-PNG file (with
 * the system's reason where there is one), an image larger than o->max_image_pixels
 * (checked from its header, before decoding), images of different sizes; HS_ENOMEM out of
 * memory; HS_EIO when writing the difference picture fails (e.g. "No space left on
 * device"; none is left half-written, see png.h).  So bad input is HS_EINPUT, and every
 * other status a failure of this machine. */
hs_status hs_imgdiff_files(const char *a_png, const char *b_png, const char *diff_png,
                           const hs_imgdiff_opts *o, hs_imgdiff_result *r, hs_error *err);

#endif

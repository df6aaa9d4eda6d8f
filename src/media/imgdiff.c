/* imgdiff.c - the tolerant image comparator: YIQ distance, a shift allowance, a count. */
#include "hookswim/imgdiff.h"

#include "hookswim/png.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* pixelmatch's YIQ weights; the largest delta (black against white) is 35215. */
#define YIQ_MAX 35215.0

hs_imgdiff_opts hs_imgdiff_opts_default(void)
{
    return (hs_imgdiff_opts){.threshold = 0.03, .shift = 1, .max_pixels = 10, .max_image_pixels = 0};
}

typedef struct yiq {
    float y, i, q;
} yiq;

/* Colour of pixel k composited over white, in YIQ (0..255 scale). */
static yiq to_yiq(const uint8_t *px, int channels, size_t k, uint8_t rgb[3])
{
    const uint8_t *p = px + (size_t)channels * k;
    double c[3];
    double al = channels == 4 ? p[3] / 255.0 : 1.0;
    for (int j = 0; j < 3; j++) {
        c[j] = 255 + (p[j] - 255) * al;
        if (rgb) rgb[j] = (uint8_t)lrint(c[j]);
    }
    return (yiq){(float)(c[0] * 0.29889531 + c[1] * 0.58662247 + c[2] * 0.11448223),
                 (float)(c[0] * 0.59597799 - c[1] * 0.27417610 - c[2] * 0.32180189),
                 (float)(c[0] * 0.21147017 - c[1] * 0.52261711 + c[2] * 0.31114694)};
}

static double dist2(yiq a, yiq b)
{
    double dy = a.y - b.y, di = a.i - b.i, dq = a.q - b.q;
    return (0.5053 * dy * dy + 0.299 * di * di + 0.1957 * dq * dq) / YIQ_MAX;
}

/* min over q within s pixels of (x, y) of the squared distance of colour c to image m. */
static double nearest2(yiq c, const yiq *m, int w, int h, int x, int y, int s, double stop)
{
    double best = INFINITY;
    for (int dy = -s; dy <= s; dy++) {
        int yy = y + dy;
        if (yy < 0 || yy >= h) continue;
        for (int dx = -s; dx <= s; dx++) {
            int xx = x + dx;
            if (xx < 0 || xx >= w) continue;
            double d = dist2(c, m[(size_t)yy * w + xx]);
            if (d < best) best = d;
            if (best <= stop) return best;
        }
    }
    return best;
}

hs_status hs_imgdiff(const uint8_t *a, int channels_a, const uint8_t *b, int channels_b, int w, int h,
                     const hs_imgdiff_opts *o, hs_imgdiff_result *r, uint8_t *diff, hs_error *err)
{
    hs_imgdiff_opts def = hs_imgdiff_opts_default();
    if (!o) o = &def;
    if (w <= 0 || h <= 0 || (channels_a != 3 && channels_a != 4) || (channels_b != 3 && channels_b != 4))
        return hs_error_set(err, HS_EINPUT, "imgdiff: bad image (%dx%d, %d and %d channels)", w, h, channels_a,
                            channels_b);
    if (!(o->threshold >= 0 && o->threshold <= 1) || o->shift < 0 || o->shift > 3 || o->max_pixels < 0)
        return hs_error_set(err, HS_EINPUT,
                            "imgdiff: threshold %g, shift %d, max_pixels %ld: expected 0..1, 0..3, >= 0",
                            o->threshold, o->shift, o->max_pixels);
    size_t n = (size_t)w * h;
    yiq *ya = malloc(sizeof *ya * n), *yb = malloc(sizeof *yb * n);
    uint8_t *ca = malloc(3 * n), *cb = malloc(3 * n);
    if (!ya || !yb || !ca || !cb) {
        free(ya), free(yb), free(ca), free(cb);
        return hs_error_set(err, HS_ENOMEM, "imgdiff: out of memory for %dx%d images (%s)", w, h, strerror(ENOMEM));
    }
    for (size_t k = 0; k < n; k++) {
        ya[k] = to_yiq(a, channels_a, k, ca + 3 * k);
        yb[k] = to_yiq(b, channels_b, k, cb + 3 * k);
    }
    *r = (hs_imgdiff_result){.pixels = (long)n, .x0 = -1, .y0 = -1, .x1 = -1, .y1 = -1, .max_x = -1, .max_y = -1};
    double t2 = o->threshold * o->threshold, max2 = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t k = (size_t)y * w + x;
            uint8_t *dp = diff ? diff + 3 * k : NULL;
            if (dp) { /* faded grey copy of a */
                uint8_t g = (uint8_t)lrint(255 - 0.2 * (255 - fmin(255, fmax(0, ya[k].y))));
                dp[0] = dp[1] = dp[2] = g;
            }
            if (!memcmp(ca + 3 * k, cb + 3 * k, 3)) continue;
            r->changed++;
            /* each image must find the other's colour within the shift: the worse of the
             * two directions, computed in full only when needed for max_distance */
            double d1 = nearest2(ya[k], yb, w, h, x, y, o->shift, 0);
            double d2 = nearest2(yb[k], ya, w, h, x, y, o->shift, 0);
            double d = fmax(d1, d2);
            if (d > max2) {
                max2 = d;
                r->max_x = x;
                r->max_y = y;
            }
            if (d > t2) {
                r->differing++;
                if (r->x0 < 0 || x < r->x0) r->x0 = x;
                if (r->x1 < 0 || x > r->x1) r->x1 = x;
                if (r->y0 < 0) r->y0 = y;
                r->y1 = y;
                if (dp) dp[0] = 255, dp[1] = 0, dp[2] = 0;
            } else if (dp) {
                dp[0] = 255, dp[1] = 200, dp[2] = 0;
            }
        }
    r->max_distance = sqrt(max2);
    r->match = r->differing <= o->max_pixels;
    free(ya), free(yb), free(ca), free(cb);
    return HS_OK;
}

/* An input file's read failure: bad input, unless the memory ran out. */
static hs_status read_input(const char *png, long max_pixels, uint8_t **px, int *w, int *h, int *ch, hs_error *err)
{
    hs_status st = hs_png_read_max(png, max_pixels, px, w, h, ch, err);
    if (st && st != HS_ENOMEM) {
        st = HS_EINPUT;
        if (err) err->status = st; /* the message stays png.c's */
    }
    return st;
}

hs_status hs_imgdiff_files(const char *a_png, const char *b_png, const char *diff_png,
                           const hs_imgdiff_opts *o, hs_imgdiff_result *r, hs_error *err)
{
    hs_imgdiff_opts def = hs_imgdiff_opts_default();
    if (!o) o = &def;
    uint8_t *a = NULL, *b = NULL, *d = NULL;
    int wa, ha, cha, wb, hb, chb;
    long lim = o->max_image_pixels > 0 ? o->max_image_pixels : HS_PNG_MAX_PIXELS;
    hs_status st = read_input(a_png, lim, &a, &wa, &ha, &cha, err);
    if (!st) st = read_input(b_png, lim, &b, &wb, &hb, &chb, err);
    if (!st && (wa != wb || ha != hb))
        st = hs_error_set(err, HS_EINPUT, "imgdiff: %s is %dx%d but %s is %dx%d: the sizes must agree", a_png, wa,
                          ha, b_png, wb, hb);
    if (!st && diff_png && !(d = malloc((size_t)3 * wa * ha)))
        st = hs_error_set(err, HS_ENOMEM, "imgdiff %s: out of memory for the %dx%d difference picture (%s)",
                          diff_png, wa, ha, strerror(ENOMEM));
    if (!st) {
        st = hs_imgdiff(a, cha, b, chb, wa, ha, o, r, d, err);
        if (st == HS_ENOMEM && err) { /* name the files */
            char msg[sizeof err->msg];
            snprintf(msg, sizeof msg, "%s", err->msg);
            hs_error_set(err, st, "%s vs %s: %s", a_png, b_png, msg);
        }
    }
    if (!st && d) st = hs_png_write(diff_png, d, wa, ha, 3, 0, 6, err);
    free(a);
    free(b);
    free(d);
    return st;
}

/* cmd_imgdiff.c - `hookswim imgdiff A.png B.png`: the tolerant comparator (imgdiff.h) as a
 * command for regression tests: exit 0 when the images match, 1 when they differ (the
 * report on stdout) or the comparison failed (out of memory, the difference picture not
 * written: a message on stderr, nothing on stdout), 2 on bad input (an option, a
 * missing, damaged or non-PNG file, an image larger than --max-image-pixels, default
 * png.h's HS_PNG_MAX_PIXELS, checked from its header before decoding). */
#include "cli.h"

#include "hookswim/imgdiff.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A number (whole: an integer) in [lo, hi] from the whole of s, else -1 with a message
 * naming the option. */
static int parse_number(const char *opt, const char *s, double lo, double hi, int whole, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = s ? strtod(s, &end) : 0;
    if (!s || end == s || *end || errno || !(v >= lo && v <= hi) || (whole && v != floor(v))) {
        fprintf(stderr, "hookswim: imgdiff %s '%s': expected %s in [%g, %g]\n", opt, s ? s : "",
                whole ? "a whole number" : "a number", lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

int hs_cmd_imgdiff(int argc, char **argv)
{
    const char *files[2] = {NULL, NULL}, *diff = NULL;
    int nfiles = 0;
    hs_imgdiff_opts o = hs_imgdiff_opts_default();
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        double x;
        if (!strcmp(a, "--diff")) {
            if (!v) return hs_cli_bad("imgdiff --diff needs a file name", NULL);
            diff = v, i++;
        } else if (!strcmp(a, "--threshold")) {
            if (parse_number(a, v, 0, 1, 0, &x)) return HS_EXIT_INPUT;
            o.threshold = x, i++;
        } else if (!strcmp(a, "--max-pixels")) {
            if (parse_number(a, v, 0, 1e15, 1, &x)) return HS_EXIT_INPUT;
            o.max_pixels = (long)x, i++;
        } else if (!strcmp(a, "--max-image-pixels")) {
            if (parse_number(a, v, 1, 1e15, 1, &x)) return HS_EXIT_INPUT;
            o.max_image_pixels = (long)x, i++;
        } else if (!strcmp(a, "--shift")) {
            if (parse_number(a, v, 0, 3, 1, &x)) return HS_EXIT_INPUT;
            o.shift = (int)x, i++;
        } else if (a[0] == '-' && a[1]) {
            return hs_cli_bad("imgdiff: unknown option", a);
        } else if (nfiles < 2) {
            files[nfiles++] = a;
        } else {
            return hs_cli_bad("imgdiff takes two images; extra argument", a);
        }
    }
    if (nfiles < 2)
        return hs_cli_bad("usage: hookswim imgdiff A.png B.png [--diff D.png] [--threshold T] "
                          "[--max-pixels K] [--shift S] [--max-image-pixels N]",
                          NULL);
    if (hs_cli_dry_run) return 0; /* the images may be an earlier command's outputs */
    hs_imgdiff_result r;
    hs_error err = {0};
    hs_status st = hs_imgdiff_files(files[0], files[1], diff, &o, &r, &err);
    if (st == HS_EINPUT) {
        fprintf(stderr, "hookswim: %s%s\n", err.msg,
                strstr(err.msg, "exceeds the limit") ? " (--max-image-pixels N allows larger images)" : "");
        return HS_EXIT_INPUT;
    }
    if (st) {
        fprintf(stderr, "hookswim: imgdiff failed: %s\n", err.msg);
        return HS_EXIT_COMPUTE;
    }
    printf("%s vs %s: %ld of %ld pixels differ (threshold %g, shift %d px; %ld changed in place)\n", files[0],
           files[1], r.differing, r.pixels, o.threshold, o.shift, r.changed);
    if (r.max_x >= 0)
        printf("largest difference %.4f at (%d, %d)\n", r.max_distance, r.max_x, r.max_y);
    else
        printf("largest difference 0\n");
    if (r.differing) printf("differences within x %d..%d, y %d..%d\n", r.x0, r.x1, r.y0, r.y1);
    if (diff) printf("difference picture: %s\n", diff);
    printf("%s (at most %ld differing pixels allowed)\n", r.match ? "match" : "DIFFER", o.max_pixels);
    return r.match ? 0 : 1;
}

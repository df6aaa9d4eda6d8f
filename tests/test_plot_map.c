/* plot_map.h: a map of a known field drawn and read back (the colours where they must
 * be, the masked cells' greys, the size), and its refusals. */
#include "hookswim/plot_map.h"
#include "hookswim/png.h"
#include "test_util.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Pixels of colour (r, g, b) within tol per channel. */
static long count(const uint8_t *px, int w, int h, int c, int r, int g, int b, int tol)
{
    long n = 0;
    for (long i = 0; i < (long)w * h; i++) {
        const uint8_t *p = px + c * i;
        n += abs(p[0] - r) <= tol && abs(p[1] - g) <= tol && abs(p[2] - b) <= tol;
    }
    return n;
}

int main(void)
{
    enum { NX = 81, NY = 41 };
    static double v[NX * NY], vx[NX * NY], vy[NX * NY];
    static unsigned char mask[NX * NY];
    long inside = 0;
    for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) {
            int k = NX * j + i;
            double x = 2.0 * i / (NX - 1), y = 1.0 * j / (NY - 1);
            v[k] = pow(10, x); /* 1 .. 100 on the log scale */
            vx[k] = 1;
            vy[k] = 0.5;
            mask[k] = hypot(x - 1, y - 0.6) < 0.2 ? 1 : y < 0.1 ? 2 : 0;
            inside += mask[k] == 1;
        }
    hs_plot_map m = {.nx = NX, .ny = NY, .x0 = 0, .x1 = 2, .y0 = 0, .y1 = 1, .value = v, .mask = mask, .vx = vx,
                     .vy = vy, .log_scale = 1, .vmin = NAN, .vmax = NAN, .xlabel = "x (ā)", .ylabel = "z (ā)",
                     .title = "a test", .bar_label = "|u| (ā/τ̄)"};
    hs_error err = {0};
    hs_status st = hs_plot_map_write("plot_map.png", &m, 1000, 0, &err);
    hs_test(st == HS_OK, "a map of 81 x 41 points written (%s)", st ? err.msg : "ok");
    uint8_t *px = NULL;
    int w = 0, h = 0, c = 0;
    if (!st) st = hs_png_read("plot_map.png", &px, &w, &h, &c, &err);
    if (!st) {
        /* the map's box: 670 x 335 pixels in a page of 1000 x (335 + 155) */
        hs_test(w == 1000 && h == 490, "the page: 1000 x %d pixels (490: the map's aspect and the margins)", h);
        long grey = count(px, w, h, c, 120, 120, 120, 2), below = count(px, w, h, c, 205, 200, 190, 2);
        long dark = count(px, w, h, c, 68, 1, 84, 12), yellow = count(px, w, h, c, 253, 231, 37, 25);
        double cell = (670.0 / (NX - 1)) * (335.0 / (NY - 1)); /* pixels a cell */
        hs_test(fabs(grey / (inside * cell) - 1) < 0.15, "the masked disc: %ld grey pixels, %ld cells of %.0f", grey,
                inside, cell);
        /* rows 0 .. 3 (y < 0.1), the first cut in half by the frame: 3.5 of 40 cell heights */
        double strip = 3.5 / (NY - 1) * 670 * 335;
        hs_test(fabs(below / strip - 1) < 0.15, "the strip below the wall: %ld pixels of its grey, %.0f expected", below,
                strip);
        hs_test(dark > 1000 && yellow > 1000, "viridis from its dark end (%ld pixels) to its yellow (%ld)", dark, yellow);
        hs_test(count(px, w, h, c, 255, 255, 255, 0) > 0.3 * w * h, "a white page around the map");
    }
    free(px);
    /* refusals; nothing left behind */
    hs_plot_map bad = m;
    bad.nx = 1;
    hs_test(hs_plot_map_write("bad.png", &bad, 0, 0, &err) == HS_EINPUT, "a grid of 1 point refused: %s", err.msg);
    bad = m;
    bad.mask = NULL;
    bad.vmin = 1e3; /* (log scale) above everything: still drawn, one colour */
    bad.vmax = 1e4;
    hs_test(hs_plot_map_write("clamped.png", &bad, 600, 0, &err) == HS_OK, "values outside the bar's range are clamped");
    static unsigned char all[NX * NY];
    memset(all, 1, sizeof all);
    bad = m;
    bad.mask = all;
    hs_test(hs_plot_map_write("bad.png", &bad, 0, 0, &err) == HS_EINPUT, "nothing to draw refused: %s", err.msg);
    hs_test(hs_plot_map_write("no_such_dir/m.png", &m, 0, 0, &err) == HS_EIO, "a missing folder: %s", err.msg);
    int temps = 0;
    DIR *dir = opendir(".");
    for (struct dirent *e; dir && (e = readdir(dir));) temps += !strncmp(e->d_name, "bad.png", 7) || !strncmp(e->d_name, "plot_map.png.", 13);
    if (dir) closedir(dir);
    hs_test(temps == 0, "no file or temporary file of a refused map left (%d)", temps);
    return hs_test_summary();
}

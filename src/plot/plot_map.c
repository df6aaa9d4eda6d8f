/* plot_map.c - a scalar on a plane in colour, arrows and masked cells over it (PLplot). */
#include "hookswim/plot_map.h"

#include <plplot.h>

#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

enum { LEVELS = 48, COL_FG = 1, COL_ARROW = 2, COL_INSIDE = 3, COL_BELOW = 4 };

/* PLplot's fatal errors come back here instead of ending the process (as in plot.c). */
static jmp_buf map_jump;
static char map_message[256];
static int map_exit(PLCHAR_VECTOR msg)
{
    snprintf(map_message, sizeof map_message, "%s", msg ? msg : "");
    longjmp(map_jump, 1);
}

/* viridis at five stops (matplotlib's table) */
static void viridis(void)
{
    PLFLT pos[5] = {0, 0.25, 0.5, 0.75, 1};
    PLFLT r[5] = {0.267, 0.229, 0.128, 0.369, 0.993}, g[5] = {0.005, 0.322, 0.567, 0.789, 0.906},
          b[5] = {0.329, 0.546, 0.551, 0.383, 0.144};
    plscmap1n(256);
    plscmap1l(1, 5, pos, r, g, b, NULL);
}

typedef struct job {
    const hs_plot_map *m;
    int w, h;
    double lo, hi; /* the colour range (log10 when log_scale) */
    double **z;    /* z[i][j] */
    double **au, **av, *xg, *yg;
    int ai, aj;    /* arrows */
} job;

static double shade_value(const hs_plot_map *m, size_t k, double lo)
{
    if (m->mask && m->mask[k]) return lo;
    double v = m->value[k];
    if (m->log_scale) v = v > 0 ? log10(v) : lo;
    return isfinite(v) ? v : lo;
}

/* The cells of mask value `which`, painted in colour col. */
static void paint_masked(const hs_plot_map *m, int which, int col)
{
    const double dx = (m->x1 - m->x0) / (m->nx - 1), dy = (m->y1 - m->y0) / (m->ny - 1);
    plcol0(col);
    for (int j = 0; j < m->ny; j++)
        for (int i = 0; i < m->nx; i++) {
            if (m->mask[(size_t)m->nx * j + i] != which) continue;
            double cx = m->x0 + i * dx, cy = m->y0 + j * dy;
            PLFLT px[4] = {fmax(m->x0, cx - dx / 2), fmin(m->x1, cx + dx / 2), 0, 0};
            PLFLT py[4] = {fmax(m->y0, cy - dy / 2), 0, 0, fmin(m->y1, cy + dy / 2)};
            px[2] = px[1];
            px[3] = px[0];
            py[1] = py[0];
            py[2] = py[3];
            plfill(4, px, py);
        }
}

static hs_status paint(const char *file, const job *jb, hs_error *err)
{
    const hs_plot_map *m = jb->m;
    volatile int begun = 0;
    if (setjmp(map_jump)) {
        if (begun) plend();
        plsexit(NULL);
        return hs_error_set(err, HS_EFAIL, "plot %s: PLplot failed: %s", file, map_message);
    }
    plsexit(map_exit);
    plsdev("pngcairo");
    plsfnam(file);
    plspage(0, 0, jb->w, jb->h, 0, 0);
    plscolbg(255, 255, 255);
    begun = 1;
    plinit();
    plscol0(COL_FG, 0, 0, 0);
    plscol0(COL_ARROW, 255, 255, 255);
    plscol0(COL_INSIDE, 120, 120, 120);
    plscol0(COL_BELOW, 205, 200, 190);
    plfont(1);
    viridis();
    plschr(0, jb->w / 1000.0);
    pladv(0);
    /* one scale in x and y: the largest box of the map's aspect inside the margins (in
     * pixels at this text size: the labels left and below, the title above, the colour
     * bar and its labels right) */
    const double ts = jb->w / 1000.0;
    double L = 120 * ts / jb->w, R = 1 - 210 * ts / jb->w, B = 95 * ts / jb->h, T = 1 - 60 * ts / jb->h;
    double aspect = (m->y1 - m->y0) / (m->x1 - m->x0), vw = (R - L) * jb->w, vh = (T - B) * jb->h;
    if (vh > aspect * vw) {
        double c = 0.5 * (B + T), half = 0.5 * aspect * vw / jb->h;
        B = c - half;
        T = c + half;
    } else {
        double c = 0.5 * (L + R), half = 0.5 * vh / aspect / jb->w;
        L = c - half;
        R = c + half;
    }
    plvpor(L, R, B, T);
    plwind(m->x0, m->x1, m->y0, m->y1);
    PLFLT clevel[LEVELS + 1];
    for (int k = 0; k <= LEVELS; k++) clevel[k] = jb->lo + (jb->hi - jb->lo) * k / LEVELS;
    plshades((PLFLT_MATRIX)jb->z, m->nx, m->ny, NULL, m->x0, m->x1, m->y0, m->y1, clevel, LEVELS + 1, 0, 0, 0,
             plfill, 1, NULL, NULL);
    if (m->mask) {
        paint_masked(m, 2, COL_BELOW);
        paint_masked(m, 1, COL_INSIDE);
    }
    if (jb->au) {
        PLcGrid cg = {.xg = jb->xg, .yg = jb->yg, .nx = jb->ai, .ny = jb->aj};
        plcol0(COL_ARROW);
        plwidth(1);
        plvect((PLFLT_MATRIX)jb->au, (PLFLT_MATRIX)jb->av, jb->ai, jb->aj, 1.0, pltr1, &cg);
    }
    plcol0(COL_FG);
    plbox("bcnst", 0, 0, "bcnstv", 0, 0);
    pllab(m->xlabel ? m->xlabel : "", m->ylabel ? m->ylabel : "", "");
    if (m->title) plmtex("t", 1.2, 0.5, 0.5, m->title);
    PLFLT bw, bh;
    PLINT lopt[1] = {PL_COLORBAR_LABEL_RIGHT}, nval[1] = {LEVELS + 1}, sub[1] = {0};
    PLFLT ticks[1] = {0};
    const char *labels[1] = {m->bar_label ? m->bar_label : ""};
    const char *axis[1] = {m->log_scale ? "bcvtml" : "bcvtm"};
    const PLFLT *vals[1] = {clevel};
    plcolorbar(&bw, &bh, PL_COLORBAR_SHADE, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE |
               PL_POSITION_VIEWPORT, 0.02, 0, 0.03, 1.0, 0, COL_FG, 1, 0, 0, 0, 0, 1, lopt, labels, 1, axis, ticks,
               sub, nval, vals);
    plend();
    plsexit(NULL);
    return HS_OK;
}

/* The arrays PLplot draws: the shades z[i][j] and, on every (si, sj)-th point, arrows of
 * length 0.7 of their spacing along the in-plane direction. */
static int prepare(job *jb)
{
    const hs_plot_map *m = jb->m;
    jb->z = calloc((size_t)m->nx, sizeof(double *));
    if (!jb->z) return -1;
    for (int i = 0; i < m->nx; i++) {
        if (!(jb->z[i] = malloc(sizeof(double) * (size_t)m->ny))) return -1;
        for (int j = 0; j < m->ny; j++)
            jb->z[i][j] = fmin(jb->hi, fmax(jb->lo, shade_value(m, (size_t)m->nx * j + i, jb->lo)));
    }
    if (!m->vx || !m->vy) return 0;
    const double dx = (m->x1 - m->x0) / (m->nx - 1), dy = (m->y1 - m->y0) / (m->ny - 1);
    int si = m->nx / (m->arrows > 0 ? m->arrows : 24);
    si = si < 1 ? 1 : si;
    int sj = (int)lround(si * dx / dy);
    sj = sj < 1 ? 1 : sj;
    jb->ai = (m->nx - 1) / si + 1;
    jb->aj = (m->ny - 1) / sj + 1;
    const double len = 0.7 * fmin(si * dx, sj * dy);
    jb->xg = malloc(sizeof(double) * (size_t)jb->ai);
    jb->yg = malloc(sizeof(double) * (size_t)jb->aj);
    jb->au = calloc((size_t)jb->ai, sizeof(double *));
    jb->av = calloc((size_t)jb->ai, sizeof(double *));
    if (!jb->xg || !jb->yg || !jb->au || !jb->av) return -1;
    double smax = 0; /* arrows only where the flow is more than rounding (not on a wall) */
    for (size_t k = 0; k < (size_t)m->nx * m->ny; k++)
        if (!m->mask || !m->mask[k]) smax = fmax(smax, hypot(m->vx[k], m->vy[k]));
    for (int j = 0; j < jb->aj; j++) jb->yg[j] = m->y0 + j * sj * dy;
    for (int a = 0; a < jb->ai; a++) {
        jb->xg[a] = m->x0 + a * si * dx;
        jb->au[a] = malloc(sizeof(double) * (size_t)jb->aj);
        jb->av[a] = malloc(sizeof(double) * (size_t)jb->aj);
        if (!jb->au[a] || !jb->av[a]) return -1;
        for (int b = 0; b < jb->aj; b++) {
            size_t k = (size_t)m->nx * (b * sj) + a * si;
            double u = m->vx[k], v = m->vy[k], s = hypot(u, v);
            int shown = (!m->mask || !m->mask[k]) && s > 1e-9 * smax && isfinite(s);
            jb->au[a][b] = shown ? len * u / s : 0;
            jb->av[a][b] = shown ? len * v / s : 0;
        }
    }
    return 0;
}

static void release(job *jb)
{
    for (int i = 0; jb->z && i < jb->m->nx; i++) free(jb->z[i]);
    for (int a = 0; jb->au && a < jb->ai; a++) free(jb->au[a]);
    for (int a = 0; jb->av && a < jb->ai; a++) free(jb->av[a]);
    free(jb->z);
    free(jb->au);
    free(jb->av);
    free(jb->xg);
    free(jb->yg);
}

hs_status hs_plot_map_write(const char *png_path, const hs_plot_map *m, int width, int height,
                            hs_error *err)
{
    if (m->nx < 2 || m->ny < 2 || !m->value || !(m->x1 > m->x0) || !(m->y1 > m->y0))
        return hs_error_set(err, HS_EINPUT, "plot %s: a map needs a grid of 2 x 2 points or more over a box", png_path);
    job jb = {.m = m, .w = width > 0 ? width : 1200, .lo = INFINITY, .hi = -INFINITY};
    double aspect = (m->y1 - m->y0) / (m->x1 - m->x0);
    if (jb.w < 400 || jb.w > 8000 || (height && (height < 200 || height > 8000)))
        return hs_error_set(err, HS_EINPUT, "plot %s: %d x %d pixels (400 to 8000 wide, 200 to 8000 high)", png_path,
                            jb.w, height);
    /* the margins of paint() about the map's box, 330 and 155 pixels a 1000 wide */
    const double ts = jb.w / 1000.0;
    jb.h = height > 0 ? height : 2 * (int)fmin(4000, fmax(100, 0.5 * ((jb.w - 330 * ts) * aspect + 155 * ts)));
    for (size_t k = 0; k < (size_t)m->nx * m->ny; k++) {
        if (m->mask && m->mask[k]) continue;
        double v = m->value[k];
        if (m->log_scale) v = v > 0 ? log10(v) : NAN;
        if (!isfinite(v)) continue;
        jb.lo = fmin(jb.lo, v);
        jb.hi = fmax(jb.hi, v);
    }
    if (isfinite(m->vmin)) jb.lo = m->log_scale ? log10(m->vmin) : m->vmin;
    if (isfinite(m->vmax)) jb.hi = m->log_scale ? log10(m->vmax) : m->vmax;
    if (!(jb.hi >= jb.lo) || !isfinite(jb.lo) || !isfinite(jb.hi))
        return hs_error_set(err, HS_EINPUT, "plot %s: no value of the map to draw", png_path);
    if (jb.hi == jb.lo) jb.hi = jb.lo + 1;
    hs_status st = HS_OK;
    size_t len = strlen(png_path);
    char *tmp = malloc(len + 8);
    if (prepare(&jb) || !tmp) {
        st = hs_error_set(err, HS_ENOMEM, "plot %s: out of memory", png_path);
    } else {
        snprintf(tmp, len + 8, "%s.XXXXXX", png_path);
        int fd = mkstemp(tmp);
        struct stat sb;
        if (fd < 0) st = hs_error_set(err, HS_EIO, "plot %s: cannot write there: %s", png_path, strerror(errno));
        else if (close(fd), (st = paint(tmp, &jb, err))) unlink(tmp);
        else if (stat(tmp, &sb) || !sb.st_size || chmod(tmp, 0644) || rename(tmp, png_path)) {
            st = hs_error_set(err, HS_EIO, "plot %s: not written (%s)", png_path, errno ? strerror(errno) : "empty");
            unlink(tmp);
        }
    }
    free(tmp);
    release(&jb);
    return st;
}

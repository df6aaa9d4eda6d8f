/* figure.c - the table of figures and what they share: output paths, CSV and scene files,
 * timing.  The figures themselves are in fig_*.c. */
#include "figure_impl.h"

#include "hookswim/fileio.h"
#include "hookswim/sweep.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static const struct {
    hs_figure_info info;
    hs_status (*make)(fig_ctx *c, hs_error *err);
    int redraws; /* its CSV holds all it draws: --redraw draws it again from that alone */
} FIGURES[] = {
#ifdef HS_FIGURE_PICTURES
    {{"fig1", "the model's geometry: body, hook, helix, e^B and e^T (renderer)"}, hs_fig1, 0},
    {{"fig2", "rigid hook against the flexible hook at its steady state, psi between e^B and e^T (renderer)"}, hs_fig2, 0},
#endif
    {{"fig3", "psi against time from the straight hook at k^H = 0.5, 0.6, 1 (shape A, free space)"}, hs_fig3, 0},
#ifdef HS_FIGURE_PICTURES
    {{"fig4", "swimmers of Fig. 3 (k^H = 1 and 0.5) at the start and the end, the path of x^B (renderer)"}, hs_fig4, 0},
#endif
    {{"fig5", "steady hook against k^H: psi*, the stability Lambda, U*/U_R; shapes A and B"}, hs_fig5, 0},
    {{"fig6", "steady psi* and U* against the hook length L^H at k^H = 1, shape A"}, hs_fig6, 0},
    {{"fig7", "h and psi against time of the k^H = 1 swimmer above the wall (shape A)"}, hs_fig7, 0},
    {{"fig8", "near-wall swimming against k^H, shape A: psi and h over the last periods, verdicts"}, hs_fig8, 1},
    {{"fig9", "near-wall swimming against k^H, shape B: psi and h over the last periods, verdicts"}, hs_fig9, 1},
    {{"fig8-continued", "Fig. 8 from the outcome map's continued row: each k^H from its neighbour's settled orbit"},
     hs_fig8_continued, 1},
    {{"fig9-continued", "Fig. 9 from the outcome map's continued row (shape B): each k^H from its neighbour's orbit"},
     hs_fig9_continued, 1},
#ifdef HS_FIGURE_PICTURES
    {{"fig10", "two near-wall orbits of Fig. 8's study (k^H = 0.7 and 2), drop-lines to the wall (renderer)"}, hs_fig10, 0},
    {{"fig10-continued", "Fig. 10 from the continued row: its points nearest k^H = 0.7 and 2 (0.65, 2) (renderer)"},
     hs_fig10_continued, 0},
#endif
    {{"outcome-map", "near-wall verdicts of shapes A and B over k^H 0.6-2.5 against the start (h0 = 1-2, continued)"},
     hs_fig_outcome_map, 0},
};
enum { N_FIGURES = (int)(sizeof FIGURES / sizeof FIGURES[0]) };

const hs_figure_info *hs_figure_list(int *n)
{
    static hs_figure_info list[N_FIGURES];
    for (int i = 0; i < N_FIGURES; i++) list[i] = FIGURES[i].info;
    *n = N_FIGURES;
    return list;
}

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

hs_status hs_figure_make(const char *name, const hs_figure_opts *o, hs_figure_result *r, hs_error *err)
{
    memset(r, 0, sizeof *r);
    for (int i = 0; i < N_FIGURES; i++) {
        if (strcmp(FIGURES[i].info.name, name)) continue;
        if (o->redraw && !FIGURES[i].redraws)
            return hs_error_set(err, HS_EINPUT, "figure %s: --redraw is for fig8 and fig9 and their -continued forms "
                                "(their CSV holds all they draw); redraw this one from its runs with --partial", name);
        fig_ctx c = {.o = o, .name = name, .r = r};
        snprintf(r->png, sizeof r->png, "%s/%s.png", o->out_dir, name);
        snprintf(r->csv, sizeof r->csv, "%s/%s.csv", o->out_dir, name);
        double t0 = now();
        hs_status st = FIGURES[i].make(&c, err);
        r->seconds = now() - t0;
        return st;
    }
    return hs_error_set(err, HS_EINPUT, "figure %s: no such figure (hookswim figure --list)", name);
}

void fig_progress(fig_ctx *c, double fraction, const char *fmt, ...)
{
    if (!c->o->progress) return;
    char what[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    c->o->progress(c->o->user, c->name, what, fraction);
}

void fig_path(const fig_ctx *c, const char *suffix, char *buf, size_t n)
{
    snprintf(buf, n, "%s/%s%s", c->o->out_dir, c->name, suffix);
}

hs_status fig_write_text(const fig_ctx *c, const char *suffix, const char *text, hs_error *err)
{
    char path[1100];
    fig_path(c, suffix, path, sizeof path);
    return hs_file_write_atomic(path, text, strlen(text), err);
}

hs_status fig_write_scene(const fig_ctx *c, const char *suffix, const hs_scene *sc, const char *comment,
                          hs_error *err)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return hs_error_set(err, HS_ENOMEM, "figure: out of memory");
    if (comment) fprintf(f, "; %s\n", comment);
    hs_scene_write(sc, f);
    fclose(f);
    hs_status st = fig_write_text(c, suffix, buf, err);
    free(buf);
    return st;
}

int fig_psi_keep(const hs_sweep_point *p, void *user)
{
    fig_psi_curve *c = user;
    if (c->n == 64 || !p->steady.converged) return 0;
    int i = c->n++;
    for (; i > 0 && c->k[i - 1] > p->value; i--) c->k[i] = c->k[i - 1], c->psi[i] = c->psi[i - 1];
    c->k[i] = p->value;
    c->psi[i] = p->steady.psi_star;
    return 0;
}

double fig_psi_at(const fig_psi_curve *c, double k)
{
    for (int i = 0; i < c->n; i++)
        if (fabs(c->k[i] - k) < 1e-9) return c->psi[i];
    return NAN;
}

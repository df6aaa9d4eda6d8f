/* figure_impl.h - what the figures of fig_*.c share (private to src/figure). */
#ifndef HOOKSWIM_FIGURE_IMPL_H
#define HOOKSWIM_FIGURE_IMPL_H

#include "hookswim/figure.h"
#include "hookswim/plot.h"
#include "hookswim/scene.h"

#include <stddef.h>

typedef struct fig_ctx {
    const hs_figure_opts *o;
    const char *name;
    hs_figure_result *r;
} fig_ctx;

/* Progress to the caller's callback (fraction 0..1 of the figure). */
void fig_progress(fig_ctx *c, double fraction, const char *fmt, ...);

/* OUT/NAME<suffix>, e.g. suffix ".svg" or "_A.ini". */
void fig_path(const fig_ctx *c, const char *suffix, char *buf, size_t n);

/* OUT/NAME<suffix> := text (written whole or not at all). */
hs_status fig_write_text(const fig_ctx *c, const char *suffix, const char *text, hs_error *err);

/* OUT/NAME<suffix> := the resolved scene, after a comment line. */
hs_status fig_write_scene(const fig_ctx *c, const char *suffix, const hs_scene *sc, const char *comment,
                          hs_error *err);

hs_status hs_fig3(fig_ctx *c, hs_error *err);
hs_status hs_fig5(fig_ctx *c, hs_error *err);
hs_status hs_fig6(fig_ctx *c, hs_error *err);
hs_status hs_fig7(fig_ctx *c, hs_error *err);
hs_status hs_fig8(fig_ctx *c, hs_error *err);
hs_status hs_fig9(fig_ctx *c, hs_error *err);

#endif

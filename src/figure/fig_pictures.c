/* fig_pictures.c - the figures that are pictures, drawn by the off-screen renderer through
 * the movie module: Fig. 1 (the model's geometry), Fig. 2 (rigid against flexible hook,
 * e^B and e^T drawn), Fig. 4 (swimmers at the start and the end of Fig. 3's runs with the
 * path of x^B) and Fig. 10 (two near-wall orbits of Fig. 8's study with drop-lines).
 * Panels side by side are composed into one PNG. */
#include "figure_impl.h"

#include "hookswim/csv.h"
#include "hookswim/movie.h"
#include "hookswim/plot.h"
#include "hookswim/png.h"
#include "hookswim/steady.h"
#include "hookswim/study.h"
#include "hookswim/swimmer.h"
#include "hookswim/text.h"
#include "hookswim/vec3.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { PW = 800, PH = 500 };

/* World points whose pixels a still reports, for its labels: p[i] in the main view, or in
 * the close-up of the junction where inset[i]; seen[i] = 0 where it is not in view. */
typedef struct still_points {
    int n;
    const double (*p)[3];
    const int *inset;
    double (*px)[2];
    int *seen;
} still_points;

/* Draws the still at time t of the states samples[n] (in time order) of a swimmer of
 * scene sc into png; sp (or NULL): points to project as it is drawn. */
static hs_status still(const hs_scene *sc, const hs_movie_sample *samples, long n, double t, const char *png,
                       hs_camera_mode cam, const hs_camera *view, int axes, double drop_every, still_points *sp,
                       hs_error *err)
{
    hs_swimmer *s = NULL;
    hs_dynamics *d = NULL;
    hs_movie *m = NULL;
    hs_status st = hs_swimmer_create(&sc->swimmer, &s, err);
    if (!st) st = hs_dynamics_create_pose_only(s, &d, err);
    hs_movie_opts o = {.width = PW, .height = PH, .camera = cam, .view = view, .path = 1, .overlay = 1,
                       .wall = sc->wall.enabled, .axes = axes, .drop_every = drop_every, .still_path = png,
                       .still_time = t};
    if (!st) st = hs_movie_create(&o, d, &m, err);
    for (long i = 0; i < n && !st; i++) {
        st = hs_movie_feed(m, &samples[i], err);
        if (samples[i].t >= t) break;
    }
    for (int i = 0; sp && m && !st && i < sp->n; i++) sp->seen[i] = hs_movie_project(m, sp->p[i], sp->inset[i], sp->px[i]);
    if (m) {
        hs_status st2 = hs_movie_close(m, 0, st ? NULL : err);
        if (!st) st = st2;
    }
    hs_dynamics_free(d);
    hs_swimmer_free(s);
    return st;
}

/* The states of point i of study s (its trajectory.csv; the point must be done). */
static hs_status point_samples(const fig_ctx *c, const hs_study *s, int i, hs_movie_sample **out, long *n,
                               hs_error *err)
{
    hs_csv t;
    hs_status st = fig_point_trajectory(c, s, i, hs_movie_columns, HS_MOVIE_COLUMNS, HS_CSV_FINITE | HS_CSV_INCREASING,
                                        &t, err);
    if (st) return st;
    *out = malloc(sizeof **out * (size_t)t.rows);
    if (!*out) {
        hs_csv_free(&t);
        return hs_error_set(err, HS_ENOMEM, "figure: out of memory");
    }
    for (long r = 0; r < t.rows; r++) hs_movie_sample_from_row(t.v + (size_t)HS_MOVIE_COLUMNS * r, &(*out)[r]);
    *n = t.rows;
    hs_csv_free(&t);
    return HS_OK;
}

/* A fixed camera from azimuth -65 and elevation 30 degrees that takes in the whole path
 * of x^B in samples[n] with the swimmer at either end (reach: its length from x^B) and
 * the wall below it. */
static hs_camera orbit_view(const hs_movie_sample *smp, long n, double reach)
{
    double lo[3] = {INFINITY, INFINITY, 0}, hi[3] = {-INFINITY, -INFINITY, 0};
    for (long i = 0; i < n; i++)
        for (int k = 0; k < 3; k++) lo[k] = fmin(lo[k], smp[i].x[k]), hi[k] = fmax(hi[k], smp[i].x[k]);
    hs_camera c = {.mode = HS_CAMERA_FIXED, .fov = 30};
    double r = 0;
    for (int k = 0; k < 3; k++) {
        c.target[k] = 0.5 * (lo[k] + hi[k]);
        r += 0.25 * (hi[k] - lo[k]) * (hi[k] - lo[k]);
    }
    double d = 0.8 * (sqrt(r) + reach) / tan(0.5 * c.fov * M_PI / 180); /* the frame is wider than high */
    const double az = -65 * M_PI / 180, el = 30 * M_PI / 180;
    hs_v3_set(c.eye, c.target[0] + d * cos(el) * cos(az), c.target[1] + d * cos(el) * sin(az),
              c.target[2] + d * sin(el));
    hs_v3_set(c.up, 0, 0, 1);
    return c;
}

/* OUT/NAME.png := the panels pngs[n] in a grid of cols columns (all PW x PH), the first
 * `labelled` of them labelled (a), (b), ... in their bottom-right corners when there are
 * several (the later ones, plots, carry their letters in their titles). */
static hs_status compose(fig_ctx *c, char pngs[][1200], int n, int cols, int labelled, hs_error *err)
{
    int rows = (n + cols - 1) / cols, W = cols * PW, H = rows * PH;
    uint8_t *img = malloc((size_t)4 * W * H); /* RGBA: the labels are drawn into it */
    if (!img) return hs_error_set(err, HS_ENOMEM, "figure: out of memory");
    memset(img, 255, (size_t)4 * W * H);
    hs_status st = HS_OK;
    for (int k = 0; k < n && !st; k++) {
        uint8_t *px = NULL;
        int w, h, ch;
        if ((st = hs_png_read(pngs[k], &px, &w, &h, &ch, err))) break;
        int x0 = (k % cols) * PW, y0 = (k / cols) * PH;
        for (int y = 0; y < h && y < PH; y++)
            for (int x = 0; x < w && x < PW; x++)
                memcpy(img + 4 * ((size_t)(y0 + y) * W + x0 + x), px + (size_t)ch * ((size_t)y * w + x), 3);
        free(px);
        remove(pngs[k]);
    }
    hs_text *t = NULL;
    if (!st && n > 1 && !(st = hs_text_create(HS_TEXT_DEFAULT_FONT, PH / 14, &t, err))) {
        const uint8_t ink[3] = {20, 26, 36};
        for (int k = 0; k < labelled; k++) {
            char label[8];
            snprintf(label, sizeof label, "(%c)", 'a' + k);
            int x0 = (k % cols) * PW, y0 = (k / cols) * PH, lh = hs_text_line_height(t);
            hs_text_draw(t, img, W, H, x0 + PW - 2 * lh, y0 + PH - lh / 2, label, ink);
        }
        hs_text_free(t);
    }
    for (size_t i = 0; i < (size_t)W * H; i++) memmove(img + 3 * i, img + 4 * i, 3); /* RGB */
    if (!st) st = hs_png_write(c->r->png, img, W, H, 3, 0, 6, err);
    free(img);
    return st;
}

/* The swimmer of scene sc at rest at the origin, its hook steady (Kirchhoff) or rigid. */
static hs_status resting(const hs_scene *sc, hs_movie_sample *smp, double *psi, hs_error *err)
{
    memset(smp, 0, sizeof *smp);
    hs_m3_identity(smp->Q);
    smp->h.m[2] = -sc->swimmer.motor_torque;
    *psi = 0;
    if (sc->swimmer.hook_model == HS_HOOK_RIGID) return HS_OK;
    hs_swimmer *s = NULL;
    hs_dynamics *d = NULL;
    hs_bem_opts bo = hs_bem_opts_default();
    bo.layer = sc->quad;
    hs_steady res;
    int newton = 0;
    const hs_hook_state guess = hs_steady_default_guess();
    const hs_swimmer_params *p = &sc->swimmer;
    hs_status st = hs_swimmer_create(p, &s, err);
    if (!st) st = hs_dynamics_create(s, &bo, &d, err);
    if (!st) st = hs_steady_continue(d, p->hook_gamma, p->hook_length, p->hook_stiffness, 1.0, &guess, &res, &newton, err);
    if (!st) smp->h = res.h, *psi = res.psi_star;
    hs_dynamics_free(d);
    hs_swimmer_free(s);
    return st;
}

/* Figs. 1 and 2: the swimmer at rest; fig2 adds the rigid-hook model beside it. */
/* A line of width 2 from a to b (pixels) into the RGBA image. */
static void line2d(uint8_t *rgba, int W, int H, const double a[2], const double b[2], const uint8_t rgb[3])
{
    const double L = hypot(b[0] - a[0], b[1] - a[1]);
    for (int i = 0, n = (int)ceil(2 * L) + 1; i <= n; i++) {
        const double x = a[0] + (b[0] - a[0]) * i / n, y = a[1] + (b[1] - a[1]) * i / n;
        for (int dy = 0; dy < 2; dy++)
            for (int dx = 0; dx < 2; dx++) {
                const int px = (int)x + dx, py = (int)y + dy;
                if (px >= 0 && px < W && py >= 0 && py < H) memcpy(rgba + 4 * ((size_t)py * W + px), rgb, 3);
            }
    }
}

/* Fig. 1: the swimmer of scene sc at rest (smp) drawn into png and labelled: x^B, e^B and
 * e^T at their arrows' tips (the lower label below its arrow, so that neither hides the
 * other), psi beyond the tips between them (its value is in the overlay line), the body's
 * semi-axes a and b as lines from its centre, and the hook in the close-up. */
static hs_status model_picture(const hs_scene *sc, const hs_movie_sample *smp, const char *png, hs_error *err)
{
    hs_swimmer *s = NULL;
    hs_dynamics *d = NULL;
    hs_hook_pose pose;
    hs_status st = hs_swimmer_create(&sc->swimmer, &s, err);
    if (!st) st = hs_dynamics_create_pose_only(s, &d, err);
    if (!st) st = hs_dynamics_pose(d, &smp->h, &pose, NULL, err);
    if (st) {
        hs_dynamics_free(d);
        hs_swimmer_free(s);
        return st;
    }
    /* the still's frame: x^B at the origin, e^B along x (resting), arrows as long as the helix */
    const double a = s->a, b = s->b, L = s->helix.z_end;
    enum { XB, EB, ET, PSI, CENTRE, POLE, TOP, HOOK, NP };
    double p[NP][3] = {{0, 0, 0}, {L, 0, 0}, {0}, {0}, {-a, 0, 0}, {-2 * a, 0, 0}, {-a, 0, b}, {0}};
    for (int k = 0; k < 3; k++) {
        p[ET][k] = L * pose.eT[k];
        p[HOOK][k] = 0.5 * pose.XT[k];
    }
    hs_dynamics_free(d);
    hs_swimmer_free(s);
    int inset[NP] = {0, 0, 0, 0, 0, 0, 0, 1}, seen[NP];
    double px[NP][2];
    still_points sp = {NP, (const double (*)[3])p, inset, px, seen};
    if ((st = still(sc, smp, 1, 0, png, HS_CAMERA_FOLLOW, NULL, 1, 0, &sp, err))) return st;
    uint8_t *img = NULL, *rgba = NULL;
    int w, h, ch;
    hs_text *t = NULL;
    if ((st = hs_png_read(png, &img, &w, &h, &ch, err))) return st;
    if (!(rgba = malloc((size_t)4 * w * h))) st = hs_error_set(err, HS_ENOMEM, "fig1: out of memory");
    if (!st) st = hs_text_create(HS_TEXT_DEFAULT_FONT, h / 22, &t, err);
    if (!st) {
        for (size_t i = 0; i < (size_t)w * h; i++) {
            memcpy(rgba + 4 * i, img + (size_t)ch * i, 3);
            rgba[4 * i + 3] = 255;
        }
        const uint8_t ink[3] = {20, 26, 36};
        const int lh = hs_text_line_height(t);
        /* the arrows' labels: the lower tip's below it, the upper's above */
        const int et_low = px[ET][1] > px[EB][1];
        const struct {
            int i, dx, dy;
            const char *text;
        } labels[] = {
            {XB, -lh, 3 * lh / 2, "x\xe1\xb4\xae"},
            {EB, lh / 3, et_low ? -lh / 2 : 3 * lh / 2, "e\xe1\xb4\xae"},
            {ET, lh / 3, et_low ? 3 * lh / 2 : -lh / 2, "e\xe1\xb5\x80"},
            {PSI, 0, 0, NULL},
            {HOOK, -2 * lh, -lh, "hook"},
        };
        for (size_t k = 0; k < sizeof labels / sizeof labels[0]; k++) {
            const int i = labels[k].i;
            if (!seen[i]) continue;
            if (labels[k].text) {
                hs_text_draw(t, rgba, w, h, (int)px[i][0] + labels[k].dx, (int)px[i][1] + labels[k].dy, labels[k].text, ink);
            } else if (seen[ET]) { /* psi, beyond the tips, between their labels */
                const double mx = fmax(px[EB][0], px[ET][0]) + 2 * lh, my = 0.5 * (px[EB][1] + px[ET][1]);
                hs_text_draw(t, rgba, w, h, (int)mx, (int)my + lh / 3, "\xcf\x88", ink);
            }
        }
        /* the semi-axes, from the body's centre */
        if (seen[CENTRE] && seen[POLE] && seen[TOP]) {
            line2d(rgba, w, h, px[CENTRE], px[POLE], ink);
            line2d(rgba, w, h, px[CENTRE], px[TOP], ink);
            hs_text_draw(t, rgba, w, h, (int)(0.5 * (px[CENTRE][0] + px[POLE][0])), (int)(0.5 * (px[CENTRE][1] + px[POLE][1])) - lh / 3, "a", ink);
            hs_text_draw(t, rgba, w, h, (int)(0.5 * (px[CENTRE][0] + px[TOP][0])) + lh / 4, (int)(0.5 * (px[CENTRE][1] + px[TOP][1])), "b", ink);
        }
        st = hs_png_write(png, rgba, w, h, 4, 0, 6, err);
    }
    hs_text_free(t);
    free(rgba);
    free(img);
    return st;
}

static hs_status geometry(fig_ctx *c, int both, hs_error *err)
{
    const char *models[2] = {"hook.model=kirchhoff", "hook.model=rigid"};
    char pngs[2][1200];
    double psi[2] = {0, 0};
    hs_status st = HS_OK;
    int n = both ? 2 : 1;
    for (int k = 0; k < n && !st; k++) {
        const char *sets[2] = {models[both ? 1 - k : 0], c->o->quick ? "mesh.nodes=200" : "mesh.nodes=550"};
        hs_scene sc;
        if ((st = hs_scene_load(&sc, NULL, sets, 2, err))) break;
        hs_movie_sample smp;
        if ((st = resting(&sc, &smp, &psi[both ? 1 - k : 0], err))) break;
        char suffix[32];
        snprintf(suffix, sizeof suffix, "_panel%d.png", k);
        fig_path(c, suffix, pngs[k], sizeof pngs[k]);
        if (both) {
            if ((st = still(&sc, &smp, 1, 0, pngs[k], HS_CAMERA_FOLLOW, NULL, 1, 0, NULL, err))) break;
        } else if ((st = model_picture(&sc, &smp, pngs[k], err))) {
            break;
        }
        snprintf(suffix, sizeof suffix, "_%s.ini", sc.swimmer.hook_model == HS_HOOK_RIGID ? "rigid" : "kirchhoff");
        st = fig_write_scene(c, suffix, &sc, "drawn at rest: x^B at the origin, e^B along x", err);
    }
    if (!st) st = compose(c, pngs, n, n, n, err);
    if (!st) {
        char csv[256];
        snprintf(csv, sizeof csv, "model,psi\nkirchhoff,%.10g\nrigid,0\n", psi[0]);
        st = fig_write_text(c, ".csv", csv, err);
    }
    if (!st)
        snprintf(c->r->summary, sizeof c->r->summary,
                 "%sshape A with the elastic hook at its steady state, k^H = 1: psi* = %.4f between e^B (purple) and "
                 "e^T (teal) (paper ~0.13)%s",
                 both ? "(a) the rigid hook, e^T = e^B; (b) " : "", psi[0], "");
    return st;
}

hs_status hs_fig1(fig_ctx *c, hs_error *err) { return geometry(c, 0, err); }
hs_status hs_fig2(fig_ctx *c, hs_error *err) { return geometry(c, 1, err); }

/* Fig. 4: the k^H = 1 (stable) and 0.5 swimmers of Fig. 3 at its start and end. */
hs_status hs_fig4(fig_ctx *c, hs_error *err)
{
    char ini[1024];
    fig3_study_ini(c->o->quick, ini, sizeof ini);
    hs_study s;
    hs_status st = fig_run_study(c, "fig3", ini, NULL, 0, &s, err);
    if (st) return st;
    const int points[2] = {2, 0}; /* k^H = 1, 0.5 */
    char pngs[4][1200];
    double t_end[2] = {0, 0};
    for (int k = 0; k < 2 && !st; k++) {
        hs_movie_sample *smp = NULL;
        long n = 0;
        hs_scene sc;
        if ((st = point_samples(c, &s, points[k], &smp, &n, err))) break;
        t_end[k] = smp[n - 1].t;
        st = hs_study_point_scene(&s, points[k], &sc, err);
        for (int j = 0; j < 2 && !st; j++) {
            char suffix[32];
            snprintf(suffix, sizeof suffix, "_panel%d.png", 2 * k + j);
            fig_path(c, suffix, pngs[2 * k + j], sizeof pngs[2 * k + j]);
            st = still(&sc, smp, n, j ? t_end[k] : 0, pngs[2 * k + j], HS_CAMERA_FIXED, NULL, 1, 0, NULL, err);
        }
        if (!st) {
            char suffix[32];
            snprintf(suffix, sizeof suffix, "_kH%g.ini", s.values[points[k]]);
            st = fig_write_scene(c, suffix, &sc, "fig4: a point of fig3's study", err);
        }
        free(smp);
    }
    if (!st) st = compose(c, pngs, 4, 2, 4, err);
    if (!st) st = fig_write_text(c, ".csv", "row,k_H,t_left,t_right\n", err);
    if (!st)
        snprintf(c->r->summary, sizeof c->r->summary,
                 "top: k^H = 1, bottom: k^H = 0.5, each at t = 0 (left, the straight hook) and t = %.3g tau (right, "
                 "the path of x^B since 0); data: fig3.csv",
                 t_end[0]);
    return st;
}

/* Fig. 10: two near-wall orbits of fig8's study (k^H = 0.7 and 2; quick: its one point). */
/* Fig. 10's lower panels: the path of x^B of point i seen from above (y against x, the
 * same scale on both axes), its start and end marked, titled with its panel letter, into
 * png (PW x PH). */
static hs_status xy_projection(fig_ctx *c, const hs_study *s, int i, const hs_movie_sample *smp, long n, char letter,
                               char png[1200], hs_error *err)
{
    double *x = malloc(sizeof *x * (size_t)(n + 4)), *y = x ? malloc(sizeof *y * (size_t)(n + 4)) : NULL;
    if (!y) {
        free(x);
        return hs_error_set(err, HS_ENOMEM, "fig10: out of memory");
    }
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (long k = 0; k < n; k++) {
        x[k] = smp[k].x[0], y[k] = smp[k].x[1];
        lo[0] = fmin(lo[0], x[k]), hi[0] = fmax(hi[0], x[k]), lo[1] = fmin(lo[1], y[k]), hi[1] = fmax(hi[1], y[k]);
    }
    double *ends_x = x + n, *ends_y = y + n; /* the start and the end */
    ends_x[0] = x[0], ends_y[0] = y[0], ends_x[1] = x[n - 1], ends_y[1] = y[n - 1];
    /* equal scales: the axes' spans in the ratio of the plot box (about 1.45 : 1 here) */
    const double aspect = 1.45, cx = 0.5 * (lo[0] + hi[0]), cy = 0.5 * (lo[1] + hi[1]);
    double half_y = 0.55 * fmax(hi[1] - lo[1], (hi[0] - lo[0]) / aspect);
    if (!(half_y > 0)) half_y = 1;
    char title[96];
    snprintf(title, sizeof title, "(%c) k\xe1\xb4\xb4 = %g: x\xe1\xb4\xae from above", letter, s->values[i]);
    hs_plot_series ser[2] = {{.x = x, .y = y, .n = (int)n, .label = "path of x\xe1\xb4\xae", .colour = 0},
                             {.x = ends_x, .y = ends_y, .n = 2, .label = "start, end", .colour = 1,
                              .style = HS_PLOT_POINTS}};
    hs_plot_panel p = {.xlabel = "x / \xc4\x81", .ylabel = "y / \xc4\x81", .title = title, .series = ser, .n_series = 2,
                       .xmin = cx - aspect * half_y, .xmax = cx + aspect * half_y, .ymin = cy - half_y,
                       .ymax = cy + half_y, .legend = HS_LEGEND_TOP_RIGHT};
    char suffix[32];
    snprintf(suffix, sizeof suffix, "_xy%d.png", i);
    fig_path(c, suffix, png, 1200);
    hs_plot_opts o = {.width = PW, .height = PH};
    hs_status st = hs_plot_write(png, &p, 1, &o, err);
    free(x);
    free(y);
    return st;
}

/* Fig. 10's panels from the n_panels points[] of study s (done), named in the summary as
 * points of `source`. */
static hs_status fig10_draw(fig_ctx *c, const hs_study *s, const int *points, int n_panels, const char *source,
                            hs_error *err)
{
    hs_status st = HS_OK;
    char pngs[4][1200], line[512] = "", *csv = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&csv, &len); /* the paths drawn */
    if (!f) return hs_error_set(err, HS_ENOMEM, "fig10: out of memory");
    fprintf(f, "panel,k_H,t,x,y,z\n");
    for (int k = 0; k < n_panels && !st; k++) {
        hs_movie_sample *smp = NULL;
        long n = 0;
        hs_scene sc;
        if ((st = point_samples(c, s, points[k], &smp, &n, err))) break;
        for (long i = 0; i < n; i++)
            fprintf(f, "%d,%g,%.10g,%.10g,%.10g,%.10g\n", k, s->values[points[k]], smp[i].t, smp[i].x[0], smp[i].x[1],
                    smp[i].x[2]);
        st = hs_study_point_scene(s, points[k], &sc, err);
        char suffix[32];
        snprintf(suffix, sizeof suffix, "_panel%d.png", k);
        fig_path(c, suffix, pngs[k], sizeof pngs[k]);
        double t = smp[n - 1].t;
        if (!st) {
            double a, b;
            hs_swimmer_body_axes(sc.swimmer.body_aspect, &a, &b);
            hs_camera view = orbit_view(smp, n, 0.6 * fmax(2 * a, sc.swimmer.hook_length + sc.swimmer.flag_length));
            /* drop-lines about a dozen over the run: a comb of them hides the orbit */
            st = still(&sc, smp, n, t, pngs[k], HS_CAMERA_FIXED, &view, 0, fmax(t / 12, 0.01), NULL, err);
        }
        if (!st) st = xy_projection(c, s, points[k], smp, n, (char)('a' + n_panels + k), pngs[n_panels + k], err);
        if (!st) {
            snprintf(suffix, sizeof suffix, "_kH%g.ini", s->values[points[k]]);
            char comment[128];
            snprintf(comment, sizeof comment, "%s: a point of %s", c->name, source);
            st = fig_write_scene(c, suffix, &sc, comment, err);
        }
        hs_point_status ps = hs_study_point_status(s, points[k]);
        snprintf(line + strlen(line), sizeof line - strlen(line), "%sk^H = %g: %s at t = %.3g, orbit radius %.3g",
                 k ? "; " : "", s->values[points[k]], ps.outcome[0] ? ps.outcome : "no verdict", t, ps.orbit_radius);
        free(smp);
    }
    fclose(f);
    if (!st) st = compose(c, pngs, 2 * n_panels, n_panels, n_panels, err);
    if (!st) st = fig_write_text(c, ".csv", csv, err);
    free(csv);
    if (!st)
        snprintf(c->r->summary, sizeof c->r->summary, "%s (points of %s; paper: both accumulate at k^H = 0.7 and 2, "
                 "the k^H = 2 orbit much smaller)", line, source);
    return st;
}

hs_status hs_fig10(fig_ctx *c, hs_error *err)
{
    int quick = c->o->quick;
    char ini[2048];
    fig_wall_study_ini("fig8", quick, 'A', quick ? fig8_k_quick : fig8_k_full, quick ? 1 : 10, ini, sizeof ini);
    /* the two points drawn, run by themselves if fig8's sweep has not been */
    int points[2] = {quick ? 0 : 2, quick ? 0 : 9}, n_panels = quick ? 1 : 2;
    hs_study s;
    hs_status st = fig_run_study(c, "fig8", ini, points, n_panels, &s, err);
    return st ? st : fig10_draw(c, &s, points, n_panels, "fig8's study", err);
}

/* Fig. 10 from the outcome map's continued row (fig8-continued's study, run whole: its
 * points continue one from another): the points nearest the paper's k^H = 0.7 and 2 (0.65
 * and 2; quick: the one nearest 0.7). */
hs_status hs_fig10_continued(fig_ctx *c, hs_error *err)
{
    const int quick = c->o->quick;
    char stem[64], ini[2048];
    fig_map_continued_study(quick, 'A', stem, sizeof stem, ini, sizeof ini);
    hs_study s;
    hs_status st = fig_run_study(c, stem, ini, NULL, 0, &s, err);
    if (st) return st;
    const double paper[2] = {0.7, 2};
    int points[2] = {0, 0}, n_panels = quick ? 1 : 2;
    for (int k = 0; k < n_panels; k++)
        for (int i = 1; i < s.n; i++)
            if (fabs(s.values[i] - paper[k]) < fabs(s.values[points[k]] - paper[k])) points[k] = i;
    return fig10_draw(c, &s, points, n_panels, "the outcome map's continued row", err);
}

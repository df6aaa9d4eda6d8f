/* cmd_field.c - `hookswim field DIR`: the fluid velocity on a plane around a saved run's
 * swimmer at one time; `hookswim field --steady [SCENE]`: around the free swimmer's steady
 * state (hs_steady_find; the rigid hook at phi = 0), in its body frame.
 *
 * The swimmer comes from DIR/scene.ini, its state at time T from DIR/trajectory.csv (the
 * row at T, or between two rows the state interpolated as movies do, movie.h); one solve
 * of the BEM system gives the tractions (flow.h: hs_flow_of_state) and the single layer
 * gives u on a grid of NX x NY points of the plane:
 *   symmetry    the vertical plane through the body's axis (e^B and the lab's z): the side
 *               view, the wall (when there is one) along its bottom;
 *   horizontal  the plane z = Z (--height, default the height of x^B);
 *   across      the plane through the flagellum's middle normal to its axis e^T;
 * or (--box) a box of NX x NY x NZ points along the swimmer, across it and up (CSV only).
 * The grid's first axis runs along the swimmer (e^B's horizontal part; for across, the
 * horizontal normal to e^T), the second up the plane, centred on the swimmer.  Outputs,
 * each whole or not at all (fileio.h, plot.h): OUT.csv (x, y, z, ux, uy, uz, speed, mask:
 * lab frame, abar and abar/tau; mask as flow.h, 0 in the fluid; rows with x fastest),
 * OUT.ini (the resolved scene, the field's parameters in its first comment lines) and,
 * with PLplot, OUT.png (speed in colour with its bar, arrows of the in-plane flow, the
 * swimmer's section in grey).  OUT defaults to DIR/field (./field with --steady). */
#include "cli.h"

#include "hookswim/fileio.h"
#include "hookswim/flow.h"
#include "hookswim/flow_plane.h"
#include "hookswim/movie.h"
#include "hookswim/parallel.h"
#include "hookswim/steady.h"
#include "hookswim/vec3.h"
#include "hookswim/vtk.h"
#ifdef HS_HAVE_PLOT
#include "hookswim/plot_map.h"
#endif

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

enum { PLANE_SYMMETRY = HS_FLOW_PLANE_SYMMETRY, PLANE_HORIZONTAL = HS_FLOW_PLANE_HORIZONTAL,
       PLANE_ACROSS = HS_FLOW_PLANE_ACROSS, BOX = HS_FLOW_PLANE_BOX };
static const char *const PLANES[] = {"symmetry", "horizontal", "across", "box"};
enum { MAX_SIDE = 4096, MAX_POINTS = 4 * 1024 * 1024 };

static double wall_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* "A,B" or "A,B,C": how many positive finite numbers (2 or 3), or -1. */
static int parse_list(const char *v, double out[3])
{
    int n = 0;
    for (const char *p = v;; p++) {
        char *end;
        out[n] = strtod(p, &end);
        if (end == p || !isfinite(out[n]) || !(out[n] > 0)) return -1;
        n++;
        if (!*end) return n >= 2 ? n : -1;
        if (*end != ',' || n == 3) return -1;
        p = end;
    }
}

/* The CSV of the points, whole into path. */
static int write_csv(const char *path, int n, const double *x, const double *u, const unsigned char *mask)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return fprintf(stderr, "hookswim: field: out of memory\n"), HS_EXIT_COMPUTE;
    fputs("x,y,z,ux,uy,uz,speed,mask\n", f);
    for (int i = 0; i < n; i++) {
        const double *p = x + 3 * i, *v = u + 3 * i;
        fprintf(f, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d\n", p[0], p[1], p[2], v[0], v[1], v[2], hs_v3_norm(v),
                mask[i]);
    }
    if (fclose(f)) {
        free(buf);
        return fprintf(stderr, "hookswim: field: out of memory\n"), HS_EXIT_COMPUTE;
    }
    hs_error err;
    int rc = 0;
    if (hs_file_write_atomic(path, buf, len, &err)) {
        fprintf(stderr, "hookswim: %s\n", err.msg);
        rc = HS_EXIT_COMPUTE;
    }
    free(buf);
    return rc;
}

#ifdef HS_HAVE_PLOT
/* OUT.png: the speed (log scale, at most three decades below the largest), arrows of the flow in
 * the plane, the swimmer's section and what lies below the wall in grey. */
static int write_png(const char *path, int kind, const hs_flow_plane *pl, double W, double H, int nx, int ny, double t,
                     const double *u, const unsigned char *mask)
{
    const size_t n = (size_t)nx * ny;
    double *sp = malloc(sizeof(double) * n * 3), *vx = sp + n, *vy = sp + 2 * n, vmax = 0, vmin = INFINITY;
    if (!sp) return fprintf(stderr, "hookswim: field: out of memory\n"), HS_EXIT_COMPUTE;
    for (size_t i = 0; i < n; i++) {
        sp[i] = hs_v3_norm(u + 3 * i);
        vx[i] = hs_v3_dot(u + 3 * i, pl->a1);
        vy[i] = hs_v3_dot(u + 3 * i, pl->a2);
        if (!mask[i]) vmax = fmax(vmax, sp[i]);
        if (!mask[i] && sp[i] > 0) vmin = fmin(vmin, sp[i]);
    }
    static const char *const XL[] = {"along e#uB#d (ā)", "along e#uB#d (ā)", "horizontal, normal to e#uT#d (ā)"};
    static const char *const YL[] = {"z (ā)", "across e#uB#d (ā)", "normal to both (ā)"};
    char title[160];
    char at[48] = ", the steady state";
    if (isfinite(t)) snprintf(at, sizeof at, ", t = %.4g τ̄", t);
    snprintf(title, sizeof title, "|u| in the %s%s",
             kind == PLANE_ACROSS ? "plane across the flagellum" : kind == PLANE_SYMMETRY ? "symmetry plane" : "horizontal plane", at);
    double y0 = kind == PLANE_SYMMETRY ? pl->c[2] : 0; /* the side view in heights above z = 0 */
    hs_plot_map m = {.nx = nx, .ny = ny, .x0 = -W / 2, .x1 = W / 2, .y0 = y0 - H / 2, .y1 = y0 + H / 2,
                     .value = sp, .mask = mask, .vx = vx, .vy = vy, .log_scale = 1,
                     .vmin = vmax > 0 ? fmax(vmin, 1e-3 * vmax) : NAN, .vmax = vmax > 0 ? vmax : NAN, .xlabel = XL[kind],
                     .ylabel = YL[kind], .title = title, .bar_label = "|u| (ā/τ̄)"};
    hs_error err;
    int rc = 0;
    if (hs_plot_map_write(path, &m, 0, 0, &err)) {
        fprintf(stderr, "hookswim: %s\n", err.msg);
        rc = HS_EXIT_COMPUTE;
    }
    free(sp);
    return rc;
}
#endif

static const char usage_field[] =
    "usage: hookswim field DIR [--time T] | --steady [SCENE] [--set K=V]... [--plane symmetry|horizontal|across]\n"
    "                      [--height Z] [--size W,H] [--resolution NX,NY] [-o OUT]\n"
    "       hookswim field ... --box [--size W,D,H] [--resolution NX,NY,NZ] [-o OUT]";

/* The state of the run in dir at time_s (NULL: its last row) into *smp, its scene into
 * *sc, what it is into when.  *dry: checked for --dry-run, nothing more to do. */
static int run_state(const char *dir, const char *time_s, hs_scene *sc, hs_movie_sample *smp, char *when, size_t wn,
                     int *dry)
{
    double T = NAN;
    if (time_s) {
        char *end;
        T = strtod(time_s, &end);
        if (end == time_s || *end || !isfinite(T)) return hs_cli_bad("field: --time: expected a time in tau, got", time_s);
    }
    struct stat sb;
    if (stat(dir, &sb) || !S_ISDIR(sb.st_mode)) {
        if (hs_cli_dry_run) return *dry = 1, 0; /* a run an earlier command would make */
        fprintf(stderr, "hookswim: field %s: %s\n", dir, stat(dir, &sb) ? strerror(errno) : "not a directory");
        return HS_EXIT_INPUT;
    }
    char scene_path[4096], csv_path[4096];
    snprintf(scene_path, sizeof scene_path, "%s/scene.ini", dir);
    snprintf(csv_path, sizeof csv_path, "%s/trajectory.csv", dir);
    hs_error err;
    if (hs_scene_load(sc, scene_path, NULL, 0, &err)) {
        fprintf(stderr, "hookswim: %s\n", err.msg);
        return err.status == HS_EINPUT ? HS_EXIT_INPUT : HS_EXIT_COMPUTE;
    }
    hs_csv tr = {0};
    const int NC = HS_MOVIE_COLUMNS;
    int rc = hs_cli_read_csv(csv_path, hs_movie_columns, NC, HS_CSV_FINITE | HS_CSV_INCREASING, &tr);
    if (rc) return rc;
    double t_first = tr.v[0], t_last = tr.v[(size_t)NC * (tr.rows - 1)];
    if (!time_s) T = t_last;
    if (T < t_first - 1e-9 || T > t_last + 1e-9) {
        fprintf(stderr, "hookswim: field: --time %s: outside the run's times [%g, %g] tau (%s)\n", time_s, t_first,
                t_last, csv_path);
        rc = HS_EXIT_INPUT;
    } else if (hs_cli_dry_run) {
        *dry = 1;
    } else { /* the state at T: its row, or interpolated between the two about it */
        long k = 0;
        while (k + 1 < tr.rows && tr.v[(size_t)NC * (k + 1)] <= T + 1e-9) k++;
        hs_movie_sample sa, sb2;
        hs_movie_sample_from_row(tr.v + (size_t)NC * k, &sa);
        int between = k + 1 < tr.rows && fabs(sa.t - T) > 1e-9;
        if (between) {
            hs_movie_sample_from_row(tr.v + (size_t)NC * (k + 1), &sb2);
            hs_movie_interpolate(&sa, &sb2, T, smp);
        } else {
            *smp = sa;
        }
        snprintf(when, wn, "t = %.9g tau (%s %s)", smp->t, between ? "interpolated between two rows of" : "a row of",
                 csv_path);
    }
    free(tr.v);
    return rc;
}

/* The free swimmer's steady state (the elastic hook's by hs_steady_find; the rigid hook at
 * phi = 0) in its body frame: x^B at the origin, e^B = x. */
static int steady_state(const hs_scene *sc, hs_dynamics *d, hs_movie_sample *smp, char *when, size_t wn)
{
    memset(smp, 0, sizeof *smp);
    hs_m3_identity(smp->Q);
    smp->h.m[2] = -sc->swimmer.motor_torque;
    if (sc->swimmer.hook_model == HS_HOOK_RIGID) {
        snprintf(when, wn, "the rigid hook's swimmer (body frame)");
        return 0;
    }
    hs_steady res;
    hs_error err;
    int newton = 0;
    if (hs_steady_find(d, &sc->swimmer, &res, &newton, &err)) return hs_cli_fail(sc, &err);
    smp->h = res.h;
    snprintf(when, wn, "the steady state (body frame; k^H = %g, psi* = %.4f, Lambda = %.3g)", sc->swimmer.hook_stiffness,
             res.psi_star, res.Lambda);
    return 0;
}

int hs_cmd_field(int argc, char **argv)
{
    const char *dir = NULL, *time_s = NULL, *out = NULL, *sets[HS_MAX_SETS];
    int kind = PLANE_SYMMETRY, has_height = 0, n_size = 0, n_res = 0, nx = 0, ny = 0, nz = 1, steady = 0, n_sets = 0;
    int box = 0, has_plane = 0;
    double height = 0, W = 0, H = 0, D = 0, size[3], res[3];
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i], *eq = strchr(a, '='), *v;
        size_t name_len = a[0] == '-' && eq ? (size_t)(eq - a) : strlen(a);
        static const char *const OPTS[] = {"--time", "--plane", "--height", "--size", "--resolution", "-o", "--set"};
        int opt = -1;
        for (int k = 0; k < 7; k++)
            if (strlen(OPTS[k]) == name_len && !strncmp(a, OPTS[k], name_len)) opt = k;
        if (!strcmp(a, "--steady") || !strcmp(a, "--box")) {
            *(a[2] == 's' ? &steady : &box) = 1;
            continue;
        }
        if (opt < 0) {
            if (a[0] == '-' && a[1]) return hs_cli_bad("field: unknown option", a);
            if (dir) return hs_cli_bad("field takes one run directory (or with --steady one scene); extra argument", a);
            dir = a;
            continue;
        }
        v = eq && opt != 6 ? eq + 1 : i + 1 < argc ? argv[++i] : NULL;
        if (!v || !*v) return hs_cli_bad("field: this option needs a value:", OPTS[opt]);
        char *end;
        switch (opt) {
        case 0:
            time_s = v;
            break;
        case 1:
            kind = -1;
            for (int k = 0; k < 3; k++)
                if (!strcmp(v, PLANES[k])) kind = k;
            if (kind < 0) return hs_cli_bad("field: --plane: expected symmetry, horizontal or across, got", v);
            has_plane = 1;
            break;
        case 2:
            height = strtod(v, &end);
            if (end == v || *end || !isfinite(height) || fabs(height) > 1e6)
                return hs_cli_bad("field: --height: expected the height of the plane in abar, got", v);
            has_height = 1;
            break;
        case 3:
            n_size = parse_list(v, size);
            if (n_size < 0 || fmax(size[0], fmax(size[1], n_size > 2 ? size[2] : 0)) > 1e6)
                return hs_cli_bad("field: --size: expected W,H (a plane) or W,D,H (--box), lengths in abar (positive), got",
                                  v);
            break;
        case 4:
            n_res = parse_list(v, res);
            double total = 1;
            for (int k = 0; k < n_res; k++) {
                if (res[k] != floor(res[k]) || res[k] < 2 || res[k] > MAX_SIDE) n_res = -1;
                total *= n_res > 0 ? res[k] : 1;
            }
            if (n_res < 0 || total > MAX_POINTS) {
                char what[200];
                snprintf(what, sizeof what, "field: --resolution: expected NX,NY (a plane) or NX,NY,NZ (--box), whole "
                                            "numbers of points from 2 to %d (at most %d in all), got", MAX_SIDE, MAX_POINTS);
                return hs_cli_bad(what, v);
            }
            break;
        case 5:
            out = v;
            break;
        default:
            if (n_sets == HS_MAX_SETS) return hs_cli_bad("field: too many --set options", NULL);
            sets[n_sets++] = v;
        }
    }
    if (!dir && !steady) return hs_cli_bad(usage_field, NULL);
    if (box && has_plane) return hs_cli_bad("field: --box or --plane, not both; the plane asked is", PLANES[kind]);
    if (box) kind = BOX;
    const int dims = box ? 3 : 2;
    if ((n_size && n_size != dims) || (n_res && n_res != dims))
        return hs_cli_bad(box ? "field: --box takes --size W,D,H and --resolution NX,NY,NZ (three numbers each)"
                              : "field: a plane takes --size W,H and --resolution NX,NY (two numbers each; W,D,H with --box)",
                          NULL);
    if (n_size) {
        W = size[0];
        H = size[1];
        D = box ? size[2] : 0;
    }
    if (n_res) {
        nx = (int)res[0];
        ny = (int)res[1];
        nz = box ? (int)res[2] : 1;
    }
    if (has_height && kind != PLANE_HORIZONTAL)
        return hs_cli_bad("field: --height sets the horizontal plane's height (--plane horizontal); the plane is",
                          PLANES[kind]);
    if (steady && time_s) return hs_cli_bad("field: --time is a run's (DIR); --steady has no time, got --time", time_s);
    if (!steady && n_sets)
        return hs_cli_bad("field: --set goes with --steady (a run's physics is its DIR/scene.ini); got --set", sets[0]);
    char base[4096], path[4200], when[4400] = "";
    if (out) {
        size_t l = strlen(out);
        snprintf(base, sizeof base, "%.*s", (int)(l > 4 && !strcmp(out + l - 4, ".csv") ? l - 4 : l), out);
    } else {
        snprintf(base, sizeof base, "%s/field", steady ? "." : dir);
    }
    hs_scene sc;
    hs_error err;
    hs_movie_sample smp;
    int dry = 0, rc;
    if (steady) {
        if (hs_scene_load(&sc, dir, sets, n_sets, &err)) {
            fprintf(stderr, "hookswim: %s\n", err.msg);
            return err.status == HS_EINPUT ? HS_EXIT_INPUT : HS_EXIT_COMPUTE;
        }
        if (sc.wall.enabled) {
            fprintf(stderr, "hookswim: field --steady: %s has wall.enabled = 1; steady states are the free swimmer's "
                            "(--set wall.enabled=0, or a run's DIR above the wall)\n", sc.source);
            return HS_EXIT_INPUT;
        }
        dry = hs_cli_dry_run;
        rc = 0;
    } else {
        rc = run_state(dir, time_s, &sc, &smp, when, sizeof when, &dry);
    }
    if (rc || dry) return rc;
    if (kind == PLANE_HORIZONTAL && has_height && sc.wall.enabled && height < 0) {
        fprintf(stderr, "hookswim: field: --height %g: below the wall z = 0 (%s has wall.enabled = 1)\n", height,
                sc.source);
        return HS_EXIT_INPUT;
    }
    hs_swimmer *s = NULL;
    hs_dynamics *d = NULL;
    hs_flow *f = NULL;
    double *x = NULL, *u = NULL;
    unsigned char *mask = NULL;
    char *scene_text = NULL;
    hs_bem_opts bo = hs_bem_opts_default();
    bo.layer = sc.quad;
    bo.wall = sc.wall.enabled;
    hs_rates r;
    hs_hook_pose pose;
    if (hs_swimmer_create(&sc.swimmer, &s, &err) || hs_dynamics_create(s, &bo, &d, &err)) {
        rc = hs_cli_fail(&sc, &err);
        goto end;
    }
    if (steady && (rc = steady_state(&sc, d, &smp, when, sizeof when))) goto end;
    if (hs_flow_of_state(d, &smp.h, smp.x, smp.Q, &f, &r, &err) || hs_dynamics_pose(d, &smp.h, &pose, NULL, &err)) {
        rc = hs_cli_fail(&sc, &err);
        goto end;
    }
    /* the plane and its grid */
    const hs_mesh *m = hs_flow_mesh(f);
    hs_flow_plane pl;
    if (!has_height) height = smp.x[2];
    hs_flow_plane_make((hs_flow_plane_kind)kind, &smp, m, &pose, height, sc.wall.enabled && !n_size, &pl);
    if (n_size) pl.W = W, pl.H = H, pl.D = D;
    W = pl.W, H = pl.H, D = pl.D;
    if (!nx) {
        nx = kind == PLANE_ACROSS ? 240 : kind == BOX ? 100 : 400;
        ny = kind == PLANE_ACROSS ? 240 : kind == BOX ? 50 : 200;
        nz = kind == BOX ? 50 : 1;
    }
    const int n = nx * ny * nz;
    x = malloc(sizeof(double) * 3 * (size_t)n);
    u = malloc(sizeof(double) * 3 * (size_t)n);
    mask = malloc((size_t)n);
    if (!x || !u || !mask) {
        fprintf(stderr, "hookswim: field: out of memory for %d points\n", n);
        rc = HS_EXIT_COMPUTE;
        goto end;
    }
    hs_flow_plane_points(&pl, nx, ny, nz, x);
    double t0 = wall_now();
    if (hs_flow_eval(f, n, x, u, mask, &err)) {
        rc = hs_cli_fail(&sc, &err);
        goto end;
    }
    double seconds = wall_now() - t0, vmax = 0;
    int masked = 0;
    for (int i = 0; i < n; i++) {
        masked += mask[i] != HS_FLOW_FLUID;
        vmax = fmax(vmax, hs_v3_norm(u + 3 * i));
    }
    /* the outputs: CSV, the resolved scene, (VTK), the picture */
    snprintf(path, sizeof path, "%s.csv", base);
    if ((rc = write_csv(path, n, x, u, mask))) goto end;
    char head[5600], dims_s[96];
    if (kind == BOX) snprintf(dims_s, sizeof dims_s, "%d x %d x %d points over %.6g x %.6g x %.6g abar", nx, ny, nz, W, H, D);
    else snprintf(dims_s, sizeof dims_s, "%d x %d points over %.6g x %.6g abar", nx, ny, W, H);
    int hl = snprintf(head, sizeof head,
                      "; hookswim field: %s%s, %s\n; at %.180s\n"
                      "; centre (%.6g, %.6g, %.6g), axes (%.6g, %.6g, %.6g) and (%.6g, %.6g, %.6g)%s\n",
                      PLANES[kind], kind == BOX ? "" : " plane", dims_s, when, pl.c[0], pl.c[1], pl.c[2], pl.a1[0],
                      pl.a1[1], pl.a1[2], pl.a2[0], pl.a2[1], pl.a2[2], kind == BOX ? " and up" : "");
    char *text = hs_cli_scene_text(&sc);
    if (text && (scene_text = malloc((size_t)hl + strlen(text) + 1))) {
        memcpy(scene_text, head, (size_t)hl);
        strcpy(scene_text + hl, text);
    }
    free(text);
    snprintf(path, sizeof path, "%s.ini", base);
    if (!scene_text) {
        fprintf(stderr, "hookswim: field: out of memory\n");
        rc = HS_EXIT_COMPUTE;
        goto end;
    }
    if (hs_file_write_atomic(path, scene_text, strlen(scene_text), &err)) {
        fprintf(stderr, "hookswim: %s\n", err.msg);
        rc = HS_EXIT_COMPUTE;
        goto end;
    }
    /* OUT.vti: the same points as VTK image data (vtk.h) for ParaView: origin at the grid's
     * first point, spacing along a1, a2 (and a3 for the box), those axes as its Direction */
    {
        double e[9], org[3], sp[3] = {W / (nx - 1), H / (ny - 1), nz > 1 ? D / (nz - 1) : 1}, a3[3];
        if (kind == BOX) hs_v3_copy(a3, pl.a3);
        else hs_v3_cross(a3, pl.a1, pl.a2);
        for (int a = 0; a < 3; a++) {
            e[a] = pl.a1[a], e[3 + a] = pl.a2[a], e[6 + a] = a3[a];
            org[a] = pl.c[a] - 0.5 * W * pl.a1[a] - 0.5 * H * pl.a2[a] - (nz > 1 ? 0.5 * D * a3[a] : 0);
        }
        double *speed = malloc(sizeof(double) * (size_t)n), *mk = malloc(sizeof(double) * (size_t)n);
        hs_status vst = speed && mk ? HS_OK : hs_error_set(&err, HS_ENOMEM, "field: out of memory for %d points", n);
        for (int i = 0; !vst && i < n; i++) speed[i] = hs_v3_norm(u + 3 * i), mk[i] = mask[i];
        const hs_vtk_array va[3] = {{"velocity", 3, u, HS_VTK_FLOAT64}, {"speed", 1, speed, HS_VTK_FLOAT64},
                                    {"mask", 1, mk, HS_VTK_INT32}};
        snprintf(path, sizeof path, "%s.vti", base);
        if (!vst) vst = hs_vtk_write_image(path, nx, ny, nz, org, sp, e, va, 3, &err);
        free(speed);
        free(mk);
        if (vst) {
            fprintf(stderr, "hookswim: %s\n", err.msg);
            rc = HS_EXIT_COMPUTE;
            goto end;
        }
    }
#ifdef HS_HAVE_PLOT
    snprintf(path, sizeof path, "%s.png", base);
    if (kind != BOX && (rc = write_png(path, kind, &pl, W, H, nx, ny, steady ? NAN : smp.t, u, mask))) goto end;
#endif
    fprintf(stderr,
            "hookswim: %s.csv: %s %s %s at %s, %d masked, largest speed %.4g abar/tau; "
            "evaluated in %.2f s on %d threads (%d nodes)\n",
            base, dims_s, kind == BOX ? "in the" : "on the", kind == BOX ? "box" : PLANES[kind], when, masked, vmax,
            seconds, hs_parallel_threads(), m->n_nodes);
end:
    free(scene_text);
    free(x);
    free(u);
    free(mask);
    hs_flow_free(f);
    hs_dynamics_free(d);
    hs_swimmer_free(s);
    return rc;
}

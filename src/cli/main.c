/* main.c - the hookswim command line: parses, calls the library, reports.
 *
 * The only place that prints for the user and the only place that exits.  Exit status:
 * 0 done, 1 a computation failed, 2 bad input (scene, key, value, argument).
 */
#include "hookswim/bem.h"
#include "hookswim/scene.h"
#include "hookswim/swimmer.h"

#include <cjson/cJSON.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef HS_VERSION
#define HS_VERSION "unknown"
#endif

enum { EXIT_COMPUTE = 1, EXIT_INPUT = 2, MAX_SETS = 256 };

static const char usage[] =
    "usage: hookswim COMMAND [SCENE] [options]\n"
    "\n"
    "Shum, Gaffney & Phan-Thien (2012) monotrichous bacterium in Stokes flow (BEM).\n"
    "\n"
    "commands:\n"
    "  resistance [SCENE] [--set K=V]... [--height H]\n"
    "        6x6 resistance matrix of the scene's cell body about its centre, body axis\n"
    "        along x (JSON); --height H puts a no-slip wall at z = 0, centre at z = H\n"
    "  steady [SCENE] [--set K=V]...\n"
    "        velocities of the free swimmer in unbounded fluid, body frame (JSON)\n"
    "  keys  every scene key with its values, unit, default and meaning (Markdown)\n"
    "\n"
    "options:\n"
    "  --set SECTION.KEY=VALUE   override a scene key (repeatable)\n"
    "  -h, --help                this text\n"
    "  --version                 version and build\n"
    "\n"
    "Without SCENE the built-in default scene (shape A) is used.  Units: lengths in abar,\n"
    "viscosity 1, motor torque 1, time in tau = 16 pi^2 abar^3 mu / tau^M.\n"
    "Exit status: 0 done, 1 computation failed, 2 bad input.\n";

typedef struct args {
    const char *scene;
    const char *sets[MAX_SETS];
    int n_sets;
    int has_height;
    double height;
} args;

/* Reports a bad command line; returns the exit status for bad input. */
static int bad(const char *what, const char *arg)
{
    fprintf(stderr, "hookswim: %s%s%s\n(hookswim --help for usage)\n", what, arg ? ": " : "",
            arg ? arg : "");
    return EXIT_INPUT;
}

/* Parses argv[2..]: SCENE, --set, and --height where allow_height. */
static int parse_args(int argc, char **argv, int allow_height, args *a)
{
    memset(a, 0, sizeof *a);
    for (int i = 2; i < argc; i++) {
        const char *s = argv[i];
        if (!strcmp(s, "--set") || !strncmp(s, "--set=", 6)) {
            const char *v = s[5] == '=' ? s + 6 : (i + 1 < argc ? argv[++i] : NULL);
            if (!v) return bad("--set needs SECTION.KEY=VALUE", NULL);
            if (a->n_sets == MAX_SETS) return bad("too many --set options", NULL);
            a->sets[a->n_sets++] = v;
        } else if (allow_height && (!strcmp(s, "--height") || !strncmp(s, "--height=", 9))) {
            const char *v = s[8] == '=' ? s + 9 : (i + 1 < argc ? argv[++i] : NULL);
            if (!v) return bad("--height needs a number (abar)", NULL);
            char *end;
            a->height = strtod(v, &end);
            if (end == v || *end || !(a->height > 0) || a->height > 1e6)
                return bad("--height: expected a positive number of abar, got", v);
            a->has_height = 1;
        } else if (s[0] == '-' && s[1]) {
            return bad("unknown option", s);
        } else if (a->scene) {
            return bad("more than one scene file given; the second is", s);
        } else {
            a->scene = s;
        }
    }
    return 0;
}

static int load_scene(const args *a, hs_scene *sc)
{
    hs_error err;
    hs_status st = hs_scene_load(sc, a->scene, a->sets, a->n_sets, &err);
    if (st) {
        fprintf(stderr, "hookswim: %s\n", err.msg);
        return st == HS_EINPUT ? EXIT_INPUT : EXIT_COMPUTE;
    }
    return 0;
}

/* Reports a library failure: bad input names the scene; exit 2 for input, 1 otherwise. */
static int fail(const hs_scene *sc, const hs_error *err)
{
    if (err->status == HS_EINPUT) {
        fprintf(stderr, "hookswim: %s: %s\n", sc->source, err->msg);
        return EXIT_INPUT;
    }
    fprintf(stderr, "hookswim: %s failed: %s\n", sc->source, err->msg);
    return EXIT_COMPUTE;
}

static cJSON *vec(const double *v, int n)
{
    return cJSON_CreateDoubleArray(v, n);
}

/* The resolved scene as INI text, so that every output can be repeated. */
static char *scene_text(const hs_scene *sc)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return NULL;
    hs_scene_write(sc, f);
    fclose(f);
    return buf;
}

/* Prints the JSON document whole (nothing half-written) and frees it. */
static int emit(cJSON *root, const hs_scene *sc)
{
    char *text = scene_text(sc);
    if (text) cJSON_AddStringToObject(root, "scene", text);
    free(text);
    char *out = cJSON_Print(root);
    cJSON_Delete(root);
    if (!out) {
        fprintf(stderr, "hookswim: out of memory writing JSON\n");
        return EXIT_COMPUTE;
    }
    int ok = fputs(out, stdout) >= 0 && fputs("\n", stdout) >= 0 && fflush(stdout) == 0;
    free(out);
    if (!ok) {
        fprintf(stderr, "hookswim: cannot write to standard output\n");
        return EXIT_COMPUTE;
    }
    return 0;
}

static int cmd_resistance(int argc, char **argv)
{
    args a;
    hs_scene sc;
    int rc = parse_args(argc, argv, 1, &a);
    if (rc || (rc = load_scene(&a, &sc))) return rc;
    hs_error err;
    double ax, bx, centre[3] = {0, 0, a.has_height ? a.height : 0};
    hs_swimmer_body_axes(sc.swimmer.body_aspect, &ax, &bx); /* the body alone */
    int level = hs_swimmer_mesh_plan(&sc.swimmer).body_level;
    if (a.has_height && a.height <= bx) {
        fprintf(stderr, "hookswim: --height %g: the body (half-width %.4g abar across its axis) would "
                        "touch or cross the wall at z = 0; expected a height > %.4g\n",
                a.height, bx, bx);
        return EXIT_INPUT;
    }
    hs_mesh m = {0};
    hs_bem_opts o = hs_bem_opts_default();
    o.layer = sc.quad;
    o.wall = a.has_height;
    double R[36];
    if (hs_mesh_spheroid(ax, bx, centre, level, 0, &m, &err) ||
        hs_bem_resistance(&m, &o, centre, R, &err)) {
        hs_mesh_clear(&m);
        return fail(&sc, &err);
    }
    cJSON *root = cJSON_CreateObject();
    cJSON_AddNumberToObject(root, "nodes", m.n_nodes);
    hs_mesh_clear(&m);
    cJSON *rows = cJSON_AddArrayToObject(root, "R");
    for (int i = 0; i < 6; i++) cJSON_AddItemToArray(rows, vec(R + 6 * i, 6));
    const double axes[3] = {ax, bx, bx};
    cJSON_AddItemToObject(root, "semi_axes", vec(axes, 3));
    cJSON_AddItemToObject(root, "centre", vec(centre, 3));
    cJSON_AddBoolToObject(root, "wall", a.has_height);
    cJSON_AddStringToObject(root, "order", "(Fx,Fy,Fz,Tx,Ty,Tz) = R (Ux,Uy,Uz,Wx,Wy,Wz), mu = 1, "
                                           "force and torque the body exerts on the fluid");
    return emit(root, &sc);
}

static int cmd_steady(int argc, char **argv)
{
    args a;
    hs_scene sc;
    int rc = parse_args(argc, argv, 0, &a);
    if (rc || (rc = load_scene(&a, &sc))) return rc;
    if (sc.swimmer.hook_model != HS_HOOK_RIGID) {
        fprintf(stderr, "hookswim: %s: hook.model = kirchhoff: steady states of the elastic hook are "
                        "not in this version yet (Simulator core II); use hook.model = rigid\n",
                sc.source);
        return EXIT_INPUT;
    }
    hs_error err;
    hs_swimmer *s;
    if (hs_swimmer_create(&sc.swimmer, &s, &err)) return fail(&sc, &err);
    hs_bem_opts o = hs_bem_opts_default();
    o.layer = sc.quad;
    hs_rigid_state r;
    hs_status st = hs_swimmer_rigid_solve(s, &o, &r, &err);
    hs_mesh_plan plan = s->plan;
    hs_swimmer_free(s);
    if (st) return fail(&sc, &err);
    cJSON *root = cJSON_CreateObject();
    cJSON_AddNumberToObject(root, "nodes", r.nodes);
    cJSON_AddStringToObject(root, "hook_model", "rigid");
    cJSON_AddNumberToObject(root, "U_star", r.U_star);
    cJSON_AddNumberToObject(root, "omega_M", r.omega_M);
    cJSON_AddItemToObject(root, "U_B", vec(r.U, 3));
    cJSON_AddItemToObject(root, "Omega_B", vec(r.Omega, 3));
    cJSON_AddNumberToObject(root, "motor_revolutions_per_tau", r.omega_M / (2 * M_PI));
    cJSON *mesh = cJSON_AddObjectToObject(root, "mesh");
    cJSON_AddNumberToObject(mesh, "body_level", plan.body_level);
    cJSON_AddNumberToObject(mesh, "around", plan.around);
    cJSON_AddNumberToObject(mesh, "rings", plan.rings);
    cJSON_AddStringToObject(root, "units", "abar, tau = 16 pi^2 abar^3 mu/tau^M; body frame: x^B at "
                                           "the origin, e^B = +x towards the flagellum");
    return emit(root, &sc);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fputs(usage, stderr);
        return EXIT_INPUT;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "-h") || !strcmp(cmd, "--help") || !strcmp(cmd, "help")) {
        fputs(usage, stdout);
        return 0;
    }
    if (!strcmp(cmd, "--version")) {
        printf("hookswim %s\nbuild: C11, LAPACK through LAPACKE (OpenBLAS), inih, cJSON\n", HS_VERSION);
        return 0;
    }
    if (!strcmp(cmd, "resistance")) return cmd_resistance(argc, argv);
    if (!strcmp(cmd, "steady")) return cmd_steady(argc, argv);
    if (!strcmp(cmd, "keys")) {
        if (argc > 2) return bad("keys takes no arguments, got", argv[2]);
        return hs_scene_write_keys(stdout) ? EXIT_COMPUTE : 0;
    }
    return bad("unknown command", cmd);
}

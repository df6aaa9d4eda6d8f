/* cmd_export.c - `hookswim export DIR [--every K] [-o OUT] [--no-traction] [--progress]`: a saved run as a
 * VTK time series for ParaView.
 *
 * Reads DIR/scene.ini and DIR/trajectory.csv (the columns of export.h, by name) and writes
 * OUT (default DIR/export):
 *   run.pvd            the collection ParaView opens: at each exported time, part 0 the
 *                      surfaces, part 1 the path, part 2 the wall (above a wall), as blocks
 *                      of one multiblock data set
 *   swimmer_NNNNN.vtp  body, flagellum and hook tube, lab frame, point data velocity,
 *                      part and traction (one solve of the BEM system a frame, unless
 *                      --no-traction) (export.h); one file a time rather than a multiblock of one
 *                      file per part: one data set to colour, clip and threshold (on part),
 *                      and one file per time to write whole
 *   path_NNNNN.vtp     the path of x^B up to that time (point data t)
 *   wall.vtp           the wall z = 0 under the run, with a wall only (the same file at
 *                      every time)
 *   scene.ini          the run's resolved scene
 * every K-th trajectory row (K = 1 by default) and always the last.  Nothing is
 * half-written: everything goes into OUT.PID.part, which then takes OUT's place (an
 * earlier export there is replaced whole; an OUT holding other files is refused);
 * SIGINT or SIGTERM stops it between two frames, removing that folder (exit 130, 143).
 * Everything about the input is checked before anything is written. */
#include "cli.h"

#include "hookswim/export.h"
#include "hookswim/vtk.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static volatile sig_atomic_t stop_signal;

static void on_signal(int sig) { stop_signal = sig; }

static double seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* s starts with prefix, then digits, then suffix, then nothing or fileio.h's ".PID.part". */
static int numbered(const char *s, const char *prefix, const char *suffix)
{
    size_t n = strlen(prefix);
    if (strncmp(s, prefix, n)) return 0;
    const char *p = s + n;
    if (*suffix) { /* digits, then the suffix */
        const char *q = p;
        while (*q >= '0' && *q <= '9') q++;
        if (q == p || strncmp(q, suffix, strlen(suffix))) return 0;
        p = q + strlen(suffix);
    }
    if (!*p) return 1;
    if (*p++ != '.') return 0;
    const char *q = p;
    while (*q >= '0' && *q <= '9') q++;
    return q > p && !strcmp(q, ".part");
}

/* A file an export writes (or its temporary file). */
static int export_file(const char *name)
{
    return numbered(name, "run.pvd", "") || numbered(name, "scene.ini", "") || numbered(name, "wall.vtp", "") ||
           numbered(name, "swimmer_", ".vtp") || numbered(name, "path_", ".vtp");
}

/* Whether out is absent or a folder of an export's files only; else says why (exit 2). */
static int check_out(const char *out)
{
    struct stat sb;
    if (lstat(out, &sb)) {
        if (errno == ENOENT) return 0;
        fprintf(stderr, "hookswim: export -o %s: %s\n", out, strerror(errno));
        return HS_EXIT_INPUT;
    }
    if (!S_ISDIR(sb.st_mode)) {
        fprintf(stderr, "hookswim: export -o %s: exists and is not a directory\n", out);
        return HS_EXIT_INPUT;
    }
    DIR *d = opendir(out);
    if (!d) {
        fprintf(stderr, "hookswim: export -o %s: cannot read: %s\n", out, strerror(errno));
        return HS_EXIT_INPUT;
    }
    const struct dirent *e;
    int rc = 0;
    while (!rc && (e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") && !export_file(e->d_name)) {
            fprintf(stderr, "hookswim: export -o %s: holds %s, which is not an export's file: an export replaces "
                            "the folder whole, so it writes only into a new folder or an earlier export's; "
                            "another -o\n", out, e->d_name);
            rc = HS_EXIT_INPUT;
        }
    closedir(d);
    return rc;
}

/* Removes the files of folder dir (an export's: no subfolders), then dir. */
static void remove_folder(const char *dir)
{
    DIR *d = opendir(dir);
    if (d) {
        const struct dirent *e;
        while ((e = readdir(d))) {
            char path[4400];
            if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            remove(path);
        }
        closedir(d);
    }
    rmdir(dir);
}

/* Puts the finished folder tmp in out's place (out absent or an earlier export). */
static int install(const char *tmp, const char *out)
{
    struct stat sb;
    char old[4200] = "";
    if (!lstat(out, &sb)) {
        snprintf(old, sizeof old, "%s.%ld.old", out, (long)getpid());
        if (rename(out, old)) {
            fprintf(stderr, "hookswim: export: cannot move the earlier export %s aside: %s\n", out, strerror(errno));
            return HS_EXIT_COMPUTE;
        }
    }
    if (rename(tmp, out)) {
        fprintf(stderr, "hookswim: export: cannot rename %s onto %s: %s\n", tmp, out, strerror(errno));
        if (*old) rename(old, out);
        return HS_EXIT_COMPUTE;
    }
    if (*old) remove_folder(old);
    return 0;
}

/* --every K, -o OUT, --no-traction: taken out of argv before the shared parser. */
typedef struct export_args {
    long every;
    const char *out;
    int no_traction;
} export_args;

static int take_args(int argc, char **argv, char **rest, int *n_rest, int cap, export_args *x)
{
    *n_rest = 0;
    x->every = 1;
    x->out = NULL;
    x->no_traction = 0;
    for (int i = 0; i < argc; i++) {
        const char *s = argv[i];
        if (i >= 2 && (!strcmp(s, "--every") || !strncmp(s, "--every=", 8))) {
            const char *v = s[7] == '=' ? s + 8 : i + 1 < argc ? argv[++i] : NULL;
            char *end = NULL;
            long k = v ? strtol(v, &end, 10) : 0;
            if (!v || end == v || *end || k < 1 || k > 1000000000L)
                return hs_cli_bad("export --every: expected a whole number of rows >= 1, got", v ? v : "nothing");
            x->every = k;
        } else if (i >= 2 && (!strcmp(s, "-o") || !strcmp(s, "--out") || !strncmp(s, "--out=", 6))) {
            const char *v = s[1] == '-' && s[5] == '=' ? s + 6 : i + 1 < argc ? argv[++i] : NULL;
            if (!v || !*v) return hs_cli_bad("export -o needs a directory", NULL);
            x->out = v;
        } else if (i >= 2 && !strcmp(s, "--no-traction")) {
            x->no_traction = 1;
        } else if (*n_rest < cap) {
            rest[(*n_rest)++] = argv[i];
        } else {
            return hs_cli_bad("too many arguments", NULL);
        }
    }
    return 0;
}

/* The files of the export in tmp; 0 or an exit status (message printed). */
static int write_export(const hs_scene *sc, const hs_csv *tr, long every, int traction, const char *tmp,
                        const char *out, int show)
{
    hs_swimmer *s = NULL;
    hs_dynamics *d = NULL, *full = NULL; /* full: the BEM system, for the tractions */
    double *q = NULL;
    hs_export *x = NULL;
    hs_vtk_entry *e = NULL;
    char(*names)[32] = NULL;
    hs_error err;
    int rc = 0;
    long frames = (tr->rows - 1) / every + 1 + ((tr->rows - 1) % every != 0);
    int wall = sc->wall.enabled;
    int per = 2 + wall; /* entries per time */
    e = malloc(sizeof *e * (size_t)(frames * per));
    names = malloc(sizeof *names * (size_t)(frames * 2));
    if (!e || !names) {
        fprintf(stderr, "hookswim: export: out of memory for %ld frames\n", frames);
        rc = HS_EXIT_COMPUTE;
        goto end;
    }
    if (hs_swimmer_create(&sc->swimmer, &s, &err) || hs_dynamics_create_pose_only(s, &d, &err) ||
        hs_export_create(d, &x, &err)) {
        rc = hs_cli_fail(sc, &err);
        goto end;
    }
    if (traction) { /* one solve of the whole system a frame (dynamics.h: hs_dynamics_tractions) */
        hs_bem_opts bo = hs_bem_opts_default();
        bo.layer = sc->quad;
        bo.wall = wall;
        int points, tris, bem;
        hs_export_counts(x, &points, &tris, &bem);
        if (!(q = malloc(sizeof(double) * 3 * (size_t)bem))) {
            fprintf(stderr, "hookswim: export: out of memory for the traction\n");
            rc = HS_EXIT_COMPUTE;
            goto end;
        }
        if (hs_dynamics_create(s, &bo, &full, &err)) {
            rc = hs_cli_fail(sc, &err);
            goto end;
        }
        hs_dynamics_set_solver(full, (hs_solver)sc->solver.method);
    }
    double t0 = seconds(), last = 0, lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    long done = 0;
    for (long i = 0; i < tr->rows; i++) {
        if (stop_signal) { /* the caller removes the folder: nothing is left */
            if (show) fputc('\n', stderr);
            fprintf(stderr, "hookswim: export: interrupted (%s) after %ld of %ld frames; nothing written\n",
                    stop_signal == SIGINT ? "SIGINT" : "SIGTERM", done, frames);
            rc = 128 + stop_signal;
            goto end;
        }
        hs_export_state st;
        hs_export_state_at(tr->v, tr->rows, i, &st);
        for (int k = 0; k < 2; k++) {
            lo[k] = fmin(lo[k], st.x[k]);
            hi[k] = fmax(hi[k], st.x[k]);
        }
        if (hs_export_feed(x, &st, &err)) {
            rc = hs_cli_fail(sc, &err);
            goto end;
        }
        if (i % every && i != tr->rows - 1) continue;
        char sv[4400], pv[4400];
        snprintf(names[2 * done], sizeof names[0], "swimmer_%05ld.vtp", done);
        snprintf(names[2 * done + 1], sizeof names[0], "path_%05ld.vtp", done);
        snprintf(sv, sizeof sv, "%s/%s", tmp, names[2 * done]);
        snprintf(pv, sizeof pv, "%s/%s", tmp, names[2 * done + 1]);
        if (full && ((wall && hs_dynamics_set_wall_pose(full, st.x, st.Q, &st.h, &err)) ||
                     hs_dynamics_tractions(full, &st.h, st.x, st.Q, q, NULL, NULL, &err))) {
            rc = hs_cli_fail(sc, &err);
            goto end;
        }
        if (hs_export_write(x, &st, q, sv, pv, &err)) {
            rc = hs_cli_fail(sc, &err);
            goto end;
        }
        hs_vtk_entry *en = e + per * done;
        en[0] = (hs_vtk_entry){names[2 * done], st.t, 0, "swimmer"};
        en[1] = (hs_vtk_entry){names[2 * done + 1], st.t, 1, "path"};
        if (wall) en[2] = (hs_vtk_entry){"wall.vtp", st.t, 2, "wall"};
        done++;
        double now = seconds();
        if (show && now - last > 0.25) {
            fprintf(stderr, "\rhookswim export: %ld/%ld frames", done, frames);
            last = now;
        }
    }
    if (show) fprintf(stderr, "\rhookswim export: %ld/%ld frames\n", done, frames);
    double spent = seconds() - t0;
    char path[4400];
    if (wall) {
        const hs_swimmer *sw = s;
        double reach = 2 * sw->a + sw->p.hook_length + sw->helix.z_end; /* the swimmer's length */
        double half = 0.5 * fmax(hi[0] - lo[0], hi[1] - lo[1]) + reach;
        snprintf(path, sizeof path, "%s/wall.vtp", tmp);
        if (hs_export_write_wall(path, 0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), half, &err)) {
            rc = hs_cli_fail(sc, &err);
            goto end;
        }
    }
    char *text = hs_cli_scene_text(sc);
    if (!text || hs_cli_write_file(tmp, "scene.ini", text)) {
        if (!text) fprintf(stderr, "hookswim: export: out of memory\n");
        free(text);
        rc = HS_EXIT_COMPUTE;
        goto end;
    }
    free(text);
    snprintf(path, sizeof path, "%s/run.pvd", tmp); /* last: the collection names only files written */
    if (hs_vtk_write_collection(path, e, (int)(done * per), &err)) {
        rc = hs_cli_fail(sc, &err);
        goto end;
    }
    int points, tris, bem;
    hs_export_counts(x, &points, &tris, &bem);
    struct stat sb;
    snprintf(path, sizeof path, "%s/%s", tmp, names[0]);
    double mb = stat(path, &sb) ? NAN : sb.st_size / 1e6;
    fprintf(stderr, "hookswim: %s/run.pvd: %ld frames (t = %g to %g tau, every %ld of %ld rows), %d points "
                    "(%d BEM nodes) and %d triangles per frame, %.3f MB per frame, in %.2f s (%.3f s per frame)\n",
            out, done, tr->v[0], tr->v[(size_t)HS_EXPORT_COLUMNS * (tr->rows - 1)], every, tr->rows, points, bem,
            tris, mb, spent, spent / (double)done);
end:
    hs_export_free(x);
    hs_dynamics_free(full);
    free(q);
    hs_dynamics_free(d);
    hs_swimmer_free(s);
    free(e);
    free(names);
    return rc;
}

int hs_cmd_export(int argc, char **argv)
{
    char *args[HS_MAX_SETS * 2 + 8];
    int n;
    export_args ea;
    int rc = take_args(argc, argv, args, &n, (int)(sizeof args / sizeof args[0]), &ea);
    if (rc) return rc;
    hs_args a;
    if ((rc = hs_cli_parse(n, args, HS_OPT_PROGRESS, &a))) return rc;
    const char *dir = a.scene;
    if (!dir) return hs_cli_bad("export needs the directory of a run (hookswim export DIR)", NULL);
    if (a.n_sets)
        return hs_cli_bad("export takes no --set: it writes the saved run as it was computed; for other "
                          "physics run a new run, got --set", a.sets[0]);
    struct stat sb;
    if (hs_cli_dry_run && stat(dir, &sb)) return 0; /* a run an earlier command would make: arguments checked */
    if (stat(dir, &sb) || !S_ISDIR(sb.st_mode)) {
        fprintf(stderr, "hookswim: export %s: %s\n", dir, stat(dir, &sb) ? strerror(errno) : "not a directory");
        return HS_EXIT_INPUT;
    }
    char out[4096], tmp[4200], scene_path[4200], csv_path[4200];
    snprintf(out, sizeof out, "%s", ea.out ? ea.out : dir);
    for (size_t l = strlen(out); l > 1 && out[l - 1] == '/'; l--) out[l - 1] = '\0';
    if (!ea.out) snprintf(out + strlen(out), sizeof out - strlen(out), "/export");
    if ((rc = check_out(out))) return rc;
    snprintf(scene_path, sizeof scene_path, "%s/scene.ini", dir);
    snprintf(csv_path, sizeof csv_path, "%s/trajectory.csv", dir);
    hs_scene sc;
    hs_error err;
    if (hs_scene_load(&sc, scene_path, NULL, 0, &err)) {
        fprintf(stderr, "hookswim: %s\n", err.msg);
        return err.status == HS_EINPUT ? HS_EXIT_INPUT : HS_EXIT_COMPUTE;
    }
    hs_csv tr = {0};
    if ((rc = hs_cli_read_csv(csv_path, hs_export_columns, HS_EXPORT_COLUMNS, HS_CSV_FINITE | HS_CSV_INCREASING,
                              &tr)))
        return rc;
    if (tr.rows < 1) {
        fprintf(stderr, "hookswim: %s: no rows: nothing to export\n", csv_path);
        hs_csv_free(&tr);
        return HS_EXIT_INPUT;
    }
    if (hs_cli_dry_run) {
        hs_csv_free(&tr);
        return 0;
    }
    snprintf(tmp, sizeof tmp, "%s.%ld.part", out, (long)getpid());
    if (mkdir(tmp, 0777)) {
        fprintf(stderr, "hookswim: export -o %s: cannot create %s: %s\n", out, tmp, strerror(errno));
        hs_csv_free(&tr);
        return HS_EXIT_INPUT;
    }
    struct sigaction sa = {0}, old_int, old_term;
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    rc = write_export(&sc, &tr, ea.every, !ea.no_traction, tmp, out, a.progress || isatty(STDERR_FILENO));
    if (!rc) rc = install(tmp, out);
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    if (rc) remove_folder(tmp);
    hs_csv_free(&tr);
    return rc;
}

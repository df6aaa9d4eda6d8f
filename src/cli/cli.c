/* cli.c - argument parsing, scene loading and reporting shared by the commands. */
#include "cli.h"

#include "hookswim/fileio.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int hs_cli_dry_run;

int hs_cli_bad(const char *what, const char *arg)
{
    fprintf(stderr, "hookswim: %s%s%s\n(hookswim --help for usage)\n", what, arg ? ": " : "",
            arg ? arg : "");
    return HS_EXIT_INPUT;
}

static const char *option_value(int argc, char **argv, int *i, const char *name)
{
    size_t n = strlen(name);
    if (argv[*i][n] == '=') return argv[*i] + n + 1;
    return *i + 1 < argc ? argv[++*i] : NULL;
}

static int is_opt(const char *s, const char *name)
{
    size_t n = strlen(name);
    return !strncmp(s, name, n) && (s[n] == '\0' || s[n] == '=');
}

int hs_cli_parse(int argc, char **argv, int allowed, hs_args *a)
{
    memset(a, 0, sizeof *a);
    for (int i = 2; i < argc; i++) {
        const char *s = argv[i];
        if (is_opt(s, "--set")) {
            const char *v = option_value(argc, argv, &i, "--set");
            if (!v) return hs_cli_bad("--set needs SECTION.KEY=VALUE", NULL);
            if (a->n_sets == HS_MAX_SETS) return hs_cli_bad("too many --set options", NULL);
            a->sets[a->n_sets++] = v;
        } else if ((allowed & HS_OPT_HEIGHT) && is_opt(s, "--height")) {
            const char *v = option_value(argc, argv, &i, "--height");
            if (!v) return hs_cli_bad("--height needs a number (abar)", NULL);
            char *end;
            a->height = strtod(v, &end);
            if (end == v || *end || !(a->height > 0) || a->height > 1e6)
                return hs_cli_bad("--height: expected a positive number of abar, got", v);
            a->has_height = 1;
        } else if ((allowed & HS_OPT_OUT) && is_opt(s, "--out")) {
            if (!(a->out = option_value(argc, argv, &i, "--out")) || !*a->out)
                return hs_cli_bad("--out needs a directory", NULL);
        } else if ((allowed & HS_OPT_SWEEP) && is_opt(s, "--sweep")) {
            if (!(a->sweep = option_value(argc, argv, &i, "--sweep")))
                return hs_cli_bad("--sweep needs KEY=START:STOP:STEP", NULL);
        } else if ((allowed & HS_OPT_RESUME) && is_opt(s, "--resume")) {
            if (!(a->resume = option_value(argc, argv, &i, "--resume")) || !*a->resume)
                return hs_cli_bad("--resume needs the directory of a run", NULL);
        } else if ((allowed & HS_OPT_RESUME) && !strcmp(s, "--new-trajectory")) {
            a->new_trajectory = 1;
        } else if ((allowed & HS_OPT_PROGRESS) && !strcmp(s, "--progress")) {
            a->progress = 1;
        } else if ((allowed & HS_OPT_FORCE) && !strcmp(s, "--force")) {
            a->force = 1;
        } else if (s[0] == '-' && s[1]) {
            return hs_cli_bad("unknown option", s);
        } else if (a->scene) {
            return hs_cli_bad("more than one scene file given; the second is", s);
        } else {
            a->scene = s;
        }
    }
    return 0;
}

int hs_cli_load(const hs_args *a, hs_scene *sc)
{
    hs_error err;
    hs_status st = hs_scene_load(sc, a->scene, a->sets, a->n_sets, &err);
    if (st) {
        fprintf(stderr, "hookswim: %s\n", err.msg);
        return st == HS_EINPUT ? HS_EXIT_INPUT : HS_EXIT_COMPUTE;
    }
    return 0;
}

int hs_cli_fail(const hs_scene *sc, const hs_error *err)
{
    if (err->status == HS_EINPUT || err->status == HS_EWALL) { /* EWALL here: a set-up through the wall */
        fprintf(stderr, "hookswim: %s: %s\n", sc->source, err->msg);
        return HS_EXIT_INPUT;
    }
    fprintf(stderr, "hookswim: %s failed: %s\n", sc->source, err->msg);
    return HS_EXIT_COMPUTE;
}

char *hs_cli_scene_text(const hs_scene *sc)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return NULL;
    hs_scene_write(sc, f);
    fclose(f);
    return buf;
}

int hs_cli_emit(cJSON *root, const hs_scene *sc)
{
    char *text = hs_cli_scene_text(sc);
    if (text) cJSON_AddStringToObject(root, "scene", text);
    free(text);
    char *out = cJSON_Print(root);
    cJSON_Delete(root);
    if (!out) {
        fprintf(stderr, "hookswim: out of memory writing JSON\n");
        return HS_EXIT_COMPUTE;
    }
    int ok = fputs(out, stdout) >= 0 && fputs("\n", stdout) >= 0 && fflush(stdout) == 0;
    free(out);
    if (!ok) {
        fprintf(stderr, "hookswim: cannot write to standard output\n");
        return HS_EXIT_COMPUTE;
    }
    return 0;
}

int hs_cli_write_file(const char *dir, const char *name, const char *text)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    hs_error err;
    if (!hs_file_write_atomic(path, text, strlen(text), &err)) return 0;
    fprintf(stderr, "hookswim: %s\n", err.msg);
    return -1;
}

int hs_cli_make_dir(const char *dir)
{
    struct stat st;
    if (!stat(dir, &st)) {
        if (S_ISDIR(st.st_mode)) return 0;
        fprintf(stderr, "hookswim: --out %s: exists and is not a directory\n", dir);
        return HS_EXIT_INPUT;
    }
    if (mkdir(dir, 0777)) {
        fprintf(stderr, "hookswim: --out %s: cannot create: %s\n", dir, strerror(errno));
        return HS_EXIT_INPUT;
    }
    return 0;
}

/* The files a run, a render or a plot writes into a run directory, run.lock aside. */
static const char *const run_files[] = {"scene.ini", "trajectory.csv", "checkpoint", "summary.json",
                                        "movie.mp4", "movie.mp4.part", "plot.png", "plot.svg"};

/* Whether s is one or more digits followed by tail. */
static int digits_then(const char *s, const char *tail)
{
    const char *p = s;
    while (*p >= '0' && *p <= '9') p++;
    return p > s && !strcmp(p, tail);
}

/* Whether t, the rest of a name after one of hookswim's, makes it that file's temporary
 * one: "" (the file itself), ".tmp" (checkpoint.h), ".PID.part" (fileio.h), ".tmp.XXXXXX"
 * (png.h). */
static int temporary_tail(const char *t)
{
    return !*t || !strcmp(t, ".tmp") || (t[0] == '.' && digits_then(t + 1, ".part")) ||
           (!strncmp(t, ".tmp.", 5) && strlen(t) == 11);
}

/* Whether name is one of run_files (or its temporary file) and not the scene file given. */
static int run_file(const char *dir, const char *name, const char *scene)
{
    size_t i = 0, n = sizeof run_files / sizeof *run_files;
    while (i < n && !(!strncmp(name, run_files[i], strlen(run_files[i])) &&
                      temporary_tail(name + strlen(run_files[i]))))
        i++;
    if (i == n) return 0;
    struct stat a, b;
    char path[4400];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return !(scene && !strcmp(name, "scene.ini") && !stat(path, &a) && !stat(scene, &b) && a.st_dev == b.st_dev &&
             a.st_ino == b.st_ino);
}

/* Whether name is a still of movie.h's (still_NNNNN.png, or its temporary file). */
static int still_file(const char *name)
{
    if (strncmp(name, "still_", 6)) return 0;
    const char *p = name + 6;
    while (*p >= '0' && *p <= '9') p++;
    return p > name + 6 && !strncmp(p, ".png", 4) && temporary_tail(p + 4) && strcmp(p + 4, ".tmp");
}

/* Whether dir/frames is a folder. */
static int has_frames(const char *dir, char *path, size_t n)
{
    struct stat sb;
    snprintf(path, n, "%s/frames", dir);
    return !lstat(path, &sb) && S_ISDIR(sb.st_mode);
}

/* Appends name to the comma-separated list in buf (n bytes). */
static void list_add(char *buf, size_t n, const char *name)
{
    size_t l = strlen(buf);
    if (l < n) snprintf(buf + l, n - l, "%s%s", l ? ", " : "", name);
}

int hs_cli_run_outputs(const char *dir, const char *scene, char *names, size_t n)
{
    int count = 0;
    char path[4400];
    if (n) names[0] = '\0';
    for (size_t i = 0; i < sizeof run_files / sizeof *run_files; i++) {
        struct stat sb;
        snprintf(path, sizeof path, "%s/%s", dir, run_files[i]);
        if (!lstat(path, &sb) && run_file(dir, run_files[i], scene)) {
            count++;
            if (n) list_add(names, n, run_files[i]);
        }
    }
    if (has_frames(dir, path, sizeof path)) {
        count++;
        if (n) list_add(names, n, "frames/");
    }
    return count;
}

/* Removes the entries of folder dir that take(dir, name, scene) names but skip; says
 * each failure.  Returns how many failed. */
static int remove_entries(const char *dir, int (*take)(const char *, const char *, const char *),
                          const char *scene, const char *skip)
{
    DIR *d = opendir(dir);
    if (!d) {
        fprintf(stderr, "hookswim: warning: --force: cannot read %s: %s\n", dir, strerror(errno));
        return 1;
    }
    int failed = 0;
    const struct dirent *e;
    while ((e = readdir(d))) {
        char path[4800];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if ((skip && !strcmp(e->d_name, skip)) || !take(dir, e->d_name, scene)) continue;
        if (remove(path) && errno != ENOENT) {
            fprintf(stderr, "hookswim: warning: --force: cannot remove %s: %s\n", path, strerror(errno));
            failed++;
        }
    }
    closedir(d);
    return failed;
}

static int frames_still(const char *dir, const char *name, const char *scene)
{
    (void)dir;
    (void)scene;
    return still_file(name);
}

int hs_cli_clear_run(const char *dir, const char *scene, int keep)
{
    char frames[4400];
    int failed = remove_entries(dir, run_file, scene, keep & HS_KEEP_MOVIE ? "movie.mp4.part" : NULL);
    if (!has_frames(dir, frames, sizeof frames)) return failed;
    failed += remove_entries(frames, frames_still, NULL, NULL);
    if (!(keep & HS_KEEP_FRAMES) && rmdir(frames)) {
        if (errno == ENOTEMPTY || errno == EEXIST)
            fprintf(stderr, "hookswim: --force: %s kept: it holds files other than hookswim's stills\n", frames);
        else {
            fprintf(stderr, "hookswim: warning: --force: cannot remove %s: %s\n", frames, strerror(errno));
            failed++;
        }
    }
    return failed;
}

int hs_cli_read_csv(const char *path, const char *const *names, int n, int flags, hs_csv *out)
{
    hs_error err;
    hs_status st = hs_csv_read(path, names, n, flags, out, &err);
    if (!st) return 0;
    fprintf(stderr, "hookswim: %s\n", err.msg);
    return st == HS_ENOMEM ? HS_EXIT_COMPUTE : HS_EXIT_INPUT;
}

const char *hs_cli_eta(double seconds, char *buf, size_t n)
{
    if (!isfinite(seconds) || seconds < 0) snprintf(buf, n, "?");
    else if (seconds < 120) snprintf(buf, n, "%.0f s", seconds + 0.0); /* + 0.0: -0 is 0 */
    else if (seconds < 7200) snprintf(buf, n, "%.0f min", seconds / 60);
    else snprintf(buf, n, "%.1f h", seconds / 3600);
    return buf;
}

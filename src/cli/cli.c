/* cli.c - argument parsing, scene loading and reporting shared by the commands. */
#include "cli.h"

#include "hookswim/fileio.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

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
        } else if ((allowed & HS_OPT_PROGRESS) && !strcmp(s, "--progress")) {
            a->progress = 1;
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

int hs_cli_read_csv(const char *path, const char *const *names, int n, int flags, hs_csv *out)
{
    hs_error err;
    hs_status st = hs_csv_read(path, names, n, flags, out, &err);
    if (!st) return 0;
    fprintf(stderr, "hookswim: %s\n", err.msg);
    return st == HS_ENOMEM ? HS_EXIT_COMPUTE : HS_EXIT_INPUT;
}

/* cmd_figure.c - `hookswim figure NAME|all`: the paper's figures (figure.h) into a
 * directory, with their data, scenes and a line against the paper. */
#include "cli.h"

#include "hookswim/figure.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

static int run_study(void *user, const char *dir, const int *points, int n_points)
{
    int show = *(const int *)user;
    if (show) fprintf(stderr, "\n");
    return hs_cli_study_run(dir, 0, 0, show, points, n_points, 0);
}

static void on_progress(void *user, const char *figure, const char *what, double fraction)
{
    if (!*(const int *)user) return;
    fprintf(stderr, "\rhookswim: %s %3.0f%% %-70.70s", figure, 100 * fraction, what);
    fflush(stderr);
}

int hs_cmd_figure(int argc, char **argv)
{
    const char *name = NULL, *out = "figures";
    int quick = 0, partial = 0, redraw = 0, show = isatty(2), list = 0;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--out")) {
            if (i + 1 >= argc) return hs_cli_bad("figure --out needs a directory", NULL);
            out = argv[++i];
        } else if (!strcmp(a, "--quick")) {
            quick = 1;
        } else if (!strcmp(a, "--partial")) {
            partial = 1;
        } else if (!strcmp(a, "--redraw")) {
            redraw = 1;
        } else if (!strcmp(a, "--progress")) {
            show = 1;
        } else if (!strcmp(a, "--list")) {
            list = 1;
        } else if (a[0] == '-') {
            return hs_cli_bad("figure: unknown option", a);
        } else if (!name) {
            name = a;
        } else {
            return hs_cli_bad("figure takes one NAME (or all); extra argument", a);
        }
    }
    int n;
    const hs_figure_info *figs = hs_figure_list(&n);
    if (list) {
        if (hs_cli_dry_run) return 0;
        for (int i = 0; i < n; i++) printf("%-15s %s\n", figs[i].name, figs[i].what);
        return 0;
    }
    if (!name) return hs_cli_bad("usage: hookswim figure NAME|all [--out DIR] [--quick] [--partial | --redraw] [--progress] | --list", NULL);
    int all = !strcmp(name, "all"), found = all;
    for (int i = 0; i < n && !found; i++) found = !strcmp(figs[i].name, name);
    if (!found) return hs_cli_bad("figure: no such figure (hookswim figure --list)", name);
    if (hs_cli_dry_run) return 0;
    int rc = hs_cli_make_dir(out);
    if (rc) return rc;
    for (int i = 0; i < n && !rc; i++) {
        /* all: the paper's own (fig1 to fig10, not their -continued forms or the map) */
        if (all ? strncmp(figs[i].name, "fig", 3) || strchr(figs[i].name, '-') : strcmp(figs[i].name, name)) continue;
        hs_figure_opts o = {.out_dir = out, .quick = quick, .progress = on_progress, .user = &show,
                            .run_study = run_study, .partial = partial, .redraw = redraw};
        hs_figure_result r;
        hs_error err = {0};
        hs_status st = hs_figure_make(figs[i].name, &o, &r, &err);
        if (show) fprintf(stderr, "\r%-90s\r", "");
        if (st) {
            char own[80]; /* the figures' own messages name the figure already */
            snprintf(own, sizeof own, "figure %s:", figs[i].name);
            if (strncmp(err.msg, own, strlen(own)))
                fprintf(stderr, "hookswim: %s %s\n", own, err.msg);
            else
                fprintf(stderr, "hookswim: %s\n", err.msg);
            rc = st == HS_EINPUT ? HS_EXIT_INPUT : HS_EXIT_COMPUTE;
            break;
        }
        char text[1400], file[64];
        snprintf(text, sizeof text, "%s%s: %s\ncomputed in %.1f s\n", figs[i].name, quick ? " (quick)" : "",
                 r.summary, r.seconds);
        snprintf(file, sizeof file, "%s.txt", figs[i].name);
        if (hs_cli_write_file(out, file, text)) {
            rc = HS_EXIT_COMPUTE;
        }
        printf("%s: %s (%.1f s)\n  %s\n", figs[i].name, r.png, r.seconds, r.summary);
    }
    return rc;
}

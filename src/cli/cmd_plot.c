/* cmd_plot.c - `hookswim plot DIR`: a quick plot of a saved run's trajectory.csv (or any
 * CSV of hookswim's: sweep.csv, a figure's data) through plot.h. */
#include "cli.h"

#include "hookswim/plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* Axis labels for the columns hookswim writes; others are labelled by their name. */
static const struct {
    const char *column, *label;
} LABELS[] = {
    {"t", "t (τ̄)"},           {"psi", "ψ (rad)"},         {"h", "h (ā)"},
    {"gap", "gap (ā)"},        {"x", "x (ā)"},              {"y", "y (ā)"},
    {"z", "z (ā)"},            {"omega_M", "ω#dM#u (rad/τ̄)"}, {"revolutions", "motor revolutions"},
    {"hook.stiffness", "k#uH#d"}, {"psi_star", "ψ* (rad)"}, {"Lambda", "Λ (1/τ̄)"},
    {"U_star", "U* (ā/τ̄)"},   {"hook.length", "L#uH#d (ā)"}, {"dt", "Δt (τ̄)"},
};

static const char *label_of(const char *col)
{
    for (size_t i = 0; i < sizeof LABELS / sizeof LABELS[0]; i++)
        if (!strcmp(LABELS[i].column, col)) return LABELS[i].label;
    return col;
}

int hs_cmd_plot(int argc, char **argv)
{
    const char *src = NULL, *xcol = "t", *ycols = "psi", *out = NULL;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--x") || !strcmp(a, "--y") || !strcmp(a, "-o")) {
            if (!v || !*v) return hs_cli_bad("plot: this option needs a value:", a);
            if (a[2] == 'x') xcol = v;
            else if (a[2] == 'y') ycols = v;
            else out = v;
            i++;
        } else if (a[0] == '-' && a[1]) {
            return hs_cli_bad("plot: unknown option", a);
        } else if (!src) {
            src = a;
        } else {
            return hs_cli_bad("plot takes one run directory or CSV file; extra argument", a);
        }
    }
    if (!src) return hs_cli_bad("usage: hookswim plot DIR|FILE.csv [--x COLUMN] [--y COLUMN,...] [-o OUT.png]", NULL);
    char csv[4096], png[4096], svg[4200];
    struct stat sb;
    int is_dir = !stat(src, &sb) && S_ISDIR(sb.st_mode);
    if (is_dir) snprintf(csv, sizeof csv, "%s/trajectory.csv", src);
    else snprintf(csv, sizeof csv, "%s", src);
    if (out) snprintf(png, sizeof png, "%s", out);
    else if (is_dir) snprintf(png, sizeof png, "%s/plot.png", src);
    else snprintf(png, sizeof png, "%.*s.png", (int)(strlen(src) > 4 && !strcmp(src + strlen(src) - 4, ".csv") ?
                                                         strlen(src) - 4 : strlen(src)), src);
    size_t l = strlen(png);
    if (l < 5 || strcmp(png + l - 4, ".png")) return hs_cli_bad("plot: the output must be a .png file, got", png);
    snprintf(svg, sizeof svg, "%.*s.svg", (int)(l - 4), png);
    if (hs_cli_dry_run) return 0; /* the CSV may be an earlier command's output */

    /* the columns: x, then the comma-separated y's */
    char *ys = strdup(ycols);
    const char *names[17];
    int n = 0;
    names[n++] = xcol;
    for (char *save = NULL, *tok = strtok_r(ys, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (n == 17) {
            free(ys);
            return hs_cli_bad("plot: at most 16 columns in --y", ycols);
        }
        names[n++] = tok;
    }
    if (n < 2) {
        free(ys);
        return hs_cli_bad("plot: --y names no column:", ycols);
    }
    hs_csv t;
    int rc = hs_cli_read_csv(csv, names, n, 0, &t);
    if (rc) {
        free(ys);
        return rc;
    }
    double *col = malloc(sizeof(double) * (size_t)t.rows * (size_t)n);
    hs_plot_series series[16];
    for (int k = 0; col && k < n; k++)
        for (long i = 0; i < t.rows; i++) col[(size_t)k * t.rows + i] = t.v[(size_t)n * i + k];
    for (int k = 1; col && k < n; k++)
        series[k - 1] = (hs_plot_series){.x = col, .y = col + (size_t)k * t.rows, .n = (int)t.rows,
                                         .label = n > 2 ? label_of(names[k]) : NULL, .colour = -1};
    hs_plot_panel p = {.xlabel = label_of(xcol), .ylabel = n == 2 ? label_of(names[1]) : "",
                       .series = series, .n_series = n - 1, .xmin = NAN, .xmax = NAN, .ymin = NAN,
                       .ymax = NAN, .legend = HS_LEGEND_TOP_RIGHT};
    hs_error err = {0};
    hs_plot_opts o = {.svg_path = svg};
    if (!col) {
        fprintf(stderr, "hookswim: plot: out of memory\n");
        rc = HS_EXIT_COMPUTE;
    } else if (hs_plot_write(png, &p, 1, &o, &err)) {
        fprintf(stderr, "hookswim: %s\n", err.msg);
        rc = err.status == HS_EINPUT ? HS_EXIT_INPUT : HS_EXIT_COMPUTE;
    } else {
        printf("%s (and %s): %s against %s, %ld rows of %s\n", png, svg, ycols, xcol, t.rows, csv);
    }
    free(col);
    free(t.v);
    free(ys);
    return rc;
}

/* cmd_plot.c - `hookswim plot DIR|FILE.csv`: a quick plot of any CSV hookswim writes (a
 * run's trajectory.csv, a sweep's sweep.csv, a figure's data, a study's index.csv)
 * through plot.h.
 *
 * The table is read whole (hs_csv_table_read): a column of numbers (empty and nan cells
 * are gaps) can be an axis; a text column, or one of numbers named panel or series, is a
 * key: the rows are split into one series per value of the keys (a key the same in every
 * row left out; --by chooses them, --by none takes none), and where t goes back (fig3.csv: one run after another) a new series
 * starts.  The axes, unless --x and --y name them: x is t where there is one, else the
 * first column of numbers that is not bookkeeping (point, row, panel, series, from,
 * continued_from_k_H, wall_seconds, converged, iterations); y is psi against t, else psi_star, else h_mean
 * where there is one holding a number, else the next (up to 3) such columns after x that hold a number.
 * The line printed says how many series were drawn (those with a finite point).  When both axes are lengths (x,
 * y, z, h, gap, ...) they have equal scales. */
#include "cli.h"

#include "hookswim/plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

enum { MAX_Y = 16, MAX_KEYS = 8, MAX_GROUPS = 32, MAX_SERIES = 64 };

/* Axis labels for the columns hookswim writes; others are labelled by their name. */
static const struct {
    const char *column, *label;
} LABELS[] = {
    {"t", "t (τ̄)"},           {"psi", "ψ (rad)"},         {"h", "h (ā)"},
    {"gap", "gap (ā)"},        {"x", "x (ā)"},              {"y", "y (ā)"},
    {"z", "z (ā)"},            {"omega_M", "ω#dM#u (rad/τ̄)"}, {"revolutions", "motor revolutions"},
    {"hook.stiffness", "k#uH#d"}, {"k_H", "k#uH#d"},       {"psi_star", "ψ* (rad)"},
    {"Lambda", "Λ (1/τ̄)"},    {"U_star", "U* (ā/τ̄)"},     {"hook.length", "L#uH#d (ā)"},
    {"dt", "Δt (τ̄)"},         {"h_mean", "h̄ (ā)"},        {"t_end", "t#dend#u (τ̄)"},
};

static const char *const BOOKKEEPING[] = {"point", "row", "panel", "series", "from", "continued_from_k_H",
                                          "wall_seconds", "converged", "iterations", NULL};
static const char *const NUMERIC_KEYS[] = {"panel", "series", NULL};
static const char *const LENGTHS[] = {"x", "y", "z", "h", "gap", "h_min", "h_max", "h_mean", "gap_min",
                                      "orbit_radius", "last_tau_h_min", "last_tau_h_max", "last_tau_gap_min", NULL};

static int in(const char *const *list, const char *s)
{
    for (int i = 0; list[i]; i++)
        if (!strcmp(list[i], s)) return 1;
    return 0;
}

static const char *label_of(const char *col)
{
    for (size_t i = 0; i < sizeof LABELS / sizeof LABELS[0]; i++)
        if (!strcmp(LABELS[i].column, col)) return LABELS[i].label;
    return col;
}

static int column(const hs_csv_table *t, const char *name)
{
    for (int c = 0; c < t->ncols; c++)
        if (!strcmp(t->names[c], name)) return c;
    return -1;
}

/* The column of numbers called name, or -1. */
static int numbers(const hs_csv_table *t, const char *name)
{
    int c = column(t, name);
    return c >= 0 && !t->text[c] ? c : -1;
}

/* The names of t's columns (of numbers only, or all), comma-separated, into buf (n bytes). */
static const char *column_list(const hs_csv_table *t, int numbers_only, char *buf, size_t n)
{
    size_t l = 0;
    buf[0] = '\0';
    for (int c = 0; c < t->ncols && l < n; c++)
        if (!numbers_only || !t->text[c]) l += (size_t)snprintf(buf + l, n - l, "%s%s", l ? ", " : "", t->names[c]);
    return buf[0] ? buf : "none";
}

static const char *numeric_list(const hs_csv_table *t, char *buf, size_t n) { return column_list(t, 1, buf, n); }

static int is_number(const char *s)
{
    char *end;
    strtod(s, &end);
    return !*s || (end != s && !*end);
}

/* The column of numbers name (an axis asked with what, "--x" or "--y"), or -1 with the
 * reason said: the file, the line and the column. */
static int axis_column(const hs_csv_table *t, const char *path, const char *name, const char *what)
{
    char list[2048];
    int c = column(t, name);
    if (c < 0) {
        fprintf(stderr, "hookswim: plot %s %s: %s:%ld: no column '%s' in the header; its columns of numbers: %s\n",
                what, name, path, t->header_line, name, numeric_list(t, list, sizeof list));
        return -1;
    }
    if (t->text[c]) {
        long r = 0; /* the first cell that is not a number */
        while (r + 1 < t->rows && is_number(t->text[c][r])) r++;
        fprintf(stderr, "hookswim: plot %s %s: %s:%ld: column %d ('%s') holds text ('%.60s'), not numbers; its "
                        "columns of numbers: %s\n", what, name, path, t->line[r], c + 1, name, t->text[c][r],
                numeric_list(t, list, sizeof list));
        return -1;
    }
    return c;
}

/* Whether column c holds a finite number. */
static int any_finite(const hs_csv_table *t, int c)
{
    for (long r = 0; r < t->rows; r++)
        if (isfinite(t->v[(size_t)r * t->ncols + c])) return 1;
    return 0;
}

/* Whether every row of column c holds the same (a key that splits nothing). */
static int constant(const hs_csv_table *t, int c)
{
    for (long r = 1; r < t->rows; r++)
        if (t->text[c] ? strcmp(t->text[c][r], t->text[c][0])
                       : memcmp(&t->v[(size_t)r * t->ncols + c], &t->v[c], sizeof(double)))
            return 0;
    return 1;
}

/* The default x (see the top of this file) into *xc. */
static int default_x(const hs_csv_table *t, const char *path, int *xc)
{
    char list[2048];
    *xc = numbers(t, "t");
    for (int c = 0; c < t->ncols && *xc < 0; c++)
        if (!t->text[c] && !in(BOOKKEEPING, t->names[c])) *xc = c;
    if (*xc >= 0) return 0;
    fprintf(stderr, "hookswim: plot %s: no column of numbers to plot (its columns of numbers: %s)\n", path,
            numeric_list(t, list, sizeof list));
    return HS_EXIT_INPUT;
}

/* The default y against column xc (see the top of this file) into yc[*ny]. */
static int default_y(const hs_csv_table *t, const char *path, int xc, int *yc, int *ny)
{
    char list[2048];
    int psi = numbers(t, "psi"), psi_star = numbers(t, "psi_star"), h_mean = numbers(t, "h_mean");
    *ny = 0;
    if (!strcmp(t->names[xc], "t") && psi >= 0) yc[(*ny)++] = psi;
    else if (psi_star >= 0 && psi_star != xc && any_finite(t, psi_star)) yc[(*ny)++] = psi_star;
    else if (h_mean >= 0 && h_mean != xc && any_finite(t, h_mean)) yc[(*ny)++] = h_mean;
    else
        for (int c = xc + 1; c < t->ncols && *ny < 3; c++)
            if (!t->text[c] && !in(BOOKKEEPING, t->names[c]) && any_finite(t, c)) yc[(*ny)++] = c;
    if (!*ny) {
        fprintf(stderr, "hookswim: plot %s: nothing to plot against %s by default; its columns of numbers: %s (choose "
                        "with --x and --y)\n", path, t->names[xc], numeric_list(t, list, sizeof list));
        return HS_EXIT_INPUT;
    }
    return 0;
}

/* Row r's key: its cells of the key columns, "name value" joined by ", ", into buf. */
static void key_of(const hs_csv_table *t, long r, const int *keys, int nk, char *buf, size_t n)
{
    size_t l = 0;
    buf[0] = '\0';
    for (int k = 0; k < nk && l < n; k++) {
        int c = keys[k];
        char num[32];
        const char *cell = t->text[c] ? t->text[c][r] : num;
        if (!t->text[c]) snprintf(num, sizeof num, "%g", t->v[(size_t)r * t->ncols + c]);
        l += (size_t)snprintf(buf + l, n - l, "%s%s %s", l ? ", " : "", t->names[c], cell);
    }
}

typedef struct groups {
    int n;
    long *of;                    /* rows: each row's group */
    char label[MAX_GROUPS][160];
    long count[MAX_GROUPS];
} groups;

/* Splits t's rows into groups by the key columns and by t going back; labels them. */
static int split_rows(const hs_csv_table *t, const char *path, const int *keys, int nk, int xc, const int *yc,
                      int ny, groups *g)
{
    int tc = numbers(t, "t"), segment = 0, seg[MAX_GROUPS];
    g->n = 0;
    if (!(g->of = malloc(sizeof(long) * (size_t)t->rows))) return HS_EXIT_COMPUTE;
    for (long r = 0; r < t->rows; r++) {
        char key[160];
        if (tc >= 0 && r > 0 && t->v[(size_t)r * t->ncols + tc] < t->v[(size_t)(r - 1) * t->ncols + tc]) segment++;
        key_of(t, r, keys, nk, key, sizeof key);
        int k = 0;
        while (k < g->n && !(seg[k] == segment && !strcmp(g->label[k], key))) k++;
        if (k == g->n) {
            if (g->n == MAX_GROUPS) {
                fprintf(stderr, "hookswim: plot %s:%ld: more than %d series (%s%s); choose the key columns with --by "
                                "COLUMN,... or --by none\n", path, t->line[r], MAX_GROUPS, key,
                        tc >= 0 && segment ? ", or t going back" : "");
                return HS_EXIT_INPUT;
            }
            snprintf(g->label[k], sizeof g->label[k], "%s", key);
            seg[k] = segment;
            g->count[k] = 0;
            g->n++;
        }
        g->of[r] = k;
        g->count[k]++;
    }
    if (nk || g->n < 2) return 0;
    /* groups made by t going back: named by a column constant in each that tells them apart */
    for (int c = 0; c < t->ncols; c++) {
        int skip = t->text[c] || c == xc || c == tc;
        for (int k = 0; k < ny; k++) skip |= c == yc[k];
        double first[MAX_GROUPS];
        int seen[MAX_GROUPS] = {0}, constant = !skip, differ = 0;
        for (long r = 0; r < t->rows && constant; r++) {
            double v = t->v[(size_t)r * t->ncols + c];
            long k = g->of[r];
            if (!seen[k]) first[k] = v, seen[k] = 1;
            constant = v == first[k];
            differ |= v != first[0];
        }
        if (!constant || !differ) continue;
        for (int k = 0; k < g->n; k++) snprintf(g->label[k], sizeof g->label[k], "%s = %g", t->names[c], first[k]);
        return 0;
    }
    for (int k = 0; k < g->n; k++) snprintf(g->label[k], sizeof g->label[k], "run %d", k + 1);
    return 0;
}

int hs_cmd_plot(int argc, char **argv)
{
    const char *src = NULL, *xcol = NULL, *ycols = NULL, *out = NULL, *by = NULL;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--x") || !strcmp(a, "--y") || !strcmp(a, "-o") || !strcmp(a, "--by")) {
            if (!v || !*v) return hs_cli_bad("plot: this option needs a value:", a);
            if (!strcmp(a, "--x")) xcol = v;
            else if (!strcmp(a, "--y")) ycols = v;
            else if (!strcmp(a, "--by")) by = v;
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
    if (!src)
        return hs_cli_bad("usage: hookswim plot DIR|FILE.csv [--x COLUMN] [--y COLUMN,...] [--by COLUMN,...|none] "
                          "[-o OUT.png]", NULL);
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

    hs_csv_table t;
    hs_error err = {0};
    hs_status st = hs_csv_table_read(csv, &t, &err);
    if (st) {
        fprintf(stderr, "hookswim: plot: %s\n", err.msg);
        return st == HS_ENOMEM ? HS_EXIT_COMPUTE : HS_EXIT_INPUT;
    }
    int rc = 0, xc = -1, yc[MAX_Y], ny = 0, keys[MAX_KEYS], nk = 0;
    groups g = {0};
    double *pts = NULL;
    hs_plot_series series[MAX_SERIES];
    char labels[MAX_SERIES][200];
    char names[512] = "";
    if (xcol) rc = (xc = axis_column(&t, csv, xcol, "--x")) < 0 ? HS_EXIT_INPUT : 0;
    else rc = default_x(&t, csv, &xc);
    char *list = ycols ? strdup(ycols) : NULL, *bys = by ? strdup(by) : NULL;
    if ((ycols && !list) || (by && !bys)) rc = HS_EXIT_COMPUTE;
    for (char *save = NULL, *tok = rc || !ycols ? NULL : strtok_r(list, ",", &save); tok;
         tok = strtok_r(NULL, ",", &save)) {
        if (ny == MAX_Y) {
            rc = hs_cli_bad("plot: at most 16 columns in --y", ycols);
            break;
        }
        if ((yc[ny++] = axis_column(&t, csv, tok, "--y")) < 0) {
            rc = HS_EXIT_INPUT;
            break;
        }
    }
    if (!rc && ycols && !ny) rc = hs_cli_bad("plot: --y names no column:", ycols);
    if (!rc && !ycols) rc = default_y(&t, csv, xc, yc, &ny);
    /* the keys: --by's, or the text columns and panel, series */
    if (!rc && by && strcmp(by, "none")) {
        for (char *save = NULL, *tok = strtok_r(bys, ",", &save); tok && !rc;
             tok = strtok_r(NULL, ",", &save)) {
            if (nk == MAX_KEYS) rc = hs_cli_bad("plot: at most 8 columns in --by", by);
            else if ((keys[nk++] = column(&t, tok)) < 0) {
                char nl[2048];
                fprintf(stderr, "hookswim: plot --by %s: %s:%ld: no column '%s' in the header; its columns: %s\n", tok,
                        csv, t.header_line, tok, column_list(&t, 0, nl, sizeof nl));
                rc = HS_EXIT_INPUT;
            }
        }
    } else if (!rc && !by) {
        for (int c = 0; c < t.ncols && nk < MAX_KEYS; c++) {
            int axis = c == xc;
            for (int k = 0; k < ny; k++) axis |= c == yc[k];
            if (!axis && (t.text[c] || in(NUMERIC_KEYS, t.names[c])) && !constant(&t, c)) keys[nk++] = c;
        }
    }
    if (!rc) rc = split_rows(&t, csv, keys, nk, xc, yc, ny, &g);
    if (!rc && g.n * ny > MAX_SERIES) {
        fprintf(stderr, "hookswim: plot %s: %d series of %d columns each are more than %d lines; fewer --y columns, or "
                        "other --by keys\n", csv, g.n, ny, MAX_SERIES);
        rc = HS_EXIT_INPUT;
    }
    /* each series: its group's rows, a gap (NAN) where rows of other groups lie between */
    int n_series = 0, n_drawn = 0, drawn[MAX_SERIES] = {0}, lengths = in(LENGTHS, t.names[xc < 0 ? 0 : xc]);
    if (!rc && !(pts = malloc(sizeof(double) * 4 * (size_t)t.rows * (size_t)ny))) rc = HS_EXIT_COMPUTE;
    for (int k = 0; !rc && k < ny; k++) {
        lengths &= in(LENGTHS, t.names[yc[k]]);
        double *x = pts + (size_t)4 * t.rows * k, *y = x + 2 * t.rows;
        long used = 0;
        for (int q = 0; q < g.n; q++) {
            long start = used, last = -2;
            for (long r = 0; r < t.rows; r++) {
                if (g.of[r] != q) continue;
                if (last >= 0 && r != last + 1) x[used] = y[used] = NAN, used++;
                x[used] = t.v[(size_t)r * t.ncols + xc];
                y[used++] = t.v[(size_t)r * t.ncols + yc[k]];
                last = r;
            }
            hs_plot_series *s = &series[n_series];
            char *lab = labels[n_series];
            if (g.n > 1 && ny > 1) snprintf(lab, sizeof labels[0], "%s: %s", label_of(t.names[yc[k]]), g.label[q]);
            else snprintf(lab, sizeof labels[0], "%s", g.n > 1 ? g.label[q] : ny > 1 ? label_of(t.names[yc[k]]) : "");
            *s = (hs_plot_series){.x = x + start, .y = y + start, .n = (int)(used - start), .label = lab,
                                  .style = g.count[q] <= 60 ? HS_PLOT_LINE_POINTS : HS_PLOT_LINE,
                                  .colour = (g.n > 1 ? q : k) % 8, .dashed = g.n > 1 && k % 2};
            for (long i = 0; i < s->n && !drawn[n_series]; i++) drawn[n_series] = isfinite(s->x[i]) && isfinite(s->y[i]);
            n_drawn += drawn[n_series++];
        }
        size_t nl = strlen(names);
        snprintf(names + nl, sizeof names - nl, "%s%s", k ? "," : "", t.names[yc[k]]);
    }
    if (!rc && !n_drawn) {
        fprintf(stderr, "hookswim: plot %s: no row has numbers in both %s and %s (their cells are empty or nan)\n", csv,
                t.names[xc], names);
        rc = HS_EXIT_INPUT;
    }
    if (!rc) {
        hs_plot_panel p = {.xlabel = label_of(t.names[xc]), .ylabel = ny == 1 ? label_of(t.names[yc[0]]) : "",
                           .series = series, .n_series = n_series, .xmin = NAN, .xmax = NAN, .ymin = NAN,
                           .ymax = NAN, .legend = HS_LEGEND_TOP_RIGHT, .equal_scales = lengths};
        hs_plot_opts o = {.svg_path = svg};
        if (hs_plot_write(png, &p, 1, &o, &err)) {
            fprintf(stderr, "hookswim: plot %s: %s\n", csv, err.msg);
            rc = err.status == HS_EINPUT ? HS_EXIT_INPUT : HS_EXIT_COMPUTE;
        } else {
            printf("%s (and %s): %s against %s, %d series drawn%s, %ld rows of %s\n", png, svg, names, t.names[xc],
                   n_drawn, lengths ? ", equal scales" : "", t.rows, csv);
        }
    }
    free(pts);
    free(g.of);
    free(list);
    free(bys);
    hs_csv_table_free(&t);
    return rc;
}

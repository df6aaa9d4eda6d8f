/* fuzz_csv.c - named numeric columns of CSV files (hs_csv_read), and whole tables with
 * text columns (hs_csv_table_read, checked by check_table below).
 *
 * Each input is read with every flag combination and a few sets of column names (a
 * run's trajectory columns as `hookswim render` asks for them, a sweep's, one column,
 * a name twice, none).  The oracle, beyond the sanitizers: an accepted read has rows,
 * with HS_CSV_FINITE finite values and with HS_CSV_INCREASING a first column that does
 * not decrease, and its first row is what a plain split of the text at its commas gives
 * (the column of a name is the last field of the header so named); a refused one leaves
 * the result empty. */
#include "hookswim/csv.h"
#include "fuzz_util.h"

#include <math.h>

enum { MAX_INPUT = 1 << 20 };

/* src/movie/movie.c's hs_movie_columns */
static const char *const trajectory[] = {"t",    "x",    "y",    "z",  "eB_x", "eB_y", "eB_z", "eP_x", "eP_y",
                                         "eP_z", "n1",   "n2",   "n3", "m1",   "m2",   "m3",   "phi_H"};
static const char *const sweep[] = {"hook.stiffness", "psi_star", "Lambda", "U_star"};
static const char *const one[] = {"t"};
static const char *const twice[] = {"x", "x", "t"};

static const struct {
    const char *const *names;
    int n;
} sets[] = {{trajectory, 17}, {sweep, 4}, {one, 1}, {twice, 3}, {one, 0}};

/* Field `index` of the line at s (up to its end, "\r\n" or "\n"), NUL-terminated in
 * out; -1 when the line has fewer fields. */
static int field(const char *s, const char *end, int index, char *out, size_t cap)
{
    for (int i = 0; i < index; i++) {
        const char *comma = memchr(s, ',', (size_t)(end - s));
        if (!comma) return -1;
        s = comma + 1;
    }
    const char *comma = memchr(s, ',', (size_t)(end - s));
    size_t n = (size_t)((comma ? comma : end) - s);
    if (n >= cap) n = cap - 1;
    memcpy(out, s, n);
    out[n] = 0;
    return 0;
}

/* The end of the line at s (its '\n', or the text's end), a '\r' before it excluded. */
static const char *line_end(const char *s, const char *text_end)
{
    if (s >= text_end) return text_end;
    const char *nl = memchr(s, '\n', (size_t)(text_end - s));
    const char *e = nl ? nl : text_end;
    if (e > s && e[-1] == '\r') e--;
    return e;
}

/* Checks the first row of an accepted read against the text split at its commas. */
static void check_first_row(const char *text, size_t size, const char *const *names, int n, const double *row)
{
    const char *end = text + size, *h_end = line_end(text, end);
    if (memchr(text, '\0', (size_t)(h_end - text))) return; /* NULs: the text ends early there */
    const char *r = memchr(text, '\n', size);
    if (!r) fuzz_fail("rows accepted without a second line", text, size, NULL, 0);
    r++;
    while (r < end && (*r == '\n' || (*r == '\r' && r + 1 < end && r[1] == '\n'))) r += *r == '\n' ? 1 : 2;
    const char *r_end = line_end(r, end);
    if (memchr(r, '\0', (size_t)(r_end - r))) return;
    for (int k = 0; k < n; k++) {
        char *name = malloc(size + 1), *value = malloc(size + 1);
        int col = -1;
        if (!name || !value) abort();
        for (int i = 0; !field(text, h_end, i, name, size + 1); i++)
            if (!strcmp(name, names[k])) col = i;
        if (col < 0) fuzz_fail("a column that the header lacks was read", text, size, names[k], strlen(names[k]));
        if (field(r, r_end, col, value, size + 1)) fuzz_fail("the first row lacks a column read", text, size, NULL, 0);
        double v = strtod(value, NULL);
        if (!(isnan(v) && isnan(row[k])) && memcmp(&v, &row[k], sizeof v))
            fuzz_fail("a value is not the one in its column", text, size, names[k], strlen(names[k]));
        free(name);
        free(value);
    }
}

/* The whole table (hs_csv_table_read, `hookswim plot`): an accepted one has a header and
 * rows on increasing lines after it, a text column a cell in every row and no numbers; a
 * refused one is left empty. */
static void check_table(const char *path)
{
    hs_csv_table t;
    hs_error err = {0};
    if (hs_csv_table_read(path, &t, &err)) {
        if (t.v || t.rows || t.names || t.ncols) fuzz_fail("a refused table left data", err.msg, strlen(err.msg), NULL, 0);
        return;
    }
    if (t.rows <= 0 || t.ncols <= 0 || t.ncols > HS_CSV_MAX_COLUMNS || !t.names || !t.v || !t.text || !t.line)
        fuzz_fail("an accepted table without rows or columns", NULL, 0, NULL, 0);
    for (int c = 0; c < t.ncols; c++) {
        if (!t.names[c]) fuzz_fail("a column without its name", NULL, 0, NULL, 0);
        for (long r = 0; t.text[c] && r < t.rows; r++)
            if (!t.text[c][r] || !isnan(t.v[(size_t)r * t.ncols + c]))
                fuzz_fail("a text column's cell missing, or a number in it", NULL, 0, NULL, 0);
    }
    for (long r = 0; r < t.rows; r++)
        if (t.line[r] <= (r ? t.line[r - 1] : t.header_line)) fuzz_fail("rows out of line order", NULL, 0, NULL, 0);
    hs_csv_table_free(&t);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > MAX_INPUT) return 0;
    const char *path = fuzz_write_file("input.csv", data, size);
    check_table(path);
    for (size_t s = 0; s < sizeof sets / sizeof sets[0]; s++)
        for (int flags = 0; flags < 4; flags++) {
            hs_csv c;
            hs_error err = {0};
            int n = sets[s].n;
            if (hs_csv_read(path, sets[s].names, n, flags, &c, &err)) {
                if (c.v || c.rows) fuzz_fail("a refused read left rows", err.msg, strlen(err.msg), NULL, 0);
                continue;
            }
            if (c.rows <= 0 || c.ncols != n || (n && !c.v) || c.rows > c.cap)
                fuzz_fail("an accepted read without rows", NULL, 0, NULL, 0);
            check_first_row((const char *)data, size, sets[s].names, n, c.v);
            for (long r = 0; r < c.rows; r++)
                for (int k = 0; k < n; k++) {
                    double v = c.v[(size_t)n * (size_t)r + (size_t)k];
                    if ((flags & HS_CSV_FINITE) && !isfinite(v)) fuzz_fail("HS_CSV_FINITE let a value through", NULL, 0, NULL, 0);
                    if ((flags & HS_CSV_INCREASING) && k == 0 && r > 0 && v < c.v[(size_t)n * (size_t)(r - 1)])
                        fuzz_fail("HS_CSV_INCREASING let a decrease through", NULL, 0, NULL, 0);
                }
            hs_csv_free(&c);
        }
    return 0;
}

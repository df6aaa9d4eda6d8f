/* csv.c - reading named numeric columns of a CSV file (trajectory.csv, sweep.csv). */
#include "hookswim/csv.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

hs_status hs_csv_read(const char *path, const char *const *names, int n, int flags, hs_csv *out, hs_error *err)
{
    memset(out, 0, sizeof *out);
    out->ncols = n;
    FILE *f = fopen(path, "r");
    if (!f) return hs_error_set(err, HS_EIO, "%s: cannot open: %s", path, strerror(errno));
    hs_status rc = HS_EINPUT;
    int ncol = 0, *col = malloc(sizeof(int) * (size_t)(n > 0 ? n : 1));
    char *line = NULL;
    size_t len = 0;
    long lineno = 1;
    double *row = NULL;
    if (!col) goto oom;
    ssize_t got = getline(&line, &len, f);
    if (got < 0) {
        hs_error_set(err, HS_EINPUT, "%s:1: empty file (expected the header line)", path);
        goto end;
    }
    if (strlen(line) != (size_t)got) { /* a NUL byte: not text */
        hs_error_set(err, HS_EINPUT, "%s:1: a NUL byte in the header", path);
        goto end;
    }
    for (int k = 0; k < n; k++) col[k] = -1;
    /* the header's fields are what lies between its commas, empty ones too (they number
     * the columns as the rows do); the line ends at "\n" or "\r\n" */
    size_t hl = strcspn(line, "\n");
    if (hl && line[hl - 1] == '\r') hl--;
    line[hl] = 0;
    for (char *tok = line;; ncol++) {
        char *comma = strchr(tok, ',');
        if (comma) *comma = 0;
        for (int k = 0; k < n; k++)
            if (!strcmp(tok, names[k])) col[k] = ncol;
        if (!comma) {
            ncol++;
            break;
        }
        tok = comma + 1;
    }
    for (int k = 0; k < n; k++)
        if (col[k] < 0) {
            hs_error_set(err, HS_EINPUT, "%s:1: no column '%s' in the header", path, names[k]);
            goto end;
        }
    if (!(row = malloc(sizeof(double) * (size_t)ncol))) goto oom;
    while ((got = getline(&line, &len, f)) >= 0) {
        lineno++;
        if (line[0] == '\n' || (line[0] == '\r' && line[1] == '\n')) continue;
        char *eol = line + got; /* a NUL before it ends a field too early: refused below */
        char *p = line, *endp;
        for (int c = 0; c < ncol; c++) {
            errno = 0;
            row[c] = strtod(p, &endp);
            int needed = 0; /* the asked-for columns must be finite with HS_CSV_FINITE;
                             * others may be nan (h and gap of a run without a wall) */
            for (int k = 0; k < n; k++) needed |= col[k] == c;
            if (endp == p || (errno && errno != ERANGE) || ((flags & HS_CSV_FINITE) && needed && !isfinite(row[c])) ||
                (c + 1 < ncol && *endp != ',') ||
                (c + 1 == ncol && *endp != '\n' && endp != eol && !(endp[0] == '\r' && (endp[1] == '\n' || endp + 1 == eol)))) {
                hs_error_set(err, HS_EINPUT, "%s:%ld: field %d: expected %d comma-separated numbers", path, lineno,
                             c + 1, ncol);
                goto end;
            }
            p = endp + 1;
        }
        if ((flags & HS_CSV_INCREASING) && n > 0 && out->rows && row[col[0]] < out->v[(size_t)n * (out->rows - 1)]) {
            hs_error_set(err, HS_EINPUT, "%s:%ld: %s = %g goes back", path, lineno, names[0], row[col[0]]);
            goto end;
        }
        if (out->rows == out->cap) {
            long cap = out->cap ? 2 * out->cap : 1024;
            double *v = realloc(out->v, sizeof(double) * (size_t)n * (size_t)cap);
            if (!v) goto oom;
            out->v = v;
            out->cap = cap;
        }
        for (int k = 0; k < n; k++) out->v[(size_t)n * out->rows + k] = row[col[k]];
        out->rows++;
    }
    if (ferror(f)) {
        rc = hs_error_set(err, HS_EIO, "%s: read error", path);
        goto end;
    }
    if (!out->rows) {
        hs_error_set(err, HS_EINPUT, "%s:%ld: no rows after the header", path, lineno);
        goto end;
    }
    rc = HS_OK;
    goto end;
oom:
    rc = hs_error_set(err, HS_ENOMEM, "%s: out of memory", path);
end:
    if (rc) {
        free(out->v);
        out->v = NULL;
        out->rows = 0;
    }
    free(row);
    free(col);
    free(line);
    fclose(f);
    return rc;
}

void hs_csv_free(hs_csv *c)
{
    free(c->v);
    c->v = NULL;
    c->rows = c->cap = 0;
}

void hs_csv_table_free(hs_csv_table *t)
{
    for (int c = 0; c < t->ncols; c++) {
        if (t->names) free(t->names[c]);
        if (t->text && t->text[c]) {
            for (long r = 0; r < t->rows; r++) free(t->text[c][r]);
            free(t->text[c]);
        }
    }
    free(t->names);
    free(t->text);
    free(t->v);
    free(t->line);
    memset(t, 0, sizeof *t);
}

/* Splits line (its end "\n" or "\r\n" cut) at its commas in place: up to max fields into
 * f; returns how many there are (max + 1 when more). */
static int split(char *line, char **f, int max)
{
    size_t l = strcspn(line, "\n");
    if (l && line[l - 1] == '\r') l--;
    line[l] = 0;
    int n = 0;
    for (char *p = line;; n++) {
        char *comma = strchr(p, ',');
        if (comma) *comma = 0;
        if (n < max) f[n] = p;
        if (!comma) return n < max ? n + 1 : max + 1;
        p = comma + 1;
    }
}

/* Whether cell s is a number (all of it), into *v; an empty cell is NAN. */
static int number(const char *s, double *v)
{
    if (!*s) {
        *v = NAN;
        return 1;
    }
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return end != s && !*end && (!errno || errno == ERANGE);
}

/* Makes column c of t a text column: its rows so far as their numbers' text. */
static int to_text(hs_csv_table *t, int c, long cap)
{
    if (!(t->text[c] = calloc((size_t)cap, sizeof(char *)))) return -1;
    for (long r = 0; r < t->rows; r++) {
        char buf[40] = "";
        double v = t->v[(size_t)r * t->ncols + c];
        if (!isnan(v)) snprintf(buf, sizeof buf, "%.17g", v);
        if (!(t->text[c][r] = strdup(buf))) return -1;
        t->v[(size_t)r * t->ncols + c] = NAN;
    }
    return 0;
}

hs_status hs_csv_table_read(const char *path, hs_csv_table *t, hs_error *err)
{
    memset(t, 0, sizeof *t);
    FILE *f = fopen(path, "r");
    if (!f) return hs_error_set(err, HS_EIO, "%s: cannot open: %s", path, strerror(errno));
    hs_status rc = HS_EINPUT;
    char *line = NULL, **fld = malloc(sizeof(char *) * (HS_CSV_MAX_COLUMNS + 1));
    size_t len = 0;
    long lineno = 0, cap = 0;
    ssize_t got;
    if (!fld) goto oom;
    while ((got = getline(&line, &len, f)) >= 0) {
        lineno++;
        if (strlen(line) != (size_t)got) {
            hs_error_set(err, HS_EINPUT, "%s:%ld: a NUL byte: not a text file", path, lineno);
            goto end;
        }
        if (line[0] == '#' || line[0] == '\n' || (line[0] == '\r' && line[1] == '\n')) continue;
        int n = split(line, fld, HS_CSV_MAX_COLUMNS);
        if (!t->names) { /* the header */
            if (n > HS_CSV_MAX_COLUMNS) {
                hs_error_set(err, HS_EINPUT, "%s:%ld: more than %d columns", path, lineno, HS_CSV_MAX_COLUMNS);
                goto end;
            }
            if (!(t->names = calloc((size_t)n, sizeof(char *))) || !(t->text = calloc((size_t)n, sizeof(char **))))
                goto oom;
            t->ncols = n;
            t->header_line = lineno;
            for (int c = 0; c < n; c++)
                if (!(t->names[c] = strdup(fld[c]))) goto oom;
            continue;
        }
        if (n != t->ncols) {
            hs_error_set(err, HS_EINPUT, "%s:%ld: %s%d fields, the header (line %ld) has %d", path, lineno,
                         n > HS_CSV_MAX_COLUMNS ? "more than " : "", n > HS_CSV_MAX_COLUMNS ? HS_CSV_MAX_COLUMNS : n,
                         t->header_line, t->ncols);
            goto end;
        }
        if (t->rows == cap) {
            long nc = cap ? 2 * cap : 256;
            double *v = realloc(t->v, sizeof(double) * (size_t)nc * (size_t)t->ncols);
            if (v) t->v = v;
            long *ln = v ? realloc(t->line, sizeof(long) * (size_t)nc) : NULL;
            if (ln) t->line = ln;
            if (!ln) goto oom;
            for (int c = 0; c < t->ncols; c++) {
                if (!t->text[c]) continue;
                char **tx = realloc(t->text[c], sizeof(char *) * (size_t)nc);
                if (!tx) goto oom;
                t->text[c] = tx;
            }
            cap = nc;
        }
        for (int c = 0; c < t->ncols; c++) {
            double v;
            int num = number(fld[c], &v);
            if (!num && !t->text[c] && to_text(t, c, cap)) goto oom;
            t->v[(size_t)t->rows * t->ncols + c] = t->text[c] ? NAN : v;
            if (t->text[c] && !(t->text[c][t->rows] = strdup(fld[c]))) goto oom;
        }
        t->line[t->rows++] = lineno;
    }
    if (ferror(f)) {
        rc = hs_error_set(err, HS_EIO, "%s: read error", path);
        goto end;
    }
    if (!t->names) hs_error_set(err, HS_EINPUT, "%s:%ld: no header line", path, lineno);
    else if (!t->rows) hs_error_set(err, HS_EINPUT, "%s:%ld: no rows after the header", path, lineno);
    else rc = HS_OK;
    goto end;
oom:
    rc = hs_error_set(err, HS_ENOMEM, "%s: out of memory", path);
end:
    if (rc) hs_csv_table_free(t);
    free(fld);
    free(line);
    fclose(f);
    return rc;
}

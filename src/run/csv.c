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

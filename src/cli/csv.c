/* csv.c - reading named numeric columns of a CSV file (trajectory.csv, sweep.csv) for the
 * commands that redraw or plot a saved run. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int hs_cli_read_csv(const char *path, const char *const *names, int n, int flags, hs_csv *out)
{
    memset(out, 0, sizeof *out);
    out->ncols = n;
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "hookswim: %s: cannot open: %s\n", path, strerror(errno));
        return HS_EXIT_INPUT;
    }
    int rc = HS_EXIT_INPUT, ncol = 0, *col = malloc(sizeof(int) * (size_t)(n > 0 ? n : 1));
    char *line = NULL;
    size_t len = 0;
    long lineno = 1;
    double *row = NULL;
    if (!col) goto oom;
    if (getline(&line, &len, f) < 0) {
        fprintf(stderr, "hookswim: %s:1: empty file (expected the header line)\n", path);
        goto end;
    }
    for (int k = 0; k < n; k++) col[k] = -1;
    for (char *save = NULL, *tok = strtok_r(line, ",\r\n", &save); tok; tok = strtok_r(NULL, ",\r\n", &save), ncol++)
        for (int k = 0; k < n; k++)
            if (!strcmp(tok, names[k])) col[k] = ncol;
    for (int k = 0; k < n; k++)
        if (col[k] < 0) {
            fprintf(stderr, "hookswim: %s:1: no column '%s' in the header\n", path, names[k]);
            goto end;
        }
    if (!(row = malloc(sizeof(double) * (size_t)ncol))) goto oom;
    while (getline(&line, &len, f) >= 0) {
        lineno++;
        if (line[0] == '\n' || line[0] == '\0') continue;
        char *p = line, *endp;
        for (int c = 0; c < ncol; c++) {
            errno = 0;
            row[c] = strtod(p, &endp);
            int needed = 0; /* the asked-for columns must be finite with HS_CSV_FINITE;
                             * others may be nan (h and gap of a run without a wall) */
            for (int k = 0; k < n; k++) needed |= col[k] == c;
            if (endp == p || (errno && errno != ERANGE) || ((flags & HS_CSV_FINITE) && needed && !isfinite(row[c])) ||
                (c + 1 < ncol && *endp != ',') || (c + 1 == ncol && *endp != '\n' && *endp != '\r' && *endp)) {
                fprintf(stderr, "hookswim: %s:%ld: field %d: expected %d comma-separated numbers\n", path, lineno,
                        c + 1, ncol);
                goto end;
            }
            p = endp + 1;
        }
        if ((flags & HS_CSV_INCREASING) && n > 0 && out->rows && row[col[0]] < out->v[(size_t)n * (out->rows - 1)]) {
            fprintf(stderr, "hookswim: %s:%ld: %s = %g goes back\n", path, lineno, names[0], row[col[0]]);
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
        fprintf(stderr, "hookswim: %s: read error\n", path);
        goto end;
    }
    if (!out->rows) {
        fprintf(stderr, "hookswim: %s:%ld: no rows after the header\n", path, lineno);
        goto end;
    }
    rc = 0;
    goto end;
oom:
    fprintf(stderr, "hookswim: %s: out of memory\n", path);
    rc = HS_EXIT_COMPUTE;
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

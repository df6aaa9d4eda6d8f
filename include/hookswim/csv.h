/* csv.h - named numeric columns of the CSV files hookswim writes (trajectory.csv,
 * sweep.csv, a figure's data): a header line of names, then rows of numbers. */
#ifndef HOOKSWIM_CSV_H
#define HOOKSWIM_CSV_H

#include "hookswim/error.h"

typedef struct hs_csv {
    double *v;      /* ncols doubles per row, in the order the names were asked for */
    long rows, cap;
    int ncols;
} hs_csv;

enum { HS_CSV_FINITE = 1,     /* the asked-for columns must be finite */
       HS_CSV_INCREASING = 2  /* the first asked-for column must not decrease */ };

/* Reads the columns names[n] of the CSV file path.  HS_EIO when it cannot be read,
 * HS_EINPUT for a missing column or a malformed row ("path:line: what"); out is then
 * empty.  Free with hs_csv_free. */
hs_status hs_csv_read(const char *path, const char *const *names, int n, int flags, hs_csv *out, hs_error *err);
void hs_csv_free(hs_csv *c);

#endif

/* csv.h - named numeric columns of the CSV files hookswim writes (trajectory.csv,
 * sweep.csv, a figure's data): a header line of names, then rows of numbers; or a whole
 * table whose columns may hold text (hs_csv_table_read). */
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

/* A whole CSV table of hookswim's, text columns too (a figure's data, a study's
 * index.csv): lines starting with '#' and empty lines are skipped; the first other line
 * is the header; every row has its number of fields.  A cell that is empty or a number
 * ("nan" too) is a number (NAN when empty); a column with any other cell is text. */
typedef struct hs_csv_table {
    int ncols;
    long rows;
    char **names;  /* ncols: the header's fields */
    double *v;     /* rows x ncols, v[row * ncols + col]: the numbers (NAN in text columns) */
    char ***text;  /* ncols: NULL for a column of numbers, else its rows cells' text (a number
                    * met before the first text cell as "%.17g") */
    long *line;    /* rows: each row's line in the file, for messages */
    long header_line;
} hs_csv_table;

enum { HS_CSV_MAX_COLUMNS = 1024 };

/* Reads the CSV file path whole.  HS_EIO when it cannot be read, HS_EINPUT for no header,
 * no rows, a NUL byte, more than HS_CSV_MAX_COLUMNS columns or a row of another number of
 * fields ("path:line: what"), HS_ENOMEM; t is then empty.  Free with hs_csv_table_free. */
hs_status hs_csv_table_read(const char *path, hs_csv_table *t, hs_error *err);
void hs_csv_table_free(hs_csv_table *t);

#endif

/* fuzz_csv.c - named numeric columns of CSV files (hs_csv_read).
 *
 * Each input is read with every flag combination and a few sets of column names (a
 * run's trajectory columns as `hookswim render` asks for them, a sweep's, one column,
 * a name twice, none).  The oracle, beyond the sanitizers: an accepted read has rows,
 * with HS_CSV_FINITE finite values and with HS_CSV_INCREASING a first column that does
 * not decrease; a refused one leaves the result empty. */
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

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > MAX_INPUT) return 0;
    const char *path = fuzz_write_file("input.csv", data, size);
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

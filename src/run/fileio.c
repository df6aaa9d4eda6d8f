/* fileio.c - whole-or-nothing file writes. */
#include "hookswim/fileio.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

hs_status hs_file_write_atomic(const char *path, const void *data, size_t len, hs_error *err)
{
    size_t n = strlen(path) + 32;
    char *tmp = malloc(n);
    if (!tmp) return hs_error_set(err, HS_ENOMEM, "%s: out of memory", path);
    snprintf(tmp, n, "%s.%ld.part", path, (long)getpid());
    FILE *f = fopen(tmp, "wb");
    hs_status st = HS_OK;
    if (!f) {
        st = hs_error_set(err, HS_EIO, "%s: cannot write: %s", path, strerror(errno));
    } else {
        int bad = len && fwrite(data, 1, len, f) != len;
        bad |= fflush(f) != 0;
        bad |= fsync(fileno(f)) != 0;
        bad |= fclose(f) != 0;
        if (bad) st = hs_error_set(err, HS_EIO, "%s: writing failed: %s", path, strerror(errno));
        else if (rename(tmp, path)) st = hs_error_set(err, HS_EIO, "%s: cannot rename into place: %s", path, strerror(errno));
        if (st) remove(tmp);
    }
    free(tmp);
    return st;
}

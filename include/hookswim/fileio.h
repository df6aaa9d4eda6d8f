/* fileio.h - writing a file whole or not at all (outputs that other processes read). */
#ifndef HOOKSWIM_FILEIO_H
#define HOOKSWIM_FILEIO_H

#include "hookswim/error.h"

#include <stddef.h>

/* Writes len bytes of data to path through a temporary file of this process beside it
 * (path.PID.part), flushed to disk and renamed onto path: readers see the old file or the
 * new one, never a part, also when several processes write the same path.  HS_EIO names
 * the file and the reason. */
hs_status hs_file_write_atomic(const char *path, const void *data, size_t len, hs_error *err);

#endif

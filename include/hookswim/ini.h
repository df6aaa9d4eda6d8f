/* ini.h - INI files read whole lines or not at all (inih underneath).
 *
 * inih reads a line into a fixed buffer and parses the tail of a longer line as a line of
 * its own: the end of a long comment ("; ... duration = 0.07") would take effect.  This
 * reader hands inih whole lines only and refuses, naming the line, one longer than
 * HS_INI_MAX_LINE characters, a NUL byte (not a text file) and a file larger than
 * HS_INI_MAX_BYTES (so /dev/zero is refused, not read for ever).  It stops at the first
 * error, the handler's or its own.
 */
#ifndef HOOKSWIM_INI_H
#define HOOKSWIM_INI_H

#include "hookswim/error.h"

enum {
    HS_INI_MAX_LINE = 198,      /* characters of a line, its newline not counted */
    HS_INI_MAX_BYTES = 1 << 20  /* of a file */
};

/* Called for each "name = value" under [section] ("" before any section), line its line
 * number.  Returns HS_OK to go on, or a status (with err filled, naming path:line) to stop. */
typedef hs_status (*hs_ini_handler)(void *user, const char *section, const char *name, const char *value,
                                    int line, hs_error *err);

/* Parses the file at path.  Returns HS_OK, the handler's status, or HS_EINPUT (cannot open,
 * a line too long, a NUL byte, too large, not an INI line: "path:line: what") or HS_ENOMEM. */
hs_status hs_ini_parse(const char *path, hs_ini_handler handler, void *user, hs_error *err);

#endif

/* error.h - status codes and the caller-owned error record.
 *
 * Every fallible call in hookswim returns an hs_status and, on failure, fills an
 * hs_error the caller owns with one line of text: "where: what was wrong and what was
 * expected".  Library code never prints and never exits; only the command line does.
 */
#ifndef HOOKSWIM_ERROR_H
#define HOOKSWIM_ERROR_H

typedef enum hs_status {
    HS_OK = 0,
    HS_EINPUT,   /* bad input: scene file, key, value, command-line argument */
    HS_ENOMEM,   /* allocation failed */
    HS_ESING,    /* a linear system was singular */
    HS_EMAXITER, /* an iteration did not converge */
    HS_EIO,      /* reading or writing a file failed */
    HS_EFAIL,    /* any other failed computation */
    HS_EWALL,    /* the swimmer reached the wall (a node on or below z = 0) */
    HS_EBUSY     /* another process holds what is asked for (a run directory's lock) */
} hs_status;

typedef struct hs_error {
    hs_status status;
    char msg[1024];
} hs_error;

/* Records status and a printf-style message in err (err may be NULL); returns status. */
hs_status hs_error_set(hs_error *err, hs_status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Clears err (NULL-safe). */
void hs_error_clear(hs_error *err);

/* A short constant name for a status ("input", "singular", ...). */
const char *hs_status_name(hs_status status);

#endif

/* error.c - the caller-owned error record. */
#include "hookswim/error.h"

#include <stdarg.h>
#include <stdio.h>

hs_status hs_error_set(hs_error *err, hs_status status, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
        err->status = status;
    }
    return status;
}

void hs_error_clear(hs_error *err)
{
    if (err) {
        err->status = HS_OK;
        err->msg[0] = '\0';
    }
}

const char *hs_status_name(hs_status status)
{
    switch (status) {
    case HS_OK: return "ok";
    case HS_EINPUT: return "bad input";
    case HS_ENOMEM: return "out of memory";
    case HS_ESING: return "singular system";
    case HS_EMAXITER: return "no convergence";
    case HS_EIO: return "i/o error";
    case HS_EFAIL: return "computation failed";
    case HS_EWALL: return "reached the wall";
    case HS_EBUSY: return "in use by another process";
    }
    return "unknown";
}

/* ini.c - INI files through inih, whole lines only (see ini.h). */
#include "hookswim/ini.h"

#include <ini.h>

#include <errno.h>
#include <stdio.h>
#include <string.h>

typedef struct reader {
    FILE *f;
    const char *path;
    int line;
    long bytes;     /* read so far */
    int failed;     /* line of the first error, 0 if none */
    hs_status st;   /* its status */
    hs_ini_handler handler;
    void *user;
    hs_error *err;
} reader;

static void fail(reader *r, hs_status st, const char *what)
{
    hs_error_set(r->err, st, "%s:%d: %s", r->path, r->line, what);
    r->failed = r->line;
    r->st = st;
}

/* inih's line reader: one whole line into str (num bytes), or NULL at the end of the file
 * and after the first error (the file is not read on past it). */
static char *read_line(char *str, int num, void *stream)
{
    reader *r = stream;
    if (r->failed) return NULL;
    int len = 0, ch = EOF;
    while ((ch = getc(r->f)) != EOF) {
        if (++r->bytes > HS_INI_MAX_BYTES) {
            r->line++;
            hs_error_set(r->err, HS_EINPUT, "%s: larger than %d bytes: refused", r->path,
                         HS_INI_MAX_BYTES);
            r->failed = r->line;
            r->st = HS_EINPUT;
            return NULL;
        }
        if (ch == '\0') {
            r->line++;
            fail(r, HS_EINPUT, "a NUL byte: not a text file");
            return NULL;
        }
        if (len < num - 1) str[len] = (char)ch;
        len++;
        if (ch == '\n') break;
    }
    if (len == 0) return NULL;
    r->line++;
    int chars = len - (ch == '\n');
    if (len > num - 1 || chars > HS_INI_MAX_LINE) {
        char what[96];
        snprintf(what, sizeof what, "a line of %d characters, longer than the %d a line may have", chars,
                 HS_INI_MAX_LINE);
        fail(r, HS_EINPUT, what);
        return NULL;
    }
    str[len] = '\0';
    return str;
}

static int on_entry(void *user, const char *section, const char *name, const char *value)
{
    reader *r = user;
    if (r->failed) return 0; /* keep the first error */
    hs_status st = r->handler(r->user, section, name, value, r->line, r->err);
    if (st) {
        r->failed = r->line;
        r->st = st;
        return 0;
    }
    return 1;
}

hs_status hs_ini_parse(const char *path, hs_ini_handler handler, void *user, hs_error *err)
{
    reader r = {.path = path, .handler = handler, .user = user, .err = err};
    if (!(r.f = fopen(path, "r"))) return hs_error_set(err, HS_EINPUT, "%s: cannot open: %s", path, strerror(errno));
    int bad = ini_parse_stream(read_line, &r, on_entry, &r);
    int read_failed = ferror(r.f);
    fclose(r.f);
    if (r.failed && (bad <= 0 || r.failed <= bad)) return r.st; /* the reader's or the handler's error came first */
    if (read_failed) return hs_error_set(err, HS_EINPUT, "%s: cannot read (a directory, or a read error)", path);
    if (bad > 0)
        return hs_error_set(err, HS_EINPUT, "%s:%d: not an INI line (expected [section] or key = value)", path, bad);
    if (bad < 0) return hs_error_set(err, HS_ENOMEM, "%s: out of memory while reading", path);
    return HS_OK;
}

/* png.c - libpng write (via a temporary file and rename, or straight into a device) and
 * read (the size checked from the header before anything is decoded). */
#include "hookswim/png.h"

#include <errno.h>
#include <limits.h>
#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* libpng reports errors through a callback that must not return: it records the
 * message here and longjmps back to the caller's setjmp. */
typedef struct png_ctx {
    char msg[256];
    FILE *f;
    int nomem;        /* the failure was an allocation */
    int too_large;    /* the header's size exceeds the limit */
} png_ctx;

static void on_error(png_structp png, png_const_charp msg)
{
    png_ctx *c = png_get_error_ptr(png);
    if (msg != c->msg) snprintf(c->msg, sizeof c->msg, "%s", msg);
    if (strstr(msg, "ut of memory")) c->nomem = 1; /* libpng's own "Out of memory" too */
    png_longjmp(png, 1);
}

/* Writes and reads through the FILE of the context, so that a failure says why
 * (strerror: "No space left on device"), not libpng's bare "Write Error". */
static void write_fn(png_structp png, png_bytep data, size_t n)
{
    png_ctx *c = png_get_error_ptr(png);
    if (fwrite(data, 1, n, c->f) != n) {
        snprintf(c->msg, sizeof c->msg, "%s", strerror(errno));
        png_error(png, c->msg);
    }
}

static void flush_fn(png_structp png)
{
    png_ctx *c = png_get_error_ptr(png);
    if (fflush(c->f)) {
        snprintf(c->msg, sizeof c->msg, "%s", strerror(errno));
        png_error(png, c->msg);
    }
}

static void read_fn(png_structp png, png_bytep data, size_t n)
{
    png_ctx *c = png_get_error_ptr(png);
    if (fread(data, 1, n, c->f) != n) {
        snprintf(c->msg, sizeof c->msg, "%s", ferror(c->f) ? strerror(errno) : "the file ends early");
        png_error(png, c->msg);
    }
}

static void on_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg; /* library code stays silent */
}

/* The body of the write, separated so that no automatic variable of the caller is
 * modified between setjmp and longjmp. */
static int write_rows(FILE *f, png_ctx *c, const uint8_t *pixels, int width, int height,
                      int channels, int stride, int level)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, c, on_error, on_warning);
    if (!png) {
        snprintf(c->msg, sizeof c->msg, "out of memory");
        return -1;
    }
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) {
        if (!info) snprintf(c->msg, sizeof c->msg, "out of memory");
        png_destroy_write_struct(&png, &info);
        return -1;
    }
    c->f = f;
    png_set_write_fn(png, c, write_fn, flush_fn);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8,
                 channels == 4 ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if (level >= 0) png_set_compression_level(png, level);
    if (level >= 1 && level <= 3) png_set_filter(png, 0, PNG_FILTER_SUB);
    png_write_info(png, info);
    for (int y = 0; y < height; y++)
        png_write_row(png, pixels + (size_t)y * (size_t)stride);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return 0;
}

/* write_rows, then f flushed and closed: non-zero on the first failure (c->msg says why). */
static int write_close(FILE *f, png_ctx *c, const uint8_t *pixels, int width, int height, int channels,
                       int stride, int level)
{
    int bad = write_rows(f, c, pixels, width, height, channels, stride, level);
    if (fflush(f) != 0 && !bad) {
        bad = 1;
        snprintf(c->msg, sizeof c->msg, "%s", strerror(errno));
    }
    if (fclose(f) != 0 && !bad) {
        bad = 1;
        snprintf(c->msg, sizeof c->msg, "%s", strerror(errno));
    }
    return bad;
}

hs_status hs_png_write(const char *path, const uint8_t *pixels, int width, int height,
                       int channels, int stride, int level, hs_error *err)
{
    if (!path || !pixels || width <= 0 || height <= 0 || (channels != 3 && channels != 4) ||
        level < -1 || level > 9)
        return hs_error_set(err, HS_EINPUT,
                            "png %s: bad image (%dx%d, %d channels, level %d): expected positive "
                            "sizes, 3 or 4 channels and level -1..9",
                            path ? path : "(null)", width, height, channels, level);
    if (stride == 0) stride = width * channels;
    if (stride < width * channels)
        return hs_error_set(err, HS_EINPUT, "png %s: stride %d is less than width x channels = %d",
                            path, stride, width * channels);

    size_t n = strlen(path);
    char *tmp = malloc(n + 16);
    if (!tmp) return hs_error_set(err, HS_ENOMEM, "png %s: out of memory", path);
    memcpy(tmp, path, n);
    memcpy(tmp + n, ".tmp.XXXXXX", 12);

    hs_status st = HS_OK;
    FILE *f = NULL;
    png_ctx c = {.f = NULL};
    struct stat sb;
    if (stat(path, &sb) == 0 && !S_ISREG(sb.st_mode) && !S_ISDIR(sb.st_mode)) {
        /* a device or a pipe (/dev/stdout, /dev/full): written into, not replaced */
        if (!(f = fopen(path, "wb"))) {
            st = hs_error_set(err, HS_EIO, "png %s: cannot open: %s", path, strerror(errno));
            goto end;
        }
        int bad = write_close(f, &c, pixels, width, height, channels, stride, level);
        if (bad) st = hs_error_set(err, c.nomem ? HS_ENOMEM : HS_EIO, "png %s: writing failed: %s", path, c.msg);
        goto end;
    }
    int fd = mkstemp(tmp);
    if (fd < 0) {
        st = hs_error_set(err, HS_EIO, "png %s: cannot create a temporary file: %s", path,
                          strerror(errno));
        goto end;
    }
    f = fdopen(fd, "wb");
    if (!f) {
        close(fd);
        unlink(tmp);
        st = hs_error_set(err, HS_EIO, "png %s: %s", path, strerror(errno));
        goto end;
    }
    int bad = write_close(f, &c, pixels, width, height, channels, stride, level);
    f = NULL;
    if (bad) {
        unlink(tmp);
        st = hs_error_set(err, c.nomem ? HS_ENOMEM : HS_EIO, "png %s: writing failed: %s", path, c.msg);
        goto end;
    }
    /* mkstemp creates 0600; a still is an ordinary output file */
    mode_t um = umask(0);
    umask(um);
    chmod(tmp, 0666 & ~um);
    if (rename(tmp, path) != 0) {
        st = hs_error_set(err, HS_EIO, "png %s: cannot rename the temporary file onto it: %s", path,
                          strerror(errno));
        unlink(tmp);
    }
end:
    free(tmp);
    return st;
}

static int read_rows(FILE *f, png_ctx *c, long max_pixels, uint8_t **pixels, int *width, int *height,
                     int *channels)
{
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, c, on_error, on_warning);
    if (!png) {
        snprintf(c->msg, sizeof c->msg, "out of memory");
        return -1;
    }
    png_infop info = png_create_info_struct(png);
    uint8_t *volatile buf = NULL;
    png_bytep *volatile rows = NULL;
    if (!info || setjmp(png_jmpbuf(png))) {
        if (!info) snprintf(c->msg, sizeof c->msg, "out of memory");
        png_destroy_read_struct(&png, &info, NULL);
        free(buf);
        free(rows);
        return -1;
    }
    c->f = f;
    png_set_read_fn(png, c, read_fn);
    png_read_info(png, info); /* the chunks before the image data: nothing decoded yet */
    png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    if ((double)w * (double)h > (double)max_pixels) {
        snprintf(c->msg, sizeof c->msg, "%ux%u = %.0f pixels exceeds the limit of %ld pixels", (unsigned)w,
                 (unsigned)h, (double)w * (double)h, max_pixels);
        c->too_large = 1;
        png_destroy_read_struct(&png, &info, NULL);
        return -1;
    }
    int type = png_get_color_type(png, info);
    int depth = png_get_bit_depth(png, info);
    if (depth == 16) png_set_strip_16(png);
    if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
    if (type == PNG_COLOR_TYPE_GRAY || type == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    int ch = png_get_channels(png, info);
    if ((ch != 3 && ch != 4) || w > INT_MAX || h > INT_MAX) {
        snprintf(c->msg, sizeof c->msg, "unsupported image (%ux%u, %d channels)", (unsigned)w,
                 (unsigned)h, ch);
        png_destroy_read_struct(&png, &info, NULL);
        return -1;
    }
    size_t stride = (size_t)w * (size_t)ch;
    buf = malloc(stride * h);
    rows = malloc(sizeof *rows * h);
    if (!buf || !rows) {
        snprintf(c->msg, sizeof c->msg, "out of memory for %ux%u pixels (%s)", (unsigned)w, (unsigned)h,
                 strerror(ENOMEM));
        png_error(png, c->msg);
    }
    for (png_uint_32 y = 0; y < h; y++) rows[y] = buf + y * stride;
    png_read_image(png, rows);
    png_read_end(png, NULL);
    png_destroy_read_struct(&png, &info, NULL);
    free(rows);
    *pixels = buf;
    *width = (int)w;
    *height = (int)h;
    *channels = ch;
    return 0;
}

hs_status hs_png_read_max(const char *path, long max_pixels, uint8_t **pixels, int *width, int *height,
                          int *channels, hs_error *err)
{
    *pixels = NULL;
    if (max_pixels <= 0) max_pixels = HS_PNG_MAX_PIXELS;
    FILE *f = fopen(path, "rb");
    if (!f) return hs_error_set(err, HS_EIO, "png %s: %s", path, strerror(errno));
    unsigned char sig[8];
    size_t got = fread(sig, 1, 8, f);
    if (got != 8 || png_sig_cmp(sig, 0, 8)) {
        int e = ferror(f) ? errno : 0;
        fclose(f);
        if (e) return hs_error_set(err, HS_EIO, "png %s: reading failed: %s", path, strerror(e));
        return hs_error_set(err, HS_EIO, "png %s: not a PNG file", path);
    }
    rewind(f);
    png_ctx c = {.f = NULL};
    int bad = read_rows(f, &c, max_pixels, pixels, width, height, channels);
    fclose(f);
    if (bad && c.too_large) return hs_error_set(err, HS_EINPUT, "png %s: %s", path, c.msg);
    if (bad && c.nomem) return hs_error_set(err, HS_ENOMEM, "png %s: reading failed: %s", path, c.msg);
    if (bad) return hs_error_set(err, HS_EIO, "png %s: reading failed: %s", path, c.msg);
    return HS_OK;
}

hs_status hs_png_read(const char *path, uint8_t **pixels, int *width, int *height, int *channels,
                      hs_error *err)
{
    return hs_png_read_max(path, HS_PNG_MAX_PIXELS, pixels, width, height, channels, err);
}

/* png.h - PNG stills through libpng: 8-bit RGB or RGBA, written and read.
 *
 * Pixels are rows top to bottom, `channels` bytes per pixel (3 RGB, 4 RGBA), rows
 * `stride` bytes apart (0: width * channels).  A write goes to a temporary file in the
 * target's directory that is renamed onto `path` only once complete, so an interrupted
 * or failed write never leaves a half-written PNG under the final name; a `path` that
 * exists and is neither a regular file nor a directory (a device such as /dev/stdout or
 * /dev/full, a pipe) is written into directly, not replaced.
 *
 * A read checks the image's size from its header against a limit before it allocates or
 * decodes anything: a PNG of a few hundred kB may hold a 32768 x 32768 image of zeros
 * (3.2 GB as RGB; a "decompression bomb").
 */
#ifndef HOOKSWIM_PNG_H
#define HOOKSWIM_PNG_H

#include "hookswim/error.h"

#include <stdint.h>

/* The default limit of a read, in pixels: 64 Mpixel (2^26 = 67108864), twice the largest
 * frame the renderer makes (render.width x render.height at most 7680 x 4320 = 33.2
 * Mpixel); 256 MB as RGBA.  hs_png_read_max takes another. */
#define HS_PNG_MAX_PIXELS (1L << 26)

/* Writes the image.  level: zlib level 0..9, or -1 for libpng's default (6); levels
 * 1..3 also select the SUB filter (rendering.md: level 1 + SUB is ~4x faster than 6
 * at 1.5x the size).  HS_EINPUT for bad sizes/channels, HS_EIO when writing fails (the
 * message naming the file and the system's reason, e.g. "No space left on device"),
 * HS_ENOMEM when libpng runs out of memory. */
hs_status hs_png_write(const char *path, const uint8_t *pixels, int width, int height,
                       int channels, int stride, int level, hs_error *err);

/* Reads a PNG into *pixels (malloc'd, tightly packed rows top to bottom; the caller
 * frees it with free()).  Palette and grey images are expanded to RGB, 16-bit samples
 * reduced to 8; *channels is 3 or 4 (4 when the file has alpha or transparency).
 * Images of more than HS_PNG_MAX_PIXELS pixels are refused.  Errors, each naming the
 * file: HS_EIO when it cannot be opened or read (the system's reason), is not a PNG or is
 * damaged; HS_EINPUT when its width x height exceeds the limit (nothing allocated or
 * decoded); HS_ENOMEM. */
hs_status hs_png_read(const char *path, uint8_t **pixels, int *width, int *height, int *channels,
                      hs_error *err);

/* hs_png_read with another limit: at most max_pixels pixels (<= 0: HS_PNG_MAX_PIXELS). */
hs_status hs_png_read_max(const char *path, long max_pixels, uint8_t **pixels, int *width, int *height,
                          int *channels, hs_error *err);

#endif

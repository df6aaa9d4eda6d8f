/* png.h - PNG stills through libpng: 8-bit RGB or RGBA, written and read.
 *
 * Pixels are rows top to bottom, `channels` bytes per pixel (3 RGB, 4 RGBA), rows
 * `stride` bytes apart (0: width * channels).  A write goes to a temporary file in the
 * target's directory that is renamed onto `path` only once complete, so an interrupted
 * or failed write never leaves a half-written PNG under the final name.
 */
#ifndef HOOKSWIM_PNG_H
#define HOOKSWIM_PNG_H

#include "hookswim/error.h"

#include <stdint.h>

/* Writes the image.  level: zlib level 0..9, or -1 for libpng's default (6); levels
 * 1..3 also select the SUB filter (rendering.md: level 1 + SUB is ~4x faster than 6
 * at 1.5x the size).  HS_EINPUT for bad sizes/channels, HS_EIO when writing fails. */
hs_status hs_png_write(const char *path, const uint8_t *pixels, int width, int height,
                       int channels, int stride, int level, hs_error *err);

/* Reads a PNG into *pixels (malloc'd, tightly packed rows top to bottom; the caller
 * frees it with free()).  Palette and grey images are expanded to RGB, 16-bit samples
 * reduced to 8; *channels is 3 or 4 (4 when the file has alpha or transparency). */
hs_status hs_png_read(const char *path, uint8_t **pixels, int *width, int *height, int *channels,
                      hs_error *err);

#endif

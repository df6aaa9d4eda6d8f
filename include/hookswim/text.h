/* text.h - overlay text: FreeType glyphs composited onto an RGBA8 image on the CPU.
 *
 * UTF-8 input (Greek letters and the like come from the font: DejaVuSans has them).
 * Glyphs are rasterised once and cached.
 */
#ifndef HOOKSWIM_TEXT_H
#define HOOKSWIM_TEXT_H

#include "hookswim/error.h"

#include <stdint.h>

#define HS_TEXT_DEFAULT_FONT "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"

typedef struct hs_text hs_text;

/* Loads a TrueType/OpenType font at `pixel_size` pixels per em.  HS_EIO when the file
 * cannot be read as a font.  Free with hs_text_free. */
hs_status hs_text_create(const char *font_path, int pixel_size, hs_text **out, hs_error *err);
void hs_text_free(hs_text *t); /* NULL-safe */

/* Blends `utf8` in colour rgb (sRGB bytes) into the w x h RGBA image (rows top to
 * bottom), the baseline starting at pixel (x, y); clipped at the edges.  Returns the
 * advance in pixels. */
int hs_text_draw(hs_text *t, uint8_t *rgba, int w, int h, int x, int y, const char *utf8,
                 const uint8_t rgb[3]);

/* Ascender-to-descender height in pixels. */
int hs_text_line_height(const hs_text *t);

#endif

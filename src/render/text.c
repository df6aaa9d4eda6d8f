/* text.c - FreeType glyph cache and CPU compositing. */
#include "hookswim/text.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <stdlib.h>
#include <string.h>

enum { CACHE = 512 }; /* code points below this are cached by index, others by search */

typedef struct glyph {
    unsigned long code;
    int loaded;
    int w, h, pitch, left, top, advance; /* pixels */
    uint8_t *bitmap;                     /* w x h coverage, `pitch` bytes per row */
} glyph;

struct hs_text {
    FT_Library lib;
    FT_Face face;
    int line_height;
    glyph cache[CACHE];
    glyph extra[64]; /* code points >= CACHE (tau, psi, ...), first come first kept */
    int n_extra;
};

hs_status hs_text_create(const char *font_path, int pixel_size, hs_text **out, hs_error *err)
{
    *out = NULL;
    if (pixel_size < 4 || pixel_size > 512)
        return hs_error_set(err, HS_EINPUT, "text: font size %d px: expected 4..512", pixel_size);
    hs_text *t = calloc(1, sizeof *t);
    if (!t) return hs_error_set(err, HS_ENOMEM, "text: out of memory");
    hs_status st = HS_OK;
    int e;
    if ((e = FT_Init_FreeType(&t->lib))) {
        st = hs_error_set(err, HS_EFAIL, "text: FreeType initialisation failed (error %d)", e);
        goto fail;
    }
    if ((e = FT_New_Face(t->lib, font_path, 0, &t->face))) {
        st = hs_error_set(err, HS_EIO, "text: %s: cannot load a font (FreeType error %d; Debian: "
                          "fonts-dejavu-core)", font_path, e);
        goto fail;
    }
    if ((e = FT_Set_Pixel_Sizes(t->face, 0, (FT_UInt)pixel_size))) {
        st = hs_error_set(err, HS_EIO, "text: %s: cannot size the font to %d px (error %d)", font_path,
                          pixel_size, e);
        goto fail;
    }
    t->line_height = (int)((t->face->size->metrics.ascender - t->face->size->metrics.descender) >> 6);
    *out = t;
    return HS_OK;
fail:
    hs_text_free(t);
    return st;
}

static void glyph_clear(glyph *g) { free(g->bitmap); }

void hs_text_free(hs_text *t)
{
    if (!t) return;
    for (int i = 0; i < CACHE; i++) glyph_clear(&t->cache[i]);
    for (int i = 0; i < t->n_extra; i++) glyph_clear(&t->extra[i]);
    if (t->face) FT_Done_Face(t->face);
    if (t->lib) FT_Done_FreeType(t->lib);
    free(t);
}

static void load(hs_text *t, glyph *g, unsigned long code)
{
    g->code = code;
    g->loaded = 1;
    if (FT_Load_Char(t->face, code, FT_LOAD_RENDER)) return; /* drawn as nothing */
    FT_GlyphSlot s = t->face->glyph;
    g->w = (int)s->bitmap.width;
    g->h = (int)s->bitmap.rows;
    g->pitch = g->w;
    g->left = s->bitmap_left;
    g->top = s->bitmap_top;
    g->advance = (int)(s->advance.x >> 6);
    if (g->w > 0 && g->h > 0 && (g->bitmap = malloc((size_t)g->w * g->h)))
        for (int y = 0; y < g->h; y++)
            memcpy(g->bitmap + (size_t)y * g->w, s->bitmap.buffer + (ptrdiff_t)y * s->bitmap.pitch,
                   (size_t)g->w);
}

static const glyph *get(hs_text *t, unsigned long code)
{
    glyph *g = NULL;
    if (code < CACHE) {
        g = &t->cache[code];
    } else {
        for (int i = 0; i < t->n_extra; i++)
            if (t->extra[i].code == code) return &t->extra[i];
        if (t->n_extra == (int)(sizeof t->extra / sizeof t->extra[0])) return NULL;
        g = &t->extra[t->n_extra++];
    }
    if (!g->loaded) load(t, g, code);
    return g;
}

/* Next code point of a UTF-8 string (invalid bytes read as U+FFFD). */
static unsigned long next_utf8(const unsigned char **p)
{
    const unsigned char *s = *p;
    unsigned long c = *s++;
    int n = c >= 0xF0 ? 3 : c >= 0xE0 ? 2 : c >= 0xC0 ? 1 : 0;
    if (c >= 0x80 && n == 0) c = 0xFFFD;
    else if (n) c &= 0x3Fu >> n;
    for (int i = 0; i < n; i++) {
        if ((*s & 0xC0) != 0x80) {
            c = 0xFFFD;
            break;
        }
        c = c << 6 | (*s++ & 0x3F);
    }
    *p = s;
    return c;
}

int hs_text_draw(hs_text *t, uint8_t *rgba, int w, int h, int x, int y, const char *utf8,
                 const uint8_t rgb[3])
{
    int x0 = x;
    const unsigned char *p = (const unsigned char *)utf8;
    while (*p) {
        const glyph *g = get(t, next_utf8(&p));
        if (!g) continue;
        for (int j = 0; j < g->h && g->bitmap; j++) {
            int py = y - g->top + j;
            if (py < 0 || py >= h) continue;
            for (int i = 0; i < g->w; i++) {
                int px = x + g->left + i;
                if (px < 0 || px >= w) continue;
                unsigned a = g->bitmap[j * g->pitch + i];
                if (!a) continue;
                uint8_t *d = rgba + 4 * ((size_t)py * w + px);
                for (int c = 0; c < 3; c++) d[c] = (uint8_t)((rgb[c] * a + d[c] * (255 - a) + 127) / 255);
            }
        }
        x += g->advance;
    }
    return x - x0;
}

int hs_text_line_height(const hs_text *t) { return t->line_height; }

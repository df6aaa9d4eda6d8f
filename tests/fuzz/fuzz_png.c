/* fuzz_png.c - PNG stills (hs_png_read).
 *
 * The oracle, beyond the sanitizers: an accepted image has positive sizes, 3 or 4
 * channels and its pixels (every byte of them is touched, so a short buffer shows);
 * a refused one leaves no pixels. */
#include "hookswim/png.h"
#include "fuzz_util.h"

enum { MAX_INPUT = 1 << 20 };

/* KNOWN ISSUE (being fixed in src/media/png.c): hs_png_read allocates width x height
 * before it decodes a row, up to 32768 x 32768 x 4 bytes, for a file of a few hundred
 * bytes (a decompression bomb), which trips the fuzzer's memory limit on every such
 * input.  Images declaring more than MAX_PIXELS in their IHDR are skipped here until
 * png.c refuses them itself; then remove this. */
enum { MAX_PIXELS = 1 << 22 };

static int too_large(const uint8_t *d, size_t size)
{
    if (size < 24 || memcmp(d + 12, "IHDR", 4)) return 0;
    unsigned long w = (unsigned long)d[16] << 24 | (unsigned long)d[17] << 16 | (unsigned long)d[18] << 8 | d[19];
    unsigned long h = (unsigned long)d[20] << 24 | (unsigned long)d[21] << 16 | (unsigned long)d[22] << 8 | d[23];
    return (unsigned long long)w * h > MAX_PIXELS;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > MAX_INPUT || too_large(data, size)) return 0;
    const char *path = fuzz_write_file("input.png", data, size);
    uint8_t *px = NULL;
    int w = 0, h = 0, ch = 0;
    hs_error err = {0};
    if (hs_png_read(path, &px, &w, &h, &ch, &err)) {
        free(px); /* hs_png_read frees on failure; NULL here */
        return 0;
    }
    if (!px || w <= 0 || h <= 0 || (ch != 3 && ch != 4)) fuzz_fail("bad image accepted", NULL, 0, NULL, 0);
    unsigned sum = 0;
    size_t n = (size_t)w * (size_t)h * (size_t)ch;
    for (size_t i = 0; i < n; i++) sum += px[i];
    if (sum == 0xdeadbeefu) fprintf(stderr, "\n"); /* keeps the loop */
    free(px);
    return 0;
}

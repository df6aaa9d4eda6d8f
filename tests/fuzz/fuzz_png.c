/* fuzz_png.c - PNG stills (hs_png_read).
 *
 * The oracle, beyond the sanitizers: an accepted image has positive sizes, 3 or 4
 * channels and its pixels (every byte of them is touched, so a short buffer shows);
 * a refused one leaves no pixels. */
#include "hookswim/png.h"
#include "fuzz_util.h"

enum { MAX_INPUT = 1 << 20 };

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > MAX_INPUT) return 0;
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

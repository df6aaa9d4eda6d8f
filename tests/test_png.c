/* PNG stills: written and read back, the same pixels (RGB and RGBA, with a row stride,
 * fast and default compression); a failed write leaves nothing behind. */
#include "hookswim/png.h"
#include "test_util.h"

#include <dirent.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int count_temp_files(const char *dir)
{
    int n = 0;
    DIR *d = opendir(dir);
    if (!d) return -1;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strstr(e->d_name, ".tmp.")) n++;
    closedir(d);
    return n;
}

static void roundtrip(int w, int h, int ch, int pad, int level)
{
    int stride = w * ch + pad;
    uint8_t *img = malloc((size_t)stride * h);
    uint32_t s = 12345u + (uint32_t)(w * ch + level);
    for (int i = 0; i < stride * h; i++) {
        s = s * 1664525u + 1013904223u;
        img[i] = (uint8_t)(s >> 24);
    }
    char path[64];
    snprintf(path, sizeof path, "png_%dx%d_%d_%d.png", w, h, ch, level);
    hs_error err = {0};
    hs_status st = hs_png_write(path, img, w, h, ch, stride, level, &err);
    hs_test(st == HS_OK, "write %s%s%s", path, st ? ": " : "", st ? err.msg : "");
    uint8_t *back = NULL;
    int bw = 0, bh = 0, bch = 0;
    st = hs_png_read(path, &back, &bw, &bh, &bch, &err);
    hs_test(st == HS_OK && bw == w && bh == h && bch == ch, "read %s: %dx%d, %d channels%s%s", path,
            bw, bh, bch, st ? ": " : "", st ? err.msg : "");
    long diff = 0;
    if (st == HS_OK && bw == w && bh == h && bch == ch)
        for (int y = 0; y < h; y++)
            diff += memcmp(img + (size_t)y * stride, back + (size_t)y * w * ch, (size_t)w * ch) != 0;
    else
        diff = -1;
    hs_test(diff == 0, "%s: read back equals written (%ld rows differ)", path, diff);
    free(back);
    free(img);
    unlink(path);
}

int main(void)
{
    roundtrip(64, 48, 4, 0, -1);
    roundtrip(61, 37, 3, 5, 1);
    roundtrip(320, 180, 4, 0, 1);
    roundtrip(33, 17, 3, 0, 9);

    hs_error err = {0};
    uint8_t px[12] = {0};
    hs_status st = hs_png_write("no_such_dir/x.png", px, 2, 2, 3, 0, -1, &err);
    hs_test(st == HS_EIO && strstr(err.msg, "no_such_dir/x.png"), "write into a missing directory: %s",
            err.msg);
    st = hs_png_write("bad.png", px, 2, 2, 2, 0, -1, &err);
    hs_test(st == HS_EINPUT, "2 channels refused: %s", err.msg);
    hs_test(access("bad.png", F_OK) != 0, "nothing written for a refused image");
    uint8_t *back = NULL;
    int w, h, ch;
    FILE *f = fopen("not_png.png", "wb");
    fputs("hello", f);
    fclose(f);
    st = hs_png_read("not_png.png", &back, &w, &h, &ch, &err);
    hs_test(st == HS_EIO && back == NULL, "reading a non-PNG fails: %s", err.msg);
    unlink("not_png.png");
    hs_test(count_temp_files(".") == 0, "no temporary files left behind");
    return hs_test_summary();
}

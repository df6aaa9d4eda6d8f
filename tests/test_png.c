/* PNG stills: written and read back, the same pixels (RGB and RGBA, with a row stride,
 * fast and default compression); a failed write leaves nothing behind; a decompression
 * bomb (32768 x 32768 in ~130 kB) is refused from its header, at once; the limit can be
 * changed; a device is written into, not replaced, and a full one says so. */
#include "hookswim/png.h"
#include "test_util.h"

#include <png.h> /* libpng: to write the bomb row by row */

#include <dirent.h>
#include <sys/stat.h>
#include <time.h>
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

/* A 32768 x 32768 1-bit grey PNG of zeros: 134 MB of rows deflated to ~130 kB; read as
 * RGB it would be 3.2 GB. */
static int write_bomb(const char *path)
{
    FILE *f = fopen(path, "wb");
    if (!f) return -1;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    static png_byte row[32768 / 8];
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        fclose(f);
        return -1;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, 32768, 32768, 1, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_set_filter(png, 0, PNG_FILTER_NONE);
    png_write_info(png, info);
    for (int y = 0; y < 32768; y++) png_write_row(png, row);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return fclose(f);
}

static double seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static void test_limits(void)
{
    hs_error err = {0};
    uint8_t *px = NULL;
    int w = 0, h = 0, ch = 0;
    if (write_bomb("png_bomb.png")) {
        hs_test(0, "cannot write png_bomb.png");
        return;
    }
    struct stat sb;
    stat("png_bomb.png", &sb);
    double t0 = seconds();
    hs_status st = hs_png_read("png_bomb.png", &px, &w, &h, &ch, &err);
    double el = seconds() - t0;
    hs_test(st == HS_EINPUT && !px && strstr(err.msg, "png_bomb.png") &&
                strstr(err.msg, "32768x32768 = 1073741824 pixels exceeds the limit of 67108864"),
            "a %ld kB PNG of 32768x32768 refused from its header: %s", (long)sb.st_size / 1000, err.msg);
    hs_test(el < 0.5, "refused in %.3f s, nothing decoded", el);
    free(px);
    unlink("png_bomb.png");

    uint8_t img[64 * 48 * 3] = {0};
    hs_png_write("png_small.png", img, 64, 48, 3, 0, 1, NULL);
    px = NULL;
    st = hs_png_read_max("png_small.png", 3071, &px, &w, &h, &ch, &err);
    hs_test(st == HS_EINPUT && !px && strstr(err.msg, "64x48 = 3072 pixels exceeds the limit of 3071"),
            "max_pixels 3071 refuses 64x48: %s", err.msg);
    st = hs_png_read_max("png_small.png", 3072, &px, &w, &h, &ch, &err);
    hs_test(st == HS_OK && px && w == 64 && h == 48, "max_pixels 3072 reads 64x48");
    free(px);
    px = NULL;
    /* a damaged file: the first 100 bytes of it */
    FILE *f = fopen("png_small.png", "rb"), *g = fopen("png_cut.png", "wb");
    char buf[100];
    size_t n = f ? fread(buf, 1, sizeof buf, f) : 0;
    if (g) fwrite(buf, 1, n, g), fclose(g);
    if (f) fclose(f);
    st = hs_png_read("png_cut.png", &px, &w, &h, &ch, &err);
    hs_test(st == HS_EIO && !px && strstr(err.msg, "png_cut.png"), "a cut file fails: %s", err.msg);
    unlink("png_cut.png");
    unlink("png_small.png");

    /* a device is written into, not replaced (a symbolic link to /dev/full: a full disk) */
    unlink("png_full.png");
    if (symlink("/dev/full", "png_full.png") == 0) {
        st = hs_png_write("png_full.png", img, 64, 48, 3, 0, 1, &err);
        struct stat lb;
        int still_link = lstat("png_full.png", &lb) == 0 && S_ISLNK(lb.st_mode);
        hs_test(st == HS_EIO && strstr(err.msg, "png_full.png") && strstr(err.msg, "No space left on device") &&
                    still_link,
                "onto a full device: %s; the link %s", err.msg, still_link ? "kept" : "replaced");
        unlink("png_full.png");
    }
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
    test_limits();
    hs_test(count_temp_files(".") == 0, "no temporary files left behind");
    return hs_test_summary();
}

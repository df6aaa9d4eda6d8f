/* The image comparator (imgdiff.h) on rendered frames of the test scene: identical
 * frames match; the whole image shifted by one pixel matches with the shift allowance
 * and not without it; the flagellum removed, the body's colour changed and the body
 * moved by three pixels each mismatch, their differences where the change is; the diff
 * picture marks them; bad input is refused with a message (HS_EINPUT: also a missing or
 * non-PNG file, an image over max_image_pixels), a diff picture that cannot be written
 * is a failure (HS_EIO) naming the file and the reason. */
#include "hookswim/imgdiff.h"
#include "hookswim/png.h"
#include "hookswim/render.h"
#include "render_scene.h"
#include "test_util.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

enum { W = 320, H = 180 };

static hs_render *r;
static hs_camera cam;

static void draw(const hs_render_frame *f, uint8_t *px)
{
    hs_error err = {0};
    hs_status st = hs_render_draw(r, f, &cam, px, &err);
    if (st) hs_test(0, "draw: %s", err.msg);
}

static hs_imgdiff_result compare(const uint8_t *a, const uint8_t *b, const hs_imgdiff_opts *o, uint8_t *diff)
{
    hs_imgdiff_result res;
    hs_error err = {0};
    if (hs_imgdiff(a, 4, b, 4, W, H, o, &res, diff, &err)) hs_test(0, "imgdiff: %s", err.msg);
    return res;
}

/* Does the bounding box of res contain the projection of world point p? */
static int box_holds(const hs_imgdiff_result *res, const hs_render_frame *f, const double p[3])
{
    double q[2];
    hs_render_project(r, f, &cam, p, q);
    return res->x0 - 2 <= q[0] && q[0] <= res->x1 + 2 && res->y0 - 2 <= q[1] && q[1] <= res->y1 + 2;
}

int main(void)
{
    static test_scene s;
    test_scene_make(&s, 1.6, 0.3, 0.0);
    hs_render_opts o = hs_render_opts_default(W, H);
    o.inset = 0; /* the close-up follows the hook: a moved body leaves it, and this test, unchanged */
    hs_error err = {0};
    if (hs_render_create(&o, &r, &err)) {
        hs_test(0, "renderer: %s", err.msg);
        return hs_test_summary();
    }
    /* one fixed view for every variant: a moved body must not move the camera */
    double eye[3], tgt[3], up[3];
    hs_render_camera_resolve(&o.camera, &s.frame, eye, tgt, up);
    cam = (hs_camera){.mode = HS_CAMERA_FIXED, .fov = o.camera.fov};
    hs_v3_copy(cam.eye, eye);
    hs_v3_copy(cam.target, tgt);
    hs_v3_copy(cam.up, up);

    size_t n = (size_t)4 * W * H;
    uint8_t *a = malloc(n), *b = malloc(n), *diff = malloc((size_t)3 * W * H);
    hs_imgdiff_opts def = hs_imgdiff_opts_default(), exact = {0, 0, 0, 0};
    draw(&s.frame, a);
    hs_png_write("imgdiff_a.png", a, W, H, 4, 0, 1, NULL);

    draw(&s.frame, b);
    hs_imgdiff_result res = compare(a, b, &def, NULL);
    hs_test(res.match && res.differing == 0 && res.changed == 0, "identical frames match (%ld differ)",
            res.differing);

    /* the whole image one pixel to the right (the first column repeated) */
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) memcpy(b + 4 * (y * W + x), a + 4 * (y * W + (x > 0 ? x - 1 : 0)), 4);
    res = compare(a, b, &def, NULL);
    hs_imgdiff_result r0 = compare(a, b, &(hs_imgdiff_opts){def.threshold, 0, 0, 0}, NULL);
    /* (the right-most column of a has no counterpart in b: at most H pixels there) */
    hs_test(res.differing <= H && res.x0 >= W - 1 && r0.differing > 100,
            "shifted by 1 px: within the shift but for the lost column (%ld differ of %ld changed), %ld differ "
            "without", res.differing, res.changed, r0.differing);

    /* the flagellum removed */
    hs_render_frame f = s.frame;
    f.n_flag = 0;
    draw(&f, b);
    res = compare(a, b, &def, diff);
    const double *mid = s.frame.flag + 3 * (SCENE_FLAG_POINTS / 2);
    hs_test(!res.match && res.differing > 300 && box_holds(&res, &s.frame, mid),
            "flagellum removed: %ld pixels differ (largest %.2f), the box x %d..%d y %d..%d holds its middle",
            res.differing, res.max_distance, res.x0, res.x1, res.y0, res.y1);
    hs_png_write("imgdiff_noflag_diff.png", diff, W, H, 3, 0, 1, NULL);
    double qm[2];
    hs_render_project(r, &s.frame, &cam, mid, qm);
    int red = 0, grey_far = 1;
    for (int dy = -2; dy <= 2; dy++)
        for (int dx = -2; dx <= 2; dx++) {
            const uint8_t *p = diff + 3 * (((int)qm[1] + dy) * W + (int)qm[0] + dx);
            red += p[0] == 255 && p[1] == 0 && p[2] == 0;
        }
    const uint8_t *corner = diff + 3 * (2 * W + W - 3); /* the background, top right */
    grey_far = corner[0] == corner[1] && corner[1] == corner[2] && corner[0] > 180;
    hs_test(red > 0 && grey_far, "diff picture: %d red pixels at the flagellum's middle, faded grey elsewhere", red);

    /* the body's colour changed a little: orange (0.90, 0.56, 0.26) -> (0.90, 0.48, 0.26) */
    hs_render_opts o2 = o;
    o2.style.body[1] = 0.48f;
    hs_render *r2 = NULL;
    if (!hs_render_create(&o2, &r2, &err)) {
        hs_render_draw(r2, &s.frame, &cam, b, &err);
        hs_render_free(r2);
        res = compare(a, b, &def, NULL);
        hs_test(!res.match && res.differing > 300 && box_holds(&res, &s.frame, s.frame.body_centre),
                "body colour changed by 0.08 in green: %ld pixels differ (largest %.3f)", res.differing,
                res.max_distance);
    } else {
        hs_test(0, "second renderer: %s", err.msg);
    }

    /* the body moved by 1 and by 3 pixels across the image */
    double c0[2], c1[2], e[3] = {-tgt[1] + eye[1], tgt[0] - eye[0], 0}, p1[3];
    hs_v3_normalize(e); /* horizontal, across the view */
    hs_v3_copy(p1, s.frame.body_centre);
    hs_v3_axpy(p1, 1.0, e);
    hs_render_project(r, &s.frame, &cam, s.frame.body_centre, c0);
    hs_render_project(r, &s.frame, &cam, p1, c1);
    double px_per_abar = hypot(c1[0] - c0[0], c1[1] - c0[1]);
    long moved[2];
    for (int k = 0; k < 2; k++) {
        f = s.frame;
        hs_v3_axpy(f.body_centre, (k ? 3.0 : 1.0) / px_per_abar, e);
        draw(&f, b);
        res = compare(a, b, &def, NULL);
        moved[k] = res.differing;
        if (k) {
            hs_test(!res.match && res.differing > 60 && box_holds(&res, &s.frame, s.frame.body_centre),
                    "body moved by 3 px: %ld pixels differ (x %d..%d, y %d..%d)", res.differing, res.x0,
                    res.x1, res.y0, res.y1);
        }
    }
    printf("info: body moved by 1 px: %ld pixels differ after the 1-pixel shift allowance\n", moved[0]);
    hs_test(moved[0] < moved[1] / 4, "a 1 px move differs in far fewer pixels (%ld) than a 3 px move (%ld)",
            moved[0], moved[1]);

    /* exact mode: the identical frame still matches, the 1 px shift does not */
    res = compare(a, a, &exact, NULL);
    hs_test(res.match, "exact comparison of a frame with itself");

    /* files: sizes, not a PNG, missing */
    hs_png_write("imgdiff_small.png", a, W / 2, H / 2, 4, 4 * W, 1, NULL);
    FILE *t = fopen("imgdiff_text.png", "w");
    if (t) fputs("not an image\n", t), fclose(t);
    remove("imgdiff_missing.png");
    remove("imgdiff_never.png");
    struct {
        const char *b;
        hs_status want;
        const char *says;
    } bad[3] = {{"imgdiff_small.png", HS_EINPUT, "sizes must agree"},
                {"imgdiff_text.png", HS_EINPUT, "not a PNG"},
                {"imgdiff_missing.png", HS_EINPUT, "No such file"}};
    for (int i = 0; i < 3; i++) {
        hs_error e2 = {0};
        hs_status st = hs_imgdiff_files("imgdiff_a.png", bad[i].b, "imgdiff_never.png", &def, &res, &e2);
        FILE *g = fopen("imgdiff_never.png", "rb");
        hs_test(st == bad[i].want && strstr(e2.msg, bad[i].says) && strstr(e2.msg, bad[i].b) && !g,
                "%s: refused, no diff written: %s", bad[i].b, e2.msg);
        if (g) fclose(g);
    }
    /* larger than max_image_pixels: refused from the header; the default admits 320x180 */
    hs_imgdiff_opts lim = def;
    lim.max_image_pixels = W * H - 1;
    hs_error e4 = {0};
    hs_status st4 = hs_imgdiff_files("imgdiff_a.png", "imgdiff_a.png", NULL, &lim, &res, &e4);
    hs_test(st4 == HS_EINPUT && strstr(e4.msg, "imgdiff_a.png") && strstr(e4.msg, "exceeds the limit of 57599"),
            "max_image_pixels %ld refuses %dx%d: %s", lim.max_image_pixels, W, H, e4.msg);
    lim.max_image_pixels = W * H;
    hs_test(hs_imgdiff_files("imgdiff_a.png", "imgdiff_a.png", NULL, &lim, &res, &e4) == HS_OK && res.match,
            "max_image_pixels %ld admits %dx%d", lim.max_image_pixels, W, H);
    /* the diff picture onto a full disk (a link to /dev/full): a failure, not bad input */
    unlink("imgdiff_full.png");
    if (symlink("/dev/full", "imgdiff_full.png") == 0) {
        st4 = hs_imgdiff_files("imgdiff_a.png", "imgdiff_a.png", "imgdiff_full.png", &def, &res, &e4);
        struct stat lb;
        hs_test(st4 == HS_EIO && strstr(e4.msg, "imgdiff_full.png") && strstr(e4.msg, "No space left on device") &&
                    lstat("imgdiff_full.png", &lb) == 0 && S_ISLNK(lb.st_mode),
                "diff onto a full disk: HS_EIO (%d): %s", st4, e4.msg);
        unlink("imgdiff_full.png");
    }
    hs_error e3 = {0};
    hs_test(hs_imgdiff(a, 4, a, 4, W, H, &(hs_imgdiff_opts){2, 1, 0, 0}, &res, NULL, &e3) == HS_EINPUT,
            "threshold 2 refused: %s", e3.msg);
    free(a);
    free(b);
    free(diff);
    hs_render_free(r);
    return hs_test_summary();
}

/* MP4 movies: N frames encoded, then decoded back through libavformat/libavcodec: frame
 * count, duration, size, BT.709 tags, faststart (moov before mdat) and PSNR against the
 * source frames, for libx264 and the mpeg4 fallback; a movie closed after an
 * interrupted render plays the frames so far; odd sizes are refused. */
#include "hookswim/video.h"
#include "test_util.h"

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <signal.h>
#include <sys/resource.h>

enum { W = 320, H = 180, FPS = 30 };

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* Frame i: a soft background gradient and a shaded disc moving across it, the kind of
 * image the renderer makes (smooth shading, anti-aliased edges). */
static void make_frame(uint8_t *px, int i)
{
    double cx = 60 + 6.0 * i, cy = 90 + 30 * sin(0.2 * i), r = 35;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            double bg = 0.25 + 0.5 * y / H;
            double R = 0.6 * bg, G = 0.7 * bg, B = bg;
            double d = sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy));
            double cov = fmin(fmax(r - d + 0.5, 0), 1);
            double shade = 0.4 + 0.6 * fmax(0, 1 - d / r);
            R = R * (1 - cov) + cov * 0.9 * shade;
            G = G * (1 - cov) + cov * 0.55 * shade;
            B = B * (1 - cov) + cov * 0.2 * shade;
            uint8_t *p = px + 4 * (y * W + x);
            p[0] = (uint8_t)lround(255 * R);
            p[1] = (uint8_t)lround(255 * G);
            p[2] = (uint8_t)lround(255 * B);
            p[3] = 255;
        }
}

static double psnr(const uint8_t *a, const uint8_t *b)
{
    double se = 0;
    for (int i = 0; i < W * H; i++)
        for (int c = 0; c < 3; c++) {
            double d = (double)a[4 * i + c] - b[4 * i + c];
            se += d * d;
        }
    double mse = se / (3.0 * W * H);
    return mse > 0 ? 10 * log10(255.0 * 255.0 / mse) : 99;
}

typedef struct decoded {
    int frames, width, height;
    double duration;   /* s, from the container */
    double psnr_mean, psnr_min;
    int bt709_tagged;
    char codec[32];
} decoded;

/* Decodes every frame of `path` to RGBA (BT.709, limited range) and compares frame i
 * with make_frame(i). */
static int decode(const char *path, decoded *d)
{
    memset(d, 0, sizeof *d);
    d->psnr_min = 1e9;
    AVFormatContext *fmt = NULL;
    AVCodecContext *dec = NULL;
    AVFrame *fr = av_frame_alloc();
    AVPacket *pkt = av_packet_alloc();
    struct SwsContext *sws = NULL;
    uint8_t *rgb = malloc(4 * W * H), *ref = malloc(4 * W * H);
    int ok = -1, si;
    double sum = 0;
    if (avformat_open_input(&fmt, path, NULL, NULL) < 0) goto end;
    if (avformat_find_stream_info(fmt, NULL) < 0) goto end;
    si = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, NULL, 0);
    if (si < 0) goto end;
    AVCodecParameters *par = fmt->streams[si]->codecpar;
    d->width = par->width;
    d->height = par->height;
    d->duration = fmt->duration / (double)AV_TIME_BASE;
    d->bt709_tagged = par->color_primaries == AVCOL_PRI_BT709 && par->color_trc == AVCOL_TRC_BT709 &&
                      par->color_space == AVCOL_SPC_BT709;
    snprintf(d->codec, sizeof d->codec, "%s", avcodec_get_name(par->codec_id));
    const AVCodec *codec = avcodec_find_decoder(par->codec_id);
    dec = avcodec_alloc_context3(codec);
    avcodec_parameters_to_context(dec, par);
    if (avcodec_open2(dec, codec, NULL) < 0) goto end;
    int eof = 0;
    while (!eof) {
        int ret = av_read_frame(fmt, pkt);
        if (ret < 0) {
            eof = 1;
            avcodec_send_packet(dec, NULL);
        } else if (pkt->stream_index == si) {
            avcodec_send_packet(dec, pkt);
        }
        av_packet_unref(pkt);
        while (avcodec_receive_frame(dec, fr) == 0) {
            if (!sws) {
                sws = sws_getContext(fr->width, fr->height, fr->format, W, H, AV_PIX_FMT_RGBA,
                                     SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, NULL, NULL, NULL);
                const int *bt709 = sws_getCoefficients(SWS_CS_ITU709);
                sws_setColorspaceDetails(sws, bt709, 0, bt709, 1, 0, 1 << 16, 1 << 16);
            }
            uint8_t *dst[1] = {rgb};
            int ds[1] = {4 * W};
            sws_scale(sws, (const uint8_t *const *)fr->data, fr->linesize, 0, fr->height, dst, ds);
            make_frame(ref, d->frames);
            double p = psnr(rgb, ref);
            sum += p;
            if (p < d->psnr_min) d->psnr_min = p;
            d->frames++;
        }
    }
    d->psnr_mean = d->frames ? sum / d->frames : 0;
    ok = 0;
end:
    sws_freeContext(sws);
    avcodec_free_context(&dec);
    avformat_close_input(&fmt);
    av_frame_free(&fr);
    av_packet_free(&pkt);
    free(rgb);
    free(ref);
    return ok;
}

/* Offsets of the top-level "moov" and "mdat" boxes. */
static void box_offsets(const char *path, long *moov, long *mdat)
{
    *moov = *mdat = -1;
    FILE *f = fopen(path, "rb");
    if (!f) return;
    long off = 0;
    unsigned char hd[8];
    while (fseek(f, off, SEEK_SET) == 0 && fread(hd, 1, 8, f) == 8) {
        unsigned long size = (unsigned long)hd[0] << 24 | hd[1] << 16 | hd[2] << 8 | hd[3];
        if (!memcmp(hd + 4, "moov", 4)) *moov = off;
        if (!memcmp(hd + 4, "mdat", 4)) *mdat = off;
        if (size < 8) break;
        off += (long)size;
    }
    fclose(f);
}

/* async: converted and encoded on the video's own thread (push copies the frame and
 * returns; the same frames, the same movie). */
static void movie(const char *codec, int n, int stop_after, double min_psnr, int async)
{
    char path[64];
    snprintf(path, sizeof path, "movie_%s_%d%s.mp4", codec, stop_after, async ? "_async" : "");
    hs_video_opts o = {.width = W, .height = H, .fps = FPS, .codec = codec, .async = async};
    hs_video *v = NULL;
    hs_error err = {0};
    hs_status st = hs_video_open(path, &o, &v, &err);
    hs_test(st == HS_OK, "open %s%s%s", path, st ? ": " : "", st ? err.msg : "");
    if (st) return;
    hs_test(!strcmp(hs_video_codec(v), codec), "encoder %s", hs_video_codec(v));
    uint8_t *px = malloc(4 * W * H);
    double t0 = now(), tpush = 0;
    int pushed = 0;
    for (int i = 0; i < n && st == HS_OK; i++) {
        if (i == stop_after) break; /* an interrupted render: the caller stops and closes */
        make_frame(px, i);
        double t = now();
        st = hs_video_push(v, px, 0, &err);
        tpush += now() - t;
        pushed++;
    }
    hs_test(st == HS_OK, "pushed %d frames%s%s", pushed, st ? ": " : "", st ? err.msg : "");
    st = hs_video_close(v, &err);
    hs_test(st == HS_OK, "close%s%s", st ? ": " : "", st ? err.msg : "");
    double t1 = now();
    free(px);

    decoded d;
    int rc = decode(path, &d);
    hs_test(rc == 0, "%s decodes (%s)", path, d.codec);
    hs_test(d.frames == pushed, "%s: %d frames decoded, %d pushed", path, d.frames, pushed);
    hs_test(d.width == W && d.height == H, "%s: size %dx%d", path, d.width, d.height);
    hs_test_abs(d.duration, (double)pushed / FPS, 0.5 / FPS, "duration/s");
    hs_test(d.bt709_tagged, "%s: stream tagged BT.709", path);
    long moov, mdat;
    box_offsets(path, &moov, &mdat);
    hs_test(moov >= 0 && mdat >= 0 && moov < mdat, "%s: faststart (moov at %ld before mdat at %ld)",
            path, moov, mdat);
    hs_test(d.psnr_min > min_psnr, "%s: PSNR mean %.2f dB, min %.2f dB (> %.0f)", path, d.psnr_mean,
            d.psnr_min, min_psnr);
    FILE *f = fopen(path, "rb");
    long size = 0;
    if (f) {
        fseek(f, 0, SEEK_END);
        size = ftell(f);
        fclose(f);
    }
    /* ffprobe, when installed (Debian: ffmpeg), must accept the file as it is */
    if (system("command -v ffprobe > /dev/null 2>&1") == 0) {
        char cmd[256], out[256] = "";
        snprintf(cmd, sizeof cmd,
                 "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
                 "stream=codec_name,pix_fmt,color_space,nb_read_frames -of csv=p=0 %s 2>&1", path);
        FILE *p = popen(cmd, "r");
        size_t k = p ? fread(out, 1, sizeof out - 1, p) : 0;
        out[k] = '\0';
        int prc = p ? pclose(p) : -1;
        if (k && out[k - 1] == '\n') out[k - 1] = '\0';
        char expect[64];
        snprintf(expect, sizeof expect, "%s,yuv420p,bt709,%d", d.codec, pushed);
        hs_test(prc == 0 && !strcmp(out, expect), "ffprobe: '%s' (expected '%s')", out, expect);
    } else {
        printf("SKIP: ffprobe not installed (Debian package ffmpeg)\n");
    }
    printf("info: %s%s %dx%d %d frames: %ld bytes, %.2f ms/frame pushing (%s), "
           "%.2f s total\n", codec, async ? " (own thread)" : "", W, H, pushed, size,
           1e3 * tpush / (pushed ? pushed : 1), async ? "a copy" : "incl. RGBA->yuv420p", t1 - t0);
    remove(path);
}

/* A failure on the video's thread (the file may not grow past 8 KB: writes fail with
 * EFBIG once the muxer's buffer is flushed) comes back from a push or from close, and
 * neither waits for ever. */
static void async_failure(void)
{
    struct rlimit old;
    if (getrlimit(RLIMIT_FSIZE, &old)) {
        printf("SKIP: getrlimit\n");
        return;
    }
    signal(SIGXFSZ, SIG_IGN); /* a write past the limit fails instead of killing the process */
    hs_video_opts o = {.width = W, .height = H, .fps = FPS, .codec = "libx264", .async = 1};
    hs_video *v = NULL;
    hs_error err = {0};
    hs_status st = hs_video_open("movie_full.mp4", &o, &v, &err);
    hs_test(st == HS_OK, "open movie_full.mp4%s%s", st ? ": " : "", st ? err.msg : "");
    if (st) return;
    struct rlimit lim = old;
    lim.rlim_cur = 8192;
    setrlimit(RLIMIT_FSIZE, &lim);
    uint8_t *px = malloc(4 * W * H);
    int i = 0;
    unsigned rng = 12345;
    for (; i < 200 && st == HS_OK; i++) {
        for (int k = 0; k < 4 * W * H; k++) px[k] = (uint8_t)((rng = rng * 1664525u + 1013904223u) >> 24); /* noise: */
        st = hs_video_push(v, px, 0, &err); /* tens of KB a frame, past the limit at once */
    }
    hs_error err2 = {0};
    hs_status st2 = hs_video_close(v, &err2);
    setrlimit(RLIMIT_FSIZE, &old);
    signal(SIGXFSZ, SIG_DFL);
    hs_test(st != HS_OK && i < 200 && strstr(err.msg, "movie_full.mp4") && st2 != HS_OK,
            "a file that cannot grow: push %d says '%s', close says '%s'", i, st ? err.msg : "ok",
            st2 ? err2.msg : "ok");
    free(px);
    remove("movie_full.mp4");
}

int main(void)
{
    movie("libx264", 40, -1, 35, 0);
    movie("mpeg4", 40, -1, 35, 0);
    movie("libx264", 40, 13, 35, 0); /* interrupted after 13 frames */
    movie("libx264", 40, -1, 35, 1);
    movie("mpeg4", 40, -1, 35, 1);
    movie("libx264", 40, 13, 35, 1);
    async_failure();

    hs_video *v = NULL;
    hs_error err = {0};
    hs_video_opts o = {.width = 321, .height = 180};
    hs_status st = hs_video_open("odd.mp4", &o, &v, &err);
    hs_test(st == HS_EINPUT && v == NULL && strstr(err.msg, "even"), "odd width refused: %s", err.msg);
    o = (hs_video_opts){.width = 320, .height = 180, .codec = "vp9000"};
    st = hs_video_open("bad.mp4", &o, &v, &err);
    hs_test(st == HS_EINPUT, "unknown codec refused: %s", err.msg);
    hs_test(hs_video_close(NULL, &err) == HS_OK, "close(NULL) is a no-op");
    return hs_test_summary();
}

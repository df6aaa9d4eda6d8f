/* video.c - the MP4 encoder (send_frame/receive_packet API of libavcodec 59). */
#include "hookswim/video.h"

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>

#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

struct hs_video {
    AVFormatContext *fmt;
    AVCodecContext *enc;
    AVStream *st;
    AVFrame *frame;
    AVPacket *pkt;
    struct SwsContext *sws;
    int header_written;
    int mpeg4;
    long n_frames;              /* pushed */
    long pts;                   /* handed to the encoder */
    double t_convert, t_encode; /* s */
    char path[512];
    /* opts.async: the worker thread converts and encodes the frame in `slot` (4 width
     * bytes a row); the mutex guards slot_full, pending, stop and the worker's status */
    int async, thread_started;
    pthread_t thread;
    pthread_mutex_t mu;
    pthread_cond_t cv;
    uint8_t *slot;
    int slot_full, stop;
    long pending;               /* frames pushed and not yet encoded */
    hs_status worker_st;        /* the worker's first failure, returned by the next push or close */
    hs_error worker_err;
};

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Library code does not print: FFmpeg's log goes through this callback, which keeps the
 * last error-level line (added to our error messages) and drops the rest. */
static _Thread_local char last_log[256];

#if defined(__GNUC__)
__attribute__((format(printf, 3, 0))) /* FFmpeg's callback: fmt is FFmpeg's own */
#endif
static void on_log(void *avcl, int level, const char *fmt, va_list ap)
{
    (void)avcl;
    if (level > AV_LOG_ERROR) return;
    vsnprintf(last_log, sizeof last_log, fmt, ap);
    size_t n = strlen(last_log);
    while (n > 0 && (last_log[n - 1] == '\n' || last_log[n - 1] == '\r')) last_log[--n] = '\0';
}

static hs_status av_fail(hs_error *err, hs_status st, const char *path, const char *what, int ret)
{
    char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
    av_strerror(ret, buf, sizeof buf);
    if (last_log[0])
        return hs_error_set(err, st, "video %s: %s: %s (%s)", path, what, buf, last_log);
    return hs_error_set(err, st, "video %s: %s: %s", path, what, buf);
}

/* Hands every packet the encoder has ready to the muxer. */
static hs_status drain(hs_video *v, hs_error *err)
{
    for (;;) {
        int ret = avcodec_receive_packet(v->enc, v->pkt);
        if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) return HS_OK;
        if (ret < 0) return av_fail(err, HS_EFAIL, v->path, "encoding failed", ret);
        if (v->pkt->duration == 0) v->pkt->duration = 1;
        /* the muxer chose its own time base (mp4: 1/15360 at 30 fps) */
        av_packet_rescale_ts(v->pkt, v->enc->time_base, v->st->time_base);
        v->pkt->stream_index = v->st->index;
        ret = av_interleaved_write_frame(v->fmt, v->pkt); /* takes the packet's reference */
        if (ret < 0) return av_fail(err, HS_EIO, v->path, "writing a packet failed", ret);
    }
}

static void stop_worker(hs_video *v);
static void *worker(void *arg);

static void video_free(hs_video *v)
{
    if (!v) return;
    stop_worker(v);
    if (v->async) {
        pthread_mutex_destroy(&v->mu);
        pthread_cond_destroy(&v->cv);
    }
    free(v->slot);
    if (v->fmt && v->fmt->pb) avio_closep(&v->fmt->pb);
    avformat_free_context(v->fmt);
    avcodec_free_context(&v->enc);
    av_frame_free(&v->frame);
    av_packet_free(&v->pkt);
    sws_freeContext(v->sws);
    free(v);
}

hs_status hs_video_open(const char *path, const hs_video_opts *opts, hs_video **out, hs_error *err)
{
    *out = NULL;
    av_log_set_callback(on_log);
    last_log[0] = '\0';
    int w = opts->width, h = opts->height;
    int fps = opts->fps > 0 ? opts->fps : 30;
    if (w <= 0 || h <= 0 || w % 2 || h % 2)
        return hs_error_set(err, HS_EINPUT,
                            "video %s: size %dx%d: width and height must be positive and even "
                            "(yuv420p)", path, w, h);

    const AVCodec *codec = NULL;
    if (opts->codec) {
        codec = avcodec_find_encoder_by_name(opts->codec);
        if (!codec || (strcmp(opts->codec, "libx264") && strcmp(opts->codec, "mpeg4")))
            return hs_error_set(err, HS_EINPUT,
                                "video %s: codec '%s' is not available: expected libx264 or mpeg4",
                                path, opts->codec);
    } else {
        codec = avcodec_find_encoder_by_name("libx264");
        if (!codec) codec = avcodec_find_encoder(AV_CODEC_ID_MPEG4);
        if (!codec) return hs_error_set(err, HS_EFAIL, "video %s: neither libx264 nor mpeg4 found", path);
    }

    hs_status st = HS_OK;
    AVDictionary *copts = NULL, *mopts = NULL;
    int ret;
    hs_video *v = calloc(1, sizeof *v);
    if (!v) return hs_error_set(err, HS_ENOMEM, "video %s: out of memory", path);
    snprintf(v->path, sizeof v->path, "%s", path);
    v->mpeg4 = codec->id == AV_CODEC_ID_MPEG4;

    if ((ret = avformat_alloc_output_context2(&v->fmt, NULL, "mp4", path)) < 0) {
        st = av_fail(err, HS_EFAIL, path, "no mp4 muxer", ret);
        goto fail;
    }
    v->st = avformat_new_stream(v->fmt, NULL);
    v->enc = avcodec_alloc_context3(codec);
    v->frame = av_frame_alloc();
    v->pkt = av_packet_alloc();
    if (!v->st || !v->enc || !v->frame || !v->pkt) {
        st = hs_error_set(err, HS_ENOMEM, "video %s: out of memory", path);
        goto fail;
    }
    AVCodecContext *c = v->enc;
    c->width = w;
    c->height = h;
    c->time_base = (AVRational){1, fps};
    c->framerate = (AVRational){fps, 1};
    c->pix_fmt = AV_PIX_FMT_YUV420P;
    c->gop_size = 2 * fps;
    c->color_primaries = AVCOL_PRI_BT709;
    c->color_trc = AVCOL_TRC_BT709;
    c->colorspace = AVCOL_SPC_BT709;
    c->color_range = AVCOL_RANGE_MPEG;
    c->thread_count = opts->threads;
    if (v->fmt->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    if (v->mpeg4) {
        int q = opts->mpeg4_q > 0 ? opts->mpeg4_q : 3;
        c->flags |= AV_CODEC_FLAG_QSCALE;
        c->global_quality = FF_QP2LAMBDA * q; /* also set on every frame: see push */
        c->max_b_frames = 0;
    } else {
        char crf[16];
        snprintf(crf, sizeof crf, "%d", opts->crf > 0 ? opts->crf : 23);
        av_dict_set(&copts, "preset", opts->preset ? opts->preset : "veryfast", 0);
        av_dict_set(&copts, "crf", crf, 0);
    }
    if ((ret = avcodec_open2(c, codec, &copts)) < 0) {
        st = av_fail(err, HS_EFAIL, path, "cannot open the encoder", ret);
        goto fail;
    }
    if (av_dict_count(copts) > 0) {
        st = hs_error_set(err, HS_EINPUT, "video %s: the encoder did not accept option '%s'", path,
                          av_dict_get(copts, "", NULL, AV_DICT_IGNORE_SUFFIX)->key);
        goto fail;
    }
    if ((ret = avcodec_parameters_from_context(v->st->codecpar, c)) < 0) {
        st = av_fail(err, HS_EFAIL, path, "stream parameters", ret);
        goto fail;
    }
    v->st->time_base = c->time_base;
    v->st->avg_frame_rate = c->framerate;

    v->frame->format = c->pix_fmt;
    v->frame->width = w;
    v->frame->height = h;
    v->frame->color_primaries = c->color_primaries;
    v->frame->color_trc = c->color_trc;
    v->frame->colorspace = c->colorspace;
    v->frame->color_range = c->color_range;
    if ((ret = av_frame_get_buffer(v->frame, 0)) < 0) {
        st = av_fail(err, HS_ENOMEM, path, "frame buffer", ret);
        goto fail;
    }

    v->sws = sws_getContext(w, h, AV_PIX_FMT_RGBA, w, h, AV_PIX_FMT_YUV420P, SWS_BICUBIC, NULL, NULL,
                            NULL);
    if (!v->sws) {
        st = hs_error_set(err, HS_EFAIL, "video %s: no RGBA -> yuv420p converter", path);
        goto fail;
    }
    /* swscale's default matrix is BT.601: ask for BT.709 into limited range (the RGB
     * side's table is unused, its range is full) */
    const int *bt709 = sws_getCoefficients(SWS_CS_ITU709);
    sws_setColorspaceDetails(v->sws, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);

    if ((ret = avio_open(&v->fmt->pb, path, AVIO_FLAG_WRITE)) < 0) {
        st = av_fail(err, HS_EIO, path, "cannot open for writing", ret);
        goto fail;
    }
    av_dict_set(&mopts, "movflags", "+faststart", 0);
    if ((ret = avformat_write_header(v->fmt, &mopts)) < 0) {
        st = av_fail(err, HS_EIO, path, "cannot write the header", ret);
        goto fail;
    }
    v->header_written = 1;
    if (opts->async) {
        v->slot = malloc((size_t)4 * w * h);
        if (!v->slot) {
            st = hs_error_set(err, HS_ENOMEM, "video %s: out of memory", path);
            goto fail;
        }
        pthread_mutex_init(&v->mu, NULL);
        pthread_cond_init(&v->cv, NULL);
        v->async = 1;
        if ((ret = pthread_create(&v->thread, NULL, worker, v))) {
            st = hs_error_set(err, HS_EFAIL, "video %s: cannot start the encoder's thread: %s", path, strerror(ret));
            goto fail;
        }
        v->thread_started = 1;
    }
    av_dict_free(&copts);
    av_dict_free(&mopts);
    *out = v;
    return HS_OK;
fail:
    av_dict_free(&copts);
    av_dict_free(&mopts);
    video_free(v);
    return st;
}

static void release_slot(hs_video *v)
{
    pthread_mutex_lock(&v->mu);
    v->slot_full = 0;
    pthread_cond_broadcast(&v->cv);
    pthread_mutex_unlock(&v->mu);
}

/* Converts rgba into v->frame and encodes it; from_slot: rgba is the worker's slot, released
 * (for the next push) as soon as it has been read. */
static hs_status encode_one(hs_video *v, const uint8_t *rgba, int stride, int from_slot, hs_error *err)
{
    int ret = av_frame_make_writable(v->frame); /* the encoder may still hold the last one */
    if (ret < 0) {
        if (from_slot) release_slot(v);
        return av_fail(err, HS_ENOMEM, v->path, "frame buffer", ret);
    }
    const uint8_t *src[1] = {rgba};
    int src_stride[1] = {stride > 0 ? stride : 4 * v->enc->width};
    double t0 = now();
    sws_scale(v->sws, src, src_stride, 0, v->enc->height, v->frame->data, v->frame->linesize);
    double t1 = now();
    if (from_slot) release_slot(v);
    v->t_convert += t1 - t0;
    v->frame->pts = v->pts;
    if (v->mpeg4) v->frame->quality = v->enc->global_quality; /* else mpeg4 ignores it */
    if ((ret = avcodec_send_frame(v->enc, v->frame)) < 0)
        return av_fail(err, HS_EFAIL, v->path, "encoding failed", ret);
    v->pts++;
    hs_status st = drain(v, err);
    v->t_encode += now() - t1;
    return st;
}

/* The worker (opts.async): takes each frame from the slot, converts and encodes it; after a
 * failure it only empties the slot, so that pushes do not wait for ever. */
static void *worker(void *arg)
{
    hs_video *v = arg;
    pthread_mutex_lock(&v->mu);
    for (;;) {
        while (!v->slot_full && !v->stop) pthread_cond_wait(&v->cv, &v->mu);
        if (!v->slot_full) break; /* stopped, nothing left */
        hs_status failed = v->worker_st;
        pthread_mutex_unlock(&v->mu);
        hs_error e = {0};
        hs_status st = HS_OK;
        if (!failed)
            st = encode_one(v, v->slot, 0, 1, &e);
        else
            release_slot(v);
        pthread_mutex_lock(&v->mu);
        if (st && !v->worker_st) {
            v->worker_st = st;
            v->worker_err = e;
        }
        v->pending--;
        pthread_cond_broadcast(&v->cv);
    }
    pthread_mutex_unlock(&v->mu);
    return NULL;
}

/* Waits until the worker has encoded every frame pushed (no-op without one). */
static void wait_idle(hs_video *v)
{
    if (!v->thread_started) return;
    pthread_mutex_lock(&v->mu);
    while (v->pending > 0) pthread_cond_wait(&v->cv, &v->mu);
    pthread_mutex_unlock(&v->mu);
}

/* Lets the worker finish the frames pushed and ends it (no-op without one). */
static void stop_worker(hs_video *v)
{
    if (!v->thread_started) return;
    pthread_mutex_lock(&v->mu);
    v->stop = 1;
    pthread_cond_broadcast(&v->cv);
    pthread_mutex_unlock(&v->mu);
    pthread_join(v->thread, NULL);
    v->thread_started = 0;
}

/* The worker's failure, if any, as this call's. */
static hs_status worker_status(hs_video *v, hs_error *err)
{
    pthread_mutex_lock(&v->mu);
    hs_status st = v->worker_st;
    if (st && err) *err = v->worker_err;
    pthread_mutex_unlock(&v->mu);
    return st;
}

hs_status hs_video_push(hs_video *v, const uint8_t *rgba, int stride, hs_error *err)
{
    if (!v->async) {
        hs_status st = encode_one(v, rgba, stride, 0, err);
        if (!st) v->n_frames++;
        return st;
    }
    hs_status st = worker_status(v, err);
    if (st) return st;
    const size_t row = (size_t)4 * v->enc->width;
    const size_t from = stride > 0 ? (size_t)stride : row;
    pthread_mutex_lock(&v->mu);
    while (v->slot_full) pthread_cond_wait(&v->cv, &v->mu); /* the worker converts the last one */
    pthread_mutex_unlock(&v->mu);
    if (from == row) {
        memcpy(v->slot, rgba, row * v->enc->height);
    } else {
        for (int y = 0; y < v->enc->height; y++) memcpy(v->slot + row * y, rgba + from * y, row);
    }
    pthread_mutex_lock(&v->mu);
    v->slot_full = 1;
    v->pending++;
    pthread_cond_broadcast(&v->cv);
    pthread_mutex_unlock(&v->mu);
    v->n_frames++;
    return HS_OK;
}

hs_status hs_video_close(hs_video *v, hs_error *err)
{
    if (!v) return HS_OK;
    hs_status st = HS_OK;
    if (v->async) {
        stop_worker(v); /* encodes what was pushed */
        st = worker_status(v, err);
    }
    if (v->header_written) { /* after a failed frame too: the frames before it still play */
        int ret = avcodec_send_frame(v->enc, NULL); /* flush */
        if (ret < 0 && ret != AVERROR_EOF && !st) st = av_fail(err, HS_EFAIL, v->path, "flushing failed", ret);
        hs_status st2 = drain(v, st ? NULL : err);
        if (!st) st = st2;
        ret = av_write_trailer(v->fmt);
        if (ret < 0 && !st) st = av_fail(err, HS_EIO, v->path, "cannot write the index", ret);
    }
    video_free(v);
    return st;
}

const char *hs_video_codec(const hs_video *v) { return v->mpeg4 ? "mpeg4" : "libx264"; }

void hs_video_times(hs_video *v, double *convert, double *encode)
{
    wait_idle(v);
    *convert = v->t_convert;
    *encode = v->t_encode;
}

long hs_video_frames(const hs_video *v) { return v->n_frames; }

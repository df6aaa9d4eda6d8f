/* video.h - MP4 movies through libavcodec/libavformat/libswscale.
 *
 * H.264 (libx264, preset and CRF below), yuv420p, BT.709 primaries/transfer/matrix in
 * limited range, converted from RGBA with BT.709 coefficients and tagged so in the
 * stream; MP4 with movflags +faststart (the index first, so browsers start playing at
 * once).  When libx264 is not available, the built-in mpeg4 encoder (MPEG-4 part 2) at a
 * fixed quantiser.  Frames are pushed one at a time, top row first; frame n is shown at
 * n / fps seconds.  hs_video_close flushes the encoder and writes the index: a movie
 * closed after an interrupted or failed render plays the frames pushed so far.
 * (A process killed without closing leaves no index: the file does not play.)
 * FFmpeg's log is routed away from the terminal (av_log_set_callback, process-wide) and
 * its last error line is added to the hs_error messages.
 */
#ifndef HOOKSWIM_VIDEO_H
#define HOOKSWIM_VIDEO_H

#include "hookswim/error.h"

#include <stdint.h>

/* Zero fields mean "default". */
typedef struct hs_video_opts {
    int width, height;  /* pixels, both even (yuv420p); required */
    int fps;            /* frames per second; 0: 30 */
    const char *codec;  /* "libx264", "mpeg4" or NULL: libx264 if present, else mpeg4 */
    int crf;            /* libx264 constant rate factor 1..51; 0: 23 */
    const char *preset; /* libx264 preset; NULL: "veryfast" */
    int mpeg4_q;        /* mpeg4 fixed quantiser 1..31; 0: 3 */
    int threads;        /* encoder threads; 0: libavcodec's choice */
    int async;          /* 1: convert and encode on a thread of the video's own, so that the
                         * caller draws the next frame meanwhile; push then copies the pixels and
                         * returns (waiting while the previous frame is still being converted), and
                         * a failure of the encoding comes back from a later push or from close */
} hs_video_opts;
#define HS_VIDEO_HAS_ASYNC 1 /* hs_video_opts.async exists (for tests/bench/bench_render.c) */

typedef struct hs_video hs_video;

/* Opens `path` for writing (replacing it) and the encoder.  *out is released by
 * hs_video_close.  HS_EINPUT for odd or non-positive sizes or an unknown codec, HS_EIO
 * when the file cannot be written, HS_EFAIL when the encoder refuses the settings. */
hs_status hs_video_open(const char *path, const hs_video_opts *opts, hs_video **out, hs_error *err);

/* Encodes one frame: width x height RGBA8 pixels (alpha ignored), rows top to bottom,
 * `stride` bytes apart (0: 4 * width).  The pixels are converted (or with opts.async
 * copied) before it returns: the caller may reuse the buffer at once.  With opts.async the
 * status is that of the frames before (HS_OK while the worker has not failed). */
hs_status hs_video_push(hs_video *v, const uint8_t *rgba, int stride, hs_error *err);

/* Flushes the encoder, writes the MP4 index (moved to the front) and frees v
 * (NULL-safe: returns HS_OK).  Returns the first error of the flush or the trailer; v is
 * freed in every case. */
hs_status hs_video_close(hs_video *v, hs_error *err);

/* The encoder in use ("libx264" or "mpeg4"). */
const char *hs_video_codec(const hs_video *v);

/* Seconds spent so far converting RGBA to yuv420p and encoding + muxing (with opts.async,
 * on the video's thread: this waits until it has caught up with the frames pushed). */
void hs_video_times(hs_video *v, double *convert, double *encode);

/* Frames pushed so far. */
long hs_video_frames(const hs_video *v);

#endif

/* movie.h - movies and stills of a run: a stream of states in, MP4 frames and PNG stills
 * out, at even times.
 *
 * The states come one after another in increasing time (the stepper's accepted steps
 * through hookswim run's observer, or the rows of a saved trajectory.csv) at whatever
 * spacing the solver took.  Movie frame k shows time k dt_f, dt_f = time_per_second /
 * fps; still j (png_every > 0) shows j png_every.  Between two states the state is
 * interpolated (hs_movie_interpolate) and the hook's centreline is recomputed from the
 * interpolated hook state by hs_dynamics_pose, so the hook and flagellum bend as the
 * model says, not as straight lines between frames.
 *
 * This module joins the core (the pose), the renderer and the media layer; the core knows
 * nothing of it.  Lab frame, abar; with opts.wall the wall z = 0 is drawn under the
 * swimmer, its shadow on it, and (opts.drop_every) drop-lines from the path to it.
 */
#ifndef HOOKSWIM_MOVIE_H
#define HOOKSWIM_MOVIE_H

#include "hookswim/dynamics.h"
#include "hookswim/error.h"
#include "hookswim/gl_context.h"
#include "hookswim/render.h"

#include <signal.h>

/* Bounds on what one movie may ask for, so that a value such as time_per_second = 1e-300
 * (10^300 frames) is refused as bad input by hs_movie_create instead of drawing for ever:
 * at most HS_MOVIE_MAX_FRAMES movie frames (9.3 hours of movie at 30 fps, hours to days of
 * drawing at 1280x720), HS_MOVIE_MAX_STILLS PNG stills (10^5 files, 10-100 GB at
 * 1280x720) and HS_MOVIE_MAX_DROPS drop-lines (each drawn in every frame).  The counts
 * are computed in double, so no value overflows them. */
#define HS_MOVIE_MAX_FRAMES 1000000L
#define HS_MOVIE_MAX_STILLS 100000L
#define HS_MOVIE_MAX_DROPS 100000L

/* What a frame is drawn from: the state the stepper keeps (stepper.h's hs_state), the
 * rates and pose left out (the pose follows from h). */
typedef struct hs_movie_sample {
    double t;        /* tau-bar */
    double x[3];     /* x^B, lab frame, abar */
    double Q[9];     /* body orientation, row-major; columns e^B, e^perp, e^B x e^perp */
    hs_hook_state h; /* hook state (n^B, m^B in the frame d_i^B; phi^H) */
} hs_movie_sample;

/* The columns of trajectory.csv a frame needs, in the order hs_movie_sample_from_row
 * reads them. */
enum { HS_MOVIE_COLUMNS = 17 };
extern const char *const hs_movie_columns[HS_MOVIE_COLUMNS];

/* The sample of one trajectory row r (the columns hs_movie_columns, in order); the axes
 * are re-orthonormalised (the CSV keeps 12 digits). */
void hs_movie_sample_from_row(const double *r, hs_movie_sample *s);

/* The state at time t between a (t = a->t) and b (t = b->t), t clamped to [a->t, b->t]:
 * linear in x^B, n^B, m^B and phi^H; the orientation turns from Q_a towards Q_b about the
 * fixed axis of Q_a^T Q_b at a constant rate (quaternion slerp), so it stays a rotation.
 * out may alias neither a nor b. */
void hs_movie_interpolate(const hs_movie_sample *a, const hs_movie_sample *b, double t,
                          hs_movie_sample *out);

/* Zero fields mean "none" or "off" unless said otherwise.  The strings are copied by
 * hs_movie_create. */
typedef struct hs_movie_opts {
    int width, height;       /* pixels, both even; required */
    int fps;                 /* movie frames per second; 0: 30 */
    double time_per_second;  /* tau-bar per second of movie; required when movie_path is set */
    hs_camera_mode camera;   /* fixed: the follow view of the first frame, kept */
    const hs_camera *view;   /* non-NULL: this camera, as given, for every frame (camera
                              * is then ignored); for views fitted to a whole run */
    hs_gl_backend gl;
    int samples;             /* multisampling, 1 or 4; 0: 4 (softpipe offers only 1) */
    int path;                /* draw the path of x^B so far */
    int overlay;             /* the line of text: t, k^H, psi */
    int wall;                /* the run is above the wall z = 0: draw it, its shadow and h */
    int axes;                /* arrows along e^B and e^T from x^B */
    int no_trail, no_inset, no_scale_bar; /* 1: an opaque path, no close-up, no scale bar
                              * (render.h: on by default) */
    double abar_um;          /* micrometres per abar for the scale bar; 0: abar only */
    double drop_every;       /* > 0 (with wall): vertical drop-lines from the path to the
                              * wall at t = 0, drop_every, 2 drop_every, ... (tau-bar) */
    const hs_render_style *style; /* colours; NULL: the renderer's (hs_render_opts_default) */
    double t_end;            /* > 0: no movie frame at or after t_end (the run's duration,
                              * so that the movie lasts t_end / time_per_second seconds);
                              * the stream's last time.  With t_end, hs_movie_create checks
                              * the counts against the bounds above and refuses a movie
                              * spanning less than one frame interval (t_end - t_start <
                              * time_per_second / fps: at most one frame, often none) */
    double t_start;          /* the stream's first time (0 for a run from the start) */
    double frames_from;      /* > t_start: the movie's frames and the stills begin at this
                              * time (a window of a long run), the path and drop-lines still
                              * gathered from the stream's start; else from t_start */
    const volatile sig_atomic_t *cancel; /* non-NULL: when *cancel becomes non-zero (a signal
                              * handler's flag), hs_movie_feed stops before its next frame or
                              * still and returns HS_OK with hs_movie_cancelled(m) = 1 */
    const char *movie_path;  /* MP4 to write, or NULL; written as movie_path.part and renamed
                              * onto movie_path by hs_movie_close(keep = 1) */
    const char *still_dir;   /* directory (existing) for still_NNNNN.png, still N at time
                              * N png_every; NULL: none */
    double png_every;        /* tau-bar; used with still_dir */
    const char *still_path;  /* one still at still_time into this PNG, or NULL */
    double still_time;       /* tau-bar */
    int flow;                /* HS_MOVIE_FLOW_OFF, _PLANE or _WALL (below): each frame shows the flow
                              * speed |u| on the swimmer's symmetry plane (_PLANE; flow_plane.h, as
                              * `hookswim field`'s default) or near the wall (_WALL), solved from that
                              * frame's state (hs_flow_of_state) on flow_resolution x
                              * flow_resolution / 2 points, translucent, viridis on a log scale over
                              * three decades below the first frame's largest speed (kept for the
                              * whole movie, so colours compare across frames), points inside the
                              * swimmer left out, a colour bar in abar/tau */
    int flow_resolution;     /* points along the plane; 0: 64 (across it: half as many) */
    hs_dynamics *flow_dynamics; /* with flow: the full BEM dynamics of the swimmer (hs_dynamics_create
                              * with the scene's hs_bem_opts: quadrature, wall), built once for the
                              * movie; borrowed, must outlive it (d may stay pose-only) */
} hs_movie_opts;

/* _WALL (with wall): the speed at HS_MOVIE_FLOW_WALL_HEIGHT above the wall, on the horizontal
 * plane there under the swimmer (flow_plane.h's horizontal window), drawn as the wall's colour */
enum { HS_MOVIE_FLOW_OFF = 0, HS_MOVIE_FLOW_PLANE = 1, HS_MOVIE_FLOW_WALL = 2 };
#define HS_MOVIE_FLOW_WALL_HEIGHT 0.05 /* abar */

typedef struct hs_movie hs_movie;

/* Creates the renderer (a GL context) and opens the movie.  d gives the swimmer and the
 * hook's pose (hs_dynamics_create_pose_only is enough); it is borrowed and must outlive
 * the movie.  Errors: HS_EINPUT (bad options; with t_end > 0 also more frames, stills or
 * drop-lines than the bounds, or a movie spanning less than one frame interval, the
 * message giving the numbers), those of hs_render_create and hs_video_open; nothing is
 * written before the options are checked.  Release with hs_movie_close. */
hs_status hs_movie_create(const hs_movie_opts *o, const hs_dynamics *d, hs_movie **out,
                          hs_error *err);

/* The next state (time not before the last one's): draws and writes every movie frame
 * and still whose time has come (at or before s->t).  On failure the movie stays
 * closable.  HS_EINPUT when an open stream (t_end = 0) would pass the bounds above.
 * Stopped by opts.cancel: returns HS_OK at once, hs_movie_cancelled(m) = 1, the frames
 * so far written, s not taken in (feeding it again, once *cancel is zero, goes on). */
hs_status hs_movie_feed(hs_movie *m, const hs_movie_sample *s, hs_error *err);

/* 1 when the last hs_movie_feed stopped early for opts.cancel, else 0. */
int hs_movie_cancelled(const hs_movie *m);

/* Flushes and closes the MP4 (NULL-safe).  keep: rename the .part file onto movie_path
 * (a movie of the frames so far, playable, also after an interruption); 0: remove it.
 * Frees m in every case; returns the first error of the flush, trailer or rename. */
hs_status hs_movie_close(hs_movie *m, int keep, hs_error *err);

/* Pixel coordinates (x right, y down) of world point p in the last frame or still drawn,
 * in its close-up of the junction when `inset`; 0 when nothing was drawn yet, there is
 * no close-up, or p is behind the camera.  For annotating a still (the figures). */
int hs_movie_project(const hs_movie *m, const double p[3], int inset, double px[2]);

/* Movie frames written so far; PNG stills written so far (the still_path one included). */
long hs_movie_frames(const hs_movie *m);
long hs_movie_stills(const hs_movie *m);

/* The drop-lines' upper ends kept so far (x^B at t = 0, drop_every, ... up to the last
 * state fed), 3 doubles each; *n their count. */
const double *hs_movie_drop_points(const hs_movie *m, int *n);

/* Movie frames a stream from time o->t_start to t_end makes (o->t_end > 0), or to t;
 * computed in double, LONG_MAX when more (0 without time_per_second). */
long hs_movie_frame_total(const hs_movie_opts *o, double t);

/* Seconds spent so far: building frames and drawing (pose included), RGBA -> yuv420p and
 * encoding (which run on the video's own thread: the time the drawing waited to hand
 * frames over, and the flush at close), writing PNGs. */
typedef struct hs_movie_times {
    double draw, encode, png;
    double flow_solve, flow_eval; /* within draw (render.flow): the BEM solve for the tractions and
                                   * the plane's points; frames with the flow: flow_frames; frames
                                   * drawn without it because a node touched the wall (the
                                   * collision; hs_flow_of_state's HS_EWALL): flow_skipped */
    long flow_frames, flow_skipped;
} hs_movie_times;
hs_movie_times hs_movie_timings(const hs_movie *m);

/* The encoder in use ("libx264", "mpeg4") or "" without a movie. */
const char *hs_movie_codec(const hs_movie *m);

#endif

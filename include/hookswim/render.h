/* render.h - draws one frame of the swimmer off screen into an RGBA8 buffer.
 *
 * The frame is described by plain data (hs_render_frame): no BEM mesh types, so that
 * any state (rigid or Kirchhoff hook, a time step or a saved trajectory) can fill it.
 * Drawn: the cell body (a prolate spheroid), the flagellum and the hook as smooth
 * tubes with hemispherical end caps, the path of x^B as a thin tube, the wall z = 0 as a
 * plane with an analytically anti-aliased grid (no moiré at grazing angles), the
 * swimmer's shadow on the wall (planar projection from the key light), vertical
 * drop-lines from given points to the wall, arrows along e^B and e^T, Blinn-Phong
 * lighting with a key and a fill light, and an overlay line of text (FreeType) with its
 * units.  The body carries two stripes along it, so that its turn shows; a close-up of
 * the junction (opts.inset), a scale bar (opts.scale_bar) and a fading path (opts.trail)
 * are on by default.
 * OpenGL 3.3 core into a 4x multisampled framebuffer object resolved with
 * glBlitFramebuffer.  World units are abar; the wall is the plane z = 0, fluid z > 0.
 *
 * Shaders: the GLSL files of shaders/ are embedded at build time; with
 * opts.shader_dir, or the environment variable HOOKSWIM_SHADER_DIR, they are read
 * from that directory instead at hs_render_create (for editing without rebuilding).
 */
#ifndef HOOKSWIM_RENDER_H
#define HOOKSWIM_RENDER_H

#include "hookswim/error.h"
#include "hookswim/gl_context.h"

#include <stdint.h>

/* One frame, world coordinates (abar).  Pointers are borrowed for the call only. */
typedef struct hs_render_frame {
    double body_centre[3]; /* centre of the spheroid */
    double body_a, body_b; /* semi-axes: a along the body axis, b across */
    double body_R[9];      /* orientation, row-major, world = R body: column 0 is the
                            * body axis e^B, columns 1, 2 the two transverse axes */
    const double *flag;    /* flagellum centreline, n_flag points (3 doubles each) */
    int n_flag;
    double flag_radius;
    const double *hook;    /* hook centreline, may be empty (n_hook = 0) */
    int n_hook;
    double hook_radius;
    const double *path;    /* path of x^B so far, may be empty; drawn with style.path_radius */
    int n_path;
    const double *drops;   /* points (e.g. of the path at regular times) from which a
                            * vertical drop-line goes down to the wall; may be empty */
    int n_drops;
    int wall;              /* non-zero: draw the wall z = 0 and the shadow on it */
    /* arrows from axes_origin (x^B) along the body axis e^B and the flagellum's axis e^T,
     * both unit vectors, axis_length long (abar); axis_length 0: no arrows */
    double axes_origin[3], axis_body[3], axis_tail[3];
    double axis_length;
    /* overlay values; NAN hides one */
    double time;           /* tau-bar */
    double hook_stiffness; /* k^H */
    double psi;            /* rad: the angle psi of the paper */
    double height;         /* h, abar: height above the wall */
    double abar_um;        /* micrometres per abar, for the scale bar; 0: abar only */
    /* a translucent plane coloured by a scalar (the flow speed of render.flow): flow_nx x
     * flow_ny grid points (>= 2 each; 3 doubles each, i fastest) and their values; a NAN
     * value is transparent (the cells about it fade out towards it).  Viridis from flow_lo to
     * flow_hi (log10 of both with flow_log; values outside clamped), opacity flow_alpha
     * (0: 0.8), unlit; a colour bar at the bottom right labelled flow_label (NULL: none).
     * flow_nx = 0: no plane.  Drawn in the main view, not in the close-up. */
    const double *flow_pts, *flow_value;
    int flow_nx, flow_ny;
    double flow_lo, flow_hi, flow_alpha;
    int flow_log;
    const char *flow_label;
} hs_render_frame;

typedef enum hs_camera_mode {
    HS_CAMERA_FOLLOW = 0, /* looks at the swimmer from (azimuth, elevation), fitted to it */
    HS_CAMERA_FIXED,      /* eye, target and up as given */
    HS_CAMERA_TOP,        /* looks down on the wall at the swimmer, +y up in the image */
    HS_CAMERA_ORBIT       /* like follow, the azimuth turning with time */
} hs_camera_mode;

typedef struct hs_camera {
    hs_camera_mode mode;
    double eye[3], target[3], up[3]; /* fixed: abar; up 0: +z */
    double fov;                      /* vertical field of view, degrees; 0: 30 */
    double distance;                 /* follow/orbit/top: eye to target, abar; 0: fitted */
    double azimuth;                  /* follow/orbit: degrees about +z from +x */
    double elevation;                /* follow/orbit: degrees above the wall plane */
    double orbit_rate;               /* orbit: degrees of azimuth per tau-bar */
} hs_camera;

/* Colours are sRGB, components 0..1. */
typedef struct hs_render_style {
    float background[3], body[3], flagellum[3], hook[3], path[3], drop[3], wall[3], grid[3], text[3];
    float body_mark[3];   /* the two stripes along the body that show it turning about its axis */
    float axis_body[3], axis_tail[3]; /* the arrows e^B and e^T */
    double grid_spacing;  /* abar between minor grid lines (major: every 5th); 0: 1 */
    double path_radius;   /* abar; 0: 0.04 (drop-lines: half of it) */
    double shadow_alpha;  /* opacity of the shadow, 0..1 */
} hs_render_style;

typedef struct hs_render_opts {
    int width, height;      /* pixels */
    int samples;            /* multisampling: 1 (none) or 4; 0: 4 */
    hs_gl_backend gl;       /* context back end */
    const char *shader_dir; /* NULL: $HOOKSWIM_SHADER_DIR if set, else embedded */
    const char *font;       /* TrueType file; NULL: DejaVuSans; "": no overlay */
    int font_px;            /* text height in pixels; 0: height / 28 */
    int tube_sides;         /* facets round the flagellum and hook (half round the path); 0: 16 */
    int inset;              /* 1: a close-up of the body-hook junction in the top-right corner, framed
                             * and labelled with its magnification (the hook is ~1 % of the frame) */
    int scale_bar;          /* 1: a scale bar at the bottom left (in the close-up too), its length in
                             * abar (and um with frame.abar_um) at the camera's target, and the grid's
                             * spacing above a wall */
    int trail;              /* 1: the path fades from x^B back (opacity 0.75 to 0.15 by length),
                             * translucent, so that it does not read as part of the swimmer; 0: opaque */
    int no_cull;            /* 1: draw every triangle; 0: leave out the faces of the body and the tubes
                             * that lie behind their own silhouette, which the depth test would reject
                             * (the pixels are the same; a view whose eye is inside the body, or so
                             * near a surface that the near plane may cut it open, draws all anyway) */
    hs_render_style style;
    hs_camera camera;
} hs_render_opts;
#define HS_RENDER_HAS_CULL 1 /* hs_render_opts.no_cull exists (for tests/bench/bench_render.c) */

/* Defaults: 4x MSAA, auto back end, follow camera from azimuth -65, elevation 22
 * degrees, the house colours, the close-up, the scale bar and the fading path. */
hs_render_opts hs_render_opts_default(int width, int height);

typedef struct hs_render hs_render;

/* Creates the context and GL objects, compiles the shaders.  Errors: HS_EINPUT for bad
 * options, HS_EIO for an unreadable shader file or font, HS_EFAIL for a GL failure,
 * including shader compile and link logs ("shader wall.frag (embedded): compile
 * failed: 0:12(3): error: ...").  Free with hs_render_free. */
hs_status hs_render_create(const hs_render_opts *opts, hs_render **out, hs_error *err);
void hs_render_free(hs_render *r); /* NULL-safe */

/* Draws f into rgba (width x height x 4 bytes, rows top to bottom, alpha 255).  cam:
 * NULL for opts.camera.  Errors: HS_EINPUT for a bad frame, HS_EFAIL for a GL error. */
hs_status hs_render_draw(hs_render *r, const hs_render_frame *f, const hs_camera *cam, uint8_t *rgba,
                         hs_error *err);

/* The eye, target and up vector the camera gives for frame f. */
void hs_render_camera_resolve(const hs_camera *cam, const hs_render_frame *f, double eye[3],
                              double target[3], double up[3]);

/* Pixel coordinates (x right, y down from the top-left corner) of world point p as
 * hs_render_draw(r, f, cam, ...) shows it; returns 0 when p is behind the camera. */
int hs_render_project(const hs_render *r, const hs_render_frame *f, const hs_camera *cam,
                      const double p[3], double px[2]);

/* The same in the close-up of the junction (opts.inset) as hs_render_draw draws it;
 * returns 0 when the frame has no close-up or p is behind its camera. */
int hs_render_project_inset(const hs_render *r, const hs_render_frame *f, const hs_camera *cam,
                            const double p[3], double px[2]);

/* Where the last hs_render_draw spent its time, seconds: building the geometry on the
 * CPU, drawing (submission until the GPU, here llvmpipe, has finished, glFinish), the
 * multisample resolve, and glReadPixels with the row flip and the overlay text. */
typedef struct hs_render_times {
    double geometry, draw, resolve, readback;
} hs_render_times;
hs_render_times hs_render_last_times(const hs_render *r);

/* Viridis (matplotlib's, at five stops, linear between them) at s in [0, 1] (clamped):
 * sRGB 0..1, dark blue at 0, yellow at 1. */
void hs_render_viridis(double s, float rgb[3]);

/* The GL context (its back end and renderer strings). */
const hs_gl_context *hs_render_context(const hs_render *r);

#endif

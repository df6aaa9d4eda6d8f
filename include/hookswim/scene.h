/* scene.h - scene files: INI keys, the shape presets, validation, the resolved scene.
 *
 * A scene is read from an INI file (or is the built-in default) and then from
 * command-line overrides "section.key=value".  `swimmer.shape` applies a Table I preset
 * first, wherever it stands; every other key then overrides it.  Unknown keys, values
 * that do not parse, values out of range and keys given twice in one file are errors
 * naming the file, the line and the key; reading stops at the first.  A file larger
 * than 1 MiB, a line longer than 198 characters (comments too), a NUL byte, a key name
 * of 128 characters or more and a value of 256 or more are refused, never cut.  Every
 * key, its unit and its default are in one table (scene.c), printed by
 * hs_scene_write_keys and by `hookswim keys`.
 */
#ifndef HOOKSWIM_SCENE_H
#define HOOKSWIM_SCENE_H

#include "hookswim/error.h"
#include "hookswim/layer.h"
#include "hookswim/swimmer.h"

#include <stdio.h>

/* How a run's hook starts. */
typedef enum hs_initial_hook {
    HS_INITIAL_STRAIGHT = 0, /* straight, at rest (see scenes/KEYS.md) */
    HS_INITIAL_STEADY,       /* at its steady state */
    HS_INITIAL_GIVEN         /* initial.force and initial.moment */
} hs_initial_hook;

typedef struct hs_scene {
    char shape;                /* 'A' or 'B', the Table I preset */
    hs_swimmer_params swimmer; /* body, hook, flagellum, mesh */
    hs_layer_opts quad;        /* BEM quadrature */
    struct {
        double duration;       /* tau-bar */
        double dt;             /* tau-bar */
        int scheme;            /* hs_scheme */
        int geometry;          /* hs_geometry */
        int adaptive;          /* 0/1: error-controlled steps */
        double rtol, atol;     /* their tolerance */
        double dt_max;         /* their longest step, tau-bar (0: none) */
        int ramp;              /* fixed steps: the first dt as ramp + 1 steps (stepper.h) */
        int wall_image;        /* hs_wall_image */
    } time;
    struct {
        int method;            /* hs_solver */
    } solver;
    struct {
        int hook;              /* hs_initial_hook */
        double force[3];       /* n^B in the hook frame, tau^M/abar */
        double moment[2];      /* m_1^B, m_2^B, tau^M (m_3^B = -tau^M) */
        double position[3];    /* x^B, abar (with a wall its z is initial.height) */
        double height;         /* x^B above the wall, abar */
        double angle;          /* e^B above the wall plane, degrees */
        double azimuth;        /* e^B's projection on the wall from the x axis, degrees */
        double roll;           /* e^perp turned about e^B from level, degrees */
        double phase;          /* phi^H, the flagellum's turn relative to the body, rad */
    } initial;
    struct {
        int enabled;           /* 0/1: no-slip wall z = 0, fluid above */
    } wall;
    struct {                   /* how a run ends and survives interruption */
        double checkpoint_every; /* seconds of wall time between checkpoints; 0: none */
        double collide_gap;    /* collided when the gap falls below, abar */
        double escape_height;  /* escaped when x^B rises above, abar */
        int settle_windows;    /* accumulating when this many periods agree */
        double settle_h;       /* ... within this in h, abar */
        double settle_psi;     /* ... and this in psi, rad */
        double settle_after;   /* no accumulating verdict before, tau-bar */
        double settle_span;    /* the agreeing periods must span at least this, tau-bar */
    } run;
    struct {                   /* the movie and stills (src/movie; the core ignores them) */
        int movie;             /* 0/1: hookswim run writes DIR/movie.mp4 while it runs */
        int width, height;     /* pixels, both even (yuv420p) */
        int fps;               /* movie frames per second */
        double time_per_second;/* tau-bar of simulated time per second of movie */
        int camera;            /* hs_camera_mode: follow, fixed, top, orbit */
        int gl;                /* hs_gl_backend: auto, osmesa, egl */
        double png_every;      /* tau-bar between PNG stills in DIR/frames/; 0: none */
        int path;              /* 0/1: draw the path of x^B */
        int overlay;           /* 0/1: the line of text (t, k^H, psi) */
        int axes;              /* 0/1: arrows along e^B and e^T */
        int trail, inset, scale_bar; /* 0/1: the fading path, the close-up, the scale bar */
        double abar_um;        /* micrometres per abar (scale bar); 0: unknown */
        double drop_every;     /* tau-bar between drop-lines to the wall; 0: none */
        int flow;              /* movie.h's HS_MOVIE_FLOW_*: off, plane */
        int flow_resolution;   /* the flow plane's points along the swimmer (half as many up) */
        /* sRGB colours, components 0..1; the defaults are the renderer's */
        double color_background[3], color_body[3], color_flagellum[3], color_hook[3];
        double color_path[3], color_wall[3], color_text[3];
    } render;
    char source[512];          /* file the scene came from, or "(built-in default)" */
} hs_scene;

/* Most "section.key=value" overrides a load takes. */
enum { HS_SCENE_MAX_SETS = 256 };

/* The built-in default scene (shape A). */
void hs_scene_default(hs_scene *sc);

/* Loads path (NULL: the built-in default), then applies the n_sets overrides
 * "section.key=value".  On failure *sc is unspecified and err names what is wrong. */
hs_status hs_scene_load(hs_scene *sc, const char *path, const char *const *sets, int n_sets,
                        hs_error *err);

/* Writes the fully resolved scene as an INI file that hs_scene_load reads back to the
 * same scene. */
int hs_scene_write(const hs_scene *sc, FILE *f);

/* 1 when name ("section.key") is a scene key, else 0. */
int hs_scene_has_key(const char *name);

/* For a name that is not a key: the key a user most likely meant, or NULL.  A key within
 * a few edits of name (insertions, deletions, substitutions, swaps of neighbours: at most
 * 1 for names up to 8 characters, 2 up to 16, 3 beyond), the nearest, the first of
 * equals; failing that, the one key of another section with the same name after the dot
 * (hook.height: initial.height). */
const char *hs_scene_suggest_key(const char *name);

/* " (did you mean 'KEY'? `hookswim keys` lists them all)", or without the question when
 * there is no suggestion: the tail of every unknown-key message. */
const char *hs_scene_unknown_key_hint(const char *name, char *buf, size_t n);

/* The keys, in the table's order: their count, and the name of key i (NULL outside). */
int hs_scene_key_count(void);
const char *hs_scene_key_name(int i);

/* The value of key name in sc as hs_scene_write writes it (reads back exactly) into buf
 * (n bytes; 96 hold any value); 0, or -1 for an unknown key. */
int hs_scene_value(const hs_scene *sc, const char *name, char *buf, size_t n);

/* Writes the table of every key (Markdown): key, values, unit, default, meaning. */
int hs_scene_write_keys(FILE *f);

#endif

/* scene.c - scene files: the key table, parsing with inih, validation, writing. */
#include "hookswim/scene.h"

#include "hookswim/ini.h"
#include "hookswim/stepper.h"

#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

typedef enum { K_DOUBLE, K_INT, K_BOOL, K_ENUM, K_VEC2, K_VEC3 } key_type;

typedef struct key {
    const char *name;   /* section.key */
    key_type type;
    size_t off;         /* offset in hs_scene */
    double lo, hi;      /* allowed range */
    int lo_open;        /* lo excluded */
    const char *values; /* K_ENUM: names separated by '|', in enum order */
    const char *unit;
    const char *doc;
} key;

#define SW(f) (offsetof(hs_scene, swimmer) + offsetof(hs_swimmer_params, f))
#define QD(f) (offsetof(hs_scene, quad) + offsetof(hs_layer_opts, f))
#define RD(f) (offsetof(hs_scene, render.f))

/* The one table of scene keys.  Ranges here are the per-key checks; checks that join
 * several keys (the tube against the body, pitch against radius) are the swimmer's. */
static const key keys[] = {
    {"swimmer.shape", K_ENUM, offsetof(hs_scene, shape), 0, 0, 0, "A|B", "-",
     "Table I preset of body, hook and flagellum; the keys below override it"},
    {"body.aspect", K_DOUBLE, SW(body_aspect), 1, 20, 0, NULL, "-",
     "length/width of the prolate spheroidal cell body (volume 4 pi/3 abar^3)"},
    {"hook.model", K_ENUM, SW(hook_model), 0, 0, 0, "kirchhoff|rigid", "-",
     "kirchhoff: elastic hook (Simulator core II); rigid: the rigid curved hook of Shum et "
     "al. 2010, flagellum amplitude grown by the envelope E(z)"},
    {"hook.length", K_DOUBLE, SW(hook_length), 0, 10, 1, NULL, "abar",
     "hook length L^H; in the rigid model the gap from the body's pole to the flagellum"},
    {"hook.stiffness", K_DOUBLE, SW(hook_stiffness), 0, 1e6, 1, NULL, "-",
     "relative hook stiffness k^H = EI/(tau^M L^H)"},
    {"hook.gamma", K_DOUBLE, SW(hook_gamma), 0, 1e6, 1, NULL, "-",
     "twist-to-bend stiffness ratio Gamma = GJ/EI"},
    {"flagellum.length", K_DOUBLE, SW(flag_length), 0, 200, 1, NULL, "abar",
     "length of the flagellum's centreline, measured as flagellum.length_measure says"},
    {"flagellum.length_measure", K_ENUM, SW(flag_length_measure), 0, 0, 0, "axial|contour", "-",
     "whether flagellum.length is along the helix axis or along the centreline"},
    {"flagellum.radius", K_DOUBLE, SW(flag_radius), 0, 1, 1, NULL, "abar",
     "radius of the flagellum tube (closed by hemispherical caps)"},
    {"flagellum.pitch", K_DOUBLE, SW(flag_pitch), 0, 100, 1, NULL, "abar", "helix pitch"},
    {"flagellum.amplitude", K_DOUBLE, SW(flag_amplitude), 0, 10, 0, NULL, "abar",
     "helix amplitude (radius of the helix)"},
    {"flagellum.handedness", K_INT, SW(flag_hand), -1, 1, 0, NULL, "-",
     "-1 left-handed (swims body first with the paper's motor sign), +1 right-handed"},
    {"flagellum.phase", K_DOUBLE, SW(flag_phase), -1e3, 1e3, 0, NULL, "rad",
     "turn of the helix about its own axis"},
    {"flagellum.envelope_k", K_DOUBLE, SW(envelope_k), 0, 1e3, 0, NULL, "1/abar",
     "k_E of the rigid-hook envelope E(z) = 1 - exp(-k_E^2 z^2); 0 means 2 pi/pitch"},
    {"mesh.nodes", K_INT, SW(mesh_nodes), 100, 8000, 0, NULL, "-",
     "target total number of BEM nodes, body and flagellum"},
    {"mesh.body_fraction", K_DOUBLE, SW(mesh_body_fraction), 0.05, 0.95, 1, NULL, "-",
     "share of the nodes given to the cell body"},
    {"mesh.around", K_INT, SW(mesh_around), 0, 32, 0, NULL, "-",
     "elements round the flagellum tube (0: 3 sqrt(nodes/550), at least 3)"},
    {"quadrature.eta_far", K_DOUBLE, QD(eta_far), 0.5, 100, 0, NULL, "-",
     "7-point rule beyond this many element sizes"},
    {"quadrature.eta_near", K_DOUBLE, QD(eta_near), 0.2, 100, 0, NULL, "-",
     "16-point rule beyond this many sizes; nearer pieces are subdivided"},
    {"quadrature.duffy_points", K_INT, QD(n_duffy), 2, 64, 0, NULL, "-",
     "Gauss points per direction on the singular (Duffy) pieces"},
    {"quadrature.max_aspect", K_DOUBLE, QD(max_aspect), 1.2, 100, 0, NULL, "-",
     "singular pieces are bisected until (longest side)/(height) is at most this"},
    {"quadrature.max_depth", K_INT, QD(max_depth), 1, 60, 0, NULL, "-",
     "bound on recursive subdivision"},
    {"time.duration", K_DOUBLE, offsetof(hs_scene, time.duration), 0, 1e6, 1, NULL, "tau",
     "length of a run"},
    {"time.dt", K_DOUBLE, offsetof(hs_scene, time.dt), 0, 10, 1, NULL, "tau",
     "time step (cut where Newton needs it, then grown back)"},
    {"time.scheme", K_ENUM, offsetof(hs_scene, time.scheme), 0, 0, 0, "bdf2|paper|euler|bdf3", "-",
     "how the state advances: bdf2 (second order, L-stable, the trapezoidal rule for the pose), "
     "bdf3 (fixed steps: third order, BDF3 for the hook and Adams-Moulton 3 for the pose; near the "
     "wall 5 to 10 times closer to the converged path than bdf2 at 300 nodes over 1 tau, at 548 "
     "nodes over 3 tau closer in psi but not in h: a check of a result's time error), paper "
     "(backward Euler for n^B, trapezoidal for m^B, as Sec. II F: first order) or euler (backward "
     "Euler for all of the hook: first order, L-stable, strongly damping; a check of the "
     "integrator's share)"},
    {"time.geometry", K_ENUM, offsetof(hs_scene, time.geometry), 0, 0, 0, "corrected|predicted|implicit", "-",
     "where a step of the elastic hook places the flagellum (the rates depend on it): corrected "
     "(at the extrapolated hook state while Newton solves the rod, then again at Newton's answer "
     "until that settles, typically 2 placings a step: the implicit answer to Newton's tolerance "
     "at about a third of the cost), predicted (the first placing only: faster, several times the "
     "time-stepping error) or implicit (at every Newton iterate: the full system each time; runs "
     "made before this key existed used it, and --resume keeps it for them)"},
    {"time.ramp", K_INT, offsetof(hs_scene, time.ramp), 0, HS_STEPPER_MAX_RAMP, 0, NULL, "-",
     "fixed steps: start with steps of time.dt/2^ramp and double them after every 8 (16 of the "
     "first), reaching time.dt at t = 8 dt, so that the first relaxation of a hook started out of "
     "its balance (a free hook placed at a wall) is resolved; 10 takes 88 steps for the first 8 dt "
     "(near the wall, k^H = 1: 13-22 % closer to the converged path over 3 tau); 0: steps of dt "
     "from the start"},
    {"time.wall_image", K_ENUM, offsetof(hs_scene, time.wall_image), 0, 0, 0, "step|placing", "-",
     "above a wall, where a step of the elastic hook takes Blake's image part: step (once, at the "
     "pose predicted for the step's end, every placing and Newton iterate using it) or placing "
     "(assembled again at every placing of the geometry for that placing's own corrected pose: a "
     "check of what holding it costs, about 1.7 times the time)"},
    {"time.adaptive", K_BOOL, offsetof(hs_scene, time.adaptive), 0, 1, 0, NULL, "-",
     "1: error-controlled steps (time.scheme = bdf2): each step's local error (the hook, x^B, "
     "e^B, e^perp and the motor phase) is estimated, the step rejected when it exceeds "
     "time.rtol + time.atol, and the next step chosen from it; time.dt is the first step tried.  "
     "0: fixed steps of time.dt"},
    {"time.rtol", K_DOUBLE, offsetof(hs_scene, time.rtol), 0, 1, 0, NULL, "-",
     "adaptive steps: the largest local error a step may make, each component measured in its "
     "natural size: x^B in abar, the unit vectors e^B, e^perp and the phase in rad, the hook's "
     "loads over their scale; near the wall keep it at 1e-4 or below (1e-3 let a 3 tau run drift "
     "by 2e-2 in h)"},
    {"time.atol", K_DOUBLE, offsetof(hs_scene, time.atol), 0, 1, 0, NULL, "-",
     "adaptive steps: an absolute floor added to time.rtol, in the same units"},
    {"time.dt_max", K_DOUBLE, offsetof(hs_scene, time.dt_max), 0, 10, 0, NULL, "tau",
     "adaptive steps: the longest step (0: no bound but the error's)"},
    {"solver.method", K_ENUM, offsetof(hs_scene, solver.method), 0, 0, 0, "direct|gmres", "-",
     "the linear solve of each placing of the elastic hook's geometry: direct (an LU "
     "factorisation of the single-layer matrix every time) or gmres (a step's first placing "
     "factorised, its later ones by GMRES preconditioned with those factors: the same rates to "
     "2e-11 to 9e-11, 1.5 times faster near the wall)"},
    {"initial.hook", K_ENUM, offsetof(hs_scene, initial.hook), 0, 0, 0, "straight|steady|given", "-",
     "the hook at t = 0: straight and at rest (n = 0, m = -tau^M d3, and a bend m_1 = 1e-3 tau^M: "
     "the exactly straight inextensible rod leaves its axial force undetermined), at its steady "
     "state, or initial.force and initial.moment"},
    {"initial.force", K_VEC3, offsetof(hs_scene, initial.force), -1e3, 1e3, 0, NULL, "tau^M/abar",
     "n^B in the hook's frame d_i^B at t = 0 (initial.hook = given): three numbers"},
    {"initial.moment", K_VEC2, offsetof(hs_scene, initial.moment), -1e3, 1e3, 0, NULL, "tau^M",
     "m_1^B, m_2^B at t = 0 (initial.hook = given); m_3^B = -tau^M always"},
    {"initial.position", K_VEC3, offsetof(hs_scene, initial.position), -1e6, 1e6, 0, NULL, "abar",
     "x^B at t = 0: three numbers (with wall.enabled, z is replaced by initial.height)"},
    {"initial.height", K_DOUBLE, offsetof(hs_scene, initial.height), 0, 1e6, 1, NULL, "abar",
     "with wall.enabled: height of x^B above the wall at t = 0"},
    {"initial.angle", K_DOUBLE, offsetof(hs_scene, initial.angle), -90, 90, 0, NULL, "degrees",
     "angle of the body axis e^B (body towards flagellum) above the wall plane at t = 0; the "
     "cell swims body first, so a positive angle heads it towards the wall"},
    {"initial.azimuth", K_DOUBLE, offsetof(hs_scene, initial.azimuth), -360, 360, 0, NULL, "degrees",
     "direction of e^B's projection on the wall plane, from the x axis towards y"},
    {"initial.roll", K_DOUBLE, offsetof(hs_scene, initial.roll), -360, 360, 0, NULL, "degrees",
     "turn of the body about its axis e^B at t = 0: e^perp from level (parallel to the wall) "
     "towards e^B x e^perp"},
    {"initial.phase", K_DOUBLE, offsetof(hs_scene, initial.phase), -1e6, 1e6, 0, NULL, "rad",
     "phi^H at t = 0: the flagellum's turn about the hook's far end relative to the body (a "
     "study's continued point starts from its neighbour's)"},
    {"wall.enabled", K_BOOL, offsetof(hs_scene, wall.enabled), 0, 1, 0, NULL, "-",
     "a no-slip plane wall z = 0 below the swimmer (Blake's tensor)"},
    {"run.checkpoint_every", K_DOUBLE, offsetof(hs_scene, run.checkpoint_every), 0, 1e7, 0, NULL, "s",
     "wall-clock seconds between checkpoints DIR/checkpoint (and one when SIGINT or SIGTERM "
     "stops the run); 0: only at the end and on a signal"},
    {"run.collide_gap", K_DOUBLE, offsetof(hs_scene, run.collide_gap), 0, 10, 1, NULL, "abar",
     "with a wall: the run ends as collided when the gap between swimmer and wall falls below"},
    {"run.escape_height", K_DOUBLE, offsetof(hs_scene, run.escape_height), 0, 1e6, 1, NULL, "abar",
     "with a wall: the run ends as escaped when x^B rises above this height"},
    {"run.settle_windows", K_INT, offsetof(hs_scene, run.settle_windows), 3, 128, 0, NULL, "-",
     "with a wall: accumulating when this many consecutive periods (turns of the flagellum "
     "in the lab frame) agree in h and psi"},
    {"run.settle_h", K_DOUBLE, offsetof(hs_scene, run.settle_h), 0, 10, 1, NULL, "abar",
     "tolerance on h (min, max, mean per period, and the drift) for accumulating"},
    {"run.settle_psi", K_DOUBLE, offsetof(hs_scene, run.settle_psi), 0, 10, 1, NULL, "rad",
     "tolerance on psi (min and max per period) for accumulating"},
    {"run.settle_span", K_DOUBLE, offsetof(hs_scene, run.settle_span), 0, 1e6, 0, NULL, "tau",
     "the run.settle_windows agreeing periods must span at least this time (a period is one "
     "turn of the flagellum: 0.16 tau for shape A, 0.064 for shape B)"},
    {"run.settle_after", K_DOUBLE, offsetof(hs_scene, run.settle_after), 0, 1e6, 0, NULL, "tau",
     "no accumulating verdict before this time"},
    {"render.movie", K_BOOL, RD(movie), 0, 1, 0, NULL, "-",
     "hookswim run also writes DIR/movie.mp4 while it runs (H.264, or mpeg4 without libx264)"},
    {"render.width", K_INT, RD(width), 16, 7680, 0, NULL, "pixels", "frame width (even)"},
    {"render.height", K_INT, RD(height), 16, 4320, 0, NULL, "pixels", "frame height (even)"},
    {"render.fps", K_INT, RD(fps), 1, 240, 0, NULL, "1/s", "movie frames per second"},
    {"render.time_per_second", K_DOUBLE, RD(time_per_second), 0, 1e6, 1, NULL, "tau",
     "simulated time per second of movie; frames are at even times tau/fps apart, the state "
     "interpolated between solver steps; a movie of more than 10^6 frames, or spanning less than one "
     "frame, is refused"},
    {"render.camera", K_ENUM, RD(camera), 0, 0, 0, "follow|fixed|top|orbit", "-",
     "follow: keeps the swimmer in view; fixed: the follow view of the first frame, kept; top: "
     "looking down the z axis; orbit: follow, the view turning about the vertical 30 degrees per second of movie"},
    {"render.gl", K_ENUM, RD(gl), 0, 0, 0, "auto|osmesa|egl", "-",
     "off-screen OpenGL back end (auto: OSMesa, then EGL surfaceless)"},
    {"render.png_every", K_DOUBLE, RD(png_every), 0, 1e6, 0, NULL, "tau",
     "time between PNG stills DIR/frames/still_NNNNN.png (at t = N png_every; at most 10^5 of "
     "them); 0: none"},
    {"render.path", K_BOOL, RD(path), 0, 1, 0, NULL, "-", "draw the path of x^B so far"},
    {"render.trail", K_BOOL, RD(trail), 0, 1, 0, NULL, "-",
     "1: the path fades from x^B back (opacity 0.75 to 0.15 along its length) and is drawn "
     "translucent, so that it does not read as part of the swimmer; 0: opaque"},
    {"render.inset", K_BOOL, RD(inset), 0, 1, 0, NULL, "-",
     "a close-up of the body-hook junction in the top-right corner, framed and labelled with its "
     "magnification (at 1280x720 the hook itself is about 10 pixels long)"},
    {"render.scale_bar", K_BOOL, RD(scale_bar), 0, 1, 0, NULL, "-",
     "a scale bar at the bottom left (and in the close-up): its length in abar (and in um with "
     "render.abar_um) at the swimmer's distance, and the wall grid's spacing"},
    {"render.abar_um", K_DOUBLE, RD(abar_um), 0, 1e3, 0, NULL, "um",
     "the length of abar in micrometres, for the scale bar (e.g. 1 for a cell of volume 4/3 pi "
     "um^3); 0: abar only"},
    {"render.overlay", K_BOOL, RD(overlay), 0, 1, 0, NULL, "-",
     "draw the line of text: t, k^H, psi"},
    {"render.axes", K_BOOL, RD(axes), 0, 1, 0, NULL, "-",
     "draw arrows from x^B along the body axis e^B and the flagellum's axis e^T"},
    {"render.drop_every", K_DOUBLE, RD(drop_every), 0, 1e6, 0, NULL, "tau",
     "with a wall: vertical drop-lines from the path of x^B to the wall at t = 0, T, 2T, ... "
     "(as in Fig. 10); 0: none"},
    {"render.flow", K_ENUM, RD(flow), 0, 0, 0, "off|plane|wall", "-",
     "plane: each frame shows the flow speed |u| (abar/tau) on the swimmer's symmetry plane (as hookswim "
     "field --plane symmetry), translucent, viridis on a log scale over three decades below the first "
     "frame's largest speed, with a colour bar; wall (with wall.enabled): the speed 0.05 abar above the "
     "wall as the wall's colour under the swimmer (field --plane horizontal --height 0.05); one BEM solve "
     "and the plane's points a frame (see src/render/README.md for the cost)"},
    {"render.flow_resolution", K_INT, RD(flow_resolution), 4, 1024, 0, NULL, "points",
     "with render.flow = plane: points of the plane along the swimmer (half as many up); the cost of a "
     "frame grows with their number"},
    {"render.color_background", K_VEC3, RD(color_background), 0, 1, 0, NULL, "sRGB",
     "background colour: three numbers, red, green, blue"},
    {"render.color_body", K_VEC3, RD(color_body), 0, 1, 0, NULL, "sRGB", "cell body colour"},
    {"render.color_flagellum", K_VEC3, RD(color_flagellum), 0, 1, 0, NULL, "sRGB", "flagellum colour"},
    {"render.color_hook", K_VEC3, RD(color_hook), 0, 1, 0, NULL, "sRGB", "hook colour"},
    {"render.color_path", K_VEC3, RD(color_path), 0, 1, 0, NULL, "sRGB", "colour of the path of x^B"},
    {"render.color_wall", K_VEC3, RD(color_wall), 0, 1, 0, NULL, "sRGB", "wall colour (the grid is drawn darker)"},
    {"render.color_text", K_VEC3, RD(color_text), 0, 1, 0, NULL, "sRGB", "overlay text colour"},
};
#define N_KEYS ((int)(sizeof keys / sizeof keys[0]))

/* Frame sizes must be even (yuv420p movies). */
static int must_be_even(const key *k) { return k->off == RD(width) || k->off == RD(height); }

static const key *find_key(const char *name)
{
    for (int i = 0; i < N_KEYS; i++)
        if (!strcmp(keys[i].name, name)) return &keys[i];
    return NULL;
}

void hs_scene_default(hs_scene *sc)
{
    memset(sc, 0, sizeof *sc);
    sc->shape = 'A';
    hs_swimmer_params_preset(&sc->swimmer, 'A');
    sc->quad = hs_layer_opts_default();
    sc->time.duration = 2.0;
    sc->time.dt = 0.01;
    sc->time.rtol = 1e-4;
    sc->time.atol = 0;
    sc->time.dt_max = 0.05;
    sc->time.ramp = 0;
    sc->solver.method = 1; /* gmres (hs_solver) */
    sc->initial.hook = HS_INITIAL_STRAIGHT;
    sc->initial.height = 2.0;
    sc->initial.angle = 0;
    sc->initial.azimuth = 0;
    sc->wall.enabled = 0;
    sc->run.checkpoint_every = 300;
    sc->run.collide_gap = 0.01;
    sc->run.escape_height = 6.0;
    sc->run.settle_windows = 100;
    sc->run.settle_h = 2e-3;
    sc->run.settle_psi = 2e-3;
    sc->run.settle_after = 0;
    sc->run.settle_span = 10;
    sc->render.movie = 0;
    sc->render.width = 1280;
    sc->render.height = 720;
    sc->render.fps = 30;
    sc->render.time_per_second = 0.5;
    sc->render.camera = 0; /* follow */
    sc->render.gl = 0;     /* auto */
    sc->render.png_every = 0;
    sc->render.path = 1;
    sc->render.overlay = 1;
    sc->render.axes = 0;
    sc->render.trail = 1;
    sc->render.inset = 1;
    sc->render.scale_bar = 1;
    sc->render.abar_um = 0;
    sc->render.drop_every = 0;
    sc->render.flow = 0;
    sc->render.flow_resolution = 64;
    /* the renderer's house colours (hs_render_opts_default; test_movie checks they agree) */
    static const double colors[7][3] = {{0.72, 0.78, 0.85}, {0.90, 0.56, 0.26}, {0.16, 0.42, 0.82},
                                        {0.82, 0.18, 0.30}, {0.20, 0.58, 0.32}, {0.88, 0.89, 0.90},
                                        {0.08, 0.10, 0.14}};
    double *dst[7] = {sc->render.color_background, sc->render.color_body, sc->render.color_flagellum,
                      sc->render.color_hook, sc->render.color_path, sc->render.color_wall,
                      sc->render.color_text};
    for (int i = 0; i < 7; i++) memcpy(dst[i], colors[i], sizeof colors[i]);
    snprintf(sc->source, sizeof sc->source, "(built-in default)");
}

/* ---- reading ---------------------------------------------------------------------- */

/* A key name or a value this long is refused (never cut). */
enum { MAX_NAME = 128, MAX_VALUE = 256 };

typedef struct entry {
    char name[MAX_NAME];
    char value[MAX_VALUE];
    char where[600]; /* "file:line" or "--set" */
    int from_file;
} entry;

typedef struct reader {
    entry *e;
    int n, cap;
    int seen[sizeof keys / sizeof keys[0]]; /* per key: 1 + its entry's index, 0 if not in the file */
    const char *path;
} reader;

int hs_scene_has_key(const char *name) { return find_key(name) != NULL; }

/* The optimal string alignment distance of a and b (Damerau-Levenshtein without
 * overlapping edits), computed only up to cap + 1. */
static int edit_distance(const char *a, const char *b, int cap)
{
    enum { L = MAX_NAME };
    const int na = (int)strlen(a), nb = (int)strlen(b);
    if (na >= L || nb >= L || abs(na - nb) > cap) return cap + 1;
    static _Thread_local int d[L + 1][L + 1];
    for (int i = 0; i <= na; i++) d[i][0] = i;
    for (int j = 0; j <= nb; j++) d[0][j] = j;
    for (int i = 1; i <= na; i++)
        for (int j = 1; j <= nb; j++) {
            int v = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            if (d[i - 1][j] + 1 < v) v = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < v) v = d[i][j - 1] + 1;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] && d[i - 2][j - 2] + 1 < v)
                v = d[i - 2][j - 2] + 1;
            d[i][j] = v;
        }
    return d[na][nb];
}

const char *hs_scene_suggest_key(const char *name)
{
    const int len = (int)strlen(name), cap = len <= 8 ? 1 : len <= 16 ? 2 : 3;
    const char *best = NULL, *dot = strchr(name, '.'), *same_tail = NULL;
    int best_d = cap + 1, tails = 0;
    for (int i = 0; i < N_KEYS; i++) {
        int dist = edit_distance(name, keys[i].name, cap);
        if (dist < best_d) {
            best_d = dist;
            best = keys[i].name;
        }
        const char *kd = strchr(keys[i].name, '.');
        if (dot && kd && !strcmp(dot, kd)) {
            same_tail = keys[i].name;
            tails++;
        }
    }
    if (best) return best;
    return tails == 1 ? same_tail : NULL;
}

const char *hs_scene_unknown_key_hint(const char *name, char *buf, size_t n)
{
    const char *k = hs_scene_suggest_key(name);
    if (k) snprintf(buf, n, " (did you mean '%s'? `hookswim keys` lists them all)", k);
    else snprintf(buf, n, " (`hookswim keys` lists them all)");
    return buf;
}

static int add_entry(reader *r, const char *name, const char *value, const char *where, int from_file,
                     hs_error *err)
{
    if (strlen(name) >= MAX_NAME) {
        hs_error_set(err, HS_EINPUT, "%s: key '%.40s...' is longer than %d characters", where, name, MAX_NAME - 1);
        return 0;
    }
    if (strlen(value) >= MAX_VALUE) {
        hs_error_set(err, HS_EINPUT, "%s: %s: a value of %zu characters, longer than the %d a value may have",
                     where, name, strlen(value), MAX_VALUE - 1);
        return 0;
    }
    if (r->n == r->cap) {
        int cap = r->cap ? 2 * r->cap : 32;
        entry *e = realloc(r->e, sizeof(entry) * (size_t)cap);
        if (!e) {
            hs_error_set(err, HS_ENOMEM, "%s: out of memory", where);
            return 0;
        }
        r->e = e;
        r->cap = cap;
    }
    entry *e = &r->e[r->n++];
    snprintf(e->name, sizeof e->name, "%s", name);
    snprintf(e->value, sizeof e->value, "%s", value);
    snprintf(e->where, sizeof e->where, "%s", where);
    e->from_file = from_file;
    return 1;
}

/* s with every byte outside printable ASCII as '?': a binary file's bytes stay off the
 * terminal when a message quotes them. */
static void printable(char *s)
{
    for (; *s; s++)
        if ((unsigned char)*s < 0x20 || (unsigned char)*s >= 0x7f) *s = '?';
}

/* A key of the file: known (else the first error), once (the table's index finds an
 * earlier entry of it at once, so a file of many keys is read in linear time). */
static hs_status on_entry(void *user, const char *section, const char *name, const char *value, int line,
                          hs_error *err)
{
    reader *r = user;
    char full[2 * MAX_NAME + 2], where[600];
    snprintf(full, sizeof full, "%s.%s", section, name);
    snprintf(where, sizeof where, "%s:%d", r->path, line);
    if (!*section) {
        printable(full);
        return hs_error_set(err, HS_EINPUT, "%s: key '%.80s' outside any [section]", where, full + 1);
    }
    const key *k = find_key(full);
    if (!k) {
        char hint[160];
        printable(full);
        return hs_error_set(err, HS_EINPUT, "%s: unknown key '%.80s'%s", where, full,
                            hs_scene_unknown_key_hint(full, hint, sizeof hint));
    }
    int *first = &r->seen[k - keys];
    if (*first) return hs_error_set(err, HS_EINPUT, "%s: %s given twice (first at %s)", where, full, r->e[*first - 1].where);
    if (!add_entry(r, full, value, where, 1, err)) return err->status;
    *first = r->n;
    return HS_OK;
}

static hs_status parse_value(const key *k, const entry *e, hs_scene *sc, hs_error *err)
{
    char *base = (char *)sc + k->off;
    const char *v = e->value;
    if (k->type == K_ENUM) {
        const char *p = k->values;
        for (int idx = 0; *p; idx++) {
            const char *bar = strchr(p, '|');
            size_t len = bar ? (size_t)(bar - p) : strlen(p);
            if (strlen(v) == len && !strncasecmp(v, p, len)) {
                if (k->off == offsetof(hs_scene, shape)) *(char *)base = (char)('A' + idx);
                else *(int *)base = idx; /* enums of hs_swimmer_params are ints in table order */
                return HS_OK;
            }
            p += len + (bar ? 1 : 0);
        }
        return hs_error_set(err, HS_EINPUT, "%s: %s = '%s': expected one of %s", e->where, e->name, v,
                            k->values);
    }
    if (k->type == K_BOOL) {
        static const char *const no[] = {"0", "off", "false", "no"}, *const yes[] = {"1", "on", "true", "yes"};
        for (int i = 0; i < 4; i++)
            if (!strcasecmp(v, no[i]) || !strcasecmp(v, yes[i])) {
                *(int *)base = !strcasecmp(v, yes[i]);
                return HS_OK;
            }
        return hs_error_set(err, HS_EINPUT, "%s: %s = '%s': expected 0 or 1 (off/on, false/true)", e->where,
                            e->name, v);
    }
    char *end;
    errno = 0;
    if (k->type == K_VEC2 || k->type == K_VEC3) {
        int n = k->type == K_VEC2 ? 2 : 3;
        double x[3];
        const char *p = v;
        for (int i = 0; i < n; i++) {
            while (*p == ' ' || *p == '\t') p++;
            if (i > 0 && *p++ != ',') /* one comma between numbers, no more, no fewer */
                return hs_error_set(err, HS_EINPUT, "%s: %s = '%s': expected %d numbers separated by commas "
                                    "(%s)", e->where, e->name, v, n, k->unit);
            while (*p == ' ' || *p == '\t') p++;
            x[i] = strtod(p, &end);
            if (end == p || !isfinite(x[i]) || x[i] < k->lo || x[i] > k->hi)
                return hs_error_set(err, HS_EINPUT, "%s: %s = '%s': expected %d numbers in [%g, %g] "
                                    "separated by commas (%s)", e->where, e->name, v, n, k->lo, k->hi, k->unit);
            p = end;
        }
        while (*p == ' ' || *p == '\t') p++;
        if (*p)
            return hs_error_set(err, HS_EINPUT, "%s: %s = '%s': expected %d numbers, found more", e->where,
                                e->name, v, n);
        memcpy(base, x, sizeof(double) * (size_t)n);
        return HS_OK;
    }
    if (k->type == K_INT) {
        long x = strtol(v, &end, 10);
        if (end == v || *end || errno)
            return hs_error_set(err, HS_EINPUT, "%s: %s = '%s': expected an integer", e->where, e->name, v);
        if (x < k->lo || x > k->hi || (k->lo_open && x <= k->lo))
            return hs_error_set(err, HS_EINPUT, "%s: %s = %ld: expected an integer in %c%g, %g]",
                                e->where, e->name, x, k->lo_open ? '(' : '[', k->lo, k->hi);
        if (k->off == SW(flag_hand) && x == 0)
            return hs_error_set(err, HS_EINPUT, "%s: flagellum.handedness = 0: expected -1 (left) or +1 (right)",
                                e->where);
        if (must_be_even(k) && x % 2)
            return hs_error_set(err, HS_EINPUT, "%s: %s = %ld: expected an even number (yuv420p movies)",
                                e->where, e->name, x);
        *(int *)base = (int)x;
        return HS_OK;
    }
    double x = strtod(v, &end);
    if (end == v || *end || errno || !isfinite(x))
        return hs_error_set(err, HS_EINPUT, "%s: %s = '%s': expected a number (%s)", e->where, e->name, v,
                            k->unit);
    if (x < k->lo || x > k->hi || (k->lo_open && x <= k->lo))
        return hs_error_set(err, HS_EINPUT, "%s: %s = %g: expected a number in %c%g, %g] (%s)", e->where,
                            e->name, x, k->lo_open ? '(' : '[', k->lo, k->hi, k->unit);
    *(double *)base = x;
    return HS_OK;
}

hs_status hs_scene_load(hs_scene *sc, const char *path, const char *const *sets, int n_sets,
                        hs_error *err)
{
    reader r = {.path = path};
    hs_status st = HS_OK;
    hs_scene_default(sc);
    if (path) {
        snprintf(sc->source, sizeof sc->source, "%s", path);
        if ((st = hs_ini_parse(path, on_entry, &r, err))) goto end;
    }
    for (int i = 0; i < n_sets; i++) {
        const char *eq = strchr(sets[i], '=');
        if (!eq || eq == sets[i]) {
            st = hs_error_set(err, HS_EINPUT, "--set '%.300s': expected SECTION.KEY=VALUE", sets[i]);
            goto end;
        }
        char name[MAX_NAME];
        if (eq - sets[i] >= MAX_NAME) {
            st = hs_error_set(err, HS_EINPUT, "--set: key '%.40s...' is longer than %d characters", sets[i],
                              MAX_NAME - 1);
            goto end;
        }
        snprintf(name, sizeof name, "%.*s", (int)(eq - sets[i]), sets[i]);
        if (!add_entry(&r, name, eq + 1, "--set", 0, err)) {
            st = err->status;
            goto end;
        }
    }
    for (int i = 0; i < r.n; i++)
        if (!find_key(r.e[i].name)) {
            char hint[160];
            st = hs_error_set(err, HS_EINPUT, "%s: unknown key '%s'%s", r.e[i].where, r.e[i].name,
                              hs_scene_unknown_key_hint(r.e[i].name, hint, sizeof hint));
            goto end;
        }
    /* the preset first, then every other key in order */
    for (int i = 0; i < r.n; i++)
        if (!strcmp(r.e[i].name, "swimmer.shape") && (st = parse_value(find_key("swimmer.shape"), &r.e[i], sc, err)))
            goto end;
    {
        hs_hook_model model = sc->swimmer.hook_model; /* the default scene's, not Table I's */
        hs_swimmer_params_preset(&sc->swimmer, sc->shape);
        sc->swimmer.hook_model = model;
    }
    for (int i = 0; i < r.n; i++) {
        if (!strcmp(r.e[i].name, "swimmer.shape")) continue;
        if ((st = parse_value(find_key(r.e[i].name), &r.e[i], sc, err))) goto end;
    }
    if (sc->time.adaptive && sc->time.scheme != HS_SCHEME_BDF2)
        st = hs_error_set(err, HS_EINPUT, "%s: time.adaptive = 1 needs time.scheme = bdf2", sc->source);
    else if (sc->time.adaptive && !(sc->time.rtol + sc->time.atol > 0))
        st = hs_error_set(err, HS_EINPUT, "%s: time.adaptive = 1 needs time.rtol or time.atol > 0", sc->source);
    else if (sc->render.flow == 2 && !sc->wall.enabled)
        st = hs_error_set(err, HS_EINPUT, "%s: render.flow = wall needs wall.enabled = 1 (the speed near the wall; "
                          "render.flow = plane shows the free swimmer's flow)", sc->source);
end:
    free(r.e);
    return st;
}

/* ---- writing ---------------------------------------------------------------------- */

/* The shortest %g form of x that reads back to x exactly (at most 17 digits). */
static void shortest(double x, char *buf, size_t n)
{
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(buf, n, "%.*g", prec, x);
        if (strtod(buf, NULL) == x) return;
    }
}

static void format_value(const key *k, const hs_scene *sc, char *buf, size_t n)
{
    const char *base = (const char *)sc + k->off;
    if (k->type == K_ENUM) {
        int idx = k->off == offsetof(hs_scene, shape) ? *(const char *)base - 'A' : *(const int *)base;
        const char *p = k->values;
        for (int i = 0; i < idx && p; i++) {
            p = strchr(p, '|');
            if (p) p++;
        }
        size_t len = p ? (strchr(p, '|') ? (size_t)(strchr(p, '|') - p) : strlen(p)) : 0;
        snprintf(buf, n, "%.*s", (int)len, p ? p : "");
    } else if (k->type == K_VEC2 || k->type == K_VEC3) {
        const double *x = (const double *)base;
        size_t used = 0;
        for (int j = 0; j < (k->type == K_VEC2 ? 2 : 3) && used + 2 < n; j++) {
            if (j) buf[used++] = ',', buf[used++] = ' ';
            shortest(x[j], buf + used, n - used);
            used += strlen(buf + used);
        }
    } else if (k->type == K_INT || k->type == K_BOOL) {
        snprintf(buf, n, "%d", *(const int *)base);
    } else {
        shortest(*(const double *)base, buf, n);
    }
}

int hs_scene_key_count(void) { return N_KEYS; }

const char *hs_scene_key_name(int i) { return i >= 0 && i < N_KEYS ? keys[i].name : NULL; }

int hs_scene_value(const hs_scene *sc, const char *name, char *buf, size_t n)
{
    const key *k = find_key(name);
    if (!k) return -1;
    format_value(k, sc, buf, n);
    return 0;
}

int hs_scene_write(const hs_scene *sc, FILE *f)
{
    char section[64] = "";
    fputs("; hookswim resolved scene (from ", f);
    for (const unsigned char *c = (const unsigned char *)sc->source; *c; c++) /* one comment line */
        if (*c < 0x20 || *c == 0x7f) fprintf(f, "\\x%02x", *c);
        else fputc(*c, f);
    fputs(")\n", f);
    for (int i = 0; i < N_KEYS; i++) {
        const char *dot = strchr(keys[i].name, '.');
        int sl = (int)(dot - keys[i].name);
        if (strncmp(section, keys[i].name, (size_t)sl) || section[sl]) {
            snprintf(section, sizeof section, "%.*s", sl, keys[i].name);
            fprintf(f, "\n[%s]\n", section);
        }
        char v[96];
        format_value(&keys[i], sc, v, sizeof v);
        fprintf(f, "%s = %s\n", dot + 1, v);
    }
    return ferror(f) ? -1 : 0;
}

int hs_scene_write_keys(FILE *f)
{
    hs_scene d;
    hs_scene_default(&d);
    fprintf(f, "| key | values | unit | default | meaning |\n|---|---|---|---|---|\n");
    for (int i = 0; i < N_KEYS; i++) {
        const key *k = &keys[i];
        char range[96], v[96];
        if (k->type == K_VEC2 || k->type == K_VEC3) {
            snprintf(range, sizeof range, "%d numbers in [%g, %g]", k->type == K_VEC2 ? 2 : 3, k->lo, k->hi);
        } else if (k->type == K_ENUM) {
            snprintf(range, sizeof range, "%s", k->values);
            for (char *c = range; *c; c++)
                if (*c == '|') *c = '/'; /* a bar would split the Markdown cell */
        } else if (k->type == K_BOOL) {
            snprintf(range, sizeof range, "0/1 (or off/on, false/true)");
        } else if (must_be_even(k)) {
            snprintf(range, sizeof range, "even integer [%g, %g]", k->lo, k->hi);
        }
        else snprintf(range, sizeof range, "%s %c%g, %g]", k->type == K_INT ? "integer" : "number",
                      k->lo_open ? '(' : '[', k->lo, k->hi);
        format_value(k, &d, v, sizeof v);
        if (k->type == K_DOUBLE) snprintf(v, sizeof v, "%g", *(const double *)((const char *)&d + k->off));
        fprintf(f, "| `%s` | %s | %s | %s | %s |\n", k->name, range, k->unit, v, k->doc);
    }
    return ferror(f) ? -1 : 0;
}

/* outcome.h - the outcome of a run above a no-slip wall: collided, escaped or
 * accumulating (a settled periodic orbit near the wall), decided from one sample per
 * accepted time step.  Pure: no I/O, no allocation; the state is a plain fixed-size
 * struct (no pointers) that saves to and loads from doubles for checkpoint/resume.
 *
 * Order of the checks on every sample: collided as soon as gap < collide_gap, then
 * escaped as soon as h > escape_height; only then does the sample enter the windows.
 * Once a verdict is reached it stays, and later samples are not looked at.
 *
 * Windows.  The samples are cut into windows of `cycle` radians of phase: window k
 * covers u = |phase - phase0| in [k cycle, (k+1) cycle), phase0 the first sample's phase
 * (so the phase may run either way, but must be monotone).  A boundary crossed between
 * two samples is placed by linear interpolation of every quantity (t, h, gap, psi, x, y)
 * in u; the interpolated point ends one window and starts the next.  A window keeps
 * t_start, t_end, the least and largest h and psi and the least gap over its points
 * (samples and interpolated ends), and h_mean and the centroid (x, y) as trapezoidal
 * time averages (plain means of the points if the window has no duration).  The last
 * HS_OUTCOME_CAP completed windows are kept in a ring.  Samples should resolve the
 * cycle: a window crossed within one sample sees only the straight line between two.
 *
 * Accumulating: when a window completes, the sample's t >= min_time, the last K windows
 * span at least min_span in time, and the last K =
 * settle_windows completed windows all have: max - min across the K windows of h_mean,
 * h_min and h_max each < settle_h and of psi_min and psi_max each < settle_psi, and
 * |least-squares slope of h_mean against the window mid-times| x (t_end of the last -
 * t_start of the first) < settle_h (a slow drift is not a settled orbit).
 *
 * Orbit.  From the centroids c_1..c_n of the summarised windows (n >= 3): the chords
 * c_{j+1} - c_j, their headings, and the turning Theta = the unwrapped change of heading
 * from the first chord to the last (each step wrapped to (-pi, pi]; zero-length chords
 * are skipped).  The heading of a chord is the tangent at its midpoint, so Theta is
 * turned over the path from the first chord's midpoint to the last one's:
 *     orbit_radius = (sum_j |c_{j+1} - c_j| - (|c_2 - c_1| + |c_n - c_{n-1}|)/2) / |Theta|
 * (the whole chord sum over |Theta| would be (n-1)/(n-2) too large, 5.6% at n = 20).
 * The centroids of windows that turn by delta lie a fraction delta^2/24 inside the orbit;
 * both effects are negligible while a window turns little.  |Theta| <
 * HS_OUTCOME_STRAIGHT_TURN is a straight path: orbit_radius = INFINITY, orbit_straight.
 * The centre is a least-squares (Kasa) circle fit of the centroids.
 * hs_outcome_has_orbit says whether that radius measures an orbit: the verdict
 * accumulating, or undecided with the centroids turned by a full circle or more.  A run
 * that collided or escaped, or is undecided on a path that has not yet come round, has a
 * turning but no orbit (run_dir.h's summary.json then gives orbit_radius null).
 *
 * Units: times tau-bar, lengths abar, angles rad (the scene's units, swimmer.h).
 */
#ifndef HOOKSWIM_OUTCOME_H
#define HOOKSWIM_OUTCOME_H

#include "hookswim/error.h"

/* Windows kept (the largest accepted settle_windows). */
#define HS_OUTCOME_CAP 128

/* Total turning of the summarised centroid path below which it is straight, rad. */
#define HS_OUTCOME_STRAIGHT_TURN 1e-9

typedef struct hs_outcome_sample {
    double t;      /* time, tau-bar */
    double h;      /* height of the body-hook junction x^B above the wall, abar */
    double gap;    /* smallest distance between the swimmer's surfaces and the wall, abar */
    double psi;    /* hook alignment angle, rad */
    double x, y;   /* x^B projected on the wall */
    double phase;  /* a monotone angle (rad) of the motion's fast period: the caller passes the
                    * flagellum's accumulated rotation angle in the lab frame; the motion near
                    * the wall becomes periodic in it */
} hs_outcome_sample;

typedef enum hs_outcome_kind {
    HS_OUTCOME_RUNNING = 0,
    HS_OUTCOME_COLLIDED,
    HS_OUTCOME_ESCAPED,
    HS_OUTCOME_ACCUMULATING,
    HS_OUTCOME_UNDECIDED
} hs_outcome_kind;

/* "running", "collided", "escaped", "accumulating", "undecided" ("?" out of range). */
const char *hs_outcome_name(hs_outcome_kind kind);

typedef struct hs_outcome_opts {
    double collide_gap;   /* collided once gap < collide_gap, abar, > 0 */
    double escape_height; /* escaped once h > escape_height, abar, > 0 */
    double cycle;         /* phase per window, rad, > 0 */
    int settle_windows;   /* K, 3 .. HS_OUTCOME_CAP */
    double settle_h;      /* abar, > 0 */
    double settle_psi;    /* rad, > 0 */
    double min_time;      /* no accumulating verdict before, tau-bar, >= 0 */
    double min_span;      /* the K windows must span at least this, tau-bar, >= 0 (a window
                           * is one turn, whose length differs between swimmers) */
} hs_outcome_opts;

/* collide_gap 0.01, escape_height 5, cycle 2 pi, K = 20, settle_h = settle_psi = 2e-3,
 * min_time 0. */
hs_outcome_opts hs_outcome_opts_default(void);

typedef struct hs_outcome_window {
    double t_start, t_end;
    double h_min, h_max, h_mean;
    double psi_min, psi_max;
    double gap_min;
    double x, y;          /* centroid */
} hs_outcome_window;

/* A point of the current window: a sample or an interpolated boundary. */
typedef struct hs_outcome_point {
    double t, h, gap, psi, x, y;
    double u;             /* |phase - phase0| */
} hs_outcome_point;

/* The detector's state; read it through hs_outcome_summarize. */
typedef struct hs_outcome {
    hs_outcome_opts opts;
    hs_outcome_kind kind;
    double t_decided;         /* NAN until decided */
    long samples;             /* accepted */
    long ignored;             /* non-finite, or earlier than the last accepted */
    hs_outcome_sample last;   /* the last accepted sample */
    double phase0;
    hs_outcome_point prev;    /* the current window's latest point */
    hs_outcome_window cur;    /* the current window: t_start, extremes */
    double int_h, int_x, int_y;  /* trapezoidal integrals over the current window */
    double sum_h, sum_x, sum_y;  /* plain sums over its points */
    long points;              /* its points */
    long windows;             /* completed windows; the newest is ring[(windows-1) % CAP] */
    hs_outcome_window ring[HS_OUTCOME_CAP];
} hs_outcome;

typedef struct hs_outcome_summary {
    hs_outcome_kind kind;
    double t_decided;      /* the sample time of the verdict (of the last sample for
                            * undecided); NAN while running */
    int windows;           /* windows summarised: the last min(K, completed) */
    long windows_total;    /* completed windows */
    long samples, ignored;
    hs_outcome_sample last;
    /* over the summarised windows; NAN when there are none */
    double h_min, h_max;
    double h_mean;         /* time-weighted */
    double psi_min, psi_max, gap_min;
    double period;         /* mean window duration, tau-bar */
    /* the orbit of the x-y projection (see above); NAN with fewer than 3 windows, 0 if
     * the centroids do not move */
    double orbit_radius;   /* INFINITY when straight */
    double orbit_turn;     /* Theta, rad (NAN with fewer than 3 windows) */
    int orbit_straight;
    double orbit_centre[2];   /* least-squares circle; NAN when straight or undefined */
    double orbit_fit_radius;  /* that circle's radius */
} hs_outcome_summary;

/* 1 when s's orbit_radius measures an orbit (see "Orbit" above), else 0. */
int hs_outcome_has_orbit(const hs_outcome_summary *s);

/* Checks opts (HS_EINPUT naming the bad option) and starts o empty. */
hs_status hs_outcome_init(hs_outcome *o, const hs_outcome_opts *opts, hs_error *err);

/* Takes one sample; returns the verdict so far (once decided it stays).  A sample with a
 * non-finite field or earlier than the last accepted one is ignored (and counted). */
hs_outcome_kind hs_outcome_feed(hs_outcome *o, const hs_outcome_sample *s);

/* At the end of the run: RUNNING becomes UNDECIDED; returns the verdict. */
hs_outcome_kind hs_outcome_finish(hs_outcome *o);

/* Fills out (padding zeroed, so summaries compare with memcmp). */
void hs_outcome_summarize(const hs_outcome *o, hs_outcome_summary *out);

/* Checkpoint: the state as hs_outcome_state_size() doubles (a magic number, version,
 * size and HS_OUTCOME_CAP first).  Loading restores it exactly: feeding after save and
 * load gives bit for bit what feeding on would have.  Load fails with HS_EINPUT on a
 * wrong magic number, version or size, or an inconsistent state. */
int hs_outcome_state_size(void);
void hs_outcome_save(const hs_outcome *o, double *out);
hs_status hs_outcome_load(hs_outcome *o, const double *in, hs_error *err);

#endif

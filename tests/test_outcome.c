/* The outcome detector on synthetic series: a decaying transient settles on a circular
 * orbit (accumulating, after the transient, radius 12); a slow drift never settles, and
 * one just inside the spread limits is caught by the slope test; collision and escape
 * at the known sample; a straight path; bad options and checkpoints; a save/load round
 * trip gives bit for bit what an uninterrupted run gives. */
#include "hookswim/outcome.h"
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

_Static_assert(HS_OUTCOME_CAP >= 128, "the ring holds at least 128 windows");

#define OMEGA 33.0                    /* phase rate, rad per tau-bar */
#define WINDOW (2.0 * M_PI / OMEGA)   /* one cycle of phase, tau-bar */

enum { SETTLING, DRIFT, STRAIGHT };

typedef struct series {
    int kind;
    double drift;  /* dh/dt of DRIFT */
    double radius; /* of the circle the path runs round (0: 12) */
} series;

static hs_outcome_sample sample(const series *z, double t)
{
    hs_outcome_sample s = {.t = t, .phase = OMEGA * t};
    double osc = sin(s.phase);
    switch (z->kind) {
    case SETTLING:
        s.h = 0.94 + 0.05 * osc + 0.5 * exp(-t / 3);
        s.psi = 0.4 + 0.03 * sin(s.phase + 0.7) + 0.2 * exp(-t / 3);
        break;
    case DRIFT:
        s.h = 1 + z->drift * t + 0.05 * osc;
        s.psi = 0.4 + 0.03 * sin(s.phase + 0.7);
        break;
    default:
        s.h = 0.94 + 0.05 * osc;
        s.psi = 0.4 + 0.03 * sin(s.phase + 0.7);
    }
    s.gap = s.h - 0.45;
    if (z->kind == STRAIGHT) {
        s.x = 0.6 * t; /* speed 1 along (3, 4)/5 */
        s.y = 0.8 * t;
    } else {
        const double R = z->radius > 0 ? z->radius : 12; /* radius R (12) at speed 1 */
        s.x = R * cos(t / R);
        s.y = R * sin(t / R);
    }
    return s;
}

/* Feeds t = i dt, i = 0..; stops at a verdict or after T (then finishes).  Counts the
 * accumulating verdicts returned. */
static hs_outcome_kind run(hs_outcome *o, const series *z, double dt, double T, int *accumulating)
{
    hs_outcome_kind k = HS_OUTCOME_RUNNING;
    if (accumulating) *accumulating = 0;
    for (long i = 0; i * dt <= T && k == HS_OUTCOME_RUNNING; i++) {
        hs_outcome_sample s = sample(z, i * dt);
        k = hs_outcome_feed(o, &s);
        if (accumulating && k == HS_OUTCOME_ACCUMULATING) (*accumulating)++;
    }
    return hs_outcome_finish(o);
}

static void test_settling(void)
{
    hs_outcome o;
    hs_outcome_opts op = hs_outcome_opts_default();
    hs_error err;
    hs_test(hs_outcome_init(&o, &op, &err) == HS_OK, "init with the defaults");
    series z = {SETTLING, 0, 0};
    double dt = 0.005; /* not a divisor of the window: the boundaries fall between samples */
    hs_outcome_kind k = run(&o, &z, dt, 100, NULL);
    hs_outcome_summary s;
    hs_outcome_summarize(&o, &s);
    hs_test(k == HS_OUTCOME_ACCUMULATING && s.kind == k, "settling orbit: %s", hs_outcome_name(k));
    double left = 0.5 * exp(-s.t_decided / 3);
    hs_test(left < 3 * op.settle_h && s.t_decided < 40,
            "decided at t = %.3f, after the transient decayed (0.5 exp(-t/3) = %.2e < 3 settle_h)",
            s.t_decided, left);
    hs_test(s.windows == op.settle_windows && s.windows_total > op.settle_windows,
            "summarised %d of %ld windows", s.windows, s.windows_total);
    hs_test_abs(s.h_mean, 0.94, 1e-2, "h_mean");
    hs_test_abs(s.h_min, 0.89, 1e-2, "h_min");
    hs_test_abs(s.h_max, 0.99, 1e-2, "h_max");
    hs_test_abs(s.psi_min, 0.37, 1e-2, "psi_min");
    hs_test_abs(s.psi_max, 0.43, 1e-2, "psi_max");
    hs_test_abs(s.gap_min, 0.44, 1e-2, "gap_min");
    /* linear interpolation of the boundaries makes the windows exact; splitting at the
     * nearest sample would be off by up to dt/K = 1.3e-3 relative */
    hs_test_rel(s.period, WINDOW, 1e-9, "period = 2 pi/33 (boundaries interpolated)");
    hs_test_rel(s.orbit_radius, 12, 0.02, "orbit radius from the chords and their turning");
    hs_test(!s.orbit_straight, "orbit not straight");
    hs_test(hs_outcome_has_orbit(&s), "accumulating: an orbit to measure");
    hs_test_rel(s.orbit_fit_radius, 12, 0.02, "orbit radius of the circle fit");
    hs_test(hypot(s.orbit_centre[0], s.orbit_centre[1]) < 0.05, "orbit centre (%.4f, %.4f) at the origin",
            s.orbit_centre[0], s.orbit_centre[1]);
    hs_test(s.last.t == s.t_decided && s.samples == (long)floor(s.t_decided / dt + 0.5) + 1,
            "the verdict's sample is the last one taken (%ld samples)", s.samples);

    /* min_time holds the verdict back */
    op.min_time = 50;
    hs_outcome_init(&o, &op, &err);
    k = run(&o, &z, dt, 100, NULL);
    hs_outcome_summarize(&o, &s);
    hs_test(k == HS_OUTCOME_ACCUMULATING && s.t_decided >= 50 && s.t_decided < 50 + 2 * WINDOW,
            "min_time = 50: accumulating at t = %.3f", s.t_decided);

    /* min_span: the K = 20 windows (20 x 0.19 = 3.8 tau) must span 30 tau, so the verdict
     * waits for K windows that span it: with K = 20 never (undecided in 100 tau) */
    op.min_time = 0;
    op.min_span = 30;
    hs_outcome_init(&o, &op, &err);
    k = run(&o, &z, dt, 100, NULL);
    hs_test(k == HS_OUTCOME_UNDECIDED, "min_span = 30 tau with 20 windows of 0.19 tau: no verdict (%s)",
            hs_outcome_name(k));
    op.min_span = 3.5; /* 20 windows span 3.8 tau: the verdict as without */
    hs_outcome_init(&o, &op, &err);
    k = run(&o, &z, dt, 100, NULL);
    hs_outcome_summarize(&o, &s);
    hs_test(k == HS_OUTCOME_ACCUMULATING && s.t_decided < 25, "min_span = 3.5 tau: accumulating at t = %.3f",
            s.t_decided);
    op.min_span = 0;

    /* the verdict stays: a collision after it is not looked at */
    hs_outcome_sample late = sample(&z, 101);
    late.gap = 0;
    hs_test(hs_outcome_feed(&o, &late) == HS_OUTCOME_ACCUMULATING && hs_outcome_finish(&o) == k,
            "a verdict stays");
}

static void test_drift(void)
{
    hs_outcome o;
    hs_outcome_opts op = hs_outcome_opts_default();
    hs_error err;
    int acc;
    series z = {DRIFT, 0.002, 0};
    hs_outcome_init(&o, &op, &err);
    hs_outcome_kind k = run(&o, &z, 0.005, 100, &acc);
    hs_outcome_summary s;
    hs_outcome_summarize(&o, &s);
    hs_test(acc == 0 && k == HS_OUTCOME_UNDECIDED && s.t_decided == 100,
            "drift 0.002 abar/tau: %s at t = %g", hs_outcome_name(k), s.t_decided);
    /* an orbit radius only where the path has come round: from the first chord's middle
     * to the last one's, 18 of the 20 windows at speed 1, 0.29 rad on the circle of radius
     * 12, 6.9 on one of radius 0.5 */
    hs_test(!hs_outcome_has_orbit(&s) && fabs(s.orbit_turn - 18 * WINDOW / 12) < 0.01,
            "undecided, turned %.3f rad: no orbit to measure", s.orbit_turn);
    series zr = {DRIFT, 0.002, 0.5};
    hs_outcome_init(&o, &op, &err);
    k = run(&o, &zr, 0.005, 100, NULL);
    hs_outcome_summarize(&o, &s);
    hs_test(k == HS_OUTCOME_UNDECIDED && hs_outcome_has_orbit(&s) && fabs(s.orbit_turn) > 2 * M_PI &&
                fabs(s.orbit_radius - 0.5) < 0.01,
            "undecided, turned %.2f rad: an orbit, radius %.4f (0.5)", s.orbit_turn, s.orbit_radius);

    /* Sampled 40 times a window, so every window sees the same phases: the spreads of
     * h_mean, h_min and h_max over K windows are r (K-1) T, slope x span is r K T.  At
     * r = 5.4e-4 the spreads pass (1.95e-3 < settle_h) and only the slope test fails
     * (2.06e-3); at r = 5.0e-4 both pass. */
    double dt = WINDOW / 40;
    z.drift = 5.4e-4;
    hs_outcome_init(&o, &op, &err);
    k = run(&o, &z, dt, 100, &acc);
    hs_test(acc == 0 && k == HS_OUTCOME_UNDECIDED, "drift 5.4e-4 (spreads inside settle_h): %s",
            hs_outcome_name(k));
    z.drift = 5.0e-4;
    hs_outcome_init(&o, &op, &err);
    k = run(&o, &z, dt, 100, &acc);
    hs_test(k == HS_OUTCOME_ACCUMULATING, "drift 5.0e-4 (slope x span 1.9e-3): %s", hs_outcome_name(k));
}

/* Collision and escape at the first sample past the limit, which the test finds by the
 * same arithmetic; on a drifting series, which never settles. */
static void test_collide_escape(void)
{
    hs_outcome o;
    hs_outcome_opts op = hs_outcome_opts_default();
    hs_error err;
    series z = {DRIFT, 0.002, 0};
    double dt = 0.01;
    hs_outcome_init(&o, &op, &err);
    long expect = -1, got = -1;
    for (long i = 0; i < 5000; i++) {
        hs_outcome_sample s = sample(&z, i * dt);
        s.gap = 0.3 - 0.01 * s.t;
        if (expect < 0 && s.gap < op.collide_gap) expect = i;
        if (hs_outcome_feed(&o, &s) == HS_OUTCOME_COLLIDED && got < 0) got = i;
        if (expect >= 0 && i == expect + 10) break;
    }
    hs_outcome_summary sm;
    hs_outcome_summarize(&o, &sm);
    hs_test(expect > 0 && got == expect && sm.t_decided == expect * dt && sm.last.gap < op.collide_gap,
            "collided at sample %ld (t = %g, expected sample %ld)", got, sm.t_decided, expect);
    hs_test(isfinite(sm.orbit_radius) && !hs_outcome_has_orbit(&sm),
            "collided: the path's turning measured (radius %.3g) but no orbit to report", sm.orbit_radius);

    hs_outcome_init(&o, &op, &err);
    expect = got = -1;
    for (long i = 0; i < 5000; i++) {
        hs_outcome_sample s = sample(&z, i * dt);
        s.h = 1 + 0.1 * s.t;
        if (expect < 0 && s.h > op.escape_height) expect = i;
        if (hs_outcome_feed(&o, &s) == HS_OUTCOME_ESCAPED && got < 0) got = i;
        if (expect >= 0 && i == expect + 10) break;
    }
    hs_outcome_summarize(&o, &sm);
    hs_test(expect > 0 && got == expect && sm.kind == HS_OUTCOME_ESCAPED && sm.t_decided == expect * dt,
            "escaped at sample %ld (t = %g, expected sample %ld)", got, sm.t_decided, expect);

    hs_outcome_init(&o, &op, &err);
    hs_outcome_sample both = sample(&z, 0);
    both.gap = 0.001;
    both.h = 6;
    hs_test(hs_outcome_feed(&o, &both) == HS_OUTCOME_COLLIDED, "collision checked before escape");
    hs_outcome_summarize(&o, &sm);
    hs_test(sm.windows == 0 && isnan(sm.h_mean) && isnan(sm.orbit_radius),
            "no windows: the window statistics are NAN");
}

static void test_straight(void)
{
    hs_outcome o;
    hs_outcome_opts op = hs_outcome_opts_default();
    hs_error err;
    series z = {STRAIGHT, 0, 0};
    hs_outcome_init(&o, &op, &err);
    hs_outcome_kind k = run(&o, &z, 0.005, 100, NULL);
    hs_outcome_summary s;
    hs_outcome_summarize(&o, &s);
    hs_test(k == HS_OUTCOME_ACCUMULATING && s.orbit_straight && isinf(s.orbit_radius) &&
                isnan(s.orbit_centre[0]) && isnan(s.orbit_centre[1]),
            "straight path: %s, orbit_straight %d, radius %g, centre (%g, %g)", hs_outcome_name(k),
            s.orbit_straight, s.orbit_radius, s.orbit_centre[0], s.orbit_centre[1]);
}

static void expect_bad(const hs_outcome_opts *op, const char *name)
{
    hs_outcome o;
    hs_error err = {0};
    hs_status st = hs_outcome_init(&o, op, &err);
    hs_test(st == HS_EINPUT && strstr(err.msg, name) != NULL, "bad %s refused: %s", name, err.msg);
}

static void test_options(void)
{
    const hs_outcome_opts d = hs_outcome_opts_default();
    hs_outcome_opts op = d;
    op.collide_gap = 0;
    expect_bad(&op, "collide_gap");
    op = d;
    op.escape_height = -1;
    expect_bad(&op, "escape_height");
    op = d;
    op.cycle = NAN;
    expect_bad(&op, "cycle");
    op = d;
    op.settle_windows = 2;
    expect_bad(&op, "settle_windows");
    op.settle_windows = HS_OUTCOME_CAP + 1;
    expect_bad(&op, "settle_windows");
    op = d;
    op.settle_h = 0;
    expect_bad(&op, "settle_h");
    op = d;
    op.settle_psi = INFINITY;
    expect_bad(&op, "settle_psi");
    op = d;
    op.min_time = -1;
    expect_bad(&op, "min_time");
    op.min_time = 0;
    op.min_span = -1;
    expect_bad(&op, "min_span");
    op.min_span = 0;
    hs_outcome o;
    hs_error err;
    op = d;
    op.settle_windows = 3;
    hs_status a = hs_outcome_init(&o, &op, &err);
    op.settle_windows = HS_OUTCOME_CAP;
    hs_status b = hs_outcome_init(&o, &op, &err);
    hs_test(a == HS_OK && b == HS_OK, "settle_windows 3 and %d accepted", HS_OUTCOME_CAP);
    hs_test(d.collide_gap == 0.01 && d.escape_height == 5 && d.cycle == 2 * M_PI && d.settle_windows == 20 &&
                d.settle_h == 2e-3 && d.settle_psi == 2e-3 && d.min_time == 0,
            "defaults");
    hs_test(!strcmp(hs_outcome_name(HS_OUTCOME_RUNNING), "running") &&
                !strcmp(hs_outcome_name(HS_OUTCOME_COLLIDED), "collided") &&
                !strcmp(hs_outcome_name(HS_OUTCOME_ESCAPED), "escaped") &&
                !strcmp(hs_outcome_name(HS_OUTCOME_ACCUMULATING), "accumulating") &&
                !strcmp(hs_outcome_name(HS_OUTCOME_UNDECIDED), "undecided"),
            "outcome names");

    /* ignored samples */
    hs_outcome_init(&o, &d, &err);
    series z = {SETTLING, 0, 0};
    hs_outcome_sample s0 = sample(&z, 1), s1 = sample(&z, 0.5), s2 = sample(&z, 2);
    s2.psi = NAN;
    hs_outcome_feed(&o, &s0);
    hs_outcome_feed(&o, &s1);
    hs_outcome_feed(&o, &s2);
    hs_outcome_summary sm;
    hs_outcome_summarize(&o, &sm);
    hs_test(sm.samples == 1 && sm.ignored == 2 && sm.last.t == 1, "a sample back in time and a NAN ignored");
}

static void test_checkpoint(void)
{
    static double buf[2][HS_OUTCOME_CAP * 16];
    int n = hs_outcome_state_size();
    hs_test(n > 4 && n <= HS_OUTCOME_CAP * 16, "state size %d doubles", n);
    if (n > HS_OUTCOME_CAP * 16) return;
    hs_outcome_opts op = hs_outcome_opts_default();
    hs_error err;
    series z = {SETTLING, 0, 0};
    const double dt = 0.005;
    /* cut mid-window at the start, during the transient, just before the verdict, after it */
    const long cuts[] = {0, 1, 1234, 3901, 5000};
    int same = 1, decided = 0;
    for (int c = 0; c < 5; c++) {
        static hs_outcome a, b;
        hs_outcome_init(&a, &op, &err);
        hs_outcome_init(&b, &op, &err);
        long i = 0;
        for (; i < cuts[c]; i++) {
            hs_outcome_sample s = sample(&z, i * dt);
            hs_outcome_feed(&a, &s);
            hs_outcome_feed(&b, &s);
        }
        hs_outcome_save(&b, buf[0]);
        memset(&b, 0xab, sizeof b);
        if (hs_outcome_load(&b, buf[0], &err)) {
            hs_test(0, "load: %s", err.msg);
            return;
        }
        for (; i < 8000; i++) {
            hs_outcome_sample s = sample(&z, i * dt);
            hs_outcome_kind ka = hs_outcome_feed(&a, &s), kb = hs_outcome_feed(&b, &s);
            hs_outcome_summary sa, sb;
            hs_outcome_summarize(&a, &sa);
            hs_outcome_summarize(&b, &sb);
            if (ka != kb || memcmp(&sa, &sb, sizeof sa)) same = 0;
        }
        hs_outcome_finish(&a);
        hs_outcome_finish(&b);
        hs_outcome_save(&a, buf[0]);
        hs_outcome_save(&b, buf[1]);
        if (memcmp(buf[0], buf[1], sizeof(double) * (size_t)n)) same = 0;
        if (a.kind == HS_OUTCOME_ACCUMULATING) decided++;
    }
    hs_test(same && decided == 5, "save, load, feed on = feed on, bit for bit (5 cuts, %d decided)", decided);

    hs_outcome o;
    hs_outcome_init(&o, &op, &err);
    hs_outcome_save(&o, buf[0]);
    buf[0][0] += 1;
    hs_test(hs_outcome_load(&o, buf[0], &err) == HS_EINPUT && strstr(err.msg, "magic"), "wrong magic: %s", err.msg);
    buf[0][0] -= 1;
    buf[0][1] = 99;
    hs_test(hs_outcome_load(&o, buf[0], &err) == HS_EINPUT && strstr(err.msg, "version"), "wrong version: %s",
            err.msg);
    hs_outcome_save(&o, buf[0]);
    buf[0][2] += 1;
    hs_test(hs_outcome_load(&o, buf[0], &err) == HS_EINPUT, "wrong size: %s", err.msg);
    hs_outcome_save(&o, buf[0]);
    buf[0][4 + 3] = 2.5; /* settle_windows */
    hs_test(hs_outcome_load(&o, buf[0], &err) == HS_EINPUT, "a broken count: %s", err.msg);
    hs_outcome_save(&o, buf[0]);
    buf[0][4 + 0] = -1; /* collide_gap */
    hs_test(hs_outcome_load(&o, buf[0], &err) == HS_EINPUT && strstr(err.msg, "collide_gap"),
            "bad options in a checkpoint: %s", err.msg);
}

int main(void)
{
    test_settling();
    test_drift();
    test_collide_escape();
    test_straight();
    test_options();
    test_checkpoint();
    return hs_test_summary();
}

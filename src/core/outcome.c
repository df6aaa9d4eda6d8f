/* outcome.c - the near-wall run's outcome detector: windows over the phase, verdicts,
 * the orbit, checkpoints. */
#include "hookswim/outcome.h"

#include <math.h>
#include <string.h>

#define OUTCOME_MAGIC 1213419331.0 /* "HSOC" */
#define OUTCOME_VERSION 2.0 /* 2: min_span */

const char *hs_outcome_name(hs_outcome_kind kind)
{
    switch (kind) {
    case HS_OUTCOME_RUNNING: return "running";
    case HS_OUTCOME_COLLIDED: return "collided";
    case HS_OUTCOME_ESCAPED: return "escaped";
    case HS_OUTCOME_ACCUMULATING: return "accumulating";
    case HS_OUTCOME_UNDECIDED: return "undecided";
    }
    return "?";
}

hs_outcome_opts hs_outcome_opts_default(void)
{
    return (hs_outcome_opts){.collide_gap = 0.01, .escape_height = 5.0, .cycle = 2.0 * M_PI,
                             .settle_windows = 20, .settle_h = 2e-3, .settle_psi = 2e-3,
                             .min_time = 0.0, .min_span = 0.0};
}

static hs_status check_positive(double v, const char *name, const char *unit, hs_error *err)
{
    if (isfinite(v) && v > 0) return HS_OK;
    return hs_error_set(err, HS_EINPUT, "outcome: %s = %g must be finite and > 0 (%s)", name, v, unit);
}

static hs_status check_opts(const hs_outcome_opts *p, hs_error *err)
{
    hs_status st = check_positive(p->collide_gap, "collide_gap", "abar", err);
    if (!st) st = check_positive(p->escape_height, "escape_height", "abar", err);
    if (!st) st = check_positive(p->cycle, "cycle", "rad of phase per window", err);
    if (!st) st = check_positive(p->settle_h, "settle_h", "abar", err);
    if (!st) st = check_positive(p->settle_psi, "settle_psi", "rad", err);
    if (st) return st;
    if (p->settle_windows < 3 || p->settle_windows > HS_OUTCOME_CAP)
        return hs_error_set(err, HS_EINPUT, "outcome: settle_windows = %d must be between 3 and %d",
                            p->settle_windows, HS_OUTCOME_CAP);
    if (!isfinite(p->min_span) || p->min_span < 0)
        return hs_error_set(err, HS_EINPUT, "outcome: min_span = %g must be finite and >= 0 (tau-bar)",
                            p->min_span);
    if (!isfinite(p->min_time) || p->min_time < 0)
        return hs_error_set(err, HS_EINPUT, "outcome: min_time = %g must be finite and >= 0 (tau-bar)",
                            p->min_time);
    return HS_OK;
}

hs_status hs_outcome_init(hs_outcome *o, const hs_outcome_opts *opts, hs_error *err)
{
    hs_status st = check_opts(opts, err);
    if (st) return st;
    memset(o, 0, sizeof *o);
    o->opts = *opts;
    o->kind = HS_OUTCOME_RUNNING;
    o->t_decided = NAN;
    return HS_OK;
}

static hs_outcome_kind decide(hs_outcome *o, hs_outcome_kind kind, double t)
{
    o->kind = kind;
    o->t_decided = t;
    return kind;
}

/* Starts the current window at p. */
static void window_start(hs_outcome *o, const hs_outcome_point *p)
{
    o->cur = (hs_outcome_window){.t_start = p->t, .t_end = p->t, .h_min = p->h, .h_max = p->h,
                                 .h_mean = p->h, .psi_min = p->psi, .psi_max = p->psi,
                                 .gap_min = p->gap, .x = p->x, .y = p->y};
    o->int_h = o->int_x = o->int_y = 0;
    o->sum_h = p->h;
    o->sum_x = p->x;
    o->sum_y = p->y;
    o->points = 1;
    o->prev = *p;
}

/* Adds p to the current window: the trapezoid from the previous point, the extremes. */
static void window_add(hs_outcome *o, const hs_outcome_point *p)
{
    const hs_outcome_point *a = &o->prev;
    double dt = p->t - a->t;
    o->int_h += 0.5 * (a->h + p->h) * dt;
    o->int_x += 0.5 * (a->x + p->x) * dt;
    o->int_y += 0.5 * (a->y + p->y) * dt;
    o->sum_h += p->h;
    o->sum_x += p->x;
    o->sum_y += p->y;
    o->points++;
    hs_outcome_window *w = &o->cur;
    w->h_min = fmin(w->h_min, p->h);
    w->h_max = fmax(w->h_max, p->h);
    w->psi_min = fmin(w->psi_min, p->psi);
    w->psi_max = fmax(w->psi_max, p->psi);
    w->gap_min = fmin(w->gap_min, p->gap);
    o->prev = *p;
}

/* Completes the current window at its latest point, which starts the next. */
static void window_close(hs_outcome *o)
{
    hs_outcome_window w = o->cur;
    w.t_end = o->prev.t;
    double dur = w.t_end - w.t_start;
    if (dur > 0) {
        w.h_mean = o->int_h / dur;
        w.x = o->int_x / dur;
        w.y = o->int_y / dur;
    } else {
        w.h_mean = o->sum_h / (double)o->points;
        w.x = o->sum_x / (double)o->points;
        w.y = o->sum_y / (double)o->points;
    }
    o->ring[o->windows % HS_OUTCOME_CAP] = w;
    o->windows++;
    hs_outcome_point p = o->prev;
    window_start(o, &p);
}

/* The j-th of the last n completed windows, j = 0 the oldest. */
static const hs_outcome_window *last_window(const hs_outcome *o, int n, int j)
{
    return &o->ring[(o->windows - n + j) % HS_OUTCOME_CAP];
}

typedef struct spread {
    double lo, hi;
} spread;

static void spread_add(spread *s, double v)
{
    s->lo = fmin(s->lo, v);
    s->hi = fmax(s->hi, v);
}

/* The ranges of the window statistics over the last n windows, and sums for means. */
typedef struct envelope {
    spread h_mean, h_min, h_max, psi_min, psi_max, gap_min;
    double mid_sum;      /* sum of the mid-times */
    double mean_sum;     /* sum of h_mean */
    double weighted_sum; /* sum of h_mean x duration */
    double duration;     /* sum of the durations */
} envelope;

static envelope envelope_of(const hs_outcome *o, int n)
{
    const spread none = {INFINITY, -INFINITY};
    envelope e = {none, none, none, none, none, none, 0, 0, 0, 0};
    for (int j = 0; j < n; j++) {
        const hs_outcome_window *w = last_window(o, n, j);
        spread_add(&e.h_mean, w->h_mean);
        spread_add(&e.h_min, w->h_min);
        spread_add(&e.h_max, w->h_max);
        spread_add(&e.psi_min, w->psi_min);
        spread_add(&e.psi_max, w->psi_max);
        spread_add(&e.gap_min, w->gap_min);
        double d = w->t_end - w->t_start;
        e.mid_sum += 0.5 * (w->t_start + w->t_end);
        e.mean_sum += w->h_mean;
        e.weighted_sum += w->h_mean * d;
        e.duration += d;
    }
    return e;
}

static double width(spread s)
{
    return s.hi - s.lo;
}

/* Whether the last K windows form a settled orbit. */
static int settled(const hs_outcome *o)
{
    const hs_outcome_opts *p = &o->opts;
    int K = p->settle_windows;
    if (o->windows < K) return 0;
    double span = last_window(o, K, K - 1)->t_end - last_window(o, K, 0)->t_start;
    if (span < p->min_span) return 0; /* too short a time to judge a slow approach by */
    envelope e = envelope_of(o, K);
    if (!(width(e.h_mean) < p->settle_h && width(e.h_min) < p->settle_h && width(e.h_max) < p->settle_h &&
          width(e.psi_min) < p->settle_psi && width(e.psi_max) < p->settle_psi))
        return 0;
    double tbar = e.mid_sum / K, hbar = e.mean_sum / K;
    double stt = 0, sth = 0;
    for (int j = 0; j < K; j++) {
        const hs_outcome_window *w = last_window(o, K, j);
        double dm = 0.5 * (w->t_start + w->t_end) - tbar;
        stt += dm * dm;
        sth += dm * (w->h_mean - hbar);
    }
    if (!(stt > 0)) return 0; /* no time passed: nothing to judge a drift by */
    return fabs(sth / stt) * span < p->settle_h;
}

static int sample_finite(const hs_outcome_sample *s)
{
    return isfinite(s->t) && isfinite(s->h) && isfinite(s->gap) && isfinite(s->psi) &&
           isfinite(s->x) && isfinite(s->y) && isfinite(s->phase);
}

hs_outcome_kind hs_outcome_feed(hs_outcome *o, const hs_outcome_sample *s)
{
    if (o->kind != HS_OUTCOME_RUNNING) return o->kind;
    if (!sample_finite(s) || (o->samples > 0 && s->t < o->last.t)) {
        o->ignored++;
        return o->kind;
    }
    o->samples++;
    o->last = *s;
    if (s->gap < o->opts.collide_gap) return decide(o, HS_OUTCOME_COLLIDED, s->t);
    if (s->h > o->opts.escape_height) return decide(o, HS_OUTCOME_ESCAPED, s->t);

    hs_outcome_point q = {.t = s->t, .h = s->h, .gap = s->gap, .psi = s->psi, .x = s->x, .y = s->y};
    if (o->samples == 1) {
        o->phase0 = s->phase;
        window_start(o, &q);
        return HS_OUTCOME_RUNNING;
    }
    q.u = fabs(s->phase - o->phase0);
    long before = o->windows;
    double cycle = o->opts.cycle;
    /* the previous point lies before the next boundary, so 0 < f <= 1 */
    for (double b = (double)(o->windows + 1) * cycle; q.u >= b; b = (double)(o->windows + 1) * cycle) {
        const hs_outcome_point *a = &o->prev;
        double f = (b - a->u) / (q.u - a->u);
        hs_outcome_point m = {.t = a->t + f * (q.t - a->t), .h = a->h + f * (q.h - a->h),
                              .gap = a->gap + f * (q.gap - a->gap), .psi = a->psi + f * (q.psi - a->psi),
                              .x = a->x + f * (q.x - a->x), .y = a->y + f * (q.y - a->y), .u = b};
        window_add(o, &m);
        window_close(o);
    }
    window_add(o, &q);
    if (o->windows > before && s->t >= o->opts.min_time && settled(o))
        return decide(o, HS_OUTCOME_ACCUMULATING, s->t);
    return HS_OUTCOME_RUNNING;
}

hs_outcome_kind hs_outcome_finish(hs_outcome *o)
{
    if (o->kind == HS_OUTCOME_RUNNING) decide(o, HS_OUTCOME_UNDECIDED, o->samples ? o->last.t : NAN);
    return o->kind;
}

/* The orbit of the centroids of the last n windows (n >= 3). */
static void orbit(const hs_outcome *o, int n, hs_outcome_summary *out)
{
    double arc = 0, first = 0, lastc = 0, turn = 0, heading = 0;
    int headed = 0;
    for (int j = 0; j + 1 < n; j++) {
        const hs_outcome_window *a = last_window(o, n, j), *b = last_window(o, n, j + 1);
        double dx = b->x - a->x, dy = b->y - a->y, c = hypot(dx, dy);
        arc += c;
        if (j == 0) first = c;
        lastc = c;
        if (c == 0) continue;
        double th = atan2(dy, dx);
        if (headed) {
            double d = remainder(th - heading, 2.0 * M_PI);
            turn += d;
        }
        heading = th;
        headed = 1;
    }
    out->orbit_centre[0] = out->orbit_centre[1] = out->orbit_fit_radius = NAN;
    out->orbit_turn = turn;
    if (arc == 0) {
        out->orbit_radius = 0;
        return;
    }
    if (fabs(turn) < HS_OUTCOME_STRAIGHT_TURN) {
        out->orbit_radius = INFINITY;
        out->orbit_straight = 1;
        return;
    }
    out->orbit_radius = (arc - 0.5 * (first + lastc)) / fabs(turn);

    /* Kasa fit about the mean: u^2 + v^2 + A u + B v + C = 0, C = -mean(u^2 + v^2) */
    double mx = 0, my = 0;
    for (int j = 0; j < n; j++) {
        mx += last_window(o, n, j)->x;
        my += last_window(o, n, j)->y;
    }
    mx /= n;
    my /= n;
    double suu = 0, suv = 0, svv = 0, suz = 0, svz = 0, sz = 0;
    for (int j = 0; j < n; j++) {
        double u = last_window(o, n, j)->x - mx, v = last_window(o, n, j)->y - my, z = u * u + v * v;
        suu += u * u;
        suv += u * v;
        svv += v * v;
        suz += u * z;
        svz += v * z;
        sz += z;
    }
    double det = suu * svv - suv * suv;
    if (!(det > 1e-14 * (suu * svv))) return; /* collinear */
    double A = (-suz * svv + svz * suv) / det, B = (-svz * suu + suz * suv) / det, C = -sz / n;
    out->orbit_centre[0] = mx - 0.5 * A;
    out->orbit_centre[1] = my - 0.5 * B;
    out->orbit_fit_radius = sqrt(fmax(0.25 * (A * A + B * B) - C, 0));
}

void hs_outcome_summarize(const hs_outcome *o, hs_outcome_summary *out)
{
    memset(out, 0, sizeof *out);
    out->kind = o->kind;
    out->t_decided = o->t_decided;
    out->windows_total = o->windows;
    out->samples = o->samples;
    out->ignored = o->ignored;
    out->last = o->last;
    int n = o->windows < o->opts.settle_windows ? (int)o->windows : o->opts.settle_windows;
    out->windows = n;
    out->h_min = out->h_max = out->h_mean = out->psi_min = out->psi_max = out->gap_min = NAN;
    out->period = out->orbit_radius = out->orbit_fit_radius = out->orbit_turn = NAN;
    out->orbit_centre[0] = out->orbit_centre[1] = NAN;
    if (n == 0) return;
    envelope e = envelope_of(o, n);
    out->h_min = e.h_min.lo;
    out->h_max = e.h_max.hi;
    out->psi_min = e.psi_min.lo;
    out->psi_max = e.psi_max.hi;
    out->gap_min = e.gap_min.lo;
    out->h_mean = e.duration > 0 ? e.weighted_sum / e.duration : e.mean_sum / n;
    out->period = e.duration / n; /* the windows are contiguous */
    if (n >= 3) orbit(o, n, out);
}

int hs_outcome_has_orbit(const hs_outcome_summary *s)
{
    if (!isfinite(s->orbit_radius)) return 0;
    if (s->kind == HS_OUTCOME_ACCUMULATING) return 1;
    return s->kind == HS_OUTCOME_UNDECIDED && fabs(s->orbit_turn) >= 2 * M_PI;
}

/* ---- checkpoints ---- */

enum { XFER_COUNT, XFER_SAVE, XFER_LOAD };

typedef struct xfer {
    int mode;
    double *dst;       /* save */
    const double *src; /* load */
    int i;
    int bad; /* load: an integer field was not an integer in range */
} xfer;

static void xd(xfer *x, double *v)
{
    if (x->mode == XFER_SAVE) x->dst[x->i] = *v;
    else if (x->mode == XFER_LOAD) *v = x->src[x->i];
    x->i++;
}

/* An integer field in [lo, hi], carried as a double (exact below 2^53). */
static void xl(xfer *x, long *v, double lo, double hi)
{
    if (x->mode == XFER_SAVE) {
        x->dst[x->i] = (double)*v;
    } else if (x->mode == XFER_LOAD) {
        double r = x->src[x->i];
        if (r >= lo && r <= hi && r == floor(r)) *v = (long)r;
        else x->bad = 1;
    }
    x->i++;
}

static void xi(xfer *x, int *v, double lo, double hi)
{
    long l = *v;
    xl(x, &l, lo, hi);
    if (x->mode == XFER_LOAD && !x->bad) *v = (int)l;
}

static void xpoint(xfer *x, hs_outcome_point *p)
{
    xd(x, &p->t); xd(x, &p->h); xd(x, &p->gap); xd(x, &p->psi);
    xd(x, &p->x); xd(x, &p->y); xd(x, &p->u);
}

static void xwindow(xfer *x, hs_outcome_window *w)
{
    xd(x, &w->t_start); xd(x, &w->t_end);
    xd(x, &w->h_min); xd(x, &w->h_max); xd(x, &w->h_mean);
    xd(x, &w->psi_min); xd(x, &w->psi_max); xd(x, &w->gap_min);
    xd(x, &w->x); xd(x, &w->y);
}

/* Every field of o, in one order for counting, saving and loading (after the header). */
static void transfer(xfer *x, hs_outcome *o)
{
    const double big = 9007199254740992.0; /* 2^53 */
    hs_outcome_opts *p = &o->opts;
    xd(x, &p->collide_gap); xd(x, &p->escape_height); xd(x, &p->cycle);
    xi(x, &p->settle_windows, 0, HS_OUTCOME_CAP);
    xd(x, &p->settle_h); xd(x, &p->settle_psi); xd(x, &p->min_time); xd(x, &p->min_span);
    int kind = (int)o->kind;
    xi(x, &kind, HS_OUTCOME_RUNNING, HS_OUTCOME_UNDECIDED);
    if (x->mode == XFER_LOAD && !x->bad) o->kind = (hs_outcome_kind)kind;
    xd(x, &o->t_decided);
    xl(x, &o->samples, 0, big);
    xl(x, &o->ignored, 0, big);
    hs_outcome_sample *s = &o->last;
    xd(x, &s->t); xd(x, &s->h); xd(x, &s->gap); xd(x, &s->psi);
    xd(x, &s->x); xd(x, &s->y); xd(x, &s->phase);
    xd(x, &o->phase0);
    xpoint(x, &o->prev);
    xwindow(x, &o->cur);
    xd(x, &o->int_h); xd(x, &o->int_x); xd(x, &o->int_y);
    xd(x, &o->sum_h); xd(x, &o->sum_x); xd(x, &o->sum_y);
    xl(x, &o->points, 0, big);
    xl(x, &o->windows, 0, big);
    for (int j = 0; j < HS_OUTCOME_CAP; j++) xwindow(x, &o->ring[j]);
}

enum { HEADER = 4 };

int hs_outcome_state_size(void)
{
    static hs_outcome scratch;
    xfer x = {.mode = XFER_COUNT};
    transfer(&x, &scratch);
    return HEADER + x.i;
}

void hs_outcome_save(const hs_outcome *o, double *out)
{
    hs_outcome copy = *o; /* transfer walks a mutable struct */
    out[0] = OUTCOME_MAGIC;
    out[1] = OUTCOME_VERSION;
    out[2] = hs_outcome_state_size();
    out[3] = HS_OUTCOME_CAP;
    xfer x = {.mode = XFER_SAVE, .dst = out + HEADER};
    transfer(&x, &copy);
}

hs_status hs_outcome_load(hs_outcome *o, const double *in, hs_error *err)
{
    if (in[0] != OUTCOME_MAGIC)
        return hs_error_set(err, HS_EINPUT, "outcome: checkpoint: not an outcome detector state (magic %g)", in[0]);
    if (in[1] != OUTCOME_VERSION)
        return hs_error_set(err, HS_EINPUT, "outcome: checkpoint: version %g, expected %g", in[1],
                            OUTCOME_VERSION);
    if (in[2] != hs_outcome_state_size() || in[3] != HS_OUTCOME_CAP)
        return hs_error_set(err, HS_EINPUT,
                            "outcome: checkpoint: %g doubles for %g windows, expected %d for %d", in[2],
                            in[3], hs_outcome_state_size(), HS_OUTCOME_CAP);
    hs_outcome tmp;
    memset(&tmp, 0, sizeof tmp);
    xfer x = {.mode = XFER_LOAD, .src = in + HEADER};
    transfer(&x, &tmp);
    if (x.bad) return hs_error_set(err, HS_EINPUT, "outcome: checkpoint: a count is not a whole number in range");
    hs_status st = check_opts(&tmp.opts, err);
    if (st) return st;
    if (tmp.kind == HS_OUTCOME_RUNNING && tmp.samples > 0 && tmp.points < 1)
        return hs_error_set(err, HS_EINPUT, "outcome: checkpoint: %ld samples but an empty window", tmp.samples);
    *o = tmp;
    return HS_OK;
}

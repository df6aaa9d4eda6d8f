/* run_dir.c - a run of a scene into its directory (see run_dir.h): the observer chain
 * (trajectory, outcome, checkpoint, the caller's), continuation, summary.json. */
#include "hookswim/run_dir.h"

#include "hookswim/checkpoint.h"
#include "hookswim/csv.h"
#include "hookswim/fileio.h"
#include "hookswim/lock.h"
#include "hookswim/steady.h"
#include "hookswim/vec3.h"

#include <cjson/cJSON.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

const char hs_run_columns[] =
    "t,x,y,z,eB_x,eB_y,eB_z,eP_x,eP_y,eP_z,psi,U_x,U_y,U_z,Omega_x,Omega_y,Omega_z,omega_M,"
    "n1,n2,n3,m1,m2,m3,phi_H,revolutions,eT_x,eT_y,eT_z,dt,newton,h,gap,roll";

/* a continuation that changed the scheme says so in DIR/scene.ini, after the scene */
#define RESUMED_MARK "; resumed at t = "

static double wall_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* What the observers share. */
typedef struct chain {
    const hs_run_opts *o;
    FILE *csv;
    long csv_bytes;       /* bytes written up to the last whole row */
    double duration, t_start, last_report;
    int io_error;         /* a row could not be written: the run stops */
    char io_msg[1024];    /* the first write error: file and reason */
    double newton_total;
    const hs_dynamics *d;
    int wall;
    double gap;           /* the last state's gap to the wall */
    int detect;           /* feed the outcome detector */
    hs_outcome outcome;
    hs_outcome_kind verdict;
    hs_state last;        /* the last state whose row is written: what a checkpoint saves */
    int have_last;
    int skip_step;        /* resumed: the checkpoint's state is observed again; skip it */
    int stopped;          /* the caller's observer or opts.stop ended the run */
    int caller_stopped;   /* the caller's observer did */
    double checkpoint_every, last_checkpoint, wall_before;
    int checkpoints;
    double checkpoint_t;  /* the time of the last checkpoint written; NAN: none */
    char *scene;          /* the resolved scene's "key = value" lines, for the checkpoint */
    hs_status ckpt_st;    /* the first checkpoint failure */
    hs_error ckpt_err;
} chain;

static int stop_asked(const chain *c) { return c->o->stop && *c->o->stop; }

/* DIR/checkpoint from the last state whose row is written. */
static void write_checkpoint(chain *c)
{
    if (!c->have_last) return;
    char path[4200];
    snprintf(path, sizeof path, "%s/checkpoint", c->o->dir);
    int n = hs_outcome_state_size();
    double *extra = malloc(sizeof(double) * (size_t)n);
    hs_checkpoint ck = {.state = c->last, .csv_bytes = c->csv_bytes,
                        .wall_seconds = c->wall_before + wall_now() - c->t_start,
                        .newton_total = c->newton_total, .n_extra = n, .extra = extra, .scene = c->scene};
    hs_error e;
    hs_status st;
    if (!extra) {
        st = hs_error_set(&e, HS_ENOMEM, "checkpoint: out of memory");
    } else {
        hs_outcome_save(&c->outcome, extra);
        st = hs_checkpoint_write(path, &ck, &e);
    }
    free(extra);
    if (st && !c->ckpt_st) {
        c->ckpt_st = st;
        c->ckpt_err = e;
    }
    if (!st) {
        c->checkpoints++;
        c->checkpoint_t = ck.state.t;
    }
    c->last_checkpoint = wall_now();
}

static void report_progress(chain *c, const hs_state *s, double now)
{
    hs_run_progress p = {.t = s->t, .duration = c->duration, .step = s->step, .elapsed = now - c->t_start,
                         .wall = c->wall, .h = s->x[2], .gap = c->gap};
    c->o->progress(&p, c->o->progress_user);
    c->last_report = now;
}

/* The chain: one row per state (lab-frame position, axes and velocities; hook state;
 * flagellum axis), then the outcome detector, the caller's observer, the progress and
 * the checkpoint.  A failed row stops the run at the last whole one. */
static int observe(const hs_state *s, void *user)
{
    chain *c = user;
    if (s->step == c->skip_step) { /* a resumed run starting at step 0: that row is written */
        c->skip_step = -1;
        return c->stopped = stop_asked(c);
    }
    double eB[3] = {s->Q[0], s->Q[3], s->Q[6]}, eP[3] = {s->Q[1], s->Q[4], s->Q[7]};
    double U[3], W[3], eT[3];
    hs_m3_apply(U, s->Q, s->r.U);
    hs_m3_apply(W, s->Q, s->r.Omega);
    hs_m3_apply(eT, s->Q, s->pose.eT);
    c->gap = c->wall ? hs_dynamics_wall_gap(c->d, s->x, s->Q, &s->pose) : NAN;
    int n = fprintf(c->csv,
                    "%.10g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.10g,%.10g,%.10g,%.10g,"
                    "%.10g,%.10g,%.10g,%.10g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.10g,%.10g,%.10g,"
                    "%.10g,%.6g,%d,%.12g,%.12g,%.12g\n",
                    s->t, s->x[0], s->x[1], s->x[2], eB[0], eB[1], eB[2], eP[0], eP[1], eP[2], s->pose.psi,
                    U[0], U[1], U[2], W[0], W[1], W[2], s->r.omega_M, s->h.n[0], s->h.n[1], s->h.n[2],
                    s->h.m[0], s->h.m[1], s->h.m[2], s->h.phi, s->h.phi / (2 * M_PI), eT[0], eT[1], eT[2],
                    s->dt, s->newton, c->wall ? s->x[2] : NAN, c->gap, s->roll);
    long pos = -1;
    if (n < 0 || fflush(c->csv) || (pos = ftell(c->csv)) < 0) {
        snprintf(c->io_msg, sizeof c->io_msg, "%s/trajectory.csv: %s", c->o->dir, strerror(errno));
        c->io_error = 1;
        return 1;
    }
    c->csv_bytes = pos;
    c->newton_total += s->newton;
    if (c->detect && c->verdict == HS_OUTCOME_RUNNING) {
        const hs_outcome_sample smp = {.t = s->t, .h = s->x[2], .gap = c->gap, .psi = s->pose.psi,
                                       .x = s->x[0], .y = s->x[1], .phase = s->roll};
        c->verdict = hs_outcome_feed(&c->outcome, &smp);
    }
    c->last = *s;
    c->have_last = 1;
    int caller_stop = c->o->observer ? c->o->observer(s, c->o->observer_user) : 0;
    double now = wall_now();
    if (c->o->progress && (now - c->last_report > 1.0 || s->t >= c->duration)) report_progress(c, s, now);
    /* one at t = 0 too: whatever fails later (a full disk), a whole checkpoint is there */
    if (s->step == 0 || (c->checkpoint_every > 0 && now - c->last_checkpoint >= c->checkpoint_every))
        write_checkpoint(c);
    c->caller_stopped |= caller_stop != 0;
    c->stopped = caller_stop || stop_asked(c);
    return c->stopped || c->verdict != HS_OUTCOME_RUNNING;
}

/* The body orientation of initial.angle, initial.azimuth and initial.roll: columns e^B,
 * e^perp (level, then turned about e^B by the roll), e^B x e^perp. */
static void initial_orientation(const hs_scene *sc, double Q[9])
{
    double al = sc->initial.angle * M_PI / 180, az = sc->initial.azimuth * M_PI / 180,
           ro = sc->initial.roll * M_PI / 180;
    double eB[3] = {cos(al) * cos(az), cos(al) * sin(az), sin(al)}, eL[3] = {-sin(az), cos(az), 0}, eL3[3];
    double eP[3], e3[3];
    hs_v3_cross(eL3, eB, eL);
    for (int a = 0; a < 3; a++) eP[a] = cos(ro) * eL[a] + sin(ro) * eL3[a];
    hs_v3_cross(e3, eB, eP);
    for (int a = 0; a < 3; a++) {
        Q[3 * a] = eB[a];
        Q[3 * a + 1] = eP[a];
        Q[3 * a + 2] = e3[a];
    }
}

/* The hook at t = 0 as initial.hook says (the steady state of the free swimmer). */
static hs_status initial_hook(const hs_scene *sc, const hs_swimmer *s, const hs_bem_opts *o,
                              hs_hook_state *h, hs_error *err)
{
    *h = (hs_hook_state){{0, 0, 0}, {1e-3, 0, -sc->swimmer.motor_torque}, sc->initial.phase};
    if (sc->swimmer.hook_model == HS_HOOK_RIGID) {
        h->m[0] = 0;
        return HS_OK;
    }
    if (sc->initial.hook == HS_INITIAL_GIVEN) {
        memcpy(h->n, sc->initial.force, sizeof h->n);
        h->m[0] = sc->initial.moment[0];
        h->m[1] = sc->initial.moment[1];
    } else if (sc->initial.hook == HS_INITIAL_STEADY) {
        hs_dynamics *fd = NULL; /* the steady state is the free swimmer's */
        hs_bem_opts fo = *o;
        fo.wall = 0;
        hs_steady res;
        int newton = 0;
        const hs_hook_state guess = hs_steady_default_guess();
        const hs_swimmer_params *p = &sc->swimmer;
        hs_status st = hs_dynamics_create(s, &fo, &fd, err);
        if (!st) st = hs_steady_continue(fd, p->hook_gamma, p->hook_length, p->hook_stiffness, 1.0, &guess,
                                         &res, &newton, err);
        hs_dynamics_free(fd);
        if (st) return st;
        *h = res.h;
        h->phi = sc->initial.phase; /* the steady state's is 0 */
    }
    return HS_OK;
}

/* The state at t = 0 of a new run: the scene's position, orientation and hook, clear of
 * the wall. */
static hs_status initial_state(const hs_scene *sc, const hs_swimmer *s, const hs_bem_opts *o, hs_dynamics *d,
                               hs_state *state, hs_error *err)
{
    hs_hook_state h;
    double x0[3] = {sc->initial.position[0], sc->initial.position[1], sc->initial.position[2]}, Q0[9];
    if (o->wall) x0[2] = sc->initial.height;
    initial_orientation(sc, Q0);
    hs_status st = initial_hook(sc, s, o, &h, err);
    if (st) return st;
    if (o->wall) { /* the swimmer must start clear of the wall */
        hs_hook_pose p0;
        if ((st = hs_dynamics_pose(d, &h, &p0, NULL, err))) return st;
        double gap0 = hs_dynamics_wall_gap(d, x0, Q0, &p0);
        if (!(gap0 > sc->run.collide_gap))
            return hs_error_set(err, HS_EINPUT, "at t = 0 the swimmer's gap to the wall is %.4g abar, not above "
                                "run.collide_gap = %g: raise initial.height (%g) or change initial.angle (%g "
                                "degrees)", gap0, sc->run.collide_gap, sc->initial.height, sc->initial.angle);
    }
    return hs_state_init(d, x0, Q0, &h, state, err);
}

/* Begins DIR/trajectory.csv afresh, its header written; *bytes (if not NULL) its length. */
static FILE *begin_trajectory(const char *path, long *bytes, hs_error *err)
{
    FILE *f = fopen(path, "w");
    long n = 0;
    if (!f || fprintf(f, "%s\n", hs_run_columns) < 0 || fflush(f) || (n = ftell(f)) < 0) {
        hs_error_set(err, HS_EIO, "cannot write %s: %s", path, strerror(errno));
        if (f) fclose(f);
        return NULL;
    }
    if (bytes) *bytes = n;
    return f;
}

/* Cuts DIR/trajectory.csv back to the checkpoint's length and opens it for appending. */
static FILE *reopen_trajectory(const char *path, long bytes, hs_error *err)
{
    struct stat sb;
    if (stat(path, &sb)) {
        hs_error_set(err, HS_EINPUT, "%s: %s", path, strerror(errno));
        return NULL;
    }
    if (sb.st_size < bytes) {
        hs_error_set(err, HS_EINPUT, "%s has %lld bytes, fewer than the %ld of the checkpoint", path,
                     (long long)sb.st_size, bytes);
        return NULL;
    }
    FILE *f = fopen(path, "r+");
    int last = EOF; /* the checkpoint's length must end a row of this file */
    if (f && bytes > 0 && !fseek(f, bytes - 1, SEEK_SET)) last = fgetc(f);
    if (f && last != '\n') {
        hs_error_set(err, HS_EINPUT, "%s does not end a row at byte %ld of the checkpoint: not this run's "
                     "trajectory", path, bytes);
        fclose(f);
        return NULL;
    }
    if (!f || ftruncate(fileno(f), bytes) || fseek(f, 0, SEEK_END)) { /* not a trajectory to go on with */
        hs_error_set(err, HS_EINPUT, "%s: %s", path, strerror(errno));
        if (f) fclose(f);
        return NULL;
    }
    return f;
}

const char *const hs_run_resume_keys[] = {"time.duration", "run.checkpoint_every", "time.geometry", "render.*", NULL};

int hs_run_resume_may_change(const char *key)
{
    for (int i = 0; hs_run_resume_keys[i]; i++) {
        const char *k = hs_run_resume_keys[i];
        size_t n = strlen(k);
        if (n > 1 && k[n - 1] == '*' ? !strncmp(key, k, n - 1) && key[n - 1] : !strcmp(key, k)) return 1;
    }
    return 0;
}

void hs_run_resume_keys_text(char *buf, size_t n)
{
    size_t used = 0;
    if (n) buf[0] = '\0';
    for (int i = 0; hs_run_resume_keys[i] && used < n; i++) {
        const char *sep = i == 0 ? "" : hs_run_resume_keys[i + 1] ? ", " : " and ";
        int w = snprintf(buf + used, n - used, "%s%s", sep, hs_run_resume_keys[i]);
        used += w > 0 ? (size_t)w : 0;
    }
}

/* The resolved scene as "key = value" lines, every key (malloc'd; NULL: out of memory):
 * what the checkpoint keeps, so that a continuation can tell it goes on with the same model. */
static char *scene_lines(const hs_scene *sc)
{
    char *buf = NULL, v[128];
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return NULL;
    for (int i = 0; i < hs_scene_key_count(); i++) {
        hs_scene_value(sc, hs_scene_key_name(i), v, sizeof v);
        fprintf(f, "%s = %s\n", hs_scene_key_name(i), v);
    }
    fclose(f);
    return buf;
}

/* Whether the checkpoint ck belongs to the scene sc it is resumed with: every key but
 * those a continuation may change as the checkpoint's run had it, and the checkpoint's
 * time within that run's duration.  A checkpoint written before it kept the scene is
 * taken as it is (*unchecked set). */
static hs_status check_resume(const hs_checkpoint *ck, const hs_scene *sc, const char *ckpt_path, int *unchecked,
                              hs_error *err)
{
    *unchecked = !ck->scene;
    if (!ck->scene) return HS_OK;
    double duration = NAN;
    for (const char *p = ck->scene; *p;) {
        size_t len = strcspn(p, "\n");
        char line[512], v[128];
        snprintf(line, sizeof line, "%.*s", (int)(len < sizeof line ? len : sizeof line - 1), p);
        p += len + (p[len] == '\n');
        char *eq = strstr(line, " = ");
        if (!eq) return hs_error_set(err, HS_EINPUT, "%s: scene record '%s': expected KEY = VALUE", ckpt_path, line);
        *eq = 0;
        const char *key = line, *then = eq + 3;
        if (hs_scene_value(sc, key, v, sizeof v))
            return hs_error_set(err, HS_EINPUT, "%s: the run had %s = %s, a key this build does not know", ckpt_path,
                                key, then);
        if (!strcmp(key, "time.duration")) duration = strtod(then, NULL);
        if (strcmp(v, then) && !hs_run_resume_may_change(key))
            return hs_error_set(err, HS_EINPUT, "%s: %s = %s, but the checkpoint's run had %s = %s: a continuation "
                                "goes on with the same model (only time.duration, run.checkpoint_every, "
                                "time.geometry and render.* may change)", sc->source, key, v, key, then);
    }
    if (!(ck->state.t <= duration * (1 + 1e-9)))
        return hs_error_set(err, HS_EINPUT, "%s: t = %.17g is past the time.duration = %.10g of the run that wrote "
                            "it: not this run's state", ckpt_path, ck->state.t, duration);
    return HS_OK;
}

/* Removes dir/name if it is there. */
static hs_status remove_stale(const char *dir, const char *name, hs_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (!remove(path) || errno == ENOENT) return HS_OK;
    return hs_error_set(err, HS_EIO, "cannot remove %s: %s", path, strerror(errno));
}

/* The "; resumed at" lines of the scene file at path (what earlier continuations changed),
 * as one string to append to the scene rewritten; "" when none; NULL: out of memory. */
static char *resume_history(const char *path)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *out = open_memstream(&buf, &len), *f = fopen(path, "r");
    char line[1024];
    while (out && f && fgets(line, sizeof line, f))
        if (!strncmp(line, RESUMED_MARK, strlen(RESUMED_MARK))) fputs(line, out);
    if (f) fclose(f);
    if (out) fclose(out);
    return buf;
}

/* DIR/scene.ini: the resolved scene, then what continuations changed (history, and this
 * one's change of time.geometry or new trajectory at t). */
static hs_status write_scene(const hs_scene *sc, const char *dir, const char *history, const char *geometry_before,
                             int new_trajectory, double t, hs_error *err)
{
    char *buf = NULL, path[4200];
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return hs_error_set(err, HS_ENOMEM, "%s/scene.ini: out of memory", dir);
    hs_scene_write(sc, f);
    if (history) fputs(history, f);
    if (geometry_before) {
        char now[32];
        hs_scene_value(sc, "time.geometry", now, sizeof now);
        fprintf(f, RESUMED_MARK "%.10g with time.geometry = %s (it was %s before)\n", t, now, geometry_before);
    }
    if (new_trajectory)
        fprintf(f, RESUMED_MARK "%.10g with a new trajectory.csv: the rows before it were not kept\n", t);
    fclose(f);
    snprintf(path, sizeof path, "%s/scene.ini", dir);
    hs_status st = buf ? hs_file_write_atomic(path, buf, len, err) : hs_error_set(err, HS_ENOMEM, "out of memory");
    free(buf);
    return st;
}

const char *const hs_run_last_tau_keys[5] = {"h_min", "h_max", "psi_min", "psi_max", "gap_min"};

hs_status hs_run_last_tau(const char *path, double out[5], hs_error *err)
{
    static const char *const names[4] = {"t", "h", "psi", "gap"};
    hs_csv t;
    hs_status st = hs_csv_read(path, names, 4, 0, &t, err);
    if (st) return st;
    if (!t.rows) {
        hs_csv_free(&t);
        return hs_error_set(err, HS_EINPUT, "%s: no rows", path);
    }
    double hmin = INFINITY, hmax = -INFINITY, pmin = INFINITY, pmax = -INFINITY, gmin = INFINITY;
    const double tend = t.v[4 * (t.rows - 1)];
    for (long r = 0; r < t.rows; r++) {
        const double *v = t.v + 4 * r;
        if (v[0] < tend - 1) continue;
        hmin = fmin(hmin, v[1]), hmax = fmax(hmax, v[1]);
        pmin = fmin(pmin, v[2]), pmax = fmax(pmax, v[2]);
        if (v[0] < tend - 0.05) gmin = fmin(gmin, v[3]);
    }
    if (isinf(gmin))
        for (long r = 0; r < t.rows; r++) gmin = fmin(gmin, t.v[4 * r + 3]);
    hs_csv_free(&t);
    out[0] = hmin, out[1] = hmax, out[2] = pmin, out[3] = pmax, out[4] = gmin;
    return HS_OK;
}

static void add_outcome(cJSON *root, const chain *c, const char *trajectory)
{
    hs_outcome_summary os;
    hs_outcome_summarize(&c->outcome, &os);
    cJSON_AddStringToObject(root, "outcome", hs_outcome_name(c->verdict));
    cJSON *o = cJSON_AddObjectToObject(root, "near_wall");
    cJSON_AddNumberToObject(o, "t_decided", os.t_decided);
    cJSON_AddNumberToObject(o, "periods", os.windows);
    cJSON_AddNumberToObject(o, "period", os.period);
    cJSON_AddNumberToObject(o, "h_min", os.h_min);
    cJSON_AddNumberToObject(o, "h_max", os.h_max);
    cJSON_AddNumberToObject(o, "h_mean", os.h_mean);
    cJSON_AddNumberToObject(o, "psi_min", os.psi_min);
    cJSON_AddNumberToObject(o, "psi_max", os.psi_max);
    cJSON_AddNumberToObject(o, "gap_min", os.gap_min);
    if (hs_outcome_has_orbit(&os)) cJSON_AddNumberToObject(o, "orbit_radius", os.orbit_radius);
    else cJSON_AddNullToObject(o, "orbit_radius");
    if (isfinite(os.orbit_turn)) cJSON_AddNumberToObject(o, "orbit_turn", os.orbit_turn);
    else cJSON_AddNullToObject(o, "orbit_turn");
    cJSON_AddStringToObject(o, "orbit_measured",
                            "the x-y path of the periods' centroids: its length over the heading turned (orbit_turn, "
                            "rad); given only for an orbit: accumulating, or undecided having turned a full circle");
    cJSON_AddNumberToObject(o, "h_end", c->last.x[2]);
    cJSON_AddNumberToObject(o, "gap_end", c->gap);
    cJSON_AddStringToObject(o, "over", "the last run.settle_windows periods (turns of the flagellum in the lab "
                                       "frame) before the verdict or the end");
    double lt[5];
    hs_error e;
    if (!hs_run_last_tau(trajectory, lt, &e)) { /* else the section goes without it */
        cJSON *l = cJSON_AddObjectToObject(o, "last_tau");
        for (int k = 0; k < 5; k++) cJSON_AddNumberToObject(l, hs_run_last_tau_keys[k], lt[k]);
        cJSON_AddStringToObject(l, "over", "the trajectory's last tau-bar; gap_min before its last 0.05 tau-bar "
                                           "(not the contact itself)");
    }
}

/* The timings of this part: where the solver's time went. */
static void add_timing(cJSON *root, const hs_dynamics *d, int resumed, int steps_here)
{
    double tt[3], img_s;
    long calls = hs_dynamics_totals(d, tt), img = hs_dynamics_wall_totals(d, &img_s);
    cJSON *tm = cJSON_AddObjectToObject(root, "timing");
    cJSON_AddStringToObject(tm, "over", resumed ? "this resumed part" : "the run");
    cJSON_AddNumberToObject(tm, "bem_solves", (double)calls);
    cJSON_AddNumberToObject(tm, "rod_seconds", tt[0]);
    cJSON_AddNumberToObject(tm, "assembly_seconds", tt[1]);
    cJSON_AddNumberToObject(tm, "lu_solve_seconds", tt[2]);
    long refined, factorised = hs_dynamics_solver_counts(d, &refined);
    cJSON_AddNumberToObject(tm, "factorisations", (double)factorised);
    cJSON_AddNumberToObject(tm, "refined_solves", (double)refined);
    cJSON_AddNumberToObject(tm, "wall_image_assemblies", (double)img);
    cJSON_AddNumberToObject(tm, "wall_image_seconds", img_s);
    cJSON_AddNumberToObject(tm, "solves_per_step", steps_here > 0 ? (double)calls / steps_here : 0);
    hs_solver_stats ks;
    hs_dynamics_solver_stats(d, &ks);
    cJSON_AddNumberToObject(tm, "gmres_solves", (double)ks.solves);
    cJSON_AddNumberToObject(tm, "gmres_iterations_per_solve", ks.solves > 0 ? (double)ks.iterations / ks.solves : 0);
    cJSON_AddNumberToObject(tm, "gmres_preconditioners", (double)ks.preconditioners);
    cJSON_AddNumberToObject(tm, "gmres_fallbacks", (double)ks.fallbacks);
}

hs_status hs_run_dir(const hs_scene *sc, const hs_run_opts *o, hs_run_report *rep, hs_error *err)
{
    memset(rep, 0, sizeof *rep);
    rep->status = "failed";
    rep->checkpoint_t = NAN;
    const char *dir = o->dir;
    char ckpt_path[4200], path[4200], scene_path[4200];
    snprintf(ckpt_path, sizeof ckpt_path, "%s/checkpoint", dir);
    snprintf(path, sizeof path, "%s/trajectory.csv", dir);
    snprintf(scene_path, sizeof scene_path, "%s/scene.ini", dir);
    int lock_fd = o->have_lock ? o->lock_fd : -1;
    hs_status st = o->have_lock ? HS_OK : hs_lock_dir(dir, &lock_fd, NULL, err);
    if (st) return st;
    int own_lock = !o->have_lock;
    hs_swimmer *s = NULL;
    hs_dynamics *d = NULL;
    hs_checkpoint ck = {0};
    char *history = NULL;
    cJSON *root = NULL;
    hs_bem_opts bo = hs_bem_opts_default();
    bo.layer = sc->quad;
    bo.wall = sc->wall.enabled;
    hs_outcome_opts oo = hs_outcome_opts_default();
    oo.collide_gap = sc->run.collide_gap;
    oo.escape_height = sc->run.escape_height;
    oo.settle_windows = sc->run.settle_windows;
    oo.settle_h = sc->run.settle_h;
    oo.settle_psi = sc->run.settle_psi;
    oo.min_time = sc->run.settle_after;
    oo.min_span = sc->run.settle_span;
    chain c = {.o = o, .duration = sc->time.duration, .t_start = wall_now(), .wall = bo.wall, .skip_step = -1,
               .detect = bo.wall, .checkpoint_every = sc->run.checkpoint_every, .checkpoint_t = NAN,
               .scene = scene_lines(sc)};
    c.last_checkpoint = c.t_start;
    if (!c.scene) {
        st = hs_error_set(err, HS_ENOMEM, "run: out of memory");
        goto end;
    }
    if ((st = hs_outcome_init(&c.outcome, &oo, err))) goto end;
    int unchecked = 0;
    if (o->resume) {
        if ((st = hs_checkpoint_read(ckpt_path, &ck, err))) {
            if (st == HS_EIO) st = HS_EINPUT; /* no checkpoint to go on from: the input's fault */
            goto end;
        }
        hs_error oe = {0};
        if (ck.n_extra != hs_outcome_state_size() || hs_outcome_load(&c.outcome, ck.extra, &oe)) {
            st = hs_error_set(err, HS_EINPUT, "%s: the outcome detector's state (%d numbers, this build takes %d): %s",
                              ckpt_path, ck.n_extra, hs_outcome_state_size(),
                              ck.n_extra != hs_outcome_state_size() ? "wrong size" : oe.msg);
            goto end;
        }
        if ((st = check_resume(&ck, sc, ckpt_path, &unchecked, err))) goto end;
        rep->resume_unchecked = unchecked;
        c.checkpoint_t = ck.state.t;
        /* the verdict so far (a run that ended decided stays decided) */
        hs_outcome_summary os;
        hs_outcome_summarize(&c.outcome, &os);
        c.verdict = os.kind == HS_OUTCOME_UNDECIDED ? HS_OUTCOME_RUNNING : os.kind;
        if (!(history = resume_history(scene_path))) {
            st = hs_error_set(err, HS_ENOMEM, "run: out of memory");
            goto end;
        }
    }
    if ((st = hs_swimmer_create(&sc->swimmer, &s, err)) || (st = hs_dynamics_create(s, &bo, &d, err))) goto end;
    hs_dynamics_set_solver(d, (hs_solver)sc->solver.method);
    c.d = d;
    hs_state state;
    if (o->resume) {
        if ((st = hs_state_check(d, &ck.state, err))) {
            char m[sizeof err->msg];
            snprintf(m, sizeof m, "%s", err->msg);
            st = hs_error_set(err, HS_EINPUT, "%s: not a state of this run: %s", ckpt_path, m);
            goto end;
        }
        state = ck.state;
    } else if ((st = initial_state(sc, s, &bo, d, &state, err))) {
        goto end;
    }
    /* a continuation's trajectory, cut back to the checkpoint (no row the checkpoint
     * vouches for is lost), or, a new one asked for, none there: the last of the input's
     * checks */
    const int new_csv = o->resume && o->resume_new_trajectory;
    struct stat tb;
    if (new_csv && !stat(path, &tb)) {
        st = hs_error_set(err, HS_EINPUT, "%s exists: a new trajectory is begun only where the old one is gone "
                          "(a continuation without it goes on with this one)", path);
        goto end;
    }
    if (o->resume && !new_csv && !(c.csv = reopen_trajectory(path, ck.csv_bytes, err))) {
        rep->trajectory_missing = stat(path, &tb) && errno == ENOENT;
        st = err->status;
        goto end;
    }
    /* the input holds: from here on the directory changes */
    if (o->started) o->started(o->started_user);
    if ((st = write_scene(sc, dir, history, o->resume ? o->geometry_before : NULL, new_csv, ck.state.t, err)))
        goto end;
    if (new_csv && !(c.csv = begin_trajectory(path, &ck.csv_bytes, err))) {
        st = err->status;
        goto end;
    }
    if (o->resume) {
        c.csv_bytes = ck.csv_bytes;
        c.wall_before = ck.wall_seconds;
        c.newton_total = ck.newton_total;
        c.last = state;
        c.have_last = 1;
        c.skip_step = state.step == 0 ? 0 : -1;
        if (bo.wall) c.gap = hs_dynamics_wall_gap(d, state.x, state.Q, &state.pose);
        /* the trajectory grows: an old summary must not call it completed, and a
         * movie.mp4.part left by a killed run (no index: unplayable) goes */
        char part[4200];
        snprintf(part, sizeof part, "%s/movie.mp4.part", dir);
        int had_part = access(part, F_OK) == 0;
        if ((st = remove_stale(dir, "summary.json", err)) || (st = remove_stale(dir, "movie.mp4.part", err))) goto end;
        rep->resumed = 1;
        rep->resumed_at = ck.state.t;
        rep->movie_part_removed = had_part;
        root = cJSON_CreateObject();
    } else {
        /* an earlier run's outputs: its checkpoint must not be resumed into this run, nor
         * its summary or movie stand beside this run's trajectory */
        if ((st = remove_stale(dir, "checkpoint", err)) || (st = remove_stale(dir, "summary.json", err)) ||
            (st = remove_stale(dir, "movie.mp4", err)))
            goto end;
        if (!(c.csv = begin_trajectory(path, NULL, err))) {
            st = err->status;
            goto end;
        }
        root = cJSON_CreateObject();
    }
    if (!root) {
        st = hs_error_set(err, HS_ENOMEM, "run: out of memory");
        goto end;
    }
    hs_stepper_opts so = hs_stepper_opts_default();
    so.dt = sc->time.dt;
    so.duration = sc->time.duration;
    so.scheme = (hs_scheme)sc->time.scheme;
    so.geometry = (hs_geometry)sc->time.geometry;
    so.adaptive = sc->time.adaptive;
    so.rtol = sc->time.rtol;
    so.atol = sc->time.atol;
    so.dt_max = sc->time.dt_max;
    so.ramp = sc->time.ramp;
    so.wall_image = (hs_wall_image)sc->time.wall_image;
    double c0 = (double)clock() / CLOCKS_PER_SEC;
    const double x0[3] = {state.x[0], state.x[1], state.x[2]};
    hs_error run_err = {0};
    hs_status run_st = c.verdict == HS_OUTCOME_RUNNING ? hs_run(d, &state, &so, observe, &c, &run_err) : HS_OK;
    /* the last state, whatever ended the run (before the verdict "undecided", so that a
     * resumed run with a longer time.duration goes on deciding) */
    write_checkpoint(&c);
    if (!run_st && c.detect && c.verdict == HS_OUTCOME_RUNNING && !c.stopped && !c.io_error &&
        state.t >= so.duration * (1 - 1e-12))
        c.verdict = hs_outcome_finish(&c.outcome);
    /* even a cut step's predicted pose reached through the wall: the swimmer hit it */
    int hit = run_st == HS_EWALL && c.detect;
    char hit_msg[sizeof run_err.msg] = "";
    if (hit) {
        c.verdict = HS_OUTCOME_COLLIDED;
        snprintf(hit_msg, sizeof hit_msg, "%s", run_err.msg);
        run_st = HS_OK;
    }
    double cpu = (double)clock() / CLOCKS_PER_SEC - c0, wall = wall_now() - c.t_start;
    if (fclose(c.csv) && !c.io_error) {
        snprintf(c.io_msg, sizeof c.io_msg, "%.900s: %s", path, strerror(errno));
        c.io_error = 1;
    }
    c.csv = NULL;
    /* the caller's part (its movie closed, so that it plays after an interruption) */
    cJSON *tail = cJSON_CreateObject(); /* the caller's fields, last in the summary */
    if (!tail) {
        st = hs_error_set(err, HS_ENOMEM, "run: out of memory");
        goto end;
    }
    if (o->finish) {
        hs_error ferr;
        hs_status fst = o->finish(tail, o->finish_user, &ferr);
        if (fst && !run_st) {
            run_st = fst;
            run_err = ferr;
        }
    }
    rep->status = run_st ? "failed" : c.io_error ? "io-error" : stop_asked(&c) || c.caller_stopped ? "interrupted"
                                                                                                 : "completed";
    cJSON_AddStringToObject(root, "status", rep->status);
    if (run_st) cJSON_AddStringToObject(root, "error", run_err.msg);
    else if (c.io_error) cJSON_AddStringToObject(root, "error", c.io_msg);
    if (c.detect) add_outcome(root, &c, path);
    if (hit) cJSON_AddStringToObject(root, "collision", hit_msg);
    cJSON_AddNumberToObject(root, "t_end", state.t);
    cJSON_AddNumberToObject(root, "steps", state.step);
    cJSON_AddNumberToObject(root, "step_cuts", state.cuts);
    cJSON_AddNumberToObject(root, "steps_rejected", state.rejected);
    cJSON_AddNumberToObject(root, "jacobians", state.jacobians);
    cJSON_AddNumberToObject(root, "newton_per_step", state.step ? c.newton_total / state.step : 0);
    cJSON_AddNumberToObject(root, "psi_end", state.pose.psi);
    if (!o->resume) {
        double disp[3];
        hs_v3_sub(disp, state.x, x0);
        cJSON_AddItemToObject(root, "displacement", cJSON_CreateDoubleArray(disp, 3));
        cJSON_AddNumberToObject(root, "mean_speed", state.t > 0 ? hs_v3_norm(disp) / state.t : 0);
    }
    double revs = state.h.phi / (2 * M_PI), wall_total = c.wall_before + wall;
    cJSON_AddNumberToObject(root, "motor_revolutions", revs);
    cJSON_AddNumberToObject(root, "cpu_seconds", cpu);
    cJSON_AddNumberToObject(root, "wall_seconds", wall_total);
    cJSON_AddNumberToObject(root, "wall_seconds_per_revolution", revs > 0 ? wall_total / revs : 0);
    cJSON_AddNumberToObject(root, "nodes", s->body.n_nodes + s->flag.n_nodes);
    cJSON_AddNumberToObject(root, "checkpoints", c.checkpoints);
    if (c.ckpt_st) cJSON_AddStringToObject(root, "checkpoint_error", c.ckpt_err.msg);
    if (o->resume) cJSON_AddNumberToObject(root, "resumed_at", ck.state.t);
    if (new_csv) cJSON_AddNumberToObject(root, "trajectory_from", ck.state.t);
    if (unchecked)
        cJSON_AddStringToObject(root, "resume_note", "the checkpoint was written before checkpoints kept the scene: "
                                                     "scene.ini was taken as the run's without a check");
    add_timing(root, d, o->resume, state.step - (o->resume ? ck.state.step : 0));
    while (tail->child) {
        cJSON *item = cJSON_DetachItemViaPointer(tail, tail->child);
        cJSON_AddItemToObject(root, item->string, item); /* the key is copied before the old one goes */
    }
    cJSON_Delete(tail);
    rep->state = state;
    rep->steps = state.step - (o->resume ? ck.state.step : 0);
    rep->detect = c.detect;
    rep->verdict = c.verdict;
    rep->checkpoints = c.checkpoints;
    rep->checkpoint_t = c.checkpoint_t;
    rep->last_row_t = c.last.t;
    if (c.ckpt_st) snprintf(rep->checkpoint_error, sizeof rep->checkpoint_error, "%s", c.ckpt_err.msg);
    if (c.io_error) snprintf(rep->io_error, sizeof rep->io_error, "%s", c.io_msg);
    /* the first failure is the run's: a full disk fails the trajectory before the summary */
    char *json = cJSON_Print(root);
    char spath[4200];
    snprintf(spath, sizeof spath, "%s/summary.json", dir);
    hs_error serr;
    hs_status sst = json ? hs_file_write_atomic(spath, json, strlen(json), &serr)
                         : hs_error_set(&serr, HS_ENOMEM, "%s: out of memory", spath);
    free(json);
    rep->summary_written = !sst;
    if (sst) snprintf(rep->summary_error, sizeof rep->summary_error, "%s", serr.msg);
    if (run_st) {
        st = run_st;
        *err = run_err;
    } else if (c.io_error) {
        st = hs_error_set(err, HS_EIO, "%s", c.io_msg);
    } else if (sst) {
        st = sst;
        *err = serr;
    }
end:
    if (c.csv) fclose(c.csv);
    cJSON_Delete(root);
    free(history);
    free(c.scene);
    hs_checkpoint_clear(&ck);
    hs_dynamics_free(d);
    hs_swimmer_free(s);
    if (own_lock) hs_lock_release(lock_fd);
    return st;
}

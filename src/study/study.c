/* study.c - a study's files: study.ini, the points' scenes and states, index.csv. */
#include "hookswim/study.h"

#include "hookswim/checkpoint.h"
#include "hookswim/dynamics.h"
#include "hookswim/fileio.h"
#include "hookswim/ini.h"
#include "hookswim/run_dir.h"
#include "hookswim/swimmer.h"
#include "hookswim/vec3.h"

#include <cJSON.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

enum { N_START = 9 }; /* the initial.* keys of a continued start */

typedef struct parse_ctx {
    hs_study *s;
    const char *path; /* study.ini */
    int have_vary, have_values;
} parse_ctx;

static int parse_values(const char *v, hs_study *s, char *msg, size_t n)
{
    s->n = 0;
    const char *p = v;
    while (*p) {
        char *end;
        errno = 0;
        double x = strtod(p, &end);
        if (end == p || errno || !isfinite(x)) {
            snprintf(msg, n, "values: '%s' is not a list of numbers separated by commas", v);
            return -1;
        }
        if (s->n == HS_STUDY_MAX_POINTS) {
            snprintf(msg, n, "values: more than %d", HS_STUDY_MAX_POINTS);
            return -1;
        }
        s->values[s->n++] = x;
        p = end;
        while (*p == ' ' || *p == '\t') p++;
        if (*p == ',') p++;
        else if (*p) {
            snprintf(msg, n, "values: unexpected '%s'", p);
            return -1;
        }
        while (*p == ' ' || *p == '\t') p++;
    }
    return 0;
}

/* One key of study.ini: the first error stops the reading (ini.h), naming the line. */
static hs_status on_entry(void *user, const char *section, const char *name, const char *value, int line,
                          hs_error *err)
{
    parse_ctx *c = user;
    hs_study *s = c->s;
    const char *path = c->path;
    if (strcmp(section, "study"))
        return hs_error_set(err, HS_EINPUT, "%s:%d: section [%s]: expected [study]", path, line, section);
    size_t len = strlen(value);
    if (!strcmp(name, "scene")) {
        int n = value[0] == '/' ? snprintf(s->scene, sizeof s->scene, "%s", value)
                                : snprintf(s->scene, sizeof s->scene, "%s/%s", s->dir, value);
        if (n < 0 || n >= (int)sizeof s->scene)
            return hs_error_set(err, HS_EINPUT, "%s:%d: scene: a path of %zu characters is too long", path, line, len);
    } else if (!strcmp(name, "vary")) {
        if (!hs_scene_has_key(value)) {
            char hint[160];
            return hs_error_set(err, HS_EINPUT, "%s:%d: vary = '%s': not a scene key%s", path, line, value,
                                hs_scene_unknown_key_hint(value, hint, sizeof hint));
        }
        snprintf(s->key, sizeof s->key, "%s", value);
        c->have_vary = 1;
    } else if (!strcmp(name, "values")) {
        char m[256];
        if (parse_values(value, s, m, sizeof m)) return hs_error_set(err, HS_EINPUT, "%s:%d: %s", path, line, m);
        c->have_values = 1;
    } else if (!strcmp(name, "set")) {
        if (s->n_sets == HS_STUDY_MAX_SETS || !strchr(value, '=') || len >= sizeof s->sets[0])
            return hs_error_set(err, HS_EINPUT, "%s:%d: set = '%s': expected section.key=value (at most %d, "
                                "shorter than %zu characters)", path, line, value, HS_STUDY_MAX_SETS,
                                sizeof s->sets[0]);
        snprintf(s->sets[s->n_sets++], sizeof s->sets[0], "%s", value);
    } else if (!strcmp(name, "continue")) {
        static const char *const modes[3] = {"none", "previous", "nearest"};
        int k = 0;
        while (k < 3 && strcmp(value, modes[k])) k++;
        if (k == 3)
            return hs_error_set(err, HS_EINPUT, "%s:%d: continue = '%s': expected none, previous or nearest", path,
                                line, value);
        s->cont = (hs_study_continue)k;
    } else {
        return hs_error_set(err, HS_EINPUT, "%s:%d: [study] %s: unknown key (scene, vary, values, set, continue)",
                            path, line, name);
    }
    return HS_OK;
}

static char *read_all(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    char *buf = NULL;
    size_t len = 0, cap = 0;
    int ch;
    while ((ch = fgetc(f)) != EOF) {
        if (len + 2 > cap) {
            cap = cap ? 2 * cap : 4096;
            char *b = realloc(buf, cap);
            if (!b) {
                free(buf);
                fclose(f);
                return NULL;
            }
            buf = b;
        }
        buf[len++] = (char)ch;
    }
    fclose(f);
    if (buf) buf[len] = 0;
    return buf;
}

hs_status hs_study_load(const char *dir, hs_study *s, hs_error *err)
{
    memset(s, 0, sizeof *s);
    if (strlen(dir) >= sizeof s->dir - 32) return hs_error_set(err, HS_EINPUT, "study %.60s...: path too long", dir);
    snprintf(s->dir, sizeof s->dir, "%s", dir);
    char path[1100];
    snprintf(path, sizeof path, "%s/study.ini", dir);
    if (access(path, F_OK)) return hs_error_set(err, HS_EIO, "%s: %s", path, strerror(errno));
    parse_ctx c = {.s = s, .path = path};
    hs_status st = hs_ini_parse(path, on_entry, &c, err);
    if (st) return st;
    if (!c.have_vary || !c.have_values || s->n == 0)
        return hs_error_set(err, HS_EINPUT, "%s: needs vary = KEY and values = V1, V2, ...", path);
    for (int i = 0; i < s->n; i++) {
        hs_scene sc;
        hs_status st2 = hs_study_point_scene(s, i, &sc, err);
        if (st2) return st2;
    }
    /* the settings the points ran with (hs_study_seal): points run with other ones than
     * study.ini's now would be taken for its own */
    char *now = read_all(path);
    st = now ? hs_study_check_seal(dir, now, err) : hs_error_set(err, HS_EIO, "%s: %s", path, strerror(errno));
    free(now);
    return st;
}

hs_status hs_study_check_seal(const char *dir, const char *ini_text, hs_error *err)
{
    char used_path[1100];
    snprintf(used_path, sizeof used_path, "%s/points/study.ini", dir);
    char *used = read_all(used_path);
    if (!used) return HS_OK; /* no point has run */
    const int same = !strcmp(ini_text, used);
    free(used);
    if (!same)
        return hs_error_set(err, HS_EINPUT, "%s/study.ini: not the settings its points were run with (%s): run the "
                            "new settings in a new folder, or remove %s/points to run every point again", dir,
                            used_path, dir);
    return HS_OK;
}

hs_status hs_study_seal(const hs_study *s, hs_error *err)
{
    char path[1100], used[1100];
    snprintf(used, sizeof used, "%s/points", s->dir);
    if (mkdir(used, 0777) && errno != EEXIST) return hs_error_set(err, HS_EIO, "%s: cannot create: %s", used, strerror(errno));
    snprintf(used, sizeof used, "%s/points/study.ini", s->dir);
    if (!access(used, F_OK)) return HS_OK;
    snprintf(path, sizeof path, "%s/study.ini", s->dir);
    char *text = read_all(path);
    if (!text) return hs_error_set(err, HS_EIO, "%s: cannot read: %s", path, strerror(errno));
    hs_status st = hs_file_write_atomic(used, text, strlen(text), err);
    free(text);
    return st;
}

/* Point i's scene: the base scene, the study's sets, the varied key, then extra (the
 * initial.* keys of a continued start). */
static hs_status point_scene(const hs_study *s, int i, char (*extra)[160], int n_extra, hs_scene *sc,
                             hs_error *err)
{
    const char *sets[HS_STUDY_MAX_SETS + 1 + N_START];
    for (int k = 0; k < s->n_sets; k++) sets[k] = s->sets[k];
    char v[300];
    snprintf(v, sizeof v, "%s=%.17g", s->key, s->values[i]);
    sets[s->n_sets] = v;
    for (int k = 0; k < n_extra; k++) sets[s->n_sets + 1 + k] = extra[k];
    hs_error e = {0};
    hs_status st = hs_scene_load(sc, s->scene[0] ? s->scene : NULL, sets, s->n_sets + 1 + n_extra, &e);
    if (st) return hs_error_set(err, st, "study %s, point %d (%s): %s", s->dir, i, v, e.msg);
    return HS_OK;
}

hs_status hs_study_point_scene(const hs_study *s, int i, hs_scene *sc, hs_error *err)
{
    return point_scene(s, i, NULL, 0, sc, err);
}

void hs_study_point_dir(const hs_study *s, int i, char *buf, size_t n) { snprintf(buf, n, "%s/points/%03d", s->dir, i); }

void hs_study_point_ini(const hs_study *s, int i, char *buf, size_t n)
{
    snprintf(buf, n, "%s/points/%03d.ini", s->dir, i);
}

int hs_study_parent(const hs_study *s, int i)
{
    if (i <= 0 || i >= s->n || s->cont == HS_CONTINUE_NONE) return -1;
    if (s->cont == HS_CONTINUE_PREVIOUS) return i - 1;
    int best = 0;
    for (int j = 1; j < i; j++)
        if (fabs(s->values[j] - s->values[i]) <= fabs(s->values[best] - s->values[i])) best = j;
    return best;
}

int hs_study_source(const hs_study *s, int i, int *from)
{
    for (int j = hs_study_parent(s, i); j >= 0; j = hs_study_parent(s, j)) {
        hs_point_status ps = hs_study_point_status(s, j);
        if (ps.state == HS_POINT_TODO || ps.state == HS_POINT_PARTIAL) {
            *from = j;
            return 0;
        }
        if (ps.state == HS_POINT_DONE && strcmp(ps.outcome, "collided") && strcmp(ps.outcome, "escaped")) {
            *from = j;
            return 1;
        }
    }
    *from = -1;
    return 1;
}

/* The pose-only dynamics of point i's swimmer (dynamics.h). */
static hs_status pose_dynamics(const hs_study *s, int i, hs_swimmer **sw, hs_dynamics **d, hs_error *err)
{
    hs_scene sc;
    hs_status st = point_scene(s, i, NULL, 0, &sc, err);
    if (!st) st = hs_swimmer_create(&sc.swimmer, sw, err);
    if (!st) st = hs_dynamics_create_pose_only(*sw, d, err);
    return st;
}

/* The initial.* keys that start point i at the state saved in point j's checkpoint: x^B,
 * the orientation as angle, azimuth and roll, the hook and phi^H, as exact decimals (17
 * digits: they read back to the same doubles; the orientation to rounding).  The hook
 * keeps its shape, so that the flagellum keeps its place: where the two points' hooks
 * differ (the study varies hook.stiffness, say), the hook state is the one that places
 * the flagellum where the source had it (hs_dynamics_match_pose, from the loads scaled by
 * the stiffnesses' ratio); *miss is what remains of the difference (abar, rad). */
static hs_status continued_start(const hs_study *s, int i, int j, char sets[N_START][160], double *miss,
                                 hs_error *err)
{
    char path[1200];
    hs_study_point_dir(s, j, path, sizeof path - 16);
    strcat(path, "/checkpoint");
    hs_checkpoint c = {0};
    hs_error e = {0};
    if (hs_checkpoint_read(path, &c, &e))
        return hs_error_set(err, HS_EIO, "study %s: point %d continues from point %d, whose final state cannot be "
                            "read: %s", s->dir, i, j, e.msg);
    const hs_state *st = &c.state;
    hs_hook_state h = st->h;
    hs_swimmer *sj = NULL, *si = NULL;
    hs_dynamics *dj = NULL, *di = NULL;
    hs_hook_pose target;
    hs_status rc = pose_dynamics(s, j, &sj, &dj, err);
    if (!rc) rc = pose_dynamics(s, i, &si, &di, err);
    if (!rc) rc = hs_dynamics_pose(dj, &st->h, &target, NULL, err);
    if (!rc && !strcmp(s->key, "hook.stiffness")) { /* the start: the loads of the same shape without twist */
        const double sc = s->values[i] / s->values[j];
        for (int a = 0; a < 3; a++) h.n[a] *= sc;
        h.m[0] *= sc, h.m[1] *= sc;
    }
    if (!rc) rc = hs_dynamics_match_pose(di, &target, &h, miss, &e);
    if (rc == HS_EFAIL)
        hs_error_set(err, rc, "study %s: point %d cannot continue from point %d: %s", s->dir, i, j, e.msg);
    hs_dynamics_free(dj);
    hs_dynamics_free(di);
    hs_swimmer_free(sj);
    hs_swimmer_free(si);
    if (rc) {
        hs_checkpoint_clear(&c);
        return rc;
    }
    const double *Q = st->Q, eB[3] = {Q[0], Q[3], Q[6]}, eP[3] = {Q[1], Q[4], Q[7]};
    const double deg = 180 / M_PI, az = atan2(eB[1], eB[0]), eL[3] = {-sin(az), cos(az), 0};
    double eL3[3];
    hs_v3_cross(eL3, eB, eL);
    snprintf(sets[0], 160, "initial.hook=given");
    snprintf(sets[1], 160, "initial.force=%.17g,%.17g,%.17g", h.n[0], h.n[1], h.n[2]);
    snprintf(sets[2], 160, "initial.moment=%.17g,%.17g", h.m[0], h.m[1]);
    snprintf(sets[3], 160, "initial.position=%.17g,%.17g,%.17g", st->x[0], st->x[1], st->x[2]);
    snprintf(sets[4], 160, "initial.height=%.17g", st->x[2]);
    snprintf(sets[5], 160, "initial.angle=%.17g", asin(fmax(-1, fmin(1, eB[2]))) * deg);
    snprintf(sets[6], 160, "initial.azimuth=%.17g", az * deg);
    snprintf(sets[7], 160, "initial.roll=%.17g", atan2(hs_v3_dot(eP, eL3), hs_v3_dot(eP, eL)) * deg);
    snprintf(sets[8], 160, "initial.phase=%.17g", h.phi);
    hs_checkpoint_clear(&c);
    return HS_OK;
}

hs_status hs_study_write_point_scene(const hs_study *s, int i, hs_error *err)
{
    char dir[1100], path[1200];
    snprintf(dir, sizeof dir, "%s/points", s->dir);
    if (mkdir(dir, 0777) && errno != EEXIST) return hs_error_set(err, HS_EIO, "%s: cannot create: %s", dir, strerror(errno));
    int from = -1;
    if (!hs_study_source(s, i, &from))
        return hs_error_set(err, HS_EFAIL, "study %s: point %d continues from point %d, which is not done", s->dir, i,
                            from);
    char start[N_START][160];
    double miss = 0;
    hs_status st = from >= 0 ? continued_start(s, i, from, start, &miss, err) : HS_OK;
    if (st) return st;
    hs_scene sc;
    if ((st = point_scene(s, i, from >= 0 ? start : NULL, from >= 0 ? N_START : 0, &sc, err))) return st;
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return hs_error_set(err, HS_ENOMEM, "study: out of memory");
    fprintf(f, "; study %s, point %d: %s = %.17g\n", s->dir, i, s->key, s->values[i]);
    if (from >= 0)
        fprintf(f, "; continued from point %d (%s = %.17g): its final state (checkpoint) as initial.*, the hook\n"
                "; state placing the flagellum where it was (to %.2g)\n", from, s->key, s->values[from], miss);
    hs_scene_write(&sc, f);
    fclose(f);
    hs_study_point_ini(s, i, path, sizeof path);
    st = hs_file_write_atomic(path, buf, strlen(buf), err);
    free(buf);
    return st;
}

const char *hs_point_state_name(hs_point_state st)
{
    static const char *names[4] = {"todo", "partial", "done", "failed"};
    return st >= 0 && st < 4 ? names[st] : "?";
}

hs_point_status hs_study_point_status(const hs_study *s, int i)
{
    hs_point_status ps = {.state = HS_POINT_TODO, .t_end = NAN, .wall_seconds = NAN, .h_min = NAN, .h_max = NAN,
                          .h_mean = NAN, .psi_min = NAN, .psi_max = NAN, .gap_min = NAN, .orbit_radius = NAN};
    char dir[1100], path[1200];
    hs_study_point_dir(s, i, dir, sizeof dir);
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *text = read_all(path);
    cJSON *j = text ? cJSON_Parse(text) : NULL;
    free(text);
    const cJSON *status = cJSON_GetObjectItemCaseSensitive(j, "status");
    const char *st = cJSON_IsString(status) ? status->valuestring : "";
    const cJSON *oc = cJSON_GetObjectItemCaseSensitive(j, "outcome"), *t = cJSON_GetObjectItemCaseSensitive(j, "t_end"),
                *w = cJSON_GetObjectItemCaseSensitive(j, "wall_seconds");
    if (cJSON_IsString(oc)) snprintf(ps.outcome, sizeof ps.outcome, "%s", oc->valuestring);
    if (cJSON_IsNumber(t)) ps.t_end = t->valuedouble;
    if (cJSON_IsNumber(w)) ps.wall_seconds = w->valuedouble;
    const cJSON *nw = cJSON_GetObjectItemCaseSensitive(j, "near_wall");
    const char *nw_keys[7] = {"h_min", "h_max", "h_mean", "psi_min", "psi_max", "gap_min", "orbit_radius"};
    double *nw_dst[7] = {&ps.h_min, &ps.h_max, &ps.h_mean, &ps.psi_min, &ps.psi_max, &ps.gap_min, &ps.orbit_radius};
    for (int k = 0; k < 7; k++) {
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(nw, nw_keys[k]);
        if (cJSON_IsNumber(v)) *nw_dst[k] = v->valuedouble;
    }
    const cJSON *lt = cJSON_GetObjectItemCaseSensitive(nw, "last_tau");
    for (int k = 0; k < 5; k++) {
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(lt, hs_run_last_tau_keys[k]);
        ps.last_tau[k] = cJSON_IsNumber(v) ? v->valuedouble : NAN;
    }
    /* a checkpoint resumes only with the trajectory it continues (a study moved without
     * its trajectories, say, keeps its done points; an unfinished one starts again) */
    struct stat sb;
    snprintf(path, sizeof path, "%s/checkpoint", dir);
    int have_ckpt = !stat(path, &sb);
    snprintf(path, sizeof path, "%s/trajectory.csv", dir);
    have_ckpt = have_ckpt && !stat(path, &sb);
    if (!strcmp(st, "completed")) ps.state = HS_POINT_DONE;
    else if (!strcmp(st, "failed") || !strcmp(st, "io-error")) ps.state = HS_POINT_FAILED;
    else if (have_ckpt) ps.state = HS_POINT_PARTIAL; /* interrupted, or killed: summary old or absent */
    cJSON_Delete(j);
    return ps;
}

hs_status hs_study_write_index(const hs_study *s, int counts[4], hs_error *err)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return hs_error_set(err, HS_ENOMEM, "study: out of memory");
    int c[4] = {0, 0, 0, 0};
    fprintf(f, "point,%s,state,outcome,t_end,wall_seconds,from\n", s->key);
    for (int i = 0; i < s->n; i++) {
        hs_point_status ps = hs_study_point_status(s, i);
        c[ps.state]++;
        int from = -1, known = hs_study_source(s, i, &from);
        char fr[16] = "";
        if (known && from >= 0) snprintf(fr, sizeof fr, "%d", from);
        fprintf(f, "%d,%.12g,%s,%s,%.10g,%.6g,%s\n", i, s->values[i], hs_point_state_name(ps.state), ps.outcome,
                ps.t_end, ps.wall_seconds, fr);
    }
    fclose(f);
    char path[1100];
    snprintf(path, sizeof path, "%s/index.csv", s->dir);
    hs_status st = hs_file_write_atomic(path, buf, strlen(buf), err);
    free(buf);
    if (counts) memcpy(counts, c, sizeof c);
    return st;
}

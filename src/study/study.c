/* study.c - a study's files: study.ini, the points' scenes and states, index.csv. */
#include "hookswim/study.h"

#include "hookswim/fileio.h"
#include "hookswim/ini.h"

#include <cJSON.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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
        if (!hs_scene_has_key(value))
            return hs_error_set(err, HS_EINPUT, "%s:%d: vary = '%s': not a scene key (`hookswim keys` lists them)",
                                path, line, value);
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
    } else {
        return hs_error_set(err, HS_EINPUT, "%s:%d: [study] %s: unknown key (scene, vary, values, set)", path, line,
                            name);
    }
    return HS_OK;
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
    return HS_OK;
}

hs_status hs_study_point_scene(const hs_study *s, int i, hs_scene *sc, hs_error *err)
{
    const char *sets[HS_STUDY_MAX_SETS + 1];
    for (int k = 0; k < s->n_sets; k++) sets[k] = s->sets[k];
    char v[300];
    snprintf(v, sizeof v, "%s=%.17g", s->key, s->values[i]);
    sets[s->n_sets] = v;
    hs_error e = {0};
    hs_status st = hs_scene_load(sc, s->scene[0] ? s->scene : NULL, sets, s->n_sets + 1, &e);
    if (st) return hs_error_set(err, st, "study %s, point %d (%s): %s", s->dir, i, v, e.msg);
    return HS_OK;
}

void hs_study_point_dir(const hs_study *s, int i, char *buf, size_t n) { snprintf(buf, n, "%s/points/%03d", s->dir, i); }

void hs_study_point_ini(const hs_study *s, int i, char *buf, size_t n)
{
    snprintf(buf, n, "%s/points/%03d.ini", s->dir, i);
}

hs_status hs_study_write_point_scene(const hs_study *s, int i, hs_error *err)
{
    char dir[1100], path[1200];
    snprintf(dir, sizeof dir, "%s/points", s->dir);
    if (mkdir(dir, 0777) && errno != EEXIST) return hs_error_set(err, HS_EIO, "%s: cannot create: %s", dir, strerror(errno));
    hs_scene sc;
    hs_status st = hs_study_point_scene(s, i, &sc, err);
    if (st) return st;
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return hs_error_set(err, HS_ENOMEM, "study: out of memory");
    fprintf(f, "; study %s, point %d: %s = %.17g\n", s->dir, i, s->key, s->values[i]);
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
    struct stat sb;
    snprintf(path, sizeof path, "%s/checkpoint", dir);
    int have_ckpt = !stat(path, &sb);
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
    fprintf(f, "point,%s,state,outcome,t_end,wall_seconds\n", s->key);
    for (int i = 0; i < s->n; i++) {
        hs_point_status ps = hs_study_point_status(s, i);
        c[ps.state]++;
        fprintf(f, "%d,%.12g,%s,%s,%.10g,%.6g\n", i, s->values[i], hs_point_state_name(ps.state), ps.outcome,
                ps.t_end, ps.wall_seconds);
    }
    fclose(f);
    char path[1100];
    snprintf(path, sizeof path, "%s/index.csv", s->dir);
    hs_status st = hs_file_write_atomic(path, buf, strlen(buf), err);
    free(buf);
    if (counts) memcpy(counts, c, sizeof c);
    return st;
}

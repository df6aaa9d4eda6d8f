/* checkpoint.c - writing and reading a run's resumable state (hex floats, atomic rename). */
#include "hookswim/checkpoint.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MAGIC "hookswim-checkpoint"
#define MAX_SCENE (64 * 1024) /* bytes of the scene record's text */
#define MAX_LINE (32 << 20)   /* bytes of a record (the extra numbers: below 10^6 of them) */
#define VERSION 1

/* The records of hs_state: name, offset, count, whether the values are ints, and whether
 * a checkpoint may lack it (a record added later; then it reads as zero). */
typedef struct field {
    const char *name;
    size_t off;
    int n;
    int is_int;
    int optional;
} field;

#define D(name, member, n) {name, offsetof(hs_state, member), n, 0, 0}
#define I(name, member) {name, offsetof(hs_state, member), 1, 1, 0}
/* the stepper's history for its cubic extrapolation: checkpoints written before it
 * existed resume with none (linear extrapolation for the next three steps) */
#define D_OPT(name, member, n) {name, offsetof(hs_state, member), n, 0, 1}
#define I_OPT(name, member) {name, offsetof(hs_state, member), 1, 1, 1}
static const field fields[] = {
    D("t", t, 1), D("x", x, 3), D("Q", Q, 9),
    D("hook_n", h.n, 3), D("hook_m", h.m, 3), D("hook_phi", h.phi, 1),
    D("U", r.U, 3), D("Omega", r.Omega, 3), D("ndot", r.ndot, 3), D("mdot", r.mdot, 3),
    D("omega_M", r.omega_M, 1), D("hook_dX", r.hook_dX, 3), D("hook_dTheta", r.hook_dTheta, 3),
    D("pose_dB", pose.dB, 9), D("pose_XT", pose.XT, 3), D("pose_DT", pose.DT, 9),
    D("pose_mT", pose.mT, 3), D("pose_R", pose.R, 9), D("pose_t", pose.t, 3),
    D("pose_eT", pose.eT, 3), D("pose_psi", pose.psi, 1),
    I("step", step), D("dt", dt, 1), I("cuts", cuts), I("newton", newton),
    I("jacobians", jacobians), D("roll", roll, 1),
    D("mem_J", mem.J, 25), I("mem_have_jacobian", mem.have_jacobian), I("mem_have_prev", mem.have_prev),
    D("mem_zprev", mem.zprev, 5), D("mem_dtprev", mem.dtprev, 1), D("mem_h", mem.h, 1),
    I("mem_have_vprev", mem.have_vprev), D("mem_u_prev", mem.u_prev, 3),
    D("mem_W_prev", mem.W_prev, 3), D("mem_dt_vprev", mem.dt_vprev, 1),
    I_OPT("mem_n_hist", mem.n_hist), D_OPT("mem_omega_prev", mem.omega_prev, 1),
    I_OPT("rejected", rejected), D_OPT("err", err, 1), D_OPT("mem_zprev2", mem.zprev2, 5), D_OPT("mem_zprev3", mem.zprev3, 5),
};
#undef D
#undef I
#undef D_OPT
#undef I_OPT
#define N_FIELDS ((int)(sizeof fields / sizeof fields[0]))

static void put(FILE *f, const char *name, const double *v, int n)
{
    fputs(name, f);
    for (int k = 0; k < n; k++) fprintf(f, " %a", v[k]);
    fputc('\n', f);
}

hs_status hs_checkpoint_write(const char *path, const hs_checkpoint *c, hs_error *err)
{
    if (c->scene && strlen(c->scene) > MAX_SCENE)
        return hs_error_set(err, HS_EINPUT, "checkpoint: a scene of %zu bytes (at most %d)", strlen(c->scene), MAX_SCENE);
    for (const char *p = c->scene; p && *p; p++)
        if ((unsigned char)*p < 0x20 && *p != '\n')
            return hs_error_set(err, HS_EINPUT, "checkpoint: the scene holds a control character");
    char tmp[4200];
    if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp)
        return hs_error_set(err, HS_EINPUT, "checkpoint: path too long");
    FILE *f = fopen(tmp, "w");
    if (!f) return hs_error_set(err, HS_EIO, "%s: cannot write: %s", tmp, strerror(errno));
    fprintf(f, "%s %d\n", MAGIC, VERSION);
    const char *base = (const char *)&c->state;
    for (int i = 0; i < N_FIELDS; i++) {
        const field *fd = &fields[i];
        if (fd->is_int) {
            int v;
            memcpy(&v, base + fd->off, sizeof v);
            fprintf(f, "%s %d\n", fd->name, v);
        } else {
            double v[25];
            memcpy(v, base + fd->off, sizeof(double) * fd->n);
            put(f, fd->name, v, fd->n);
        }
    }
    fprintf(f, "csv_bytes %ld\n", c->csv_bytes);
    put(f, "wall_seconds", &c->wall_seconds, 1);
    put(f, "newton_total", &c->newton_total, 1);
    for (const char *p = c->scene; p && *p;) {
        size_t len = strcspn(p, "\n");
        fprintf(f, "scene %.*s\n", (int)len, p);
        p += len + (p[len] == '\n');
    }
    fprintf(f, "extra %d", c->n_extra);
    for (int k = 0; k < c->n_extra; k++) fprintf(f, " %a", c->extra[k]);
    fputs("\nend\n", f);
    int bad = ferror(f) != 0;
    bad |= fflush(f) != 0;
    bad |= fsync(fileno(f)) != 0;
    bad |= fclose(f) != 0;
    if (bad) {
        remove(tmp);
        return hs_error_set(err, HS_EIO, "%s: writing failed: %s", tmp, strerror(errno));
    }
    if (rename(tmp, path)) {
        int e = errno;
        remove(tmp);
        return hs_error_set(err, HS_EIO, "%s: cannot rename to %s: %s", tmp, path, strerror(e));
    }
    return HS_OK;
}

void hs_checkpoint_clear(hs_checkpoint *c)
{
    free(c->extra);
    free(c->scene);
    c->extra = NULL;
    c->scene = NULL;
    c->n_extra = 0;
}

/* Appends line and a newline to *text (*len bytes so far): 0, or -1 when too long or out
 * of memory. */
static int append_line(char **text, size_t *len, const char *line)
{
    size_t n = strlen(line);
    if (*len + n + 1 > MAX_SCENE) return -1;
    char *t = realloc(*text, *len + n + 2);
    if (!t) return -1;
    memcpy(t + *len, line, n);
    t[*len + n] = '\n';
    t[*len + n + 1] = 0;
    *text = t;
    *len += n + 1;
    return 0;
}

/* Reads one integer in [lo, hi] and nothing after it. */
static int integer(const char *p, long long lo, long long hi, long long *v)
{
    char *end;
    errno = 0;
    *v = strtoll(p, &end, 10);
    if (end == p || errno == ERANGE || *v < lo || *v > hi) return -1;
    while (*end == ' ' || *end == '\t' || *end == '\r') end++;
    return *end ? -1 : 0;
}

/* What a run's state must satisfy to be stepped on: finite numbers, flags 0 or 1, the
 * step sizes a memory flag vouches for positive, Q orthonormal.  NULL when it does. */
static const char *implausible(const hs_state *s)
{
    const char *base = (const char *)s;
    for (int i = 0; i < N_FIELDS; i++) {
        if (fields[i].is_int) continue;
        double v[25];
        memcpy(v, base + fields[i].off, sizeof(double) * fields[i].n);
        for (int k = 0; k < fields[i].n; k++)
            if (!isfinite(v[k])) return fields[i].name;
    }
    const hs_stepper_memory *M = &s->mem;
    if ((unsigned)M->have_jacobian > 1 || (unsigned)M->have_prev > 1 || (unsigned)M->have_vprev > 1)
        return "mem_have_* (not 0 or 1)";
    if ((unsigned)M->n_hist > 3) return "mem_n_hist (not 0 to 3)";
    if ((M->have_prev && !(M->dtprev > 0)) || (M->have_vprev && !(M->dt_vprev > 0)) || M->h < 0)
        return "mem_dtprev, mem_dt_vprev or mem_h (not positive)";
    if (s->step < 0 || s->t < 0) return "step or t (negative)";
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            double d = 0;
            for (int k = 0; k < 3; k++) d += s->Q[3 * k + a] * s->Q[3 * k + b];
            if (fabs(d - (a == b)) > 1e-9) return "Q (not a rotation)";
        }
    return NULL;
}

/* Reads n numbers (doubles, hex or decimal) after the record's name. */
static int numbers(char *p, double *v, int n)
{
    for (int k = 0; k < n; k++) {
        char *end;
        errno = 0;
        v[k] = strtod(p, &end);
        if (end == p || errno == ERANGE) return -1;
        p = end;
    }
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') p++;
    return *p ? -1 : 0;
}

hs_status hs_checkpoint_read(const char *path, hs_checkpoint *c, hs_error *err)
{
    memset(c, 0, sizeof *c);
    FILE *f = fopen(path, "r");
    if (!f) return hs_error_set(err, HS_EIO, "%s: cannot read: %s", path, strerror(errno));
    size_t cap = 1 << 16, len = 0;
    char *line = malloc(cap);
    unsigned char seen[N_FIELDS] = {0};
    int lineno = 0, have_end = 0, have_csv = 0, have_wall = 0, have_extra = 0;
    size_t scene_len = 0;
    hs_status st = HS_OK;
    char *base = (char *)&c->state;
    if (!line) {
        fclose(f);
        return hs_error_set(err, HS_ENOMEM, "checkpoint: out of memory");
    }
    for (;;) { /* one record per line; the extra record may be long */
        len = 0;
        int ch;
        while ((ch = fgetc(f)) != EOF && ch != '\n') {
            if (len + 2 > cap && cap >= MAX_LINE) {
                st = hs_error_set(err, HS_EINPUT, "%s:%d: a record longer than %d bytes", path, lineno + 1, MAX_LINE);
                goto end;
            }
            if (len + 2 > cap) {
                char *bigger = realloc(line, cap *= 2);
                if (!bigger) {
                    st = hs_error_set(err, HS_ENOMEM, "checkpoint: out of memory");
                    goto end;
                }
                line = bigger;
            }
            line[len++] = (char)ch;
        }
        if (ch == EOF && len == 0) break;
        line[len] = 0;
        lineno++;
        char *sp = strchr(line, ' ');
        char *rest = sp ? sp + 1 : line + len;
        if (sp) *sp = 0;
        if (lineno == 1) {
            long long version;
            if (strcmp(line, MAGIC) || integer(rest, VERSION, VERSION, &version)) {
                st = hs_error_set(err, HS_EINPUT, "%s:1: not a hookswim checkpoint (version %d)", path, VERSION);
                goto end;
            }
            continue;
        }
        if (!strcmp(line, "end")) {
            have_end = 1;
            break;
        }
        int ok = 0;
        for (int i = 0; i < N_FIELDS && !ok; i++) {
            const field *fd = &fields[i];
            if (strcmp(line, fd->name)) continue;
            if (seen[i]) break; /* a record twice: refused */
            double v[25];
            if (fd->is_int) {
                long long lv;
                if (integer(rest, INT_MIN, INT_MAX, &lv)) break;
                int iv = (int)lv;
                memcpy(base + fd->off, &iv, sizeof iv);
            } else {
                if (numbers(rest, v, fd->n)) break;
                memcpy(base + fd->off, v, sizeof(double) * fd->n);
            }
            seen[i] = 1;
            ok = 1;
        }
        double v;
        long long lv;
        if (!ok && !strcmp(line, "csv_bytes") && !have_csv && !integer(rest, 0, LONG_MAX, &lv)) {
            c->csv_bytes = (long)lv;
            ok = have_csv = 1;
        } else if (!ok && !strcmp(line, "wall_seconds") && !numbers(rest, &v, 1)) {
            c->wall_seconds = v;
            ok = have_wall = 1;
        } else if (!ok && !strcmp(line, "newton_total") && !numbers(rest, &v, 1)) {
            c->newton_total = v;
            ok = 1;
        } else if (!ok && !strcmp(line, "scene")) {
            int printable = 1;
            for (const char *p = rest; *p; p++) printable &= (unsigned char)*p >= 0x20;
            ok = printable && !append_line(&c->scene, &scene_len, rest);
        } else if (!ok && !strcmp(line, "extra") && !have_extra) {
            char *end;
            long n = strtol(rest, &end, 10);
            if (end != rest && n >= 0 && n < 1000000) {
                c->n_extra = (int)n;
                c->extra = malloc(sizeof(double) * (size_t)(n ? n : 1));
                ok = c->extra && !numbers(end, c->extra, (int)n);
                have_extra = ok;
            }
        }
        if (!ok) {
            st = hs_error_set(err, HS_EINPUT, "%s:%d: bad or unknown record '%s'", path, lineno, line);
            goto end;
        }
    }
    if (!have_end) {
        st = hs_error_set(err, HS_EINPUT, "%s: incomplete (no 'end' record)", path);
        goto end;
    }
    for (int i = 0; i < N_FIELDS; i++)
        if (!seen[i] && !fields[i].optional) {
            st = hs_error_set(err, HS_EINPUT, "%s: record '%s' missing", path, fields[i].name);
            goto end;
        }
    if (!have_csv || !have_wall || !have_extra) {
        st = hs_error_set(err, HS_EINPUT, "%s: record csv_bytes, wall_seconds or extra missing", path);
        goto end;
    }
    const char *bad = implausible(&c->state);
    if (bad) st = hs_error_set(err, HS_EINPUT, "%s: not a state a run can go on from: %s", path, bad);
end:
    free(line);
    fclose(f);
    if (st) hs_checkpoint_clear(c);
    return st;
}

/* fig_study.c - the study plumbing the figures share (figure_impl.h): a figure's study
 * written and run in OUT/NAME.study, its points' trajectories and scenes read back.  The
 * figures made of runs (fig_runs.c, fig_wall.c, fig_pictures.c) all stand on it. */
#include "figure_impl.h"

#include "hookswim/csv.h"
#include "hookswim/fileio.h"
#include "hookswim/study.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

hs_status fig_run_study(fig_ctx *c, const char *stem, const char *ini_text, const int *points, int n_points, hs_study *s,
                        hs_error *err)
{
    char dir[1100], path[1200];
    snprintf(dir, sizeof dir, "%s/%s%s", c->o->out_dir, stem, c->o->quick ? ".quick.study" : ".study");
    if (c->o->partial) { /* what is there, as it is */
        hs_status st = hs_study_load(dir, s, err);
        if (st == HS_EIO || st == HS_EINPUT)
            return hs_error_set(err, HS_EINPUT, "--partial: no study to draw from at %s (run `hookswim figure %s` "
                                "first)", dir, c->name);
        return st;
    }
    if (mkdir(dir, 0777) && errno != EEXIST) return hs_error_set(err, HS_EIO, "%s: cannot create: %s", dir, strerror(errno));
    snprintf(path, sizeof path, "%s/study.ini", dir);
    hs_status st = hs_study_check_seal(dir, ini_text, err); /* a study of another version's settings stays */
    if (!st) st = hs_file_write_atomic(path, ini_text, strlen(ini_text), err);
    if (!st) st = hs_study_load(dir, s, err);
    if (st) return st;
    if (!c->o->run_study) return hs_error_set(err, HS_EINPUT, "figure %s: needs a way to run studies", c->name);
    fig_progress(c, 0.05, "running the study %s (%d of its points)", dir, n_points ? n_points : s->n);
    if (c->o->run_study(c->o->user, dir, points, n_points))
        return hs_error_set(err, HS_EFAIL, "figure %s: the study %s did not finish (see its index.csv and logs)", c->name,
                            dir);
    return HS_OK;
}

hs_status fig_write_point_scene(const fig_ctx *c, const hs_study *s, int i, const char *suffix, const char *comment,
                                hs_error *err)
{
    hs_scene sc;
    hs_status st = hs_study_point_scene(s, i, &sc, err);
    return st ? st : fig_write_scene(c, suffix, &sc, comment, err);
}

hs_status fig_point_trajectory(const fig_ctx *c, const hs_study *s, int i, const char *const *names, int n,
                               int flags, hs_csv *t, hs_error *err)
{
    hs_point_status ps = hs_study_point_status(s, i);
    if (ps.state != HS_POINT_DONE)
        return hs_error_set(err, HS_EINPUT, "figure %s: point %d (%s = %g) is %s, not done: this figure needs all "
                            "of its points", c->name, i, s->key, s->values[i], hs_point_state_name(ps.state));
    char dir[1100], path[1200];
    hs_study_point_dir(s, i, dir, sizeof dir);
    snprintf(path, sizeof path, "%s/trajectory.csv", dir);
    return hs_csv_read(path, names, n, flags, t, err);
}

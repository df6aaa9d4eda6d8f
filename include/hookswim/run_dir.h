/* run_dir.h - a run of a scene into its directory: the driver under `hookswim run`.
 *
 * hs_run_dir steps the scene's swimmer (stepper.h) for time.duration and feeds each state
 * to a chain of observers: the trajectory writer (DIR/trajectory.csv, a row per state,
 * flushed), the outcome detector above a wall (outcome.h: collided, escaped,
 * accumulating), the checkpointer (DIR/checkpoint at t = 0, every run.checkpoint_every
 * seconds and at the end) and the caller's observer (a movie).  It writes DIR/scene.ini
 * first and DIR/summary.json last, whole.  The directory's files:
 *
 *     scene.ini        the resolved scene (what a continuation changed noted after it)
 *     trajectory.csv   one row per state (the columns of hs_run_columns)
 *     checkpoint       the last whole state (checkpoint.h), with the resolved scene
 *     summary.json     status, outcome, timings; absent while a run or a continuation goes
 *     run.lock         one writer at a time (lock.h)
 *
 * A continuation (opts.resume) reads DIR/checkpoint, refuses it unless it belongs to the
 * scene (every key but those hs_run_resume_may_change names as the checkpoint's run had
 * it, its time within that run's duration, hs_state_check), cuts the trajectory back to
 * the checkpoint's length and goes on: the rows are then byte for byte the uninterrupted
 * run's.  A run kept without its trajectory (a study's point in a repository: scene,
 * summary and checkpoint) goes on with opts.resume_new_trajectory: DIR/trajectory.csv
 * must then be absent, and a new one is begun, its rows those of the uninterrupted run
 * after the checkpoint (the outcome detector's state is the checkpoint's, so the verdict
 * and the summary's near-wall numbers are the uninterrupted run's too; only last_tau and
 * what is drawn from the trajectory see the new part alone).  Signals are the caller's:
 * opts.stop, when it becomes non-zero, ends the run after the state in hand, with a
 * checkpoint, as "interrupted".
 *
 * Nothing is printed; the caller reports from the hs_run_report.
 */
#ifndef HOOKSWIM_RUN_DIR_H
#define HOOKSWIM_RUN_DIR_H

#include "hookswim/error.h"
#include "hookswim/outcome.h"
#include "hookswim/scene.h"
#include "hookswim/stepper.h"

#include <signal.h>
#include <stddef.h>

/* The first line of trajectory.csv: its columns, comma-separated. */
extern const char hs_run_columns[];

/* Where a run stands, for a progress line (opts.progress). */
typedef struct hs_run_progress {
    double t, duration;   /* tau-bar */
    int step;
    double elapsed;       /* wall seconds of this process's part */
    int wall;             /* above a wall: h and gap are set */
    double h, gap;        /* abar */
} hs_run_progress;

/* Zero fields mean "none". */
typedef struct hs_run_opts {
    const char *dir;      /* the run directory; it must exist */
    int resume;           /* 1: continue DIR/checkpoint; 0: a new run (an earlier run's
                           * checkpoint, summary and movie in DIR are removed) */
    int have_lock;        /* 1: lock_fd is a lock on dir the caller holds (lock.h); 0: the
                           * lock is taken here (HS_EBUSY when another process holds it) */
    int lock_fd;
    const volatile sig_atomic_t *stop; /* non-zero: end after the state in hand */
    hs_observer observer; /* called for each state after its row is written; non-zero
                           * stops the run (then finish says whether it failed) */
    void *observer_user;
    void (*progress)(const hs_run_progress *p, void *user); /* about once a second, and when
                           * t reaches the duration */
    void *progress_user;
    /* Called once, when the input has held and the directory is about to change, just
     * before the stepping (a CLI installs its signal handlers there: until then a signal
     * may end the process with nothing changed). */
    void (*started)(void *user);
    void *started_user;
    const char *geometry_before; /* a continuation that changes time.geometry: the old one
                           * (noted in DIR/scene.ini); NULL: unchanged */
    int resume_new_trajectory; /* with resume: DIR/trajectory.csv is not there; begin a new
                           * one after the checkpoint (noted in DIR/scene.ini and
                           * summary.json's trajectory_from) */
    /* Called before summary.json is written, with its cJSON object (cJSON *): the caller's
     * fields (a movie's).  A status other than HS_OK (err filled) makes the run "failed". */
    hs_status (*finish)(void *summary, void *user, hs_error *err);
    void *finish_user;
} hs_run_opts;

/* How a run ended. */
typedef struct hs_run_report {
    const char *status;   /* "completed", "interrupted", "io-error" or "failed" */
    hs_state state;       /* the last state reached */
    int steps;            /* steps of this part */
    int detect;           /* above a wall: verdict is set */
    hs_outcome_kind verdict;
    int resumed;          /* a continuation, from t = resumed_at */
    double resumed_at;
    int movie_part_removed; /* the continuation removed a movie.mp4.part a killed run left
                           * (set before opts.finish is called) */
    int resume_unchecked; /* the checkpoint was written before checkpoints kept the scene:
                           * DIR/scene.ini was taken as the run's without a check */
    int trajectory_missing; /* a continuation refused: DIR/trajectory.csv is gone (one
                           * with resume_new_trajectory would begin a new one) */
    double last_row_t;    /* the time of the last whole row of the trajectory */
    int checkpoints;      /* written by this part */
    double checkpoint_t;  /* the time of the last whole checkpoint in DIR; NAN: none */
    char checkpoint_error[1024]; /* the first checkpoint failure; "" if none */
    char io_error[1024];  /* the first failed write of the trajectory: file and reason */
    int summary_written;  /* 0: summary.json could not be written (why: summary_error) */
    char summary_error[1024];
} hs_run_report;

/* Runs (or continues) sc into o->dir.  Returns:
 *  - HS_OK when the run went to its end or was stopped (rep->status "completed" or
 *    "interrupted"), or HS_EIO (err) when only summary.json could not be written;
 *  - HS_EINPUT when the scene, the checkpoint or the trajectory is not fit to run: DIR is
 *    then as it was (but for run.lock);
 *  - HS_EBUSY when another process holds the directory;
 *  - HS_EIO when writing failed: during the run rep->status is "io-error" (the first
 *    failure in err, the last whole checkpoint kept), before it "failed";
 *  - another status when the computation failed (rep->status "failed"; summary.json
 *    written if it could be).
 * rep->status is "failed" until the run has started. */
hs_status hs_run_dir(const hs_scene *sc, const hs_run_opts *o, hs_run_report *rep, hs_error *err);

/* Over the last tau-bar of the trajectory at path (a run's trajectory.csv): out = the
 * least and greatest h, the least and greatest psi, and the least gap before its last
 * 0.05 tau-bar (not the contact itself; over the whole run when that is shorter).  What a
 * run that ended without an orbit did last: summary.json's near_wall.last_tau, and Figs. 8
 * and 9.  HS_EIO / HS_EINPUT when the trajectory cannot be read or has no rows. */
hs_status hs_run_last_tau(const char *path, double out[5], hs_error *err);
/* Their names in summary.json's near_wall.last_tau, in out's order. */
extern const char *const hs_run_last_tau_keys[5];

/* 1 when a continuation may change key ("section.key"): how long it runs, how often it
 * saves, how it would be drawn, and how the step holds the geometry (a scheme, not the
 * model).  Anything else would make it another run. */
int hs_run_resume_may_change(const char *key);

/* The keys hs_run_resume_may_change takes, NULL-terminated ("render.*": every render key),
 * and as one phrase for messages and help ("time.duration, ..., time.geometry and render.*") into buf
 * (n bytes, cut if short). */
extern const char *const hs_run_resume_keys[];
void hs_run_resume_keys_text(char *buf, size_t n);

#endif

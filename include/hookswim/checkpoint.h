/* checkpoint.h - a run's resumable state on disk.
 *
 * A checkpoint holds the stepper's whole state (hs_state, its loop memory included), the
 * length of the trajectory file written up to it, the computing time spent so far, and
 * the caller's own numbers (the outcome detector's state).  It is a text file of named
 * records, one per line, the numbers as C99 hexadecimal floats ("%a"), so that they read
 * back bit for bit:
 *
 *     hookswim-checkpoint 1
 *     t 0x1.47ae147ae147bp-2
 *     x 0x0p+0 0x0p+0 0x1p+1
 *     ...
 *     end
 *
 * hs_checkpoint_write writes PATH.tmp, flushes and syncs it, then renames it over PATH:
 * a reader (or a run killed at any moment) finds the previous checkpoint or the new one,
 * whole.  hs_checkpoint_read refuses a file without the closing "end" record, with a
 * record missing or twice, or with numbers that do not parse (naming the line), and a
 * state no run could go on from (numbers not finite, memory flags not 0 or 1, step
 * sizes not positive, Q not a rotation).  Whether the state belongs to the scene it is
 * resumed with is the caller's to check (the scene record, hs_state_check).
 */
#ifndef HOOKSWIM_CHECKPOINT_H
#define HOOKSWIM_CHECKPOINT_H

#include "hookswim/error.h"
#include "hookswim/stepper.h"

typedef struct hs_checkpoint {
    hs_state state;
    long csv_bytes;      /* bytes of trajectory.csv that belong to the states up to `state` */
    double wall_seconds; /* computing time before the checkpoint */
    double newton_total; /* Newton iterations before it (for the summary) */
    int n_extra;         /* the caller's numbers */
    double *extra;       /* hs_checkpoint_read allocates them (free with hs_checkpoint_clear) */
    char *scene;         /* the caller's text (the run's resolved scene): lines of printable
                          * characters, each ended by '\n', at most 64 KiB; NULL: none (also
                          * what a checkpoint written before this record reads as).  Written as
                          * one "scene LINE" record a line; hs_checkpoint_read allocates it. */
} hs_checkpoint;

hs_status hs_checkpoint_write(const char *path, const hs_checkpoint *c, hs_error *err);
hs_status hs_checkpoint_read(const char *path, hs_checkpoint *c, hs_error *err);
void hs_checkpoint_clear(hs_checkpoint *c);

#endif

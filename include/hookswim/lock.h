/* lock.h - one writer per run directory.
 *
 * A process that writes into a directory (a run, a study's point) holds an exclusive
 * flock(2) on DIR/run.lock for as long as it writes; the kernel releases it when the
 * process ends, kill -9 included, so a stale lock file never blocks.  The holder's pid
 * is written into the file, for the message that refuses a second writer.
 *
 * A parent may take the lock and hand it to a child it starts (a study's point): the
 * child inherits the descriptor and adopts it with hs_lock_adopt, so no other process
 * can slip in between.
 */
#ifndef HOOKSWIM_LOCK_H
#define HOOKSWIM_LOCK_H

#include "hookswim/error.h"

/* The environment variable that hands an inherited lock's descriptor to a child. */
#define HS_LOCK_FD_ENV "HOOKSWIM_LOCK_FD"

/* Takes the lock on dir (an existing directory) without waiting.  Returns HS_OK with *fd
 * the lock's descriptor, HS_EBUSY when another process holds it (*holder its pid, 0 if
 * unknown; err says so), or HS_EIO (the lock file cannot be created: err gives the
 * reason, e.g. the directory is not writable). */
hs_status hs_lock_dir(const char *dir, int *fd, long *holder, hs_error *err);

/* Adopts fd, inherited from the parent that took the lock on dir: checks that fd is a
 * lock on dir's lock file held by this process and records this process's pid in it.
 * HS_EINPUT when fd is not that lock. */
hs_status hs_lock_adopt(const char *dir, int fd, hs_error *err);

/* Releases the lock (closes fd; negative fd: nothing). */
void hs_lock_release(int fd);

#endif

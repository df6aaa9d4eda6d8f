/* lock.c - DIR/run.lock: an exclusive flock for the life of the writer (see lock.h). */
#include "hookswim/lock.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#define LOCK_NAME "run.lock"

static int lock_path(const char *dir, char *buf, size_t n)
{
    int len = snprintf(buf, n, "%s/" LOCK_NAME, dir);
    return len < 0 || (size_t)len >= n ? -1 : 0;
}

/* The pid recorded in the lock file, 0 if none. */
static long recorded_pid(int fd)
{
    char buf[32] = "";
    ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
    if (n <= 0) return 0;
    buf[n] = 0;
    long pid = strtol(buf, NULL, 10);
    return pid > 0 ? pid : 0;
}

static hs_status record_pid(int fd, const char *path, hs_error *err)
{
    char buf[32];
    int n = snprintf(buf, sizeof buf, "%ld\n", (long)getpid());
    if (ftruncate(fd, 0) || pwrite(fd, buf, (size_t)n, 0) != n)
        return hs_error_set(err, HS_EIO, "%s: cannot write: %s", path, strerror(errno));
    return HS_OK;
}

hs_status hs_lock_dir(const char *dir, int *fd, long *holder, hs_error *err)
{
    char path[4200];
    *fd = -1;
    if (holder) *holder = 0;
    if (lock_path(dir, path, sizeof path)) return hs_error_set(err, HS_EINPUT, "%.80s...: path too long", dir);
    int f = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (f < 0) return hs_error_set(err, HS_EIO, "%s: cannot create: %s", path, strerror(errno));
    if (flock(f, LOCK_EX | LOCK_NB)) {
        int e = errno;
        long pid = recorded_pid(f);
        close(f);
        if (e != EWOULDBLOCK) return hs_error_set(err, HS_EIO, "%s: cannot lock: %s", path, strerror(e));
        if (holder) *holder = pid;
        if (pid) return hs_error_set(err, HS_EBUSY, "%s is in use by another process (pid %ld)", dir, pid);
        return hs_error_set(err, HS_EBUSY, "%s is in use by another process", dir);
    }
    hs_status st = record_pid(f, path, err);
    if (st) {
        close(f);
        return st;
    }
    *fd = f;
    return HS_OK;
}

hs_status hs_lock_adopt(const char *dir, int fd, hs_error *err)
{
    char path[4200];
    struct stat a, b;
    if (lock_path(dir, path, sizeof path)) return hs_error_set(err, HS_EINPUT, "%.80s...: path too long", dir);
    if (fd < 0 || fstat(fd, &a) || stat(path, &b) || a.st_dev != b.st_dev || a.st_ino != b.st_ino)
        return hs_error_set(err, HS_EINPUT, "%s=%d: not a descriptor of %s", HS_LOCK_FD_ENV, fd, path);
    /* on the descriptor that holds it flock succeeds again; on any other it would block */
    if (flock(fd, LOCK_EX | LOCK_NB))
        return hs_error_set(err, HS_EINPUT, "%s=%d: %s is not locked through it", HS_LOCK_FD_ENV, fd, path);
    int flags = fcntl(fd, F_GETFD);
    if (flags >= 0) fcntl(fd, F_SETFD, flags | FD_CLOEXEC); /* not handed on further */
    return record_pid(fd, path, err);
}

void hs_lock_release(int fd)
{
    if (fd >= 0) close(fd);
}

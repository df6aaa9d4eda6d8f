/* fuzz_util.h - what the fuzz targets share: libFuzzer's entry point and a per-process
 * scratch directory (under $TMPDIR, else /dev/shm, else /tmp) for the files the APIs
 * under test read and write by path.  The directory and its files go at exit. */
#ifndef HOOKSWIM_FUZZ_UTIL_H
#define HOOKSWIM_FUZZ_UTIL_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char fuzz_dir[512];
static char fuzz_files[4][600];
static int fuzz_n_files;

static inline void fuzz_cleanup(void)
{
    for (int i = 0; i < fuzz_n_files; i++) {
        char tmp[sizeof fuzz_files + 8];
        remove(fuzz_files[i]);
        snprintf(tmp, sizeof tmp, "%s.tmp", fuzz_files[i]); /* hs_checkpoint_write's */
        remove(tmp);
    }
    if (fuzz_dir[0]) rmdir(fuzz_dir);
}

/* The path of scratch file `name` in this process's directory (made on first use). */
static inline const char *fuzz_path(const char *name)
{
    if (!fuzz_dir[0]) {
        const char *base = getenv("TMPDIR");
        if (!base || !*base || access(base, W_OK)) base = access("/dev/shm", W_OK) ? "/tmp" : "/dev/shm";
        snprintf(fuzz_dir, sizeof fuzz_dir, "%s/hookswim-fuzz-XXXXXX", base);
        if (!mkdtemp(fuzz_dir)) {
            perror("fuzz: mkdtemp");
            abort();
        }
        atexit(fuzz_cleanup);
    }
    for (int i = 0; i < fuzz_n_files; i++)
        if (!strcmp(strrchr(fuzz_files[i], '/') + 1, name)) return fuzz_files[i];
    if (fuzz_n_files == 4) abort();
    snprintf(fuzz_files[fuzz_n_files], sizeof fuzz_files[0], "%s/%s", fuzz_dir, name);
    return fuzz_files[fuzz_n_files++];
}

/* Writes data[size] to the scratch file `name`; returns its path. */
static inline const char *fuzz_write_file(const char *name, const void *data, size_t size)
{
    const char *path = fuzz_path(name);
    FILE *f = fopen(path, "wb");
    if (!f || (size && fwrite(data, 1, size, f) != size) || fclose(f)) {
        perror(path);
        abort();
    }
    return path;
}

/* Reads the whole file at path into a malloc'd buffer (NUL-terminated); *size its length. */
static inline char *fuzz_read_file(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        perror(path);
        abort();
    }
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    size_t got;
    while (buf && (got = fread(buf + n, 1, cap - n - 1, f)) > 0) {
        n += got;
        if (n + 1 == cap) buf = realloc(buf, cap *= 2);
    }
    fclose(f);
    if (!buf) abort();
    buf[n] = 0;
    *size = n;
    return buf;
}

/* Reports an oracle failure (what, and both texts) and aborts: libFuzzer saves the input. */
static inline void fuzz_fail(const char *what, const char *a, size_t na, const char *b, size_t nb)
{
    fprintf(stderr, "fuzz oracle failed: %s\n--- first (%zu bytes)\n%.*s\n--- second (%zu bytes)\n%.*s\n---\n",
            what, na, (int)na, a ? a : "", nb, (int)nb, b ? b : "");
    abort();
}

#endif

/* fuzz_scene.c - scene files and --set overrides (hs_scene_load, hs_scene_write).
 *
 * Each input is tried twice: as a scene file, and (split into lines) as the --set
 * overrides of the built-in default scene.  Whatever loads is written, the written text
 * loaded back from a file and written again: the oracle is that the two writes are
 * byte-equal (a written scene reads back to the same scene), bar their first line, the
 * comment naming the source. */
#include "hookswim/scene.h"
#include "fuzz_util.h"

/* Inputs larger than this are skipped (a scene file is a few kB). */
enum { MAX_INPUT = 1 << 16 };

/* Writes sc to *buf (malloc'd), *n its length.  Aborts when the write fails. */
static void written(const hs_scene *sc, char **buf, size_t *n)
{
    *buf = NULL;
    FILE *f = open_memstream(buf, n);
    if (!f || hs_scene_write(sc, f) || fclose(f)) abort();
}

/* Where the text after the first line (the "; hookswim resolved scene (from ...)"
 * comment) starts. */
static size_t body(const char *s, size_t n)
{
    const char *nl = memchr(s, '\n', n);
    if (!nl) abort(); /* hs_scene_write always writes more than one line */
    return (size_t)(nl - s) + 1;
}

/* The round trip of a loaded scene through a file. */
static void roundtrip(const hs_scene *sc)
{
    size_t n1, n2;
    char *t1, *t2;
    written(sc, &t1, &n1);
    const char *path = fuzz_write_file("written.ini", t1, n1);
    hs_scene back;
    hs_error err = {0};
    if (hs_scene_load(&back, path, NULL, 0, &err)) {
        fprintf(stderr, "the written scene does not load: %s\n", err.msg);
        fuzz_fail("written scene refused", t1, n1, NULL, 0);
    }
    written(&back, &t2, &n2);
    size_t b1 = body(t1, n1), b2 = body(t2, n2);
    if (n1 - b1 != n2 - b2 || memcmp(t1 + b1, t2 + b2, n1 - b1)) fuzz_fail("a written scene reads back different", t1, n1, t2, n2);
    free(t1);
    free(t2);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > MAX_INPUT) return 0;
    hs_scene sc;
    hs_error err = {0};

    /* 1: the input as a scene file */
    const char *path = fuzz_write_file("input.ini", data, size);
    if (!hs_scene_load(&sc, path, NULL, 0, &err)) roundtrip(&sc);

    /* 2: its lines as --set overrides of the default scene (NULs end a line's text) */
    char *text = malloc(size + 1);
    const char *sets[HS_SCENE_MAX_SETS];
    int n_sets = 0;
    if (!text) abort();
    memcpy(text, data, size);
    text[size] = 0;
    for (char *p = text; n_sets < HS_SCENE_MAX_SETS && p < text + size;) {
        char *nl = memchr(p, '\n', (size_t)(text + size - p));
        if (nl) *nl = 0;
        sets[n_sets++] = p;
        if (!nl) break;
        p = nl + 1;
    }
    memset(&err, 0, sizeof err);
    if (n_sets && !hs_scene_load(&sc, NULL, sets, n_sets, &err)) roundtrip(&sc);
    free(text);
    return 0;
}

/* fuzz_checkpoint.c - checkpoints (hs_checkpoint_read, hs_checkpoint_write).
 *
 * What hs_checkpoint_read accepts is written back with hs_checkpoint_write and read
 * again.  The oracle: the two reads agree bit for bit (the format is hexadecimal floats),
 * the only latitude being a NaN's payload among the caller's numbers (the state itself
 * must be finite), the scene text is the same, and writing the second read gives the
 * same bytes as the first. */
#include "hookswim/checkpoint.h"
#include "fuzz_util.h"

#include <math.h>

enum { MAX_INPUT = 1 << 20 };

static int same_double(double a, double b)
{
    return (isnan(a) && isnan(b)) || !memcmp(&a, &b, sizeof a);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > MAX_INPUT) return 0;
    hs_checkpoint a, b;
    hs_error err = {0};
    const char *in = fuzz_write_file("input", data, size);
    if (hs_checkpoint_read(in, &a, &err)) return 0;

    const char *p1 = fuzz_path("first"), *p2 = fuzz_path("second");
    if (hs_checkpoint_write(p1, &a, &err)) {
        fprintf(stderr, "cannot write the checkpoint back: %s\n", err.msg);
        abort();
    }
    size_t n1, n2;
    char *t1 = fuzz_read_file(p1, &n1);
    if (hs_checkpoint_read(p1, &b, &err)) {
        fprintf(stderr, "the written checkpoint does not read: %s\n", err.msg);
        fuzz_fail("written checkpoint refused", t1, n1, NULL, 0);
    }
    /* hs_checkpoint_read clears *c first, so padding and fields it has no record for
     * are zero in both */
    if (memcmp(&a.state, &b.state, sizeof a.state)) fuzz_fail("state differs after a round trip", t1, n1, NULL, 0);
    if (a.csv_bytes != b.csv_bytes || !same_double(a.wall_seconds, b.wall_seconds) ||
        !same_double(a.newton_total, b.newton_total) || a.n_extra != b.n_extra)
        fuzz_fail("csv_bytes, wall_seconds, newton_total or n_extra differ", t1, n1, NULL, 0);
    for (int k = 0; k < a.n_extra; k++)
        if (!same_double(a.extra[k], b.extra[k])) fuzz_fail("extra differs", t1, n1, NULL, 0);
    if (!a.scene != !b.scene || (a.scene && strcmp(a.scene, b.scene)))
        fuzz_fail("the scene record differs", a.scene, a.scene ? strlen(a.scene) : 0, b.scene,
                  b.scene ? strlen(b.scene) : 0);

    if (hs_checkpoint_write(p2, &b, &err)) abort();
    char *t2 = fuzz_read_file(p2, &n2);
    if (n1 != n2 || memcmp(t1, t2, n1)) fuzz_fail("the second write differs from the first", t1, n1, t2, n2);
    free(t1);
    free(t2);
    hs_checkpoint_clear(&a);
    hs_checkpoint_clear(&b);
    return 0;
}

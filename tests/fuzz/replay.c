/* replay.c - runs a fuzz target without libFuzzer: LLVMFuzzerTestOneInput on every file
 * given, and on every file of every directory given (in name order).  The fuzz_replay_*
 * tests run the checked-in corpus through it in the ordinary build.  Prints
 * "N passed, 0 failed"; a failing input aborts (naming it first). */
#include "fuzz_util.h"

#include <dirent.h>
#include <sys/stat.h>

static int by_name(const struct dirent **a, const struct dirent **b)
{
    return strcmp((*a)->d_name, (*b)->d_name);
}

static int replay(const char *path)
{
    size_t n;
    char *data = fuzz_read_file(path, &n);
    fprintf(stderr, "replay: %s (%zu bytes)\n", path, n);
    LLVMFuzzerTestOneInput((const uint8_t *)data, n);
    free(data);
    return 1;
}

int main(int argc, char **argv)
{
    int count = 0;
    for (int i = 1; i < argc; i++) {
        struct stat st;
        if (stat(argv[i], &st)) {
            perror(argv[i]);
            return 2;
        }
        if (!S_ISDIR(st.st_mode)) {
            count += replay(argv[i]);
            continue;
        }
        struct dirent **list;
        int n = scandir(argv[i], &list, NULL, by_name);
        if (n < 0) {
            perror(argv[i]);
            return 2;
        }
        for (int k = 0; k < n; k++) {
            char path[4096];
            snprintf(path, sizeof path, "%s/%s", argv[i], list[k]->d_name);
            if (list[k]->d_name[0] != '.' && !stat(path, &st) && S_ISREG(st.st_mode)) count += replay(path);
            free(list[k]);
        }
        free(list);
    }
    if (!count) {
        fprintf(stderr, "replay: no inputs\n");
        return 1;
    }
    printf("%d passed, 0 failed\n", count);
    return 0;
}

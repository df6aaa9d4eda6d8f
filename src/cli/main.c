/* main.c - the hookswim command line: dispatches to the commands (cmd_*.c); the help
 * texts are help.c's. */
#include "cli.h"
#include "hookswim/parallel.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef HS_VERSION
#define HS_VERSION "unknown"
#endif

int main(int argc, char **argv)
{
    for (int k = 0; k < 2; k++) { /* hookswim [--dry-run] [--threads N] COMMAND ARGS..., either order */
        if (argc >= 2 && !strcmp(argv[1], "--dry-run")) {
            hs_cli_dry_run = 1;
            argv[1] = argv[0];
            argv++;
            argc--;
        } else if (argc >= 2 && !strcmp(argv[1], "--threads")) {
            char *end = NULL;
            long n = argc >= 3 ? strtol(argv[2], &end, 10) : 0;
            if (argc < 3 || !end || *end || end == argv[2] || n < 1 || n > HS_PARALLEL_MAX) {
                fprintf(stderr, "hookswim: --threads '%s': expected a whole number from 1 to %d\n",
                        argc >= 3 ? argv[2] : "", HS_PARALLEL_MAX);
                return HS_EXIT_INPUT;
            }
            hs_parallel_set_threads((int)n);
            argv[2] = argv[0];
            argv += 2;
            argc -= 2;
        }
    }
    if (argc < 2) {
        hs_cli_usage(stderr);
        return HS_EXIT_INPUT;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "-h") || !strcmp(cmd, "--help") || (!strcmp(cmd, "help") && argc == 2)) {
        hs_cli_usage(stdout);
        return 0;
    }
    if (!strcmp(cmd, "help")) { /* hookswim help COMMAND */
        if (argc > 3) return hs_cli_bad("help takes one command, got also", argv[3]);
        return hs_cli_help(argv[2], stdout) ? hs_cli_bad("help: unknown command", argv[2]) : 0;
    }
    /* hookswim COMMAND ... --help: that command's text, nothing else done */
    if (hs_cli_wants_help(argc, argv) && !hs_cli_help(cmd, stdout)) return 0;
    if (!strcmp(cmd, "--version")) {
        if (hs_cli_dry_run) return 0;
        printf("hookswim %s\nbuild: C11, LAPACK through LAPACKE (OpenBLAS), inih, cJSON\n", HS_VERSION);
#ifdef HS_HAVE_RENDER
        printf("renderer: OpenGL (OSMesa/EGL), libpng, FFmpeg: yes\n");
#else
        printf("renderer: no (built with -DHS_RENDER=OFF)\n");
#endif
#ifdef HS_HAVE_PLOT
        printf("plots and figures: PLplot (cairo): yes\n");
#else
        printf("plots and figures: no (PLplot not found)\n");
#endif
#ifdef HS_HAVE_MPI
        printf("studies over MPI: yes\n");
#else
        printf("studies over MPI: no (MPI not found at build time)\n");
#endif
        return 0;
    }
    if (!strcmp(cmd, "resistance")) return hs_cmd_resistance(argc, argv);
    if (!strcmp(cmd, "steady")) return hs_cmd_steady(argc, argv);
    if (!strcmp(cmd, "run")) return hs_cmd_run(argc, argv);
    if (!strcmp(cmd, "study")) return hs_cmd_study(argc, argv);
    if (!strcmp(cmd, "export")) return hs_cmd_export(argc, argv);
#ifdef HS_HAVE_RENDER
    if (!strcmp(cmd, "render")) return hs_cmd_render(argc, argv);
    if (!strcmp(cmd, "imgdiff")) return hs_cmd_imgdiff(argc, argv);
    if (!strcmp(cmd, "field")) return hs_cmd_field(argc, argv);
#else
    if (!strcmp(cmd, "field")) return hs_cli_bad("field: built without the movie layer (-DHS_RENDER=OFF)", NULL);
    if (!strcmp(cmd, "imgdiff")) return hs_cli_bad("imgdiff: built without the media layer (-DHS_RENDER=OFF)", NULL);
    if (!strcmp(cmd, "render")) return hs_cli_bad("render: built without the renderer (-DHS_RENDER=OFF)", NULL);
#endif
#ifdef HS_HAVE_PLOT
    if (!strcmp(cmd, "plot")) return hs_cmd_plot(argc, argv);
    if (!strcmp(cmd, "figure")) return hs_cmd_figure(argc, argv);
#else
    if (!strcmp(cmd, "figure")) return hs_cli_bad("figure: built without PLplot (libplplot-dev)", NULL);
    if (!strcmp(cmd, "plot")) return hs_cli_bad("plot: built without PLplot (libplplot-dev)", NULL);
#endif
    if (!strcmp(cmd, "keys")) {
        if (argc > 2) return hs_cli_bad("keys takes no arguments, got", argv[2]);
        if (hs_cli_dry_run) return 0;
        return hs_scene_write_keys(stdout) ? HS_EXIT_COMPUTE : 0;
    }
    return hs_cli_bad("unknown command", cmd);
}

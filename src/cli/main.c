/* main.c - the hookswim command line: dispatches to the commands (cmd_*.c). */
#include "cli.h"
#include "hookswim/parallel.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef HS_VERSION
#define HS_VERSION "unknown"
#endif

static const char usage[] =
    "usage: hookswim [--dry-run] [--threads N] COMMAND [SCENE] [options]\n"
    "\n"
    "Shum, Gaffney & Phan-Thien (2012) monotrichous bacterium in Stokes flow (BEM).\n"
    "\n"
    "commands:\n"
    "  steady [SCENE] [--set K=V]... [--sweep KEY=START:STOP:STEP [--out DIR]]\n"
    "        the free swimmer's steady state (JSON): with hook.model = kirchhoff the\n"
    "        steady hook (psi_star, Lambda, U_star, ...), with rigid its velocities;\n"
    "        --sweep: one CSV row per value, continued from the previous point\n"
    "  run [SCENE] [--set K=V]... [--out DIR] [--force] [--progress]\n"
    "        time stepping: DIR/trajectory.csv, DIR/summary.json, DIR/scene.ini\n"
    "        (DIR defaults to hookswim-run); with render.movie = 1 also DIR/movie.mp4,\n"
    "        with render.png_every > 0 stills in DIR/frames/; checkpoints in\n"
    "        DIR/checkpoint (run.checkpoint_every, and on SIGINT/SIGTERM); with\n"
    "        wall.enabled it ends by itself: collided, escaped or accumulating;\n"
    "        one writer per DIR (a second run into it exits 2 with the holder's pid);\n"
    "        a DIR that holds a run already is refused (exit 2) unless --force, which\n"
    "        first removes that run's outputs (those files only, other files stay)\n"
    "  run --resume DIR [--set K=V]... [--progress]\n"
    "        continues a stopped run from DIR/checkpoint (the same numbers as an\n"
    "        uninterrupted run); --set, or an edit of DIR/scene.ini, may change\n"
    "        time.duration, run.checkpoint_every, time.geometry and render.* only\n"
    "  render DIR [--set render.KEY=VALUE]... [--frame T OUT.png] [--progress]\n"
    "        re-renders a saved run (DIR/scene.ini, DIR/trajectory.csv) without\n"
    "        simulating: DIR/movie.mp4, or with --frame the still at time T (tau);\n"
    "        --set takes render.* keys only (another physics is another run);\n"
    "        interrupted (SIGINT/SIGTERM) it keeps the frames so far, exit 130/143\n"
    "  export DIR [--every K] [-o OUT] [--no-traction] [--progress]\n"
    "        a saved run (DIR/scene.ini, DIR/trajectory.csv) as a VTK time series for\n"
    "        ParaView: OUT/run.pvd (OUT defaults to DIR/export) of the surfaces of body,\n"
    "        flagellum and hook with their velocity and traction (one BEM solve a\n"
    "        frame; --no-traction: none) (swimmer_NNNNN.vtp), the path of x^B\n"
    "        (path_NNNNN.vtp) and above a wall the wall (wall.vtp), at every K-th row (1)\n"
    "        and the last; OUT is written whole or not at all (an earlier export in it\n"
    "        is replaced)\n"
    ;
/* (in parts: ISO C asks compilers for string literals of up to 4095 characters only) */
static const char usage_more[] =
    "  field DIR [--time T] | --steady [SCENE] [--set K=V]...\n"
    "        [--plane symmetry|horizontal|across] [--height Z] [--size W,H]\n"
    "        [--resolution NX,NY] [-o OUT]\n"
    "        the fluid velocity on a plane around a saved run's swimmer at time T\n"
    "        (tau; default the last row), or with --steady around the free swimmer's\n"
    "        steady state (body frame): symmetry (default), the vertical plane through\n"
    "        the body's axis; horizontal, z = Z (default the height of x^B); across,\n"
    "        normal to the flagellum's axis through its middle; W x H abar (default\n"
    "        1.4 times the swimmer's length plus 2, by half that; across 3 x 3),\n"
    "        NX x NY points (400 x 200; across 240 x 240): OUT.csv (x,y,z,ux,uy,uz,\n"
    "        speed,mask; abar, abar/tau; mask 0 fluid, 1 inside the swimmer, 2 below\n"
    "        the wall), OUT.ini (the resolved scene), OUT.vti (VTK image data),\n"
    "        OUT.png (with PLplot); OUT\n"
    "        defaults to DIR/field (./field with --steady); --box: a box of points\n"
    "        instead, --size W,D,H along the swimmer, across and up (default W by W/2\n"
    "        by W/2), --resolution NX,NY,NZ (100,50,50), OUT.csv and OUT.ini only\n"
    "  resistance [SCENE] [--set K=V]... [--height H]\n"
    "        6x6 resistance matrix of the scene's cell body about its centre, body axis\n"
    "        along x (JSON); --height H puts a no-slip wall at z = 0, centre at z = H\n"
    "  imgdiff A.png B.png [--diff D.png] [--threshold T] [--max-pixels K] [--shift S]\n"
    "          [--max-image-pixels N]\n"
    "        compares two images as a regression test does: a pixel differs when its\n"
    "        colour (YIQ distance 0..1) is more than T (0.03) from every colour of the\n"
    "        other image within S (1) pixels; exit 0 when at most K (10) pixels differ,\n"
    "        1 when more do (or reading or writing failed), 2 on bad input; --diff\n"
    "        writes where they lie over a faded A; an image of more than N pixels\n"
    "        (2^26) is refused from its header, before it is decoded\n"
    "  plot DIR|FILE.csv [--x COLUMN] [--y COLUMN,...] [-o OUT.png]\n"
    "        a quick plot of a run's trajectory.csv (default psi against t), PNG and\n"
    "        SVG beside it (DIR/plot.png by default)\n"
    "  figure NAME|all [--out DIR] [--quick] [--partial | --redraw] [--progress] | --list\n"
    "        the paper's figures (all: fig1 to fig10) and the outcome map (outcome-map)\n"
    "        from hookswim's computations: DIR/NAME.png, .svg, the\n"
    "        numbers drawn (.csv), the scenes (NAME_*.ini), a line against the paper\n"
    "        (.txt); --quick: coarse and fast (DIR defaults to figures); --partial:\n"
    "        from the points its study has finished, running none (fig8, fig9)\n"
    "  study DIR [--jobs N] [--progress] [--point K[,K...]] [--slurm]\n"
    "        runs the points of DIR/study.ini (one key varied), N at a time (default:\n"
    "        all cores), skipping finished points and resuming stopped ones;\n"
    "        mpirun -np N hookswim study DIR shares them among MPI ranks; --slurm\n"
    "        writes DIR/study.slurm, a job array; DIR/index.csv says what is done\n"
    "  keys  every scene key with its values, unit, default and meaning (Markdown)\n"
    "\n"
    ;
static const char usage_options[] =
    "options:\n"
    "  --set SECTION.KEY=VALUE   override a scene key (repeatable)\n"
    "  --dry-run COMMAND ...     (first) check the command's arguments and scene, exit 0;\n"
    "                            nothing written or computed\n"
    "  --threads N               (first) compute on N threads (matrix assembly and OpenBLAS;\n"
    "                            default OMP_NUM_THREADS, else one per core)\n"
    "  -h, --help                this text\n"
    "  --version                 version and build\n"
    "\n"
    "Without SCENE the built-in default scene (shape A, elastic hook, k^H = 1) is used.\n"
    "Units: lengths in abar, viscosity 1, motor torque 1, time in tau = 16 pi^2 abar^3\n"
    "mu / tau^M.  Exit status: 0 done, 1 computation failed (imgdiff: images differ),\n2 bad input, 130/143 stopped by SIGINT/SIGTERM (run, render: outputs kept).\n";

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
        fputs(usage, stderr);
        fputs(usage_more, stderr);
        fputs(usage_options, stderr);
        return HS_EXIT_INPUT;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "-h") || !strcmp(cmd, "--help") || !strcmp(cmd, "help")) {
        fputs(usage, stdout);
        fputs(usage_more, stdout);
        fputs(usage_options, stdout);
        return 0;
    }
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

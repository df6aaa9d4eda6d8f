/* help.c - the help texts: one per command, printed by `hookswim --help` (all of them)
 * and by `hookswim COMMAND --help` / `hookswim help COMMAND` (that one). */
#include "cli.h"

#include "hookswim/run_dir.h"

#include <stdio.h>
#include <string.h>

static const struct {
    const char *name, *text; /* text: the usage line(s) and what it does, indented as in --help */
    int resume_keys;         /* then the keys run --resume may change (run_dir.h's list) */
} HELP[] = {
    {"steady",
        "  steady [SCENE] [--set K=V]... [--sweep KEY=START:STOP:STEP [--out DIR]]\n"
        "        the free swimmer's steady state (JSON): with hook.model = kirchhoff the\n"
        "        steady hook (psi_star, Lambda, U_star, ...), with rigid its velocities;\n"
        "        --sweep: one CSV row per value, continued from the previous point\n", 0},
    {"run",
        "  run [SCENE] [--set K=V]... [--out DIR] [--force] [--progress]\n"
        "        time stepping: DIR/trajectory.csv, DIR/summary.json, DIR/scene.ini\n"
        "        (DIR defaults to hookswim-run); with render.movie = 1 also DIR/movie.mp4,\n"
        "        with render.png_every > 0 stills in DIR/frames/; checkpoints in\n"
        "        DIR/checkpoint (run.checkpoint_every, and on SIGINT/SIGTERM); with\n"
        "        wall.enabled it ends by itself: collided, escaped or accumulating;\n"
        "        one writer per DIR (a second run into it exits 2 with the holder's pid);\n"
        "        a DIR that holds a run already is refused (exit 2) unless --force, which\n"
        "        first removes that run's outputs (those files only, other files stay)\n"
        "  run --resume DIR [--set K=V]... [--new-trajectory] [--progress]\n"
        "        continues a stopped run from DIR/checkpoint (the same numbers as an\n"
        "        uninterrupted run; --new-trajectory: for a run kept without its\n"
        "        DIR/trajectory.csv, a new one begins after the checkpoint); --set, or\n"
        "        an edit of DIR/scene.ini, may change\n",
        1},
    {"render",
        "  render DIR [--set render.KEY=VALUE]... [-o FILE.mp4] [--from T0] [--to T1] [--progress]\n"
        "  render DIR [--set render.KEY=VALUE]... --frame T OUT.png\n"
        "        re-renders a saved run (DIR/scene.ini, DIR/trajectory.csv) without\n"
        "        simulating: DIR/movie.mp4 (-o, --out: FILE.mp4 instead, its folder must\n"
        "        exist; written as FILE.mp4.part and renamed), or with --frame the still\n"
        "        at time T (tau; -o not taken); --from, --to: the movie shows only the\n"
        "        run's times T0 to T1 (tau), the path and drop-lines drawn from t = 0;\n"
        "        --set takes render.* keys only (another physics is another run);\n"
        "        interrupted (SIGINT/SIGTERM) it keeps the frames so far, exit 130/143\n", 0},
    {"export",
        "  export DIR [--every K] [-o OUT] [--no-traction] [--progress]\n"
        "        a saved run (DIR/scene.ini, DIR/trajectory.csv) as a VTK time series for\n"
        "        ParaView: OUT/run.pvd (OUT defaults to DIR/export) of the surfaces of body,\n"
        "        flagellum and hook with their velocity and traction (one BEM solve a\n"
        "        frame; --no-traction: none) (swimmer_NNNNN.vtp), the path of x^B\n"
        "        (path_NNNNN.vtp) and above a wall the wall (wall.vtp), at every K-th row (1)\n"
        "        and the last; OUT is written whole or not at all (an earlier export in it\n"
        "        is replaced)\n", 0},
    {"field",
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
        "        by W/2), --resolution NX,NY,NZ (100,50,50), OUT.csv and OUT.ini only\n", 0},
    {"resistance",
        "  resistance [SCENE] [--set K=V]... [--height H]\n"
        "        6x6 resistance matrix of the scene's cell body about its centre, body axis\n"
        "        along x (JSON); --height H puts a no-slip wall at z = 0, centre at z = H\n", 0},
    {"imgdiff",
        "  imgdiff A.png B.png [--diff D.png] [--threshold T] [--max-pixels K] [--shift S]\n"
        "          [--max-image-pixels N]\n"
        "        compares two images as a regression test does: a pixel differs when its\n"
        "        colour (YIQ distance 0..1) is more than T (0.03) from every colour of the\n"
        "        other image within S (1) pixels; exit 0 when at most K (10) pixels differ,\n"
        "        1 when more do (or reading or writing failed), 2 on bad input; --diff\n"
        "        writes where they lie over a faded A; an image of more than N pixels\n"
        "        (2^26) is refused from its header, before it is decoded\n", 0},
    {"plot",
        "  plot DIR|FILE.csv [--x COLUMN] [--y COLUMN,...] [--by COLUMN,...|none] [-o OUT.png]\n"
        "        a quick plot of any CSV hookswim writes (DIR: its trajectory.csv), PNG and\n"
        "        SVG (DIR/plot.png, else FILE.png); text columns are keys: a series per\n"
        "        value (--by: these columns, none: no keys), and one where t goes back;\n"
        "        default axes: psi against t, psi_star or h_mean against the first column\n"
        "        of numbers, else the next ones; two lengths (x, y, z, h, ...) get\n"
        "        equal scales\n", 0},
    {"figure",
        "  figure NAME|all [--out DIR] [--quick] [--partial | --redraw] [--progress] | --list\n"
        "        the paper's figures (all: fig1 to fig10) and the outcome map (outcome-map)\n"
        "        from hookswim's computations: DIR/NAME.png, .svg, the\n"
        "        numbers drawn (.csv), the scenes (NAME_*.ini), a line against the paper\n"
        "        (.txt); --quick: coarse and fast (DIR defaults to figures); --partial:\n"
        "        from the points its study has finished, running none (fig8, fig9)\n", 0},
    {"study",
        "  study DIR [--jobs N] [--progress] [--point K[,K...]] [--slurm]\n"
        "        runs the points of DIR/study.ini (one key varied), N at a time (default:\n"
        "        all cores), skipping finished points and resuming stopped ones;\n"
        "        mpirun -np N hookswim study DIR shares them among MPI ranks; --slurm\n"
        "        writes DIR/study.slurm, a job array; DIR/index.csv says what is done\n", 0},
    {"keys",
        "  keys\n"
        "        every scene key with its values, unit, default and meaning (Markdown)\n", 0},
};

static const char head[] =
    "usage: hookswim [--dry-run] [--threads N] COMMAND [SCENE] [options]\n"
    "\n"
    "Shum, Gaffney & Phan-Thien (2012) monotrichous bacterium in Stokes flow (BEM).\n"
    "\n"
    "commands (hookswim COMMAND --help: one of them):\n";

static const char options[] =
    "options:\n"
    "  --set SECTION.KEY=VALUE   override a scene key (repeatable)\n"
    "  --dry-run COMMAND ...     (first) check the command's arguments and scene, exit 0;\n"
    "                            nothing written or computed\n"
    "  --threads N               (first) compute on N threads (matrix assembly and OpenBLAS;\n"
    "                            default OMP_NUM_THREADS, else one per core)\n"
    "  -h, --help                this text (after a command: that command's)\n"
    "  --version                 version and build\n"
    "\n"
    "Without SCENE the built-in default scene (shape A, elastic hook, k^H = 1) is used.\n"
    "Units: lengths in abar, viscosity 1, motor torque 1, time in tau = 16 pi^2 abar^3\n"
    "mu / tau^M.  Exit status: 0 done, 1 computation failed (imgdiff: images differ),\n"
    "2 bad input, 130/143 stopped by SIGINT/SIGTERM (run, render: outputs kept).\n";

enum { N_HELP = sizeof HELP / sizeof HELP[0] };

static void entry(FILE *f, int i, int alone)
{
    fputs(alone ? "usage: hookswim " : "", f);
    fputs(alone ? HELP[i].text + 2 : HELP[i].text, f); /* alone: "  run ..." as "usage: hookswim run ..." */
    if (HELP[i].resume_keys) {
        char keys[256];
        hs_run_resume_keys_text(keys, sizeof keys);
        fprintf(f, "        %s only\n", keys);
    }
}

void hs_cli_usage(FILE *f)
{
    fputs(head, f);
    for (int i = 0; i < N_HELP; i++) entry(f, i, 0);
    fputs("\n", f);
    fputs(options, f);
}

int hs_cli_help(const char *cmd, FILE *f)
{
    for (int i = 0; i < N_HELP; i++)
        if (!strcmp(HELP[i].name, cmd)) {
            entry(f, i, 1);
            fputs("\n--set, --dry-run, --threads, exit status: hookswim --help\n", f);
            return 0;
        }
    return -1;
}

int hs_cli_wants_help(int argc, char **argv)
{
    for (int i = 2; i < argc; i++) {
        if (!strcmp(argv[i], "--set")) i++; /* its value, whatever it says */
        else if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) return 1;
    }
    return 0;
}

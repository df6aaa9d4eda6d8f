/* cli.h - what the command-line commands share: arguments, scene loading, reporting.
 *
 * Only the command line prints for the user and exits.  Exit status: 0 done, 1 a
 * computation failed, 2 bad input (scene, key, value, argument).
 */
#ifndef HOOKSWIM_CLI_H
#define HOOKSWIM_CLI_H

#include "hookswim/csv.h"
#include "hookswim/scene.h"

#include <cjson/cJSON.h>
#include <stdio.h>

#ifdef HS_HAVE_RENDER
#include "hookswim/movie.h"
#endif

enum { HS_EXIT_COMPUTE = 1, HS_EXIT_INPUT = 2, HS_MAX_SETS = HS_SCENE_MAX_SETS };

typedef struct hs_args {
    const char *scene;                /* SCENE, or NULL for the built-in default */
    const char *sets[HS_MAX_SETS];    /* --set SECTION.KEY=VALUE */
    int n_sets;
    const char *out;                  /* --out DIR */
    const char *sweep;                /* --sweep KEY=START:STOP:STEP */
    int has_height;
    double height;                    /* --height H */
    int progress;                     /* --progress: progress line even when not a tty */
    const char *resume;               /* --resume DIR */
    int force;                        /* --force: a new run replaces the one in --out DIR */
    int new_trajectory;               /* --new-trajectory (with --resume) */
} hs_args;

/* hookswim --dry-run COMMAND ...: set by main.c before the command runs.  Each command
 * returns 0 as soon as its arguments, and the scene (study, run directory) they name
 * when it exists, have been parsed and validated, before it creates a directory, takes
 * a lock, writes a file or computes anything.  tests/readme_commands.sh checks every
 * command line of README.md this way. */
extern int hs_cli_dry_run;

/* Which options a command takes. */
enum { HS_OPT_HEIGHT = 1, HS_OPT_OUT = 2, HS_OPT_SWEEP = 4, HS_OPT_PROGRESS = 8, HS_OPT_RESUME = 16,
       HS_OPT_FORCE = 32 };

/* hs_csv_read, its error printed: 0, or HS_EXIT_INPUT / HS_EXIT_COMPUTE. */
int hs_cli_read_csv(const char *path, const char *const *names, int n, int flags, hs_csv *out);

/* A time left for a progress line in buf: "?" when not known (not finite, or negative
 * before any progress), else "12 s", "14 min" or "2.5 h" (never "-0 s"). */
const char *hs_cli_eta(double seconds, char *buf, size_t n);

/* Reports a bad command line on stderr; returns HS_EXIT_INPUT. */
int hs_cli_bad(const char *what, const char *arg);

/* Parses argv[2..] into a; returns 0 or an exit status. */
int hs_cli_parse(int argc, char **argv, int allowed, hs_args *a);

/* Loads the scene of a; returns 0 or an exit status (message printed). */
int hs_cli_load(const hs_args *a, hs_scene *sc);

/* Reports a library failure for scene sc; returns the exit status (2 for bad input). */
int hs_cli_fail(const hs_scene *sc, const hs_error *err);

/* The resolved scene as INI text (malloc'd; NULL when out of memory). */
char *hs_cli_scene_text(const hs_scene *sc);

/* Prints the JSON document whole to stdout with the resolved scene added, frees it. */
int hs_cli_emit(cJSON *root, const hs_scene *sc);

/* Writes text to DIR/name through a temporary file and a rename, so that a reader
 * never sees half a file.  Returns 0, or -1 with the file and the reason printed. */
int hs_cli_write_file(const char *dir, const char *name, const char *text);

/* Creates DIR if missing; returns 0 or an exit status (message printed). */
int hs_cli_make_dir(const char *dir);

/* What a run left in dir: the files run_dir.h lists but run.lock (scene.ini,
 * trajectory.csv, checkpoint, summary.json and their temporary files), the movie and the
 * stills' folder of cmd_run.c and render (movie.mp4, movie.mp4.part, frames/) and plot's
 * picture (plot.png, plot.svg).  The scene file a run is given (scene, may be NULL) is
 * not counted when it is dir/scene.ini itself.  Returns how many there are, their names
 * comma-separated in names (n bytes). */
int hs_cli_run_outputs(const char *dir, const char *scene, char *names, size_t n);

/* Removes what hs_cli_run_outputs counts (with their temporary files), and nothing else:
 * in frames/ only the stills (still_NNNNN.png), the folder itself when that leaves it
 * empty.  keep: HS_KEEP_MOVIE, HS_KEEP_FRAMES when a new run has opened its
 * movie.mp4.part or created frames/ already: they stay.  Each failure is said on stderr;
 * returns how many there were. */
enum { HS_KEEP_MOVIE = 1, HS_KEEP_FRAMES = 2 };
int hs_cli_clear_run(const char *dir, const char *scene, int keep);

/* The help (help.c): every command's text (hookswim --help) to f; one command's to f,
 * 0, or -1 when cmd is no command; whether argv[2..] asks for help (-h or --help, not
 * as the value of a --set). */
void hs_cli_usage(FILE *f);
int hs_cli_help(const char *cmd, FILE *f);
int hs_cli_wants_help(int argc, char **argv);

/* The commands. */
int hs_cmd_resistance(int argc, char **argv);
int hs_cmd_steady(int argc, char **argv);
int hs_cmd_run(int argc, char **argv);
int hs_cmd_study(int argc, char **argv);
int hs_cmd_export(int argc, char **argv);

/* Runs the study in dir (cmd_study.c): jobs at a time (jobs_given: as asked, else one per
 * MPI rank under mpirun), the progress line when show, only the n_only points only[] (all
 * when n_only is 0), or writes the Slurm script (slurm).  Returns the exit status. */
int hs_cli_study_run(const char *dir, int jobs, int jobs_given, int show, const int *only, int n_only, int slurm);
int hs_cmd_plot(int argc, char **argv);
int hs_cmd_figure(int argc, char **argv);
#ifdef HS_HAVE_RENDER
int hs_cmd_render(int argc, char **argv);
int hs_cmd_field(int argc, char **argv);
int hs_cmd_imgdiff(int argc, char **argv);

/* The movie options the scene's render.* keys give (size, fps, time_per_second, camera,
 * gl, path, overlay, axes, drop-lines, colours into *style, which mo->style points to);
 * the outputs (paths, t_end, stills) left empty. */
void hs_cli_movie_opts(const hs_scene *sc, hs_movie_opts *mo, hs_render_style *style);

/* With render.flow: the full BEM dynamics the movie solves each frame's flow with (the
 * scene's quadrature and wall), into *out (hs_dynamics_free); without, *out = NULL. */
hs_status hs_cli_flow_dynamics(const hs_scene *sc, const hs_swimmer *s, hs_dynamics **out, hs_error *err);
#endif

#endif

/* bench_pitch_origin - where the near-wall pitch comes from (issue 19): at frozen poses
 * (x^B at h = 0.9, 1.0, 1.1 abar, e^B_z = -0.12 ... 0 in steps of 0.02, e^B's horizontal
 * part along x), the rate d(e^B_z)/dt = (Omega^B x e^B)_z averaged over the flagellum's
 * turn about e^B (PHASES turns of the body about e^B at motor phase 0: the body is
 * axisymmetric, so a roll of the body by rho places the flagellum as the phase rho does),
 * for three hook states:
 *   rigid   the rigid-hook model (hook.model = rigid);
 *   frozen  the elastic swimmer's shape at the free steady hook with the flagellum attached
 *           rigidly (no hook unknowns: the rigid model's mechanics with the elastic model's
 *           geometry, its flagellum at full amplitude from the hook's end, tilted by psi*);
 *   steady  the elastic hook (k^H = 1) at the free swimmer's steady state;
 *   quasi   the elastic hook at its quasi-static state at that pose and phase: the hook
 *           state whose rates ndot, mdot vanish there (Newton, hs_steady_solve, with the
 *           image part placed at the answer again until it stops moving).
 * Each is split by which part's wall image enters the matrix (wall_lab.h's lab-frame solve,
 * equal to the production's rates to 4e-11): Blake's tensor whole (all), only the body's
 * image (the flagellum's removed), only the flagellum's (the body's removed), and none
 * (free space: zero on the average by symmetry, a check).  At a frozen hook state the
 * hook's force and torque on each part are set by the state (tau^B = m^B), so the torques
 * per part do not say where the pitch comes from; which part's reflected flow tilts the
 * swimmer does.  A hook state that puts a node on or below the wall at one of the phases
 * (the free steady hook within 0.005 abar of it) has no value at that pose (NaN).
 * Prints a table, writes PREFIX.csv and (with PLplot) PREFIX.png.
 * Usage: bench_pitch_origin [NODES [PHASES [PREFIX]]]   (defaults 548, 6, pitch_origin) */
#include "hookswim/dynamics.h"
#include "hookswim/steady.h"
#include "hookswim/vec3.h"
#include "../wall_lab.h"
#ifdef HS_HAVE_PLOT
#include "hookswim/plot.h"
#endif

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

enum { NH = 3, NE = 7, NM = 4, NV = 4 };
static const double heights[NH] = {0.9, 1.0, 1.1};
static const char *models[NM] = {"rigid", "frozen", "steady", "quasi"};
static const int variants[NV] = {LAB_IMAGE_ALL, LAB_IMAGE_BODY, LAB_IMAGE_FLAG, 0};

static double pitch_rate(const lab_result *l, const double Q[9])
{
    const double eB[3] = {Q[0], Q[3], Q[6]};
    double c[3];
    hs_v3_cross(c, l->Wlab, eB);
    return c[2];
}

/* The quasi-static hook at x, Q (phase 0) from z (in/out): Newton with the image part held,
 * placed again at the answer, at most 4 times, until the answer moves by less than 1e-7 of
 * the hook's scales.  Returns the placings, or -1. */
static int quasi_static(hs_dynamics *d, const double x[3], const double Q[9], hs_hook_state *z, int *newton)
{
    hs_error err;
    hs_steady_opts so = hs_steady_opts_default();
    for (int k = 0; k < 4; k++) {
        hs_steady st;
        if (hs_dynamics_set_wall_pose(d, x, Q, z, &err) || hs_steady_solve(d, z, &so, &st, &err)) return -1;
        *newton += st.iterations;
        double zz[5] = {z->n[0], z->n[1], z->n[2], z->m[0], z->m[1]}, sc[5], mv = 0;
        hs_dynamics_scales(d, zz, sc);
        for (int c = 0; c < 3; c++) mv = fmax(mv, fmax(fabs(st.h.n[c] - z->n[c]) / sc[c], c < 2 ? fabs(st.h.m[c] - z->m[c]) / sc[3 + c] : 0));
        *z = st.h;
        if (mv < 1e-7) return k + 1;
    }
    return 4;
}

int main(int argc, char **argv)
{
    int nodes = argc > 1 ? atoi(argv[1]) : 548, P = argc > 2 ? atoi(argv[2]) : 6;
    const char *prefix = argc > 3 ? argv[3] : "pitch_origin";
    if (nodes < 100 || P < 1 || P > 64) {
        fprintf(stderr, "usage: bench_pitch_origin [NODES (>= 100) [PHASES (1-64) [PREFIX]]]\n");
        return 2;
    }
    hs_error err;
    hs_swimmer *sw[2];
    hs_dynamics *dw = NULL, *df = NULL;
    for (int m = 0; m < 2; m++) {
        hs_swimmer_params p;
        hs_swimmer_params_preset(&p, 'A');
        p.mesh_nodes = nodes;
        p.hook_model = m ? HS_HOOK_KIRCHHOFF : HS_HOOK_RIGID;
        if (hs_swimmer_create(&p, &sw[m], &err)) {
            fprintf(stderr, "bench_pitch_origin: %s\n", err.msg);
            return 1;
        }
    }
    hs_bem_opts o = hs_bem_opts_default(), ow = o;
    ow.wall = 1;
    hs_steady st;
    hs_hook_state g = hs_steady_default_guess();
    hs_steady_opts so = hs_steady_opts_default();
    if (hs_dynamics_create(sw[1], &ow, &dw, &err) || hs_dynamics_create(sw[1], &o, &df, &err) ||
        hs_steady_solve(df, &g, &so, &st, &err)) {
        fprintf(stderr, "bench_pitch_origin: %s\n", err.msg);
        return 1;
    }
    const int steps = hs_dynamics_hook_steps(dw);
    printf("pitch rate d(e^B_z)/dt (rad/tau, < 0: tail further down) averaged over %d phases; shape A, %d nodes, "
           "k^H = 1 (free steady psi* = %.4f)\n", P, sw[1]->body.n_nodes + sw[1]->flag.n_nodes, st.psi_star);
    static double rate[NH][NE][NM][NV], psiq[NH][NE], gap[NH][NE][NM];
    double t0 = (double)clock() / CLOCKS_PER_SEC;
    int newton = 0;
    for (int ih = 0; ih < NH; ih++)
        for (int ie = 0; ie < NE; ie++) {
            const double ez = -0.12 + 0.02 * ie, x[3] = {0, 0, heights[ih]};
            hs_hook_state zq = st.h; /* continued from phase to phase */
            psiq[ih][ie] = 0;
            for (int m = 0; m < NM; m++) {
                gap[ih][ie][m] = INFINITY;
                for (int v = 0; v < NV; v++) rate[ih][ie][m][v] = 0;
            }
            for (int k = 0; k < P; k++) {
                double Q[9];
                lab_orientation(ez, 0, 2 * M_PI * k / P, Q); /* e^B = (c, 0, ez), rolled */
                hs_hook_state hz[NM] = {{{0, 0, 0}, {0, 0, -1}, 0}, st.h, st.h, zq};
                hz[1].phi = hz[2].phi = 0;
                hs_hook_pose pose;
                int bad[NM] = {0, 0, 0, 0};
                /* the free steady hook through the wall at this phase: no frozen or steady value */
                bad[1] = bad[2] = hs_dynamics_pose(dw, &hz[1], &pose, NULL, &err) ||
                                  !(hs_dynamics_wall_gap(dw, x, Q, &pose) > 0.005);
                if (quasi_static(dw, x, Q, &zq, &newton) < 0) { /* from the last phase's */
                    zq = st.h;
                    bad[3] = quasi_static(dw, x, Q, &zq, &newton) < 0;
                    if (bad[3]) zq = st.h;
                }
                hz[3] = zq;
                for (int m = 0; m < NM; m++)
                    for (int v = 0; v < NV && !bad[m]; v++) {
                        lab_result l;
                        bad[m] = m == 0   ? lab_solve_rigid(sw[0], x, Q, 0, variants[v], &l)
                                 : m == 1 ? lab_solve_frozen(sw[1], steps, x, Q, hz[m].n, hz[m].m, 0, variants[v], &l)
                                          : lab_solve(sw[1], steps, x, Q, hz[m].n, hz[m].m, 0, variants[v], &l);
                        if (bad[m]) break;
                        rate[ih][ie][m][v] += pitch_rate(&l, Q) / P;
                        gap[ih][ie][m] = fmin(gap[ih][ie][m], l.gap);
                        if (m == 3 && v == 0) {
                            hs_hook_pose pq;
                            if (!hs_dynamics_pose(dw, &hz[3], &pq, NULL, &err)) psiq[ih][ie] += pq.psi / P;
                        }
                    }
                for (int m = 0; m < NM; m++)
                    if (bad[m])
                        for (int v = 0; v < NV; v++) rate[ih][ie][m][v] = NAN;
            }
            printf("h %.2f e^B_z %+.2f |", x[2], ez);
            for (int m = 0; m < NM; m++)
                printf(" %s %+8.4f (body image %+8.4f, flagellum image %+8.4f, none %+.0e) |", models[m],
                       rate[ih][ie][m][0], rate[ih][ie][m][1], rate[ih][ie][m][2], rate[ih][ie][m][3]);
            printf(" quasi psi %.4f\n", psiq[ih][ie]);
            fflush(stdout);
        }
    printf("%.0f s of CPU, %d Newton iterations for the quasi-static hooks\n", (double)clock() / CLOCKS_PER_SEC - t0,
           newton);
    char path[1024];
    snprintf(path, sizeof path, "%s.csv", prefix);
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "bench_pitch_origin: cannot write %s\n", path);
        return 1;
    }
    fprintf(f, "h,eB_z,hook,pitch_all,pitch_body_image,pitch_flag_image,pitch_none,lowest_node,psi_quasi\n");
    for (int ih = 0; ih < NH; ih++)
        for (int ie = 0; ie < NE; ie++)
            for (int m = 0; m < NM; m++)
                fprintf(f, "%.2f,%.2f,%s,%.8g,%.8g,%.8g,%.3g,%.5g,%.6g\n", heights[ih], -0.12 + 0.02 * ie, models[m],
                        rate[ih][ie][m][0], rate[ih][ie][m][1], rate[ih][ie][m][2], rate[ih][ie][m][3],
                        gap[ih][ie][m], m == 3 ? psiq[ih][ie] : 0.0);
    fclose(f);
    printf("wrote %s\n", path);
#ifdef HS_HAVE_PLOT
    /* top row: the pitch rate of the three hook states; bottom row: rigid and quasi-static
     * split into the body's image and the flagellum's image */
    static double xs[NE], ys[2 * NH][6][NE];
    static char titles[2 * NH][64];
    hs_plot_series series[2 * NH][6];
    hs_plot_panel panels[2 * NH];
    static const hs_plot_ref zero = {0, 0, NULL};
    for (int ie = 0; ie < NE; ie++) xs[ie] = -0.12 + 0.02 * ie;
    for (int ih = 0; ih < NH; ih++)
        for (int row = 0; row < 2; row++) {
            int pn = row * NH + ih, ns = 0;
            for (int j = 0; j < (row ? 6 : 4); j++) {
                int m = row ? (j < 2 ? 0 : j < 4 ? 1 : 3) : j, v = row ? 1 + j % 2 : 0;
                for (int ie = 0; ie < NE; ie++) ys[pn][j][ie] = rate[ih][ie][m][v];
                static const char *top[4] = {"rigid", "attached", "free steady", "quasi-static"};
                static const char *bot[6] = {"rigid, body", "rigid, flagellum", "attached, body", "attached, flagellum",
                                             "quasi-static, body", "quasi-static, flagellum"};
                series[pn][ns++] = (hs_plot_series){xs, ys[pn][j], NE, row ? bot[j] : top[j], HS_PLOT_LINE_POINTS,
                                                    m, row && j % 2, NULL};
            }
            snprintf(titles[pn], sizeof titles[pn], "(%c) h = %.1f ā", 'a' + pn, heights[ih]);
            panels[pn] = (hs_plot_panel){"e#uB#d#dz#u (tail down < 0)",
                                         row ? "with one part's image only (rad/τ̄)" : "d e#uB#d#dz#u/dt (rad/τ̄)",
                                         titles[pn], series[pn], ns, &zero, 1, -0.125, 0.005, row ? -0.3 : -0.2,
                                         row ? 0.05 : 0.03, ih == 0 ? HS_LEGEND_BOTTOM_LEFT : HS_LEGEND_NONE, NULL, 0, 0};
        }
    snprintf(path, sizeof path, "%s.png", prefix);
    hs_plot_opts po = {1800, 1000, 3, NULL, NULL};
    if (hs_plot_write(path, panels, 2 * NH, &po, &err)) {
        fprintf(stderr, "bench_pitch_origin: %s\n", err.msg);
        return 1;
    }
    printf("wrote %s\n", path);
#endif
    hs_dynamics_free(dw);
    hs_dynamics_free(df);
    for (int m = 0; m < 2; m++) hs_swimmer_free(sw[m]);
    return 0;
}

/* bench_run - seconds of computing per motor revolution of free swimming (shape A,
 * elastic hook, k^H = 1, default resolution, dt = 0.01 tau, BDF2), from the steady state
 * and from a hook bent out of it, on one core and on all; with the breakdown: rod,
 * assembly, LU + solve, BEM solves and Newton iterations per step.  A benchmark: it
 * prints figures, it asserts nothing. */
#include "hookswim/steady.h"
#include "hookswim/stepper.h"
#include "bench_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv)
{
    double revs = argc > 1 ? atof(argv[1]) : 1.0;
    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, 'A');
    hs_swimmer *s;
    hs_dynamics *d;
    hs_error err;
    hs_bem_opts o = hs_bem_opts_default();
    hs_steady ss;
    hs_steady_opts so = hs_steady_opts_default();
    const hs_hook_state guess = hs_steady_default_guess();
    double t0 = now();
    if (hs_swimmer_create(&p, &s, &err) || hs_dynamics_create(s, &o, &d, &err)) {
        fprintf(stderr, "bench_run: %s\n", err.msg);
        return 1;
    }
    double t_setup = now() - t0;
    if (hs_steady_solve(d, &guess, &so, &ss, &err)) {
        fprintf(stderr, "bench_run: %s\n", err.msg);
        return 1;
    }
    printf("hookswim run benchmark: shape A, k^H = 1, %d nodes, dt = 0.01 tau, BDF2, %.2g revolutions\n",
           s->body.n_nodes + s->flag.n_nodes, revs);
    printf("set-up (meshes, fixed blocks): %.2f s\n\n", t_setup);
    printf("%-22s %-10s %7s %9s %8s %8s %8s %8s %9s\n", "start", "geometry", "threads", "s/rev", "rod%", "asm%",
           "LU%", "solves/st", "newton/st");
    /* each placing of the geometry in a step (stepper.h) on one thread, the default on 2 */
    static const struct { int th, geometry; } runs[4] = {
        {1, HS_GEOMETRY_IMPLICIT}, {1, HS_GEOMETRY_PREDICTED}, {1, HS_GEOMETRY_CORRECTED}, {2, HS_GEOMETRY_CORRECTED}};
    static const char *gname[] = {"corrected", "predicted", "implicit"};
    for (int start = 0; start < 2; start++)
        for (int g = 0; g < 4; g++) {
            const int th = runs[g].th;
            threads(th);
            hs_hook_state h = ss.h;
            if (start) h.m[0] += 0.1;
            const double x0[3] = {0, 0, 0}, Q0[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
            hs_state st;
            hs_stepper_opts so2 = hs_stepper_opts_default();
            so2.dt = 0.01;
            so2.geometry = (hs_geometry)runs[g].geometry;
            so2.duration = revs * 2 * M_PI / ss.r.omega_M;
            double tot0[3], tot1[3];
            long c0 = hs_dynamics_totals(d, tot0), newton = 0;
            double w0 = now();
            if (hs_state_init(d, x0, Q0, &h, &st, &err) || hs_run(d, &st, &so2, count_newton, &newton, &err)) {
                fprintf(stderr, "bench_run: %s\n", err.msg);
                return 1;
            }
            double wall = now() - w0, done = st.h.phi / (2 * M_PI);
            long c1 = hs_dynamics_totals(d, tot1);
            double sum = 0, part[3];
            for (int k = 0; k < 3; k++) sum += (part[k] = tot1[k] - tot0[k]);
            printf("%-22s %-10s %7d %9.2f %7.1f%% %7.1f%% %7.1f%% %8.1f %9.2f\n",
                   start ? "hook bent (m1 + 0.1)" : "steady state", gname[runs[g].geometry], th, wall / done, 100 * part[0] / sum,
                   100 * part[1] / sum, 100 * part[2] / sum, (double)(c1 - c0) / st.step,
                   (double)newton / st.step);
        }
    hs_dynamics_free(d);
    hs_swimmer_free(s);
    return 0;
}

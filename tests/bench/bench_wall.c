/* bench_wall - seconds of computing per motor revolution above the wall (shape A, default
 * resolution, dt = 0.01 tau (or DT), x^B at 1.2 abar, body axis level), for the rigid hook and
 * the elastic hook (k^H = 1, from the free steady state), after one revolution of
 * settling, on one core and on two, with each placing of the geometry and each linear
 * solver (dynamics.h: direct, gmres); wall-clock and CPU seconds per revolution, with the
 * breakdown: the wall's image part, the other assembly, the linear solves, solves and
 * factorisations per step, GMRES iterations per GMRES solve, Newton iterations per step.
 * A benchmark: it prints figures, it asserts nothing.
 * Usage: bench_wall [REVOLUTIONS [DT]]   (the elastic wall scenes use DT = 0.005) */
#include "hookswim/steady.h"
#include "hookswim/stepper.h"
#include "bench_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

typedef struct counts {
    double img, tot[3];
    long solves, factor, refined;
} counts;

static void read_counts(const hs_dynamics *d, counts *c)
{
    hs_dynamics_wall_totals(d, &c->img);
    c->solves = hs_dynamics_totals(d, c->tot);
    c->factor = hs_dynamics_solver_counts(d, &c->refined);
}

int main(int argc, char **argv)
{
    double revs = argc > 1 ? atof(argv[1]) : 1.0, dt = argc > 2 ? atof(argv[2]) : 0.01;
    if (!(revs > 0) || !(dt > 0) || dt > 0.1) {
        fprintf(stderr, "usage: bench_wall [REVOLUTIONS (> 0) [DT (tau, 0 < DT <= 0.1)]]\n");
        return 2;
    }
    hs_error err;
    printf("hookswim near-wall benchmark: shape A, x^B at 1.2 abar, dt = %g tau, BDF2, %.2g revolutions "
           "after one of settling\n\n", dt, revs);
    printf("%-10s %-10s %-7s %7s %8s %8s %7s %7s %7s %9s %9s %8s %9s\n", "hook", "geometry", "solver", "threads", "s/rev",
           "cpu/rev", "image%", "asm%", "solve%", "solves/st", "factor/st", "gmres/it", "newton/st");
    for (int model = 0; model < 2; model++) {
        hs_swimmer_params p;
        hs_swimmer_params_preset(&p, 'A');
        p.hook_model = model ? HS_HOOK_KIRCHHOFF : HS_HOOK_RIGID;
        hs_swimmer *s;
        hs_dynamics *d, *fd;
        hs_bem_opts o = hs_bem_opts_default(), ow = o;
        ow.wall = 1;
        if (hs_swimmer_create(&p, &s, &err) || hs_dynamics_create(s, &o, &fd, &err) ||
            hs_dynamics_create(s, &ow, &d, &err)) {
            fprintf(stderr, "bench_wall: %s\n", err.msg);
            return 1;
        }
        hs_hook_state h = {{0, 0, 0}, {0, 0, -1}, 0};
        double omega = 40;
        if (model) {
            hs_steady ss;
            hs_steady_opts so = hs_steady_opts_default();
            const hs_hook_state guess = hs_steady_default_guess();
            if (hs_steady_solve(fd, &guess, &so, &ss, &err)) {
                fprintf(stderr, "bench_wall: %s\n", err.msg);
                return 1;
            }
            h = ss.h;
            omega = ss.r.omega_M;
        }
        /* the rigid hook on 1 and 2 threads; the elastic hook with each placing of the
         * geometry in a step (stepper.h) on one thread, the default also on 2 */
        static const struct { int th, geometry, solver; } runs[2][7] = {
            {{1, HS_GEOMETRY_PREDICTED, HS_SOLVER_DIRECT}, {2, HS_GEOMETRY_PREDICTED, HS_SOLVER_DIRECT}},
            {{1, HS_GEOMETRY_IMPLICIT, HS_SOLVER_DIRECT}, {1, HS_GEOMETRY_PREDICTED, HS_SOLVER_DIRECT},
             {1, HS_GEOMETRY_CORRECTED, HS_SOLVER_DIRECT}, {1, HS_GEOMETRY_CORRECTED, HS_SOLVER_GMRES},
             {2, HS_GEOMETRY_CORRECTED, HS_SOLVER_DIRECT}, {2, HS_GEOMETRY_CORRECTED, HS_SOLVER_GMRES}}};
        static const char *gname[] = {"corrected", "predicted", "implicit"}, *sname[] = {"direct", "gmres"};
        for (int k = 0; k < 7 && runs[model][k].th; k++) {
            const int th = runs[model][k].th;
            threads(th);
            hs_dynamics_set_solver(d, (hs_solver)runs[model][k].solver);
            const double x0[3] = {0, 0, 1.2}, Q0[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
            hs_state st;
            hs_stepper_opts so2 = hs_stepper_opts_default();
            so2.dt = dt;
            so2.geometry = (hs_geometry)runs[model][k].geometry;
            so2.duration = 2 * M_PI / omega; /* settling */
            long newton = 0;
            if (hs_state_init(d, x0, Q0, &h, &st, &err) || hs_run(d, &st, &so2, NULL, NULL, &err)) {
                fprintf(stderr, "bench_wall: %s\n", err.msg);
                return 1;
            }
            counts c0, c1;
            read_counts(d, &c0);
            int step0 = st.step;
            hs_solver_stats k0, k1;
            hs_dynamics_solver_stats(d, &k0);
            double phi0 = st.h.phi, w0 = now(), cpu0 = (double)clock() / CLOCKS_PER_SEC;
            so2.duration = st.t + revs * 2 * M_PI / omega;
            if (hs_run(d, &st, &so2, count_newton, &newton, &err)) {
                fprintf(stderr, "bench_wall: %s\n", err.msg);
                return 1;
            }
            double wall = now() - w0, done = (st.h.phi - phi0) / (2 * M_PI);
            double cpu = (double)clock() / CLOCKS_PER_SEC - cpu0;
            hs_dynamics_solver_stats(d, &k1);
            const long ks = k1.solves - k0.solves;
            read_counts(d, &c1);
            int steps = st.step - step0;
            double img = c1.img - c0.img, as = c1.tot[1] - c0.tot[1], so = c1.tot[2] - c0.tot[2];
            printf("%-10s %-10s %-7s %7d %8.2f %8.2f %6.1f%% %6.1f%% %6.1f%% %9.2f %9.2f %8.2f %9.2f\n",
                   model ? "kirchhoff" : "rigid", model ? gname[runs[model][k].geometry] : "-",
                   sname[runs[model][k].solver], th, wall / done, cpu / done, 100 * img / wall, 100 * as / wall,
                   100 * so / wall, (double)(c1.solves - c0.solves) / steps, (double)(c1.factor - c0.factor) / steps,
                   ks > 0 ? (double)(k1.iterations - k0.iterations) / ks : 0, (double)newton / steps);
        }
        hs_dynamics_free(d);
        hs_dynamics_free(fd);
        hs_swimmer_free(s);
    }
    return 0;
}

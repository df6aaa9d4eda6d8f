/* Holding the geometry (dynamics.h, hs_dynamics_hold_geometry): the 12 x 12 solve with
 * the single-layer part held at a hook state gives the full system's rates at that state,
 * in free space and above a wall; at a nearby state it takes the rod's part from that
 * state (the geometry's part of the change, a large one for a bend, is what is held);
 * asked at another phase it refuses. */
#include "hookswim/dynamics.h"
#include "hookswim/vec3.h"
#include "test_util.h"
#include "test_swimmer.h"

#include <math.h>
#include <stdio.h>

/* Largest difference over all rates relative to the largest of each group's reference. */
static double rates_diff(const hs_rates *a, const hs_rates *b)
{
    double e = 0, su = 0, sz = 0;
    for (int k = 0; k < 3; k++) {
        su = fmax(su, fmax(fabs(b->U[k]), fabs(b->Omega[k])));
        sz = fmax(sz, fabs(b->ndot[k]) + fabs(b->mdot[k]));
    }
    su = fmax(su, fabs(b->omega_M));
    for (int k = 0; k < 3; k++) {
        e = fmax(e, fmax(fabs(a->U[k] - b->U[k]), fabs(a->Omega[k] - b->Omega[k])) / su);
        e = fmax(e, fmax(fabs(a->ndot[k] - b->ndot[k]), fabs(a->mdot[k] - b->mdot[k])) / sz);
    }
    return fmax(e, fabs(a->omega_M - b->omega_M) / su);
}

static int check(hs_dynamics *d, const char *where)
{
    hs_error err;
    /* a bent hook, off its balance, so that every rate is non-zero */
    const hs_hook_state h = {{0.04, -0.02, -0.3}, {0.12, 0.05, -1}, 0.4};
    hs_hook_state h2 = h;
    h2.m[0] += 0.01; /* about 1e-2 of the hook's moment scale */
    h2.n[1] += 0.005;
    hs_rates full, full2, held, held2, bad;
    if (hs_dynamics_rates(d, &h, &full, &err) || hs_dynamics_rates(d, &h2, &full2, &err) ||
        hs_dynamics_hold_geometry(d, &h, &err) || hs_dynamics_rates(d, &h, &held, &err) ||
        hs_dynamics_rates(d, &h2, &held2, &err)) {
        printf("error: %s\n", err.msg);
        return 1;
    }
    double e0 = rates_diff(&held, &full);
    hs_test(e0 < 1e-9, "%s: rates with the geometry held at the state = the full system's: %.2e", where, e0);
    double moved = rates_diff(&full2, &full), e2 = rates_diff(&held2, &full2);
    printf("%s: a nearby state changes the rates by %.3e; held there they are off by %.3e\n", where, moved,
           e2);
    /* a bend of the hook tilts the flagellum, and the geometry carries a large part of the
     * change (measured: 0.13 of 0.22 in free space, 0.077 of 0.19 above the wall), hence
     * stepper.h's corrected pass */
    double rod = rates_diff(&held2, &held);
    hs_test(moved > 1e-3 && rod > 0.2 * moved && e2 < 0.8 * moved,
            "%s: the held geometry takes the rod's part from the state asked (the rod's part %.2e, the "
            "geometry's %.2e, of a change %.2e)", where, rod, e2, moved);
    hs_hook_state h3 = h;
    h3.phi += 0.1;
    hs_status st = hs_dynamics_rates(d, &h3, &bad, &err);
    hs_test(st == HS_EINPUT, "%s: rates at another phase than the held one are refused (%s)", where,
            st ? err.msg : "accepted");
    hs_dynamics_release_geometry(d);
    st = hs_dynamics_rates(d, &h3, &bad, &err);
    hs_test(st == HS_OK && !hs_dynamics_geometry_held(d), "%s: released, any phase again", where);
    return 0;
}

int main(void)
{
    hs_error err;
    hs_swimmer *s;
    hs_dynamics *d, *dw;
    if (test_swimmer(HS_HOOK_KIRCHHOFF, 300, &s, &d, &dw)) return 1;
    if (check(d, "free space")) return 1;
    /* above the wall: x^B at 1.2, the body tilted 0.1 rad towards it */
    const double x[3] = {0, 0, 1.2}, c = cos(0.1), sn = sin(0.1);
    const hs_hook_state h = {{0.04, -0.02, -0.3}, {0.12, 0.05, -1}, 0.4};
    double Qr[9]; /* columns e^B, e^perp, e^B x e^perp: a proper rotation */
    const double eB[3] = {c, 0, -sn}, ep[3] = {0, 1, 0};
    double e3[3];
    hs_v3_cross(e3, eB, ep);
    for (int a = 0; a < 3; a++) {
        Qr[3 * a] = eB[a];
        Qr[3 * a + 1] = ep[a];
        Qr[3 * a + 2] = e3[a];
    }
    if (hs_dynamics_set_wall_pose(dw, x, Qr, &h, &err)) {
        printf("error: %s\n", err.msg);
        return 1;
    }
    if (check(dw, "above the wall")) return 1;
    /* setting the wall pose releases a held geometry (it held the old image part) */
    if (hs_dynamics_hold_geometry(dw, &h, &err) || hs_dynamics_set_wall_pose(dw, x, Qr, &h, &err)) {
        printf("error: %s\n", err.msg);
        return 1;
    }
    hs_test(!hs_dynamics_geometry_held(dw), "setting the wall pose releases the held geometry");
    hs_dynamics_free(d);
    hs_dynamics_free(dw);
    hs_swimmer_free(s);
    return hs_test_summary();
}

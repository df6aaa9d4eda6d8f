/* hs_dynamics_match_pose: the hook state that places the flagellum where another hook
 * (another stiffness, length or twist ratio) had it, as a continued study point starts
 * (study.h).  For shape A's hook at k^H = 0.8 in a bent state, at k^H = 1.25, 0.5 and at
 * another Gamma: the far end's position and frame matched to 1e-10; the loads scaled by the
 * stiffnesses alone miss by more than 1e-3 (the fixed twist moment), which is why the
 * phase and the loads are solved for; an unreachable place fails with HS_EFAIL. */
#include "hookswim/dynamics.h"
#include "hookswim/swimmer.h"
#include "test_util.h"

#include <math.h>
#include <stdio.h>

static hs_dynamics *pose_only(double stiffness, double gamma, hs_swimmer **s)
{
    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, 'A');
    p.hook_stiffness = stiffness;
    p.hook_gamma = gamma;
    hs_error err = {0};
    hs_dynamics *d = NULL;
    if (hs_swimmer_create(&p, s, &err) || hs_dynamics_create_pose_only(*s, &d, &err))
        hs_test(0, "pose-only dynamics at k^H = %g: %s", stiffness, err.msg);
    return d;
}

static double miss_of(const hs_hook_pose *a, const hs_hook_pose *b)
{
    double m = 0;
    for (int k = 0; k < 3; k++) m = fmax(m, fabs(a->XT[k] - b->XT[k]));
    for (int k = 0; k < 9; k++) m = fmax(m, fabs(a->DT[k] - b->DT[k]));
    return m;
}

int main(void)
{
    hs_swimmer *s0, *s1;
    hs_dynamics *d0 = pose_only(0.8, 1, &s0);
    if (!d0) return hs_test_summary();
    /* a bent state near the wall's (a near-wall run's, rounded) */
    const hs_hook_state h0 = {{0.3431, 0.2342, -0.2637}, {0.5314, -0.3285, -1}, 1.985};
    hs_hook_pose target, p;
    hs_error err = {0};
    hs_test(hs_dynamics_pose(d0, &h0, &target, NULL, &err) == HS_OK, "the source's pose");
    const double ks[3] = {1.25, 0.5, 0.8}, gs[3] = {1, 1, 2};
    for (int c = 0; c < 3; c++) {
        hs_dynamics *d1 = pose_only(ks[c], gs[c], &s1);
        if (!d1) continue;
        const double sc = ks[c] / 0.8;
        hs_hook_state h = h0;
        for (int a = 0; a < 3; a++) h.n[a] *= sc;
        h.m[0] *= sc, h.m[1] *= sc;
        hs_dynamics_pose(d1, &h, &p, NULL, &err);
        double scaled = miss_of(&p, &target), miss = -1;
        hs_status st = hs_dynamics_match_pose(d1, &target, &h, &miss, &err);
        if (!st) hs_dynamics_pose(d1, &h, &p, NULL, &err);
        double got = st ? INFINITY : miss_of(&p, &target);
        hs_test(st == HS_OK && got < 1e-10 && miss < 1e-10,
                "k^H = %g, Gamma = %g: the flagellum placed as at k^H = 0.8 to %.2g (reported %.2g)%s%s", ks[c], gs[c],
                got, miss, st ? ": " : "", st ? err.msg : "");
        if (gs[c] == 1)
            hs_test(scaled > 1e-3, "k^H = %g: the loads scaled by the stiffness alone miss by %.3g (> 1e-3)", ks[c],
                    scaled);
        hs_test(fabs(h.m[2] + 1) < 1e-15, "the twist moment stays -tau^M (%.17g)", h.m[2]);
        hs_dynamics_free(d1);
        hs_swimmer_free(s1);
    }
    /* a far end 0.5 abar off: no hook state of this length reaches it */
    hs_hook_pose far = target;
    far.XT[0] += 0.5;
    hs_hook_state h = h0;
    double miss = 0;
    hs_status st = hs_dynamics_match_pose(d0, &far, &h, &miss, &err);
    hs_test(st == HS_EFAIL && miss > 1e-3, "an unreachable place: HS_EFAIL (off by %.3g): %s", miss, err.msg);
    hs_dynamics_free(d0);
    hs_swimmer_free(s0);
    return hs_test_summary();
}

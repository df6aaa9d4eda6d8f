/* test_swimmer.h - what the dynamics tests share: shape A's swimmer (Table I) with the
 * hook model and mesh asked for, and its dynamics in free space and above the wall. */
#ifndef HOOKSWIM_TEST_SWIMMER_H
#define HOOKSWIM_TEST_SWIMMER_H

#include "hookswim/dynamics.h"

#include <stdio.h>

/* nodes <= 0: the default mesh.  Returns 0, or 1 after printing the error. */
static inline int test_swimmer(hs_hook_model model, int nodes, hs_swimmer **s, hs_dynamics **free_d,
                               hs_dynamics **wall_d)
{
    hs_error err;
    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, 'A');
    p.hook_model = model;
    if (nodes > 0) p.mesh_nodes = nodes;
    hs_bem_opts o = hs_bem_opts_default(), ow = o;
    ow.wall = 1;
    *s = NULL;
    *free_d = *wall_d = NULL;
    if (hs_swimmer_create(&p, s, &err) || hs_dynamics_create(*s, &o, free_d, &err) ||
        hs_dynamics_create(*s, &ow, wall_d, &err)) {
        printf("error: %s\n", err.msg);
        return 1;
    }
    return 0;
}

#endif

/* cmd_resistance.c - `hookswim resistance`: the cell body's 6x6 resistance matrix. */
#include "cli.h"

#include "hookswim/bem.h"
#include "hookswim/swimmer.h"

#include <stdio.h>

int hs_cmd_resistance(int argc, char **argv)
{
    hs_args a;
    hs_scene sc;
    int rc = hs_cli_parse(argc, argv, HS_OPT_HEIGHT, &a);
    if (rc || (rc = hs_cli_load(&a, &sc))) return rc;
    hs_error err;
    double ax, bx, centre[3] = {0, 0, a.has_height ? a.height : 0};
    hs_swimmer_body_axes(sc.swimmer.body_aspect, &ax, &bx); /* the body alone */
    int level = hs_swimmer_mesh_plan(&sc.swimmer).body_level;
    if (a.has_height && a.height <= bx) {
        fprintf(stderr, "hookswim: --height %g: the body (half-width %.4g abar across its axis) would "
                        "touch or cross the wall at z = 0; expected a height > %.4g\n",
                a.height, bx, bx);
        return HS_EXIT_INPUT;
    }
    if (hs_cli_dry_run) return 0;
    hs_mesh m = {0};
    hs_bem_opts o = hs_bem_opts_default();
    o.layer = sc.quad;
    o.wall = a.has_height;
    double R[36];
    if (hs_mesh_spheroid(ax, bx, centre, level, 0, &m, &err) ||
        hs_bem_resistance(&m, &o, centre, R, &err)) {
        hs_mesh_clear(&m);
        return hs_cli_fail(&sc, &err);
    }
    cJSON *root = cJSON_CreateObject();
    cJSON_AddNumberToObject(root, "nodes", m.n_nodes);
    hs_mesh_clear(&m);
    cJSON *rows = cJSON_AddArrayToObject(root, "R");
    for (int i = 0; i < 6; i++) cJSON_AddItemToArray(rows, cJSON_CreateDoubleArray(R + 6 * i, 6));
    const double axes[3] = {ax, bx, bx};
    cJSON_AddItemToObject(root, "semi_axes", cJSON_CreateDoubleArray(axes, 3));
    cJSON_AddItemToObject(root, "centre", cJSON_CreateDoubleArray(centre, 3));
    cJSON_AddBoolToObject(root, "wall", a.has_height);
    cJSON_AddStringToObject(root, "order", "(Fx,Fy,Fz,Tx,Ty,Tz) = R (Ux,Uy,Uz,Wx,Wy,Wz), mu = 1, "
                                           "force and torque the body exerts on the fluid");
    return hs_cli_emit(root, &sc);
}


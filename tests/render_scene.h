/* render_scene.h - a test scene for the renderer: the rigid-hook swimmer of shape A
 * (Table I) at height h above the wall, its axis parallel to the wall along `heading`
 * (radians about +z), and a short made-up path of x^B. */
#ifndef HOOKSWIM_TEST_RENDER_SCENE_H
#define HOOKSWIM_TEST_RENDER_SCENE_H

#include "hookswim/helix.h"
#include "hookswim/render.h"
#include "hookswim/swimmer.h"
#include "hookswim/vec3.h"

#include <math.h>
#include <stddef.h>

enum { SCENE_FLAG_POINTS = 300, SCENE_HOOK_POINTS = 2, SCENE_PATH_POINTS = 200 };

typedef struct test_scene {
    double flag[3 * SCENE_FLAG_POINTS], hook[3 * SCENE_HOOK_POINTS], path[3 * SCENE_PATH_POINTS];
    double drops[3 * (SCENE_PATH_POINTS / 40 + 1)];
    hs_render_frame frame;
} test_scene;

/* body-frame point p to world: x = Q p + x^B */
static inline void scene_to_world(const double Q[9], const double xB[3], const double p[3], double x[3])
{
    hs_m3_apply(x, Q, p);
    hs_v3_add(x, x, xB);
}

static inline void test_scene_make(test_scene *s, double h, double heading, double phase)
{
    hs_swimmer_params p;
    hs_swimmer_params_preset(&p, 'A');
    p.hook_model = HS_HOOK_RIGID;
    p.flag_phase = phase;
    hs_helix hx = hs_swimmer_helix(&p);
    double a, b;
    hs_swimmer_body_axes(p.body_aspect, &a, &b);
    double Q[9], u[3] = {0, 0, heading}, xB[3] = {0, 0, h};
    hs_m3_rotation(Q, u);
    for (int i = 0; i < SCENE_FLAG_POINTS; i++) {
        double c[3];
        hs_helix_eval(&hx, hx.z_end * i / (SCENE_FLAG_POINTS - 1), c, NULL, NULL);
        c[0] += p.hook_length; /* the flagellum frame sits one hook length along e^B */
        scene_to_world(Q, xB, c, s->flag + 3 * i);
    }
    /* the rigid model's hook: the straight gap from the body's pole x^B to the helix */
    const double h0[3] = {0, 0, 0}, h1[3] = {p.hook_length, 0, 0};
    scene_to_world(Q, xB, h0, s->hook);
    scene_to_world(Q, xB, h1, s->hook + 3);
    /* a wobbling path trailing behind x^B (the swimmer moves body first, along -e^B) */
    for (int i = 0; i < SCENE_PATH_POINTS; i++) {
        double t = 14.0 * i / (SCENE_PATH_POINTS - 1);
        double q[3] = {t, 0.25 * sin(1.3 * t) * fmin(t, 1), 0.25 * (cos(1.3 * t) - 1) * fmin(t, 1)};
        scene_to_world(Q, xB, q, s->path + 3 * i);
    }
    hs_render_frame *f = &s->frame;
    *f = (hs_render_frame){0};
    const double cb[3] = {-a, 0, 0};
    scene_to_world(Q, xB, cb, f->body_centre);
    f->body_a = a;
    f->body_b = b;
    for (int k = 0; k < 9; k++) f->body_R[k] = Q[k];
    f->flag = s->flag;
    f->n_flag = SCENE_FLAG_POINTS;
    f->flag_radius = p.flag_radius;
    f->hook = s->hook;
    f->n_hook = SCENE_HOOK_POINTS;
    f->hook_radius = p.flag_radius;
    f->path = s->path;
    f->n_path = SCENE_PATH_POINTS;
    f->n_drops = 0; /* drop-lines from every 40th path point */
    for (int i = 0; i < SCENE_PATH_POINTS; i += 40, f->n_drops++)
        for (int k = 0; k < 3; k++) s->drops[3 * f->n_drops + k] = s->path[3 * i + k];
    f->drops = s->drops;
    f->wall = 1;
    f->time = 12.5;
    f->hook_stiffness = NAN; /* rigid hook */
    f->psi = 0.131;
    f->height = h;
}

#endif

/* Box2D speed on the reference tube scene, through the shim only.
 *
 * Scene (SPEC 3.3, plain: no air, no gates): a dynamic shell (circle fixture of radius 0.36 m,
 * 3 kg, thin-shell inertia (2/3) M R^2) rolling on a static ground, carrying the walls of a
 * circular tube of centre-line radius 0.317 m as two 64-vertex chain loops at
 * 0.317 -+ (0.0215 + 0.003) m (inner wall solid outside, outer wall solid inside), and a free
 * 2 cm core ball (radius 0.0215 m, 1 kg) inside the tube, released 60 degrees from the bottom.
 * Collision filters keep the shell's circle touching only the ground and the core touching only
 * the walls. Stepped at 1 kHz, 8 velocity and 3 position iterations, for 20 simulated seconds,
 * at length_scale 10 (at 1 the 1 cm chain skin is wider than the 3 mm clearance).
 *
 * Prints steps per second and the real-time factor, the share of the time spent inside
 * b2World::Step, and checks that the core stayed inside the tube (exit 1 if not).
 * Usage: bench_box2d [program path, ignored] */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L /* clock_gettime; the Makefile defines it too */
#endif
#include <math.h>
#include <stdio.h>
#include <time.h>

#include "b2shim.h"

#define PI 3.14159265358979323846

enum { CAT_GROUND = 0x0001, CAT_SHELL = 0x0002, CAT_TUBE = 0x0004, CAT_CORE = 0x0008 };

static const double R_SHELL = 0.36, M_SHELL = 3.0;
static const double R_TUBE = 0.317, R_CORE = 0.0215, M_CORE = 1.0, CLEARANCE = 0.003;
static const double LENGTH_SCALE = 10.0;
static const double DT = 1e-3, T_END = 20.0;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int fail(const char *what, const char *err)
{
    fprintf(stderr, "bench_box2d: %s: %s\n", what, err);
    return 1;
}

static b2sFixture wall_loop(b2sBody shell, double radius, b2sChainSide side, char *err,
                            size_t errsz)
{
    b2sVec2 v[64];
    for (int i = 0; i < 64; ++i) {
        const double a = 2.0 * PI * i / 64.0;
        v[i].x = radius * cos(a);
        v[i].y = radius * sin(a);
    }
    b2sChainDef cd = b2s_chain_default_def();
    cd.vertices = v;
    cd.count = 64;
    cd.loop = true;
    cd.solid_side = side;
    b2sFixtureDef fd = b2s_fixture_default_def();
    fd.friction = 0.1;
    fd.filter.category_bits = CAT_TUBE;
    fd.filter.mask_bits = CAT_CORE;
    return b2s_fixture_create_chain(shell, &fd, &cd, err, errsz);
}

int main(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    char err[256] = "";
    const b2sVec2 origin = {0.0, 0.0};

    b2sWorldDef wd = b2s_world_default_def();
    wd.length_scale = LENGTH_SCALE;
    wd.allow_sleep = false;
    b2sWorld w = b2s_world_create(&wd, err, sizeof err);
    if (w.id == 0)
        return fail("world", err);

    b2sBodyDef bd = b2s_body_default_def();
    bd.position.x = 0.0;
    bd.position.y = -0.5;
    b2sBody ground = b2s_body_create(w, &bd, err, sizeof err);
    b2sFixtureDef fd = b2s_fixture_default_def();
    fd.friction = 0.9;
    fd.filter.category_bits = CAT_GROUND;
    fd.filter.mask_bits = CAT_SHELL;
    if (ground.id == 0 ||
        b2s_fixture_create_box(ground, &fd, 100.0, 0.5, origin, 0.0, err, sizeof err).id ==
            0)
        return fail("ground", err);

    bd = b2s_body_default_def();
    bd.type = B2S_BODY_DYNAMIC;
    bd.position.x = 0.0;
    bd.position.y = R_SHELL;
    b2sBody shell = b2s_body_create(w, &bd, err, sizeof err);
    fd = b2s_fixture_default_def();
    fd.density = M_SHELL / (PI * R_SHELL * R_SHELL);
    fd.friction = 0.9;
    fd.filter.category_bits = CAT_SHELL;
    fd.filter.mask_bits = CAT_GROUND;
    if (shell.id == 0 ||
        b2s_fixture_create_circle(shell, &fd, origin, R_SHELL, err, sizeof err).id == 0)
        return fail("shell", err);
    if (wall_loop(shell, R_TUBE - R_CORE - CLEARANCE, B2S_CHAIN_OUTSIDE, err, sizeof err).id ==
            0 ||
        wall_loop(shell, R_TUBE + R_CORE + CLEARANCE, B2S_CHAIN_INSIDE, err, sizeof err).id == 0)
        return fail("tube walls", err);
    b2sMassData md = {M_SHELL, {0.0, 0.0}, 2.0 / 3.0 * M_SHELL * R_SHELL * R_SHELL};
    if (b2s_body_set_mass_data(shell, &md) != B2S_OK)
        return fail("shell mass", "refused");

    const double a0 = 60.0 * PI / 180.0;
    bd = b2s_body_default_def();
    bd.type = B2S_BODY_DYNAMIC;
    bd.position.x = R_TUBE * sin(a0);
    bd.position.y = R_SHELL - R_TUBE * cos(a0);
    b2sBody core = b2s_body_create(w, &bd, err, sizeof err);
    fd = b2s_fixture_default_def();
    fd.density = M_CORE / (PI * R_CORE * R_CORE);
    fd.friction = 0.1;
    fd.filter.category_bits = CAT_CORE;
    fd.filter.mask_bits = CAT_TUBE;
    if (core.id == 0 ||
        b2s_fixture_create_circle(core, &fd, origin, R_CORE, err, sizeof err).id == 0)
        return fail("core", err);

    const long steps = (long)(T_END / DT + 0.5);
    double rmin = 1e9, rmax = 0.0, xmin = 0.0, xmax = 0.0;
    const double t0 = now_s();
    for (long i = 0; i < steps; ++i) {
        if (b2s_world_step(w, DT, 8, 3) != B2S_OK)
            return fail("step", "refused");
        if (i % 10 == 0) { /* cheap next to a step: two transform reads */
            b2sVec2 c, s;
            b2s_body_get_transform(core, &c, NULL);
            b2s_body_get_transform(shell, &s, NULL);
            const double r = hypot(c.x - s.x, c.y - s.y);
            rmin = r < rmin ? r : rmin;
            rmax = r > rmax ? r : rmax;
            xmin = s.x < xmin ? s.x : xmin;
            xmax = s.x > xmax ? s.x : xmax;
        }
    }
    const double wall = now_s() - t0;

    b2sProfile prof;
    b2s_world_get_profile(w, &prof);
    printf("box2d plain scene: %.0f steps/s, real-time factor %.1fx\n", (double)steps / wall,
           T_END / wall);
    printf("box2d plain scene: %ld steps of %g ms, 8+3 iterations, length_scale %g, %.3f s wall, "
           "%.1f%% inside b2World::Step\n",
           steps, DT * 1e3, LENGTH_SCALE, wall, 100.0 * prof.step_total_ms * 1e-3 / wall);
    printf("box2d plain scene: core centre %.4f..%.4f m from the shell centre (tube %.4f..%.4f), "
           "shell x %.3f..%.3f m\n",
           rmin, rmax, R_TUBE - CLEARANCE, R_TUBE + CLEARANCE, xmin, xmax);
    b2s_world_destroy(w);
    /* The walls hold the core centre within clearance + slop of the centre line. */
    if (rmin < R_TUBE - CLEARANCE - 0.002 || rmax > R_TUBE + CLEARANCE + 0.002) {
        fprintf(stderr, "bench_box2d: the core left the tube: the scene is broken\n");
        return 1;
    }
    return 0;
}

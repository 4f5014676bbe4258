/* The Box2D shim: SI units at any length scale, chain winding, handles and their generations, input
 * checks, mass data, revolute joints, filters, contact impulses. Everything goes through b2shim.h
 * only, and only what the models use is there (tests of the functions dropped with it went too). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "b2shim.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const double G = 9.8;

#define ASSERT_NEAR(a, b, tol) assert_near((a), (b), (tol), #a, #b, __FILE__, __LINE__)

static void assert_near(double a, double b, double tol, const char *sa, const char *sb,
                        const char *file, int line)
{
    if (!(fabs(a - b) <= tol)) {
        print_error("%s:%d: %s = %.9g, %s = %.9g, |diff| = %.3g > %.3g\n", file, line, sa, a, sb,
                    b, fabs(a - b), tol);
        fail();
    }
}

static b2sVec2 v2(double x, double y)
{
    b2sVec2 v = {x, y};
    return v;
}

static b2sWorld make_world(double scale, double gy, bool allow_sleep)
{
    b2sWorldDef wd = b2s_world_default_def();
    wd.length_scale = scale;
    wd.gravity = v2(0.0, gy);
    wd.allow_sleep = allow_sleep;
    char err[160] = "";
    b2sWorld w = b2s_world_create(&wd, err, sizeof err);
    if (w.id == 0)
        print_error("world: %s\n", err);
    assert_true(w.id != 0);
    return w;
}

static b2sBody make_body(b2sWorld w, b2sBodyType type, double x, double y)
{
    b2sBodyDef bd = b2s_body_default_def();
    bd.type = type;
    bd.position = v2(x, y);
    char err[160] = "";
    b2sBody b = b2s_body_create(w, &bd, err, sizeof err);
    if (b.id == 0)
        print_error("body: %s\n", err);
    assert_true(b.id != 0);
    return b;
}

/* A dynamic ball of the given mass (kg) and radius (m) at (x, y). */
static b2sBody make_ball(b2sWorld w, double x, double y, double radius, double mass,
                         double friction, double restitution, b2sFixture *fixture)
{
    b2sBody b = make_body(w, B2S_BODY_DYNAMIC, x, y);
    b2sFixtureDef fd = b2s_fixture_default_def();
    fd.density = mass / (M_PI * radius * radius);
    fd.friction = friction;
    fd.restitution = restitution;
    char err[160] = "";
    b2sFixture f = b2s_fixture_create_circle(b, &fd, v2(0, 0), radius, err, sizeof err);
    if (f.id == 0)
        print_error("ball: %s\n", err);
    assert_true(f.id != 0);
    if (fixture)
        *fixture = f;
    return b;
}

/* A static box whose top face is at y = top, centred on x = 0. */
static b2sBody make_ground(b2sWorld w, double top, double friction, b2sFixture *fixture)
{
    b2sBody g = make_body(w, B2S_BODY_STATIC, 0.0, top - 0.5);
    b2sFixtureDef fd = b2s_fixture_default_def();
    fd.friction = friction;
    char err[160] = "";
    b2sFixture f = b2s_fixture_create_box(g, &fd, 20.0, 0.5, v2(0, 0), 0.0, err, sizeof err);
    assert_true(f.id != 0);
    if (fixture)
        *fixture = f;
    return g;
}

static void step_n(b2sWorld w, double dt, int n)
{
    for (int i = 0; i < n; ++i)
        assert_int_equal(b2s_world_step(w, dt, 8, 3), B2S_OK);
}

static b2sVec2 pos_of(b2sBody b)
{
    b2sVec2 p;
    assert_int_equal(b2s_body_get_transform(b, &p, NULL), B2S_OK);
    return p;
}

static b2sVec2 vel_of(b2sBody b, double *omega)
{
    b2sVec2 v;
    assert_int_equal(b2s_body_get_velocity(b, &v, omega), B2S_OK);
    return v;
}

/* ------------------------------------------------------------------------------------------ */

/* Box2D integrates semi-implicit (symplectic) Euler: v_n = -g h n, y_n = y0 - g h^2 n (n+1) / 2.
 * Against the exact y0 - g t^2 / 2 the error is exactly g h t / 2 (4.9 mm at t = 1 s, h = 1 ms),
 * up to float rounding, which is what the test states and checks. */
static void test_free_fall(void **state)
{
    (void)state;
    const double h = 1e-3, y0 = 10.0;
    const int n = 1000;
    b2sWorld w = make_world(1.0, -G, false);
    b2sBody ball = make_ball(w, 0.0, y0, 0.1, 1.0, 0.2, 0.0, NULL);
    step_n(w, h, n);
    const double t = n * h;
    double omega;
    const b2sVec2 p = pos_of(ball), v = vel_of(ball, &omega);
    const double euler = y0 - G * h * h * n * (n + 1) / 2.0;
    const double exact = y0 - 0.5 * G * t * t;
    const double bound = 0.5 * G * h * t;
    ASSERT_NEAR(p.y, euler, 2e-4);
    ASSERT_NEAR(exact - p.y, bound, 2e-4); /* semi-implicit Euler lags by g h t / 2 below */
    assert_true(fabs(p.y - exact) <= bound + 2e-4);
    ASSERT_NEAR(v.y, -G * t, 1e-4);
    ASSERT_NEAR(p.x, 0.0, 1e-9);
    ASSERT_NEAR(omega, 0.0, 1e-9);

    assert_int_equal(b2s_world_destroy(w), B2S_OK);
}

/* A disc launched sliding (v0, omega = 0) on a rough floor ends rolling without slip. Box2D's
 * contact point lies in the middle of the resting overlap (linear slop, 0.005/s m), so the
 * rolling radius is r_eff = r - 0.0025/s; then v = -omega r_eff and, for a uniform disc
 * (I = m r^2 / 2), friction's impulse gives v = v0 / (1 + r^2 / (2 r_eff^2)) (~ 2/3 v0). */
static void test_rolling_no_slip(void **state)
{
    (void)state;
    const double scales[] = {1.0, 10.0};
    for (int k = 0; k < 2; ++k) {
        const double r = 0.1, v0 = 2.0, s = scales[k];
        b2sWorld w = make_world(s, -G, false);
        make_ground(w, 0.0, 0.6, NULL);
        b2sBody ball = make_ball(w, -3.0, r + 0.005, r, 1.0, 0.6, 0.0, NULL);
        assert_int_equal(b2s_body_set_velocity(ball, v2(v0, 0), 0.0), B2S_OK);
        step_n(w, 1e-3, 20);
        double omega;
        b2sVec2 v = vel_of(ball, &omega);
        assert_true(fabs(v.x + omega * r) > 0.5); /* still slipping early on */
        step_n(w, 1e-3, 980);
        v = vel_of(ball, &omega);
        b2sContactInfo ci;
        assert_int_equal(b2s_body_get_contacts(ball, &ci, 1), 1);
        const b2sVec2 c = pos_of(ball);
        const double r_eff = c.y - ci.point.y;
        /* resting overlap between 0 and the linear slop (0.005/s m) */
        assert_true(r_eff > r - 0.0026 / s && r_eff < r);
        ASSERT_NEAR(v.x, -omega * r_eff, 1e-3 * v.x);
        ASSERT_NEAR(v.x, -omega * r, 0.03 * v.x);
        ASSERT_NEAR(v.x, v0 / (1.0 + r * r / (2.0 * r_eff * r_eff)), 2e-3 * v0);
        /* the material point at the contact does not slide */
        const double vp_x = v.x - omega * (ci.point.y - c.y); /* v + omega x (point - centre) */
        ASSERT_NEAR(vp_x, 0.0, 2e-3);
        assert_int_equal(b2s_world_destroy(w), B2S_OK);
    }
}

/* The same SI scene at length_scale 1 and 10: a falling ball and a pendulum on a revolute joint
 * must give the same SI trajectories and pendulum angles and rates. */
typedef struct {
    b2sVec2 fall[4], bob[4];
    double angle[4], speed[4];
} Trace;

static void run_scale_scene(double scale, Trace *tr)
{
    /* tilted gravity: SI in, SI out */
    b2sWorldDef wd = b2s_world_default_def();
    wd.length_scale = scale;
    wd.gravity = v2(0.5, -G);
    wd.allow_sleep = false;
    b2sWorld w = b2s_world_create(&wd, NULL, 0);
    assert_true(w.id != 0);
    b2sBody ball = make_ball(w, -2.0, 5.0, 0.05, 0.5, 0.2, 0.0, NULL);
    assert_int_equal(b2s_body_set_velocity(ball, v2(1.5, 2.0), -3.0), B2S_OK);
    b2sBody pivot = make_body(w, B2S_BODY_STATIC, 1.0, 2.0);
    b2sBody bob = make_ball(w, 1.8, 2.0, 0.05, 2.0, 0.2, 0.0, NULL);
    b2sRevoluteDef rd = b2s_revolute_default_def();
    rd.body_a = pivot;
    rd.body_b = bob;
    rd.anchor = v2(1.0, 2.0);
    char err[160] = "";
    b2sJoint j = b2s_revolute_create(&rd, err, sizeof err);
    assert_true(j.id != 0);
    for (int k = 0; k < 4; ++k) {
        step_n(w, 1e-3, 400);
        tr->fall[k] = pos_of(ball);
        tr->bob[k] = pos_of(bob);
        /* the pivot is static: the joint angle and rate are the bob's */
        assert_int_equal(b2s_body_get_transform(bob, NULL, &tr->angle[k]), B2S_OK);
        vel_of(bob, &tr->speed[k]);
    }
    assert_int_equal(b2s_world_destroy(w), B2S_OK);
}

static void test_scale_invariance(void **state)
{
    (void)state;
    Trace a, b;
    run_scale_scene(1.0, &a);
    run_scale_scene(10.0, &b);
    for (int k = 0; k < 4; ++k) {
        ASSERT_NEAR(a.fall[k].x, b.fall[k].x, 1e-4);
        ASSERT_NEAR(a.fall[k].y, b.fall[k].y, 1e-4);
        ASSERT_NEAR(a.bob[k].x, b.bob[k].x, 1e-3);
        ASSERT_NEAR(a.bob[k].y, b.bob[k].y, 1e-3);
        ASSERT_NEAR(a.angle[k], b.angle[k], 1e-3);
        ASSERT_NEAR(a.speed[k], b.speed[k], 1e-2);
    }
    /* and the pendulum really swung: from horizontal (angle 0) down past -1 rad */
    assert_true(a.angle[1] < -1.0 || a.angle[2] < -1.0 || a.angle[3] < -1.0);
    /* free flight, exact up to Euler's g h t / 2, 1.6 s */
    ASSERT_NEAR(a.fall[3].x, -2.0 + 1.5 * 1.6 + 0.5 * 0.5 * 1.6 * 1.6, 0.5 * 0.5 * 1e-3 * 1.6 + 1e-4);
    ASSERT_NEAR(a.fall[3].y, 5.0 + 2.0 * 1.6 - 0.5 * G * 1.6 * 1.6, 0.5 * G * 1e-3 * 1.6 + 1e-3);
}

/* One closed loop of radius 0.5 m (64 vertices) on a static body, given counter-clockwise or
 * clockwise, and a ball: started inside and thrown against the wall (bouncing), or dropped from
 * above, a little off-centre, onto the top of the loop. Over 3 s it records the ball's largest
 * and smallest distance from the loop centre and the final one. */
typedef struct {
    double dmax, dmin, final;
} LoopRun;

static LoopRun run_loop(bool ccw, b2sChainSide side, bool start_inside)
{
    b2sWorld w = make_world(1.0, -G, false);
    b2sBody wall = make_body(w, B2S_BODY_STATIC, 0.0, 0.0);
    b2sVec2 v[64];
    for (int i = 0; i < 64; ++i) {
        double a = 2.0 * M_PI * i / 64.0 * (ccw ? 1.0 : -1.0);
        v[i] = v2(0.5 * cos(a), 0.5 * sin(a));
    }
    b2sChainDef cd = b2s_chain_default_def();
    cd.vertices = v;
    cd.count = 64;
    cd.loop = true;
    cd.solid_side = side;
    b2sFixtureDef fd = b2s_fixture_default_def();
    char err[160] = "";
    b2sFixture f = b2s_fixture_create_chain(wall, &fd, &cd, err, sizeof err);
    if (f.id == 0)
        print_error("chain: %s\n", err);
    assert_true(f.id != 0);
    b2sBody ball = start_inside ? make_ball(w, 0.1, 0.0, 0.05, 1.0, 0.2, 0.6, NULL)
                                : make_ball(w, 0.15, 0.9, 0.05, 1.0, 0.2, 0.0, NULL);
    if (start_inside)
        assert_int_equal(b2s_body_set_velocity(ball, v2(4.0, -3.0), 0.0), B2S_OK);
    LoopRun run = {0.0, 1e9, 0.0};
    for (int i = 0; i < 3000; ++i) {
        assert_int_equal(b2s_world_step(w, 1e-3, 8, 3), B2S_OK);
        b2sVec2 p = pos_of(ball);
        const double d = hypot(p.x, p.y);
        run.dmax = d > run.dmax ? d : run.dmax;
        run.dmin = d < run.dmin ? d : run.dmin;
        run.final = d;
    }
    assert_int_equal(b2s_world_destroy(w), B2S_OK);
    return run;
}

static void test_chain_winding(void **state)
{
    (void)state;
    const double wall_in = 0.5 - 0.05; /* ball centre's limit inside: loop radius - ball radius */
    /* documented: INSIDE keeps the ball in whatever the winding */
    assert_true(run_loop(true, B2S_CHAIN_INSIDE, true).dmax < wall_in);
    assert_true(run_loop(false, B2S_CHAIN_INSIDE, true).dmax < wall_in);
    /* native rule: solid on the right of the walking direction; clockwise = solid inside */
    assert_true(run_loop(false, B2S_CHAIN_RIGHT, true).dmax < wall_in);
    assert_true(run_loop(true, B2S_CHAIN_LEFT, true).dmax < wall_in);
    /* the other side is open: the ball leaves through the wall and falls away */
    assert_true(run_loop(true, B2S_CHAIN_RIGHT, true).final > 2.0);
    assert_true(run_loop(false, B2S_CHAIN_OUTSIDE, true).final > 2.0);
    /* OUTSIDE: a ball dropped on the loop bounces off its top, never entering, either winding */
    for (int ccw = 0; ccw < 2; ++ccw) {
        LoopRun r = run_loop(ccw != 0, B2S_CHAIN_OUTSIDE, false);
        assert_true(r.dmin > 0.5 + 0.05 - 0.01);
        assert_true(r.dmin < 0.56); /* it did touch */
    }
    /* ...and falls straight through a loop that is solid inside only */
    assert_true(run_loop(true, B2S_CHAIN_INSIDE, false).dmin < 0.3);
}

static void test_open_chain_side(void **state)
{
    (void)state;
    /* A floor polyline walked left to right is solid below it (right side = -y) under RIGHT, so a
     * ball from above falls through; LEFT makes it solid above. */
    for (int left = 0; left < 2; ++left) {
        b2sWorld w = make_world(1.0, -G, false);
        b2sBody g = make_body(w, B2S_BODY_STATIC, 0.0, 0.0);
        b2sVec2 v[3] = {{-2.0, 0.0}, {0.0, 0.0}, {2.0, 0.0}};
        b2sChainDef cd = b2s_chain_default_def();
        cd.vertices = v;
        cd.count = 3;
        cd.solid_side = left ? B2S_CHAIN_LEFT : B2S_CHAIN_RIGHT;
        b2sFixtureDef fd = b2s_fixture_default_def();
        assert_true(b2s_fixture_create_chain(g, &fd, &cd, NULL, 0).id != 0);
        b2sBody ball = make_ball(w, 0.3, 0.5, 0.05, 1.0, 0.2, 0.0, NULL);
        step_n(w, 1e-3, 1500);
        if (left)
            ASSERT_NEAR(pos_of(ball).y, 0.05, 0.02);
        else
            assert_true(pos_of(ball).y < -1.0);
        assert_int_equal(b2s_world_destroy(w), B2S_OK);
    }
}

/* A floor polyline from (-2, 0) to (2, 0), solid above, given as is under LEFT or reversed under
 * RIGHT, with free ends (no ghosts) or with explicit ghosts continuing it straight; a ball is
 * dropped at x0. Returns the ball's position after 0.8 s. */
static b2sVec2 drop_past_end(bool reversed_input, b2sChainSide side, bool straight_ghosts,
                            double x0)
{
    b2sWorld w = make_world(1.0, -G, false);
    b2sBody g = make_body(w, B2S_BODY_STATIC, 0.0, 0.0);
    b2sVec2 fwd[3] = {{-2.0, 0.0}, {0.0, 0.0}, {2.0, 0.0}};
    b2sVec2 rev[3] = {{2.0, 0.0}, {0.0, 0.0}, {-2.0, 0.0}};
    b2sChainDef cd = b2s_chain_default_def();
    cd.vertices = reversed_input ? rev : fwd;
    cd.count = 3;
    cd.solid_side = side;
    cd.has_ghosts = straight_ghosts;
    cd.prev_vertex = reversed_input ? v2(3.0, 0.0) : v2(-3.0, 0.0);
    cd.next_vertex = reversed_input ? v2(-3.0, 0.0) : v2(3.0, 0.0);
    b2sFixtureDef fd = b2s_fixture_default_def();
    assert_true(b2s_fixture_create_chain(g, &fd, &cd, NULL, 0).id != 0);
    b2sBody ball = make_ball(w, x0, 0.3, 0.05, 1.0, 0.2, 0.0, NULL);
    step_n(w, 1e-3, 800);
    b2sVec2 p = pos_of(ball);
    assert_int_equal(b2s_world_destroy(w), B2S_OK);
    return p;
}

static void test_chain_ends(void **state)
{
    (void)state;
    /* LEFT is exactly the reversed chain under RIGHT, ghosts included */
    for (int ghosts = 0; ghosts < 2; ++ghosts)
        for (int k = 0; k < 3; ++k) {
            const double x0 = k == 0 ? 2.03 : k == 1 ? -2.03 : 1.99;
            const b2sVec2 a = drop_past_end(true, B2S_CHAIN_RIGHT, ghosts != 0, x0);
            const b2sVec2 b = drop_past_end(false, B2S_CHAIN_LEFT, ghosts != 0, x0);
            ASSERT_NEAR(a.x, b.x, 1e-9);
            ASSERT_NEAR(a.y, b.y, 1e-9);
        }
    /* over the chain the ball lands and rests on it */
    const b2sVec2 rest = drop_past_end(false, B2S_CHAIN_LEFT, false, 1.9);
    ASSERT_NEAR(rest.x, 1.9, 1e-6);
    ASSERT_NEAR(rest.y, 0.05 + 0.01, 0.005); /* radius + skin - overlap */
    /* a ball overlapping an end: free ends catch it on the corner and it rolls off outwards;
     * a straight continuation (the wall "goes on" beyond the end) lets it fall straight past */
    for (int end = 0; end < 2; ++end) {
        const double x0 = end ? 2.03 : -2.03, out = end ? 1.0 : -1.0;
        const b2sVec2 caught = drop_past_end(false, B2S_CHAIN_LEFT, false, x0);
        const b2sVec2 missed = drop_past_end(false, B2S_CHAIN_LEFT, true, x0);
        ASSERT_NEAR(missed.x, x0, 1e-6); /* straight down, untouched */
        ASSERT_NEAR(missed.y, 0.3 - 0.5 * G * 0.8 * 0.8, 0.01);
        assert_true(out * (caught.x - x0) > 0.1); /* rolled off the corner, outwards */
        assert_true(caught.y > missed.y + 0.3);    /* and was held up for a while */
    }
}

/* Generational handles: a destroyed object's handle is refused, never reaching freed memory, also
 * after its slot was reused by a rebuilt scene (a model rebuilds its world at every `set`). */
static void test_stale_handles(void **state)
{
    (void)state;
    b2sWorld w = make_world(1.0, -G, true);
    b2sBody base = make_body(w, B2S_BODY_STATIC, 0.0, 0.0);
    b2sFixture bf;
    b2sBody ball = make_ball(w, 1.0, 0.0, 0.1, 1.0, 0.2, 0.0, &bf);
    b2sRevoluteDef rd = b2s_revolute_default_def();
    rd.body_a = base;
    rd.body_b = ball;
    b2sJoint j = b2s_revolute_create(&rd, NULL, 0);
    assert_true(j.id != 0);

    /* a destroyed fixture: its handle is dead, its body lives on */
    b2sFixtureDef fd = b2s_fixture_default_def();
    fd.density = 1.0;
    b2sFixture extra = b2s_fixture_create_circle(ball, &fd, v2(0, 0), 0.05, NULL, 0);
    assert_true(extra.id != 0);
    assert_int_equal(b2s_fixture_destroy(extra), B2S_OK);
    assert_int_equal(b2s_fixture_destroy(extra), B2S_ERR_HANDLE);
    b2sVec2 p;
    double a;
    assert_int_equal(b2s_body_get_transform(ball, &p, NULL), B2S_OK);

    /* null and forged handles */
    b2sBody nb = {0};
    b2sWorld nw = {0};
    b2sFixture nf = {0};
    b2sBody forged = {0xFFFFFFFFu};
    assert_int_equal(b2s_body_get_transform(nb, &p, &a), B2S_ERR_HANDLE);
    assert_int_equal(b2s_body_get_transform(forged, &p, &a), B2S_ERR_HANDLE);
    assert_int_equal(b2s_world_step(nw, 1e-3, 8, 3), B2S_ERR_HANDLE);
    assert_int_equal(b2s_world_destroy(nw), B2S_ERR_HANDLE);
    assert_int_equal(b2s_fixture_destroy(nf), B2S_ERR_HANDLE);
    assert_int_equal(b2s_body_get_contacts(nb, NULL, 0), B2S_ERR_HANDLE);
    assert_true(b2s_body_create(nw, NULL, NULL, 0).id == 0);
    assert_true(b2s_fixture_create_circle(nb, &fd, v2(0, 0), 0.1, NULL, 0).id == 0);

    /* destroying the world kills everything in it */
    assert_int_equal(b2s_world_destroy(w), B2S_OK);
    assert_int_equal(b2s_world_destroy(w), B2S_ERR_HANDLE);
    assert_int_equal(b2s_world_step(w, 1e-3, 8, 3), B2S_ERR_HANDLE);
    assert_int_equal(b2s_body_get_transform(ball, &p, NULL), B2S_ERR_HANDLE);
    assert_int_equal(b2s_body_get_transform(base, &p, NULL), B2S_ERR_HANDLE);
    assert_int_equal(b2s_body_apply_force_to_center(ball, v2(1, 0), true), B2S_ERR_HANDLE);
    assert_int_equal(b2s_body_set_velocity(ball, v2(1, 0), 0.0), B2S_ERR_HANDLE);
    assert_int_equal(b2s_fixture_destroy(bf), B2S_ERR_HANDLE);
    assert_true(b2s_revolute_create(&rd, NULL, 0).id == 0);

    /* scenes rebuilt 500 times: the slots are reused (after 64 free ones), the old handles stay
     * dead and no new handle repeats an old one */
    enum { REBUILDS = 500 };
    static uint32_t seen[2 * REBUILDS];
    b2sBody prev = ball;
    b2sFixture prev_f = bf;
    for (int i = 0; i < REBUILDS; ++i) {
        b2sWorld wi = make_world(1.0, -G, true);
        b2sFixture fi;
        b2sBody bi = make_ball(wi, 0.0, i * 0.01, 0.1, 1.0, 0.2, 0.0, &fi);
        for (int k = 0; k < 2 * i; ++k)
            assert_true(seen[k] != bi.id || k % 2 == 1);
        seen[2 * i] = bi.id;
        seen[2 * i + 1] = wi.id;
        assert_int_equal(b2s_body_get_transform(prev, &p, NULL), B2S_ERR_HANDLE);
        assert_int_equal(b2s_fixture_destroy(prev_f), B2S_ERR_HANDLE);
        assert_int_equal(b2s_body_get_transform(bi, &p, NULL), B2S_OK);
        ASSERT_NEAR(p.y, i * 0.01, 1e-6);
        assert_int_equal(b2s_world_destroy(wi), B2S_OK);
        assert_int_equal(b2s_world_step(wi, 1e-3, 8, 3), B2S_ERR_HANDLE);
        prev = bi;
        prev_f = fi;
    }
    assert_int_equal(b2s_body_get_transform(ball, &p, NULL), B2S_ERR_HANDLE);
}

static void test_bad_input(void **state)
{
    (void)state;
    char err[200];
    b2sWorldDef wd = b2s_world_default_def();
    assert_true(b2s_world_create(NULL, err, sizeof err).id == 0);
    const double bad_scales[] = {0.0, -1.0, NAN, INFINITY, 1e9};
    for (size_t i = 0; i < sizeof bad_scales / sizeof bad_scales[0]; ++i) {
        wd.length_scale = bad_scales[i];
        err[0] = 0;
        assert_true(b2s_world_create(&wd, err, sizeof err).id == 0);
        assert_true(strlen(err) > 0);
    }
    wd = b2s_world_default_def();
    wd.gravity.y = NAN;
    assert_true(b2s_world_create(&wd, NULL, 0).id == 0);
    wd.gravity.y = -G;
    b2sWorld tmp = b2s_world_create(&wd, err, 1); /* a one-byte err buffer is fine */
    assert_true(tmp.id != 0);
    assert_int_equal(b2s_world_destroy(tmp), B2S_OK);

    b2sWorld w = make_world(1.0, -G, true);
    wd.gravity.x = INFINITY;
    assert_true(b2s_world_create(&wd, NULL, 0).id == 0);
    assert_int_equal(b2s_world_step(w, NAN, 8, 3), B2S_ERR_ARG);
    assert_int_equal(b2s_world_step(w, -1e-3, 8, 3), B2S_ERR_ARG);
    assert_int_equal(b2s_world_step(w, 1e-3, 0, 3), B2S_ERR_ARG);
    assert_int_equal(b2s_world_step(w, 1e-3, 8, -1), B2S_ERR_ARG);

    b2sBodyDef bd = b2s_body_default_def();
    bd.position.x = NAN;
    assert_true(b2s_body_create(w, &bd, err, sizeof err).id == 0);
    bd = b2s_body_default_def();
    bd.linear_damping = -1.0;
    assert_true(b2s_body_create(w, &bd, err, sizeof err).id == 0);
    bd = b2s_body_default_def();
    bd.type = (b2sBodyType)7;
    assert_true(b2s_body_create(w, &bd, err, sizeof err).id == 0);
    bd = b2s_body_default_def();
    bd.angular_velocity = INFINITY;
    assert_true(b2s_body_create(w, &bd, err, sizeof err).id == 0);
    bd.angular_velocity = 0.0;
    bd.position.y = 1e300;
    assert_true(b2s_body_create(w, &bd, err, sizeof err).id == 0);

    b2sBody b = make_body(w, B2S_BODY_DYNAMIC, 0, 0);
    b2sBody st = make_body(w, B2S_BODY_STATIC, 5, 0);
    b2sFixtureDef fd = b2s_fixture_default_def();
    fd.density = 1.0;
    const double bad_radii[] = {0.0, -0.1, NAN, INFINITY, 1e-300};
    for (size_t i = 0; i < sizeof bad_radii / sizeof bad_radii[0]; ++i) {
        err[0] = 0;
        assert_true(b2s_fixture_create_circle(b, &fd, v2(0, 0), bad_radii[i], err, sizeof err).id ==
                    0);
        assert_true(strlen(err) > 0);
    }
    assert_true(b2s_fixture_create_circle(b, NULL, v2(0, 0), 0.1, err, sizeof err).id == 0);
    fd.friction = -1.0;
    assert_true(b2s_fixture_create_circle(b, &fd, v2(0, 0), 0.1, err, sizeof err).id == 0);
    fd.friction = 0.2;
    fd.density = NAN;
    assert_true(b2s_fixture_create_circle(b, &fd, v2(0, 0), 0.1, err, sizeof err).id == 0);
    fd.density = 1.0;
    /* a tiny circle far from the body origin would make Box2D's inertia about the centre <= 0 */
    assert_true(b2s_fixture_create_circle(b, &fd, v2(50.0, 0), 1e-3, err, sizeof err).id == 0);

    /* boxes and polygons */
    assert_true(b2s_fixture_create_box(b, &fd, 0.0, 1.0, v2(0, 0), 0, err, sizeof err).id == 0);
    assert_true(b2s_fixture_create_box(b, &fd, 1e-3, 1.0, v2(0, 0), 0, err, sizeof err).id == 0);
    assert_true(b2s_fixture_create_box(b, &fd, 1.0, 1.0, v2(0, 0), NAN, err, sizeof err).id == 0);
    b2sVec2 line[3] = {{0, 0}, {1, 0}, {2, 0}};
    b2sVec2 concave[4] = {{0, 0}, {2, 0}, {1, 0.3}, {1, 2}}; /* (1, 0.3) is inside the triangle */
    b2sVec2 close[4] = {{0, 0}, {1, 0}, {1, 1}, {1.001, 1.001}};
    b2sVec2 nine[9];
    for (int i = 0; i < 9; ++i)
        nine[i] = v2(cos(2 * M_PI * i / 9), sin(2 * M_PI * i / 9));
    assert_true(b2s_fixture_create_polygon(b, &fd, line, 3, err, sizeof err).id == 0);
    assert_true(b2s_fixture_create_polygon(b, &fd, concave, 4, err, sizeof err).id == 0);
    assert_true(b2s_fixture_create_polygon(b, &fd, close, 4, err, sizeof err).id == 0);
    assert_true(b2s_fixture_create_polygon(b, &fd, nine, 9, err, sizeof err).id == 0);
    assert_true(b2s_fixture_create_polygon(b, &fd, line, 2, err, sizeof err).id == 0);
    assert_true(b2s_fixture_create_polygon(b, &fd, NULL, 3, err, sizeof err).id == 0);
    /* a good polygon, clockwise, is accepted */
    b2sVec2 tri_cw[3] = {{0, 0}, {0, 1}, {1, 0}};
    assert_true(b2s_fixture_create_polygon(b, &fd, tri_cw, 3, err, sizeof err).id != 0);

    /* edges and chains */
    assert_true(b2s_fixture_create_edge(st, &fd, v2(0, 0), v2(0.001, 0), err, sizeof err).id == 0);
    assert_true(b2s_fixture_create_edge(st, &fd, v2(0, 0), v2(NAN, 0), err, sizeof err).id == 0);
    b2sVec2 pts[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    b2sChainDef cd = b2s_chain_default_def();
    cd.vertices = pts;
    cd.count = 1;
    assert_true(b2s_fixture_create_chain(st, &fd, &cd, err, sizeof err).id == 0);
    cd.count = 2;
    cd.loop = true;
    assert_true(b2s_fixture_create_chain(st, &fd, &cd, err, sizeof err).id == 0);
    cd.count = 4;
    cd.solid_side = (b2sChainSide)9;
    assert_true(b2s_fixture_create_chain(st, &fd, &cd, err, sizeof err).id == 0);
    cd.solid_side = B2S_CHAIN_INSIDE;
    cd.loop = false;
    assert_true(b2s_fixture_create_chain(st, &fd, &cd, err, sizeof err).id == 0);
    cd.loop = true;
    cd.vertices = NULL;
    assert_true(b2s_fixture_create_chain(st, &fd, &cd, err, sizeof err).id == 0);
    assert_true(b2s_fixture_create_chain(st, &fd, NULL, err, sizeof err).id == 0);
    b2sVec2 tight[4] = {{0, 0}, {1, 0}, {1.004, 0}, {0, 1}};
    cd.vertices = tight;
    err[0] = 0;
    assert_true(b2s_fixture_create_chain(st, &fd, &cd, err, sizeof err).id == 0);
    assert_non_null(strstr(err, "closer"));
    b2sVec2 repeated[5] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}};
    cd.vertices = repeated;
    cd.count = 5;
    assert_true(b2s_fixture_create_chain(st, &fd, &cd, err, sizeof err).id == 0);
    b2sVec2 flat[3] = {{0, 0}, {1, 0}, {2, 0}}; /* a "loop" with no area has no inside */
    cd.vertices = flat;
    cd.count = 3;
    assert_true(b2s_fixture_create_chain(st, &fd, &cd, err, sizeof err).id == 0);
    cd.vertices = pts;
    cd.count = 4;
    assert_true(b2s_fixture_create_chain(st, &fd, &cd, err, sizeof err).id != 0); /* now fine */
    b2sChainDef open = b2s_chain_default_def();
    open.vertices = pts;
    open.count = 2;
    open.has_ghosts = true;
    open.prev_vertex = v2(0.001, 0); /* ghost on top of the first vertex */
    open.next_vertex = v2(2, 0);
    assert_true(b2s_fixture_create_chain(st, &fd, &open, err, sizeof err).id == 0);
    open.prev_vertex = v2(-1, 0);
    assert_true(b2s_fixture_create_chain(st, &fd, &open, err, sizeof err).id != 0);

    /* mass data */
    b2sMassData md = {1.0, {0.5, 0.0}, 0.2}; /* 0.2 < m |c|^2 = 0.25: inertia about centre < 0 */
    assert_int_equal(b2s_body_set_mass_data(b, &md), B2S_ERR_ARG);
    md.inertia = 0.25; /* exactly zero about the centre */
    assert_int_equal(b2s_body_set_mass_data(b, &md), B2S_ERR_ARG);
    md.mass = 0.0;
    md.inertia = 1.0;
    assert_int_equal(b2s_body_set_mass_data(b, &md), B2S_ERR_ARG);
    md.mass = NAN;
    assert_int_equal(b2s_body_set_mass_data(b, &md), B2S_ERR_ARG);
    md.mass = 1.0;
    md.inertia = -1.0;
    assert_int_equal(b2s_body_set_mass_data(b, &md), B2S_ERR_ARG);
    assert_int_equal(b2s_body_set_mass_data(b, NULL), B2S_ERR_ARG);
    md.inertia = 1.0;
    assert_int_equal(b2s_body_set_mass_data(st, &md), B2S_ERR_STATE);

    /* forces, velocities, transforms */
    assert_int_equal(b2s_body_apply_force_to_center(b, v2(NAN, 0), true), B2S_ERR_ARG);
    assert_int_equal(b2s_body_apply_force(b, v2(1, 0), v2(0, INFINITY), true), B2S_ERR_ARG);
    assert_int_equal(b2s_body_apply_torque(b, NAN, true), B2S_ERR_ARG);
    assert_int_equal(b2s_body_apply_torque(st, 1.0, true), B2S_ERR_STATE);
    assert_int_equal(b2s_body_set_velocity(st, v2(1, 0), 0.0), B2S_ERR_STATE);
    assert_int_equal(b2s_body_set_velocity(b, v2(1, 0), NAN), B2S_ERR_ARG);
    assert_int_equal(b2s_body_set_transform(b, v2(0, NAN), 0.0), B2S_ERR_ARG);

    /* joints */
    b2sRevoluteDef rd = b2s_revolute_default_def();
    rd.body_a = b;
    rd.body_b = b;
    assert_true(b2s_revolute_create(&rd, err, sizeof err).id == 0);
    rd.body_b = st;
    rd.enable_limit = true;
    rd.lower_angle = 1.0;
    rd.upper_angle = -1.0;
    assert_true(b2s_revolute_create(&rd, err, sizeof err).id == 0);
    rd.lower_angle = -1.0;
    rd.upper_angle = 1.0;
    rd.max_motor_torque = -1.0;
    assert_true(b2s_revolute_create(&rd, err, sizeof err).id == 0);
    rd.max_motor_torque = 1.0;
    rd.anchor.x = NAN;
    assert_true(b2s_revolute_create(&rd, err, sizeof err).id == 0);
    assert_true(b2s_revolute_create(NULL, err, sizeof err).id == 0);
    rd.motor_speed = NAN;
    rd.anchor.x = 0.0;
    assert_true(b2s_revolute_create(&rd, err, sizeof err).id == 0);
    rd.motor_speed = 0.0;
    b2sWorld other = make_world(1.0, -G, true);
    rd.anchor.x = 0.0;
    rd.body_b = make_body(other, B2S_BODY_DYNAMIC, 0, 0);
    err[0] = 0;
    assert_true(b2s_revolute_create(&rd, err, sizeof err).id == 0);
    assert_non_null(strstr(err, "different worlds"));
    rd.body_b = st;
    b2sJoint j = b2s_revolute_create(&rd, err, sizeof err);
    assert_true(j.id != 0);

    /* contacts */
    b2sContactInfo ci[2];
    assert_int_equal(b2s_body_get_contacts(b, NULL, 2), B2S_ERR_ARG);
    assert_int_equal(b2s_body_get_contacts(b, ci, -1), B2S_ERR_ARG);

    /* after all that refusing, the world still steps */
    step_n(w, 1e-3, 10);
    assert_int_equal(b2s_world_destroy(other), B2S_OK);
    assert_int_equal(b2s_world_destroy(w), B2S_OK);
}

/* Mass data and its meaning: the inertia is about the body origin. */
static void test_mass_data(void **state)
{
    (void)state;
    const double scales[] = {1.0, 10.0, 0.25};
    for (int k = 0; k < 3; ++k) {
        b2sWorld w = make_world(scales[k], 0.0, false);
        b2sBody b = make_body(w, B2S_BODY_DYNAMIC, 1.0, 2.0);
        /* from a circle fixture: m = rho pi r^2, I(origin) = m (r^2 / 2 + |c|^2) */
        b2sFixtureDef fd = b2s_fixture_default_def();
        fd.density = 10.0;
        assert_true(b2s_fixture_create_circle(b, &fd, v2(0.2, 0.0), 0.1, NULL, 0).id != 0);
        b2sVec2 wc;
        assert_int_equal(b2s_body_get_world_center(b, &wc), B2S_OK);
        ASSERT_NEAR(wc.x, 1.2, 1e-6);
        ASSERT_NEAR(wc.y, 2.0, 1e-6);

        /* set: the centre moves, and a force acts on the mass given */
        b2sMassData md = {2.0, {0.1, 0.05}, 0.3};
        assert_int_equal(b2s_body_set_mass_data(b, &md), B2S_OK);
        assert_int_equal(b2s_body_get_world_center(b, &wc), B2S_OK);
        ASSERT_NEAR(wc.x, 1.1, 1e-6);
        ASSERT_NEAR(wc.y, 2.05, 1e-6);

        /* a torque T for one step dt changes omega by T dt / I_centre, I_centre = I - m |c|^2 */
        const double ic = 0.3 - 2.0 * (0.01 + 0.0025), dt = 0.01, torque = 0.5;
        assert_int_equal(b2s_body_apply_torque(b, torque, true), B2S_OK);
        assert_int_equal(b2s_world_step(w, dt, 8, 3), B2S_OK);
        double omega;
        b2sVec2 v = vel_of(b, &omega);
        ASSERT_NEAR(omega, torque * dt / ic, 1e-5);
        ASSERT_NEAR(v.x, 0.0, 1e-7);
        /* the forces are cleared after the step */
        assert_int_equal(b2s_world_step(w, dt, 8, 3), B2S_OK);
        vel_of(b, &omega);
        ASSERT_NEAR(omega, torque * dt / ic, 1e-5);
        /* F dt / m */
        assert_int_equal(b2s_body_apply_force_to_center(b, v2(4.0, 0.0), true), B2S_OK);
        assert_int_equal(b2s_world_step(w, dt, 8, 3), B2S_OK);
        ASSERT_NEAR(vel_of(b, NULL).x, 4.0 * dt / 2.0, 1e-6);
        assert_int_equal(b2s_world_destroy(w), B2S_OK);
    }
}

/* Forces, torques and their points of application, at two scales (checks the F*s and T*s^2
 * rules). */
static void test_forces_and_impulses(void **state)
{
    (void)state;
    const double scales[] = {1.0, 10.0};
    for (int k = 0; k < 2; ++k) {
        b2sWorld w = make_world(scales[k], 0.0, false);
        b2sBody b = make_body(w, B2S_BODY_DYNAMIC, 0.0, 0.0);
        b2sMassData md = {2.0, {0.0, 0.0}, 0.5};
        assert_int_equal(b2s_body_set_mass_data(b, &md), B2S_OK);
        const double dt = 0.01;
        /* force (0, 4) N at (1, 0) m: dv = F dt / m, domega = (r x F) dt / I */
        assert_int_equal(b2s_body_apply_force(b, v2(0, 4), v2(1, 0), true), B2S_OK);
        assert_int_equal(b2s_world_step(w, dt, 8, 3), B2S_OK);
        double om;
        b2sVec2 v = vel_of(b, &om);
        ASSERT_NEAR(v.y, 4.0 * dt / 2.0, 1e-6);
        ASSERT_NEAR(om, 4.0 * dt / 0.5, 1e-5);
        /* torque 0.3 N m: domega = T dt / I */
        assert_int_equal(b2s_body_set_velocity(b, v2(0, 0), 0.0), B2S_OK);
        assert_int_equal(b2s_body_apply_torque(b, 0.3, true), B2S_OK);
        assert_int_equal(b2s_world_step(w, dt, 8, 3), B2S_OK);
        v = vel_of(b, &om);
        ASSERT_NEAR(om, 0.3 * dt / 0.5, 1e-6);
        /* force to the centre: no rotation */
        assert_int_equal(b2s_body_set_velocity(b, v2(0, 0), 0.0), B2S_OK);
        assert_int_equal(b2s_body_apply_force_to_center(b, v2(-10, 0), true), B2S_OK);
        assert_int_equal(b2s_world_step(w, dt, 8, 3), B2S_OK);
        v = vel_of(b, &om);
        ASSERT_NEAR(v.x, -10.0 * dt / 2.0, 1e-6);
        ASSERT_NEAR(om, 0.0, 1e-9);
        assert_int_equal(b2s_world_destroy(w), B2S_OK);
    }
}

static void test_frames_and_body_types(void **state)
{
    (void)state;
    const double scales[] = {1.0, 10.0};
    for (int k = 0; k < 2; ++k) {
        b2sWorld w = make_world(scales[k], -G, false);
        b2sBody b = make_body(w, B2S_BODY_STATIC, 1.0, 2.0);
        assert_int_equal(b2s_body_set_transform(b, v2(1.5, 2.5), M_PI / 2), B2S_OK);
        b2sVec2 p;
        double a;
        assert_int_equal(b2s_body_get_transform(b, &p, &a), B2S_OK);
        ASSERT_NEAR(p.x, 1.5, 1e-6);
        ASSERT_NEAR(p.y, 2.5, 1e-6);
        ASSERT_NEAR(a, M_PI / 2, 1e-6);

        /* kinematic: moves at the set velocity, ignores gravity, has no mass */
        b2sBodyDef bd = b2s_body_default_def();
        bd.type = B2S_BODY_KINEMATIC;
        bd.linear_velocity = v2(0.5, 0.0);
        bd.angular_velocity = 1.0;
        b2sBody kin = b2s_body_create(w, &bd, NULL, 0);
        assert_true(kin.id != 0);
        step_n(w, 1e-3, 1000);
        assert_int_equal(b2s_body_get_transform(kin, &p, &a), B2S_OK);
        ASSERT_NEAR(p.x, 0.5, 1e-4);
        ASSERT_NEAR(p.y, 0.0, 1e-9);
        ASSERT_NEAR(a, 1.0, 1e-4);

        /* fixed rotation and damping from the definition */
        bd = b2s_body_default_def();
        bd.type = B2S_BODY_DYNAMIC;
        bd.fixed_rotation = true;
        bd.linear_damping = 1.0;
        bd.gravity_scale = 0.0;
        bd.linear_velocity = v2(1.0, 0.0);
        b2sBody d = b2s_body_create(w, &bd, NULL, 0);
        b2sFixtureDef fd = b2s_fixture_default_def();
        fd.density = 1.0;
        assert_true(b2s_fixture_create_box(d, &fd, 0.1, 0.1, v2(0, 0), 0, NULL, 0).id != 0);
        assert_int_equal(b2s_body_apply_torque(d, 5.0, true), B2S_OK);
        step_n(w, 1e-3, 1000);
        double om;
        b2sVec2 v = vel_of(d, &om);
        ASSERT_NEAR(om, 0.0, 0.0);
        /* v /= (1 + h c) each step: (1 + 1e-3)^-1000 = 0.3681 */
        ASSERT_NEAR(v.x, pow(1.0 + 1e-3, -1000.0), 1e-4);
        assert_int_equal(b2s_world_destroy(w), B2S_OK);
    }
}

/* Revolute joint: a motor given in the definition reaches its speed (omega_b - omega_a); a locked
 * motor holds a horizontal arm when m g L is within its torque and gives way when it is not; a
 * limit from the definition stops the motor at the upper angle. */
static void test_revolute_joint(void **state)
{
    (void)state;
    const double scales[] = {1.0, 10.0};
    for (int k = 0; k < 2; ++k) {
        /* two free bodies in zero gravity, a motor between them */
        b2sWorld w = make_world(scales[k], 0.0, false);
        b2sBodyDef bd = b2s_body_default_def();
        bd.type = B2S_BODY_DYNAMIC;
        bd.angle = 0.3;
        b2sBody a = b2s_body_create(w, &bd, NULL, 0);
        bd.angle = -0.2;
        bd.position = v2(0.5, 0.0);
        b2sBody b = b2s_body_create(w, &bd, NULL, 0);
        b2sFixtureDef fd = b2s_fixture_default_def();
        fd.density = 5.0;
        assert_true(b2s_fixture_create_box(a, &fd, 0.3, 0.1, v2(0, 0), 0, NULL, 0).id != 0);
        assert_true(b2s_fixture_create_circle(b, &fd, v2(0, 0), 0.1, NULL, 0).id != 0);
        b2sRevoluteDef rd = b2s_revolute_default_def();
        rd.body_a = a;
        rd.body_b = b;
        rd.anchor = v2(0.25, 0.0);
        rd.enable_motor = true;
        rd.motor_speed = 3.0;
        rd.max_motor_torque = 100.0;
        assert_true(b2s_revolute_create(&rd, NULL, 0).id != 0);
        for (int i = 0; i < 500; ++i) {
            assert_int_equal(b2s_world_step(w, 1e-3, 8, 3), B2S_OK);
            double wa, wb;
            vel_of(a, &wa);
            vel_of(b, &wb);
            if (i > 50)
                ASSERT_NEAR(wb - wa, 3.0, 1e-3);
        }
        assert_int_equal(b2s_world_destroy(w), B2S_OK);

        /* the same pair with a limit of [-0.1, 0.1] rad: the motor turns it to 0.1 and no further,
         * within Box2D's angular slop of 2 degrees */
        w = make_world(scales[k], 0.0, false);
        bd.angle = 0.3;
        bd.position = v2(0.0, 0.0);
        a = b2s_body_create(w, &bd, NULL, 0);
        bd.angle = -0.2;
        bd.position = v2(0.5, 0.0);
        b = b2s_body_create(w, &bd, NULL, 0);
        assert_true(b2s_fixture_create_box(a, &fd, 0.3, 0.1, v2(0, 0), 0, NULL, 0).id != 0);
        assert_true(b2s_fixture_create_circle(b, &fd, v2(0, 0), 0.1, NULL, 0).id != 0);
        rd.body_a = a;
        rd.body_b = b;
        rd.enable_limit = true;
        rd.lower_angle = -0.1;
        rd.upper_angle = 0.1;
        rd.motor_speed = 1.0;
        rd.max_motor_torque = 5.0;
        assert_true(b2s_revolute_create(&rd, NULL, 0).id != 0);
        step_n(w, 1e-3, 2000);
        double aa, ab, wa, wb;
        assert_int_equal(b2s_body_get_transform(a, NULL, &aa), B2S_OK);
        assert_int_equal(b2s_body_get_transform(b, NULL, &ab), B2S_OK);
        const double ang = (ab - aa) - (-0.5); /* from its value at creation */
        assert_true(ang >= 0.1 - 1e-3 && ang <= 0.1 + 0.035 + 1e-3);
        vel_of(a, &wa);
        vel_of(b, &wb);
        ASSERT_NEAR(wb - wa, 0.0, 0.05);
        assert_int_equal(b2s_world_destroy(w), B2S_OK);

        /* a 2 kg bob on a 0.8 m arm held horizontal by a locked motor (speed 0): m g L = 15.7 N m */
        const double torques[] = {10.0, 1000.0};
        for (int t = 0; t < 2; ++t) {
            w = make_world(scales[k], -G, false);
            b2sBody pivot = make_body(w, B2S_BODY_STATIC, 0.0, 1.0);
            b2sBody bob = make_ball(w, 0.8, 1.0, 0.05, 2.0, 0.2, 0.0, NULL);
            rd = b2s_revolute_default_def();
            rd.body_a = pivot;
            rd.body_b = bob;
            rd.anchor = v2(0.0, 1.0);
            rd.enable_motor = true;
            rd.motor_speed = 0.0;
            rd.max_motor_torque = torques[t];
            assert_true(b2s_revolute_create(&rd, NULL, 0).id != 0);
            step_n(w, 1e-3, 300);
            double angle;
            b2sVec2 p;
            assert_int_equal(b2s_body_get_transform(bob, &p, &angle), B2S_OK);
            if (t == 0) {
                assert_true(angle < -0.05); /* it gives way */
            } else {
                ASSERT_NEAR(angle, 0.0, 2e-3); /* held: the pin at 0.8 m, the arm level */
                ASSERT_NEAR(p.y, 1.0, 2e-3);
            }
            ASSERT_NEAR(hypot(p.x, p.y - 1.0), 0.8, 2e-3); /* the pin holds */
            assert_int_equal(b2s_world_destroy(w), B2S_OK);
        }
    }
}

/* Touching contacts of body a with body b. */
static int touching(b2sBody a, b2sBody b)
{
    b2sContactInfo ci[8];
    int n = b2s_body_get_contacts(a, ci, 8), hits = 0;
    assert_true(n >= 0 && n <= 8);
    for (int i = 0; i < n; ++i)
        hits += ci[i].other.id == b.id && !ci[i].is_sensor;
    return hits;
}

/* Collision filters from the fixture definition: a ball that does not accept the gate's category
 * falls through it onto the floor; another rests on the gate; a negative group never collides. */
static void test_filter(void **state)
{
    (void)state;
    b2sWorld w = make_world(1.0, -G, true);
    b2sFixture floor_f;
    b2sBody floor_b = make_ground(w, 0.0, 0.5, &floor_f);
    b2sBody gate = make_body(w, B2S_BODY_STATIC, 0.0, 1.0);
    b2sFixtureDef fd = b2s_fixture_default_def();
    fd.filter.category_bits = 0x0002;
    assert_true(b2s_fixture_create_box(gate, &fd, 2.0, 0.02, v2(0, 0), 0, NULL, 0).id != 0);
    b2sBody rests = make_ball(w, -1.0, 1.3, 0.05, 0.2, 0.5, 0.0, NULL);
    b2sBody passes = make_body(w, B2S_BODY_DYNAMIC, 1.0, 1.3);
    b2sFixtureDef bd = b2s_fixture_default_def();
    bd.density = 25.0;
    bd.filter.mask_bits = 0xFFFF & ~0x0002; /* everything but the gate */
    assert_true(b2s_fixture_create_circle(passes, &bd, v2(0, 0), 0.05, NULL, 0).id != 0);
    /* below the gate, a shelf in group -3 and a ball in group -3 above it: the ball passes */
    b2sBody never = make_body(w, B2S_BODY_DYNAMIC, 0.0, 0.4);
    bd.filter = (b2sFilter){0x0001, 0xFFFF, -3};
    assert_true(b2s_fixture_create_circle(never, &bd, v2(0, 0), 0.05, NULL, 0).id != 0);
    b2sBody shelf = make_body(w, B2S_BODY_STATIC, 0.0, 0.2);
    assert_true(b2s_fixture_create_box(shelf, &bd, 0.5, 0.01, v2(0, 0), 0, NULL, 0).id != 0);
    step_n(w, 1e-3, 2500);
    /* at rest: gate top + radius + skin (0.01 m), less an overlap of at most the slop (5 mm) */
    ASSERT_NEAR(pos_of(rests).y, 1.02 + 0.05 + 0.01 - 0.0025, 0.0026);
    assert_true(touching(rests, gate) >= 1);
    assert_true(pos_of(passes).y < 0.2);
    assert_true(touching(passes, floor_b) >= 1);
    assert_int_equal(touching(passes, gate), 0);
    assert_true(pos_of(never).y < 0.1);
    assert_int_equal(touching(never, shelf), 0);
    assert_true(touching(never, floor_b) >= 1);
    assert_int_equal(b2s_world_destroy(w), B2S_OK);
}

/* A 1 kg ball with restitution e = 0.5 hits the floor at v: the contact query reports a normal
 * impulse of m (1 + e) v (restitution acts on the approach speed at the start of the step). */
static void test_contact_impulse(void **state)
{
    (void)state;
    const double scales[] = {1.0, 10.0};
    for (int k = 0; k < 2; ++k) {
        const double m = 1.0, e = 0.5, r = 0.1, h = 1e-3;
        b2sWorld w = make_world(scales[k], -G, false);
        b2sFixture gf, bf;
        b2sBody ground = make_ground(w, 0.0, 0.0, &gf);
        b2sBody ball = make_ball(w, 0.3, 0.6, r, m, 0.0, e, &bf);
        double v_before = 0.0, impulse = 0.0;
        b2sContactInfo ci[4];
        int hit_step = -1;
        for (int i = 0; i < 2000 && hit_step < 0; ++i) {
            v_before = vel_of(ball, NULL).y;
            assert_int_equal(b2s_world_step(w, h, 8, 3), B2S_OK);
            int n = b2s_body_get_contacts(ball, ci, 4);
            assert_true(n >= 0);
            if (n > 0 && ci[0].normal_impulse > 0.0) {
                assert_int_equal(n, 1);
                hit_step = i;
                impulse = ci[0].normal_impulse;
            }
        }
        assert_true(hit_step > 0);
        const double v_in = -(v_before - G * h); /* approach speed inside the hit step */
        assert_true(v_in > 3.0);
        ASSERT_NEAR(impulse, m * (1.0 + e) * v_in, 0.03 * m * (1.0 + e) * v_in);
        ASSERT_NEAR(vel_of(ball, NULL).y, e * v_in, 0.03 * v_in);
        /* seen from the ball: the other body, both fixtures, the point, the normal downwards */
        assert_int_equal(ci[0].other.id, ground.id);
        assert_int_equal(ci[0].fixture.id, bf.id);
        assert_int_equal(ci[0].other_fixture.id, gf.id);
        assert_int_equal(ci[0].point_count, 1);
        assert_false(ci[0].is_sensor);
        ASSERT_NEAR(ci[0].normal.x, 0.0, 1e-6);
        ASSERT_NEAR(ci[0].normal.y, -1.0, 1e-6);
        ASSERT_NEAR(ci[0].point.x, 0.3, 1e-4);
        ASSERT_NEAR(ci[0].point.y, 0.0, 0.012); /* the box has a 0.01/s m skin */
        assert_true(ci[0].separation < 0.01 / scales[k]);
        /* seen from the ground: same impulse, normal upwards */
        assert_int_equal(b2s_body_get_contacts(ground, ci, 4), 1);
        assert_int_equal(ci[0].other.id, ball.id);
        ASSERT_NEAR(ci[0].normal.y, 1.0, 1e-6);
        ASSERT_NEAR(ci[0].normal_impulse, impulse, 1e-9);
        assert_int_equal(touching(ground, ball), 1);
        /* the count works without storage */
        assert_int_equal(b2s_body_get_contacts(ball, NULL, 0), 1);
        /* a sensor overlap is reported with no points and no impulse */
        b2sFixtureDef fd = b2s_fixture_default_def();
        fd.is_sensor = true;
        assert_true(b2s_fixture_create_circle(ground, &fd, v2(2.0, 1.0), 0.3, NULL, 0).id != 0);
        b2sBody probe = make_ball(w, 2.0, 0.9, 0.05, 0.1, 0.2, 0.0, NULL);
        step_n(w, 1e-3, 200);
        int n = b2s_body_get_contacts(probe, ci, 4);
        bool saw_sensor = false;
        for (int i = 0; i < n; ++i)
            if (ci[i].is_sensor) {
                saw_sensor = true;
                assert_int_equal(ci[i].point_count, 0);
                ASSERT_NEAR(ci[i].normal_impulse, 0.0, 0.0);
            }
        assert_true(saw_sensor);
        assert_int_equal(b2s_world_destroy(w), B2S_OK);
    }
}

/* Impacts slower than the restitution threshold (m/s, SI at any scale) do not bounce. */
static double bounce_speed(double scale, double threshold)
{
    b2sWorld w = make_world(scale, -G, false);
    b2sBody g = make_body(w, B2S_BODY_STATIC, 0.0, -0.5);
    b2sFixtureDef fd = b2s_fixture_default_def();
    fd.restitution_threshold = threshold;
    assert_true(b2s_fixture_create_box(g, &fd, 5.0, 0.5, v2(0, 0), 0, NULL, 0).id != 0);
    b2sBody ball = make_body(w, B2S_BODY_DYNAMIC, 0.0, 0.6);
    fd.density = 30.0;
    fd.restitution = 0.5;
    assert_true(b2s_fixture_create_circle(ball, &fd, v2(0, 0), 0.1, NULL, 0).id != 0);
    double vmax = 0.0;
    for (int i = 0; i < 600; ++i) { /* impact at 3.1 m/s after about 0.32 s */
        assert_int_equal(b2s_world_step(w, 1e-3, 8, 3), B2S_OK);
        const double vy = vel_of(ball, NULL).y;
        vmax = vy > vmax ? vy : vmax;
    }
    assert_int_equal(b2s_world_destroy(w), B2S_OK);
    return vmax;
}

static void test_restitution_threshold(void **state)
{
    (void)state;
    const double v_in = sqrt(2.0 * G * 0.5);
    for (int k = 0; k < 2; ++k) {
        const double s = k == 0 ? 1.0 : 10.0;
        ASSERT_NEAR(bounce_speed(s, 1.0), 0.5 * v_in, 0.05 * v_in); /* 3.1 m/s > 1 m/s */
        assert_true(bounce_speed(s, 5.0) < 0.05);                    /* 3.1 m/s < 5 m/s */
    }
}

static void test_profile(void **state)
{
    (void)state;
    b2sWorld w = make_world(1.0, -G, false);
    make_ground(w, 0.0, 0.5, NULL);
    for (int i = 0; i < 20; ++i)
        make_ball(w, -1.0 + 0.1 * i, 0.5 + 0.05 * i, 0.04, 0.1, 0.5, 0.2, NULL);
    b2sProfile p;
    assert_int_equal(b2s_world_get_profile(w, &p), B2S_OK);
    assert_true(p.step_count == 0 && p.step_total_ms == 0.0);
    step_n(w, 1e-3, 300);
    assert_int_equal(b2s_world_get_profile(w, &p), B2S_OK);
    assert_true(p.step_count == 300);
    assert_true(p.step_ms >= 0.0 && p.step_total_ms >= p.step_ms);
    assert_true(p.step_total_ms > 0.0);
    assert_true(p.collide_ms >= 0.0 && p.solve_ms >= 0.0 && p.broadphase_ms >= 0.0);
    assert_true(p.solve_ms <= p.step_ms + 1e-6);
    assert_int_equal(b2s_world_get_profile(w, NULL), B2S_ERR_ARG);
    assert_int_equal(b2s_world_destroy(w), B2S_OK);
}

/* A body's mass as a force shows it: F dt / dv over one step of a horizontal force on a body that
 * touches nothing (its velocity is put back after). */
static double mass_of(b2sWorld w, b2sBody b)
{
    double om;
    b2sVec2 v0 = vel_of(b, &om);
    assert_int_equal(b2s_body_apply_force_to_center(b, v2(1.0, 0.0), true), B2S_OK);
    assert_int_equal(b2s_world_step(w, 1e-3, 8, 3), B2S_OK);
    double dv = vel_of(b, NULL).x - v0.x;
    assert_int_equal(b2s_body_set_velocity(b, v0, om), B2S_OK);
    return 1.0 * 1e-3 / dv;
}

/* Fixtures come and go: destroying one updates the body's mass; a polygon and an edge collide. */
static void test_fixture_lifecycle(void **state)
{
    (void)state;
    b2sWorld w = make_world(1.0, -G, false);
    b2sBody g = make_body(w, B2S_BODY_STATIC, 0.0, 0.0);
    b2sFixtureDef fd = b2s_fixture_default_def();
    assert_true(b2s_fixture_create_edge(g, &fd, v2(-5, 0), v2(5, 0), NULL, 0).id != 0);
    b2sBody b = make_body(w, B2S_BODY_DYNAMIC, 0.0, 0.5);
    fd.density = 2.0;
    b2sVec2 hex[6];
    for (int i = 0; i < 6; ++i)
        hex[i] = v2(0.1 * cos(M_PI / 3 * i), 0.1 * sin(M_PI / 3 * i));
    b2sFixture f1 = b2s_fixture_create_polygon(b, &fd, hex, 6, NULL, 0);
    b2sFixture f2 = b2s_fixture_create_circle(b, &fd, v2(0.0, 0.2), 0.05, NULL, 0);
    assert_true(f1.id != 0 && f2.id != 0);
    const double m_hex = 2.0 * 1.5 * sqrt(3.0) * 0.01, m_c = 2.0 * M_PI * 0.0025;
    ASSERT_NEAR(mass_of(w, b), m_hex + m_c, 1e-5);
    assert_int_equal(b2s_fixture_destroy(f2), B2S_OK);
    assert_int_equal(b2s_fixture_destroy(f2), B2S_ERR_HANDLE);
    ASSERT_NEAR(mass_of(w, b), m_hex, 1e-5);
    step_n(w, 1e-3, 1500);
    /* the hexagon rests flat on the two-sided edge: centre at its apothem plus the skins */
    ASSERT_NEAR(pos_of(b).y, 0.1 * sqrt(3.0) / 2.0 + 0.02, 0.01);
    assert_int_equal(b2s_world_destroy(w), B2S_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
            cmocka_unit_test(test_free_fall),
        cmocka_unit_test(test_rolling_no_slip),
        cmocka_unit_test(test_scale_invariance),
        cmocka_unit_test(test_chain_winding),
        cmocka_unit_test(test_open_chain_side),
        cmocka_unit_test(test_chain_ends),
        cmocka_unit_test(test_restitution_threshold),
        cmocka_unit_test(test_stale_handles),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_mass_data),
        cmocka_unit_test(test_forces_and_impulses),
        cmocka_unit_test(test_frames_and_body_types),
        cmocka_unit_test(test_revolute_joint),
        cmocka_unit_test(test_filter),
        cmocka_unit_test(test_contact_impulse),
        cmocka_unit_test(test_profile),
        cmocka_unit_test(test_fixture_lifecycle),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

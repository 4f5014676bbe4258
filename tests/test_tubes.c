/* The Box2D tube model (`model tubes`, docs/geometry.md): the core stays in the tubes through a
 * long soak of random gate and port commands; gates stop and route the core as documented; the
 * sensors see it pass; an impact on a closed gate moves the shell; bad commands change nothing;
 * the `torque` drive moves the ball as the analytic model does, to within what the free ball's
 * spin explains. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "air.h"
#include "cmd.h"
#include "sensors.h"
#include "sim.h"
#include "tubenet.h"
#include "tubes.h"
#include "support.h"

enum { A1 = 0, A2, A3, A4, H1, H2, H3, H4 };

/* A simulation running the tube model; zeta and g as given (g = 0 isolates the air's work). */
static void start(Sim *sim, const char *zeta, const char *g)
{
    start_model(sim, "tubes", (const char *const[]){"zeta", zeta, "g", g, NULL});
}

static int edge_of(const Sim *sim)
{
    return (int)sample(sim).v[TM_CORE_EDGE] - 1;
}

/* Puts the core at rest (relative to the shell) at path coordinate s of an edge: on an arc
 * against the outer wall, in a spoke on its axis. */
static void put_core(Sim *sim, int edge, double s)
{
    const TnGeom *g = tubes_geom(&sim->mc);
    double p[2];
    tn_edge_point(g, edge, s, p, NULL);
    if (tn_edge_is_arc(edge)) {
        p[0] *= (g->r + g->c) / g->r;
        p[1] *= (g->r + g->c) / g->r;
    }
    char err[256];
    must(tubes_place_core(&sim->mc, p[0], p[1], 0.0, 0.0, err, sizeof err), "place core", err);
}

/* ---- the graph -------------------------------------------------------------------------- */

static void test_graph_rules(void **state)
{
    (void)state;
    TnGeom g;
    char err[128];
    assert_int_equal(tn_geom_init(&g, 0.317, 0.0215, 0.002, err, sizeof err), 0);
    TnGate gates[TN_NJ] = {TN_GATE_I, TN_GATE_II, TN_GATE_III, TN_GATE_II};
    /* J1 (I): nothing passes */
    assert_false(tn_can_pass(gates, A4, 1, A1, 0));
    assert_false(tn_can_pass(gates, A4, 1, H1, 1));
    /* J2 (II): arc to arc, not into the spoke */
    assert_true(tn_can_pass(gates, A1, 1, A2, 0));
    assert_true(tn_can_pass(gates, A2, 0, A1, 1));
    assert_false(tn_can_pass(gates, A1, 1, H2, 1));
    /* J3 (III): either arc to the spoke, not arc to arc */
    assert_true(tn_can_pass(gates, A2, 1, H3, 1));
    assert_true(tn_can_pass(gates, A3, 0, H3, 1));
    assert_true(tn_can_pass(gates, H3, 1, A2, 1));
    assert_false(tn_can_pass(gates, A2, 1, A3, 0));
    /* the centre joins every spoke to every other */
    assert_true(tn_can_pass(gates, H1, 0, H3, 0));
    assert_true(tn_can_pass(gates, H2, 0, H4, 0));
    assert_false(tn_can_pass(gates, H2, 0, H2, 0));
    /* locating points */
    TnPos p = tn_locate(&g, 0.0, -0.318, -1, 0);
    assert_int_equal(p.edge, A1);
    assert_true(p.s < 1e-9 && fabs(p.dev - 0.001) < 1e-9);
    p = tn_locate(&g, 0.15, 0.001, -1, 0);
    assert_int_equal(p.edge, H2);
    assert_true(fabs(p.s - 0.15) < 1e-12);
    assert_true(fabs(tn_wall_gap(&g, -0.2, 0.2 * tan(0.3))) > 0.0);
    assert_true(tn_wall_gap(&g, -0.2, 0.2 * tan(0.3)) < 0.0); /* inside a pie */
    /* the ports sit halfway along their arcs; the junctions at 270, 0, 90, 180 degrees */
    assert_true(fabs(tn_junction_angle(0) + M_PI / 2) < 1e-12 &&
                fabs(tn_junction_angle(2) - M_PI / 2) < 1e-12);
    assert_true(fabs(tn_port_angle(0) + M_PI / 4) < 1e-12);
}

/* ---- the soak --------------------------------------------------------------------------- */

static uint64_t rng_state = 0x9e3779b97f4a7c15ULL;

static unsigned rnd(unsigned n)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (unsigned)(rng_state % n);
}

/* Within w + rc of a node the channels cross and the core may stand off both centre lines. */
static bool in_crossing(const TnGeom *g, double x, double y)
{
    double zone = g->w + g->rc;
    if (hypot(x, y) < zone * 1.5)
        return true;
    for (int j = 0; j < TN_NJ; j++) {
        double p[2];
        tn_node_point(g, j, p);
        if (hypot(x - p[0], y - p[1]) < zone)
            return true;
    }
    return false;
}

static void test_soak_core_stays_in_the_tubes(void **state)
{
    (void)state;
    Sim sim;
    char err[256];
    start(&sim, "0.3", "9.8");
    /* air strong enough to lift the core against gravity (30 N at a port), so that it goes round
     * the whole network */
    must(sim_set(&sim, "p_supply", "20000", err, sizeof err), "set p_supply", err);
    must(sim_set(&sim, "p_suction", "20000", err, sizeof err), "set p_suction", err);
    const TnGeom *g = tubes_geom(&sim.mc);
    static const char *const gates[] = {"G1", "G2", "G3", "G4"}, *const fns[] = {"I", "II", "III"};
    static const char *const ports[] = {"P1", "P2", "P3", "P4"}, *const modes[] = {"O", "S", "I", "T"};
    const double tol = 1.0e-3; /* m: Box2D's slop is 0.5 mm at this scale */
    double worst_dev = 0.0, worst_gap = 1.0, worst_gate = 1.0, last_xy[2] = {0.0, -(g->r + g->c)};
    long steps = 0, commands = 0, edges_seen = 0, transitions = 0, bad_transitions = 0;
    unsigned seen = 0;
    double next_cmd = 0.0, last_gate_change[TN_NJ] = {0};
    TnGate fn_now[TN_NJ] = {TN_GATE_II, TN_GATE_II, TN_GATE_II, TN_GATE_II};
    int prev_edge = edge_of(&sim);
    while (sim.t < 90.0) {
        if (sim.t >= next_cmd) {
            if (rnd(2)) {
                /* I stops everything: a fifth of the time; II and III two fifths each */
                int j = (int)rnd(4), f = (int)("01122"[rnd(5)] - '0');
                gate(&sim, gates[j], fns[f]);
                if ((TnGate)(f + 1) != fn_now[j]) {
                    fn_now[j] = (TnGate)(f + 1);
                    last_gate_change[j] = sim.t;
                }
            } else {
                port(&sim, ports[rnd(4)], modes["0112223"[rnd(7)] - '0']);
            }
            commands++;
            next_cmd = sim.t + 0.05 * (1 + rnd(10));
        }
        assert_int_equal(sim_step(&sim, err, sizeof err), SIM_OK);
        steps++;
        TmSample s = sample(&sim);
        double x = s.v[TM_CORE_SX], y = s.v[TM_CORE_SY];
        /* Box2D 2.4 makes a contact only once two shapes overlap, so in an impact the core may go
         * as deep as it moved in its last step (v dt: 2 mm at 2 m/s) before it is stopped and
         * pushed out; beyond that, Box2D's tolerance */
        double fixed = tn_wall_gap(g, x, y), gap = tubes_wall_gap(&sim.mc);
        double moved = hypot(x - last_xy[0], y - last_xy[1]);
        last_xy[0] = x;
        last_xy[1] = y;
        worst_gap = fmin(worst_gap, fixed);
        worst_gate = fmin(worst_gate, gap + moved);
        if (gap < -tol - moved)
            fail_msg("t = %.4f s: the core is %.2f mm into a wall or closed gate at (%.4f, %.4f) (moved %.2f "
                     "mm in "
                     "the step)",
                     sim.t, -gap * 1e3, x, y, moved * 1e3);
        if (!in_crossing(g, x, y)) {
            double dev = tn_centreline_distance(g, x, y);
            worst_dev = fmax(worst_dev, dev);
            if (dev > g->c + tol + moved)
                fail_msg("t = %.4f s: the core is %.2f mm off the centre line (clearance %.1f mm)", sim.t,
                         dev * 1e3, g->c * 1e3);
        }
        /* where the core changes tube, the gate between them passed it, unless it had just
         * changed (a closing edge waits for the core to leave) */
        int e = (int)s.v[TM_CORE_EDGE] - 1;
        if (!(seen & (1u << e)))
            edges_seen++;
        seen |= 1u << e;
        if (e != prev_edge) {
            transitions++;
            for (int ka = 0; ka < 2; ka++)
                for (int kb = 0; kb < 2; kb++) {
                    int n = tn_edge_node(prev_edge, ka);
                    if (n != tn_edge_node(e, kb) || n == TN_NODE_C)
                        continue;
                    TnGate gs[TN_NJ];
                    memcpy(gs, fn_now, sizeof gs);
                    if (!tn_can_pass(gs, prev_edge, ka, e, kb) && sim.t - last_gate_change[n] > 0.5 &&
                        !((int)s.v[TM_GPEND] & (1 << n))) {
                        bad_transitions++;
                        print_message(
                            "t = %.3f s: from tube %d to %d through J%d at G%d %d (set %.2f s ago), core at "
                            "(%.4f, %.4f)\n",
                            sim.t, prev_edge + 1, e + 1, n + 1, n + 1, gs[n], sim.t - last_gate_change[n], x,
                            y);
                    }
                }
            prev_edge = e;
        }
    }
    print_message(
        "soak: %.0f s, %ld steps, %ld commands, %ld tube changes (%ld through a closed gate), %ld of 8 "
        "tubes visited; worst off-centre %.3f mm (clearance %.1f), worst fixed-wall gap %.3f mm, worst "
        "gap beyond the last step's travel %.3f mm\n",
        sim.t, steps, commands, transitions, bad_transitions, edges_seen, worst_dev * 1e3, g->c * 1e3,
        worst_gap * 1e3, worst_gate * 1e3);
    assert_true(transitions >= 15);
    assert_true(edges_seen >= 6);
    assert_int_equal(bad_transitions, 0);
    sim_free(&sim);
}

/* ---- gates ------------------------------------------------------------------------------ */

/* Gate function I stops the core coming from either arc, and from the spoke. */
static void test_gate_I_stops_the_core(void **state)
{
    (void)state;
    const TnGeom *g;
    Sim sim;
    start(&sim, "0.3", "0");
    g = tubes_geom(&sim.mc);
    double len = tn_edge_length(g, A1);
    /* along A1 towards J2, pushed from P4 behind it */
    gate(&sim, "G2", "I");
    port(&sim, "P4", "I");
    run(&sim, 4.0);
    TmSample s = sample(&sim);
    print_message("G2 I, from A1: edge %d, s = %.4f of %.4f m, f_air %.2f N\n", (int)s.v[TM_CORE_EDGE],
                  s.v[TM_CORE_S], len, s.v[TM_F_AIR]);
    assert_int_equal(edge_of(&sim), A1);
    assert_true(s.v[TM_F_AIR] > 1.0);                                         /* still pushed ... */
    assert_true(s.v[TM_CORE_S] > len - 0.03 && s.v[TM_CORE_S] < len - 0.015); /* ... against the splitter */
    assert_true(fabs(s.v[TM_GAMMA_DOT]) < 0.02);
    /* along A2 towards J2: the mirror image, pushed by P2 */
    port(&sim, "P4", "O");
    put_core(&sim, A2, 0.12);
    port(&sim, "P2", "I");
    run(&sim, 3.0);
    s = sample(&sim);
    assert_int_equal(edge_of(&sim), A2);
    assert_true(s.v[TM_F_AIR] < -1.0);
    assert_true(s.v[TM_CORE_S] > 0.015 && s.v[TM_CORE_S] < 0.03);
    /* up the spoke H2 towards J2: the mouth edge stops it */
    port(&sim, "P2", "O");
    put_core(&sim, H2, 0.10);
    gate(&sim, "G4", "III"); /* the air from P3 goes down H4, through the centre, up H2 */
    port(&sim, "P3", "I");
    run(&sim, 3.0);
    s = sample(&sim);
    print_message("G2 I, from H2: edge %d, s = %.4f m, f_air %.2f N\n", (int)s.v[TM_CORE_EDGE],
                  s.v[TM_CORE_S], s.v[TM_F_AIR]);
    assert_int_equal(edge_of(&sim), H2);
    assert_true(s.v[TM_F_AIR] > 1.0);
    assert_true(s.v[TM_CORE_S] > g->r - g->w - g->rc - 0.004 && s.v[TM_CORE_S] < g->r - g->w - g->rc + 0.002);
    sim_free(&sim);
}

/* Function II passes the core along the ring and keeps it out of the spoke. */
static void test_gate_II_passes_the_ring(void **state)
{
    (void)state;
    Sim sim;
    start(&sim, "0.3", "0");
    port(&sim, "P4", "I"); /* pushes the core from J1 along A1, through J2 (II) into A2 */
    unsigned seen = 0;
    for (int i = 0; i < 300 && !(seen & (1u << A2)); i++) {
        run(&sim, 0.01);
        seen |= 1u << edge_of(&sim);
    }
    assert_true(seen & (1u << A2));
    assert_false(seen & (1u << H2));
    assert_true(fabs(sample(&sim).v[TM_CORE_DEV]) < 0.0035);
    sim_free(&sim);
}

/* Function III turns the core from either arc into the spoke; it runs through the centre into the
 * opposite spoke, whose gate (II) stops it at the mouth.  Out of a spoke, III lets it onto the arc
 * the suction pulls it to. */
static void test_gate_III_routes_into_and_out_of_the_spoke(void **state)
{
    (void)state;
    for (int from = 0; from < 2; from++) {
        Sim sim;
        start(&sim, "0.3", "0");
        const TnGeom *g = tubes_geom(&sim.mc);
        gate(&sim, "G2", "III");
        if (from == 0) {
            port(&sim, "P4", "I"); /* along A1 */
        } else {
            put_core(&sim, A2, 0.15);
            port(&sim, "P2", "I"); /* from P2 the push goes towards J2 on A2 */
        }
        unsigned seen = 0;
        for (int i = 0; i < 400; i++) {
            run(&sim, 0.01);
            seen |= 1u << edge_of(&sim);
        }
        TmSample s = sample(&sim);
        print_message("G2 III, core from %s: tubes seen 0x%02x, ends in %d at s = %.4f m\n",
                      from ? "A2" : "A1", seen, (int)s.v[TM_CORE_EDGE], s.v[TM_CORE_S]);
        assert_true(seen & (1u << H2));
        assert_false(seen & (1u << (from ? A1 : A2)));                     /* never arc to arc */
        assert_int_equal(edge_of(&sim), H4);                               /* straight through the centre */
        assert_true(fabs(s.v[TM_CORE_S] - (g->r - g->w - g->rc)) < 0.004); /* at G4's mouth edge */
        sim_free(&sim);
    }
    for (int to = 0; to < 2; to++) {
        Sim sim;
        start(&sim, "0.3", "0");
        gate(&sim, "G2", "III");
        put_core(&sim, H2, 0.12);
        port(&sim, to ? "P2" : "P1", "S");
        unsigned seen = 0;
        for (int i = 0; i < 300; i++) {
            run(&sim, 0.01);
            seen |= 1u << edge_of(&sim);
        }
        print_message("G2 III, core out of H2 to suction at %s: tubes seen 0x%02x, ends in %d\n",
                      to ? "P2" : "P1", seen, edge_of(&sim) + 1);
        assert_int_equal(edge_of(&sim), to ? A2 : A1);
        assert_false(seen & (1u << (to ? A1 : A2)));
        assert_true(sample(&sim).v[TM_S_P1 + to] == 1.0); /* held at the sucking port */
        sim_free(&sim);
    }
}

/* A gate told to close over the core waits until the core has left the edge. */
static void test_gate_closing_waits_for_the_core(void **state)
{
    (void)state;
    Sim sim;
    start(&sim, "0.3", "0");
    /* the core rests at J1 (bottom, theta = 0): G1's splitter would cut through it */
    gate(&sim, "G1", "I");
    TmSample s = sample(&sim);
    assert_true(s.v[TM_G1] == 1.0);
    assert_true(((int)s.v[TM_GPEND] & 1) == 1);
    assert_true(tubes_wall_gap(&sim.mc) > -1e-4); /* not trapped */
    port(&sim, "P1", "S");                     /* pull it away along A1 (the air from P4 cannot pass G1) */
    run(&sim, 1.0);
    s = sample(&sim);
    assert_true(((int)s.v[TM_GPEND] & 1) == 0);
    assert_int_equal(edge_of(&sim), A1);
    /* now push it back from P2, round through J2: the closed splitter stops it before J1 */
    port(&sim, "P1", "O");
    port(&sim, "P2", "I");
    run(&sim, 3.0);
    s = sample(&sim);
    assert_int_equal(edge_of(&sim), A1);
    assert_true(s.v[TM_CORE_S] > 0.015 && s.v[TM_CORE_S] < 0.03);
    sim_free(&sim);
}

/* ---- sensors ---------------------------------------------------------------------------- */

static void test_sensor_bits_rise_and_fall(void **state)
{
    (void)state;
    Sim sim;
    start(&sim, "0.3", "0");
    port(&sim, "P4", "I"); /* along A1: past the ring at P1, then J2 (G2 II) */
    int changes_p1 = 0, changes_j2 = 0, last_p1 = 0, last_j2 = 0, ones_j1 = 0;
    double t_on = -1, t_off = -1;
    for (int i = 0; i < 2500; i++) {
        run(&sim, 0.001);
        TmSample s = sample(&sim);
        int p1 = (int)s.v[TM_S_P1], j2 = (int)s.v[TM_S_J2];
        if (p1 != last_p1) {
            changes_p1++;
            if (p1)
                t_on = sim.t;
            else
                t_off = sim.t;
        }
        if (j2 != last_j2)
            changes_j2++;
        ones_j1 += (int)s.v[TM_S_J1];
        last_p1 = p1;
        last_j2 = j2;
        /* the bit means: the core is within the ring's half-width along the tube */
        if (edge_of(&sim) == A1)
            assert_int_equal(p1, fabs(s.v[TM_CORE_S] - tn_port_s(tubes_geom(&sim.mc))) <= SENSOR_HALF_WIDTH);
    }
    print_message("P1 ring: on at %.3f s, off at %.3f s; J2 ring changed %d times\n", t_on, t_off,
                  changes_j2);
    assert_int_equal(changes_p1, 2); /* rose, then fell */
    assert_true(t_off > t_on && t_on > 0.0);
    assert_true(changes_j2 >= 2);
    assert_true(ones_j1 > 0); /* it started on J1 */
    sim_free(&sim);
}

static void test_imu_and_gravity_sensor(void **state)
{
    (void)state;
    Sim sim;
    start(&sim, "0.8", "9.8");
    run(&sim, 0.5);
    TmSample s = sample(&sim);
    /* at rest: the accelerometer reads +g up, gravity points down the shell frame's y */
    assert_true(fabs(s.v[TM_IMU_AY] - 9.8) < 0.05 && fabs(s.v[TM_IMU_AX]) < 0.05);
    assert_true(fabs(s.v[TM_GRAV_X]) < 1e-6 && fabs(s.v[TM_GRAV_Y] + 1.0) < 1e-6);
    assert_true(s.v[TM_CONTACT] == 1.0 && fabs(s.v[TM_FN] - 4.0 * 9.8) < 0.2);
    /* rolled: gravity turns in the shell frame, the IMU reads the rolling angle and rate */
    sim.drive = (Drive){.kind = DRIVE_PULSE, .value = 2.0, .t_on = sim.t, .t_off = sim.t + 0.5};
    run(&sim, 0.6);
    s = sample(&sim);
    double th = s.v[TM_THETA];
    assert_true(fabs(th) > 0.05);
    assert_true(fabs(s.v[TM_IMU_ATT] - th) < 1e-9 && fabs(s.v[TM_IMU_RATE] - s.v[TM_THETA_DOT]) < 1e-9);
    assert_true(fabs(s.v[TM_GRAV_X] - sin(th)) < 1e-4 && fabs(s.v[TM_GRAV_Y] + cos(th)) < 1e-4);
    /* noise: zero-mean, the set standard deviation, the same sequence on every build */
    char err[256];
    double sum = 0, sum2 = 0, first[2];
    for (int rep = 0; rep < 2; rep++) {
        must(sim_set(&sim, "imu_noise", "0.01", err, sizeof err), "set imu_noise", err);
        sum = sum2 = 0;
        for (int i = 0; i < 2000; i++) {
            run(&sim, 0.001);
            double d = sample(&sim).v[TM_IMU_ATT] - sample(&sim).v[TM_THETA];
            if (i == 0)
                first[rep] = d;
            sum += d;
            sum2 += d * d;
        }
    }
    double mean = sum / 2000, sd = sqrt(sum2 / 2000 - mean * mean);
    print_message("IMU attitude noise: mean %.2e rad, std %.4f rad (set 0.01)\n", mean, sd);
    assert_true(fabs(mean) < 1e-3 && fabs(sd - 0.01) < 1e-3);
    assert_true(fabs(first[0] - first[1]) < 1e-12); /* the same draw (theta differs: rounding) */
    sim_free(&sim);
}

/* ---- air -------------------------------------------------------------------------------- */

static void test_port_pressure_and_tank(void **state)
{
    (void)state;
    Sim sim;
    start(&sim, "0.8", "9.8");
    const Robot *rb = &sim.robot;
    port(&sim, "P1", "I");
    port(&sim, "P2", "S");
    run(&sim, rb->t_rise);
    TmSample s = sample(&sim);
    assert_true(fabs(s.v[TM_P1] / rb->p_supply - (1.0 - exp(-1.0))) < 0.01); /* first-order lag */
    assert_true(fabs(s.v[TM_P2] / -rb->p_suction - (1.0 - exp(-1.0))) < 0.01);
    assert_true(s.v[TM_P1M] == 2.0 && s.v[TM_P2M] == 1.0);
    /* a T port that was sucking fills from the charged tank and pulls the tank down */
    run(&sim, 0.5);
    double before = sample(&sim).v[TM_PTANK];
    port(&sim, "P2", "T");
    run(&sim, 0.005);
    s = sample(&sim);
    assert_true(s.v[TM_PTANK] < before - 10.0);
    run(&sim, 1.0);
    s = sample(&sim);
    assert_true(fabs(s.v[TM_P2] - s.v[TM_PTANK]) < 0.01 * rb->p_supply); /* equalized */
    sim_free(&sim);
}

/* ---- impacts ---------------------------------------------------------------------------- */

/* The core, low on A4, thrown at 3 m/s (relative to the shell) towards J4; returns the largest
 * one-step change of the shell's angular velocity and where the core was then. */
static double throw_at_J4(const char *function, double *s_at_jump, unsigned *seen)
{
    Sim sim;
    start(&sim, "0", "9.8");
    gate(&sim, "G4", function);
    const TnGeom *g = tubes_geom(&sim.mc);
    double p[2], t[2], v[2], w, wprev, jump = 0.0, k = (g->r + g->c) / g->r;
    tn_edge_point(g, A4, 0.40, p, t);
    char err[256];
    must(tubes_place_core(&sim.mc, k * p[0], k * p[1], -3.0 * t[0], -3.0 * t[1], err, sizeof err), "place", err);
    tubes_shell_velocity(&sim.mc, v, &wprev);
    *seen = 0;
    for (int i = 0; i < 300; i++) {
        run(&sim, 0.001);
        tubes_shell_velocity(&sim.mc, v, &w);
        *seen |= 1u << edge_of(&sim);
        if (fabs(w - wprev) > jump) {
            jump = fabs(w - wprev);
            *s_at_jump = sample(&sim).v[TM_CORE_S];
        }
        wprev = w;
    }
    sim_free(&sim);
    return jump;
}

static void test_impact_on_a_closed_gate_moves_the_shell(void **state)
{
    (void)state;
    double s_closed = 0, s_open = 0;
    unsigned seen_closed, seen_open;
    double closed = throw_at_J4("I", &s_closed, &seen_closed);
    double open = throw_at_J4("II", &s_open, &seen_open);
    print_message(
        "core thrown at J4: G4 I: the shell's angular velocity jumps by %.3f rad/s in one step, the core "
        "at s = %.4f m; G4 II: largest one-step change %.4f rad/s, tubes seen 0x%02x\n",
        closed, s_closed, open, seen_open);
    assert_true(closed > 0.3);     /* the impact: ~ mc v r / (Is + ...) in one step */
    assert_true(s_closed < 0.035); /* ... at the gate */
    assert_false(seen_closed & (1u << A3));
    assert_true(open < 0.05); /* through an open gate, no such jump */
    assert_true(seen_open & (1u << A3));
    assert_true(closed > 10 * open);
}

/* ---- commands --------------------------------------------------------------------------- */

static void discard(void *user, OutKind kind, const char *text)
{
    (void)user, (void)kind, (void)text;
}

static void test_bad_commands_change_nothing(void **state)
{
    (void)state;
    Sim sim;
    char err[256];
    must(sim_init(&sim, err, sizeof err), "sim_init", err);
    CmdCtx ctx = {.sim = &sim, .print = discard, .max_run_s = 100};
    /* not in the analytic or arm models */
    static const char *const models[] = {"analytic", "arm"};
    for (int i = 0; i < 2; i++) {
        must(sim_set_model(&sim, models[i], err, sizeof err), "model", err);
        assert_int_equal(dispatch_line(&ctx, "gate G1 I"), CMD_BAD_INPUT);
        assert_non_null(strstr(ctx.err, "model tubes"));
        assert_int_equal(dispatch_line(&ctx, "port P2 S"), CMD_BAD_INPUT);
        assert_non_null(strstr(ctx.err, "model tubes"));
        assert_true(sample(&sim).v[TM_G1] == 0.0);
    }
    must(sim_set_model(&sim, "tubes", err, sizeof err), "model tubes", err);
    assert_int_equal(dispatch_line(&ctx, "gate G3 III"), CMD_OK);
    assert_int_equal(dispatch_line(&ctx, "port P4 t"), CMD_OK); /* case does not matter */
    run(&sim, 0.1);
    TmSample before = sample(&sim);
    static const struct {
        const char *line, *says;
    } bad[] = {
        {"gate G5 I", "unknown gate 'G5'"}, {"gate G0 II", "unknown gate"}, {"gate P1 II", "unknown gate"},
        {"gate G1 IV", "no function 'IV'"}, {"gate G1 0", "no function"},   {"gate G1", "usage: gate"},
        {"port P9 S", "unknown port 'P9'"}, {"port G1 S", "unknown port"},  {"port P1 X", "no mode 'X'"},
        {"port P1 II", "no mode"},          {"port P2", "usage: port"},     {"gate G1 I II", "usage: gate"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        CmdStatus st = dispatch_line(&ctx, bad[i].line);
        if (st != CMD_BAD_INPUT || !strstr(ctx.err, bad[i].says))
            fail_msg("'%s': status %d, message '%s' (wanted '%s')", bad[i].line, st, ctx.err, bad[i].says);
    }
    TmSample after = sample(&sim);
    assert_memory_equal(&before, &after, sizeof before); /* nothing changed, not even time */
    assert_true(after.v[TM_G3] == 3.0 && after.v[TM_P4M] == 3.0);
    sim_free(&sim);
}

/* ---- the torque drive against the analytic model ----------------------------------------- */

static void test_torque_drive_matches_analytic(void **state)
{
    (void)state;
    /* Fig 4.4: 1 N m for 1 s, no friction, 10 s */
    double mean[2] = {0}, theta5[2] = {0}, phi_max[2] = {0};
    for (int k = 0; k < 2; k++) {
        Sim sim;
        char err[256];
        must(sim_init(&sim, err, sizeof err), "sim_init", err);
        must(sim_set(&sim, "zeta", "0", err, sizeof err), "set zeta", err);
        must(sim_set_model(&sim, k == 1 ? "tubes" : "analytic", err, sizeof err), "model", err);
        sim.drive = (Drive){.kind = DRIVE_PULSE, .value = 1.0, .t_on = 0.0, .t_off = 1.0};
        run(&sim, 1.0);
        double sum = 0;
        int n = 0;
        for (int i = 0; i < 900; i++) {
            run(&sim, 0.01);
            TmSample s = sample(&sim);
            sum += s.v[TM_THETA_DOT];
            n++;
            phi_max[k] = fmax(phi_max[k], fabs(s.v[TM_PHI]));
            if (i == 399)
                theta5[k] = s.v[TM_THETA];
        }
        mean[k] = sum / n;
        /* the closed form of the mean speed: the pulse's angular impulse over the rolling inertia */
        if (k == 1) {
            const Robot *rb = &sim.robot;
            const TnGeom *g = tubes_geom(&sim.mc);
            double J = rb->Ms * rb->R * rb->R + rb->Is + rb->mc * rb->R * rb->R;
            double J_ball = J + 0.4 * rb->mc * (g->r + g->w) * (g->r + g->w);
            print_message("Fig 4.4 drive, mean theta_dot over 1-10 s: analytic %.4f, tubes %.4f rad/s; "
                          "-tau Tp / J = %.4f, with the ball's spin -tau Tp / (J + 2/5 mc (r + w)^2) = %.4f; "
                          "theta(5 s) %.3f vs %.3f rad; max |phi| %.3f vs %.3f rad\n",
                          mean[0], mean[1], -1.0 / J, -1.0 / J_ball, theta5[0], theta5[1], phi_max[0],
                          phi_max[1]);
            assert_true(fabs(mean[1] / (-1.0 / J_ball) - 1.0) < 0.02);
        }
        sim_free(&sim);
    }
    /* same sign; size within the free ball's spin inertia (6 %) plus 4 % */
    assert_true(mean[1] < 0.0 && mean[0] < 0.0);
    assert_true(fabs(mean[1] / mean[0] - 1.0) < 0.10);
    assert_true(theta5[1] < 0.0 && fabs(theta5[1] / theta5[0] - 1.0) < 0.10);
    assert_true(phi_max[1] < 0.6); /* the core swings about the bottom, as in the analytic model */
}

/* The one name table: every function and mode reads back to itself, in either case; other words
 * and other models are refused with nothing changed. */
static void test_actuator_names_and_typed_setters(void **state)
{
    (void)state;
    for (int f = TN_GATE_I; f <= TN_GATE_III; f++) {
        TnGate g;
        char lower[8];
        snprintf(lower, sizeof lower, "%s", tn_gate_fn_name(f));
        for (char *c = lower; *c; c++)
            *c = (char)(*c - 'A' + 'a');
        assert_int_equal(tn_gate_fn_parse(tn_gate_fn_name(f), &g), 0);
        assert_int_equal(g, f);
        assert_int_equal(tn_gate_fn_parse(lower, &g), 0);
        assert_int_equal(g, f);
    }
    for (int m = TN_PORT_O; m <= TN_PORT_T; m++) {
        TnPort p;
        assert_int_equal(tn_port_mode_parse(tn_port_mode_name(m), &p), 0);
        assert_int_equal(p, m);
    }
    TnGate g;
    TnPort p;
    assert_int_equal(tn_gate_fn_parse("IV", &g), -1);
    assert_int_equal(tn_port_mode_parse("OS", &p), -1);
    assert_int_equal(tn_gate_parse("g3"), 2);
    assert_int_equal(tn_gate_parse("G5"), -1);
    assert_int_equal(tn_port_parse("P1"), 0);
    assert_int_equal(tn_port_parse("P"), -1);
    assert_string_equal(tn_gate_fn_name(0), "?");

    Sim sim;
    char err[256];
    must(sim_init(&sim, err, sizeof err), "init", err);
    must(sim_set_model(&sim, "analytic", err, sizeof err), "model analytic", err);
    assert_int_equal(sim_set_gate(&sim, 0, TN_GATE_III, err, sizeof err), -1);
    assert_non_null(strstr(err, "the analytic model has no gates or ports"));
    assert_false(sim_has_gates(&sim));
    must(sim_set_model(&sim, "tubes", err, sizeof err), "model tubes", err);
    assert_true(sim_has_gates(&sim));
    must(sim_set_gate(&sim, 1, TN_GATE_III, err, sizeof err), "gate", err);
    must(sim_set_port(&sim, 3, TN_PORT_T, err, sizeof err), "port", err);
    assert_int_equal(sim_set_gate(&sim, 4, TN_GATE_I, err, sizeof err), -1);
    TmSample s;
    sim_sample(&sim, &s);
    assert_int_equal((int)s.v[telemetry_find("g2")], TN_GATE_III);
    assert_int_equal((int)s.v[telemetry_find("p4m")], TN_PORT_T);
    sim_free(&sim);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_graph_rules),
        cmocka_unit_test(test_actuator_names_and_typed_setters),
        cmocka_unit_test(test_soak_core_stays_in_the_tubes),
        cmocka_unit_test(test_gate_I_stops_the_core),
        cmocka_unit_test(test_gate_II_passes_the_ring),
        cmocka_unit_test(test_gate_III_routes_into_and_out_of_the_spoke),
        cmocka_unit_test(test_gate_closing_waits_for_the_core),
        cmocka_unit_test(test_sensor_bits_rise_and_fall),
        cmocka_unit_test(test_imu_and_gravity_sensor),
        cmocka_unit_test(test_port_pressure_and_tank),
        cmocka_unit_test(test_impact_on_a_closed_gate_moves_the_shell),
        cmocka_unit_test(test_bad_commands_change_nothing),
        cmocka_unit_test(test_torque_drive_matches_analytic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

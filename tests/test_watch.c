/* Physics at the edges (issue 11, sections 1 and 3): every model stays valid at the edges of the
 * parameters `set` accepts, or the watchdog stops the run saying what happened; the energy budget
 * E(t) - E(0) - work + dissipated closes in every model.  Each test names its model. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cmd.h"
#include "sim.h"
#include "tubenet.h"
#include "tubes.h"
#include "watch.h"
#include "support.h"

/* Steps for `seconds`; returns the status of the first step that was not SIM_OK (err says why). */
static SimStatus run_for(Sim *sim, double seconds, char *err, size_t errsz)
{
    long n = lround(seconds / sim->cfg.dt);
    for (long i = 0; i < n; i++) {
        SimStatus st = sim_step(sim, err, errsz);
        if (st != SIM_OK)
            return st;
    }
    return SIM_OK;
}

/* The core's worst excursion off its centre line beyond the clearance, m, over `seconds`. */
static double worst_excursion(Sim *sim, double seconds, int *edges_seen)
{
    const TnGeom *g = tubes_geom(&sim->mc);
    double worst = 0.0;
    char err[512];
    *edges_seen = 0;
    long n = lround(seconds / sim->cfg.dt);
    for (long i = 0; i < n; i++) {
        if (sim_step(sim, err, sizeof err) != SIM_OK)
            fail_msg("t = %g s: %s", sim->t, err);
        TmSample s = sample(sim);
        double dev = tn_centreline_distance(g, s.v[TM_CORE_SX], s.v[TM_CORE_SY]) - g->c;
        worst = fmax(worst, fmax(dev, -tubes_wall_gap(&sim->mc)));
        *edges_seen |= 1 << ((int)s.v[TM_CORE_EDGE] - 1);
    }
    return worst;
}

/* ---- section 1: no silent nonsense ------------------------------------------------------ */

/* A 3 g core at rest at the default zeta: the explicit tube friction diverged below 4 g (the core
 * left the tube within 25 ms and the energy climbed to 80 J).  Now it rests. */
static void test_light_core_rests(void **state)
{
    (void)state;
    static const char *const masses[] = {"0.003", "0.001", NULL};
    for (int k = 0; masses[k]; k++) {
        Sim sim;
        start_model(&sim, "tubes", (const char *const[]){"mc", masses[k], NULL});
        double e0 = sample(&sim).v[TM_ENERGY];
        int edges;
        double worst = worst_excursion(&sim, 1.0, &edges);
        TmSample s = sample(&sim);
        print_message("mc %s kg at rest, zeta 0.8: core at most %.3f mm beyond the clearance, energy %.3g -> %.3g J, "
                      "theta_dot %.2e rad/s\n",
                      masses[k], 1e3 * worst, e0, s.v[TM_ENERGY], s.v[TM_THETA_DOT]);
        assert_true(worst < 0.5e-3);
        assert_true(s.v[TM_ENERGY] - e0 < 1e-3);
        assert_true(fabs(s.v[TM_THETA_DOT]) < 1e-3);
        sim_free(&sim);
    }
}

/* The arm rig's viscous torques: a 1 g core with Ic 1e-6 kg m^2 (an arm inertia of 1e-4 kg m^2,
 * below zeta dt) rests too. */
static void test_light_core_rests_in_the_arm_rig(void **state)
{
    (void)state;
    Sim sim;
    start_model(&sim, "arm", (const char *const[]){"mc", "0.001", "Ic", "1e-6", NULL});
    char err[512];
    must(sim_set_state(&sim, "gamma", 0.3, err, sizeof err), "state", err);
    SimStatus st = run_for(&sim, 2.0, err, sizeof err);
    TmSample s = sample(&sim);
    print_message("arm, mc 1 g, Ic 1e-6, gamma 0.3 at the start: status %d, gamma %.3g rad after 2 s (%s)\n", st,
                  s.v[TM_GAMMA], st == SIM_OK ? "" : err);
    assert_int_equal(st, SIM_OK);
    assert_true(fabs(s.v[TM_GAMMA]) < 0.3 && fabs(s.v[TM_GAMMA_DOT]) < 1.0);
    sim_free(&sim);
}

/* Fast cores: driven by P1 (injection) and P3 (suction) against closed G2 and G4, a 10 g core at
 * 1 MPa with zeta 0 reached 90 m/s, ran 34 mm off its centre line and passed the closed gates;
 * 0.1 kg at 1 MPa (5.5 mm) and 1 g at 100 kPa (0.3 m) went off too.  Sub-steps hold each: the core
 * goes no deeper into a wall than an impact at rc/4 per sub-step allows, and stays on A1 / A4,
 * the arcs between the closed gates. */
static void test_fast_cores_are_contained(void **state)
{
    (void)state;
    static const struct {
        const char *mc, *p, *zeta;
    } cases[] = {{"0.01", "1000000", "0"}, {"0.1", "1000000", "0"}, {"0.001", "100000", "0.8"}, {"0.001", "100000", "0"}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        Sim sim;
        start_model(&sim, "tubes",
              (const char *const[]){"mc", cases[k].mc, "zeta", cases[k].zeta, "p_supply", cases[k].p, "p_suction",
                                    "100000", NULL});
        port(&sim, "P1", "I");
        port(&sim, "P3", "S");
        gate(&sim, "G2", "I");
        gate(&sim, "G4", "I");
        int edges;
        double worst = worst_excursion(&sim, 1.0, &edges);
        print_message("mc %s kg, %s Pa, zeta %s: at most %.2f mm beyond the clearance, tubes seen 0x%02x\n",
                      cases[k].mc, cases[k].p, cases[k].zeta, 1e3 * worst, edges);
        assert_true(worst < 3e-3);
        assert_int_equal(edges & ~0x9, 0); /* A1 and A4 only: no closed gate passed */
        sim_free(&sim);
    }
}

/* A core too light for its push to be held even at 64 sub-steps: the run stops, saying why. */
static void test_uncontainable_core_is_refused(void **state)
{
    (void)state;
    Sim sim;
    start_model(&sim, "tubes", (const char *const[]){"mc", "0.001", "zeta", "0", "p_supply", "1000000", NULL});
    port(&sim, "P1", "I");
    char err[512];
    SimStatus st = run_for(&sim, 0.2, err, sizeof err);
    print_message("1 g at 1 MPa, zeta 0: status %d: %s\n", st, err);
    assert_int_equal(st, SIM_INVALID);
    assert_non_null(strstr(err, "t = "));
    assert_non_null(strstr(err, "sub-steps"));
    assert_true(sim.watch.stopped);
    sim_free(&sim);
}

/* Extreme mass ratios: a 1000 kg core in a 3 kg shell made the ball jitter at +-0.6-0.9 rad/s; mc
 * 100 with Ms 0.01 sank the shell 13 mm into the floor.  Both rest now; 1000 kg in 0.01 kg cannot
 * be held and is refused. */
static void test_extreme_mass_ratios(void **state)
{
    (void)state;
    static const char *const ratio[][2] = {{"1000", "3"}, {"100", "0.01"}, {"300", "1"}, {"0.001", "1000"}};
    for (size_t k = 0; k < sizeof ratio / sizeof ratio[0]; k++) {
        Sim sim;
        start_model(&sim, "tubes", (const char *const[]){"mc", ratio[k][0], "Ms", ratio[k][1], NULL});
        char err[512];
        double w = 0.0, sink = 0.0;
        for (int i = 0; i < 2500; i++) {
            must(sim_step(&sim, err, sizeof err) != SIM_OK, "step", err);
            TmSample s = sample(&sim);
            w = fmax(w, fabs(s.v[TM_THETA_DOT]));
            sink = fmax(sink, sim.robot.R - s.v[TM_Y]);
        }
        print_message("mc %s kg in Ms %s kg at rest, 2.5 s: |theta_dot| up to %.2e rad/s, sink %.3f mm\n",
                      ratio[k][0], ratio[k][1], w, 1e3 * sink);
        assert_true(w < 1e-3);
        assert_true(sink < 0.1e-3);
        sim_free(&sim);
    }
    Sim sim;
    start_model(&sim, "tubes", (const char *const[]){"mc", "1000", "Ms", "0.01", NULL});
    char err[512];
    assert_int_equal(sim_step(&sim, err, sizeof err), SIM_INVALID);
    print_message("mc 1000 kg in Ms 0.01 kg: %s\n", err);
    assert_non_null(strstr(err, "liner"));
    sim_free(&sim);
}

/* The watchdog: a core put out of its tube stops the run at once, saying where. */
static void test_watchdog_core_off_its_tube(void **state)
{
    (void)state;
    Sim sim;
    start_model(&sim, "tubes", NULL);
    char err[512];
    /* 3 cm beyond the outer wall, between the shell and the liner's working range */
    must(tubes_place_core(&sim.mc, 0.0, -(sim.robot.r + 0.035), 0.0, 0.0, err, sizeof err), "place", err);
    assert_int_equal(sim_step(&sim, err, sizeof err), SIM_INVALID);
    print_message("core placed outside its tube: %s\n", err);
    assert_non_null(strstr(err, "t = 0.001 s: the core left its tube"));
    sim_free(&sim);
}

/* The watchdog: the shell deep in the floor, and every column finite. */
static void test_watchdog_floor_and_finite(void **state)
{
    (void)state;
    Sim sim;
    start_model(&sim, "arm", NULL);
    char err[512];
    TmSample s = sample(&sim);
    assert_int_equal(watch_judge(&sim.watch, &sim.mc, &s, err, sizeof err), 0);
    s.v[TM_Y] = sim.robot.R - 0.9 * WATCH_FLOOR_TOL;
    assert_int_equal(watch_judge(&sim.watch, &sim.mc, &s, err, sizeof err), 0);
    s.v[TM_Y] = sim.robot.R - 1.1 * WATCH_FLOOR_TOL;
    assert_int_equal(watch_judge(&sim.watch, &sim.mc, &s, err, sizeof err), -1);
    print_message("%s\n", err);
    assert_non_null(strstr(err, "deep in the floor"));
    s = sample(&sim);
    s.v[TM_FN] = NAN;
    assert_int_equal(watch_judge(&sim.watch, &sim.mc, &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "fn is no longer finite"));
    sim_free(&sim);

    start_model(&sim, "analytic", NULL);
    sim.q[PL_THETA_DOT] = INFINITY;
    assert_int_equal(sim_step(&sim, err, sizeof err), SIM_INVALID);
    print_message("%s\n", err);
    assert_non_null(strstr(err, "no longer finite"));
    sim_free(&sim);
}

/* The watchdog: energy that appears with no work put in (here: the state changed behind the
 * model's back) stops the run; the same change made with `state` does not. */
static void test_watchdog_energy_rising(void **state)
{
    (void)state;
    static const char *const models[] = {"analytic", "arm", "tubes"};
    for (int k = 0; k < 3; k++) {
        Sim sim;
        start_model(&sim, models[k], (const char *const[]){"zeta", "0", NULL});
        char err[512];
        assert_int_equal(run_for(&sim, 0.1, err, sizeof err), SIM_OK);
        must(sim_set_state(&sim, "theta_dot", 2.0, err, sizeof err), "state", err);
        assert_int_equal(run_for(&sim, 0.5, err, sizeof err), SIM_OK);
        /* 1 rad/s more, unannounced: about 0.8 J for the analytic model */
        sim.q[PL_THETA_DOT] += 1.0;
        if (sim.model->sync_state)
            must(sim.model->sync_state(&sim.mc, err, sizeof err), "sync", err);
        SimStatus st = run_for(&sim, 0.1, err, sizeof err);
        print_message("%s: %s\n", models[k], err);
        assert_int_equal(st, SIM_INVALID);
        assert_non_null(strstr(err, "the energy rose by"));
        sim_free(&sim);
    }
}


/* ---- section 3: the energy budget -------------------------------------------------------- */

/* E - E0 - work + dissipated after `seconds` of sim, and its worst magnitude on the way (every 10 ms). */
static double residual(Sim *sim, double seconds, double *worst)
{
    char err[512];
    TmSample s = sample(sim);
    double e0 = s.v[TM_ENERGY], res = 0.0;
    *worst = 0.0;
    long n = lround(seconds / sim->cfg.dt), every = lround(0.01 / sim->cfg.dt);
    for (long i = 1; i <= n; i++) {
        if (sim_step(sim, err, sizeof err) != SIM_OK)
            fail_msg("t = %g s: %s", sim->t, err);
        if (i % every == 0) {
            s = sample(sim);
            res = s.v[TM_ENERGY] - e0 - s.v[TM_WORK] + s.v[TM_DISSIPATED];
            *worst = fmax(*worst, fabs(res));
        }
    }
    return res;
}

/* With every friction off (zeta, the liner's Coulomb friction and damping, no impacts) the tube
 * model dissipates nothing and the residual is its only loss: first order in dt. */
static void test_budget_without_friction_shrinks_with_dt(void **state)
{
    (void)state;
    static const char *const dts[] = {"2e-3", "1e-3", "5e-4", "2.5e-4"};
    double prev = INFINITY;
    for (int k = 0; k < 4; k++) {
        Sim sim;
        start_model(&sim, "tubes",
              (const char *const[]){"zeta", "0", "mu_core", "0", "liner_damping", "0", "dt", dts[k], NULL});
        char err[512];
        must(sim_set_state(&sim, "gamma_dot", 3.0, err, sizeof err), "state", err);
        double worst, res = residual(&sim, 10.0, &worst);
        TmSample s = sample(&sim);
        print_message("tubes, no friction, core swinging, dt %s: work %.2e J, dissipated %.2e J, residual %.2e J "
                      "(worst %.2e J) over 10 s\n",
                      dts[k], s.v[TM_WORK], s.v[TM_DISSIPATED], res, worst);
        assert_true(fabs(s.v[TM_WORK]) < 1e-12 && fabs(s.v[TM_DISSIPATED]) < 1e-6);
        assert_true(worst < 4e-3);
        assert_true(worst < 0.75 * prev);
        prev = worst;
        sim_free(&sim);
    }
}

/* Fig 4.8 (1 N m for 1 s, zeta 0.8) in every model: the drive's work all ends up dissipated,
 * the residual a few parts in 1e4 of it at most; and the tube model's air: the circulate gait at 8 kPa. */
static void test_budget_closes_in_every_model(void **state)
{
    (void)state;
    static const char *const models[] = {"analytic", "arm", "tubes"};
    for (int k = 0; k < 3; k++) {
        Sim sim;
        start_model(&sim, models[k], NULL);
        sim.drive = (Drive){.kind = DRIVE_PULSE, .value = 1.0, .t_on = 0.0, .t_off = 1.0};
        double worst, res = residual(&sim, 10.0, &worst);
        TmSample s = sample(&sim);
        print_message("%s, Fig 4.8: work %.4f J, dissipated %.4f J, residual %.2e J (worst %.2e J)\n", models[k],
                      s.v[TM_WORK], s.v[TM_DISSIPATED], res, worst);
        assert_true(s.v[TM_WORK] > 0.4 && s.v[TM_DISSIPATED] > 0.4);
        assert_true(worst < 1e-3 * s.v[TM_WORK]);
        sim_free(&sim);
    }
    Sim sim;
    start_model(&sim, "tubes", (const char *const[]){"p_supply", "8000", "p_suction", "8000", NULL});
    CmdCtx ctx = {.sim = &sim};
    char *argv[2] = {"gait", "circulate"};
    assert_int_equal(cmd_dispatch(&ctx, 2, argv), CMD_OK);
    double worst, res = residual(&sim, 10.0, &worst);
    TmSample s = sample(&sim);
    double d[TUBES_DISS_N];
    assert_int_equal(tubes_dissipation(&sim.mc, d), 0);
    print_message("tubes, circulate at 8 kPa: work %.2f J, dissipated %.2f J (zeta %.2f, liner %.2f, crr %.2f, contacts %.2f), "
                  "residual %.3f J\n",
                  s.v[TM_WORK], s.v[TM_DISSIPATED], d[TUBES_DISS_ZETA], d[TUBES_DISS_LINER], d[TUBES_DISS_CRR],
                  d[TUBES_DISS_CONTACTS], res);
    assert_true(s.v[TM_WORK] > 100.0);
    assert_true(worst < 0.005 * s.v[TM_WORK]);
    assert_true(fabs(d[0] + d[1] + d[2] + d[3] - s.v[TM_DISSIPATED]) < 1e-9 * s.v[TM_WORK]);
    sim_free(&sim);
}

/* The ball-liner Coulomb friction stays on with zeta 0: a core sent round the ring loses most of
 * its energy to it in 10 s; the column says so, and mu_core 0 (with liner_damping 0) turns the
 * liner's losses off. */
static void test_liner_friction_is_counted(void **state)
{
    (void)state;
    for (int k = 0; k < 2; k++) {
        Sim sim;
        start_model(&sim, "tubes",
              (const char *const[]){"zeta", "0", "mu_core", k ? "0" : "0.3", "liner_damping", k ? "0" : "0.3", NULL});
        char err[512];
        must(sim_set_state(&sim, "gamma_dot", 12.0, err, sizeof err), "state", err);
        double e0 = sample(&sim).v[TM_ENERGY], worst, res = residual(&sim, 10.0, &worst);
        TmSample s = sample(&sim);
        double d[TUBES_DISS_N];
        tubes_dissipation(&sim.mc, d);
        print_message("zeta 0, mu_core and liner_damping %s, core sent round at 12 rad/s: energy %.3f -> %.3f J, dissipated %.3f J "
                      "(liner %.3f, contacts %.3f), residual %.3f J\n",
                      k ? "0" : "0.3", e0, s.v[TM_ENERGY], s.v[TM_DISSIPATED], d[TUBES_DISS_LINER],
                      d[TUBES_DISS_CONTACTS], res);
        if (k == 0)
            assert_true(d[TUBES_DISS_LINER] > 3.0);
        else
            assert_true(d[TUBES_DISS_LINER] == 0.0);
        assert_true(worst < 0.15);
        sim_free(&sim);
    }
}

/* ---- section 6: settings in any order ------------------------------------------------------ */

/* `set R 0.3` before `set r 0.26` was refused ("r + rc = 0.3385 m must be below R = 0.3 m"),
 * although the pair is valid.  Now the value is kept, the step, `model` and `state` refuse while
 * the robot is inconsistent, and the pair, in either order, runs; in every model. */
static void test_settings_in_any_order(void **state)
{
    (void)state;
    static const char *const models[] = {"analytic", "arm", "tubes"};
    for (int k = 0; k < 3; k++) {
        for (int order = 0; order < 2; order++) {
            Sim sim;
            start_model(&sim, models[k], NULL);
            char err[512];
            const char *first = order ? "r" : "R", *second = order ? "R" : "r";
            const char *v1 = order ? "0.26" : "0.3", *v2 = order ? "0.3" : "0.26";
            must(sim_set(&sim, first, v1, err, sizeof err), first, err);
            if (order == 0) {
                /* R 0.3 with r 0.317: kept, refused where it is used */
                assert_true(sim.robot_pending);
                assert_true(sim.robot.R == 0.3);
                assert_int_equal(sim_step(&sim, err, sizeof err), SIM_ERROR);
                assert_non_null(strstr(err, "the robot is not consistent: the tube does not fit in the shell: r + rc = 0.3385 m must be below R = 0.3 m"));
                assert_int_equal(sim_set_state(&sim, "theta_dot", 1.0, err, sizeof err), -1);
                assert_non_null(strstr(err, "state: the robot is not consistent"));
                assert_int_equal(sim_set_model(&sim, k == 0 ? "arm" : "analytic", err, sizeof err), -1);
                assert_non_null(strstr(err, "model: the robot is not consistent"));
                assert_true(sim.t == 0.0);
            }
            must(sim_set(&sim, second, v2, err, sizeof err), second, err);
            assert_false(sim.robot_pending);
            assert_int_equal(run_for(&sim, 0.2, err, sizeof err), SIM_OK);
            TmSample s = sample(&sim);
            assert_true(sim.robot.R == 0.3 && sim.robot.r == 0.26);
            assert_true(fabs(s.v[TM_Y] - 0.3) < 1e-4); /* the shell rides at the new R */
            sim_free(&sim);
        }
    }
    /* a tube-model limit (r + rc + clearance + 0.5 mm < R) in the same way */
    Sim sim;
    start_model(&sim, "tubes", (const char *const[]){"clearance", "0.004", NULL});
    char err[512];
    must(sim_set(&sim, "R", "0.342", err, sizeof err), "R", err);
    assert_true(sim.robot_pending);
    assert_int_equal(sim_step(&sim, err, sizeof err), SIM_ERROR);
    print_message("tubes, clearance 4 mm then R 0.342: %s\n", err);
    assert_non_null(strstr(err, "r + rc + clearance = 0.3425 m must be below R = 0.342 m"));
    must(sim_set(&sim, "clearance", "0.002", err, sizeof err), "clearance", err);
    assert_false(sim.robot_pending);
    assert_int_equal(run_for(&sim, 0.1, err, sizeof err), SIM_OK);
    /* reset keeps the kept value and still refuses; a consistent set ends it */
    must(sim_set(&sim, "r", "0.33", err, sizeof err), "r", err);
    must(sim_reset(&sim, err, sizeof err), "reset", err);
    assert_true(sim.robot_pending && sim.robot.r == 0.33);
    assert_int_equal(sim_step(&sim, err, sizeof err), SIM_ERROR);
    must(sim_set(&sim, "r", "0.3", err, sizeof err), "r", err);
    assert_int_equal(run_for(&sim, 0.1, err, sizeof err), SIM_OK);
    sim_free(&sim);
}

/* `set R 0.3 r 0.26` (issue 11.6, the grouped form): the pairs go in together, the robot is
 * checked and the scene built once; a bad pair (or a lone name, or a name twice) changes nothing,
 * and the message names the pair.  One at a time still keeps an inconsistent robot pending. */
static void test_grouped_settings(void **state)
{
    (void)state;
    static const char *const models[] = {"analytic", "arm", "tubes"};
    for (int k = 0; k < 3; k++) {
        Sim sim;
        start_model(&sim, models[k], NULL);
        CmdCtx ctx = {.sim = &sim};
        unsigned long gen = sim.model_gen;
        assert_int_equal(dispatch_line(&ctx, "set R 0.3 r 0.26 dt 0.0005"), CMD_OK);
        assert_false(sim.robot_pending);
        assert_true(sim.robot.R == 0.3 && sim.robot.r == 0.26 && sim.cfg.dt == 0.0005);
        if (k > 0) /* a Box2D scene: built once for the group */
            assert_true(sim.model_gen == gen + 1);
        char err[512];
        assert_int_equal(run_for(&sim, 0.2, err, sizeof err), SIM_OK);
        assert_true(fabs(sample(&sim).v[TM_Y] - 0.3) < 1e-4);

        /* bad pairs: nothing changes, the message names the pair */
        Robot before = sim.robot;
        SimConfig cfg = sim.cfg;
        gen = sim.model_gen;
        static const struct { const char *line, *msg; } bad[] = {
            {"set R 0.4 r abc", "set: pair 2 of 2 (r abc): r: 'abc' is not a number; nothing was set"},
            {"set mc 0.2 dt 0.001 zeta -1", "set: pair 3 of 3 (zeta -1): zeta = -1 is outside its range"},
            {"set dt 0.001 Rx 0.4", "set: pair 2 of 2 (Rx 0.4): unknown parameter 'Rx'"},
            {"set R 0.4 R 0.5", "set: pair 2 of 2 (R 0.5): R is given twice"},
            {"set R 0.4 r", "set: 'r' has no value"},
        };
        for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
            assert_int_equal(dispatch_line(&ctx, bad[i].line), CMD_BAD_INPUT);
            if (!strstr(ctx.err, bad[i].msg))
                fail_msg("%s: '%s', wanted '%s'", bad[i].line, ctx.err, bad[i].msg);
            assert_memory_equal(&sim.robot, &before, sizeof before);
            assert_memory_equal(&sim.cfg, &cfg, sizeof cfg);
            assert_true(sim.model_gen == gen && !sim.robot_pending);
        }
        /* a group that leaves the robot inconsistent is kept pending, as one set is */
        assert_int_equal(dispatch_line(&ctx, "set R 0.25 Ms 3"), CMD_OK);
        assert_true(sim.robot_pending && sim.robot.R == 0.25 && sim.robot.Ms == 3.0);
        assert_int_equal(sim_step(&sim, err, sizeof err), SIM_ERROR);
        assert_int_equal(dispatch_line(&ctx, "set r 0.2"), CMD_OK);
        assert_false(sim.robot_pending);
        assert_int_equal(run_for(&sim, 0.1, err, sizeof err), SIM_OK);
        sim_free(&sim);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_light_core_rests),
        cmocka_unit_test(test_light_core_rests_in_the_arm_rig),
        cmocka_unit_test(test_fast_cores_are_contained),
        cmocka_unit_test(test_uncontainable_core_is_refused),
        cmocka_unit_test(test_extreme_mass_ratios),
        cmocka_unit_test(test_watchdog_core_off_its_tube),
        cmocka_unit_test(test_watchdog_floor_and_finite),
        cmocka_unit_test(test_watchdog_energy_rising),
        cmocka_unit_test(test_budget_without_friction_shrinks_with_dt),
        cmocka_unit_test(test_budget_closes_in_every_model),
        cmocka_unit_test(test_liner_friction_is_counted),
        cmocka_unit_test(test_settings_in_any_order),
        cmocka_unit_test(test_grouped_settings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

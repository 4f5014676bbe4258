/* The gait engine (src/gait.c, docs/gaits.md) on the tube model: every gait survives being
 * interrupted at any of its states; reverse mirrors forward; the closed loop keeps working where
 * the timed gait stalls or reverses when the robot's parameters change by 30 %; a push too weak
 * for the gait makes it repeat its cycle and then give up with a message. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "gaits.h"
#include "sim.h"
#include "tubes.h"
#include "support.h"

static void start(Sim *sim, const char *param, const char *value)
{
    start_model(sim, "tubes", (const char *const[]){param, value, NULL});
}

static void gait(Sim *sim, const char *name)
{
    char err[256];
    GaitOptions opt = {0};
    must(gaits_start(sim, name, &opt, err, sizeof err), "gait", err);
}

/* Mean theta_dot over `seconds` after `spinup` seconds of gait NAME. */
static double mean_rate(const char *param, const char *value, const char *name, double spinup, double seconds,
                        double *min_rate)
{
    Sim sim;
    start(&sim, param, value);
    gait(&sim, name);
    run(&sim, spinup);
    char err[256];
    double sum = 0.0, mn = INFINITY;
    long n = lround(seconds / sim.cfg.dt);
    for (long i = 0; i < n; i++) {
        if (sim_step(&sim, err, sizeof err) != SIM_OK)
            fail_msg("step: %s", err);
        sum += sim.q[PL_THETA_DOT];
        mn = fmin(mn, sim.q[PL_THETA_DOT]);
    }
    sim_free(&sim);
    if (min_rate)
        *min_rate = mn;
    return sum / (double)n;
}

static void test_every_gait_survives_interruption_at_every_state(void **state)
{
    (void)state;
    static const char *const gaits[] = {"forward", "reverse", "forward-timed", "circulate", "jump", NULL};
    static const char *const by[] = {"stop", "reverse", "forward", "circulate"};
    int interrupted = 0;
    for (int g = 0; gaits[g]; g++) {
        const GaitDef *d = gait_find(gaits[g]);
        assert_non_null(d);
        for (int k = 0; k < d->nstates; k++) {
            Sim sim;
            start(&sim, NULL, NULL);
            gait(&sim, gaits[g]);
            TmSample s;
            bool reached = false;
            for (int i = 0; i < 800 && !reached; i++) { /* up to 8 s */
                run(&sim, 0.01);
                s = sample(&sim);
                reached = lround(s.v[TM_GAIT_STEP]) == k + 1 && lround(s.v[TM_GAIT]) == (int)(d - gait_defs) + 1;
            }
            if (!reached) { /* a state only a delayed step reaches (the repeat) */
                sim_free(&sim);
                continue;
            }
            run(&sim, 0.013 * (k % 3)); /* somewhere inside the state */
            const char *next = by[(g + k) % 4];
            gait(&sim, next);
            run(&sim, 2.0);
            s = sample(&sim);
            double gap = tubes_wall_gap(&sim.mc);
            if (!(gap > -2.5e-3))
                fail_msg("%s interrupted at state %d by %s: the core is %g m into a wall", gaits[g], k + 1, next, -gap);
            assert_true(isfinite(s.v[TM_THETA_DOT]) && fabs(s.v[TM_THETA_DOT]) < 10.0);
            assert_true(s.v[TM_Y] < sim.robot.R + 0.01);
            gait(&sim, "stop");
            run(&sim, 1.0);
            assert_true(tubes_wall_gap(&sim.mc) > -2.5e-3);
            sim_free(&sim);
            interrupted++;
        }
    }
    assert_true(interrupted >= 20);
}

static void test_reverse_mirrors_forward(void **state)
{
    (void)state;
    double f = mean_rate(NULL, NULL, "forward", 6.0, 3.0, NULL);
    double r = mean_rate(NULL, NULL, "reverse", 6.0, 3.0, NULL);
    assert_true(f > 2.3);
    if (fabs(f + r) > 0.01 * f)
        fail_msg("forward %g rad/s, reverse %g rad/s: not mirrored", f, r);
}

/* Closed loop against open loop when the robot is not the one the timed gait was tuned on. */
static void test_closed_loop_robust_where_timed_fails(void **state)
{
    (void)state;
    static const char *const cases[][2] = {{"p_supply", "4200"}, {"p_supply", "7800"}, {"zeta", "0.56"},
                                           {"zeta", "1.04"},     {"mc", "1.3"},        {"mc", "0.7"}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double fmin_ = 0, tmin = 0;
        double f = mean_rate(cases[i][0], cases[i][1], "forward", 6.0, 4.0, &fmin_);
        double t = mean_rate(cases[i][0], cases[i][1], "forward-timed", 6.0, 4.0, &tmin);
        /* closed loop: rolls on steadily; timed: stalls (mean < 1 rad/s) or rolls backwards at times */
        if (!(f > 1.9 && fmin_ > 1.8))
            fail_msg("%s = %s: closed loop mean %g, min %g rad/s", cases[i][0], cases[i][1], f, fmin_);
        if (!(t < 1.0 || tmin < 0.0))
            fail_msg("%s = %s: the timed gait still works (mean %g, min %g)", cases[i][0], cases[i][1], t, tmin);
    }
    /* and on the robot it was tuned on, the timed gait works as well as the closed loop */
    double t0 = mean_rate(NULL, NULL, "forward-timed", 6.0, 4.0, NULL);
    assert_true(t0 > 2.4);
}

static void test_weak_push_repeats_then_gives_up(void **state)
{
    (void)state;
    Sim sim;
    start(&sim, "p_supply", "1000"); /* 1500 Pa rolls now, at 0.6 rad/s (the held port: held_rate_grid) */
    must(sim_set(&sim, "p_suction", "1000", (char[256]){0}, 256), "set", "");
    gait(&sim, "forward");
    bool repeated = false;
    GaitStatus st;
    for (int i = 0; i < 400; i++) {
        run(&sim, 0.1);
        gaits_status(&sim, &st);
        if (st.retries > 0)
            repeated = true;
        if (strstr(st.last, "gave up"))
            break;
    }
    assert_true(repeated);
    assert_non_null(strstr(st.last, "gave up"));
    sim_free(&sim);
}

/* Forward or reverse at push level p (p_supply = p_suction, Pa; 0: the default) trimmed to `speed`
 * (0: none): the mean signed rate over `window` s after `spinup` s, in the gait's direction, its
 * smallest value, and whether a step timed out in the window (a retry). */
typedef struct Held {
    double mean, min;
    bool retried;
} Held;

static Held held_rate(const char *name, double p, double speed, double spinup, double window)
{
    Sim sim;
    char err[256], buf[32];
    must(sim_init(&sim, err, sizeof err), "sim_init", err);
    if (p > 0.0) {
        snprintf(buf, sizeof buf, "%g", p);
        must(sim_set(&sim, "p_supply", buf, err, sizeof err), "set", err);
        must(sim_set(&sim, "p_suction", buf, err, sizeof err), "set", err);
    }
    must(sim_set_model(&sim, "tubes", err, sizeof err), "model tubes", err);
    GaitOptions opt = {.speed = speed};
    must(gaits_start(&sim, name, &opt, err, sizeof err), "gait", err);
    run(&sim, spinup);
    double sign = strcmp(name, "reverse") == 0 ? -1.0 : 1.0, sum = 0.0;
    Held h = {.min = INFINITY};
    long n = lround(window / sim.cfg.dt);
    for (long i = 0; i < n; i++) {
        if (sim_step(&sim, err, sizeof err) != SIM_OK)
            fail_msg("step: %s", err);
        double w = sign * sim.q[PL_THETA_DOT];
        sum += w;
        h.min = fmin(h.min, w);
        GaitStatus st;
        gaits_status(&sim, &st);
        h.retried |= st.retries > 0 || !st.def;
    }
    h.mean = sum / (double)n;
    sim_free(&sim);
    return h;
}

/* Issue 13 s5: `speed S` holds from 0.2 rad/s up to what the push gives, without a step timing out
 * (before: 0.42 rad/s repeated the cycle, stalled and rolled back, mean -0.12 rad/s; 0.2: -0.03). */
static void test_held_rate_grid(void **state)
{
    (void)state;
    static const double speeds[] = {0.2, 0.3, 0.42, 0.6, 1.0, 1.5, 2.0, 2.4};
    for (size_t i = 0; i < sizeof speeds / sizeof speeds[0]; i++) {
        for (int k = 0; k < 2; k++) {
            const char *name = k ? "reverse" : "forward";
            if (k && i % 3 != 2) /* reverse mirrors forward: a third of the grid */
                continue;
            Held h = held_rate(name, 0.0, speeds[i], 15.0, 10.0);
            if (!(fabs(h.mean - speeds[i]) < 0.05 * speeds[i] && h.min > 0.3 * speeds[i] && !h.retried))
                fail_msg("%s speed %g: mean %g, min %g rad/s%s", name, speeds[i], h.mean, h.min,
                         h.retried ? ", a step timed out" : "");
        }
    }
}

/* Issue 13 s5: more push never makes forward or reverse slower (before: 3.32 rad/s at 8 kPa, 0.45 at
 * 16 kPa, -0.15 at 20 kPa: the push carried the core over the top), and the ball never rolls back. */
static void test_more_push_never_slower(void **state)
{
    (void)state;
    static const double push[] = {4000, 6000, 8000, 10000, 12000, 16000, 20000, 30000};
    for (int k = 0; k < 2; k++) {
        const char *name = k ? "reverse" : "forward";
        double last = 0.0;
        for (size_t i = 0; i < sizeof push / sizeof push[0]; i++) {
            Held h = held_rate(name, push[i], 0.0, 6.0, 5.0);
            if (!(h.mean > last - 0.005 * last && h.min > 0.9 * h.mean && !h.retried))
                fail_msg("%s at %g Pa: mean %g rad/s (at the push before %g), min %g%s", name, push[i], h.mean, last,
                         h.min, h.retried ? ", a step timed out" : "");
            last = fmax(last, h.mean);
        }
        assert_true(last > 3.3); /* the most the core's weight gives: 3.32 at 8 kPa, 3.34 at 20 */
    }
}

/* Jump with the default robot and a stated push (10 kPa): the shell's lowest point leaves the floor
 * by millimetres, the IMU's estimate agrees with the true height, and the core stays in its tube
 * through the throw and the landing. */
static void test_jump_lifts_the_shell(void **state)
{
    (void)state;
    Sim sim;
    char err[256];
    start(&sim, "p_supply", "10000");
    must(sim_set(&sim, "p_suction", "10000", err, sizeof err), "set", err);
    gait(&sim, "jump");
    double hmax = 0.0, gap = INFINITY;
    for (int i = 0; i < 12000; i++) {
        if (sim_step(&sim, err, sizeof err) != SIM_OK)
            fail_msg("step: %s", err);
        TmSample smp;
        smp = sample(&sim);
        hmax = fmax(hmax, smp.v[TM_Y] - sim.robot.R);
        gap = fmin(gap, tubes_wall_gap(&sim.mc));
    }
    GaitStatus st;
    gaits_status(&sim, &st);
    if (!(hmax > 4e-3 && hmax < 5.6e-3)) /* measured 4.8 mm */
        fail_msg("jump at 10 kPa: the shell rose %g m (%s)", hmax, st.last);
    if (!(fabs(st.jump_h - hmax) < 0.25 * hmax))
        fail_msg("the IMU's estimate %g m against the true %g m", st.jump_h, hmax);
    assert_true(gap > -2.5e-3);
    assert_null(st.def); /* landed and at rest */
    sim_free(&sim);
}

static void test_bad_gait_commands_change_nothing(void **state)
{
    (void)state;
    Sim sim;
    char err[256];
    must(sim_init(&sim, err, sizeof err), "sim_init", err);
    must(sim_set_model(&sim, "analytic", err, sizeof err), "model analytic", err);
    GaitOptions opt = {0};
    assert_int_equal(gaits_start(&sim, "forward", &opt, err, sizeof err), -1); /* analytic model */
    assert_non_null(strstr(err, "model tubes"));
    must(sim_set_model(&sim, "tubes", err, sizeof err), "model", err);
    assert_int_equal(gaits_start(&sim, "sideways", &opt, err, sizeof err), -1);
    assert_non_null(strstr(err, "forward"));
    GaitStatus st;
    gaits_status(&sim, &st);
    assert_null(st.def);
    char buf[8192];
    must(gait_explain("forward", buf, sizeof buf, err, sizeof err), "explain", err);
    assert_non_null(strstr(buf, "Step 5"));
    assert_non_null(strstr(buf, "Table 2.2"));
    sim_free(&sim);
}

/* The jump two-way (docs/gaits.md "Two-way against one-way"): the shell rises 4.90 mm above where it
 * rested at 3 s (two-way it rests 0.31 mm above R just before the throw and 0.45 mm after), the
 * IMU's dead reckoning follows it (4.59 mm at the top) but ended at +0.11 mm, never read the
 * landing, the landing state timed out after 2 s and the gait said "done" with no height.  Now the
 * IMU's reading of the floor's support ends it: the height is reported within 25 % of the true
 * rise, and the flight time within 0.1 s of the one-way 0.060 s. */
static void test_jump_two_way_lands(void **state)
{
    (void)state;
    Sim sim;
    char err[256];
    start_model(&sim, "tubes", (const char *const[]){"coupling", "two-way", "p_supply", "10000", "p_suction", "10000", NULL});
    gait(&sim, "jump");
    double hmax = 0.0, y0 = NAN;
    for (int i = 0; i < 12000; i++) {
        if (sim_step(&sim, err, sizeof err) != SIM_OK)
            fail_msg("step: %s", err);
        TmSample smp = sample(&sim);
        if (i == 3000) /* at rest before the throw (4.01 s) */
            y0 = smp.v[TM_Y];
        hmax = fmax(hmax, smp.v[TM_Y] - y0);
    }
    GaitStatus st;
    gaits_status(&sim, &st);
    print_message("two-way jump at 10 kPa: the shell rose %.2f mm; the IMU says %.2f mm, %.3f s off the floor (%s)\n",
                  1e3 * hmax, 1e3 * st.jump_h, st.jump_t, st.last);
    assert_true(hmax > 4e-3);
    assert_true(fabs(st.jump_h - hmax) < 0.25 * hmax);
    assert_true(st.jump_t > 0.0 && st.jump_t < 0.16);
    assert_null(st.def);
    sim_free(&sim);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_gait_commands_change_nothing),
        cmocka_unit_test(test_reverse_mirrors_forward),
        cmocka_unit_test(test_closed_loop_robust_where_timed_fails),
        cmocka_unit_test(test_weak_push_repeats_then_gives_up),
        cmocka_unit_test(test_held_rate_grid),
        cmocka_unit_test(test_more_push_never_slower),
        cmocka_unit_test(test_jump_lifts_the_shell),
        cmocka_unit_test(test_jump_two_way_lands),
        cmocka_unit_test(test_every_gait_survives_interruption_at_every_state),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* The shadow model (shadow.h): its columns equal the shadow's model run alone with the same drive;
 * the prescribed-angle feed reproduces a model from its core's motion alone, to fourth order in
 * dt; beside the tube model it tracks the ball within a stated gap; it follows reset, state, set
 * and model changes; and off, its columns read 0. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "cmd.h"
#include "script.h"
#include "shadow.h"
#include "sim.h"

#define N_SAMPLES 301 /* every 10 ms over 3 s */

typedef struct Trace {
    double theta[N_SAMPLES], theta_dot[N_SAMPLES], x[N_SAMPLES], y[N_SAMPLES];
} Trace;

static void sim_start(Sim *sim, const char *model, double zeta)
{
    char err[512];
    assert_int_equal(sim_init(sim, err, sizeof err), 0);
    assert_int_equal(sim_set(sim, "zeta", zeta == 0.0 ? "0" : "0.8", err, sizeof err), 0);
    if (sim_set_model(sim, model, err, sizeof err) != 0)
        fail_msg("model %s: %s", model, err);
}

/* smooth: a torque step sum (evaluated at the integrator's stage times); else the Fig 4.4 drive,
 * 1 N m for 1 s. */
static void drive_start(Sim *sim, bool smooth)
{
    if (!smooth) {
        sim->drive = (Drive){.kind = DRIVE_PULSE, .value = 1.0, .t_on = 0.0, .t_off = 1.0};
        return;
    }
    sim->drive = (Drive){.kind = DRIVE_STEPS, .nsteps = 2};
    sim->drive.steps[0] = (DriveStep){.t0 = 0.0, .h0 = 0.0, .t1 = 0.5, .h1 = 3.0};
    sim->drive.steps[1] = (DriveStep){.t0 = 1.0, .h0 = 0.0, .t1 = 1.5, .h1 = -3.0};
}

/* One macro command, as a macro line would run it. */
static void command(Sim *sim, const char *line)
{
    CmdCtx ctx = {.sim = sim, .max_run_s = 1e5};
    char copy[256], *argv[16], err[256];
    snprintf(copy, sizeof copy, "%s", line);
    int argc = script_split(copy, argv, 16, err, sizeof err);
    assert_true(argc > 0);
    if (cmd_dispatch(&ctx, argc, argv) != CMD_OK)
        fail_msg("%s: %s", line, ctx.err);
}

/* Runs 3 s, sampling the model's own columns (own) and the shadow's (ref). */
static void trace(Sim *sim, Trace *own, Trace *ref)
{
    char err[512];
    for (int i = 0; i < N_SAMPLES; i++) {
        if (i > 0 && sim_run(sim, 0.01, err, sizeof err) != SIM_OK)
            fail_msg("run: %s", err);
        TmSample s;
        sim_sample(sim, &s);
        if (own) {
            own->theta[i] = s.v[TM_THETA];
            own->theta_dot[i] = s.v[TM_THETA_DOT];
            own->x[i] = s.v[TM_X];
            own->y[i] = s.v[TM_Y];
        }
        if (ref) {
            ref->theta[i] = s.v[TM_THETA_REF];
            ref->theta_dot[i] = s.v[TM_THETA_DOT_REF];
            ref->x[i] = s.v[TM_X_REF];
            ref->y[i] = s.v[TM_Y_REF];
            assert_true(s.v[TM_THETA_GAP] == s.v[TM_THETA] - s.v[TM_THETA_REF]);
            assert_true(s.v[TM_X_GAP] == s.v[TM_X] - s.v[TM_X_REF]);
        }
    }
}

static void assert_same(const Trace *a, const Trace *b)
{
    for (int i = 0; i < N_SAMPLES; i++) {
        if (a->theta[i] != b->theta[i] || a->theta_dot[i] != b->theta_dot[i] || a->x[i] != b->x[i] ||
            a->y[i] != b->y[i])
            fail_msg("sample %d: shadow theta %.17g x %.17g y %.17g, alone %.17g %.17g %.17g", i, a->theta[i],
                     a->x[i], a->y[i], b->theta[i], b->x[i], b->y[i]);
    }
}

/* shadow NAME beside model DRIVER gives, bit for bit, the columns of NAME run alone.  With the
 * Fig 4.4 drive (smooth false) the gap is also checked against the models' known agreement. */
static void check_equals_alone(const char *driver, ShadowKind kind, double zeta, bool smooth)
{
    static Trace ref, alone, own;
    Sim sim;
    char err[512];
    sim_start(&sim, driver, zeta);
    assert_int_equal(shadow_set(&sim, kind, SHADOW_FEED_AUTO, err, sizeof err), 0);
    assert_int_equal(shadow_kind(&sim), kind);
    assert_false(shadow_fed_angle(&sim));
    drive_start(&sim, smooth);
    trace(&sim, &own, &ref);
    sim_free(&sim);

    sim_start(&sim, shadow_kind_name(kind), zeta);
    drive_start(&sim, smooth);
    trace(&sim, &alone, NULL);
    sim_free(&sim);
    assert_same(&ref, &alone);

    /* and the gap is the models' known agreement: on the Fig 4.4 drive the rig tracks the
     * analytic model within 5e-4 of the largest |theta| (2.3e-4 measured) */
    double worst = 0.0, scale = 0.0;
    for (int i = 0; i < N_SAMPLES; i++) {
        worst = fmax(worst, fabs(own.theta[i] - ref.theta[i]));
        scale = fmax(scale, fabs(own.theta[i]));
    }
    print_message("shadow %s beside %s (zeta %g, %s): max |theta - theta_ref| %.3g rad of max |theta| %.3f (%.2g)\n",
                  shadow_kind_name(kind), driver, zeta, smooth ? "torque steps" : "Fig 4.4 drive", worst, scale,
                  worst / scale);
    assert_true(scale > 1.0);
    if (strcmp(driver, shadow_kind_name(kind)) == 0)
        assert_true(worst == 0.0);
    else if (!smooth)
        assert_true(worst / scale < 5e-4);
}

static void test_analytic_beside_arm_equals_analytic_alone(void **state)
{
    (void)state;
    check_equals_alone("arm", SHADOW_ANALYTIC, 0.0, false);
    check_equals_alone("arm", SHADOW_ANALYTIC, 0.8, true);
}

static void test_arm_beside_analytic_equals_arm_alone(void **state)
{
    (void)state;
    check_equals_alone("analytic", SHADOW_ARM, 0.0, false);
    check_equals_alone("analytic", SHADOW_ARM, 0.0, true);
}

static void test_shadow_of_itself_is_exact(void **state)
{
    (void)state;
    check_equals_alone("analytic", SHADOW_ANALYTIC, 0.8, true);
    check_equals_alone("arm", SHADOW_ARM, 0.8, true);
}

/* Fed only the analytic model's core angle, the analytic shadow finds the same theta: the error of
 * the Hermite + RK4 prescription is fourth order in dt, and the torque it infers is the drive. */
static double prescribed_error(const char *dt, double *tau_err)
{
    Sim sim;
    char err[512];
    sim_start(&sim, "analytic", 0.8);
    assert_int_equal(sim_set(&sim, "dt", dt, err, sizeof err), 0);
    assert_int_equal(shadow_set(&sim, SHADOW_ANALYTIC, SHADOW_FEED_ANGLE, err, sizeof err), 0);
    assert_true(shadow_fed_angle(&sim));
    sim.drive = (Drive){.kind = DRIVE_PULSE, .value = 2.0, .t_on = 0.0, .t_off = 1.0};
    double worst = 0.0;
    *tau_err = 0.0;
    for (int i = 0; i < 300; i++) {
        assert_int_equal(sim_run(&sim, 0.01, err, sizeof err), SIM_OK);
        TmSample s;
        sim_sample(&sim, &s);
        worst = fmax(worst, fabs(s.v[TM_THETA_GAP]));
        if (fabs(s.v[TM_T] - 1.0) > 0.02) /* the pulse's end: the torque jumps inside that step */
            *tau_err = fmax(*tau_err, fabs(s.v[TM_TAU_REF] - s.v[TM_TAU]));
    }
    sim_free(&sim);
    return worst;
}

static void test_prescribed_angle_is_fourth_order(void **state)
{
    (void)state;
    double tau2, tau1, tau05;
    double e2 = prescribed_error("0.002", &tau2), e1 = prescribed_error("0.001", &tau1),
           e05 = prescribed_error("0.0005", &tau05);
    print_message("prescribed angle: max |theta gap| %.3g, %.3g, %.3g at dt 2, 1, 0.5 ms (ratios %.1f, %.1f); "
                  "|tau_ref - tau| %.2g, %.2g, %.2g N m\n",
                  e2, e1, e05, e2 / e1, e1 / e05, tau2, tau1, tau05);
    assert_true(e1 < 1e-10);
    assert_true(e2 / e1 > 10.0 && e1 / e05 > 10.0); /* 16 for fourth order */
    assert_true(tau1 < 1e-5 && tau05 < tau1);
}

/* Beside the tube model (fed its core's angle) on the forward gait: the analytic model given the
 * tube model's core motion rolls the same ball within 0.5 % of theta over 10 s. */
static void test_beside_tubes_tracks_the_gait(void **state)
{
    (void)state;
    Sim sim;
    char err[512];
    sim_start(&sim, "tubes", 0.8);
    assert_int_equal(shadow_set(&sim, SHADOW_ANALYTIC, SHADOW_FEED_TORQUE, err, sizeof err), -1);
    assert_non_null(strstr(err, "no drive torque"));
    assert_int_equal(shadow_kind(&sim), SHADOW_OFF);
    assert_int_equal(shadow_set(&sim, SHADOW_ANALYTIC, SHADOW_FEED_AUTO, err, sizeof err), 0);
    assert_true(shadow_fed_angle(&sim));
    command(&sim, "gait forward");
    double worst = 0.0;
    TmSample s;
    for (int i = 0; i < 1000; i++) {
        assert_int_equal(sim_run(&sim, 0.01, err, sizeof err), SIM_OK);
        sim_sample(&sim, &s);
        worst = fmax(worst, fabs(s.v[TM_THETA_GAP]));
        assert_true(s.v[TM_GAMMA_REF] == s.v[TM_GAMMA]); /* prescribed */
    }
    print_message("beside tubes, gait forward 10 s: theta %.3f rad, max |theta - theta_ref| %.3g rad (%.2g)\n",
                  s.v[TM_THETA], worst, worst / fabs(s.v[TM_THETA]));
    assert_true(fabs(s.v[TM_THETA]) > 10.0);
    assert_true(worst < 5e-3 * fabs(s.v[TM_THETA]));
    assert_true(worst > 1e-4); /* the models differ: the tube model's core leaves the circle in a GB */
    sim_free(&sim);
}

/* reset, state, set and a model switch restart the shadow from the driving model's state; off,
 * the columns read 0. */
static void test_follows_reset_state_set_model(void **state)
{
    (void)state;
    Sim sim;
    char err[512];
    TmSample s;
    sim_start(&sim, "arm", 0.0);
    sim_sample(&sim, &s);
    assert_true(s.v[TM_SHADOW] == 0.0 && s.v[TM_THETA_REF] == 0.0 && s.v[TM_THETA_GAP] == 0.0);
    assert_int_equal(shadow_set(&sim, SHADOW_ANALYTIC, SHADOW_FEED_AUTO, err, sizeof err), 0);
    sim.drive = (Drive){.kind = DRIVE_CONST, .value = 2.0};
    assert_int_equal(sim_run(&sim, 2.0, err, sizeof err), SIM_OK);
    sim_sample(&sim, &s);
    assert_true(s.v[TM_SHADOW] == 1.0 && s.v[TM_THETA_GAP] != 0.0);

    assert_int_equal(sim_set_state(&sim, "theta", 1.25, err, sizeof err), 0);
    sim_sample(&sim, &s);
    assert_true(s.v[TM_THETA_REF] == 1.25 && s.v[TM_THETA_DOT_REF] == s.v[TM_THETA_DOT]);

    /* settings that change no physics (the expect tolerance, the dashboard's sample time) leave
     * the shadow running: its gap goes on from where it was */
    assert_int_equal(sim_run(&sim, 0.5, err, sizeof err), SIM_OK);
    sim_sample(&sim, &s);
    double gap = s.v[TM_THETA_GAP], ref = s.v[TM_THETA_REF];
    assert_true(gap != 0.0);
    assert_int_equal(sim_set(&sim, "tol", "0.01", err, sizeof err), 0);
    assert_int_equal(sim_set(&sim, "ring_dt", "0.02", err, sizeof err), 0);
    sim_sample(&sim, &s);
    assert_true(s.v[TM_THETA_GAP] == gap && s.v[TM_THETA_REF] == ref);
    /* one that does (the step) starts it again from the present state */
    assert_int_equal(sim_set(&sim, "arm_substep", "5e-5", err, sizeof err), 0);
    sim_sample(&sim, &s);
    assert_true(s.v[TM_THETA_GAP] == 0.0);

    assert_int_equal(sim_set(&sim, "mc", "2", err, sizeof err), 0);
    assert_int_equal(sim_run(&sim, 0.5, err, sizeof err), SIM_OK);
    sim_sample(&sim, &s);
    assert_true(fabs(s.v[TM_THETA_GAP]) < 1e-3);

    assert_int_equal(sim_reset(&sim, err, sizeof err), 0);
    sim_sample(&sim, &s);
    assert_true(s.v[TM_SHADOW] == 1.0 && s.v[TM_THETA_REF] == 0.0 && s.v[TM_THETA_DOT_REF] == 0.0);

    assert_int_equal(sim_set_model(&sim, "tubes", err, sizeof err), 0);
    assert_true(shadow_fed_angle(&sim));
    assert_int_equal(sim_set_model(&sim, "analytic", err, sizeof err), 0);
    assert_false(shadow_fed_angle(&sim));

    assert_int_equal(shadow_set(&sim, SHADOW_OFF, SHADOW_FEED_AUTO, err, sizeof err), 0);
    sim_sample(&sim, &s);
    assert_true(s.v[TM_SHADOW] == 0.0 && s.v[TM_X_REF] == 0.0);
    sim_free(&sim);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_analytic_beside_arm_equals_analytic_alone),
        cmocka_unit_test(test_arm_beside_analytic_equals_arm_alone),
        cmocka_unit_test(test_shadow_of_itself_is_exact),
        cmocka_unit_test(test_prescribed_angle_is_fourth_order),
        cmocka_unit_test(test_beside_tubes_tracks_the_gait),
        cmocka_unit_test(test_follows_reset_state_set_model),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

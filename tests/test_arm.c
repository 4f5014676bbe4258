/* The Box2D arm rig against the analytic `consistent` model: the project's cross-validation, as
 * the thesis validated Simulink with Adams.  Also: energy of the frictionless rig, rolling without
 * slip, state placement, and how far the published `thesis` variant is from the rig. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "arm.h"
#include "sim.h"

typedef struct Run {
    int n;
    double theta[1001], gamma[1001], x[1001], energy[1001], y[1001];
} Run;

static Run runs[3];

/* Samples every 10 ms for `seconds`, with a drive pulse of `tau` for 1 s and friction zeta. */
static void record(Run *out, const char *model, PlanarVariant variant, double tau, double zeta, double seconds)
{
    Sim sim;
    char err[256];
    assert_int_equal(sim_init(&sim, err, sizeof err), 0);
    sim.cfg.variant = variant;
    assert_int_equal(sim_set(&sim, "zeta", zeta == 0 ? "0" : "0.8", err, sizeof err), 0);
    assert_true(sim.robot.zeta == zeta);
    assert_int_equal(sim_set(&sim, "variant", variant == PLANAR_THESIS ? "thesis" : "consistent", err, sizeof err),
                     0);
    if (sim_set_model(&sim, model, err, sizeof err) != 0)
        fail_msg("model %s: %s", model, err);
    sim.drive = (Drive){.kind = DRIVE_PULSE, .value = tau, .t_on = 0.0, .t_off = 1.0};
    out->n = (int)lround(seconds / 0.01);
    for (int i = 0; i <= out->n; i++) {
        if (i > 0)
            assert_int_equal(sim_run(&sim, 0.01, err, sizeof err), SIM_OK);
        TmSample s;
        sim_sample(&sim, &s);
        out->theta[i] = s.v[TM_THETA];
        out->gamma[i] = s.v[TM_GAMMA];
        out->x[i] = s.v[TM_X];
        out->y[i] = s.v[TM_Y];
        out->energy[i] = s.v[TM_ENERGY];
    }
    sim_free(&sim);
}

static void compare(const char *label, const Run *a, const Run *b, double rel_tol)
{
    double worst = 0.0, scale = 0.0;
    for (int i = 0; i <= a->n; i++) {
        worst = fmax(worst, fabs(a->theta[i] - b->theta[i]));
        scale = fmax(scale, fabs(b->theta[i]));
    }
    print_message("%s: max |theta_rig - theta_analytic| = %.4g rad over 5 s (%.3f %% of max |theta| %.3f)\n", label,
                  worst, 100 * worst / scale, scale);
    assert_true(worst <= rel_tol * scale);
}

static void test_arm_tracks_analytic(void **state)
{
    (void)state;
    const struct {
        double tau, zeta;
        const char *label;
    } cases[] = {{1.0, 0.0, "Fig 4.4 (1 N m, no friction)"},
                 {2.0, 0.0, "Fig 4.6a (2 N m)"},
                 {1.0, 0.8, "Fig 4.8 (zeta 0.8)"}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        record(&runs[0], "arm", PLANAR_CONSISTENT, cases[k].tau, cases[k].zeta, 5.0);
        record(&runs[1], "analytic", PLANAR_CONSISTENT, cases[k].tau, cases[k].zeta, 5.0);
        /* at every sample, not only at the end */
        compare(cases[k].label, &runs[0], &runs[1], 0.02);
        for (int i = 0; i <= runs[0].n; i++)
            assert_true(fabs(runs[0].gamma[i] - runs[1].gamma[i]) < 0.05 * (1 + fabs(runs[1].gamma[i])));
    }
}

/* The published variant's sign of b is not what a real arm does: say how far it is. */
static void test_thesis_variant_against_rig(void **state)
{
    (void)state;
    record(&runs[0], "arm", PLANAR_CONSISTENT, 1.0, 0.0, 5.0);
    record(&runs[2], "analytic", PLANAR_THESIS, 1.0, 0.0, 5.0);
    double worst_t = 0, worst_g = 0;
    for (int i = 0; i <= runs[0].n; i++) {
        worst_t = fmax(worst_t, fabs(runs[0].theta[i] - runs[2].theta[i]));
        worst_g = fmax(worst_g, fabs(runs[0].gamma[i] - runs[2].gamma[i]));
    }
    print_message("thesis variant vs rig, Fig 4.4 drive: max |d theta| = %.4f rad, max |d gamma| = %.4f rad\n",
                  worst_t, worst_g);
    /* visibly further from the rig than the consistent variant is */
    record(&runs[1], "analytic", PLANAR_CONSISTENT, 1.0, 0.0, 5.0);
    double worst_c = 0;
    for (int i = 0; i <= runs[0].n; i++)
        worst_c = fmax(worst_c, fabs(runs[0].gamma[i] - runs[1].gamma[i]));
    assert_true(worst_g > 5 * worst_c);
}

static void test_arm_energy_and_rolling(void **state)
{
    (void)state;
    Run *r = &runs[0];
    record(r, "arm", PLANAR_CONSISTENT, 1.0, 0.0, 10.0);
    double e1 = r->energy[100], worst = 0, slip = 0, bounce = 0;
    for (int i = 100; i <= r->n; i++) /* after the pulse: no drive, no friction */
        worst = fmax(worst, fabs(r->energy[i] - e1));
    for (int i = 0; i <= r->n; i++) {
        slip = fmax(slip, fabs(r->x[i] - 0.36 * r->theta[i]));
        bounce = fmax(bounce, fabs(r->y[i] - 0.36));
    }
    print_message("frictionless rig over 9 s: energy drift %.3g J of %.3g J; slip %.3g m; |y - R| %.3g m\n", worst,
                  fabs(e1), slip, bounce);
    assert_true(worst < 5e-3 * fabs(e1));
    assert_true(slip < 1e-3);
    assert_true(bounce < 2e-4);
}

static void test_arm_state_placement(void **state)
{
    (void)state;
    Sim sim;
    char err[256];
    assert_int_equal(sim_init(&sim, err, sizeof err), 0);
    assert_int_equal(sim_set_model(&sim, "arm", err, sizeof err), 0);
    assert_int_equal(sim_set_state(&sim, "gamma", 0.7, err, sizeof err), 0);
    assert_int_equal(sim_set_state(&sim, "theta_dot", -1.0, err, sizeof err), 0);
    TmSample s;
    sim_sample(&sim, &s);
    assert_true(fabs(s.v[TM_GAMMA] - 0.7) < 1e-6);
    assert_true(fabs(s.v[TM_XC] - (s.v[TM_X] - 0.317 * sin(0.7))) < 1e-5);
    assert_true(fabs(s.v[TM_YC] - (0.36 - 0.317 * cos(0.7))) < 1e-5);
    assert_true(fabs(s.v[TM_V] + 0.36) < 1e-5);
    /* one step later the state is continuous */
    assert_int_equal(sim_run(&sim, 0.001, err, sizeof err), SIM_OK);
    assert_true(fabs(sim.q[PL_GAMMA] - 0.7) < 0.01 && fabs(sim.q[PL_THETA_DOT] + 1.0) < 0.05);
    /* switching back to the analytic model carries the state over */
    double q[PL_N];
    memcpy(q, sim.q, sizeof q);
    assert_int_equal(sim_set_model(&sim, "analytic", err, sizeof err), 0);
    assert_memory_equal(q, sim.q, sizeof q);
    assert_true(arm_box2d_seconds(&sim.mc) == 0.0);
    sim_free(&sim);
}

/* The floor's force: the rig's contact impulses (fn, ft) against what the analytic model needs,
 * under a steady 2 N m drive with zeta 0.3, every 10 ms over 0.5-3.5 s. */
static void test_arm_floor_force(void **state)
{
    (void)state;
    static double f[2][2][301];
    const char *models[2] = {"arm", "analytic"};
    for (int k = 0; k < 2; k++) {
        Sim sim;
        char err[256];
        assert_int_equal(sim_init(&sim, err, sizeof err), 0);
        assert_int_equal(sim_set_model(&sim, models[k], err, sizeof err), 0);
        assert_int_equal(sim_set(&sim, "zeta", "0.3", err, sizeof err), 0);
        sim.drive = (Drive){.kind = DRIVE_CONST, .value = 2.0};
        assert_int_equal(sim_run(&sim, 0.5, err, sizeof err), SIM_OK);
        for (int i = 0; i <= 300; i++) {
            if (i > 0)
                assert_int_equal(sim_run(&sim, 0.01, err, sizeof err), SIM_OK);
            TmSample s;
            sim_sample(&sim, &s);
            f[k][0][i] = s.v[TM_FN];
            f[k][1][i] = s.v[TM_FT];
        }
        sim_free(&sim);
    }
    double dn = 0.0, dt = 0.0, ft_max = 0.0;
    for (int i = 0; i <= 300; i++) {
        dn = fmax(dn, fabs(f[0][0][i] - f[1][0][i]));
        dt = fmax(dt, fabs(f[0][1][i] - f[1][1][i]));
        ft_max = fmax(ft_max, fabs(f[1][1][i]));
    }
    print_message("floor force, rig against analytic, 2 N m, zeta 0.3: |d fn| <= %.4f N (of 39.2), |d ft| <= %.4f N "
                  "(|ft| up to %.3f N)\n", dn, dt, ft_max);
    assert_true(dn < 0.01 * 39.2 && dt < 0.02 * ft_max && ft_max > 1.0);
}

/* Max over samples every 10 ms of |rig - analytic| relative to the analytic's largest value, for
 * theta and theta_dot; preset (or NULL), a drive of tau for `pulse` s, run for T s. */
static void rig_error(const char *preset, double tau, double pulse, double zeta, double T, const char *substep,
                      double *e_theta, double *e_rate, double *rate_end)
{
    enum { NMAX = 1001 };
    static double th[2][NMAX], td[2][NMAX];
    int n = (int)lround(T / 0.01);
    assert_true(n < NMAX);
    for (int k = 0; k < 2; k++) {
        Sim sim;
        char err[256], z[32];
        assert_int_equal(sim_init(&sim, err, sizeof err), 0);
        if (preset) {
            Robot rb;
            assert_int_equal(robot_preset(preset, &rb, err, sizeof err), 0);
            assert_int_equal(sim_set_robot(&sim, &rb, err, sizeof err), 0);
        }
        snprintf(z, sizeof z, "%g", zeta);
        assert_int_equal(sim_set(&sim, "zeta", z, err, sizeof err), 0);
        if (substep)
            assert_int_equal(sim_set(&sim, "arm_substep", substep, err, sizeof err), 0);
        assert_int_equal(sim_set_model(&sim, k ? "analytic" : "arm", err, sizeof err), 0);
        sim.drive = (Drive){.kind = DRIVE_PULSE, .value = tau, .t_on = 0.0, .t_off = pulse};
        for (int i = 0; i <= n; i++) {
            if (i > 0)
                assert_int_equal(sim_run(&sim, 0.01, err, sizeof err), SIM_OK);
            th[k][i] = sim.q[PL_THETA];
            td[k][i] = sim.q[PL_THETA_DOT];
        }
        sim_free(&sim);
    }
    double e1 = 0.0, s1 = 0.0, e2 = 0.0, s2 = 0.0;
    for (int i = 0; i <= n; i++) {
        e1 = fmax(e1, fabs(th[0][i] - th[1][i]));
        s1 = fmax(s1, fabs(th[1][i]));
        e2 = fmax(e2, fabs(td[0][i] - td[1][i]));
        s2 = fmax(s2, fabs(td[1][i]));
    }
    *e_theta = e1 / s1;
    *e_rate = e2 / s2;
    *rate_end = td[0][n] / td[1][n] - 1.0;
}

/* The rig's error is first order in its Box2D step: on the Adams drive the thesis ran at 38.5 N m
 * (preset adams, 3 s, dt 1 ms), theta_dot at 3 s departs from the analytic model by 3.4 % at one
 * Box2D step a physics step, and each halving of arm_substep halves it (1.5 %, 0.60 %).  The
 * default (arm_substep 1e-4 s, 10 Box2D steps a physics step) meets 0.5 % in theta and in
 * theta_dot, as largest differences over the run against the run's largest value, on the shipped
 * scenarios that stay on the floor: Fig 4.4, 4.6a, 4.8, 4.12/4.13 (-25 N m for 10 s) and the
 * 38.5 N m drive. */
static void test_arm_substep_order(void **state)
{
    (void)state;
    const char *subs[] = {"1e-3", "5e-4", "2.5e-4"};
    double end[3], et, er;
    for (int i = 0; i < 3; i++) {
        rig_error("adams", -38.5, 1e9, 0.8, 3.0, subs[i], &et, &er, &end[i]);
        print_message("adams, -38.5 N m, arm_substep %s: theta_dot(3 s) %+.3f %% (largest over the run: theta %.3f %%, "
                      "theta_dot %.3f %%)\n", subs[i], 100.0 * end[i], 100.0 * et, 100.0 * er);
    }
    for (int i = 1; i < 3; i++) {
        double ratio = end[i - 1] / end[i];
        assert_true(ratio > 1.7 && ratio < 3.0); /* first order: 2 a halving */
    }
    assert_true(fabs(end[0]) > 0.02);
    const struct {
        const char *preset, *label;
        double tau, pulse, zeta, T;
    } cases[] = {{NULL, "Fig 4.4", 1.0, 1.0, 0.0, 5.0},           {NULL, "Fig 4.6a", 2.0, 1.0, 0.0, 5.0},
                 {NULL, "Fig 4.8", 1.0, 1.0, 0.8, 5.0},           {"adams", "Fig 4.12", -25.0, 10.0, 0.8, 10.0},
                 {"adams", "38.5 N m, 3 s", -38.5, 1e9, 0.8, 3.0}, {"adams", "38.5 N m, 10 s", -38.5, 1e9, 0.8, 10.0}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        double e_end;
        rig_error(cases[k].preset, cases[k].tau, cases[k].pulse, cases[k].zeta, cases[k].T, NULL, &et, &er, &e_end);
        print_message("  default arm_substep, %s: theta %.3f %%, theta_dot %.3f %%\n", cases[k].label, 100.0 * et,
                      100.0 * er);
        assert_true(et < 0.005 && er < 0.005);
    }
}

/* A compliant floor (floor_k, floor_c: a 1 kg floor on a vertical prismatic joint, sprung and
 * damped, preloaded with the robot's weight) on the Adams run of Figs 4.12/4.13 (preset adams,
 * -25 N m for 10 s): the shell rides the load, y - R = -(fn - W) / k within 10 % of the swing,
 * about +-0.3 mm at 1e5 N/m, and never leaves the floor (fn >= 550 N): no bounce.  At rest it
 * sits at the rigid floor's height; the rolling is the rigid floor's within 0.05 % of theta. */
static void test_arm_compliant_floor(void **state)
{
    (void)state;
    double theta[2], lo = 1e9, hi = -1e9, worst = 0.0, fn_min = 1e9, y_rest = 0.0;
    for (int soft = 0; soft < 2; soft++) {
        Sim sim;
        char err[256];
        assert_int_equal(sim_init(&sim, err, sizeof err), 0);
        Robot rb;
        assert_int_equal(robot_preset("adams", &rb, err, sizeof err), 0);
        if (soft)
            rb.floor_k = 1e5, rb.floor_c = 1e3;
        assert_int_equal(sim_set_robot(&sim, &rb, err, sizeof err), 0);
        assert_int_equal(sim_set_model(&sim, "arm", err, sizeof err), 0);
        const double W = (rb.Ms + rb.mc) * rb.g;
        assert_int_equal(sim_run(&sim, 0.5, err, sizeof err), SIM_OK);
        TmSample s;
        sim_sample(&sim, &s);
        if (soft)
            y_rest = s.v[TM_Y] - rb.R;
        sim.drive = (Drive){.kind = DRIVE_PULSE, .value = -25.0, .t_on = sim.t, .t_off = sim.t + 10.0};
        for (int i = 0; i < 1000; i++) {
            assert_int_equal(sim_run(&sim, 0.01, err, sizeof err), SIM_OK);
            sim_sample(&sim, &s);
            if (soft) {
                double y = s.v[TM_Y] - rb.R;
                lo = fmin(lo, y), hi = fmax(hi, y);
                worst = fmax(worst, fabs(y + (s.v[TM_FN] - W) / rb.floor_k));
                fn_min = fmin(fn_min, s.v[TM_FN]);
                assert_true(s.v[TM_CONTACT] == 1.0);
            }
        }
        theta[soft] = sim.q[PL_THETA];
        sim_free(&sim);
    }
    print_message("compliant floor, 1e5 N/m, 1e3 N s/m, Adams -25 N m for 10 s: at rest y - R = %.2e m; y - R from "
                  "%.3f to %.3f mm, off the quasi-static -(fn - W)/k by <= %.3f mm; fn >= %.1f N; theta %.5f "
                  "(rigid %.5f)\n", y_rest, 1e3 * lo, 1e3 * hi, 1e3 * worst, fn_min, theta[1], theta[0]);
    assert_true(fabs(y_rest) < 1e-5);
    assert_true(hi - lo > 3e-4 && hi - lo < 1e-3);
    assert_true(worst < 0.1 * (hi - lo));
    assert_true(fn_min > 550.0);
    assert_true(fabs(theta[1] / theta[0] - 1.0) < 5e-4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_arm_tracks_analytic),
        cmocka_unit_test(test_thesis_variant_against_rig),
        cmocka_unit_test(test_arm_energy_and_rolling),
        cmocka_unit_test(test_arm_state_placement),
        cmocka_unit_test(test_arm_floor_force),
        cmocka_unit_test(test_arm_substep_order),
        cmocka_unit_test(test_arm_compliant_floor),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

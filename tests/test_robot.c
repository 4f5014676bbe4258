/* Robot description: defaults, derived values, validation that changes nothing on error,
 * presets and INI config files. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cmd.h"
#include "robot.h"
#include "sim.h"

static void test_defaults(void **state)
{
    (void)state;
    Robot r = robot_default();
    assert_true(fabs(r.Is - 0.2592) < 1e-12);
    assert_true(fabs(r.Ic - 0.4 * 0.317 * 0.317) < 1e-12);
    assert_true(fabs(r.Ic - 0.0402) < 1e-4);
    assert_true(fabs(r.mt - 1.05) < 1e-12);
    assert_true(r.R == 0.36 && r.Ms == 3.0 && r.mc == 1.0 && r.r == 0.317 && r.rc == 0.0215);
    assert_true(r.zeta == 0.8 && r.g == 9.8);
    char err[200];
    assert_int_equal(robot_check(&r, err, sizeof err), 0);
}

static void test_derived_follow_until_set(void **state)
{
    (void)state;
    Robot r = robot_default();
    char err[200];
    assert_int_equal(robot_set(&r, "Ms", 6.0, err, sizeof err), 0);
    assert_true(fabs(r.Is - 2.0 / 3.0 * 6.0 * 0.36 * 0.36) < 1e-12);
    assert_int_equal(robot_set(&r, "mc", 2.0, err, sizeof err), 0);
    assert_true(fabs(r.Ic - 0.4 * 2.0 * 0.317 * 0.317) < 1e-12 && fabs(r.mt - 2.1) < 1e-12);
    assert_int_equal(robot_set(&r, "Is", 0.5, err, sizeof err), 0);
    assert_int_equal(robot_set(&r, "Ms", 3.0, err, sizeof err), 0);
    assert_true(r.Is == 0.5); /* set explicitly: no longer follows */
    assert_int_equal(robot_set(&r, "Ic", 0.001, err, sizeof err), 0);
    assert_int_equal(robot_set(&r, "r", 0.3, err, sizeof err), 0);
    assert_true(r.Ic == 0.001);
}

static void test_validation_changes_nothing(void **state)
{
    (void)state;
    Robot r = robot_default(), before = r;
    char err[200];
    const struct {
        const char *name;
        double v;
        const char *msg;
    } bad[] = {
        {"zeta", -1.0, "zeta = -1 is outside its range [0, 100]"},
        {"R", NAN, "R = nan is outside its range"},
        {"Ms", INFINITY, "Ms = inf is outside its range"},
        {"mc", 0.0, "mc = 0 is outside"},
        {"g", 1e9, "g = 1e+09 is outside its range [0, 100] m/s^2"},
        {"nope", 1.0, "unknown parameter 'nope'"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = '\0';
        assert_int_equal(robot_set(&r, bad[i].name, bad[i].v, err, sizeof err), -1);
        if (!strstr(err, bad[i].msg))
            fail_msg("set %s %g: got '%s', wanted '%s'", bad[i].name, bad[i].v, err, bad[i].msg);
        assert_memory_equal(&r, &before, sizeof r);
    }
    /* in range but inconsistent with the rest: robot_set takes it (settings come in any order),
     * robot_check, where the robot is used, names what breaks (issue 11.6) */
    static const struct {
        const char *name;
        double v;
        const char *msg;
    } apart[] = {
        {"r", 0.35, "the tube does not fit in the shell"},
        {"R", 0.3, "the tube does not fit in the shell: r + rc = 0.3385 m must be below R = 0.3 m"},
        {"rc", 0.2, "the tube does not fit"},
    };
    for (size_t i = 0; i < sizeof apart / sizeof apart[0]; i++) {
        Robot t = before;
        assert_int_equal(robot_set(&t, apart[i].name, apart[i].v, err, sizeof err), 0);
        assert_int_equal(robot_check(&t, err, sizeof err), -1);
        if (!strstr(err, apart[i].msg))
            fail_msg("set %s %g: robot_check says '%s', wanted '%s'", apart[i].name, apart[i].v, err, apart[i].msg);
    }
}

static void test_presets(void **state)
{
    (void)state;
    Robot r;
    char err[200];
    assert_int_equal(robot_preset("adams", &r, err, sizeof err), 0);
    assert_true(r.Ms == 45.0 && r.mc == 15.0 && r.rc == 0.0285);
    assert_true(fabs(r.Is - 2.0 / 3.0 * 45.0 * 0.36 * 0.36) < 1e-12);
    assert_int_equal(robot_preset("simulink", &r, err, sizeof err), 0);
    Robot d = robot_default();
    assert_memory_equal(&r, &d, sizeof r);
    assert_int_equal(robot_preset("matlab", &r, err, sizeof err), -1);
    assert_non_null(strstr(err, "simulink, adams"));
}

static const char *write_file(const char *name, const char *text)
{
    static char path[256];
    snprintf(path, sizeof path, "/tmp/rr_test_%d_%s", (int)getpid(), name);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
    return path;
}

static void test_config_file(void **state)
{
    (void)state;
    Sim sim;
    char err[600];
    assert_int_equal(sim_init(&sim, err, sizeof err), 0);
    const char *ok = write_file("ok.ini", "; a comment\n[robot]\npreset = adams\nzeta = 0.63\n\n[sim]\ndt = 5e-4\n"
                                          "variant = thesis\n");
    assert_int_equal(cmd_load_config(&sim, ok, err, sizeof err), 0);
    assert_true(sim.robot.Ms == 45.0 && sim.robot.zeta == 0.63 && sim.cfg.dt == 5e-4);
    assert_int_equal(sim.cfg.variant, PLANAR_THESIS);
    unlink(ok);

    Robot before = sim.robot;
    SimConfig cfg_before = sim.cfg;
    const struct {
        const char *text;
        const char *msg;
    } bad[] = {
        {"[robot]\nzeta = 0.5\nMs = -3\n", ":3: Ms = -3 is outside its range"},
        {"[robot]\nzeta = fast\n", ":2: zeta: 'fast' is not a number"},
        {"[robot]\nzeta = 0.1\n[engine]\nx = 1\n", ":3: unknown section [engine]"}, /* at its header */
        {"[sim]\ndt = 1\n", ":2: dt = 1 is outside its range"},
        {"[sim]\nvariant = other\n", ":2: variant: 'other' is not one of consistent, thesis"},
        {"[robot]\nthis line has no equals\n", ":2: not a valid INI line"},
        {"[robot]\nr = 0.345\n", ":2: the tube does not fit"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        const char *p = write_file("bad.ini", bad[i].text);
        assert_int_equal(cmd_load_config(&sim, p, err, sizeof err), -1);
        if (!strstr(err, bad[i].msg) || strncmp(err, p, strlen(p)) != 0)
            fail_msg("config %zu: got '%s', wanted '%s'", i, err, bad[i].msg);
        assert_memory_equal(&sim.robot, &before, sizeof before);
        assert_memory_equal(&sim.cfg, &cfg_before, sizeof cfg_before);
        unlink(p);
    }
    assert_int_equal(cmd_load_config(&sim, "/nonexistent/x.ini", err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent/x.ini: cannot open"));
    sim_free(&sim);
}

static void test_sim_settings(void **state)
{
    (void)state;
    Sim sim;
    char err[600], buf[64];
    assert_int_equal(sim_init(&sim, err, sizeof err), 0);
    assert_int_equal(sim_set(&sim, "integrator", "dopri5", err, sizeof err), 0);
    assert_int_equal(sim.cfg.integrator, ODE_DOPRI5);
    assert_int_equal(sim_set(&sim, "integrator", "euler", err, sizeof err), -1);
    assert_non_null(strstr(err, "rk4, dopri5"));
    assert_int_equal(sim_set(&sim, "dt", "0", err, sizeof err), -1);
    assert_int_equal(sim_set(&sim, "dt", "nan", err, sizeof err), -1);
    assert_int_equal(sim_set(&sim, "zeta", "1e400", err, sizeof err), -1);
    assert_int_equal(sim_set(&sim, "zeta", "0.5x", err, sizeof err), -1);
    assert_int_equal(sim_get(&sim, "dt", buf, sizeof buf), 0);
    assert_string_equal(buf, "0.001");
    /* a change of dt keeps time exact */
    assert_int_equal(sim_run(&sim, 0.5, err, sizeof err), SIM_OK);
    assert_int_equal(sim_set(&sim, "dt", "0.0005", err, sizeof err), 0);
    assert_int_equal(sim_run(&sim, 0.25, err, sizeof err), SIM_OK);
    assert_true(fabs(sim.t - 0.75) < 1e-12);
    sim_free(&sim);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_derived_follow_until_set),
        cmocka_unit_test(test_validation_changes_nothing),
        cmocka_unit_test(test_presets),
        cmocka_unit_test(test_config_file),
        cmocka_unit_test(test_sim_settings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

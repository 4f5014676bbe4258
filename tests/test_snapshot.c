/* A snapshot (snapshot.h) replayed from `reset all` reaches the simulation it was taken of: the
 * robot (also one that must be shrunk in order), every setting, the model, the planar state, the
 * drive and the turner core's mode.  (Before snapshot.c, a dashboard recording's snapshot left the
 * turner core parked: test_turner_mode_is_kept failed.) */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "script.h"
#include "snapshot.h"
#include "support.h"

static void quiet(void *user, OutKind kind, const char *text)
{
    (void)user, (void)kind, (void)text;
}

/* The snapshot of FROM as text, "reset all" first, as a recording writes it. */
static char *snapshot_text(const Sim *from)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    assert_non_null(fp);
    fprintf(fp, "reset all\n");
    snapshot_setup(from, fp);
    snapshot_state(from, fp);
    fclose(fp);
    return buf;
}

/* Runs TEXT in a fresh program (as `rollroller --headless` would) on TO. */
static void replay(Sim *to, const char *text)
{
    char err[512];
    must(sim_init(to, err, sizeof err), "sim_init", err);
    CmdCtx ctx = {.sim = to, .print = quiet, .max_run_s = 1e5};
    must(cmd_session_start(&ctx, NULL, NULL, 0, err, sizeof err), "session", err);
    Interp in;
    interp_init(&in, &ctx);
    if (interp_load(&in, "snapshot.rr", text) != 0)
        fail_msg("%s\n%s", in.err, text);
    ScriptStatus st;
    while ((st = interp_resume(&in)) == SCRIPT_ADVANCE)
        assert_int_equal(interp_advance(&in, 1e300), ADV_DONE);
    if (st == SCRIPT_ERROR)
        fail_msg("%s\n%s", in.err, text);
    interp_free(&in);
}

static void assert_same_sim(const Sim *a, const Sim *b)
{
    for (const RobotParam *p = robot_params; p->name; p++)
        if (robot_get(&a->robot, p) != robot_get(&b->robot, p))
            fail_msg("robot %s: %.17g, replayed %.17g", p->name, robot_get(&a->robot, p), robot_get(&b->robot, p));
    for (const SimSetting *s = sim_settings; s->name; s++) {
        char va[64], vb[64];
        sim_setting_format(&a->cfg, s, va, sizeof va);
        sim_setting_format(&b->cfg, s, vb, sizeof vb);
        if (strcmp(va, vb) != 0)
            fail_msg("setting %s: %s, replayed %s", s->name, va, vb);
    }
    assert_string_equal(a->model->name, b->model->name);
    for (int i = 0; i < PL_N; i++)
        assert_true(a->q[i] == b->q[i]);
    char ta[160], tb[160];
    sim_turner_command(a, ta, sizeof ta);
    sim_turner_command(b, tb, sizeof tb);
    assert_string_equal(ta, tb);
    assert_true(a->drive.kind == b->drive.kind && a->drive.value == b->drive.value);
}

/* A robot that must shrink the tube before the shell, settings changed, the arm rig, a state,
 * a steady torque. */
static void test_setup_and_state_round_trip(void **state)
{
    (void)state;
    Sim a, b;
    start_model(&a, "arm", (const char *const[]){"r", "0.26", "R", "0.3", "zeta", "0.25", "dt", "0.0005",
                                                  "integrator", "dopri5", "coupling", "two-way", NULL});
    char err[256];
    must(sim_set_state(&a, "theta", 1.25, err, sizeof err), "state", err);
    must(sim_set_state(&a, "gamma_dot", -0.5, err, sizeof err), "state", err);
    a.drive = (Drive){.kind = DRIVE_CONST, .value = 0.75};
    char *text = snapshot_text(&a);
    replay(&b, text);
    assert_same_sim(&a, &b);
    free(text);
    sim_free(&a);
    sim_free(&b);
}

/* The turner core held at the axle end on the GB, or pushed along the MM with a dam: the
 * snapshot keeps the mode (it was left parked at the centre). */
static void test_turner_mode_is_kept(void **state)
{
    (void)state;
    for (int k = 0; k < 2; k++) {
        Sim a, b;
        start_model(&a, "tubes", NULL);
        char err[256];
        if (k == 0)
            must(sim_turner(&a, TURNER_HOLD, TURN_PATH_GB, 0.317, NAN, err, sizeof err), "turner", err);
        else
            must(sim_turner(&a, TURNER_PUSH, TURN_PATH_MM, 2.5, 0.4, err, sizeof err), "turner", err);
        char *text = snapshot_text(&a);
        assert_non_null(strstr(text, "turner "));
        replay(&b, text);
        assert_same_sim(&a, &b);
        assert_true(b.turn_in.turner == a.turn_in.turner && b.turn_in.path == a.turn_in.path);
        free(text);
        sim_free(&a);
        sim_free(&b);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_setup_and_state_round_trip),
        cmocka_unit_test(test_turner_mode_is_kept),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

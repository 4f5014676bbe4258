/* The command table and the macro language: every command's errors, the parser's checks before
 * anything runs, blocks, macros, recursion and runaway bounds, expressions, wait/expect. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <dirent.h>
#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cmd.h"
#include "expr.h"
#include "script.h"
#include "sim.h"

typedef struct Harness {
    Sim sim;
    CmdCtx ctx;
    Interp in;
    char out[16384];
    char errout[16384];
} Harness;

static void capture(void *user, OutKind kind, const char *text)
{
    Harness *h = user;
    char *buf = kind == OUT_ERROR ? h->errout : h->out;
    size_t len = strlen(buf);
    snprintf(buf + len, sizeof h->out - len, "%s\n", text);
}

static Harness *harness_new(void)
{
    Harness *h = calloc(1, sizeof *h);
    char err[256];
    assert_int_equal(sim_init(&h->sim, err, sizeof err), 0);
    assert_int_equal(sim_set_model(&h->sim, "analytic", err, sizeof err), 0); /* the macros below assume it */
    h->ctx = (CmdCtx){.sim = &h->sim, .print = capture, .print_user = h, .max_run_s = 1e5};
    interp_init(&h->in, &h->ctx);
    return h;
}

static void harness_free(Harness *h)
{
    interp_free(&h->in);
    sim_free(&h->sim);
    free(h);
}

/* Runs TEXT like the headless runner: 0 ok, 1 an expect failed, 2 bad input. */
static int run(Harness *h, const char *text)
{
    h->out[0] = h->errout[0] = h->in.err[0] = '\0';
    h->in.expect_failures = 0;
    if (interp_load(&h->in, "m.rr", text) != 0)
        return 2;
    for (;;) {
        ScriptStatus st = interp_resume(&h->in);
        if (st == SCRIPT_ADVANCE) {
            if (interp_advance(&h->in, 1e300) == ADV_ERROR)
                return 2;
            continue;
        }
        if (st == SCRIPT_ERROR)
            return 2;
        return h->in.expect_failures ? 1 : 0;
    }
}

#define ASSERT_ERR(h, text, code, msg)                                                             \
    do {                                                                                           \
        int rc_ = run((h), (text));                                                                \
        if (rc_ != (code) || !strstr((h)->in.err[0] ? (h)->in.err : (h)->errout, (msg)))           \
            fail_msg("'%s': exit %d (wanted %d), message '%s%s' lacks '%s'", (text), rc_, (code),  \
                     (h)->in.err, (h)->errout, (msg));                                             \
    } while (0)

static void test_split(void **state)
{
    (void)state;
    char line[] = "  echo \"two words\" three # a comment";
    char *argv[8], err[100];
    assert_int_equal(script_split(line, argv, 8, err, sizeof err), 3);
    assert_string_equal(argv[1], "two words");
    assert_string_equal(argv[2], "three");
    char l2[] = "echo \"open";
    assert_int_equal(script_split(l2, argv, 8, err, sizeof err), -1);
    assert_non_null(strstr(err, "unclosed quote"));
    char l3[] = "a b c d e";
    assert_int_equal(script_split(l3, argv, 3, err, sizeof err), -1);
    char l4[] = "run 1#comment";
    assert_int_equal(script_split(l4, argv, 8, err, sizeof err), 2);
    assert_string_equal(argv[1], "1");
}

/* Every row of the table: too few or too many words give the usage built from the row. */
static void test_every_command_arity(void **state)
{
    (void)state;
    Harness *h = harness_new();
    for (const Command *c = cmd_table; c->name; c++) {
        if (c->flags & CMD_F_BLOCK)
            continue;
        char usage[200], text[300];
        snprintf(usage, sizeof usage, "usage: %s", c->name);
        if (c->min_args > 0) {
            snprintf(text, sizeof text, "%s\n", c->name);
            ASSERT_ERR(h, text, 2, usage);
            assert_non_null(strstr(h->in.err, "m.rr:1: "));
        }
        if (c->max_args >= 0) {
            char *p = text + snprintf(text, sizeof text, "%s", c->name);
            for (int i = 0; i <= c->max_args; i++)
                p += snprintf(p, 8, " x");
            strcat(text, "\n");
            ASSERT_ERR(h, text, 2, usage);
        }
        /* help for each command comes from its row */
        snprintf(text, sizeof text, "help %s\n", c->name);
        assert_int_equal(run(h, text), 0);
        assert_non_null(strstr(h->out, c->help));
    }
    harness_free(h);
}

/* `help set`, `help model`, `help preset`, `set` and the errors naming the choices list what the
 * tables hold, every row of them (`help set` once named 13 of the 21 parameters). */
static void test_lists_from_tables(void **state)
{
    (void)state;
    Harness *h = harness_new();
    char line[128];
    assert_int_equal(run(h, "help set\n"), 0);
    for (const RobotParam *p = robot_params; p->name; p++) {
        snprintf(line, sizeof line, "\n    %-10s [%g, %g] %s", p->name, p->min, p->max, p->unit);
        if (!strstr(h->out, line))
            fail_msg("help set lacks parameter %s ('%s')", p->name, line);
    }
    for (const SimSetting *s = sim_settings; s->name; s++) {
        snprintf(line, sizeof line, "\n    %-10s ", s->name);
        if (!strstr(h->out, line) || !strstr(h->out, s->help))
            fail_msg("help set lacks setting %s", s->name);
        for (int i = 0; s->choices && s->choices[i]; i++)
            assert_non_null(strstr(strstr(h->out, line), s->choices[i]));
    }
    assert_int_equal(run(h, "set\n"), 0);
    int nw = 0; /* names in a column as wide as the longest */
    for (const RobotParam *p = robot_params; p->name; p++)
        nw = (int)strlen(p->name) > nw ? (int)strlen(p->name) : nw;
    for (const SimSetting *s = sim_settings; s->name; s++)
        nw = (int)strlen(s->name) > nw ? (int)strlen(s->name) : nw;
    for (const SimSetting *s = sim_settings; s->name; s++) {
        snprintf(line, sizeof line, "\n  %-*s = ", nw, s->name);
        if (!strstr(h->out, line))
            fail_msg("set lacks setting %s", s->name);
    }
    /* the usage lines and the errors name every model and preset */
    char usage[256] = "usage: model [", models[256] = "(models:";
    for (int i = 0; sim_models[i]; i++) {
        snprintf(usage + strlen(usage), sizeof usage - strlen(usage), "%s%s", i ? "|" : "", sim_models[i]->name);
        snprintf(models + strlen(models), sizeof models - strlen(models), "%s %s", i ? "," : "", sim_models[i]->name);
    }
    strcat(usage, "]");
    strcat(models, ")");
    assert_int_equal(run(h, "help model\n"), 0);
    assert_non_null(strstr(h->out, usage));
    for (int i = 0; sim_models[i]; i++)
        assert_non_null(strstr(h->out, sim_models[i]->help));
    ASSERT_ERR(h, "model wheels\n", 2, models);
    char presets[256] = "(presets:";
    for (const RobotPreset *p = robot_presets; p->name; p++)
        snprintf(presets + strlen(presets), sizeof presets - strlen(presets), "%s %s", p == robot_presets ? "" : ",",
                 p->name);
    strcat(presets, ")");
    ASSERT_ERR(h, "preset lego\n", 2, presets);
    assert_int_equal(run(h, "help preset\n"), 0);
    for (const RobotPreset *p = robot_presets; p->name; p++)
        assert_non_null(strstr(h->out, p->help));
    harness_free(h);
}

/* Every setting reads back as `set` takes it, a number to its last bit (it read back to 10 digits,
 * so a recording replayed `set dt 0.00012345678901234567` as another dt); a choice setting takes
 * each of its names and refuses others with the list. */
static void test_settings_table(void **state)
{
    (void)state;
    Sim sim;
    char err[256], buf[64], again[64];
    assert_int_equal(sim_init(&sim, err, sizeof err), 0);
    for (const SimSetting *s = sim_settings; s->name; s++) {
        assert_ptr_equal(sim_setting_find(s->name), s);
        assert_int_equal(sim_get(&sim, s->name, buf, sizeof buf), 0);
        SimConfig before = sim.cfg;
        assert_int_equal(sim_set(&sim, s->name, buf, err, sizeof err), 0);
        assert_memory_equal(&before, &sim.cfg, sizeof before);
        if (s->kind == SIM_SET_REAL) {
            /* a value of 17 digits reads back to its last bit: a recording replays it exactly */
            double v = s->min + (s->max - s->min) * 0.12345678901234567;
            snprintf(buf, sizeof buf, "%.17g", v);
            assert_int_equal(sim_set(&sim, s->name, buf, err, sizeof err), 0);
            assert_int_equal(sim_get(&sim, s->name, again, sizeof again), 0);
            SimConfig set_once = sim.cfg;
            assert_int_equal(sim_set(&sim, s->name, again, err, sizeof err), 0);
            if (memcmp(&set_once, &sim.cfg, sizeof set_once) != 0)
                fail_msg("set %s %s reads back as '%s'", s->name, buf, again);
            snprintf(buf, sizeof buf, "%.17g", s->max * 2.0 + 1.0);
            assert_int_equal(sim_set(&sim, s->name, buf, err, sizeof err), -1);
            assert_non_null(strstr(err, "is outside its range"));
            continue;
        }
        for (int i = 0; s->choices[i]; i++) {
            assert_int_equal(sim_set(&sim, s->name, s->choices[i], err, sizeof err), 0);
            assert_int_equal(sim_get(&sim, s->name, again, sizeof again), 0);
            assert_string_equal(again, s->choices[i]);
        }
        assert_int_equal(sim_set(&sim, s->name, "nonesuch", err, sizeof err), -1);
        assert_non_null(strstr(err, s->choices[0]));
        assert_int_equal(sim_set(&sim, s->name, buf, err, sizeof err), 0);
    }
    sim_free(&sim);
}

static void test_command_errors(void **state)
{
    (void)state;
    Harness *h = harness_new();
    ASSERT_ERR(h, "tourqe 1\n", 2, "m.rr:1: unknown command 'tourqe' (did you mean: torque?)");
    ASSERT_ERR(h, "xyzzy\n", 2, "unknown command 'xyzzy'");
    ASSERT_ERR(h, "re\n", 2, "'re' is ambiguous: ");
    ASSERT_ERR(h, "model wheels\n", 2, "unknown model 'wheels'");
    ASSERT_ERR(h, "set zeta -1\n", 2, "zeta = -1 is outside its range [0, 100] N m s/rad");
    ASSERT_ERR(h, "set zeta abc\n", 2, "zeta: 'abc' is not a number");
    ASSERT_ERR(h, "set zetta\n", 2, "unknown parameter 'zetta' (did you mean: zeta?)");
    ASSERT_ERR(h, "set dt 1\n", 2, "dt = 1 is outside its range");
    /* kept (settings in any order, issue 11.6), refused where the robot is used */
    ASSERT_ERR(h, "set r 0.35\nrun 1\n", 2, "m.rr:2: the robot is not consistent: the tube does not fit in the shell");
    assert_int_equal(run(h, "set r 0.317\n"), 0);
    ASSERT_ERR(h, "preset lego\n", 2, "unknown preset 'lego'");
    ASSERT_ERR(h, "state omega 1\n", 2, "unknown state variable 'omega'");
    ASSERT_ERR(h, "state gamma nan\n", 2, "state: 'nan' is not a finite number");
    ASSERT_ERR(h, "torque lots\n", 2, "torque: 'lots' is not a finite number");
    ASSERT_ERR(h, "torque 1e9\n", 2, "torque = 1e+09 is outside its range");
    ASSERT_ERR(h, "torque 1 during 2\n", 2, "usage: torque VALUE [for SECONDS]");
    ASSERT_ERR(h, "torque 1 for -2\n", 2, "the duration must be in (0, 1e6] s");
    ASSERT_ERR(h, "torque step 1 0 0.5 1\n", 2, "need 0 <= T0 < T1");
    ASSERT_ERR(h, "torque step 0 0 1\n", 2, "usage: torque step T0 H0 T1 H1");
    ASSERT_ERR(h, "torque off now\n", 2, "usage: torque off");
    ASSERT_ERR(h, "run -1\n", 2, "run -1: seconds must be in [0, 100000]");
    ASSERT_ERR(h, "run forever\n", 2, "run: 'forever' is not a finite number");
    ASSERT_ERR(h, "wait 1 2\n", 2, "usage: wait SECONDS");
    ASSERT_ERR(h, "wait until theta_dot <\n", 2, "expression ends too early");
    ASSERT_ERR(h, "log /nonexistent/dir/x.csv\n", 2, "cannot write '/nonexistent/dir/x.csv'");
    ASSERT_ERR(h, "log x.csv each 2\n", 2, "usage: log FILE [every SECONDS]");
    ASSERT_ERR(h, "expect speed > 1\n", 2, "unknown name 'speed'");
    ASSERT_ERR(h, "expect theta >> 1\n", 2, "m.rr:1: unexpected");
    ASSERT_ERR(h, "expect mean(theta_dot) > 0\n", 2, "no statistics window");
    ASSERT_ERR(h, "stats velocity\n", 2, "no window yet");
    ASSERT_ERR(h, "reset everything\n", 2, "usage: reset [all]");
    ASSERT_ERR(h, "echo {theta\n", 2, "'{' without '}'");
    ASSERT_ERR(h, "echo {speed}\n", 2, "unknown name 'speed'");
    ASSERT_ERR(h, "config /nonexistent.ini\n", 2, "/nonexistent.ini: cannot open");
    ASSERT_ERR(h, "help frobnicate\n", 2, "unknown command 'frobnicate'");
    harness_free(h);
}

/* Syntax errors anywhere in a file are found before its first line runs. */
static void test_parse_before_run(void **state)
{
    (void)state;
    Harness *h = harness_new();
    ASSERT_ERR(h, "set zeta 0.1\nrun 1\nexpect theta <\n", 2, "m.rr:3:");
    assert_true(h->sim.t == 0.0 && h->sim.robot.zeta == 0.8);
    ASSERT_ERR(h, "run 1\nrepeat 2\nrun 1\n", 2, "m.rr:2: 'repeat' opened here is never closed");
    ASSERT_ERR(h, "macro a\nrun 1\n", 2, "m.rr:1: 'macro' opened here is never closed");
    ASSERT_ERR(h, "run 1\nend\n", 2, "m.rr:2: 'end' without an open repeat or macro");
    ASSERT_ERR(h, "repeat 2\nmacro a\nend\nend\n", 2, "m.rr:2: a macro cannot be defined inside 'repeat' (opened at line 1)");
    ASSERT_ERR(h, "repeat lots\nend\n", 2, "repeat count 'lots' must be a whole number");
    ASSERT_ERR(h, "repeat 2000000\nend\n", 2, "from 0 to 1000000");
    ASSERT_ERR(h, "macro run\nend\n", 2, "'run' is a command; pick another macro name");
    ASSERT_ERR(h, "macro 9x\nend\n", 2, "must start with a letter");
    ASSERT_ERR(h, "macro a\nend\nmacro a\nend\n", 2, "m.rr:3: macro 'a' is defined twice");
    ASSERT_ERR(h, "echo \"a\n", 2, "m.rr:1: unclosed quote");
    assert_true(h->sim.t == 0.0);
    /* nothing was defined by the failed files */
    assert_null(interp_find_macro(&h->in, "a"));
    harness_free(h);
}

static void test_blocks_and_macros(void **state)
{
    (void)state;
    Harness *h = harness_new();
    assert_int_equal(run(h, "repeat 3\n  repeat 4\n    run 0.01\n  end\nend\nexpect t == 0.12 within 1e-12\n"), 0);
    assert_int_equal(run(h, "reset\nmacro kick\n  torque 1 for 0.1\n  run 0.5\nend\nkick\nkick\nexpect t == 1 within 1e-12\n"), 0);
    /* macros persist across files, like a session's definitions */
    assert_int_equal(run(h, "reset\nkick\nexpect t == 0.5 within 1e-12\n"), 0);
    assert_int_equal(run(h, "repeat 0\nrun 1\nend\necho zero\n"), 0);
    assert_non_null(strstr(h->out, "zero"));
    /* recursion is bounded with a clear error */
    ASSERT_ERR(h, "macro forever\nforever\nend\nforever\n", 2, "recursion deeper than 64 calls");
    assert_non_null(strstr(h->in.err, "m.rr:2:"));
    /* runaway loops are bounded */
    h->in.max_executed = 1000;
    h->in.executed = 0;
    ASSERT_ERR(h, "repeat 1000000\necho x\nend\n", 2, "runaway macro: more than 1000 commands");
    h->in.max_executed = 100000000L;
    /* an error inside a macro names the line and the call site */
    h->in.executed = 0;
    ASSERT_ERR(h, "macro bad\necho {mean(theta)}\nend\nrun 0.1\nbad\n", 2, "m.rr:2: echo: mean(): no statistics window");
    assert_non_null(strstr(h->in.err, "in macro 'bad' called at m.rr:5"));
    harness_free(h);
}

static void test_expect_and_wait(void **state)
{
    (void)state;
    Harness *h = harness_new();
    /* a failed expect names the line and the values, and the macro goes on */
    assert_int_equal(run(h, "expect theta > 1\necho after\nexpect t == 0\n"), 1);
    assert_non_null(strstr(h->errout, "m.rr:1: expect failed: theta > 1  [t = 0; theta = 0]"));
    assert_non_null(strstr(h->out, "after"));
    assert_int_equal(h->in.expect_failures, 1);
    /* and/or/not, arithmetic, within */
    assert_int_equal(run(h, "expect 1 < 2 and not 2 < 1 or 0\nexpect 2 * 3 - 1 == 5\nexpect 1 == 1.05 within 0.1\n"
                            "expect abs(-2) == 2 and sqrt(4) == 2 and deg(pi) == 180 within 1e-9\n"), 0);
    assert_int_equal(run(h, "expect 1 == 1.05\n"), 1);
    /* wait until stops on the condition, to the step */
    assert_int_equal(run(h, "reset\nset zeta 0\ntorque 1\nwait until gamma > 0.5 timeout 10\n"
                            "expect gamma > 0.5 and gamma < 0.51\nexpect t < 2\n"), 0);
    double t_hit = h->sim.t;
    assert_true(t_hit > 0.1);
    /* a timeout counts as a failed expectation */
    assert_int_equal(run(h, "reset\nwait until theta > 100 timeout 0.5\n"), 1);
    assert_non_null(strstr(h->errout, "m.rr:2: wait until theta > 100 : timed out after 0.5 s"));
    assert_true(fabs(h->sim.t - 0.5) < 1e-12);
    /* stats window */
    assert_int_equal(run(h, "reset\nset zeta 0\ntorque 1 for 1\nrun 2\nstats start\nrun 3\n"
                            "expect mean(theta_dot) < -1 and std(theta_dot) > 0.05 and ptp(energy) < 1e-9\n"
                            "expect min(t) > 2 and max(t) == 5 within 1e-9\nstats\n"),
                     0);
    assert_non_null(strstr(h->out, "window: 3000 samples"));
    harness_free(h);
}

static void test_echo_get_set_help(void **state)
{
    (void)state;
    Harness *h = harness_new();
    assert_int_equal(run(h, "set zeta 0.25\necho zeta is {zeta} and twice {2*zeta}\nget zeta\nget theta\nset zeta\n"), 0);
    assert_non_null(strstr(h->out, "zeta is 0.25 and twice 0.5"));
    assert_non_null(strstr(h->out, "zeta = 0.25\n"));
    assert_non_null(strstr(h->out, "theta = 0 rad"));
    assert_int_equal(run(h, "help\n"), 0);
    for (const Command *c = cmd_table; c->name; c++)
        assert_non_null(strstr(h->out, c->name));
    assert_int_equal(run(h, "set\n"), 0);
    assert_non_null(strstr(h->out, "zeta          = 0.25"));
    assert_non_null(strstr(h->out, "[0, 100]"));
    /* prefixes resolve when unambiguous */
    assert_int_equal(run(h, "ech ok\n"), 0);
    assert_non_null(strstr(h->out, "ok"));
    harness_free(h);
}

/* The dashboard registers its handlers in the one table (cmd_register): the dispatcher then calls
 * them with the row's arity checked, for the full name and a prefix alike; NULL restores the
 * row's own (headless) handler. */
static int registered_calls;
static CmdStatus registered_speed(CmdCtx *ctx, int argc, char **argv)
{
    (void)ctx;
    (void)argv;
    registered_calls += argc;
    return CMD_OK;
}

static void test_register_handler(void **state)
{
    (void)state;
    Harness *h = harness_new();
    assert_int_equal(cmd_register("no-such-command", registered_speed), -1);
    assert_int_equal(cmd_register("speed", registered_speed), 0);
    registered_calls = 0;
    assert_int_equal(run(h, "speed 2\nspee up\n"), 0);
    assert_int_equal(registered_calls, 4);
    assert_int_equal(run(h, "speed 1 2\n"), 2); /* arity from the table row, before the handler */
    assert_non_null(strstr(h->in.err, "usage: speed"));
    assert_int_equal(registered_calls, 4);
    assert_int_equal(cmd_register("speed", NULL), 0);
    assert_int_equal(run(h, "speed 2\n"), 0);
    assert_int_equal(registered_calls, 4);
    /* headless, the rows do what their help says: step runs N steps, record is refused */
    assert_int_equal(run(h, "step 3\n"), 0);
    assert_int_equal(h->sim.steps, 3);
    assert_int_equal(run(h, "record /tmp/x.rr\n"), 2);
    harness_free(h);
}

/* Every kind of name a command takes gets a suggestion when mistyped (issue 13: `set zeat 1`
 * got none): parameters, settings and their values, columns, models, presets, gaits, state
 * variables, turner positions, expression names, a command's own words. */
static void test_suggestions_for_every_kind_of_name(void **state)
{
    (void)state;
    static const char *const cases[][2] = {
        {"set zeat 1\n", "did you mean: zeta"},          {"set zeat\n", "did you mean: zeta"},
        {"get thta\n", "did you mean: theta"},           {"set variant thesys\n", "did you mean: thesis"},
        {"set integrator rk5\n", "did you mean: rk4"},   {"model tubez\n", "did you mean: tubes"},
        {"preset simulnk\n", "did you mean: simulink"}, {"gait forwrd\n", "did you mean: forward"},
        {"gait explain revers\n", "did you mean: reverse"}, {"state thta 1\n", "did you mean: theta"},
        {"turner hold centr\n", "did you mean: centre"}, {"torque of\n", "did you mean: off"},
        {"reset al\n", "did you mean: all"},             {"expect thta > 0\n", "did you mean: theta"},
        {"echo {thta_dot}\n", "did you mean: theta_dot"}, {"wait until thta > 1\n", "did you mean: theta"},
        {"stats strt\n", "did you mean: start"},
    };
    Harness *h = harness_new();
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int rc = run(h, cases[i][0]);
        if (rc != 2 || !strstr(h->in.err, cases[i][1]))
            fail_msg("%s -> %d '%s' (wanted '%s')", cases[i][0], rc, h->in.err, cases[i][1]);
    }
    harness_free(h);
}

static void test_log_csv(void **state)
{
    (void)state;
    Harness *h = harness_new();
    char path[128];
    snprintf(path, sizeof path, "/tmp/rr_log_%d.csv", (int)getpid());
    char text[400];
    snprintf(text, sizeof text, "torque 1 for 1\nlog %s every 0.1\nrun 1\nlog off\nrun 1\n", path);
    assert_int_equal(run(h, text), 0);
    FILE *fp = fopen(path, "r");
    assert_non_null(fp);
    char line[1024];
    assert_non_null(fgets(line, sizeof line, fp));
    assert_true(strncmp(line, "t,theta,theta_dot,gamma,gamma_dot,", 34) == 0);
    assert_non_null(strstr(line, ",tau,x,y,"));
    int rows = 0;
    double t = -1, last_t = -1;
    while (fgets(line, sizeof line, fp)) {
        assert_int_equal(sscanf(line, "%lf", &t), 1);
        if (rows > 0)
            assert_true(fabs(t - last_t - 0.1) < 1e-9);
        last_t = t;
        rows++;
    }
    fclose(fp);
    unlink(path);
    assert_int_equal(rows, 11); /* t = 0, 0.1, ... 1.0 */
    assert_true(fabs(last_t - 1.0) < 1e-9);
    harness_free(h);
}

/* `log FILE columns a,b,...`: in every model the header names those columns and the last row
 * reads back, bit for bit, to the simulation's own sample at the end of the run. */
static void test_log_columns_command(void **state)
{
    (void)state;
    Harness *h = harness_new();
    char path[128], text[400], line[1024];
    snprintf(path, sizeof path, "/tmp/rr_logc_%d.csv", (int)getpid());
    static const char *const models[] = {"analytic", "arm", "tubes"};
    static const int cols[] = {TM_T, TM_THETA_DOT, TM_X, TM_ENERGY, TM_YC};
    for (int m = 0; m < 3; m++) {
        snprintf(text, sizeof text,
                 "model %s\nset zeta 0.3\ntorque 1 for 1\nlog %s every 0.01 columns t,theta_dot,x,energy,yc force\n"
                 "run 0.2\n", models[m], path);
        assert_int_equal(run(h, text), 0);
        TmSample s;
        sim_sample(&h->sim, &s);
        assert_int_equal(run(h, "log off\n"), 0);
        FILE *fp = fopen(path, "r");
        assert_non_null(fp);
        assert_non_null(fgets(line, sizeof line, fp));
        assert_string_equal(line, "t,theta_dot,x,energy,yc\n");
        char last[1024] = "";
        int rows = 0;
        while (fgets(line, sizeof line, fp))
            rows++, snprintf(last, sizeof last, "%s", line);
        fclose(fp);
        assert_int_equal(rows, 21);
        char *p = last;
        for (int k = 0; k < 5; k++) {
            double v = strtod(p, &p);
            assert_true(*p == (k < 4 ? ',' : '\n'));
            p++;
            if (memcmp(&v, &s.v[cols[k]], sizeof v) != 0)
                fail_msg("model %s, column %s: the CSV reads back %.17g, the sample is %.17g", models[m],
                         telemetry_columns[cols[k]].name, v, s.v[cols[k]]);
        }
    }
    unlink(path);
    snprintf(text, sizeof text, "log %s columns t,thetta\n", path);
    ASSERT_ERR(h, text, 2, "unknown telemetry column 'thetta'");
    snprintf(text, sizeof text, "log %s digits 0\n", path);
    ASSERT_ERR(h, text, 2, "a whole number from 1 to 17");
    snprintf(text, sizeof text, "log %s digits 18\n", path);
    ASSERT_ERR(h, text, 2, "a whole number from 1 to 17");
    assert_int_equal(access(path, F_OK), -1); /* refused before anything was opened */
    harness_free(h);
}

/* `reset all` from a diverged state (NaN): the default model's scene must build, so the state is
 * zeroed before the model switch carries it over (the dashboard showed "tube model: cannot place
 * the bodies" and stayed in the analytic model). */
static void test_reset_all_from_a_diverged_state(void **state)
{
    (void)state;
    Harness *h = harness_new();
    h->sim.q[PL_THETA] = NAN;
    h->sim.q[PL_THETA_DOT] = INFINITY;
    assert_int_equal(run(h, "reset all\n"), 0);
    assert_string_equal(h->sim.model->name, SIM_DEFAULT_MODEL);
    for (int i = 0; i < PL_N; i++)
        assert_true(h->sim.q[i] == 0.0);
    assert_true(h->sim.t == 0.0);
    harness_free(h);
}

static void test_model_switch_refused(void **state)
{
    (void)state;
    Harness *h = harness_new();
    /* a model that does not exist is refused before anything runs; one that cannot take the robot
     * leaves the running one in place */
    const ModelOps *before = h->sim.model;
    int rc = run(h, "model analytic\nstate gamma 0.5\nmodel nosuch\n");
    assert_int_equal(rc, 2);
    assert_non_null(strstr(h->in.err, "m.rr:3: unknown model 'nosuch' (models: analytic, arm, tubes)"));
    assert_ptr_equal(h->sim.model, before);
    assert_true(h->sim.q[PL_GAMMA] == 0.0);
    rc = run(h, "model analytic\nstate gamma 0.5\nset R 0.3\nmodel tubes\n");
    assert_int_equal(rc, 2);
    assert_ptr_equal(h->sim.model, before);
    assert_true(h->sim.q[PL_GAMMA] == 0.5);
    assert_int_equal(run(h, "set R 0.36\n"), 0);
    assert_int_equal(run(h, "state phi 1\nexpect gamma == 1 - theta within 1e-12\n"), 0);
    harness_free(h);
}

/* ---- bad input (issue 10): nothing cut, NUL bytes, BOM, file size, every expression checked -- */

/* A scratch directory for files the tests write, removed at exit. */
static char scratch[64];

static void scratch_remove(void)
{
    DIR *d = opendir(scratch);
    if (d) {
        struct dirent *e;
        char path[400];
        while ((e = readdir(d)) != NULL) {
            snprintf(path, sizeof path, "%s/%s", scratch, e->d_name);
            if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
                unlink(path);
        }
        closedir(d);
    }
    rmdir(scratch);
}

static const char *scratch_dir(void)
{
    if (!scratch[0]) {
        snprintf(scratch, sizeof scratch, "/tmp/rr_test_script_XXXXXX");
        assert_non_null(mkdtemp(scratch));
        atexit(scratch_remove);
    }
    return scratch;
}

static void write_file(const char *path, const char *data, size_t len)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(data, 1, len, fp), len);
    assert_int_equal(fclose(fp), 0);
}

/* Text of a macro line: WORD1, then N blanks inside quotes, then the rest. */
static char *padded(const char *head, const char *quoted, int blanks, const char *tail)
{
    size_t n = strlen(head) + strlen(quoted) + (size_t)blanks + strlen(tail) + 8;
    char *s = malloc(n);
    assert_non_null(s);
    int k = snprintf(s, n, "%s\"%s", head, quoted);
    memset(s + k, ' ', (size_t)blanks);
    snprintf(s + k + blanks, n - (size_t)k - (size_t)blanks, "\"%s", tail);
    return s;
}

/* An expression is never cut: the whole of a long `expect`, `wait until` and the pre-run check
 * see the same text (before: expect kept 2047 characters, wait until 511, the check 1023). */
static void test_long_expressions_whole(void **state)
{
    (void)state;
    Harness *h = harness_new();
    /* 2500 blanks between "1" and "and 0": cut at 2047, the check read "1" and passed */
    char *text = padded("model analytic\nexpect ", "1", 2500, " and 0\n");
    assert_int_equal(run(h, text), 1);
    free(text);
    /* wait until with 600 blanks: cut at 511 it stopped as soon as t > 0.5 */
    text = padded("model analytic\nreset\nwait until ", "t > 0.5", 600, " and t > 1.5 timeout 3\nexpect t > 1.4\n");
    assert_int_equal(run(h, text), 0);
    free(text);
    /* a bad tail past 1023 characters is found before the first line runs */
    text = padded("echo first\nexpect ", "1", 1100, " and no_such_name\n");
    ASSERT_ERR(h, text, 2, "m.rr:2: unknown name 'no_such_name'");
    assert_null(strstr(h->out, "first"));
    free(text);
    /* echo prints the whole text */
    text = padded("echo ", "x", 3000, " y {1+1}\n");
    assert_int_equal(run(h, text), 0);
    assert_int_equal(strlen(h->out), 1 + 3000 + 4 + 1);
    assert_non_null(strstr(h->out, " y 2\n"));
    free(text);
    /* a name is never cut to fit either (before: 'unknown name' with its first 63 characters) */
    char longname[160];
    snprintf(longname, sizeof longname, "expect theta_%070d > 0\n", 0);
    ASSERT_ERR(h, longname, 2, "m.rr:1: a name of over 63 characters in expression");
    /* a line over the limit is refused with its length and the limit */
    text = padded("echo ", "", 3999, "\n");
    ASSERT_ERR(h, text, 2, "m.rr:1: line too long: 4006 characters (the limit is 4000)");
    free(text);
    harness_free(h);
}

/* The pre-run check parses every expression, echo's {EXPR} included. */
static void test_echo_checked_before_run(void **state)
{
    (void)state;
    Harness *h = harness_new();
    ASSERT_ERR(h, "echo first\necho value {no_such_name}\n", 2, "m.rr:2: echo: unknown name 'no_such_name'");
    assert_null(strstr(h->out, "first"));
    ASSERT_ERR(h, "echo first\necho {1 +}\n", 2, "m.rr:2:");
    assert_null(strstr(h->out, "first"));
    ASSERT_ERR(h, "echo first\necho {1\n", 2, "m.rr:2: echo: '{' without '}'");
    assert_null(strstr(h->out, "first"));
    assert_int_equal(run(h, "model analytic\necho {mean(theta)}\n"), 2); /* no window: found when it runs */
    harness_free(h);
}

/* LINE, third in a macro after an echo and a run, is refused before anything runs: exit 2 with
 * MSG (which names m.rr:3), nothing printed, no time passed. */
static void refused_before_run(Harness *h, const char *line, const char *msg)
{
    char text[256];
    snprintf(text, sizeof text, "echo first\nrun 0.01\n%s\n", line);
    ASSERT_ERR(h, text, 2, msg);
    assert_null(strstr(h->out, "first"));
    assert_true(h->sim.t == 0.0);
}

/* The numbers whose place the syntax fixes (the seconds of run and wait, the timeouts of `wait
 * until` and `step gait`) and set's pairs are checked before anything runs, with FILE:LINE: a
 * `wait until ... timeout abc` after a run used to be found only when it ran. */
static void test_numbers_checked_before_run(void **state)
{
    (void)state;
    Harness *h = harness_new();
    static const struct { const char *line, *msg; } bad[] = {
        {"wait until t > 1 timeout abc", "m.rr:3: wait ... timeout: 'abc' is not a finite number"},
        {"wait until t > 1 timeout inf", "m.rr:3: wait ... timeout: 'inf' is not a finite number"},
        {"run 1x", "m.rr:3: run: '1x' is not a finite number"},
        {"wait soon", "m.rr:3: wait: 'soon' is not a finite number"},
        {"step gait timeout 5s", "m.rr:3: step gait timeout: '5s' is not a finite number"},
        {"set R 0.3 r", "m.rr:3: set: 'r' has no value"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        refused_before_run(h, bad[i].line, bad[i].msg);
    }
    /* well-formed ones run; their bounds are the front end's, checked when they run */
    assert_int_equal(run(h, "wait until t > 0.005 timeout 0.1\nexpect t > 0.004\nrun 0\nwait 0.01\n"), 0);
    ASSERT_ERR(h, "echo first\nwait until t > 1 timeout -1\n", 2, "m.rr:2: wait: timeout must be in [0, 100000] s");
    assert_non_null(strstr(h->out, "first"));
    harness_free(h);
}

/* set, get, state, torque, model and preset: what their words say is checked before the run, with
 * the message the line gives when it runs (before: found only when the line ran, after the lines
 * before it); what depends on the run (the robot's consistency) is still checked when it runs. */
static void test_values_checked_before_run(void **state)
{
    (void)state;
    Harness *h = harness_new();
    static const struct { const char *line, *msg; } bad[] = {
        {"set zeat 1", "m.rr:3: unknown parameter 'zeat' (did you mean: zeta?)"},
        {"set zeat", "m.rr:3: set: unknown parameter 'zeat'"},
        {"set zeta abc", "m.rr:3: zeta: 'abc' is not a number"},
        {"set zeta -1", "m.rr:3: zeta = -1 is outside its range [0, 100] N m s/rad"},
        {"set zeta inf", "m.rr:3: zeta = inf is outside its range"},
        {"set dt 0.5", "m.rr:3: dt = 0.5 is outside its range"},
        {"set integrator rk5", "m.rr:3: integrator: 'rk5' is not one of rk4, dopri5"},
        {"set coupling twoway", "m.rr:3: coupling: 'twoway' is not one of one-way, two-way"},
        {"set turning yes", "m.rr:3: turning: 'yes' is not one of"},
        {"set R 0.3 R 0.2", "m.rr:3: set: pair 2 of 2 (R 0.2): R is given twice; nothing was set"},
        {"set zeta 0.1 mc x", "m.rr:3: set: pair 2 of 2 (mc x): mc: 'x' is not a number; nothing was set"},
        {"get thta", "m.rr:3: get: 'thta' is neither a parameter, a setting nor a telemetry column"},
        {"state thta 1", "m.rr:3: unknown state variable 'thta' (theta, theta_dot, gamma, gamma_dot, phi)"},
        {"state theta 2e6", "m.rr:3: state theta: 2e+06 is not a finite value within +-1e6"},
        {"state theta x", "m.rr:3: state: 'x' is not a finite number"},
        {"torque 1x", "m.rr:3: torque: '1x' is not a finite number"},
        {"torque 1e5", "m.rr:3: torque = 100000 is outside its range [-10000, 10000] N m"},
        {"torque 1 for -1", "m.rr:3: torque ... for -1: the duration must be in (0, 1e6] s"},
        {"torque 1 four 1", "m.rr:3: usage: torque VALUE [for SECONDS]"},
        {"torque off now", "m.rr:3: usage: torque off"},
        {"torque step 1 0 0.5 2", "m.rr:3: torque step: need 0 <= T0 < T1 (got T0 = 1, T1 = 0.5)"},
        {"torque step 0 0 1 x", "m.rr:3: torque step H1: 'x' is not a finite number"},
        {"model tube", "m.rr:3: unknown model 'tube' (models: analytic, arm, tubes) (did you mean: tubes?)"},
        {"preset adam", "m.rr:3: unknown preset 'adam'"},
        {"gait foward", "m.rr:3: gait: unknown gait 'foward' (gaits: forward reverse"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        refused_before_run(h, bad[i].line, bad[i].msg);
        /* the line says the same when it runs (typed on the command line) */
        char line[128];
        snprintf(line, sizeof line, "%s", bad[i].line);
        char *argv[16];
        char why[64];
        int argc = script_split(line, argv, 16, why, sizeof why);
        assert_int_equal(cmd_dispatch(&h->ctx, argc, argv), CMD_BAD_INPUT);
        if (!strstr(bad[i].msg + strlen("m.rr:3: "), h->ctx.err) && !strstr(h->ctx.err, bad[i].msg + strlen("m.rr:3: ")))
            fail_msg("'%s' runs with '%s', checked with '%s'", bad[i].line, h->ctx.err, bad[i].msg);
    }
    /* valid lines pass; the robot's consistency is the run's (a pair that fits only together) */
    assert_int_equal(run(h, "set zeta 0 integrator dopri5 coupling two-way turning on\nset R 0.3\nset r 0.26\n"
                            "get zeta\nget theta_dot\nstate phi 1\ntorque step 0 0 0.5 2 step 1 0 1.5 -2\n"
                            "torque -1 for 0.5\ntorque off\npreset adams\nmodel analytic\nreset all\nmodel analytic\n"), 0);
    ASSERT_ERR(h, "echo first\nset R 0.3\nrun 0.01\n", 2, "m.rr:3: the robot is not consistent");
    assert_non_null(strstr(h->out, "first"));
    assert_int_equal(run(h, "reset all\nmodel analytic\n"), 0);
    harness_free(h);
}

/* `set` lists every parameter and setting with its help text in one column (it followed ranges
 * of any width and names longer than the column: '[0.05, 5]  shell radius', 'liner_damping = 0.3') */
static void test_set_list_aligned(void **state)
{
    (void)state;
    Harness *h = harness_new();
    assert_int_equal(run(h, "set\n"), 0);
    static const char *const helps[] = {"shell radius", "shell mass", "shell inertia", "tube model: damping ratio",
                                        "physics step", "dopri5: relative tolerance", "model arm: the largest", NULL};
    long col = -1;
    for (int i = 0; helps[i]; i++) {
        const char *at = strstr(h->out, helps[i]);
        assert_non_null(at);
        const char *bol = at;
        while (bol > h->out && bol[-1] != '\n')
            bol--;
        if (col < 0)
            col = at - bol;
        if (at - bol != col)
            fail_msg("'%s' starts in column %ld, 'shell radius' in %ld", helps[i], (long)(at - bol), col);
    }
    harness_free(h);
}

/* A NUL byte is refused with its line and column (before: the text after it was never seen);
 * a UTF-8 byte-order mark is skipped. */
static void test_nul_and_bom(void **state)
{
    (void)state;
    Harness *h = harness_new();
    char path[128];
    snprintf(path, sizeof path, "%s/nul.rr", scratch_dir());
    write_file(path, "echo a\nech\0o b\nexpect 0\n", 24);
    assert_int_equal(interp_load_file(&h->in, path), -1);
    assert_non_null(strstr(h->in.err, "nul.rr:2: a NUL byte at column 4"));
    assert_false(interp_busy(&h->in));
    snprintf(path, sizeof path, "%s/bom.rr", scratch_dir());
    write_file(path, "\xEF\xBB\xBF" "echo bom ok\n", 15);
    h->out[0] = '\0';
    assert_int_equal(interp_load_file(&h->in, path), 0);
    assert_int_equal(interp_resume(&h->in), SCRIPT_DONE);
    assert_non_null(strstr(h->out, "bom ok"));
    harness_free(h);
}

/* Files up to 16 MiB load (before: 16 MiB - 1 byte was refused as over 16 MiB); one byte more is
 * refused, saying so. */
static void test_file_size_limit(void **state)
{
    (void)state;
    Harness *h = harness_new();
    const size_t limit = (size_t)16 << 20;
    char *big = malloc(limit + 2);
    assert_non_null(big);
    memset(big, '#', limit + 2);
    for (size_t i = 999; i < limit + 2; i += 1000)
        big[i] = '\n';
    char path[128];
    snprintf(path, sizeof path, "%s/big.rr", scratch_dir());
    size_t sizes[] = {limit - 1, limit, limit + 1};
    for (int k = 0; k < 3; k++) {
        write_file(path, big, sizes[k]);
        int rc = interp_load_file(&h->in, path);
        if (k < 2) {
            assert_int_equal(rc, 0);
            assert_int_equal(interp_resume(&h->in), SCRIPT_DONE);
        } else {
            assert_int_equal(rc, -1);
            assert_non_null(strstr(h->in.err, "over 16 MiB"));
        }
    }
    unlink(path);
    free(big);
    harness_free(h);
}

/* Playing a file again and again does not grow memory (before: every play kept its parsed program
 * until exit: a million plays of a 10-byte file took 802 MB), and a replayed file binds its macro
 * calls as freshly parsed. */
static void test_play_loop_memory(void **state)
{
    (void)state;
    Harness *h = harness_new();
    char small[128], lib[128], lib2[128], call[128], text[1024];
    snprintf(small, sizeof small, "%s/small.rr", scratch_dir());
    snprintf(lib, sizeof lib, "%s/lib.rr", scratch_dir());
    snprintf(lib2, sizeof lib2, "%s/lib2.rr", scratch_dir());
    snprintf(call, sizeof call, "%s/call.rr", scratch_dir());
    write_file(small, "run 0\n", 6);
    write_file(lib, "macro say\necho one\nend\nsay\n", 27);
    write_file(lib2, "macro say\necho two\nend\n", 23);
    write_file(call, "say\n", 4);
    snprintf(text, sizeof text, "model analytic\nrepeat 200\nplay %s\nplay %s\nend\n", small, lib);
    assert_int_equal(run(h, text), 0); /* warm up: the allocator's own first growth */
    struct mallinfo2 before = mallinfo2();
    snprintf(text, sizeof text, "repeat 20000\nplay %s\nplay %s\nend\n", small, lib);
    assert_int_equal(run(h, text), 0);
    struct mallinfo2 after = mallinfo2();
    long grown = (long)after.uordblks - (long)before.uordblks;
    print_message("      40000 plays: %ld bytes more in use, %d programs held\n", grown, h->in.nprogs);
    assert_true(grown < 64 * 1024);
    assert_true(h->in.nprogs <= 4);
    /* a cached program whose macro was redefined since binds to the new body */
    snprintf(text, sizeof text, "play %s\nplay %s\nplay %s\nplay %s\n", lib, call, lib2, call);
    assert_int_equal(run(h, text), 0);
    assert_non_null(strstr(h->out, "one\none\ntwo\n"));
    harness_free(h);
}

/* A macro that a played file defines is called on a later line (before: the pre-run check did not
 * know it and refused 'm' as an ambiguous prefix of model, macro, messages, and bound a name like
 * 'tor' to torque); a name no played file defines is still refused before anything runs. */
static void test_macro_of_played_file(void **state)
{
    (void)state;
    Harness *h = harness_new();
    char lib[160], mid[160], pipe_lib[160], text[1024];
    snprintf(lib, sizeof lib, "%s/plib.rr", scratch_dir());
    snprintf(mid, sizeof mid, "%s/pmid.rr", scratch_dir());
    const char *lib_text = "macro m\necho in m\nend\nmacro tor\necho in tor\nend\n";
    write_file(lib, lib_text, strlen(lib_text));
    snprintf(text, sizeof text, "play %s\n", lib);
    write_file(mid, text, strlen(text));
    snprintf(text, sizeof text, "model analytic\nplay %s\nm\ntor\nmacro go\nm\nend\ngo\n", lib);
    assert_int_equal(run(h, text), 0);
    assert_non_null(strstr(h->out, "in m\nin tor\nin m\n"));
    /* through a file that plays it in turn */
    interp_free(&h->in);
    interp_init(&h->in, &h->ctx);
    snprintf(text, sizeof text, "play %s\nm\n", mid);
    assert_int_equal(run(h, text), 0);
    assert_non_null(strstr(h->out, "in m\n"));
    /* a typo is still found before the run, and a call before the play is still a command prefix */
    interp_free(&h->in);
    interp_init(&h->in, &h->ctx);
    snprintf(text, sizeof text, "echo first\nplay %s\nmm\n", lib);
    ASSERT_ERR(h, text, 2, "m.rr:3: unknown command 'mm'");
    assert_null(strstr(h->out, "first"));
    snprintf(text, sizeof text, "echo first\nm\nplay %s\n", lib);
    ASSERT_ERR(h, text, 2, "m.rr:2: 'm' is ambiguous");
    assert_null(strstr(h->out, "first"));
    /* a played file that cannot be read: its play line says why, when it runs */
    snprintf(pipe_lib, sizeof pipe_lib, "%s/missing.rr", scratch_dir());
    snprintf(text, sizeof text, "echo first\nplay %s\nm\n", pipe_lib);
    ASSERT_ERR(h, text, 2, "m.rr:2: ");
    assert_non_null(strstr(h->in.err, "cannot open the macro file"));
    /* a played file that did not define the macro when the call runs */
    snprintf(text, sizeof text, "macro go\nm\nend\nplay %s\ngo\n", lib);
    interp_free(&h->in);
    interp_init(&h->in, &h->ctx);
    assert_int_equal(run(h, text), 2); /* m before the play in the file: a command prefix */
    harness_free(h);
}

/* Loads an INI file of TEXT; returns cmd_load_config's code, with its message in ERR. */
static int load_ini(Harness *h, const char *name, const char *text, size_t len, char *err, size_t errsz)
{
    char path[160];
    snprintf(path, sizeof path, "%s/%s", scratch_dir(), name);
    write_file(path, text, len);
    err[0] = '\0';
    return cmd_load_config(&h->sim, path, err, errsz);
}

#define ASSERT_INI_ERR(h, name, text, msg)                                                         \
    do {                                                                                           \
        char err_[800];                                                                            \
        int rc_ = load_ini((h), (name), (text), sizeof(text) - 1, err_, sizeof err_);              \
        if (rc_ != -1 || !strstr(err_, (msg)))                                                     \
            fail_msg("%s: rc %d, message '%s' lacks '%s'", (name), rc_, err_, (msg));              \
    } while (0)

/* INI errors name the line that is wrong, and say what is wrong with it. */
static void test_config_lines(void **state)
{
    (void)state;
    Harness *h = harness_new();
    char err[800];
    /* a syntax error, then a bad value: the syntax error's line with its own message */
    ASSERT_INI_ERR(h, "syntax_then_bad.ini", "[robot]\nthis is not ini\nMs = -3\n",
                   "syntax_then_bad.ini:2: not a valid INI line");
    /* a key before any section (before: "unknown section []") */
    ASSERT_INI_ERR(h, "bad_section.ini", "Ms = 3\n", "bad_section.ini:1: 'Ms = 3' is outside any section");
    /* a long comment line is one line (before: read as several, the error came lines later) */
    char text[1200];
    memset(text, ' ', sizeof text);
    memcpy(text, "[robot]\n;", 9);
    snprintf(text + 1000, sizeof text - 1000, "\nMs = -3\n");
    assert_int_equal(load_ini(h, "long.ini", text, strlen(text), err, sizeof err), -1);
    assert_non_null(strstr(err, "long.ini:3: Ms = -3 is outside its range"));
    /* nor is a long value cut: "5 ... x" is not a number (before: cut to "5" and taken) */
    memcpy(text, "[robot]\nzeta = 5", 16);
    memset(text + 16, ' ', 400);
    snprintf(text + 416, sizeof text - 416, "x\n");
    assert_int_equal(load_ini(h, "longvalue.ini", text, strlen(text), err, sizeof err), -1);
    assert_non_null(strstr(err, "longvalue.ini:2: zeta: '5"));
    /* an indented line is a line of its own, not the previous value's continuation */
    static const char indent[] = "[robot]\nzeta = 0.5\n[sim]\ndt = 5e-4\n   variant = thesis\n";
    assert_int_equal(load_ini(h, "indent.ini", indent, sizeof indent - 1, err, sizeof err), 0);
    assert_true(h->sim.robot.zeta == 0.5 && h->sim.cfg.dt == 5e-4);
    /* an unknown section is refused at its header, even with no keys under it */
    ASSERT_INI_ERR(h, "rbot.ini", "[robot]\nzeta = 0.5\n[rbot]\n", "rbot.ini:3: unknown section [rbot]");
    /* a robot that is inconsistent as a whole is reported at the last [robot] line */
    ASSERT_INI_ERR(h, "whole.ini", "[robot]\nR = 0.36\n; the tube outside the shell\nr = 0.5\n[sim]\ndt = 1e-3\n",
                   "whole.ini:4: ");
    /* a NUL byte is refused with its line and column; a byte-order mark is skipped */
    ASSERT_INI_ERR(h, "nul.ini", "[robot]\nzeta = 0.5\0\n", "nul.ini:2: a NUL byte at column 11");
    /* what the model refuses names the line too (before: the tube model's message alone) */
    assert_int_equal(run(h, "model tubes\n"), 0);
    ASSERT_INI_ERR(h, "fit.ini", "[robot]\nrc = 0.041\n", "fit.ini:2: tube model: the tube does not fit");
    assert_int_equal(run(h, "model analytic\n"), 0);
    static const char bom[] = "\xEF\xBB\xBF[robot]\nzeta = 0.25 ; comment\n";
    assert_int_equal(load_ini(h, "bom.ini", bom, sizeof bom - 1, err, sizeof err), 0);
    assert_true(h->sim.robot.zeta == 0.25);
    harness_free(h);
}

/* What is not a regular file is refused at once (before: /dev/zero hung at 100 % CPU, a
 * directory loaded nothing and succeeded), and the read is bounded. */
static void test_config_not_a_file(void **state)
{
    (void)state;
    Harness *h = harness_new();
    char err[800];
    alarm(20); /* a hang fails the test instead of stalling the suite */
    assert_int_equal(cmd_load_config(&h->sim, "/dev/zero", err, sizeof err), -1);
    assert_non_null(strstr(err, "/dev/zero: a character device, not a regular file"));
    assert_int_equal(cmd_load_config(&h->sim, "/dev/full", err, sizeof err), -1);
    assert_int_equal(cmd_load_config(&h->sim, scratch_dir(), err, sizeof err), -1);
    assert_non_null(strstr(err, "a directory, not a regular file"));
    char fifo[160];
    snprintf(fifo, sizeof fifo, "%s/fifo.ini", scratch_dir());
    assert_int_equal(mkfifo(fifo, 0600), 0);
    assert_int_equal(cmd_load_config(&h->sim, fifo, err, sizeof err), -1);
    assert_non_null(strstr(err, "a pipe, not a regular file"));
    unlink(fifo);
    size_t big = CMD_MAX_CONFIG + 1;
    char *text = malloc(big);
    assert_non_null(text);
    memset(text, ';', big);
    assert_int_equal(load_ini(h, "big.ini", text, big, err, sizeof err), -1);
    assert_non_null(strstr(err, "over 1 MiB"));
    free(text);
    alarm(0);
    harness_free(h);
}

/* A sandbox (the fuzz targets') confines file commands to plain names in the working directory,
 * where they work (before: every file command was refused, so the fuzzer never reached them). */
static void test_sandbox_files(void **state)
{
    (void)state;
    Harness *h = harness_new();
    char cwd[512];
    assert_non_null(getcwd(cwd, sizeof cwd));
    assert_int_equal(chdir(scratch_dir()), 0);
    write_file("s.ini", "[robot]\nzeta = 0.125\n", 21);
    write_file("s.rr", "echo played\n", 12);
    h->ctx.sandbox = true;
    assert_int_equal(run(h, "model analytic\nconfig s.ini\nplay s.rr\nlog s.csv\nrun 0.01\nlog off\n"), 0);
    assert_true(h->sim.robot.zeta == 0.125);
    assert_non_null(strstr(h->out, "played"));
    assert_int_equal(access("s.csv", F_OK), 0);
    ASSERT_ERR(h, "log /tmp/s.csv\n", 2, "log: in this sandbox a file is a plain name in the working directory");
    ASSERT_ERR(h, "play ../s.rr\n", 2, "not '../s.rr'");
    ASSERT_ERR(h, "play -\n", 2, "not '-'");
    ASSERT_ERR(h, "config ..\n", 2, "not '..'");
    assert_int_equal(chdir(cwd), 0);
    harness_free(h);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_split),
        cmocka_unit_test(test_every_command_arity),
        cmocka_unit_test(test_lists_from_tables),
        cmocka_unit_test(test_settings_table),
        cmocka_unit_test(test_command_errors),
        cmocka_unit_test(test_parse_before_run),
        cmocka_unit_test(test_blocks_and_macros),
        cmocka_unit_test(test_expect_and_wait),
        cmocka_unit_test(test_echo_get_set_help),
        cmocka_unit_test(test_register_handler),
        cmocka_unit_test(test_suggestions_for_every_kind_of_name),
        cmocka_unit_test(test_log_csv),
        cmocka_unit_test(test_log_columns_command),
        cmocka_unit_test(test_model_switch_refused),
        cmocka_unit_test(test_reset_all_from_a_diverged_state),
        cmocka_unit_test(test_long_expressions_whole),
        cmocka_unit_test(test_echo_checked_before_run),
        cmocka_unit_test(test_numbers_checked_before_run),
        cmocka_unit_test(test_values_checked_before_run),
        cmocka_unit_test(test_set_list_aligned),
        cmocka_unit_test(test_nul_and_bom),
        cmocka_unit_test(test_file_size_limit),
        cmocka_unit_test(test_play_loop_memory),
        cmocka_unit_test(test_macro_of_played_file),
        cmocka_unit_test(test_config_lines),
        cmocka_unit_test(test_config_not_a_file),
        cmocka_unit_test(test_sandbox_files),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* The model interface (model.h, models.h): a model defined here, in the test, plugs in through the
 * registry alone (sim.c unchanged) and runs as the built-in ones do: steps, `model` switches that
 * carry the planar state, state set by hand, its flags asked by the simulation, typed gates and
 * ports, sensors, the `gate` description, the watchdog's model check, and the commands and
 * messages that list the models.  docs/models.md "Adding a model" gives the steps. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "gaits.h"
#include "model.h"
#include "models.h"
#include "script.h"
#include "shadow.h"
#include "sim.h"

#include "support.h"

/* ---- "rigid": the whole robot as one rigid ball, the core locked at the shell's centre -------- */

/* A toy with the tube model's actuator and sensor operations: it rolls without friction at the
 * speed it was given (the drive torque is internal to a rigid body), remembers the gates and
 * ports it is set to, and reports the rolling angle through its IMU. */
typedef struct Rigid {
    TnGate gate[TN_NJ];
    TnPort port[TN_NJ];
    Sensors sens;
    long steps;            ///< steps taken since built
    double last_q_theta;   ///< the generalized force of the last step's input, N m
    const Drive *last_drive;
} Rigid;

static int rigid_built, rigid_destroyed;
static bool rigid_fail_check; ///< its watchdog check fails (a state it cannot hold)

/* J about the contact point: the shell, the core at its centre */
static double rigid_inertia(const Robot *rb)
{
    return rb->Is + rb->Ic + (rb->Ms + rb->mc) * rb->R * rb->R;
}

static int rigid_init(ModelCtx *mc, char *err, size_t errsz)
{
    Rigid *m = calloc(1, sizeof *m);
    if (!m) {
        snprintf(err, errsz, "rigid: out of memory");
        return -1;
    }
    for (int j = 0; j < TN_NJ; j++)
        m->gate[j] = TN_GATE_I;
    sensors_init(&m->sens, SENSOR_SEED);
    mc->q[PL_GAMMA] = mc->q[PL_GAMMA_DOT] = 0.0; /* locked */
    mc->data = m;
    rigid_built++;
    return 0;
}

static void rigid_destroy(ModelCtx *mc)
{
    free(mc->data);
    mc->data = NULL;
    rigid_destroyed++;
}

static int rigid_step(ModelCtx *mc, double dt, const ModelInput *in, char *err, size_t errsz)
{
    (void)err, (void)errsz;
    Rigid *m = mc->data;
    mc->q[PL_THETA] += mc->q[PL_THETA_DOT] * dt;
    mc->q[PL_GAMMA] = mc->q[PL_GAMMA_DOT] = 0.0;
    m->sens.att = mc->q[PL_THETA];
    m->sens.rate = mc->q[PL_THETA_DOT];
    m->steps++;
    m->last_q_theta = in->q_theta;
    m->last_drive = in->drive;
    return 0;
}

static int rigid_sync(ModelCtx *mc, char *err, size_t errsz)
{
    (void)err, (void)errsz;
    mc->q[PL_GAMMA] = mc->q[PL_GAMMA_DOT] = 0.0;
    return 0;
}

static void rigid_fill(const ModelCtx *mc, TmSample *s)
{
    const Robot *rb = mc->robot;
    s->v[TM_X] = s->v[TM_XC] = rb->R * mc->q[PL_THETA];
    s->v[TM_Y] = s->v[TM_YC] = rb->R;
    s->v[TM_V] = rb->R * mc->q[PL_THETA_DOT];
    s->v[TM_ENERGY] = 0.5 * rigid_inertia(rb) * mc->q[PL_THETA_DOT] * mc->q[PL_THETA_DOT];
}

static int rigid_check(const ModelCtx *mc, const TmSample *s, char *err, size_t errsz)
{
    (void)s;
    if (!rigid_fail_check)
        return 0;
    snprintf(err, errsz, "t = %.6g s: the rigid model cannot hold this", *mc->t);
    return -1;
}

static int rigid_set_gate(ModelCtx *mc, int j, TnGate fn, char *err, size_t errsz)
{
    (void)err, (void)errsz;
    ((Rigid *)mc->data)->gate[j] = fn;
    return 0;
}

static int rigid_set_port(ModelCtx *mc, int i, TnPort mode, char *err, size_t errsz)
{
    (void)err, (void)errsz;
    ((Rigid *)mc->data)->port[i] = mode;
    return 0;
}

static const Sensors *rigid_sensors(const ModelCtx *mc)
{
    return mc->data ? &((const Rigid *)mc->data)->sens : NULL;
}

static int rigid_describe(const ModelCtx *mc, const char *what, char *buf, size_t bufsz, char *err, size_t errsz)
{
    (void)what, (void)err, (void)errsz;
    const Rigid *m = mc->data;
    snprintf(buf, bufsz, "rigid: G1 %s P1 %s", tn_gate_fn_name(m->gate[0]), tn_port_mode_name(m->port[0]));
    return 0;
}

static const ModelOps rigid_model_ops = {
    .name = "rigid",
    .help = "test: the robot as one rigid ball rolling at its speed",
    .flags = MODEL_HAS_TUBES,
    .init = rigid_init,
    .destroy = rigid_destroy,
    .step = rigid_step,
    .sync_state = rigid_sync,
    .fill = rigid_fill,
    .check = rigid_check,
    .set_gate = rigid_set_gate,
    .set_port = rigid_set_port,
    .sensors = rigid_sensors,
    .describe = rigid_describe,
};

static int setup(void **state)
{
    (void)state;
    if (!sim_model_find("rigid") && sim_model_register(&rigid_model_ops) != 0)
        return -1;
    rigid_fail_check = false;
    return 0;
}

static const Rigid *rigid_of(const Sim *sim)
{
    assert_ptr_equal(sim->model, &rigid_model_ops);
    return sim->mc.data;
}

/* ---- the registry ------------------------------------------------------------------------ */

static void test_registry(void **state)
{
    (void)state;
    assert_ptr_equal(sim_model_find("rigid"), &rigid_model_ops);
    assert_int_equal(sim_model_register(&rigid_model_ops), -1); /* the name is taken */
    ModelOps same_name = {.name = "analytic"};
    assert_int_equal(sim_model_register(&same_name), -1);
    int n = 0;
    while (sim_models[n])
        n++;
    assert_ptr_equal(sim_models[n - 1], &rigid_model_ops); /* after the built-in ones */
    assert_string_equal(sim_models[0]->name, "analytic");
    assert_ptr_equal(sim_model_with(MODEL_HAS_TUBES), sim_model_find("tubes")); /* the first with tubes */
}

/* ---- steps, switches, state ---------------------------------------------------------------- */

static void test_steps_and_switches(void **state)
{
    (void)state;
    Sim sim;
    char err[512];
    start_model(&sim, "analytic", NULL);
    must(sim_set_state(&sim, "theta_dot", 2.0, err, sizeof err), "state", err);
    int built = rigid_built, destroyed = rigid_destroyed;
    must(sim_set_model(&sim, "rigid", err, sizeof err), "model rigid", err);
    assert_int_equal(rigid_built, built + 1);
    assert_true(sim.q[PL_THETA_DOT] == 2.0); /* carried over */
    unsigned long gen = sim.model_gen;
    run(&sim, 0.5);
    assert_int_equal(rigid_of(&sim)->steps, 500);
    assert_true(fabs(sim.q[PL_THETA] - 1.0) < 1e-12);
    assert_true(rigid_of(&sim)->last_drive == &sim.drive); /* the drive reaches the model */
    assert_true(rigid_of(&sim)->last_q_theta == 0.0);      /* no coupling force yet */
    TmSample s = sample(&sim);
    assert_true(s.v[TM_X] == sim.robot.R * sim.q[PL_THETA]); /* the model's own column */
    assert_true(s.v[TM_THETA] == sim.q[PL_THETA]);           /* sim's */
    assert_true(s.v[TM_T] == sim.t);
    /* `state` goes through the model's sync_state: the core stays locked */
    must(sim_set_state(&sim, "gamma", 0.3, err, sizeof err), "state", err);
    assert_true(sim.q[PL_GAMMA] == 0.0);
    /* a `set` rebuilds its scene: a new generation */
    must(sim_set(&sim, "Ms", "3", err, sizeof err), "set Ms", err);
    assert_true(sim.model_gen > gen);
    assert_true(sim.q[PL_THETA_DOT] == 2.0);
    /* reset rebuilds it at rest */
    must(sim_reset(&sim, err, sizeof err), "reset", err);
    assert_true(sim.t == 0.0 && sim.q[PL_THETA] == 0.0);
    assert_int_equal(rigid_of(&sim)->steps, 0);
    /* and back: the rigid model's data is freed, the analytic model goes on from its state */
    must(sim_set_state(&sim, "theta_dot", 1.0, err, sizeof err), "state", err);
    destroyed = rigid_destroyed;
    must(sim_set_model(&sim, "analytic", err, sizeof err), "model analytic", err);
    assert_int_equal(rigid_destroyed, destroyed + 1);
    assert_null(sim.mc.data);
    assert_true(sim.q[PL_THETA_DOT] == 1.0);
    run(&sim, 0.1);
    sim_free(&sim);
    assert_int_equal(rigid_built - rigid_destroyed, 0); /* every scene built was freed */
}

/* ---- flags, actuators, sensors ------------------------------------------------------------- */

static void test_flags_gates_sensors(void **state)
{
    (void)state;
    Sim sim;
    char err[512], buf[256];
    start_model(&sim, "analytic", NULL);
    assert_false(sim_model_flags(&sim) & MODEL_HAS_TUBES);
    assert_false(sim_has_gates(&sim));
    assert_int_equal(sim_set_gate(&sim, 0, TN_GATE_II, err, sizeof err), -1);
    assert_string_equal(err, "gate: the analytic model has no gates or ports: they need `model tubes`");
    /* the analytic model steps the 3D model itself only in two-way coupling: a per-instance flag */
    assert_false(sim_model_flags(&sim) & MODEL_OWN_3D);
    must(sim_set(&sim, "coupling", "two-way", err, sizeof err), "coupling", err);
    assert_true(sim_model_flags(&sim) & MODEL_OWN_3D);
    must(sim_set(&sim, "variant", "thesis", err, sizeof err), "variant", err);
    assert_false(sim_model_flags(&sim) & MODEL_OWN_3D);

    must(sim_set_model(&sim, "rigid", err, sizeof err), "model rigid", err);
    assert_true(sim_model_flags(&sim) & MODEL_HAS_TUBES);
    assert_false(sim_model_flags(&sim) & MODEL_OWN_3D);
    assert_true(sim_has_gates(&sim));
    gate(&sim, "G3", "III");
    port(&sim, "P1", "I");
    assert_int_equal(rigid_of(&sim)->gate[2], TN_GATE_III);
    assert_int_equal(rigid_of(&sim)->port[0], TN_PORT_I);
    must(sim_describe_gates(&sim, "gate", buf, sizeof buf, err, sizeof err), "describe", err);
    assert_string_equal(buf, "rigid: G1 I P1 I");
    must(sim_set_state(&sim, "theta_dot", 3.0, err, sizeof err), "state", err);
    run(&sim, 0.2);
    SensorView v;
    assert_true(sim_sensor_view(&sim, &v));
    assert_true(v.att == sim.q[PL_THETA] && v.rate == 3.0); /* its IMU, through the one sensor path */
    /* a gated model can run a gait: the gaits ask the flags and the typed setters, not the name */
    must(gaits_start(&sim, "forward", NULL, err, sizeof err), "gait forward", err);
    run(&sim, 0.2);
    GaitStatus st;
    gaits_status(&sim, &st);
    assert_non_null(st.def);
    assert_string_equal(st.def->name, "forward");
    sim_free(&sim);
}

/* The watchdog runs the model's own check (ModelOps.check) and stops the run with its message. */
static void test_watchdog_runs_the_model_check(void **state)
{
    (void)state;
    Sim sim;
    char err[512];
    start_model(&sim, "rigid", NULL);
    run(&sim, 0.05);
    rigid_fail_check = true;
    SimStatus st = sim_run(&sim, 0.05, err, sizeof err);
    assert_int_equal(st, SIM_INVALID);
    assert_non_null(strstr(err, "the rigid model cannot hold this"));
    assert_true(sim.watch.stopped);
    rigid_fail_check = false;
    sim_free(&sim);
}

/* ---- the commands: `model`, `help model`, `gate`, the shadow beside it ------------------------ */

static void print_into(void *user, OutKind kind, const char *text)
{
    char *buf = user;
    (void)kind;
    size_t len = strlen(buf);
    snprintf(buf + len, 8192 - len, "%s\n", text);
}

static void test_commands(void **state)
{
    (void)state;
    static char out[8192];
    Sim sim;
    char err[512];
    must(sim_init(&sim, err, sizeof err), "sim_init", err);
    CmdCtx ctx = {.sim = &sim, .print = print_into, .print_user = out, .max_run_s = 1e5};
    Interp in;
    interp_init(&in, &ctx);
    out[0] = '\0';
    const char *text = "model\n"
                       "model rigid\n"
                       "state theta_dot 1\n"
                       "shadow analytic\n"
                       "gate G2 III\n"
                       "gate\n"
                       "step 100\n"
                       "expect theta == 0.1 within 1e-12\n"
                       "expect x == R * theta\n";
    assert_int_equal(interp_load(&in, "m.rr", text), 0);
    ScriptStatus st;
    while ((st = interp_resume(&in)) == SCRIPT_ADVANCE)
        assert_int_not_equal(interp_advance(&in, 1e300), ADV_ERROR);
    assert_int_equal(st, SCRIPT_DONE);
    assert_int_equal(in.expect_failures, 0);
    /* an unknown model is refused before the run, naming the registered ones */
    assert_int_equal(interp_load(&in, "m.rr", "model wheels\n"), -1);
    assert_non_null(strstr(in.err, "m.rr:1: unknown model 'wheels' (models: analytic, arm, tubes, rigid)"));
    assert_non_null(strstr(out, "  rigid     test: the robot as one rigid ball")); /* `model` lists it */
    assert_non_null(strstr(out, "rigid: G1 I P1 O"));
    assert_int_equal(rigid_of(&sim)->gate[1], TN_GATE_III);
    /* beside a model with tubes the shadow is fed the core's angle: the flag, not the name */
    assert_int_equal(shadow_kind(&sim), SHADOW_ANALYTIC);
    assert_true(shadow_fed_angle(&sim));
    interp_free(&in);
    sim_free(&sim);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_registry, setup),
        cmocka_unit_test_setup(test_steps_and_switches, setup),
        cmocka_unit_test_setup(test_flags_gates_sensors, setup),
        cmocka_unit_test_setup(test_watchdog_runs_the_model_check, setup),
        cmocka_unit_test_setup(test_commands, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

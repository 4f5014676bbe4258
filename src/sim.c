#include "sim.h"

#include "coupling.h"
#include "numfmt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RING_CAPACITY 16384

static void turning_reset(Sim *sim);
static int turning_step(Sim *sim, const double *q0, double dt, char *err, size_t errsz);
static bool turning_couple(Sim *sim, ModelInput *in, double dt);
static void turning_check_apart(Sim *sim);
static void turning_fill(const Sim *sim, TmSample *s);
static int sync_shadow(Sim *sim, char *err, size_t errsz);

/* ---- the model ----------------------------------------------------------------------------- */

/* The model's context points into the Sim (model.h): set once, at sim_init. */
static void bind_model_ctx(Sim *sim)
{
    ModelCtx *mc = &sim->mc;
    mc->robot = &sim->robot;
    mc->cfg = &sim->cfg;
    mc->adaptive = &sim->cfg.adaptive;
    mc->coef = &sim->coef;
    mc->q = sim->q;
    mc->t = &sim->t;
    mc->work = &sim->work;
    mc->dissipated = &sim->dissipated;
    mc->warn = &sim->warn;
    mc->watch = &sim->watch;
    mc->turn = &sim->turn;
    mc->turn_in = &sim->turn_in;
}

unsigned sim_model_flags(const Sim *sim)
{
    return model_flags(&sim->mc);
}

/* Every (re)build of a model's scene goes through here: a new generation, even when it fails
 * (the old scene is gone either way). */
static int build_model(Sim *sim, const ModelOps *m, char *err, size_t errsz)
{
    sim->model_gen++;
    sim->mc.model = m;
    return m->init(&sim->mc, err, errsz);
}

static void destroy_model(Sim *sim)
{
    if (sim->model->destroy)
        sim->model->destroy(&sim->mc);
}

/* ---- settings -------------------------------------------------------------------------- */

SimConfig sim_config_default(void)
{
    return (SimConfig){
        .dt = 1e-3,
        .integrator = ODE_RK4,
        .adaptive = ode_adaptive_default(),
        .variant = PLANAR_CONSISTENT,
        .expect_tol = 1e-6,
        .ring_dt = 0.01,
        .arm_substep = 1e-4,
        .turning = true,
    };
}

static const char *const switch_names[] = {"off", "on", NULL};
static const char *const coupling_names[] = {[SIM_COUPLE_ONE_WAY] = "one-way", [SIM_COUPLE_TWO_WAY] = "two-way", NULL};

#define CFG(f) offsetof(SimConfig, f)
const SimSetting sim_settings[] = {
    {"dt", SIM_SET_REAL, "s", 1e-6, 0.01, NULL, CFG(dt), "physics step"},
    {"variant", SIM_SET_CHOICE, NULL, 0, 0, planar_variant_names, CFG(variant),
     "analytic model: the kinematically consistent derivation or the thesis's equations as published"},
    {"integrator", SIM_SET_CHOICE, NULL, 0, 0, ode_method_names, CFG(integrator),
     "analytic and 3D turning models: fixed-step RK4 or adaptive Dormand-Prince (rtol, atol)"},
    {"rtol", SIM_SET_REAL, "", 1e-14, 1e-2, NULL, CFG(adaptive.rtol), "dopri5: relative tolerance"},
    {"atol", SIM_SET_REAL, "", 1e-16, 1e-2, NULL, CFG(adaptive.atol), "dopri5: absolute tolerance"},
    {"tol", SIM_SET_REAL, "", 0.0, 1e6, NULL, CFG(expect_tol), "default tolerance of `expect a == b`"},
    {"ring_dt", SIM_SET_REAL, "s", 1e-6, 10.0, NULL, CFG(ring_dt), "time between the dashboard's samples"},
    {"turning", SIM_SET_SWITCH, NULL, 0, 0, switch_names, CFG(turning),
     "the 3D turning model beside the planar one (off: the path is a straight line along X)"},
    {"coupling", SIM_SET_CHOICE, NULL, 0, 0, coupling_names, CFG(coupling),
     "planar and 3D turning models: one-way (the planar model prescribes the forwarder core) or two-way "
     "(the core feels the lean, the turn and the turner core's mass: analytic, consistent: the 3D model moves "
     "the core and the planar state is read back; arm, tubes: the 3D effects act on the Box2D bodies as two "
     "generalized forces, whose work counts in `work`; analytic, thesis: one-way)"},
    {"arm_substep", SIM_SET_REAL, "s", 1e-6, 0.01, NULL, CFG(arm_substep),
     "model arm: the largest Box2D step (a physics step takes ceil(dt / arm_substep))"},
    {NULL, 0, NULL, 0, 0, NULL, 0, NULL},
};
#undef CFG
/* a SIM_SET_CHOICE value is read and written as an int */
_Static_assert(sizeof(OdeMethod) == sizeof(int) && sizeof(PlanarVariant) == sizeof(int) && sizeof(SimCoupling) == sizeof(int),
               "enum settings are ints");

const SimSetting *sim_setting_find(const char *name)
{
    for (const SimSetting *s = sim_settings; s->name; s++)
        if (strcmp(s->name, name) == 0)
            return s;
    return NULL;
}

void sim_setting_format(const SimConfig *cfg, const SimSetting *s, char *buf, size_t bufsz)
{
    const char *field = (const char *)cfg + s->offset;
    if (s->kind == SIM_SET_REAL) {
        double v;
        memcpy(&v, field, sizeof v);
        char num[NUMFMT_MAX]; /* to the last bit: a recording sets it back */
        numfmt_double(num, v, 0);
        snprintf(buf, bufsz, "%s", num);
    } else if (s->kind == SIM_SET_CHOICE) {
        int v;
        memcpy(&v, field, sizeof v);
        snprintf(buf, bufsz, "%s", s->choices[v]);
    } else {
        bool v;
        memcpy(&v, field, sizeof v);
        snprintf(buf, bufsz, "%s", s->choices[v]);
    }
}

/* Samples fall on the step counts that are multiples of their period; sim_step compares with the
 * next one instead of dividing each step. */
static long next_multiple(long steps, long every)
{
    return (steps / every + 1) * every;
}

/* Log rows: at the end of the first step at or after each multiple of every_s, counted from t = 0,
 * with a hair of slack so that ten steps of 1 ms reach 0.01. */
#define LOG_SLACK 1e-6 /* of a step */

static double log_next_after(const Sim *sim)
{
    double every = sim->log.every_s;
    if (!(every > 0.0))
        return -HUGE_VAL; /* every step */
    return (floor((sim->t + LOG_SLACK * sim->cfg.dt) / every) + 1.0) * every;
}

static void sim_refresh(Sim *sim)
{
    sim->coef = planar_coef(&sim->robot, sim->cfg.variant);
    long every = lround(sim->cfg.ring_dt / sim->cfg.dt);
    sim->ring_every = every < 1 ? 1 : every;
    sim->ring_next = next_multiple(sim->steps, sim->ring_every);
}

/* Keeps t exact across a change of dt: t = t_base + (steps - steps_base) dt. */
static void sim_rebase_time(Sim *sim)
{
    sim->t_base = sim->t;
    sim->steps_base = sim->steps;
}

static int parse_number(const char *s, double *out)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end != '\0')
        return -1;
    *out = v;
    return 0;
}

static int set_range(const char *name, const char *text, double lo, double hi, const char *unit, double *out,
                     char *err, size_t errsz)
{
    double v;
    if (parse_number(text, &v) != 0) {
        snprintf(err, errsz, "%s: '%s' is not a number", name, text);
        return -1;
    }
    if (!isfinite(v) || v < lo || v > hi) {
        snprintf(err, errsz, "%s = %s is outside its range [%g, %g] %s", name, text, lo, hi, unit);
        return -1;
    }
    *out = v;
    return 0;
}

/* "a, b or c" from a NULL-ended list */
static void join_choices(const char *const *names, char *buf, size_t bufsz)
{
    size_t len = 0;
    buf[0] = '\0';
    for (int i = 0; names[i] && len < bufsz; i++)
        len += (size_t)snprintf(buf + len, bufsz - len, "%s%s", i ? ", " : "", names[i]);
}

int sim_config_set(SimConfig *cfg, const char *name, const char *value, char *err, size_t errsz)
{
    const SimSetting *s = sim_setting_find(name);
    if (!s) {
        snprintf(err, errsz, "unknown parameter '%s'", name);
        return -1;
    }
    char *field = (char *)cfg + s->offset;
    if (s->kind == SIM_SET_REAL) {
        double v;
        if (set_range(name, value, s->min, s->max, s->unit, &v, err, errsz))
            return -1;
        memcpy(field, &v, sizeof v);
        return 0;
    }
    for (int i = 0; s->choices[i]; i++) {
        if (strcmp(value, s->choices[i]) == 0) {
            if (s->kind == SIM_SET_CHOICE)
                memcpy(field, &i, sizeof i);
            else
                *(bool *)field = i != 0;
            return 0;
        }
    }
    char list[128];
    join_choices(s->choices, list, sizeof list);
    snprintf(err, errsz, "%s: '%s' is not one of %s", name, value, list);
    return -1;
}

/* Settings that change no physics: the expect tolerance and the dashboard's sample time. */
static bool setting_is_physics(const SimSetting *s)
{
    return strcmp(s->name, "tol") != 0 && strcmp(s->name, "ring_dt") != 0;
}

/* Does going from a to b change a setting the models step with?  Read through the settings table
 * (each value as `set` takes it back: exact), so a new setting is counted without an edit here. */
static bool physics_changed(const SimConfig *a, const SimConfig *b)
{
    for (const SimSetting *s = sim_settings; s->name; s++) {
        if (!setting_is_physics(s))
            continue;
        char va[64], vb[64];
        sim_setting_format(a, s, va, sizeof va);
        sim_setting_format(b, s, vb, sizeof vb);
        if (strcmp(va, vb) != 0)
            return true;
    }
    return false;
}

void sim_apply_config(Sim *sim, const SimConfig *cfg)
{
    if (cfg->dt != sim->cfg.dt) {
        sim_rebase_time(sim);
        watch_rebase(&sim->watch); /* the tube model's liner stiffness follows dt */
    }
    bool physics = physics_changed(&sim->cfg, cfg);
    sim->cfg = *cfg;
    sim_refresh(sim);
    char ignore[256]; /* the shadow's model stood with these settings' robot: a rebuild holds */
    if (physics) /* `set tol` mid-comparison must not start the shadow again */
        sync_shadow(sim, ignore, sizeof ignore);
}

int sim_set(Sim *sim, const char *name, const char *value, char *err, size_t errsz)
{
    const char *pair[2] = {name, value};
    return sim_set_many(sim, 1, pair, NULL, err, errsz);
}

int sim_set_pairs(Robot *robot, SimConfig *cfg, int n, const char *const *pairs, int *bad, unsigned *what, char *err,
                  size_t errsz)
{
    if (what)
        *what = 0;
    for (int i = 0; i < n; i++) {
        const char *name = pairs[2 * i], *value = pairs[2 * i + 1];
        if (bad)
            *bad = i;
        for (int j = 0; j < i; j++)
            if (strcmp(pairs[2 * j], name) == 0) {
                snprintf(err, errsz, "%s is given twice", name);
                return -1;
            }
        if (robot_param_find(name)) {
            double v;
            if (parse_number(value, &v) != 0) {
                snprintf(err, errsz, "%s: '%s' is not a number", name, value);
                return -1;
            }
            if (robot_set(robot, name, v, err, errsz) != 0)
                return -1; /* out of its range */
            if (what)
                *what |= SIM_SET_ROBOT;
        } else if (sim_config_set(cfg, name, value, err, errsz) != 0) {
            return -1;
        } else if (what) {
            *what |= SIM_SET_SETTINGS;
        }
    }
    return 0;
}

int sim_set_many(Sim *sim, int n, const char *const *pairs, int *bad, char *err, size_t errsz)
{
    /* every pair into copies first: a bad one changes nothing */
    Robot next = sim->robot;
    SimConfig cfg = sim->cfg;
    unsigned what;
    if (sim_set_pairs(&next, &cfg, n, pairs, bad, &what, err, errsz) != 0)
        return -1;
    bool robot = what & SIM_SET_ROBOT, settings = what & SIM_SET_SETTINGS;
    if (robot) {
        /* Consistency (the tube fits in the shell...) is checked once, on the whole group, and
         * where the robot is used, so that settings can come in any order: `set R 0.3` then
         * `set r 0.26` is a valid pair. */
        char why[sizeof sim->robot_why];
        if (sim_set_robot(sim, &next, why, sizeof why) != 0) {
            sim->robot = next; /* kept; the scene stays the last consistent robot's */
            sim->robot_pending = true;
            snprintf(sim->robot_why, sizeof sim->robot_why, "%s", why);
        }
    }
    if (settings)
        sim_apply_config(sim, &cfg);
    return 0;
}

int sim_get(const Sim *sim, const char *name, char *buf, size_t bufsz)
{
    const RobotParam *p = robot_param_find(name);
    const SimSetting *s = p ? NULL : sim_setting_find(name);
    if (p)
        snprintf(buf, bufsz, "%.10g", robot_get(&sim->robot, p));
    else if (s)
        sim_setting_format(&sim->cfg, s, buf, bufsz);
    else
        return -1;
    return 0;
}

int sim_robot_usable(const Sim *sim, const char *what, char *err, size_t errsz)
{
    if (!sim->robot_pending)
        return 0;
    snprintf(err, errsz, "%s: the robot is not consistent: %s (set the parameters it names, in any order)", what,
             sim->robot_why);
    return -1;
}

int sim_set_robot(Sim *sim, const Robot *robot, char *err, size_t errsz)
{
    if (robot_check(robot, err, errsz) != 0)
        return -1;
    Robot old = sim->robot_scene;
    sim->robot = *robot;
    /* A Box2D model rebuilds its scene from the robot; the analytic one just re-reads it. */
    if (sim->model->destroy) {
        destroy_model(sim);
        if (build_model(sim, sim->model, err, errsz) != 0) {
            Robot keep = sim->robot_pending ? sim->robot : old;
            sim->robot = old;
            char ignore[64];
            build_model(sim, sim->model, ignore, sizeof ignore);
            sim->robot = keep;
            return -1;
        }
    }
    sim->robot_scene = *robot;
    sim->robot_pending = false;
    sim_refresh(sim);
    watch_rebase(&sim->watch);
    return sync_shadow(sim, err, errsz);
}

/* ---- lifecycle ------------------------------------------------------------------------- */

int sim_init(Sim *sim, char *err, size_t errsz)
{
    memset(sim, 0, sizeof *sim);
    sim->robot = sim->robot_scene = robot_default();
    sim->cfg = sim_config_default();
    bind_model_ctx(sim);
    sim->model = sim_model_find(SIM_DEFAULT_MODEL);
    turn_init(&sim->turn, &sim->robot);
    sim->turn_in = turn_inputs_default();
    if (tm_ring_init(&sim->ring, RING_CAPACITY) != 0) {
        snprintf(err, errsz, "out of memory for the telemetry ring");
        return -1;
    }
    sim_refresh(sim);
    return build_model(sim, sim->model, err, errsz);
}

void sim_free(Sim *sim)
{
    sim_log_stop(sim);
    sim_set_control(sim, NULL);
    sim_set_shadow(sim, NULL);
    if (sim->model)
        destroy_model(sim);
    tm_ring_free(&sim->ring);
}

int sim_reset(Sim *sim, char *err, size_t errsz)
{
    memset(sim->q, 0, sizeof sim->q);
    sim->t = sim->t_base = 0.0;
    sim->steps = sim->steps_base = 0;
    sim->ring_next = sim->ring_every;
    sim->log_next_t = log_next_after(sim);
    sim->drive = (Drive){.kind = DRIVE_CONST, .value = 0.0};
    sim->tau = 0.0;
    sim->work = sim->dissipated = 0.0;
    watch_rebase(&sim->watch);
    sim->cfg.adaptive.h = 0.0;
    tm_ring_clear(&sim->ring);
    tm_stats_reset(&sim->stats);
    sim->stats_on = false;
    sim->turn_in = turn_inputs_default(); /* the turner core parked at the centre, as at the start */
    turning_reset(sim);
    warn_reset(&sim->warn);
    sim->coupling_apart = 0;
    if (sim->control.reset) /* the gaits: none runs, their IMU heading 0 */
        sim->control.reset(sim, sim->control.user);
    if (sim->model->destroy) {
        /* built from the last consistent robot while a `set` waits for its partner */
        Robot keep = sim->robot;
        sim->robot = sim->robot_scene;
        destroy_model(sim);
        int rc = build_model(sim, sim->model, err, errsz);
        sim->robot = keep;
        if (rc != 0)
            return -1;
    }
    return sync_shadow(sim, err, errsz);
}

int sim_set_model(Sim *sim, const char *name, char *err, size_t errsz)
{
    const ModelOps *m = sim_model_lookup(name, err, errsz);
    if (!m)
        return -1;
    if (m == sim->model)
        return 0;
    if (sim_robot_usable(sim, "model", err, errsz) != 0)
        return -1;
    const ModelOps *old = sim->model;
    void *old_data = sim->mc.data;
    sim->model = m;
    sim->mc.data = NULL;
    if (build_model(sim, m, err, errsz) != 0) {
        sim->model = sim->mc.model = old;
        sim->mc.data = old_data;
        return -1;
    }
    /* Tear down the old model only after the new one stands. */
    void *new_data = sim->mc.data;
    sim->model = sim->mc.model = old;
    sim->mc.data = old_data;
    destroy_model(sim);
    sim->model = sim->mc.model = m;
    sim->mc.data = new_data;
    watch_rebase(&sim->watch);
    return sync_shadow(sim, err, errsz); /* beside the tube model it is fed the core's angle */
}

const char *const sim_state_names[] = {"theta", "theta_dot", "gamma", "gamma_dot", "phi", NULL};

int sim_state_check(const char *name, double value, char *err, size_t errsz)
{
    if (!isfinite(value) || fabs(value) > 1e6) {
        snprintf(err, errsz, "state %s: %g is not a finite value within +-1e6", name, value);
        return -1;
    }
    for (int i = 0; sim_state_names[i]; i++)
        if (strcmp(sim_state_names[i], name) == 0)
            return 0;
    snprintf(err, errsz, "unknown state variable '%s' (theta, theta_dot, gamma, gamma_dot, phi)", name);
    return -1;
}

int sim_set_state(Sim *sim, const char *name, double value, char *err, size_t errsz)
{
    if (sim_state_check(name, value, err, errsz) != 0)
        return -1;
    double q[PL_N];
    memcpy(q, sim->q, sizeof q);
    if (strcmp(name, "theta") == 0)
        q[PL_THETA] = value;
    else if (strcmp(name, "theta_dot") == 0)
        q[PL_THETA_DOT] = value;
    else if (strcmp(name, "gamma") == 0)
        q[PL_GAMMA] = value;
    else if (strcmp(name, "gamma_dot") == 0)
        q[PL_GAMMA_DOT] = value;
    else /* phi, the one name sim_state_check leaves */
        q[PL_GAMMA] = value - q[PL_THETA];
    if (sim_robot_usable(sim, "state", err, errsz) != 0)
        return -1;
    double old[PL_N];
    memcpy(old, sim->q, sizeof old);
    memcpy(sim->q, q, sizeof q);
    if (sim->model->sync_state && sim->model->sync_state(&sim->mc, err, errsz) != 0) {
        memcpy(sim->q, old, sizeof old);
        return -1;
    }
    turn_sync_planar(&sim->turn, q[PL_THETA] - old[PL_THETA], q[PL_THETA_DOT], q[PL_GAMMA], q[PL_GAMMA_DOT]);
    watch_rebase(&sim->watch);
    return sync_shadow(sim, err, errsz);
}

/* ---- the 3D turning model -------------------------------------------------------------- */

/* Who moves the forwarder core in the 3D model (for its plastic impacts too). */
static TurnFwdMode turning_fwd_mode(const Sim *sim)
{
    return sim_model_flags(sim) & MODEL_OWN_3D ? TURN_FWD_TORQUE : TURN_FWD_PRESCRIBED;
}

/* Zero state; the turner core's mode (a setting of its dams and ports) stays. */
static void turning_reset(Sim *sim)
{
    turn_init(&sim->turn, &sim->robot);
    if (sim->turn_in.turner == TURNER_HOLD)
        turn_place_turner(&sim->turn, &sim->robot, sim->turn_in.path, sim->turn_in.hold_s, true, turning_fwd_mode(sim));
}

/* How far apart the two models' rolling rates may be at 3D rolling rate omega: 0.02 rad/s plus 1 %
 * (the catch-up's largest step, and the warning's threshold). */
static double coupling_apart_limit(double omega)
{
    return 0.02 + 0.01 * fabs(omega);
}
/* The share of the miss the catch-up takes in a step: the planar mass matrix it goes through is the
 * model's while its core moves free on the wall; a core held against a closed gate answers with
 * more inertia, and a whole catch-up then overshoots and rings (+-0.035 rad/s after the gate impact
 * of `gait jump`).  Half of it converges for any answer up to four times the planar one. */
#define COUPLING_SYNC_GAIN 0.5

/* Two-way coupling with a model that moves the forwarder core itself (arm, tubes; docs/turning.md
 * section 5.1): the 3D model takes the model's forwarder core as it is (a ball rolling on the
 * outer wall in the tube model), and the 3D effects enter the model's step as the generalized
 * forces q_theta, q_gamma of coupling.h, evaluated at the step's midpoint.  One-way, or a model
 * that steps the 3D model itself: none, and the thesis's core. */
static bool turning_couple(Sim *sim, ModelInput *in, double dt)
{
    unsigned flags = sim_model_flags(sim);
    bool two = sim->cfg.turning && sim->cfg.coupling == SIM_COUPLE_TWO_WAY && !(flags & MODEL_OWN_3D);
    turn_core_ball(&sim->turn, &sim->robot, two && (flags & MODEL_BALL_CORE));
    if (two) {
        /* the 3D model is driven by every force the model puts between core and shell (the air too):
         * q then makes the model's own response to them the 3D one */
        double tau = in->tau + (sim->model->core_force ? sim->model->core_force(&sim->mc) : 0.0);
        TurnOutputs o;
        turn_outputs(&sim->turn, &sim->robot, &o);
        /* the sync holds the pair together only while the model's state is one the 3D model holds */
        char why[8];
        bool gap = sim->model->coupling_gap && sim->model->coupling_gap(&sim->mc, why, sizeof why);
        double miss = o.omega_roll - sim->q[PL_THETA_DOT];
        double most = coupling_apart_limit(o.omega_roll);
        double sync = gap ? 0.0 : COUPLING_SYNC_GAIN * fmin(fmax(miss, -most), most) / dt;
        coupling_forces(&sim->turn, &sim->robot, &sim->turn_in, sim->q, tau, 0.5 * dt, sync, &in->q_theta, &in->q_gamma);
    }
    return two;
}

/* Coupled so, the two models' rolling rates agree to the Box2D model's accuracy: each step brings
 * the model's to the 3D model's (coupling_forces' sync, at most the threshold below a step), so what
 * is left apart after a step is that step's miss: 1e-3 rad/s in the MuJoCo turns, 0.013 rad/s at a
 * plastic stop of the turner core, 0.28 rad/s at the core's impact on a closed gate in `gait jump`
 * (the 3D model's larger inertia takes less of it), caught up within a few steps.  Said once per run:
 * a state of the model the 3D model cannot hold (ModelOps.coupling_gap: the tube model's core off
 * its circle, the shell off the floor), or rates that stay apart beyond the threshold for
 * COUPLING_APART_S. */
#define COUPLING_APART_S 0.05
static void turning_check_apart(Sim *sim)
{
    if (warn_raised(&sim->warn, WARN_COUPLING_APART))
        return;
    char why[160];
    if (sim->model->coupling_gap && sim->model->coupling_gap(&sim->mc, why, sizeof why)) {
        warn_once(&sim->warn, WARN_COUPLING_APART, "t = %.6g s: two-way coupling: %s; while it lasts the %s model and "
                  "the 3D one hold different robots", sim->t + sim->cfg.dt, why, sim->model->name);
        return;
    }
    TurnOutputs o;
    turn_outputs(&sim->turn, &sim->robot, &o);
    double w = sim->q[PL_THETA_DOT];
    if (fabs(w - o.omega_roll) <= coupling_apart_limit(o.omega_roll)) {
        sim->coupling_apart = 0;
        return;
    }
    double since = sim->t + sim->cfg.dt - (double)sim->coupling_apart * sim->cfg.dt;
    if (++sim->coupling_apart * sim->cfg.dt > COUPLING_APART_S + 0.5 * sim->cfg.dt)
        warn_once(&sim->warn, WARN_COUPLING_APART,
                  "t = %.6g s: two-way coupling: theta_dot %.4g rad/s has stood apart from the 3D model's omega_3d "
                  "%.4g rad/s since %.6g s (the %s model did what the 3D one cannot)",
                  sim->t + sim->cfg.dt, w, o.omega_roll, since, sim->model->name);
}

/* The planar model has stepped from q0 to sim->q: it supplies the forwarder core's motion. */
static int turning_step(Sim *sim, const double *q0, double dt, char *err, size_t errsz)
{
    if (sim_model_flags(sim) & MODEL_OWN_3D)
        return 0; /* the model stepped it */
    TurnInputs *in = &sim->turn_in;
    in->fwd = TURN_FWD_PRESCRIBED;
    in->gamma0 = q0[PL_GAMMA];
    in->gamma_dot0 = q0[PL_GAMMA_DOT];
    /* a model that wraps gamma must not make the interpolant spin through a whole turn */
    in->gamma1 = q0[PL_GAMMA] + remainder(sim->q[PL_GAMMA] - q0[PL_GAMMA], 2.0 * M_PI);
    in->gamma_dot1 = sim->q[PL_GAMMA_DOT];
    in->gamma_ddot0 = in->gamma_ddot1 = NAN; /* cubic Hermite: works for every planar model */
    model_turn_settings(&sim->turn, &sim->cfg);
    return turn_step(&sim->turn, &sim->robot, dt, in, err, errsz);
}

/* With the model off the floor path is the planar one: a straight line along X. */
static void turning_fill(const Sim *sim, TmSample *s)
{
    TurnOutputs o;
    turn_outputs(&sim->turn, &sim->robot, &o);
    if (!sim->cfg.turning) {
        o.X = sim->robot.R * sim->q[PL_THETA];
        o.Y = 0.0;
        o.heading = o.lean = o.yaw_rate = 0.0;
        o.omega_roll = sim->q[PL_THETA_DOT];
    }
    s->v[TM_XF] = o.X;
    s->v[TM_YF] = o.Y;
    s->v[TM_HEADING] = o.heading;
    s->v[TM_LEAN] = o.lean;
    s->v[TM_DRILL] = sim->cfg.turning ? sim->turn.drill_torque : 0.0;
    s->v[TM_YAW_RATE] = o.yaw_rate;
    s->v[TM_HT_S] = o.ht_s;
    s->v[TM_HT_X] = o.ht_pos[0];
    s->v[TM_HT_Y] = o.ht_pos[1];
    s->v[TM_HT_Z] = o.ht_pos[2];
    s->v[TM_OMEGA_3D] = o.omega_roll;
}

int sim_turner(Sim *sim, TurnerMode mode, TurnPath path, double value, double catch_s, char *err, size_t errsz)
{
    if (!isfinite(value) || (mode == TURNER_HOLD && fabs(value) > 1e3) || (mode == TURNER_PUSH && fabs(value) > 1e4) ||
        (isfinite(catch_s) && fabs(catch_s) > 1e3) || isinf(catch_s)) {
        snprintf(err, errsz, "turner: out of range (positions: |S| <= 1000 m, push: |F| <= 10000 N)");
        return -1;
    }
    TurnInputs *in = &sim->turn_in;
    in->turner = mode;
    in->path = path;
    in->catch_s = mode == TURNER_HOLD ? NAN : catch_s;
    in->push_N = mode == TURNER_PUSH ? value : 0.0;
    if (mode == TURNER_HOLD) {
        in->hold_s = value;
        turn_place_turner(&sim->turn, &sim->robot, path, value, true, turning_fwd_mode(sim));
    }
    return 0;
}

int sim_turner_command(const Sim *sim, char *buf, size_t bufsz)
{
    const TurnInputs *in = &sim->turn_in;
    const char *path = in->path == TURN_PATH_GB ? "gb" : "mm";
    int n;
    if (in->turner == TURNER_HOLD)
        n = snprintf(buf, bufsz, "turner hold %s %.17g", path, in->hold_s);
    else if (in->turner == TURNER_PUSH)
        n = snprintf(buf, bufsz, "turner push %.17g %s", in->push_N, path);
    else
        n = snprintf(buf, bufsz, "turner free %s", path);
    if (in->turner != TURNER_HOLD && isfinite(in->catch_s) && n > 0 && (size_t)n < bufsz)
        snprintf(buf + n, bufsz - (size_t)n, " catch %.17g", in->catch_s);
    return !(in->turner == TURNER_HOLD && in->path == TURN_PATH_GB && in->hold_s == 0.0);
}

/* ---- actuators and sensors ------------------------------------------------------------- */

static int no_gates(const Sim *sim, const char *what, char *err, size_t errsz)
{
    const ModelOps *with = sim_model_with(MODEL_HAS_TUBES);
    snprintf(err, errsz, "%s: the %s model has no gates or ports: they need `model %s`", what, sim->model->name,
             with ? with->name : "...");
    return -1;
}

bool sim_has_gates(const Sim *sim)
{
    const ModelOps *m = sim->model;
    return (sim_model_flags(sim) & MODEL_HAS_TUBES) && m->set_gate && m->sensors && m->sensors(&sim->mc);
}

int sim_set_gate(Sim *sim, int j, TnGate fn, char *err, size_t errsz)
{
    if (!sim_has_gates(sim))
        return no_gates(sim, "gate", err, errsz);
    return sim->model->set_gate(&sim->mc, j, fn, err, errsz);
}

int sim_set_port(Sim *sim, int i, TnPort mode, char *err, size_t errsz)
{
    if (!sim_has_gates(sim) || !sim->model->set_port)
        return no_gates(sim, "port", err, errsz);
    return sim->model->set_port(&sim->mc, i, mode, err, errsz);
}

int sim_describe_gates(const Sim *sim, const char *what, char *buf, size_t bufsz, char *err, size_t errsz)
{
    if (!sim_has_gates(sim) || !sim->model->describe)
        return no_gates(sim, what, err, errsz);
    return sim->model->describe(&sim->mc, what, buf, bufsz, err, errsz);
}

bool sim_sensor_view(const Sim *sim, SensorView *v)
{
    const Sensors *s = sim->model->sensors ? sim->model->sensors(&sim->mc) : NULL;
    sensors_view(v, s, &sim->turn, &sim->robot, sim->cfg.turning, sim->cfg.coupling == SIM_COUPLE_TWO_WAY);
    return s != NULL;
}

/* ---- stepping and telemetry ------------------------------------------------------------ */

/* Each column is filled by the one that owns it: sim the planar state every model keeps (and the
 * drive), the 3D turning model its own, the planar model where the bodies are and the energy
 * (ModelOps.fill), the controller the gait columns.  None writes another's. */
void sim_sample(const Sim *sim, TmSample *s)
{
    const double *q = sim->q;
    double phi = q[PL_THETA] + q[PL_GAMMA];
    memset(s, 0, sizeof *s); /* columns a model does not have read 0 */
    s->v[TM_T] = sim->t;
    s->v[TM_THETA] = q[PL_THETA];
    s->v[TM_THETA_DOT] = q[PL_THETA_DOT];
    s->v[TM_GAMMA] = q[PL_GAMMA];
    s->v[TM_GAMMA_DOT] = q[PL_GAMMA_DOT];
    s->v[TM_PHI] = phi;
    s->v[TM_PHI_DOT] = q[PL_THETA_DOT] + q[PL_GAMMA_DOT];
    s->v[TM_TAU] = sim->tau;
    s->v[TM_POWER] = planar_power(&sim->coef, q, sim->tau);
    s->v[TM_WORK] = sim->work;
    s->v[TM_DISSIPATED] = sim->dissipated;
    turning_fill(sim, s);
    if (sim->model->fill)
        sim->model->fill(&sim->mc, s);
    if (sim->control.fill)
        sim->control.fill(sim, sim->control.user, s);
    if (sim->shadow.fill)
        sim->shadow.fill(sim, sim->shadow.user, s);
    /* A zero has no sign in telemetry.  The CSV writes each double to the last bit (numfmt.h), so
     * the -0 of a negated exact 0 (the drill torque -f/e of a straight run, the lean of an upright
     * shell, a closed port's air force) read "-0", a sign the physics does not mean. */
    for (int i = 0; i < TM_COUNT; i++)
        if (s->v[i] == 0.0)
            s->v[i] = 0.0;
}

void sim_set_control(Sim *sim, const SimControl *control)
{
    if (sim->control.free)
        sim->control.free(sim->control.user);
    sim->control = control ? *control : (SimControl){0};
}

void sim_set_shadow(Sim *sim, const SimShadow *shadow)
{
    if (sim->shadow.free)
        sim->shadow.free(sim->shadow.user);
    sim->shadow = shadow ? *shadow : (SimShadow){0};
}

/* The shadow starts again from the present state; one that cannot is removed. */
static int sync_shadow(Sim *sim, char *err, size_t errsz)
{
    if (!sim->shadow.sync || sim->shadow.sync(sim, sim->shadow.user, err, errsz) == 0)
        return 0;
    sim_set_shadow(sim, NULL);
    return -1;
}

/* The watchdog's sample checks, every WATCH_EVERY_S of simulated time (watch.h). */
static int watch_step(Sim *sim, char *err, size_t errsz)
{
    WatchState *w = &sim->watch;
    if (w->have_ref && sim->steps < w->next)
        return 0;
    long every = lround(WATCH_EVERY_S / sim->cfg.dt);
    w->next = sim->steps + (every < 1 ? 1 : every);
    TmSample s;
    sim_sample(sim, &s);
    return watch_judge(w, &sim->mc, &s, err, errsz);
}

SimStatus sim_step(Sim *sim, char *err, size_t errsz)
{
    if (sim->robot_pending) {
        snprintf(err, errsz, "the robot is not consistent: %s (set the parameters it names, in any order)",
                 sim->robot_why);
        return SIM_ERROR;
    }
    double dt = sim->cfg.dt;
    if (sim->control.before_step) /* e.g. a gait: reads the sensors of the last step, sets gates and ports */
        sim->control.before_step(sim, sim->control.user);
    /* Held over the step, evaluated at its midpoint: a pulse whose ends fall on step boundaries
     * is met exactly, whatever rounding t carries. */
    sim->tau = drive_eval(&sim->drive, sim->t + 0.5 * dt);
    double q0[PL_N];
    memcpy(q0, sim->q, sizeof q0);
    ModelInput in = {.tau = sim->tau, .drive = &sim->drive, .q_theta = 0.0, .q_gamma = 0.0};
    bool coupled = turning_couple(sim, &in, dt);
    int rc = sim->model->step(&sim->mc, dt, &in, err, errsz);
    if (rc == MODEL_INVALID) {
        sim->watch.stopped = true;
        return SIM_INVALID;
    }
    if (rc != 0)
        return SIM_ERROR;
    if (watch_check_state(&sim->mc, err, errsz) != 0) {
        sim->watch.stopped = true;
        return SIM_INVALID;
    }
    if (sim->cfg.turning && turning_step(sim, q0, dt, err, errsz) != 0) {
        /* the 3D model could not follow the planar one: its state too has left what it holds */
        char why[512];
        snprintf(why, sizeof why, "%s", err);
        snprintf(err, errsz, "t = %.6g s: %s", sim->t + dt, why);
        sim->watch.stopped = true;
        return SIM_INVALID;
    }
    if (coupled)
        turning_check_apart(sim);
    if (sim->shadow.step && sim->shadow.step(sim, sim->shadow.user, q0, dt, err, errsz) != 0)
        return SIM_ERROR;
    sim->steps++;
    sim->t = sim->t_base + (double)(sim->steps - sim->steps_base) * dt;
    if (watch_step(sim, err, errsz) != 0) {
        sim->watch.stopped = true;
        return SIM_INVALID;
    }
    bool want_ring = sim->steps == sim->ring_next;
    bool want_log = sim->log.open && sim->t + LOG_SLACK * dt >= sim->log_next_t;
    if (want_ring)
        sim->ring_next += sim->ring_every;
    if (want_log)
        sim->log_next_t = log_next_after(sim);
    if (want_ring || want_log || sim->stats_on) {
        /* sampled straight into the ring when it takes this one: a sample is some 70 columns */
        TmSample local, *s = want_ring ? tm_ring_claim(&sim->ring) : NULL;
        if (!s)
            s = &local;
        sim_sample(sim, s);
        if (want_log)
            tm_log_row(&sim->log, s);
        if (sim->stats_on)
            tm_stats_add(&sim->stats, s);
        if (sim->log.error) { /* said now, once: the log closes */
            sim_log_stop_err(sim, err, errsz);
            return SIM_ERROR;
        }
    }
    return SIM_OK;
}

SimStatus sim_run(Sim *sim, double seconds, char *err, size_t errsz)
{
    long n = lround(seconds / sim->cfg.dt);
    for (long i = 0; i < n; i++) {
        if (sim->interrupt && (i & 255) == 0 && *sim->interrupt)
            return SIM_INTERRUPTED;
        SimStatus st = sim_step(sim, err, errsz);
        if (st != SIM_OK)
            return st;
    }
    return SIM_OK;
}

int sim_log_start(Sim *sim, const char *path, double every_s, const TmLogFormat *format, bool force, char *err,
                  size_t errsz)
{
    /* closed before the new one opens: the same path opened twice would be written at two offsets */
    if (sim_log_stop_err(sim, err, errsz) != 0)
        return -1;
    if (tm_log_open(&sim->log, path, every_s, format, force, err, errsz) != 0)
        return -1;
    sim->log_next_t = log_next_after(sim);
    TmSample s;
    sim_sample(sim, &s);
    tm_log_row(&sim->log, &s);
    return 0;
}

int sim_log_stop_err(Sim *sim, char *err, size_t errsz)
{
    if (!sim->log.open)
        return 0;
    if (tm_log_close(&sim->log) == 0)
        return 0;
    if (err)
        snprintf(err, errsz, "log '%.400s': writing failed at t = %.6g s: %s; the file ends at its last whole row",
                 sim->log.path, sim->t, strerror(sim->log.error));
    return -1;
}

int sim_log_stop(Sim *sim)
{
    return sim_log_stop_err(sim, NULL, 0);
}

double sim_log_growth(const Sim *sim, double seconds)
{
    const TmLog *log = &sim->log;
    if (!log->open || log->error || !(seconds > 0.0))
        return 0.0;
    double period = log->every_s > sim->cfg.dt ? log->every_s : sim->cfg.dt;
    double row = (double)(log->bytes + (long long)log->len) / (double)(log->rows + 1); /* the header counts as one */
    return seconds / period * row;
}

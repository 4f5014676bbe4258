/* Simulation state and fixed-step stepping (like MuJoCo's mjData), settings, and the telemetry
 * snapshot the dashboard reads.  The models plug in through model.h (their context, ModelCtx, is
 * the only part of a Sim they see) and are listed in models.h. */
#ifndef RR_SIM_H
#define RR_SIM_H

#include <signal.h>
#include <stdbool.h>
#include <stddef.h>

#include "drive.h"
#include "model.h"
#include "models.h" /* the registry: sim.c and its callers name models through it */
#include "ode.h"
#include "planar.h"
#include "robot.h"
#include "sensors.h"
#include "settings.h"
#include "telemetry.h"
#include "tubenet.h"
#include "turning.h"
#include "warn.h"
#include "watch.h"

typedef struct Sim Sim;

/// A controller above the step (MuJoCo's mjcb_control): sim_step calls `before_step` before each
/// physics step, sim_sample lets it fill its telemetry columns.  The simulation knows this hook,
/// not the controllers (the gaits layer, gaits.h, installs itself here).  Every field may be NULL.
typedef struct SimControl {
    void (*before_step)(Sim *sim, void *user);                   ///< reads sensors, sets actuators
    void (*fill)(const Sim *sim, const void *user, TmSample *s); ///< its telemetry columns
    void (*reset)(Sim *sim, void *user);                         ///< sim_reset: back to its start
    void (*free)(void *user);                                    ///< sim_free / replaced
    void *user;                                                  ///< the controller's state
} SimControl;

/// A second model stepped beside the driving one and fed its drive (the shadow, shadow.h), so the
/// two can be compared as they run.  sim.c knows this hook, not the shadow; every field may be NULL.
typedef struct SimShadow {
    /// Starts it again from sim's present state (robot, settings, model, state).  On error it says
    /// why and sim removes it (calls free).
    int (*sync)(Sim *sim, void *user, char *err, size_t errsz);
    /// Advances it over the step sim has just taken from planar state q0 (sim->t still the start).
    int (*step)(Sim *sim, void *user, const double *q0, double dt, char *err, size_t errsz);
    void (*fill)(const Sim *sim, const void *user, TmSample *s); ///< its telemetry columns
    void (*free)(void *user);                                    ///< removed, replaced or sim_free
    void *user;                                                  ///< its state
} SimShadow;

SimConfig sim_config_default(void);

struct Sim {
    Robot robot;        ///< the parameters as set (while robot_pending: not yet consistent)
    /// The robot the model was last built from: consistent, and robot itself unless robot_pending.
    Robot robot_scene;
    /// A `set` left the robot inconsistent (the tube does not fit...): the value is kept, the
    /// scene stays as it was, and the next step, `model` or `state` refuses with robot_why until
    /// a later `set` (in any order) makes the robot consistent again (issue 11.6).
    bool robot_pending;
    char robot_why[320];
    SimConfig cfg;
    const ModelOps *model; ///< the driving model (models.h); mc.model is the same, sim.c sets both
    /// What the model sees (model.h): pointers into this Sim (so a Sim is not moved once
    /// sim_init has run) and the model's own data (mc.data).
    ModelCtx mc;
    double q[PL_N];     ///< theta, theta_dot, gamma, gamma_dot
    double t;           ///< simulated time, s
    long steps;         ///< physics steps taken since reset
    double t_base;      ///< t = t_base + (steps - steps_base) dt: no drift from summing dt
    long steps_base;
    Drive drive;
    double tau;         ///< torque applied in the last step, N m
    double work;        ///< J since the last reset: put in by the drive torque and the air
    double dissipated;  ///< J since the last reset: taken by the modelled frictions
    WatchState watch;   ///< the watchdog's reference (watch.h)
    PlanarCoef coef;    ///< cached from robot and variant
    TmRing ring;
    long ring_every;    ///< steps between ring samples
    long ring_next;     ///< step count of the next ring sample, the next multiple of ring_every
    TmLog log;
    double log_next_t;  ///< simulated time of the next log row, s: the next multiple of log.every_s
    TmStats stats;      ///< statistics window for mean()/std()/... in expressions
    bool stats_on;
    /// The 3D turning model (turning.h), when cfg.turning is on: stepped by sim after the planar
    /// model, which supplies the forwarder core's motion, unless the model steps it itself
    /// (MODEL_OWN_3D: the analytic model in two-way coupling); two-way, a model without that flag
    /// (arm, tubes) is fed its reaction as generalized forces (coupling.h, ModelInput).
    TurnModel turn;
    /// Its inputs: sim fills the forwarder core's part each step; `turner` and gaits set the
    /// turner core's mode (turn_in.turner, hold_s, push_N, catch_s).
    TurnInputs turn_in;
    /// The controller called before each step (the gaits layer, gaits.h); all NULL: none.
    SimControl control;
    /// Bumped each time the model (re)builds its scene (model switch, `set`, preset, reset): what
    /// holds on to a scene compares this, never an address (malloc hands back the same block).
    unsigned long model_gen;
    /// Warnings raised while stepping (warn.h), once per run each; the front ends drain them.
    WarnQueue warn;
    /// Two-way: steps in a row the model's rolling rate has stood apart from the 3D model's by more
    /// than the coupling's catch-up takes in a step (an impact it takes up over a few).
    long coupling_apart;
    /// The shadow model (shadow.h) stepped beside this one; all NULL: none.
    SimShadow shadow;
    /// Polled by sim_run; a signal handler sets it.  NULL: never interrupted.
    volatile sig_atomic_t *interrupt;
};

/// SIM_INVALID: the model's state left what it can represent (watch.h); the message says what.
typedef enum { SIM_OK = 0, SIM_ERROR = -1, SIM_INTERRUPTED = -2, SIM_INVALID = -3 } SimStatus;

/// The model a session starts in (the dashboard and headless alike) and `reset all` returns to:
/// the Box2D tube network, with the 3D turning model on (SimConfig.turning).
#define SIM_DEFAULT_MODEL "tubes"

/// Initializes with the default robot, settings and model (SIM_DEFAULT_MODEL).  Returns 0 or -1.
int sim_init(Sim *sim, char *err, size_t errsz);
void sim_free(Sim *sim);

/// Every part of the simulated state back to the start: planar state, t = 0, the model's scene
/// rebuilt (Box2D bodies, gates, ports, sensors), the turner core parked and its model at rest,
/// no drive, the controller reset (no gait runs), statistics window closed, warnings re-armed.
/// Keeps robot, settings and model.  Closes nothing (a log stays open).
int sim_reset(Sim *sim, char *err, size_t errsz);

/// Switches model, carrying the planar state over.  On error nothing changes.
int sim_set_model(Sim *sim, const char *name, char *err, size_t errsz);

/// `set NAME VALUE`: a robot parameter (robot_params) or a setting (sim_settings).
/// On error returns -1 with a message naming the parameter and its range; nothing changes.
int sim_set(Sim *sim, const char *name, const char *value, char *err, size_t errsz);
/// `set NAME VALUE NAME VALUE ...`: N pairs (PAIRS holds 2N words) applied together: every pair is
/// checked first (a bad one, or a name given twice, changes nothing: -1, *bad its index from 0 if
/// BAD is not NULL), then the robot's consistency once for the whole group (an inconsistent
/// robot is kept pending, as by sim_set).
int sim_set_many(Sim *sim, int n, const char *const *pairs, int *bad, char *err, size_t errsz);
/// What sim_set_pairs changed (its *what).
#define SIM_SET_ROBOT 1u
#define SIM_SET_SETTINGS 2u
/// N "name", "value" pairs into *robot and *cfg, each checked as `set` checks it (a parameter or
/// setting, given once, a number in its range or one of its choices; not the robot's consistency).
/// Returns 0 with SIM_SET_* in *what (may be NULL), or -1 with the message and the bad pair's
/// index in *bad (may be NULL); *robot and *cfg then hold the pairs before it.
int sim_set_pairs(Robot *robot, SimConfig *cfg, int n, const char *const *pairs, int *bad, unsigned *what, char *err,
                  size_t errsz);
/// A setting into *cfg alone (for config files applied all at once).  Nothing changes on error.
int sim_config_set(SimConfig *cfg, const char *name, const char *value, char *err, size_t errsz);
void sim_apply_config(Sim *sim, const SimConfig *cfg);
/// Current value of a robot parameter or setting as text.  Returns 0 or -1.
int sim_get(const Sim *sim, const char *name, char *buf, size_t bufsz);
/// 0, or -1 with "WHAT: the robot is not consistent: ..." while a `set` left it inconsistent.
int sim_robot_usable(const Sim *sim, const char *what, char *err, size_t errsz);
/// Replaces the whole robot (preset, config file) after checking it.  Nothing changes on error.
int sim_set_robot(Sim *sim, const Robot *robot, char *err, size_t errsz);

/// How a setting's value is held in SimConfig.
typedef enum SimSettingKind {
    SIM_SET_REAL,   ///< a double in [min, max] (unit)
    SIM_SET_CHOICE, ///< an int-sized enum: the index of its name in `choices`
    SIM_SET_SWITCH, ///< a bool: `choices` is {"off", "on"}
} SimSettingKind;

/// One row of the settings table: the single place a setting's name, kind, range or choices and
/// help live (like robot_params for the robot).  `set`, `get`, `help set`, config files, the
/// command line's completion and recordings all read it.
typedef struct SimSetting {
    const char *name;
    SimSettingKind kind;
    const char *unit;           ///< SIM_SET_REAL: the unit ("" for none)
    double min, max;            ///< SIM_SET_REAL: the range, inclusive
    const char *const *choices; ///< SIM_SET_CHOICE, SIM_SET_SWITCH: the names, ended by NULL
    size_t offset;              ///< of the value in SimConfig
    const char *help;
} SimSetting;

/// The settings table, ended by a row with name == NULL.
extern const SimSetting sim_settings[];
const SimSetting *sim_setting_find(const char *name);
/// A setting's value as text, as `set` takes it back.
void sim_setting_format(const SimConfig *cfg, const SimSetting *s, char *buf, size_t bufsz);

/// The names `state` takes, ended by NULL.
extern const char *const sim_state_names[];
/// Whether `state NAME VALUE` names a state variable and VALUE is finite within +-1e6: 0, or -1 with
/// the message sim_set_state gives (the pre-run check asks it before anything runs).
int sim_state_check(const char *name, double value, char *err, size_t errsz);
/// `state NAME VALUE`: theta, theta_dot, gamma, gamma_dot or phi, now.
int sim_set_state(Sim *sim, const char *name, double value, char *err, size_t errsz);

/// `turner`: hold the turner core at coordinate `value` (m) of `path` (placed there now), or free
/// it, or push it with `value` N, on `path` (the junction gates divert it there at the next axle
/// end); catch_s (NAN: none) is a closed dam on `path` that catches it.
int sim_turner(Sim *sim, TurnerMode mode, TurnPath path, double value, double catch_s, char *err, size_t errsz);

/// The `turner` command line that restores the turner core's mode (for recordings).  Returns 1 when
/// it differs from the default (parked: `turner hold centre`), else 0; buf always gets the line.
int sim_turner_command(const Sim *sim, char *buf, size_t bufsz);

/// The actuators, typed (names are parsed once, at the command line: tubenet.h's tables): gate j
/// (0..3) to function fn, port i (0..3) to mode.  Returns 0, or -1 with a message and nothing
/// changed (a model without gates: "gate: the analytic model has no gates or ports ...").
int sim_set_gate(Sim *sim, int j, TnGate fn, char *err, size_t errsz);
int sim_set_port(Sim *sim, int i, TnPort mode, char *err, size_t errsz);
/// Does the model have gates and ports (and a scene built)?
bool sim_has_gates(const Sim *sim);
/// `gate` / `port` without arguments: one line on the gates and ports now (`what` names the
/// command).  Returns 0, or -1 with a message (a model without gates).
int sim_describe_gates(const Sim *sim, const char *what, char *buf, size_t bufsz, char *err, size_t errsz);
/// The model's flags now (model.h: MODEL_HAS_TUBES, MODEL_OWN_3D, ...).
unsigned sim_model_flags(const Sim *sim);
/// What a controller reads: the model's sensors and the 3D model's IMU (sensors.h).  Returns
/// false (v all 0) when the model has no sensors.
bool sim_sensor_view(const Sim *sim, SensorView *v);

/// Installs a controller (freeing the one installed before, if any).
void sim_set_control(Sim *sim, const SimControl *control);
/// Installs a shadow (freeing the one installed before, if any); NULL: none.
void sim_set_shadow(Sim *sim, const SimShadow *shadow);

/// One physics step.  SIM_INVALID: the watchdog stopped it (watch.h); err says what happened.
SimStatus sim_step(Sim *sim, char *err, size_t errsz);
/// Steps for `seconds` (rounded to whole steps).  Polls sim->interrupt.
SimStatus sim_run(Sim *sim, double seconds, char *err, size_t errsz);

/// The current telemetry sample.
void sim_sample(const Sim *sim, TmSample *s);

/// Starts logging to PATH every `every_s` seconds (0: every step), writing the current sample.
/// Rows then fall at the end of the first step at or after each multiple of every_s, counted from
/// t = 0 (whatever dt is or becomes; one row when a step passes several).  A log already open is
/// closed first; when its writing had failed, that is the error and no new log starts.  `force`:
/// see tm_log_open.  Returns 0 or -1 with a message.
int sim_log_start(Sim *sim, const char *path, double every_s, const TmLogFormat *format, bool force, char *err,
                  size_t errsz);
/// Closes the log.  Returns -1 (and says why in err, when err is not NULL) if writing it failed.
int sim_log_stop_err(Sim *sim, char *err, size_t errsz);
int sim_log_stop(Sim *sim);
/// About how many bytes the open log grows by in `seconds` more of simulated time (0 when closed).
double sim_log_growth(const Sim *sim, double seconds);

#endif

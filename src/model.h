/* The model interface: what a physics model (the analytic planar model, the Box2D arm rig, the
 * Box2D tube network, or a new one) sees of the simulation and what it offers it.
 *
 * A model touches only its context (ModelCtx): the planar state q, the robot, the time, the
 * settings, the energy accumulators, the warning queue, the 3D turning model (a model that
 * integrates it itself, MODEL_OWN_3D) and its own data.  It never sees the Sim (sim.h), so the
 * same model code runs as the driving model of a Sim and as the shadow beside it (shadow.h), each
 * with a context of its own.  The registry of models is models.h; docs/models.md "Adding a model"
 * gives the steps for a new one. */
#ifndef RR_MODEL_H
#define RR_MODEL_H

#include <stdbool.h>
#include <stddef.h>

#include "drive.h"
#include "ode.h"
#include "planar.h"
#include "robot.h"
#include "sensors.h"
#include "settings.h"
#include "telemetry.h"
#include "tubenet.h"
#include "turning.h"
#include "warn.h"

typedef struct ModelOps ModelOps;
struct WatchState;

/// What a model may touch.  Its owner (sim.c for the driving model, shadow.c for the shadow) points
/// the fields at its own state; a model reads the const ones and writes only q, the adaptive
/// integrator's step, the energy accumulators, warn, the watchdog's reference (watch_rebase, when it
/// moves its state by hand), the 3D model when it owns it (MODEL_OWN_3D) and data.
typedef struct ModelCtx {
    const ModelOps *model;      ///< the model whose data this is (NULL: none built)
    const Robot *robot;         ///< the robot the scene is built from
    const SimConfig *cfg;       ///< the settings (dt, integrator, variant, arm_substep, turning, ...)
    OdeAdaptive *adaptive;      ///< cfg->adaptive, writable: the adaptive integrator keeps its step size there
    const PlanarCoef *coef;     ///< the analytic coefficients of robot and cfg->variant
    double *q;                  ///< [PL_N] planar state theta, theta_dot, gamma, gamma_dot: current after each step
    const double *t;            ///< simulated time, s (during a step: its start)
    double *work;               ///< J: a step adds what the drive torque and the air put in
    double *dissipated;         ///< J: a step adds what the modelled frictions took
    WarnQueue *warn;            ///< once-per-run warnings (warn.h)
    struct WatchState *watch;   ///< the watchdog's reference: rebase it when the state is moved by hand
    TurnModel *turn;            ///< the 3D turning model (NULL: none); a MODEL_OWN_3D model steps it
    TurnInputs *turn_in;        ///< its inputs (the turner core's mode is set above the model)
    void *data;                 ///< the model's own state: init sets it, destroy frees it
} ModelCtx;

/// What a step is driven by, held over the step.
typedef struct ModelInput {
    double tau;          ///< drive torque on the core, N m (the drive at the step's midpoint)
    /// The drive tau comes from, or NULL: a model that integrates with stages may evaluate a smooth
    /// drive (DRIVE_STEPS sums) at its stage times instead of holding tau.
    const Drive *drive;
    /// Extra generalized forces, N m, conjugate to theta and gamma (0: none): the 3D model's
    /// reaction on the planar one in a two-way coupling (coupling.h; docs/turning.md section 5.1):
    /// q_theta a torque on the shell alone, q_gamma one between the forwarder core and the shell,
    /// as the drive.  A model that takes them adds their work to *work.  A model may ignore them.
    double q_theta, q_gamma;
} ModelInput;

/// What a step returns when the state left what the model can represent (the run stops, exit 1).
#define MODEL_INVALID (-2)

/* ModelOps.flags: what the model has; the dashboard, the gaits, the shadow and the watchdog ask
 * these, never the model's name (the name is for printing). */
#define MODEL_HAS_TUBES (1u << 0) ///< gates, ports and tube sensors (set_gate, set_port, sensors, describe); air moves its core
#define MODEL_OWN_3D (1u << 1)    ///< it steps the 3D turning model itself (mc->turn): sim does not
#define MODEL_INTEGRATOR (1u << 2) ///< it integrates with the `integrator` setting (RK4 or dopri5)
/// its forwarder core is a ball rolling on the tube's outer wall, not a core turning with its arm:
/// the 3D model takes it so in a two-way coupling (turn_core_ball, docs/turning.md section 5.1)
#define MODEL_BALL_CORE (1u << 3)

struct ModelOps {
    const char *name; ///< `model NAME`
    const char *help; ///< one line for `help model`
    unsigned flags;   ///< MODEL_* that always hold
    /// MODEL_* that hold now, with these settings (NULL: none beyond flags).
    unsigned (*flags_now)(const ModelCtx *mc);
    /// Builds the model from mc->robot and mc->q, setting mc->data.  Returns 0 or -1 with a message.
    int (*init)(ModelCtx *mc, char *err, size_t errsz);
    /// Frees mc->data (NULL: nothing to free; the model then re-reads the robot at each step).
    void (*destroy)(ModelCtx *mc);
    /// Advances mc->q by dt seconds under `in`.  Returns 0, -1 on an error, or MODEL_INVALID with
    /// "t = ... s: what" when the state left what the model holds.  Adds the step's energy to
    /// *mc->work and *mc->dissipated.  *mc->t is the step's start (the owner advances it).
    int (*step)(ModelCtx *mc, double dt, const ModelInput *in, char *err, size_t errsz);
    /// Called after mc->q was written by `state` or `reset`; the model moves its bodies to match.
    int (*sync_state)(ModelCtx *mc, char *err, size_t errsz);
    /// Fills the columns the model owns: x, y, v, xc, yc, energy and its own.  The owner has filled
    /// t, the planar state, tau and power; the others read 0 unless a model fills them.
    void (*fill)(const ModelCtx *mc, TmSample *s);
    /// The model's own validity check on a sample (the watchdog calls it every WATCH_EVERY_S, after
    /// its floor check): 0, or -1 with "t = ... s: what happened".  NULL: none.
    int (*check)(const ModelCtx *mc, const TmSample *s, char *err, size_t errsz);
    /* Actuators and sensors, typed (NULL: the model has none; MODEL_HAS_TUBES says it has). */
    /// Gate j (0..3) to function fn.  Returns 0, or -1 with a message and nothing changed.
    int (*set_gate)(ModelCtx *mc, int j, TnGate fn, char *err, size_t errsz);
    /// Port i (0..3) to mode.  Returns 0, or -1 with a message and nothing changed.
    int (*set_port)(ModelCtx *mc, int i, TnPort mode, char *err, size_t errsz);
    /// The sensors after the last step (circular sensors, IMU, gravity sensor), or NULL.
    const Sensors *(*sensors)(const ModelCtx *mc);
    /// One line on the gates and ports now (`gate`, `port` without arguments; `what` names the
    /// command).  Returns 0, or -1 with a message.
    int (*describe)(const ModelCtx *mc, const char *what, char *buf, size_t bufsz, char *err, size_t errsz);
    /// The generalized force, N m conjugate to gamma (thesis sense, as the drive tau), of the forces
    /// the model will apply in its next step between the forwarder core and the shell beyond the
    /// drive and the tube friction (the tube model: the air at the ports), at the state now; the
    /// two-way coupling drives the 3D model with tau plus it (docs/turning.md section 5.1).  NULL: none.
    double (*core_force)(const ModelCtx *mc);
    /// Two-way: whether the model's state now is one the 3D model cannot hold (its core off the
    /// circle the 3D model keeps it on, its shell off the floor): 1 with what happened in `why`, or
    /// 0.  NULL: never.
    int (*coupling_gap)(const ModelCtx *mc, char *why, size_t whysz);
};

/// The flags of the model built in mc (flags | flags_now); 0 when none is.
unsigned model_flags(const ModelCtx *mc);

/// The 3D turning model's integrator settings from cfg (whoever steps it calls this first).
void model_turn_settings(TurnModel *turn, const SimConfig *cfg);

#endif

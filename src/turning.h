/* Analytic 3D turning model (SPEC 3.4): the shell rolls without slip on a flat floor; the forwarder
 * core (mass mc, inertia Ic, on the forwarder tube, a circle of radius r in the shell's sagittal
 * plane) and the turner core (point mass mt, on the turner tube HT, an ellipse in the plane of the
 * axle and the direction of travel) move along their tubes.  Generalized speeds: the shell's angular
 * velocity (3, world frame) and the two path speeds.  Equations: angular momentum of the whole
 * system about the contact point, plus each core's equation along its tube (Kane's form), a 5x5
 * symmetric positive-definite solve per evaluation.  Derivation: docs/turning.md.
 *
 * Frames.  World: x forward (travel at heading 0), y to the left, z up; theta > 0 rolls towards +x
 * as in docs/models.md, so the planar theta_dot is the y component of the shell's angular velocity.
 * Shell (body) frame: the same axes at rest; the axle is body y, the forwarder tube lies in the
 * body x-z plane, the HT in the body x-y plane.  Forwarder core at (-r sin gamma, 0, -r cos gamma).
 *
 * The turner tube has two paths (docs/geometry.md, "Turner tube"):
 *   MM  the ellipse (ht_b cos u, ht_a sin u, 0): u = 0 front, pi/2 left axle end, -pi/2 right
 *       axle end; path coordinate s = arc length from the front point, + towards the left, m;
 *   GB  the straight gravity breaker along the axle, (0, y, 0) for y in [-ht_a, ht_a]; path
 *       coordinate y, m.  Every GB point stays put as the shell rolls about its axle.
 * They meet at the two axle ends, the junctions TJL (y = +ht_a, s = +L/4) and TJR (y = -ht_a,
 * s = -L/4). */
#ifndef RR_TURNING_H
#define RR_TURNING_H

#include <stdbool.h>
#include <stddef.h>

#include "ode.h"
#include "robot.h"

/// State vector layout.  The quaternion is body -> world, (w, x, y, z), renormalized every step.
enum {
    TS_QW, TS_QX, TS_QY, TS_QZ,
    TS_X, TS_Y,          ///< contact point (= shell centre) on the floor, m
    TS_WX, TS_WY, TS_WZ, ///< shell angular velocity, world frame, rad/s
    TS_GAMMA, TS_GAMMA_DOT, ///< forwarder core angle relative to the shell, rad, rad/s
    TS_U, TS_U_DOT,      ///< turner core: on MM the ellipse parameter u (rad), on GB y (m); rates
    TS_N
};

/// Who moves the forwarder core.
typedef enum TurnFwdMode {
    TURN_FWD_PRESCRIBED = 0, ///< the planar model that runs supplies gamma(t) over each step
    TURN_FWD_TORQUE = 1,     ///< the 3D model integrates it, driven by a torque tau (as the planar model)
} TurnFwdMode;

/// What the turner core does during a step.
typedef enum TurnerMode {
    TURNER_FREE = 0, ///< slides under gravity, inertia and tube friction
    TURNER_PUSH = 1, ///< as free, plus a force along the tube (the ports' air)
    TURNER_HOLD = 2, ///< clamped at hold_s (dams or gates); moved there at once if it is elsewhere
} TurnerMode;

/// The turner tube's two paths.
typedef enum TurnPath {
    TURN_PATH_MM = 0, ///< the ellipse (momentum maker halves, front and back)
    TURN_PATH_GB = 1, ///< the straight gravity breaker along the axle
} TurnPath;

/// The model's inputs for one step.  Start from turn_inputs_default().
typedef struct TurnInputs {
    TurnFwdMode fwd;
    /// TURN_FWD_PRESCRIBED: the forwarder core at the start and the end of the step (rad, rad/s,
    /// rad/s^2).  With both accelerations finite a quintic Hermite interpolates gamma over the
    /// step, else a cubic one (NAN: unknown, e.g. a Box2D model).
    double gamma0, gamma_dot0, gamma_ddot0;
    double gamma1, gamma_dot1, gamma_ddot1;
    double tau;        ///< TURN_FWD_TORQUE: drive torque on the forwarder core, N m (shell feels -tau)
    TurnerMode turner;
    /// TURNER_HOLD: the path it is held on.  TURNER_FREE / PUSH: the path it is to move on; if it
    /// is on the other one, the junction gates divert it at the next axle end it reaches (it
    /// stops there, a plastic impact, and goes on from rest on this path).
    TurnPath path;
    double hold_s;     ///< TURNER_HOLD: coordinate on `path` (MM: s, GB: y), m
    double push_N;     ///< TURNER_PUSH: force on the core along the tube, growing-coordinate sense, N
    /// TURNER_FREE / TURNER_PUSH: a closed dam at this coordinate of `path` (NAN: none).  A core
    /// that reaches it stops there (a plastic impact: the shell takes its momentum) and stays held
    /// while catch_s is given.  The GB's ends are always closed to it (the core stops there and
    /// stays while pressed against them), unless `path` asks it into the MM.
    double catch_s;
} TurnInputs;

TurnInputs turn_inputs_default(void);

#define TURN_ARC_K 40 ///< most Fourier terms of the HT's arc length kept

typedef struct TurnModel {
    double x[TS_N];       ///< the state, see TS_*
    double heading;       ///< heading, unwrapped (continuous over many turns), rad
    TurnPath path;        ///< the path the turner core is on; x[TS_U] is its coordinate there
    bool held;            ///< the turner core is clamped (TURNER_HOLD, a dam or a GB end)
    double u_held;        ///< where, in x[TS_U]'s units
    bool caught;          ///< it was stopped by a dam (catch_s) or a GB end, not by TURNER_HOLD
    OdeMethod integrator;
    OdeAdaptive adaptive; ///< for ODE_DOPRI5
    long steps;           ///< steps taken since turn_init
    double drill_torque;  ///< the Coulomb drilling friction's torque on the shell in the last step, N m
    double cache_s, cache_u, cache_a, cache_b; ///< last path coordinate -> parameter conversion
    double g_val, g_s, g_c; ///< last prescribed gamma and its sine, cosine (reused by the next step)
    /// Arc length as a Fourier series, s(u) = arc[0] u + sum arc[k] sin(2 k u), for (arc_a, arc_b)
    double arc_a, arc_b, arc[TURN_ARC_K + 1];
    int arc_n;            ///< terms used; 0: not converged, outputs fall back to quadrature
    /// The forwarder core: on a circle of radius fwd_r (NAN: the robot's r), its angular velocity
    /// omega + fwd_spin gamma_dot e with the isotropic inertia fwd_Ic (NAN: the robot's Ic), its
    /// tube friction fwd_zeta gamma_dot (NAN: the robot's zeta).  turn_init: NAN, NAN, 1, NAN: the
    /// thesis's core turning with its arm.  A ball rolling without slip on the tube's outer wall
    /// (the tube model, its centre at rho = r + clearance) spins at omega - (rho / rc) gamma_dot e:
    /// fwd_r = rho, fwd_spin = -rho / rc with its own (2/5) mc rc^2 (turn_core_ball; docs/turning.md
    /// section 5.1).
    double fwd_r, fwd_Ic, fwd_spin, fwd_zeta;
} TurnModel;

/// At rest, upright, heading 0, at the origin; forwarder core at the bottom; turner core held at
/// the GB's centre (on the axle: the centre of mass stays centred).  Integrator RK4.
void turn_init(TurnModel *m, const Robot *rb);

/// Advances by dt seconds.  Returns 0, or -1 with a message (diverged, step size too small).
int turn_step(TurnModel *m, const Robot *rb, double dt, const TurnInputs *in, char *err, size_t errsz);

/// After the planar state jumped (`state`): turn the shell about its axle by dtheta, set its
/// rolling rate about the axle to theta_dot and the forwarder core to gamma, gamma_dot.  Position,
/// heading and lean stay.
void turn_sync_planar(TurnModel *m, double dtheta, double theta_dot, double gamma, double gamma_dot);

/// Moves the turner core to coordinate s (m) of `path` and stops it relative to its tube, taking
/// its momentum into the rest (plastic impact).  hold: clamp it there.
void turn_place_turner(TurnModel *m, const Robot *rb, TurnPath path, double s, bool hold, TurnFwdMode fwd);

/// Two-way coupling with a planar model that moves the forwarder core itself (the Box2D models,
/// docs/turning.md section 5.1): the accelerations the 3D model gives, at its current state with the
/// forwarder core at gamma, gamma_dot, when the core is driven by tau under its tube friction (the
/// forces of TURN_FWD_TORQUE) and the turner core does as `in` says: *theta_dd, the rate of change
/// of the rolling rate about the axle (omega' . e, the planar theta''), and *gamma_dd.  The Coulomb
/// drilling friction is stuck or slips as turn_step would start the step.  lead > 0: at the state
/// an explicit Euler step of lead seconds ahead instead (half a step: the step's midpoint, to second
/// order).  Changes nothing.
void turn_coupled_accel(const TurnModel *m, const Robot *rb, const TurnInputs *in, double gamma, double gamma_dot,
                        double tau, double lead, double *theta_dd, double *gamma_dd);

/// The forwarder core as the tube model has it, a ball rolling on the outer wall (fwd_r, fwd_Ic,
/// fwd_spin above), or (ball false) the thesis's core turning with its arm.
void turn_core_ball(TurnModel *m, const Robot *rb, bool ball);
/// The forwarder core's circle radius, inertia and tube friction the model takes: its own fwd_r,
/// fwd_Ic, fwd_zeta, or the robot's r, Ic, zeta where those are NAN.
void turn_fwd_core(const TurnModel *m, const Robot *rb, double *r, double *Ic, double *zeta);

/// What the dashboard and telemetry show.
typedef struct TurnOutputs {
    double X, Y;       ///< shell centre on the floor, m
    double heading;    ///< direction of the axle's normal in the floor plane, unwrapped, rad
    double lean;       ///< elevation of the axle's left end, rad (< 0: leaning to its left)
    double yaw_rate;   ///< d heading / dt, rad/s
    double omega_roll; ///< shell angular velocity along its axle, rad/s (the planar theta_dot)
    double speed;      ///< centre speed over the floor, m/s
    int ht_path;       ///< TurnPath the turner core is on
    double ht_s;       ///< its coordinate there: MM arc length in (-L/2, L/2], or GB y, m
    double ht_pos[3];  ///< turner core in the shell frame, m
} TurnOutputs;

void turn_outputs(const TurnModel *m, const Robot *rb, TurnOutputs *out);
/// Gravity's direction in the shell frame (body x forward, y the axle, z): the unit vector
/// Q^T (0, 0, -1) of the shell's attitude.
void turn_gravity_body(const TurnModel *m, double g[3]);

/// Energy T + V, J.
double turn_energy(const TurnModel *m, const Robot *rb);
/// dE/dt the model must satisfy in TURN_FWD_TORQUE mode: drive and push power minus friction, W.
double turn_power(const TurnModel *m, const Robot *rb, const TurnInputs *in);

/// The turner tube's geometry: point and tangent at ellipse parameter u (shell frame, m).
void turn_ht_point(const Robot *rb, double u, double p[3]);
/// Perimeter of the HT centre line, m.
double turn_ht_length(const Robot *rb);
/// Arc length from the front point to parameter u (continuous, grows with u), m.
double turn_ht_s_of_u(const Robot *rb, double u);
/// The parameter u in (-pi, pi] of path coordinate s, m.
double turn_ht_u_of_s(const Robot *rb, double s);
/// A position: "front", "back" (MM), "left", "right", "centre"/"center" (GB), or a number (m) on
/// *path.  Names set *path; a number keeps it.  Returns 0 or -1.
int turn_ht_parse_position(const Robot *rb, const char *text, TurnPath *path, double *s);

/// The small-lean closed form of a steady turn (SPEC 3.4, docs/turning.md section 4).
typedef struct TurnClosedForm {
    double J_P;   ///< inertia about the contact point as it enters the turn, kg m^2
    double S;     ///< internal masses' first moment below the centre, kg m
    double k;     ///< internal inertia about the vertical / Is (0 with drilling friction)
    double rho;   ///< radius of the centre's path, m
    double Omega; ///< heading rate, rad/s
    double lean;  ///< rad
} TurnClosedForm;

/// Pendulum-type frame, in general: md = sum m_i d_i (sideways first moment, kg m), J_P, S, I_int
/// (internal inertia about the vertical through the centre, kg m^2), rolling rate omega (rad/s).
TurnClosedForm turn_closed_form(double R, double g, double Is, double J_P, double S, double I_int, double md,
                                double omega, bool drilling_friction);
/// Our robot: turner core held on the GB at y = d (m; d = ht_a is the left axle end), forwarder
/// core hanging.
TurnClosedForm turn_closed_form_robot(const Robot *rb, double d, double omega, bool drilling_friction);

#endif

/* Box2D tube model (`model tubes`, SPEC 3.3, docs/geometry.md): the real cross-section.  The shell
 * carries the forwarder tube's walls (the MM ring and the two GB diameters, tubenet.h); the core is
 * a free ball inside them; gates G1-G4 are edge fixtures switched on and off; ports P1-P4 push and
 * pull the core with air (air.h); the shell rolls on a floor with friction and rolling resistance.
 * The circular sensors, the IMU and the gravity sensor (sensors.h) are telemetry columns. */
#ifndef RR_TUBES_H
#define RR_TUBES_H

#include <stdbool.h>
#include <stddef.h>

#include "sensors.h"
#include "model.h"
#include "tubenet.h"

extern const ModelOps tubes_model_ops;

/// True when mc holds the tube model.
bool tubes_active(const ModelCtx *mc);

/* Its actuators (gates, ports) are set through ModelOps (sim_set_gate / sim_set_port, typed); its
 * sensors are read through ModelOps.sensors (sim_sensor_view).  A closing gate edge the core still
 * overlaps waits until the core has left it (telemetry `gpend`). */

/// One line describing the gates and ports now (for `gate` / `port` without arguments; `what`
/// names the command in the message).  Returns 0, or -1 with a message when the model has none.
int tubes_describe(const ModelCtx *mc, const char *what, char *buf, size_t bufsz, char *err, size_t errsz);

/// The sensors (circular sensors, IMU, gravity sensor) after the last step, or NULL when the
/// tube model does not run: what a closed-loop gait reads (gait.h).
const Sensors *tubes_sensors(const ModelCtx *mc);

/// The network's geometry, or NULL when the tube model does not run.
const TnGeom *tubes_geom(const ModelCtx *mc);

/// The core's room against every solid wall now (fixed walls and the gate edges that are closed),
/// ideal geometry, m: negative when it overlaps one.  NAN when the tube model does not run.
double tubes_wall_gap(const ModelCtx *mc);

/// Wall-clock seconds spent inside Box2D's step by the tube model, or 0.
double tubes_box2d_seconds(const ModelCtx *mc);

/// The shell's velocity (m/s, world) and angular velocity (rad/s, ccw), for tests.  Returns 0 or -1.
int tubes_shell_velocity(const ModelCtx *mc, double v[2], double *omega);

/// Put the core at a point of the shell frame (m) with a velocity relative to the shell (m/s,
/// shell frame), for tests and demos.  The shell is left where it is.  Returns 0 or -1.
int tubes_place_core(ModelCtx *mc, double x, double y, double vx, double vy, char *err, size_t errsz);

/// The dissipative terms of the tube model (docs/geometry.md, "Energy budget"), each with its
/// setting: viscous `zeta` (the core along its tube and the shell's turn), the outer wall's liner
/// (its Coulomb friction `mu_core` and damping ratio `liner_damping`), rolling resistance `crr`,
/// and Box2D's contacts (restitution 0: impacts on the walls, gates and floor; friction `mu_core`
/// on the walls, 1.0 on the floor, which takes nothing while the shell rolls).
typedef enum { TUBES_DISS_ZETA, TUBES_DISS_LINER, TUBES_DISS_CRR, TUBES_DISS_CONTACTS, TUBES_DISS_N } TubesDissTerm;

/// J each term took since the model was built (the column `dissipated` is their sum since the
/// last reset).  Returns 0, or -1 when the tube model does not run.
int tubes_dissipation(const ModelCtx *mc, double out[TUBES_DISS_N]);

#endif

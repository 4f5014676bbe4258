/* Sensors (thesis ch. 2.3, SPEC 2): what a closed-loop gait may read, never the true state.
 *
 *   - circular sensors: copper rings round the tube at the four junctions and the four ports; a
 *     bit is 1 while the core's centre is within SENSOR_HALF_WIDTH of the ring along the tube;
 *   - the IMU: attitude (the shell's rolling angle, thesis sense, rad), angular rate (rad/s) and
 *     the accelerometer (specific force a - g of the shell centre in the shell frame, m/s^2), each
 *     with Gaussian noise of standard deviation noise (rad), noise (rad/s) and noise * 9.8 m/s^2
 *     from a seeded, deterministic generator (noise = 0: exact);
 *   - the gravity sensor: the unit vector of gravity in the shell frame. */
#ifndef RR_SENSORS_H
#define RR_SENSORS_H

#include <stdbool.h>
#include <stdint.h>

#include "robot.h"
#include "tubenet.h"
#include "turning.h"

#define SENSOR_HALF_WIDTH 0.01  ///< m: half the width of a circular sensor ring, along the tube
#define SENSOR_SEED 0x5eed2024u ///< the noise generator's seed at every model build

#define SENSOR_NJ TN_NJ ///< junction and port rings: 4 of each

/// What a closed-loop controller may read: the tube model's sensors and the IMU, never the state.
typedef struct SensorView {
    bool junction[SENSOR_NJ]; ///< circular sensors at J1..J4
    bool port[SENSOR_NJ];     ///< circular sensors at P1..P4
    double att;               ///< rad, IMU attitude (thesis sense)
    double rate;              ///< rad/s, IMU rolling rate
    double acc[2];            ///< m/s^2, IMU specific force in the shell frame
    double grav[2];           ///< gravity sensor: unit vector of gravity in the shell frame
    /* the 3D turning model's sensors (all 0 while it is off) */
    double yaw_rate;          ///< rad/s, IMU yaw-rate gyro: the heading's rate
    double gyro[3];           ///< rad/s, the IMU's three gyros: the shell's angular velocity (world axes)
    TurnPath ht_path;         ///< the HT core sensor: the path the turner core is on
    double ht_s;              ///< m, and where on it (ht_s of TurnOutputs)
    bool ht_stopped;          ///< the dams' (and GB ends') contact switch: the turner core rests against one
    /// The gravity sensor in 3D: the unit vector of gravity in the shell frame of the 3D model
    /// (body x forward, y the axle, z; docs/turning.md section 1).  grav3[1] is sin(lean) as the
    /// axle reads it; (grav3[0], grav3[2]) is grav's direction as the 3D shell has it.  Two-way the
    /// 3D shell is the one the forwarder core feels; its angle about the axle then departs from the
    /// planar model's (grav) while the ball turns leaned (sensors_down).
    double grav3[3];
    /// grav3 is the shell the forwarder core feels (two-way coupling, the 3D model on): the gravity
    /// sensor gaits read is then grav3's (sensors_down), else grav's.
    bool grav3_carries_core;
} SensorView;

/// The downward direction in the forwarder tube's plane, as an angle in the shell frame
/// (atan2 of grav's components): from grav3 when it carries the core (two-way coupling, the 3D
/// model on), else from grav (the planar shell).  In a leaned turn the planar shell's angle about
/// the axle is the integral of the rolling rate omega . e, while gravity turns in the shell's plane
/// at omega . e less (the axle's gravity component) times the rest of omega: the two part by the
/// heading rate times sin(lean), 0.9 rad within 7 s of a two-way turn at radius 2.
double sensors_down(const SensorView *v);

/// The tube model's sensor state.
typedef struct Sensors {
    bool junction[TN_NJ]; ///< rings at J1..J4
    bool port[TN_NJ];     ///< rings at P1..P4
    double att;           ///< rad, IMU attitude (thesis sense: grows as the ball rolls to +x)
    double rate;          ///< rad/s, IMU angular rate
    double acc[2];        ///< m/s^2, IMU specific force in the shell frame
    double grav[2];       ///< gravity direction in the shell frame (unit)
    uint64_t rng;         ///< generator state
    double v_prev[2];     ///< m/s, shell centre velocity at the last update
    bool have_prev;
} Sensors;

/// Fills v's planar part from the tube model's sensors s (NULL: all 0) and its 3D part from the
/// turning model (`on` false: all 0; the IMU is in the shell whatever the planar model); `two_way`:
/// the 3D shell carries the forwarder core (grav3_carries_core).
void sensors_view(SensorView *v, const Sensors *s, const TurnModel *turn, const Robot *rb, bool on, bool two_way);

void sensors_init(Sensors *s, uint64_t seed);

/// The circular sensors' bits for the core at graph position pos.
void sensors_update_rings(Sensors *s, const TnGeom *g, const TnPos *pos);

/// The IMU and gravity sensor: shell rolling angle theta (thesis sense), rate theta_dot, shell
/// angle in Box2D's sense (ccw, rad), centre velocity (m/s, world) after a step of dt, gravity g.
void sensors_update_imu(Sensors *s, double dt, double theta, double theta_dot, double shell_angle,
                        const double v[2], double g, double noise);

/// One standard normal deviate from the generator (Box-Muller on a xorshift64*).
double sensors_gauss(uint64_t *state);

#endif

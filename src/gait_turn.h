/* The turning gaits (thesis ch. 2.2.2-2.2.4, 4.2.3; docs/gaits.md, "Turning gaits"): circular
 * turning, the closed-loop heading gait, angular locomotion and slide.  They move the turner core
 * in the 3D turning model (turning.h) with the HT's ports (a push along the tube) and blocker
 * dams (catch), and run the planar forward gait (gait.c) for the forwarder core where they need
 * forward motion.  Their exits read only sensors: the IMU's yaw-rate gyro (SensorView.yaw_rate,
 * integrated by the gait into a heading), the IMU rolling rate, the HT's circular sensors and the
 * dams' contact switches; never the true floor position or heading.
 *
 * Hooks: gait.c's gait_tick calls gait_turn_tick every physics step; cmd.c's `gait` routes
 * the names below here. */
#ifndef RR_GAIT_TURN_H
#define RR_GAIT_TURN_H

#include <stdbool.h>
#include <stddef.h>

#include "sim.h"

/// Is NAME one of the turning gaits (turn-left turn-right heading angular slide-left slide-right)?
bool gait_turn_is(const char *name);
/// The i-th turning gait's name, or NULL past the last (for lists in messages and completion).
const char *gait_turn_name(int i);
/// Step `step` (0-based) of the turning gait with 1-based index `index` (the `tgait` column), or
/// NULL past its last step.
const char *gait_turn_step_name(int index, int step);
/// Starts a turning gait: argv[0] its name, then its arguments (`radius R`, DEG).  Replaces any
/// gait that runs, but keeps a running forward gait going.  Returns 0, or -1 with a message.
int gait_turn_start(Sim *sim, int argc, char **argv, char *err, size_t errsz);
/// Ends a turning gait (the turner core stays where it is); any planar gait keeps running.
void gait_turn_cancel(Sim *sim);
/// One physics step of the turning gaits (called from gait_tick before the planar engine).
void gait_turn_tick(Sim *sim);
void gait_turn_free(Sim *sim);
/// The IMU's yaw-rate gyro: the rate of the heading, rad/s (0 while the 3D model is off).
double gait_turn_gyro(const Sim *sim);

typedef struct GaitTurnStatus {
    const char *name;   ///< the turning gait that runs, or NULL
    const char *step;   ///< its step's name
    int step_index;     ///< 0-based
    int index;          ///< 1-based among the turning gaits (gait_turn_name(index - 1)), 0 none
    double heading_imu; ///< the gait's heading from the integrated gyro, rad (0 at the sim's reset)
    double target;      ///< heading or heading change asked, rad (heading, angular)
    double offset;      ///< turner core offset asked on the GB, m (turn, heading)
    int moves;          ///< angular: moves done
    bool done;          ///< the gait reached its aim
    const char *last;   ///< last message
} GaitTurnStatus;
void gait_turn_status(const Sim *sim, GaitTurnStatus *st);
/// A status line; returns false (buf untouched) when no turning gait runs and none has.
bool gait_turn_describe(const Sim *sim, char *buf, size_t bufsz);
/// `gait explain NAME` for a turning gait.  Returns 0 or -1.
int gait_turn_explain(const char *name, char *buf, size_t bufsz, char *err, size_t errsz);

#endif

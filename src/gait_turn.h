/* The turning gaits (thesis ch. 2.2.2-2.2.4, 4.2.3; docs/gaits.md, "Turning gaits"): circular
 * turning, the closed-loop heading gait, angular locomotion and slide.  They move the turner core
 * in the 3D turning model (turning.h) with the HT's ports (a push along the tube) and blocker
 * dams (catch), and run the planar forward gait (gait.c) for the forwarder core where they need
 * forward motion.  Their exits read only sensors: the IMU's yaw-rate gyro (SensorView.yaw_rate,
 * integrated by the gait into a heading), the IMU rolling rate, the HT's circular sensors and the
 * dams' contact switches; never the true floor position or heading.
 *
 * The gaits layer (gaits.h) owns the state (a GaitTurnRun) and ticks it every physics step before
 * the forward engine; it routes the names below here. */
#ifndef RR_GAIT_TURN_H
#define RR_GAIT_TURN_H

#include <stdbool.h>
#include <stddef.h>

#include "gait.h"
#include "sim.h"

/// Is NAME one of the turning gaits (turn-left turn-right heading angular slide-left slide-right)?
bool gait_turn_is(const char *name);
/// The i-th turning gait's name, or NULL past the last (for lists in messages and completion).
const char *gait_turn_name(int i);
/// Step `step` (0-based) of the turning gait with 1-based index `index` (the `tgait` column), or
/// NULL past its last step.
const char *gait_turn_step_name(int index, int step);
/// The turning gaits' state: one at a time (or none), and the IMU heading they integrate.
typedef struct TgRun GaitTurnRun;
GaitTurnRun *gait_turn_new(void);
void gait_turn_free(GaitTurnRun *r);
/// Back to no gait, IMU heading 0 (sim_reset).
void gait_turn_reset(GaitTurnRun *r);
/// Starts a turning gait: argv[0] its name, then its arguments (`radius R`, DEG).  Replaces any
/// gait that runs in fwd (the forwarder core's engine), but keeps a running forward gait going.
/// Returns 0, or -1 with a message.
int gait_turn_start(GaitTurnRun *r, GaitRun *fwd, Sim *sim, int argc, char **argv, char *err, size_t errsz);
/// Ends a turning gait (the turner core stays where it is); any planar gait keeps running.
void gait_turn_cancel(GaitTurnRun *r, Sim *sim);
/// The same, its last message "gait NAME: stopped: WHY" (WHY NULL: "gait NAME: ended").
void gait_turn_end(GaitTurnRun *r, Sim *sim, const char *why);
/// Angular locomotion's hold on the forwarder core (two ports injecting) ends: those ports off.
/// For a stop that no other gait follows (gaits_cancel, gaits_end); a planar gait that replaces
/// the turning gait sets the ports itself, and gait_turn_end leaves them to it.
void gait_turn_release(GaitTurnRun *r, Sim *sim);
/// One physics step of the turning gaits (before the forwarder's engine fwd).
void gait_turn_tick(GaitTurnRun *r, const GaitRun *fwd, Sim *sim);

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
/// What r runs now (r may be NULL: none).
void gait_turn_status(const GaitTurnRun *r, GaitTurnStatus *st);
/// A status line; returns false (buf untouched) when no turning gait runs and none has.
bool gait_turn_describe(const GaitTurnRun *r, char *buf, size_t bufsz);
/// `gait explain NAME` for a turning gait.  Returns 0 or -1.
int gait_turn_explain(const char *name, char *buf, size_t bufsz, char *err, size_t errsz);

#endif

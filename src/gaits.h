/* The gaits layer: owns both gait engines, the forwarder core's (gait.h: forward, reverse, the
 * timed gait, stop, jump) and the turner core's (gait_turn.h: turning, heading, angular, slide),
 * and runs them as the simulation's control hook (SimControl, sim.h) before each physics step,
 * as MuJoCo runs mjcb_control: the simulation knows the hook, not the gaits.  It also fills their
 * telemetry columns (gait, gait_step, mode, tgait, tgait_step).
 *
 * The layer installs itself on a Sim at the first gait started (gaits_run); until then the
 * simulation has no controller and the gait columns read 0. */
#ifndef RR_GAITS_H
#define RR_GAITS_H

#include <stdbool.h>
#include <stddef.h>

#include "gait.h"
#include "gait_turn.h"
#include "sim.h"

/// `gait NAME ARGS...` (argv[0] the gait's name, then its options, as the command gives them):
/// a gait of either engine, or `stop`.  Starting a planar gait or stop ends a turning gait.
/// Returns 0, or -1 with a message and nothing changed.
int gaits_run(Sim *sim, int argc, char **argv, char *err, size_t errsz);
/// 0 if NAME is a gait of either engine (or stop), else -1 with gaits_run's message (the pre-run check).
int gaits_check_name(const char *name, char *err, size_t errsz);
/// Ends the turning gait alone (a planar gait it drove goes on), saying "gait NAME: stopped: WHY".
void gaits_end_turning(Sim *sim, const char *why);
/// gaits_run for a planar gait with its options as a struct (tests).
int gaits_start(Sim *sim, const char *name, const GaitOptions *opt, char *err, size_t errsz);
/// Ends any gait of either engine at once (gates, ports and the turner core stay as they are).
void gaits_cancel(Sim *sim);
/// Ends any gait of either engine at once, each saying "gait NAME: stopped: WHY" (`gait` shows it).
void gaits_end(Sim *sim, const char *why);

/// `gait` alone: what runs now, one or two lines.
void gaits_describe(const Sim *sim, char *buf, size_t bufsz);
/// `gait explain NAME` for a gait of either engine.  Returns 0, or -1 with a message.
int gaits_explain(const char *name, char *buf, size_t bufsz, char *err, size_t errsz);

/// `speed S` of the running forward or reverse gait, now (0: full push).  Returns 0 or -1.
int gaits_set_speed(Sim *sim, double speed, char *err, size_t errsz);

/// What the engines run now (all "none" before the first gait).
void gaits_status(const Sim *sim, GaitStatus *st);
void gaits_turn_status(const Sim *sim, GaitTurnStatus *st);

/// Every gait name of both engines, i = 0, 1, ..., NULL past the last (messages, completion).
const char *gaits_name(int i);

#endif

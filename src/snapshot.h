/* A session as macro lines: what brings a fresh program (`reset all`) to a simulation's robot,
 * settings and model (snapshot_setup), and then to its planar state, drive and turner core
 * (snapshot_state).  The dashboard writes these into a recording whose session was too long to
 * replay (ui/record.c), and after `config` or `preset` into its journal.  Not reproduced: the 3D
 * model's floor position and heading (they start again from the origin), the tube model's gates
 * and ports, a running gait. */
#ifndef RR_SNAPSHOT_H
#define RR_SNAPSHOT_H

#include <stdio.h>

#include "sim.h"

/// `set` lines for every robot parameter that differs from the default (in an order in which each
/// step is a consistent robot) and for every setting, then `model NAME` unless it is the default.
void snapshot_setup(const Sim *sim, FILE *fp);

/// `state`, `turner` and `torque` lines for the planar state, the turner core's mode and the drive
/// now (a torque step sum is not reproduced: a comment line says so).
void snapshot_state(const Sim *sim, FILE *fp);

#endif

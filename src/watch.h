/* The watchdog (issue 11, SPEC "Further interfaces"): after each step it checks that the model's
 * state is one the model can represent, and stops the run with "t = ... s: what happened" when it
 * is not: values that are no longer finite, the shell deeper in the floor than WATCH_FLOOR_TOL, the
 * core further into a wall of its tube than WATCH_WALL_TOL_RC core radii (the tube model), or the
 * energy risen by more than the tolerance below with no work put in (E(t) - E(0) - work +
 * dissipated: the numerical residual, docs/geometry.md "Energy budget").  Model-agnostic: it reads
 * the telemetry sample, every WATCH_EVERY_S of simulated time, and the planar state every step,
 * through the model's context (model.h); a model's own checks (the tube model's walls) are its
 * ModelOps.check.  sim.c calls it (sim_step); it knows no Sim. */
#ifndef RR_WATCH_H
#define RR_WATCH_H

#include <stdbool.h>
#include <stddef.h>

#include "model.h"

#define WATCH_EVERY_S 0.01      ///< s of simulated time between the sample checks
#define WATCH_FLOOR_TOL 3e-3    ///< m: the shell centre this far below R is in the floor
#define WATCH_WALL_TOL_RC 0.5   ///< the core this many of its radii into a wall has left its tube
#define WATCH_ENERGY_ABS 0.05   ///< J: the energy residual allowed ...
#define WATCH_ENERGY_REL 0.05   ///< ... plus this share of (Ms + mc) g R, work and dissipation

/// The watchdog's reference: the energy, work and dissipation where it was last taken.
typedef struct WatchState {
    bool have_ref;  ///< false: take the reference at the next check
    double e0, w0, d0; ///< J
    long next;      ///< step count of the next sample check
    bool stopped;   ///< a step stopped because the state left what the model holds (headless: exit 1)
} WatchState;

/// The state was set by hand (reset, `state`, a rebuild, a new dt): the energy is measured anew.
void watch_rebase(WatchState *w);

/// Checks the planar state of the model in mc right after its step (before t advances): finite
/// values.  Returns 0, or -1 with "t = ... s: what happened" in err.
int watch_check_state(const ModelCtx *mc, char *err, size_t errsz);

/// The sample checks on sample s of the model in mc now (sim_step calls it every WATCH_EVERY_S;
/// tests feed it samples): finite columns, the floor, the model's own check, the energy.  The first
/// after a rebase takes the energy reference into w.  Returns 0 or -1 with the message.
int watch_judge(WatchState *w, const ModelCtx *mc, const TmSample *s, char *err, size_t errsz);

#endif

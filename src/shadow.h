/* The shadow model (`shadow analytic|arm|off`): a second planar model stepped beside the one that
 * drives, fed the same drive, so the two can be compared as they run (columns theta_ref,
 * theta_dot_ref, x_ref, ... and their gaps).  docs/models.md "The shadow model" says what each
 * pairing shows.
 *
 * The drive it is fed:
 *  - beside the analytic model or the arm rig: the same drive torque, step by step (a torque step
 *    sum evaluated at the same stage times), so an analytic shadow of the analytic model is that
 *    model run alone, bit for bit, and an analytic shadow of the arm rig is the analytic model run
 *    alone with the rig's drive;
 *  - beside the tube model, which has no drive torque (air pushes the core): the core's measured
 *    angle gamma(t) as a prescribed motion.  Over each step gamma follows the cubic Hermite curve
 *    through the tube model's (gamma, gamma_dot) at the step's ends; the analytic shadow finds the
 *    torque on the core that makes its gamma do that (its accelerations are linear in the torque)
 *    and integrates theta with it (RK4); an arm shadow gets that torque plus a stiff servo on the
 *    arm's angle.
 * The shadow starts from the driving model's state when it is switched on, and again after
 * `reset`, `state`, a robot change or a change of a setting the models step with (not `tol`,
 * `ring_dt`), and a model switch. */
#ifndef RR_SHADOW_H
#define RR_SHADOW_H

#include <stdbool.h>
#include <stddef.h>


typedef struct Sim Sim;

typedef enum { SHADOW_OFF = 0, SHADOW_ANALYTIC = 1, SHADOW_ARM = 2 } ShadowKind;

/// What the shadow is fed: the drive torque, or the driving model's core angle as a prescribed
/// motion; AUTO: the angle beside the tube model (it has no drive torque), else the torque.
typedef enum { SHADOW_FEED_AUTO = 0, SHADOW_FEED_TORQUE = 1, SHADOW_FEED_ANGLE = 2 } ShadowFeed;

/// "off", "analytic", "arm".
const char *shadow_kind_name(ShadowKind k);
/// Parses a kind name.  Returns 0 or -1.
int shadow_kind_parse(const char *name, ShadowKind *out);

/// Starts (or switches, or with SHADOW_OFF stops) the shadow of SIM from SIM's present state: it
/// installs itself as SIM's shadow hook (sim.h, SimShadow), which steps it, fills its columns and
/// starts it again after `reset`, `state`, `set` and a model switch.
/// Returns 0 or -1 with a message; on error the shadow is as it was.
int shadow_set(Sim *sim, ShadowKind kind, ShadowFeed feed, char *err, size_t errsz);
/// Whether the running shadow is fed the core's angle (false: the torque, or off).
bool shadow_fed_angle(const Sim *sim);
/// The running kind (SHADOW_OFF: none).
ShadowKind shadow_kind(const Sim *sim);
/// The shadow's planar state [theta, theta_dot, gamma, gamma_dot] and its shell centre (x, y), m.
/// Returns 0, or -1 while off.
int shadow_state(const Sim *sim, double *q, double *x, double *y);

#endif

/* Two-way coupling of the 3D turning model with a planar model that moves the forwarder core
 * itself (the Box2D models arm and tubes; docs/turning.md section 5.1).  The 3D effects the
 * planar equations lack (the lean, the turn, the turner core's mass) enter the planar model as two
 * extra generalized forces, conjugate to theta and gamma, held over the next step: the forces that
 * make the planar equations give, at the state now, the accelerations the 3D model gives when it
 * moves the forwarder core itself under the same drive.  The 3D model then follows the planar
 * model's gamma(t) as in the one-way coupling. */
#ifndef RR_COUPLING_H
#define RR_COUPLING_H

#include "robot.h"
#include "turning.h"

/// The extra generalized forces (N m) for the planar state q = [theta, theta_dot, gamma,
/// gamma_dot] (consistent kinematics) under drive tau, with the 3D model m at the same instant and
/// its turner core as `in` says: q_theta on the shell's rolling, q_gamma between the forwarder
/// core and the shell.  Both 0 (to rounding) when the 3D model is the planar one (no turner mass,
/// upright, rolling straight).  lead: where in the step they are evaluated, s after its start (half
/// the step: the midpoint, second order in dt; 0: the start, first order).  sync (rad/s^2, 0: none):
/// an extra theta'' for the planar model to take over the step, the core's motion relative to the
/// shell unchanged (its generalized impulse through the planar mass matrix): sim.c gives half the
/// miss omega_3d - theta_dot (clamped) over dt, which brings the model's rolling rate back to the
/// 3D model's where what the prediction does not know parted them (plastic stops of the turner
/// core, the core's impacts on closed gates and its rest against them, slip; docs/turning.md
/// section 5.1).
void coupling_forces(const TurnModel *m, const Robot *rb, const TurnInputs *in, const double *q, double tau,
                     double lead, double sync, double *q_theta, double *q_gamma);

#endif

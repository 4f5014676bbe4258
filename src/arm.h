/* Box2D arm rig (`model arm`): the thesis's Adams "direct generic motion" (ch. 4.2.1).  The core
 * is a point mass on a rigid, massless arm pivoted at the shell centre; the drive torque acts
 * between arm and shell; the shell rolls on a flat floor with friction high enough not to slip.
 * It must track the analytic `consistent` model: the project's main cross-validation. */
#ifndef RR_ARM_H
#define RR_ARM_H

#include "model.h"

extern const ModelOps arm_model_ops;

/// Wall-clock seconds spent inside Box2D's step by the arm rig in mc, or 0 when mc holds another
/// model (the tube model's: tubes_box2d_seconds).
double arm_box2d_seconds(const ModelCtx *mc);

#endif

/* The settings (`set dt 1e-3`, `set integrator dopri5`, ...) as the simulation holds them.  Their
 * table (names, ranges, help) is sim.h's sim_settings; the models read them through their context
 * (model.h), so this header stands apart from both. */
#ifndef RR_SETTINGS_H
#define RR_SETTINGS_H

#include <stdbool.h>

#include "ode.h"
#include "planar.h"

/// How the planar and the 3D turning model are coupled (docs/turning.md section 5).
typedef enum SimCoupling {
    SIM_COUPLE_ONE_WAY = 0, ///< the planar model prescribes the forwarder core; it feels nothing of the 3D motion
    /// analytic (consistent): the 3D model integrates the core, the planar state is read back; arm,
    /// tubes: the 3D effects enter their step as generalized forces (coupling.h, ModelInput.q_theta, q_gamma)
    SIM_COUPLE_TWO_WAY = 1,
} SimCoupling;

typedef struct SimConfig {
    double dt;                ///< physics step, s
    OdeMethod integrator;     ///< for the analytic model and the 3D turning model
    OdeAdaptive adaptive;     ///< tolerances for ODE_DOPRI5
    PlanarVariant variant;    ///< analytic model variant
    double expect_tol;        ///< default absolute tolerance of `expect a == b`
    double ring_dt;           ///< seconds between ring-buffer samples
    double arm_substep;       ///< model arm: the largest Box2D step, s (a step dt takes ceil(dt / it))
    bool turning;             ///< step the 3D turning model after the planar one (`set turning on|off`)
    SimCoupling coupling;     ///< planar and 3D models coupled one way or both (`set coupling`)
} SimConfig;

#endif

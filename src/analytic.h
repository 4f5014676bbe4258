/* The analytic planar model (`model analytic`): the thesis's Simulink model, eqs 3.22-3.34 in
 * either variant (planar.h), integrated with RK4 or dopri5 (ode.h).  In two-way coupling (`set
 * coupling two-way`, variant consistent, the 3D model on) it steps the 3D turning model itself
 * (MODEL_OWN_3D) and reads the planar state back from it (docs/turning.md section 5). */
#ifndef RR_ANALYTIC_H
#define RR_ANALYTIC_H

#include "model.h"

extern const ModelOps analytic_model_ops;

#endif

/* The registry of models: the one list `model NAME`, `help model`, the command line's completion,
 * the shadow and the error messages read.  A new model is one file with a ModelOps (model.h) and
 * one line in models.c (docs/models.md, "Adding a model"). */
#ifndef RR_MODELS_H
#define RR_MODELS_H

#include "model.h"

#define SIM_MODELS_MAX 16 ///< the registry's room: the built-in models and those registered

/// The models, in the order `help model` lists them, ended by NULL.
extern const ModelOps *sim_models[SIM_MODELS_MAX + 1];

/// The model called `name`, or NULL.
const ModelOps *sim_model_find(const char *name);

/// The model called `name`, or NULL with "unknown model 'NAME' (models: analytic, arm, tubes)" in
/// err: the one wording of that error (`model NAME` when it runs, and the pre-run check).
const ModelOps *sim_model_lookup(const char *name, char *err, size_t errsz);

/// Adds a model to the registry (a test's or a plug-in's, beside the built-in ones: `model NAME`
/// then builds it).  Returns 0, or -1 when the name is taken or the registry is full.
int sim_model_register(const ModelOps *m);

/// The first model with all of `flags` (e.g. MODEL_HAS_TUBES, for a message naming the model to
/// switch to), or NULL.
const ModelOps *sim_model_with(unsigned flags);

#endif

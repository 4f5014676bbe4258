#include "models.h"

#include <stdio.h>
#include <string.h>

#include "analytic.h"
#include "arm.h"
#include "tubes.h"

const ModelOps *sim_models[SIM_MODELS_MAX + 1] = {
    &analytic_model_ops,
    &arm_model_ops,
    &tubes_model_ops,
};

const ModelOps *sim_model_find(const char *name)
{
    for (int i = 0; sim_models[i]; i++)
        if (strcmp(sim_models[i]->name, name) == 0)
            return sim_models[i];
    return NULL;
}

const ModelOps *sim_model_lookup(const char *name, char *err, size_t errsz)
{
    const ModelOps *m = sim_model_find(name);
    if (m)
        return m;
    size_t len = (size_t)snprintf(err, errsz, "unknown model '%s' (models:", name);
    for (int i = 0; sim_models[i] && len < errsz; i++)
        len += (size_t)snprintf(err + len, errsz - len, "%s %s", i ? "," : "", sim_models[i]->name);
    if (len < errsz)
        snprintf(err + len, errsz - len, ")");
    return NULL;
}

int sim_model_register(const ModelOps *m)
{
    int n = 0;
    while (sim_models[n])
        n++;
    if (n == SIM_MODELS_MAX || !m->name || sim_model_find(m->name))
        return -1;
    sim_models[n] = m;
    return 0;
}

const ModelOps *sim_model_with(unsigned flags)
{
    for (int i = 0; sim_models[i]; i++)
        if ((sim_models[i]->flags & flags) == flags)
            return sim_models[i];
    return NULL;
}

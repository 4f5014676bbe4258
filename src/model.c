#include "model.h"

unsigned model_flags(const ModelCtx *mc)
{
    const ModelOps *m = mc->model;
    if (!m)
        return 0;
    return m->flags | (m->flags_now ? m->flags_now(mc) : 0);
}

void model_turn_settings(TurnModel *turn, const SimConfig *cfg)
{
    turn->integrator = cfg->integrator;
    turn->adaptive.rtol = cfg->adaptive.rtol;
    turn->adaptive.atol = cfg->adaptive.atol;
    turn->adaptive.h_min = cfg->adaptive.h_min;
}

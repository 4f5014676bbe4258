#include "watch.h"

#include <math.h>
#include <stdio.h>

void watch_rebase(WatchState *w)
{
    w->have_ref = false;
    w->next = 0;
    w->stopped = false;
}

/* The energy residual allowed: numerical, so it scales with the energies in play. */
static double energy_tol(const WatchState *w, const ModelCtx *mc)
{
    const Robot *rb = mc->robot;
    double scale = (rb->Ms + rb->mc) * rb->g * rb->R + fabs(*mc->work - w->w0) + fabs(*mc->dissipated - w->d0);
    return WATCH_ENERGY_ABS + WATCH_ENERGY_REL * scale;
}

int watch_check_state(const ModelCtx *mc, char *err, size_t errsz)
{
    const double *q = mc->q;
    for (int i = 0; i < PL_N; i++)
        if (!isfinite(q[i])) {
            bool rk4 = (model_flags(mc) & MODEL_INTEGRATOR) && mc->cfg->integrator == ODE_RK4;
            snprintf(err, errsz, "t = %.6g s: the %s model's state is no longer finite (%s = %g; try a smaller dt%s)",
                     *mc->t + mc->cfg->dt, mc->model->name, i == PL_THETA ? "theta" : i == PL_THETA_DOT ? "theta_dot" : i == PL_GAMMA ? "gamma" : "gamma_dot",
                     q[i], rk4 ? " or `set integrator dopri5`" : "");
            return -1;
        }
    return 0;
}

int watch_judge(WatchState *w, const ModelCtx *mc, const TmSample *sp, char *err, size_t errsz)
{
    const TmSample s = *sp;
    const char *name = mc->model->name;
    double t = *mc->t;
    for (int c = 0; c < TM_COUNT; c++)
        if (!isfinite(s.v[c])) {
            snprintf(err, errsz, "t = %.6g s: %s is no longer finite (%g) in the %s model", t,
                     telemetry_columns[c].name, s.v[c], name);
            return -1;
        }
    const Robot *rb = mc->robot;
    double sink = rb->R - s.v[TM_Y];
    if (sink > WATCH_FLOOR_TOL) {
        snprintf(err, errsz, "t = %.6g s: the shell is %.1f mm deep in the floor (the %s model holds %.0f mm)",
                 t, 1e3 * sink, name, 1e3 * WATCH_FLOOR_TOL);
        return -1;
    }
    if (mc->model->check && mc->model->check(mc, &s, err, errsz) != 0)
        return -1;
    double e = s.v[TM_ENERGY];
    if (!w->have_ref) {
        w->have_ref = true;
        w->e0 = e;
        w->w0 = *mc->work;
        w->d0 = *mc->dissipated;
        return 0;
    }
    double res = e - w->e0 - (*mc->work - w->w0) + (*mc->dissipated - w->d0), tol = energy_tol(w, mc);
    if (res > tol) {
        snprintf(err, errsz,
                 "t = %.6g s: the energy rose by %.3g J more than the work put in (E - E0 - work + dissipated; "
                 "the %s model allows %.3g J)",
                 t, res, name, tol);
        return -1;
    }
    return 0;
}

#include "watch.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim.h"
#include "tubenet.h"
#include "tubes.h"

void watch_rebase(WatchState *w)
{
    w->have_ref = false;
    w->next = 0;
    w->stopped = false;
}

/* The energy residual allowed: numerical, so it scales with the energies in play. */
static double energy_tol(const Sim *sim)
{
    const Robot *rb = &sim->robot;
    const WatchState *w = &sim->watch;
    double scale = (rb->Ms + rb->mc) * rb->g * rb->R + fabs(sim->work - w->w0) + fabs(sim->dissipated - w->d0);
    return WATCH_ENERGY_ABS + WATCH_ENERGY_REL * scale;
}

int watch_check_state(const Sim *sim, char *err, size_t errsz)
{
    for (int i = 0; i < PL_N; i++)
        if (!isfinite(sim->q[i])) {
            snprintf(err, errsz, "t = %.6g s: the %s model's state is no longer finite (%s = %g; try a smaller dt%s)",
                     sim->t + sim->cfg.dt, sim->model->name, i == PL_THETA ? "theta" : i == PL_THETA_DOT ? "theta_dot" : i == PL_GAMMA ? "gamma" : "gamma_dot",
                     sim->q[i], strcmp(sim->model->name, "analytic") == 0 && sim->cfg.integrator == ODE_RK4 ? " or `set integrator dopri5`" : "");
            return -1;
        }
    return 0;
}

int watch_check(Sim *sim, char *err, size_t errsz)
{
    WatchState *w = &sim->watch;
    if (w->have_ref && sim->steps < w->next)
        return 0;
    long every = lround(WATCH_EVERY_S / sim->cfg.dt);
    w->next = sim->steps + (every < 1 ? 1 : every);
    TmSample s;
    sim_sample(sim, &s);
    return watch_judge(sim, &s, err, errsz);
}

int watch_judge(Sim *sim, const TmSample *sp, char *err, size_t errsz)
{
    const TmSample s = *sp;
    WatchState *w = &sim->watch;
    for (int c = 0; c < TM_COUNT; c++)
        if (!isfinite(s.v[c])) {
            snprintf(err, errsz, "t = %.6g s: %s is no longer finite (%g) in the %s model", sim->t,
                     telemetry_columns[c].name, s.v[c], sim->model->name);
            return -1;
        }
    const Robot *rb = &sim->robot;
    double sink = rb->R - s.v[TM_Y];
    if (sink > WATCH_FLOOR_TOL) {
        snprintf(err, errsz, "t = %.6g s: the shell is %.1f mm deep in the floor (the %s model holds %.0f mm)",
                 sim->t, 1e3 * sink, sim->model->name, 1e3 * WATCH_FLOOR_TOL);
        return -1;
    }
    const TnGeom *g = tubes_geom(sim);
    if (g) {
        double into = fmax(-tubes_wall_gap(sim), tn_centreline_distance(g, s.v[TM_CORE_SX], s.v[TM_CORE_SY]) - g->c);
        if (into > WATCH_WALL_TOL_RC * g->rc) {
            snprintf(err, errsz,
                     "t = %.6g s: the core left its tube: %.1f mm into a wall (clearance %.1f mm, tolerance rc/2 = %.1f mm)",
                     sim->t, 1e3 * into, 1e3 * g->c, 1e3 * WATCH_WALL_TOL_RC * g->rc);
            return -1;
        }
    }
    double e = s.v[TM_ENERGY];
    if (!w->have_ref) {
        w->have_ref = true;
        w->e0 = e;
        w->w0 = sim->work;
        w->d0 = sim->dissipated;
        return 0;
    }
    double res = e - w->e0 - (sim->work - w->w0) + (sim->dissipated - w->d0), tol = energy_tol(sim);
    if (res > tol) {
        snprintf(err, errsz,
                 "t = %.6g s: the energy rose by %.3g J more than the work put in (E - E0 - work + dissipated; "
                 "the %s model allows %.3g J)",
                 sim->t, res, sim->model->name, tol);
        return -1;
    }
    return 0;
}

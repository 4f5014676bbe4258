#include "analytic.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "watch.h"

typedef struct AnalyticCtx {
    const PlanarCoef *coef;
    const Drive *drive; ///< evaluated at each stage when smooth (STEP sums)
    double tau;         ///< held over the step otherwise
} AnalyticCtx;

static void analytic_deriv(double t, const double *x, double *dx, void *vctx)
{
    const AnalyticCtx *ctx = vctx;
    double tau = ctx->drive ? drive_eval(ctx->drive, t) : ctx->tau;
    dx[PL_THETA] = x[PL_THETA_DOT];
    dx[PL_GAMMA] = x[PL_GAMMA_DOT];
    planar_accel(ctx->coef, x, tau, &dx[PL_THETA_DOT], &dx[PL_GAMMA_DOT]);
}

/* Adds a planar step from q0 to mc->q under drive tau to the energy budget: the drive's power
 * tau gamma_dot and the viscous friction's zeta (theta_dot^2 + gamma_dot^2), trapezoid rule. */
static void planar_budget(ModelCtx *mc, const double *q0, double tau, double dt)
{
    const double *q1 = mc->q;
    double z = mc->robot->zeta;
    *mc->work += tau * 0.5 * (q0[PL_GAMMA_DOT] + q1[PL_GAMMA_DOT]) * dt;
    *mc->dissipated += z * 0.5 *
                       (q0[PL_THETA_DOT] * q0[PL_THETA_DOT] + q0[PL_GAMMA_DOT] * q0[PL_GAMMA_DOT] +
                        q1[PL_THETA_DOT] * q1[PL_THETA_DOT] + q1[PL_GAMMA_DOT] * q1[PL_GAMMA_DOT]) *
                       dt;
}

static int analytic_init(ModelCtx *mc, char *err, size_t errsz)
{
    (void)mc, (void)err, (void)errsz;
    return 0;
}

/* The model holds the ball on the floor and rolling without slip, whatever force that takes: it
 * says so (once per run) when the floor would have to pull the ball down or grip harder than
 * mu_floor allows (docs/models.md section 5). */
static void analytic_check_floor(ModelCtx *mc, double t, double tau)
{
    const unsigned both = WARN_FLOOR_PULL | WARN_FLOOR_SLIP;
    if ((mc->warn->raised & both) == both)
        return;
    double fn, ft;
    planar_floor_force(mc->coef, mc->robot, mc->q, tau, &fn, &ft);
    if (fn < 0.0)
        warn_once(mc->warn, WARN_FLOOR_PULL,
                  "t = %.6g s: the analytic model needs the floor to pull the ball down (fn = %.4g N): the ball "
                  "would leave the floor; the model no longer holds (docs/models.md section 5)", t, fn);
    else if (fabs(ft) > mc->robot->mu_floor * fn)
        warn_once(mc->warn, WARN_FLOOR_SLIP,
                  "t = %.6g s: the analytic model needs a floor friction |ft| = %.4g N above mu_floor fn = %.4g N: "
                  "the ball would slip; the model no longer holds (docs/models.md section 5)", t, fabs(ft),
                  mc->robot->mu_floor * fn);
}

/* Two-way coupling (docs/turning.md section 5): the 3D turning model integrates the forwarder core
 * itself under the drive, so the core feels the lean and the turn, and the planar state is read
 * back from it, so the rolling feels what the turn does to the shell.  The 3D equations are the
 * consistent variant's: with `thesis` the coupling stays one-way. */
static bool analytic_two_way(const ModelCtx *mc)
{
    const SimConfig *cfg = mc->cfg;
    return mc->turn && cfg->turning && cfg->coupling == SIM_COUPLE_TWO_WAY && cfg->variant == PLANAR_CONSISTENT;
}

static unsigned analytic_flags_now(const ModelCtx *mc)
{
    return analytic_two_way(mc) ? MODEL_OWN_3D : 0;
}

static int analytic_step_3d(ModelCtx *mc, double dt, double tau, char *err, size_t errsz)
{
    TurnInputs *in = mc->turn_in;
    TurnModel *turn = mc->turn;
    in->fwd = TURN_FWD_TORQUE;
    in->tau = tau;
    model_turn_settings(turn, mc->cfg);
    const Robot *rb = mc->robot;
    TurnOutputs o;
    turn_outputs(turn, rb, &o);
    double w0 = o.omega_roll, gd0 = turn->x[TS_GAMMA_DOT], p0 = turn_power(turn, rb, in);
    if (turn_step(turn, rb, dt, in, err, errsz) != 0)
        return -1;
    turn_outputs(turn, rb, &o);
    double gd1 = turn->x[TS_GAMMA_DOT], p1 = turn_power(turn, rb, in);
    double *q = mc->q;
    q[PL_THETA] += 0.5 * (w0 + o.omega_roll) * dt; /* the rolling about the axle */
    q[PL_THETA_DOT] = o.omega_roll;
    q[PL_GAMMA] = turn->x[TS_GAMMA];
    q[PL_GAMMA_DOT] = gd1;
    /* the energy budget of the 3D model (its energy is the `energy` column then) */
    double work = tau * 0.5 * (gd0 + gd1) * dt;
    *mc->work += work;
    *mc->dissipated += work - 0.5 * (p0 + p1) * dt;
    return 0;
}

/* in->q_theta, in->q_gamma are not taken: two-way with `consistent`, the 3D reaction reaches this
 * model through analytic_step_3d, which integrates the 3D equations themselves; with `thesis` the
 * coupling stays one-way (its equations are not the 3D ones' planar limit). */
static int analytic_step(ModelCtx *mc, double dt, const ModelInput *in, char *err, size_t errsz)
{
    double tau = in->tau, t = *mc->t;
    if (analytic_two_way(mc)) {
        if (analytic_step_3d(mc, dt, tau, err, errsz) != 0)
            return -1;
        if (watch_check_state(mc, err, errsz) != 0)
            return MODEL_INVALID;
        analytic_check_floor(mc, t + dt, tau);
        return 0;
    }
    AnalyticCtx ctx = {
        .coef = mc->coef, .drive = in->drive && in->drive->kind == DRIVE_STEPS ? in->drive : NULL, .tau = tau};
    double q0[PL_N];
    memcpy(q0, mc->q, sizeof q0);
    if (mc->cfg->integrator == ODE_RK4) {
        ode_rk4_step(analytic_deriv, &ctx, PL_N, t, mc->q, dt);
    } else if (ode_dopri5(analytic_deriv, &ctx, PL_N, t, t + dt, mc->q, mc->adaptive) != 0) {
        snprintf(err, errsz, "adaptive integrator: step size fell below %g s at t = %g s", mc->adaptive->h_min, t);
        return -1;
    }
    if (watch_check_state(mc, err, errsz) != 0)
        return MODEL_INVALID;
    planar_budget(mc, q0, tau, dt);
    analytic_check_floor(mc, t + dt, tau);
    return 0;
}

/* The columns the analytic model owns: where the bodies are, the energy and the floor's force,
 * from the planar state (a Box2D model fills these from its bodies). */
static void analytic_fill(const ModelCtx *mc, TmSample *s)
{
    const Robot *rb = mc->robot;
    const double *q = mc->q;
    double phi = q[PL_THETA] + q[PL_GAMMA];
    double side = mc->coef->b < 0.0 ? -1.0 : 1.0; /* the thesis variant puts the core ahead */
    s->v[TM_X] = rb->R * q[PL_THETA];
    s->v[TM_Y] = rb->R;
    s->v[TM_V] = rb->R * q[PL_THETA_DOT];
    s->v[TM_XC] = rb->R * q[PL_THETA] + side * rb->r * sin(phi);
    s->v[TM_YC] = rb->R - rb->r * cos(phi);
    s->v[TM_ENERGY] = analytic_two_way(mc) ? turn_energy(mc->turn, rb) : planar_energy(mc->coef, q);
    /* the torque of the last step: its column, which the owner has filled */
    planar_floor_force(mc->coef, rb, q, s->v[TM_TAU], &s->v[TM_FN], &s->v[TM_FT]);
}

const ModelOps analytic_model_ops = {
    .name = "analytic",
    .help = "the thesis's Simulink model (eqs 3.22-3.34), variant consistent or thesis",
    .flags = MODEL_INTEGRATOR,
    .flags_now = analytic_flags_now,
    .init = analytic_init,
    .step = analytic_step,
    .fill = analytic_fill,
};

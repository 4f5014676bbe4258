#include "shadow.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ode.h"
#include "planar.h"
#include "models.h"
#include "sim.h"

/* The shadow runs its model in a context of its own (model.h): robot, settings, planar state,
 * time, energy accumulators, warnings and the model's data, nothing else (no ring, no log, no
 * gaits, no 3D model).  A model touches no more than its context, so the shadow steps the very code
 * the model runs alone.  The context points into the ShadowRef, which stays where it is on the heap. */
typedef struct ShadowRef {
    ModelCtx mc;
    Robot robot;
    SimConfig cfg;
    PlanarCoef coef;
    double q[PL_N];
    double t;                ///< s
    double work, dissipated; ///< J, its own budget (not shown)
    WarnQueue warn;          ///< its warnings (not shown: the driving model's are)
    WatchState watch;
} ShadowRef;

typedef struct Shadow {
    ShadowKind kind;
    ShadowFeed feed; ///< as asked
    bool prescribed; ///< fed the driving model's core angle (the feed, resolved)
    ShadowRef *ref;
    double tau;      ///< torque the shadow's core got over the last step, N m
} Shadow;

/* Arm shadow beside the tube model: a servo on the arm's angle around the inverse-dynamics
 * torque, critically damped at this natural frequency (rad/s); omega dt = 0.06 at dt = 1 ms. */
#define SHADOW_SERVO_W 60.0

static const char *const kind_names[] = {"off", "analytic", "arm"};

const char *shadow_kind_name(ShadowKind k)
{
    return (unsigned)k < sizeof kind_names / sizeof *kind_names ? kind_names[k] : "?";
}

int shadow_kind_parse(const char *name, ShadowKind *out)
{
    for (unsigned i = 0; i < sizeof kind_names / sizeof *kind_names; i++)
        if (strcmp(name, kind_names[i]) == 0) {
            *out = (ShadowKind)i;
            return 0;
        }
    return -1;
}

static int hook_sync(Sim *sim, void *user, char *err, size_t errsz);
static int hook_step(Sim *sim, void *user, const double *q0, double dt, char *err, size_t errsz);
static void hook_fill(const Sim *sim, const void *user, TmSample *s);
static void hook_free(void *user);

/* The shadow installed in sim (sim.h's SimShadow hook), or NULL. */
static const Shadow *shadow_of(const Sim *sim)
{
    return sim->shadow.step == hook_step ? sim->shadow.user : NULL;
}

ShadowKind shadow_kind(const Sim *sim)
{
    const Shadow *sh = shadow_of(sim);
    return sh ? sh->kind : SHADOW_OFF;
}

static void ref_free(ShadowRef *r)
{
    if (!r)
        return;
    if (r->mc.model && r->mc.model->destroy)
        r->mc.model->destroy(&r->mc);
    free(r);
}

/* Builds SH's model from SIM's present state into a fresh context of its own. */
static int ref_build(Shadow *sh, const Sim *sim, ShadowKind kind, ShadowFeed feed, char *err, size_t errsz)
{
    bool air = sim->model && (sim_model_flags(sim) & MODEL_HAS_TUBES); /* no drive torque: air moves the core */
    if (air && feed == SHADOW_FEED_TORQUE) {
        snprintf(err, errsz, "shadow: the tube model has no drive torque to feed it (air pushes the core): "
                             "feed it the core's angle (shadow %s angle)", shadow_kind_name(kind));
        return -1;
    }
    const ModelOps *m = sim_model_find(shadow_kind_name(kind));
    if (!m) {
        snprintf(err, errsz, "shadow: the %s model is not in this build", shadow_kind_name(kind));
        return -1;
    }
    ShadowRef *r = calloc(1, sizeof *r);
    if (!r) {
        snprintf(err, errsz, "shadow: out of memory");
        return -1;
    }
    r->robot = sim->robot;
    r->cfg = sim->cfg;
    r->cfg.turning = false;
    r->coef = planar_coef(&r->robot, r->cfg.variant);
    memcpy(r->q, sim->q, sizeof r->q);
    r->t = sim->t;
    r->mc = (ModelCtx){.model = m, .robot = &r->robot, .cfg = &r->cfg, .adaptive = &r->cfg.adaptive,
                       .coef = &r->coef, .q = r->q, .t = &r->t, .work = &r->work, .dissipated = &r->dissipated,
                       .warn = &r->warn, .watch = &r->watch};
    if (m->init(&r->mc, err, errsz) != 0) {
        free(r);
        return -1;
    }
    sh->kind = kind;
    sh->feed = feed;
    sh->prescribed = feed == SHADOW_FEED_ANGLE || (feed == SHADOW_FEED_AUTO && air);
    sh->ref = r;
    sh->tau = 0.0;
    return 0;
}

bool shadow_fed_angle(const Sim *sim)
{
    const Shadow *sh = shadow_of(sim);
    return sh && sh->prescribed;
}

int shadow_set(Sim *sim, ShadowKind kind, ShadowFeed feed, char *err, size_t errsz)
{
    if (kind == SHADOW_OFF) {
        sim_set_shadow(sim, NULL);
        return 0;
    }
    Shadow *sh = calloc(1, sizeof *sh);
    if (!sh) {
        snprintf(err, errsz, "shadow: out of memory");
        return -1;
    }
    if (ref_build(sh, sim, kind, feed, err, errsz) != 0) {
        free(sh);
        return -1;
    }
    sim_set_shadow(sim, &(SimShadow){.sync = hook_sync, .step = hook_step, .fill = hook_fill, .free = hook_free,
                                     .user = sh});
    return 0;
}

/* Restarts the running shadow from SIM's present state (robot, settings, model, state). */
static int hook_sync(Sim *sim, void *user, char *err, size_t errsz)
{
    Shadow *sh = user, next = {0};
    if (ref_build(&next, sim, sh->kind, sh->feed, err, errsz) != 0) {
        char why[512];
        snprintf(why, sizeof why, "%s", err);
        snprintf(err, errsz, "the %s shadow stopped: %s", shadow_kind_name(sh->kind), why);
        return -1; /* sim removes it */
    }
    ref_free(sh->ref);
    *sh = next;
    return 0;
}

static void hook_free(void *user)
{
    Shadow *sh = user;
    ref_free(sh->ref);
    free(sh);
}

/* ---- the prescribed core angle (beside the tube model) ------------------------------------ */

/* gamma over a step as the cubic Hermite curve through (g0, gd0) at 0 and (g1, gd1) at h. */
typedef struct Hermite {
    double g0, gd0, g1, gd1, h;
} Hermite;

static void hermite_eval(const Hermite *c, double s, double *g, double *gd, double *gdd)
{
    double h = c->h, u = s / h;
    double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
    double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
    *g = h00 * c->g0 + h10 * h * c->gd0 + h01 * c->g1 + h11 * h * c->gd1;
    double d00 = 6 * u * u - 6 * u, d10 = 3 * u * u - 4 * u + 1, d01 = -d00, d11 = 3 * u * u - 2 * u;
    *gd = (d00 * c->g0 + d01 * c->g1) / h + d10 * c->gd0 + d11 * c->gd1;
    double e00 = 12 * u - 6, e10 = 6 * u - 4, e01 = -e00, e11 = 6 * u - 2;
    *gdd = (e00 * c->g0 + e01 * c->g1) / (h * h) + (e10 * c->gd0 + e11 * c->gd1) / h;
}

/* The torque on the core that gives it gamma'' = gdd in state x, and the theta'' it then gives:
 * both accelerations are affine in the torque (planar_accel). */
static double planar_inverse(const PlanarCoef *c, const double *x, double gdd, double *theta_dd)
{
    double a0, b0, a1, b1;
    planar_accel(c, x, 0.0, &a0, &b0);
    planar_accel(c, x, 1.0, &a1, &b1);
    double tau = (gdd - b0) / (b1 - b0);
    *theta_dd = a0 + (a1 - a0) * tau;
    return tau;
}

typedef struct PrescribedCtx {
    const PlanarCoef *coef;
    Hermite gamma;
    double t0;
} PrescribedCtx;

/* theta, theta_dot with gamma prescribed: the state of the 2-dimensional ODE. */
static void prescribed_deriv(double t, const double *y, double *dy, void *vctx)
{
    const PrescribedCtx *c = vctx;
    double x[PL_N], gdd;
    x[PL_THETA] = y[0];
    x[PL_THETA_DOT] = y[1];
    hermite_eval(&c->gamma, t - c->t0, &x[PL_GAMMA], &x[PL_GAMMA_DOT], &gdd);
    dy[0] = y[1];
    planar_inverse(c->coef, x, gdd, &dy[1]);
}

static int step_prescribed(Shadow *sh, const Sim *sim, const double *q0, double dt, char *err, size_t errsz)
{
    ShadowRef *r = sh->ref;
    Hermite hc = {q0[PL_GAMMA], q0[PL_GAMMA_DOT], sim->q[PL_GAMMA], sim->q[PL_GAMMA_DOT], dt};
    if (sh->kind == SHADOW_ANALYTIC) {
        PrescribedCtx c = {.coef = &r->coef, .gamma = hc, .t0 = r->t};
        double y[2] = {r->q[PL_THETA], r->q[PL_THETA_DOT]};
        ode_rk4_step(prescribed_deriv, &c, 2, r->t, y, dt);
        r->q[PL_THETA] = y[0];
        r->q[PL_THETA_DOT] = y[1];
        r->q[PL_GAMMA] = sim->q[PL_GAMMA];
        r->q[PL_GAMMA_DOT] = sim->q[PL_GAMMA_DOT];
        double x[PL_N], g, gd, gdd, thdd;
        memcpy(x, r->q, sizeof x);
        hermite_eval(&hc, dt, &g, &gd, &gdd);
        sh->tau = planar_inverse(&r->coef, x, gdd, &thdd);
        return 0;
    }
    /* the arm rig: the inverse-dynamics torque at the step's middle, plus a servo that pulls its
     * arm onto the measured angle (its own dynamics differ a little from the analytic ones) */
    double g, gd, gdd, thdd, x[PL_N];
    memcpy(x, r->q, sizeof x);
    hermite_eval(&hc, 0.5 * dt, &g, &gd, &gdd);
    double D = r->coef.D, w = SHADOW_SERVO_W;
    double servo = D * (w * w * (g - x[PL_GAMMA]) + 2.0 * w * (gd - x[PL_GAMMA_DOT]));
    sh->tau = planar_inverse(&r->coef, x, gdd, &thdd) + servo;
    ModelInput in = {.tau = sh->tau};
    return r->mc.model->step(&r->mc, dt, &in, err, errsz);
}

/* Advances the shadow over the step SIM has just taken from planar state q0, dt seconds long. */
static int hook_step(Sim *sim, void *user, const double *q0, double dt, char *err, size_t errsz)
{
    Shadow *sh = user;
    ShadowRef *r = sh->ref;
    r->t = sim->t; /* the step's start: the driving model has not advanced its clock yet */
    int rc;
    if (sh->prescribed) {
        rc = step_prescribed(sh, sim, q0, dt, err, errsz);
    } else {
        /* the same drive as the driving model, at the same times */
        ModelInput in = {.tau = sim->tau, .drive = &sim->drive};
        sh->tau = sim->tau;
        rc = r->mc.model->step(&r->mc, dt, &in, err, errsz);
    }
    if (rc != 0)
        return -1;
    r->t = sim->t + dt;
    for (int i = 0; i < PL_N; i++)
        if (!isfinite(r->q[i])) {
            snprintf(err, errsz, "shadow %s: diverged at t = %g s", shadow_kind_name(sh->kind), r->t);
            return -1;
        }
    return 0;
}

int shadow_state(const Sim *sim, double *q, double *x, double *y)
{
    const Shadow *sh = shadow_of(sim);
    if (!sh)
        return -1;
    const ShadowRef *r = sh->ref;
    memcpy(q, r->q, sizeof r->q);
    TmSample s;
    memset(&s, 0, sizeof s);
    s.v[TM_X] = r->robot.R * r->q[PL_THETA];
    s.v[TM_Y] = r->robot.R;
    if (r->mc.model->fill)
        r->mc.model->fill(&r->mc, &s); /* the arm rig's own shell position: it can lift off */
    *x = s.v[TM_X];
    *y = s.v[TM_Y];
    return 0;
}

/* The shadow's columns (0 while off). */
static void hook_fill(const Sim *sim, const void *user, TmSample *s)
{
    const Shadow *sh = user;
    double q[PL_N], x, y;
    if (shadow_state(sim, q, &x, &y) != 0)
        return;
    s->v[TM_SHADOW] = (double)sh->kind;
    s->v[TM_THETA_REF] = q[PL_THETA];
    s->v[TM_THETA_DOT_REF] = q[PL_THETA_DOT];
    s->v[TM_GAMMA_REF] = q[PL_GAMMA];
    s->v[TM_X_REF] = x;
    s->v[TM_Y_REF] = y;
    s->v[TM_TAU_REF] = sh->tau;
    s->v[TM_THETA_GAP] = s->v[TM_THETA] - q[PL_THETA];
    s->v[TM_THETA_DOT_GAP] = s->v[TM_THETA_DOT] - q[PL_THETA_DOT];
    s->v[TM_X_GAP] = s->v[TM_X] - x;
}

#include "arm.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "b2floor.h"
#include "b2shim.h"

/* Box2D's angles are counter-clockwise with y up; the thesis's theta grows as the ball rolls to
 * +x, which is clockwise.  So theta = -(shell angle), phi = -(arm angle), gamma = phi - theta,
 * and with the arm's core at body-local (0, -r) the core sits at centre + (-r sin phi, -r cos phi):
 * exactly the `consistent` variant's kinematics (docs/models.md).
 *
 * Box2D keeps positions and angles in 32-bit floats.  So that long runs stay precise, the model
 * accumulates theta and phi in doubles from each step's angle change, and every few metres moves
 * the rig back to x = 0 (the floor is uniform) and its angles back to (-pi, pi], keeping the
 * offsets in doubles. */

#define ARM_RECENTRE_M 8.0  /* re-centre when the shell is this far from the origin, m */
#define ARM_FLOOR_HALF 1e3  /* floor half-length, m */
#define ARM_FRICTION 5.0    /* Coulomb coefficient shell/floor: ample for rolling without slip */
/* Box2D works at 10 Box2D metres per metre here: its tolerances shrink to 0.5 mm; the floor and
 * the shell are built by b2floor.c so that the shell rolls on radius R. */
#define ARM_SCALE 10.0
#define ARM_VEL_ITERS 20
#define ARM_POS_ITERS 10
#define ARM_ZETA_CAP 0.5    /* a viscous torque removes at most this share of its rate per step */

typedef struct Arm {
    b2sWorld world;
    b2sBody floor, shell, arm;
    b2sJoint pin;
    double x_offset;        ///< m: world x of the Box2D origin
    double theta, phi;      ///< rad, accumulated in double
    double last_shell_angle, last_arm_angle; ///< rad, Box2D angles after the last step
    double box2d_s;         ///< wall-clock seconds inside b2s_world_step
    double fn, ft;          ///< N, the floor's normal (up) and friction (+x) force over the last step
    B2FloorDef fdef;        ///< the floor as built (its spring, if compliant)
    bool contact;           ///< the shell touched the floor in the last step
} Arm;

/* The core's inertia about its centre as the rig gives it to Box2D: Ic, but at least
 * ARM_MIN_IC_RATIO mc r^2.  Box2D works out the inertia about the centre as (Ic + mc r^2) - mc r^2
 * in float, so a smaller Ic (Ic = 0, a point-mass core, is in Ic's range) is lost in rounding;
 * the floor changes the arm's inertia about the pivot by 1e-4 of itself. */
#define ARM_MIN_IC_RATIO 1e-4
static double arm_core_inertia(const Robot *rb)
{
    return fmax(rb->Ic, ARM_MIN_IC_RATIO * rb->mc * rb->r * rb->r);
}

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double wrap_pi(double a)
{
    return a - 2.0 * M_PI * floor((a + M_PI) / (2.0 * M_PI));
}

static void arm_destroy(ModelCtx *mc)
{
    Arm *m = mc->data;
    if (!m)
        return;
    b2s_world_destroy(m->world);
    free(m);
    mc->data = NULL;
}

/* Puts the bodies where mc->q says, shell centre at x = R theta (the floor frame). */
static int arm_place(ModelCtx *mc, char *err, size_t errsz)
{
    Arm *m = mc->data;
    const Robot *rb = mc->robot;
    double theta = mc->q[PL_THETA], td = mc->q[PL_THETA_DOT];
    double phi = theta + mc->q[PL_GAMMA], pd = td + mc->q[PL_GAMMA_DOT];
    double x = rb->R * theta;
    m->x_offset = x - fmod(x, ARM_RECENTRE_M);
    b2sVec2 c = {x - m->x_offset, rb->R};
    b2sVec2 v = {rb->R * td, 0.0};
    double sa = -wrap_pi(theta), aa = -wrap_pi(phi);
    /* the arm's centre of mass is the core at centre + (-r sin phi, -r cos phi): its velocity is
     * the centre's plus omega x that offset, with omega = -phi_dot */
    b2sVec2 core_v = {v.x - pd * rb->r * cos(phi), pd * rb->r * sin(phi)};
    int rc = b2s_body_set_transform(m->shell, c, sa);
    rc |= b2s_body_set_velocity(m->shell, v, -td);
    rc |= b2s_body_set_transform(m->arm, c, aa);
    rc |= b2s_body_set_velocity(m->arm, core_v, -pd);
    if (rc != 0) {
        snprintf(err, errsz, "arm rig: cannot place the bodies");
        return -1;
    }
    m->theta = theta;
    m->phi = phi;
    m->last_shell_angle = sa;
    m->last_arm_angle = aa;
    return 0;
}

static int arm_init(ModelCtx *mc, char *err, size_t errsz)
{
    const Robot *rb = mc->robot;
    Arm *m = calloc(1, sizeof *m);
    if (!m) {
        snprintf(err, errsz, "out of memory");
        return -1;
    }
    mc->data = m;
    m->fdef = (B2FloorDef){.length_scale = ARM_SCALE, .friction = ARM_FRICTION, .floor_half_m = ARM_FLOOR_HALF,
                           .continuous = true, .floor_category = 1, .floor_mask = 0xFFFF, .shell_category = 1,
                           .shell_mask = 0xFFFF, .stiffness = rb->floor_k, .damping = rb->floor_c,
                           .preload = (rb->Ms + rb->mc) * rb->g};
    if (b2floor_build(rb, &m->fdef, &m->world, &m->floor, &m->shell, err, errsz) != 0)
        goto fail;
    b2sBodyDef bd = b2s_body_default_def();
    bd.type = B2S_BODY_DYNAMIC;
    bd.allow_sleep = false;
    bd.position = (b2sVec2){0.0, rb->R};
    /* the arm: no fixture, its mass is the core at (0, -r); inertia about the pivot */
    m->arm = b2s_body_create(m->world, &bd, err, errsz);
    if (!m->arm.id)
        goto fail;
    b2sMassData md = {.mass = rb->mc, .center = {0, -rb->r}, .inertia = arm_core_inertia(rb) + rb->mc * rb->r * rb->r};
    if (b2s_body_set_mass_data(m->arm, &md) != B2S_OK) {
        snprintf(err, errsz, "arm rig: Box2D refused the core's mass data (Ic = %g)", rb->Ic);
        goto fail;
    }
    b2sRevoluteDef jd = b2s_revolute_default_def();
    jd.body_a = m->shell;
    jd.body_b = m->arm;
    jd.anchor = (b2sVec2){0.0, rb->R};
    m->pin = b2s_revolute_create(&jd, err, errsz);
    if (!m->pin.id)
        goto fail;
    if (arm_place(mc, err, errsz) != 0)
        goto fail;
    return 0;
fail:
    arm_destroy(mc);
    return -1;
}

static int arm_sync(ModelCtx *mc, char *err, size_t errsz)
{
    /* the pin's reference angle is fixed at creation: rebuild so the joint stays consistent */
    arm_destroy(mc);
    return arm_init(mc, err, errsz);
}

static void arm_read(ModelCtx *mc)
{
    Arm *m = mc->data;
    double sa, aa, ws, wa;
    b2s_body_get_transform(m->shell, NULL, &sa);
    b2s_body_get_transform(m->arm, NULL, &aa);
    b2s_body_get_velocity(m->shell, NULL, &ws);
    b2s_body_get_velocity(m->arm, NULL, &wa);
    m->theta -= wrap_pi(sa - m->last_shell_angle);
    m->phi -= wrap_pi(aa - m->last_arm_angle);
    m->last_shell_angle = sa;
    m->last_arm_angle = aa;
    mc->q[PL_THETA] = m->theta;
    mc->q[PL_THETA_DOT] = -ws;
    mc->q[PL_GAMMA] = m->phi - m->theta;
    mc->q[PL_GAMMA_DOT] = -wa + ws;
}

static int arm_recentre(Arm *m)
{
    b2sVec2 c, v;
    double sa, aa;
    b2s_body_get_transform(m->shell, &c, &sa);
    if (fabs(c.x) < ARM_RECENTRE_M && fabs(sa) < 4.0 * M_PI)
        return 0;
    double shift = ARM_RECENTRE_M * trunc(c.x / ARM_RECENTRE_M);
    b2s_body_get_transform(m->arm, NULL, &aa);
    double ws, wa;
    b2sVec2 va;
    b2s_body_get_velocity(m->shell, &v, &ws);
    b2s_body_get_velocity(m->arm, &va, &wa);
    c.x -= shift;
    int rc = b2s_body_set_transform(m->shell, c, wrap_pi(sa));
    rc |= b2s_body_set_transform(m->arm, c, wrap_pi(aa));
    rc |= b2s_body_set_velocity(m->shell, v, ws);
    rc |= b2s_body_set_velocity(m->arm, va, wa);
    m->x_offset += shift;
    m->last_shell_angle = wrap_pi(sa);
    m->last_arm_angle = wrap_pi(aa);
    return rc;
}

static int arm_step(ModelCtx *mc, double dt, const ModelInput *in, char *err, size_t errsz)
{
    double tau = in->tau;
    Arm *m = mc->data;
    const Robot *rb = mc->robot;
    /* Box2D's semi-implicit Euler and the friction torques from each sub-step's starting rates are
     * first order in the step: a step is cut into sub-steps no longer than arm_substep
     * (docs/models.md section 7). */
    long n = (long)ceil(dt / mc->cfg->arm_substep - 1e-9);
    if (n < 1)
        n = 1;
    double h = dt / (double)n, fn = 0.0, ft = 0.0;
    m->contact = false;
    /* generalized forces Q_gamma = tau - zeta gamma_dot, Q_theta = -zeta theta_dot, as a torque
     * T_c on the arm and T_s on the shell (clockwise positive): Q_gamma = T_c, Q_theta = T_s + T_c.
     * Explicit, a viscous torque diverges once it takes more than the whole rate in a step (a
     * light core: zeta h > Ic + mc r^2); so each removes at most half its rate per step for the
     * inertia it acts on (the arm against the shell, the shell alone: the floor only adds to
     * them).  Unchanged wherever it was stable with margin (the defaults by a factor of 50). */
    double i_arm = rb->Ic + rb->mc * rb->r * rb->r;
    double i_rel = 1.0 / (1.0 / i_arm + 1.0 / rb->Is);
    double zg = fmin(rb->zeta, ARM_ZETA_CAP * i_rel / h), zt = fmin(rb->zeta, ARM_ZETA_CAP * rb->Is / h);
    int rc = 0;
    for (long i = 0; i < n; i++) {
        double q0[PL_N];
        memcpy(q0, mc->q, sizeof q0);
        /* the two-way coupling's forces: q_gamma between arm and shell as the drive, q_theta on the shell */
        double tc = tau + in->q_gamma - zg * q0[PL_GAMMA_DOT];
        double ts = -tc + in->q_theta - zt * q0[PL_THETA_DOT];
        rc |= b2s_body_apply_torque(m->arm, -tc, true);
        rc |= b2s_body_apply_torque(m->shell, -ts, true);
        rc |= b2floor_spring(m->floor, &m->fdef);
        double t0 = wall_s();
        rc |= b2s_world_step(m->world, h, ARM_VEL_ITERS, ARM_POS_ITERS);
        m->box2d_s += wall_s() - t0;
        if (rc != 0) {
            snprintf(err, errsz, "arm rig: Box2D step failed");
            return -1;
        }
        arm_read(mc);
        b2sContactInfo ci; /* seen from the floor: it pushes the shell along +normal (up) and +x */
        if (b2s_body_get_contacts(m->floor, &ci, 1) > 0 && ci.point_count > 0)
            fn += ci.normal_impulse, ft += ci.tangent_impulse, m->contact = true;
        /* the energy budget: each torque times the mean of the rates it acts on */
        double gm = 0.5 * (q0[PL_GAMMA_DOT] + mc->q[PL_GAMMA_DOT]), tm = 0.5 * (q0[PL_THETA_DOT] + mc->q[PL_THETA_DOT]);
        *mc->work += ((tau + in->q_gamma) * gm + in->q_theta * tm) * h;
        *mc->dissipated += (zg * q0[PL_GAMMA_DOT] * gm + zt * q0[PL_THETA_DOT] * tm) * h;
    }
    m->fn = fn / dt;
    m->ft = ft / dt;
    if (arm_recentre(m) != 0) {
        snprintf(err, errsz, "arm rig: re-centring failed");
        return -1;
    }
    return 0;
}

static void arm_fill(const ModelCtx *mc, TmSample *s)
{
    const Arm *m = mc->data;
    const Robot *rb = mc->robot;
    b2sVec2 c, v, cc, vc;
    double ws, wa;
    b2s_body_get_transform(m->shell, &c, NULL);
    b2s_body_get_velocity(m->shell, &v, &ws);
    b2s_body_get_world_center(m->arm, &cc);
    b2s_body_get_velocity(m->arm, &vc, &wa);
    s->v[TM_X] = c.x + m->x_offset;
    s->v[TM_Y] = c.y;
    s->v[TM_V] = v.x;
    s->v[TM_XC] = cc.x + m->x_offset;
    s->v[TM_YC] = cc.y;
    s->v[TM_VY] = v.y;
    s->v[TM_PY] = rb->Ms * v.y;
    s->v[TM_FN] = m->fn;
    s->v[TM_FT] = m->ft;
    s->v[TM_CONTACT] = m->contact;
    /* energy measured from the rig's bodies, with the same zero as the analytic model's
     * (shell centre at height R, core potential -mc g r cos phi) */
    double ke = 0.5 * rb->Ms * (v.x * v.x + v.y * v.y) + 0.5 * rb->Is * ws * ws +
                0.5 * rb->mc * (vc.x * vc.x + vc.y * vc.y) + 0.5 * arm_core_inertia(rb) * wa * wa;
    double pe = rb->Ms * rb->g * (c.y - rb->R) + rb->mc * rb->g * (cc.y - rb->R);
    s->v[TM_ENERGY] = ke + pe;
}

const ModelOps arm_model_ops = {
    .name = "arm",
    .help = "Box2D arm rig: the core on a massless arm, torque between arm and shell (Adams ch. 4.2.1)",
    .init = arm_init,
    .destroy = arm_destroy,
    .step = arm_step,
    .sync_state = arm_sync,
    .fill = arm_fill,
};

double arm_box2d_seconds(const ModelCtx *mc)
{
    return mc->model == &arm_model_ops && mc->data ? ((const Arm *)mc->data)->box2d_s : 0.0;
}

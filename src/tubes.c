#include "tubes.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "air.h"
#include "b2floor.h"
#include "b2shim.h"
#include "sensors.h"
#include "watch.h"

/* Frames and signs (docs/geometry.md): the shell frame is the shell body's local frame, origin at
 * its centre, angles counter-clockwise as in Box2D.  The thesis's angles grow clockwise, so
 * theta = -(shell angle), and a core at body angle beta has gamma = -(beta + pi/2): J1, at the
 * bottom when theta = 0, is gamma = 0, as the arm rig's core.
 *
 * Box2D works at TUBES_SCALE Box2D metres per metre: linear slop 0.5 mm, edge and chain skin 1 mm.
 * A circle rests one slop deep in a skin, so each wall line is set back from the ideal wall by
 * skin - slop (SKIN_COMP): the core's centre then rests exactly `clearance` from the centre line.
 * The shell's circle and the floor are compensated as in the arm rig (arm.c), so it rolls on R.
 *
 * The outer wall is smooth.  A polygonal wall that a ball runs along on the inside (a concave
 * chain) takes the ball's velocity component into the next segment at every vertex: measured,
 * a 64-segment ring loses 60 % of the core's kinetic energy in 1.5 turns, a 256-segment one 25 %
 * in 2 turns.  So the core rides a stiff spring-damper "liner" at r + w with regularized Coulomb
 * friction (computed here, smooth at any speed), and a Box2D chain, a window of the wall round
 * the core, is a backstop BACKSTOP_GAP further out that it only meets in hard radial impacts.
 * The inner walls (the pie quadrants) are convex from the channel, so polygons there are smooth
 * for a circle.  The shell is a moving body and Box2D pays for each of its broad-phase proxies at
 * every step: hence polygon fans rather than chains for the pies (3 proxies each instead of 18),
 * a short backstop window rather than a ring, and gate edges that exist only while closed
 * (docs/geometry.md section 5). */

#define TUBES_SCALE 10.0
#define SLOP_M (0.005 / TUBES_SCALE)
#define SKIN_M (0.01 / TUBES_SCALE)
#define SKIN_COMP (SKIN_M - SLOP_M)
#define VEL_ITERS 8
#define POS_ITERS 3
#define RECENTRE_M 8.0
#define FLOOR_HALF 1e3
#define FLOOR_FRICTION 1.0
#define BACKSTOP_GAP 0.5e-3                 /* m beyond the liner */
#define BACKSTOP_STEP (3.75 * M_PI / 180.0) /* rad between its vertices (96 to the turn) */
#define BACKSTOP_HALF 6                     /* segments each side of its centre: it spans +-22.5 degrees */
#define BACKSTOP_BAND (10.0 * M_PI / 180.0) /* rebuilt when the core is this far from its centre */
#define PIE_STEP (5.0 * M_PI / 180.0)       /* rad between the inner-wall vertices */
#define LINER_WDT 0.9                       /* liner natural frequency times dt (stable below 2) */
#define LINER_WMAX 3000.0                   /* rad/s: the stiffest liner */
#define OVERLAP_MARGIN 0.5e-3               /* m: a closing edge waits while the core is this close */
#define IMPACT_SPEED 0.01                   /* m/s: Box2D's resting threshold (b2_velocityThreshold) here */
#define ZETA_CAP 0.5                        /* the viscous friction removes at most this share per sub-step */
#define SUB_TRAVEL 0.25                     /* a sub-step moves the core at most this many rc */
#define SUB_SINK 0.25e-3                    /* m: the liner's sink under load a sub-step allows */
#define SUB_MAX 64                          /* sub-steps a step may take; beyond, the run stops */

enum { CAT_FLOOR = 0x0001, CAT_SHELL = 0x0002, CAT_WALL = 0x0004, CAT_CORE = 0x0008 };

typedef struct Tubes {
    b2sWorld world;
    b2sBody floor, shell, core;
    b2sFixture m_fix[TN_NJ][2]; ///< a gate's mouth edge M (two segments), null while open
    b2sFixture sp_fix[TN_NJ];   ///< a gate's splitter Sp, null while open
    int sp_side[TN_NJ];         ///< where Sp stands: 0 on the junction radius, -1/+1 beside the mouth
    int sp_want[TN_NJ];         ///< the side function III wants now
    b2sFixture backstop;        ///< the outer wall's chain, a window round the core
    double backstop_at;         ///< rad, body angle of its centre
    double m_pts[TN_NJ][3][2];  ///< m, shell frame: the mouth edge's polyline
    double sp_pts[TN_NJ][2][2]; ///< m, shell frame: the splitter as it stands
    double Ms, Is;              ///< the shell's mass and inertia (restored after fixture changes)
    double mu_core;             ///< the core's Coulomb friction on the walls (robot mu_core)
    int air_next;               ///< the tube the air drives the core into at the node ahead, or -1
    TnGeom geom;
    AirParams airp;
    AirState air;
    AirCache cache;
    Sensors sens;
    TnGate gate[TN_NJ];        ///< commanded functions
    unsigned pending;          ///< bit j: a closing edge of Gj waits for the core
    TnPos pos;                 ///< the core on the graph after the last step
    double x_offset;           ///< m, world x of the Box2D origin
    double theta, gamma;       ///< rad, accumulated in double (thesis sense)
    double last_sa, last_beta; ///< rad, shell angle and core body angle after the last step
    double loc[2];             ///< m, core centre in the shell frame
    double f_air_s;            ///< N, the air's push along the tube (its sign steers the splitters)
    double f_air_applied;      ///< N, the component along the tube of the force applied (column f_air)
    double fn;                 ///< N, floor normal force over the last step
    bool contact;
    double liner_k;  ///< N/m, the liner's stiffness in the last sub-step
    int substeps;    ///< sub-steps the last step took
    double diss[TUBES_DISS_N]; ///< J since the build, by term (tubes.h)
    /* the bodies' state after the last step (world, SI) */
    b2sVec2 sp, sv, cp, cv;
    double sa, sw, ca, cw;
} Tubes;

/* The liner's natural frequency at sub-step h of a step cut into n (rad/s): capped at LINER_WMAX
 * for whole steps, as the model was tuned; sub-steps make it as stiff as their step allows. */
static double liner_w(double h, int n)
{
    return n > 1 ? LINER_WDT / h : fmin(LINER_WDT / h, LINER_WMAX);
}

static double wrap_pi(double a)
{
    return a - 2.0 * M_PI * floor((a + M_PI) / (2.0 * M_PI));
}

static b2sVec2 v2(const double p[2])
{
    return (b2sVec2){p[0], p[1]};
}

bool tubes_active(const ModelCtx *mc)
{
    return mc->model == &tubes_model_ops && mc->data;
}

static void tubes_destroy(ModelCtx *mc)
{
    Tubes *m = mc->data;
    if (!m)
        return;
    b2s_world_destroy(m->world);
    free(m);
    mc->data = NULL;
}

/* ---- building the scene ------------------------------------------------------------------ */

static b2sFixtureDef wall_def(const Tubes *m)
{
    b2sFixtureDef fd = b2s_fixture_default_def();
    fd.friction = m->mu_core;
    fd.filter.category_bits = CAT_WALL;
    fd.filter.mask_bits = CAT_CORE;
    return fd;
}

static int build_walls(Tubes *m, char *err, size_t errsz)
{
    const TnGeom *g = &m->geom;
    b2sFixtureDef fd = wall_def(m);
    b2sVec2 v[256];

    /* the four pie quadrants inside the inner wall, between spokes k and k + 1 */
    double wq = g->w + SKIN_COMP, ri = g->r - g->w - SKIN_COMP, al = asin(wq / ri);
    int narc = (int)ceil((0.5 * M_PI - 2.0 * al) / PIE_STEP);
    if (narc + 2 > 256) {
        snprintf(err, errsz, "tube model: inner wall has too many vertices");
        return -1;
    }
    for (int k = 0; k < TN_NJ; k++) {
        double b0 = tn_junction_angle(k), d0[2], d1[2];
        tn_polar(1.0, b0, d0);
        tn_polar(1.0, b0 + 0.5 * M_PI, d1);
        int n = 0;
        v[n++] = (b2sVec2){wq * (d0[0] + d1[0]), wq * (d0[1] + d1[1])};
        for (int i = 0; i <= narc; i++) {
            double p[2];
            tn_polar(ri, b0 + 0.5 * M_PI - al - (0.5 * M_PI - 2.0 * al) * i / narc, p);
            v[n++] = v2(p);
        }
        /* as a fan of convex polygons (corner + up to 7 arc points each) rather than a chain loop:
         * 3 broad-phase proxies instead of 18, and Box2D pays for each proxy of a moving body at
         * every step (measured: 25 % of the model's time with chains) */
        for (int i0 = 1; i0 < n - 1; i0 += 6) {
            b2sVec2 pv[8];
            int np = 0;
            pv[np++] = v[0];
            for (int i = i0; i < n && i <= i0 + 6; i++)
                pv[np++] = v[i];
            if (!b2s_fixture_create_polygon(m->shell, &fd, pv, np, err, errsz).id)
                return -1;
        }
    }

    /* the mouth edges M: along the inner wall across each spoke mouth, pie corner to pie corner */
    for (int j = 0; j < TN_NJ; j++)
        for (int i = 0; i < 3; i++)
            tn_polar(ri, tn_junction_angle(j) + al * (i - 1), m->m_pts[j][i]);
    return 0;
}

/* Box2D recomputes a body's mass from its fixtures' densities when one is created or destroyed. */
static int restore_mass(Tubes *m)
{
    b2sMassData md = {.mass = m->Ms, .center = {0, 0}, .inertia = m->Is};
    return b2s_body_set_mass_data(m->shell, &md) == B2S_OK ? 0 : -1;
}

/* Gate j's splitter standing at `side`: a straight edge across the ring channel, from the mouth's
 * level (the pie corners) out past the outer wall.  Side 0 (function I) stands on the junction's
 * radius.  Side +1 / -1 (function III) stands beside the spoke mouth, towards A(j) / A(j-1), at
 * rc + SKIN_COMP from the spoke axis: a core arriving along the other arc stops with its centre
 * on the spoke axis, over the open mouth, and goes down the spoke (a splitter on the axis would
 * stop it a core radius off the axis, and the spoke, a clearance wider than the core, would not
 * take it). */
static void splitter_points(const Tubes *m, int j, int side, double out[2][2])
{
    const TnGeom *g = &m->geom;
    double b = tn_junction_angle(j), er[2], et[2];
    tn_polar(1.0, b, er);
    tn_polar(1.0, b + 0.5 * M_PI, et);
    double wq = g->w + SKIN_COMP, ri = g->r - g->w - SKIN_COMP;
    double v0 = sqrt(ri * ri - wq * wq); /* radial position of the pie corners */
    double v1 = g->r + g->w + BACKSTOP_GAP + SKIN_M + 2e-3;
    double u = side * (g->rc + SKIN_COMP);
    for (int i = 0; i < 2; i++) {
        double v = i ? v1 : v0;
        out[i][0] = v * er[0] + u * et[0];
        out[i][1] = v * er[1] + u * et[1];
    }
}

/* The outer wall's Box2D chain: an arc of it centred on body angle `at`, with ghost vertices so
 * its ends are smooth.  Its skin begins BACKSTOP_GAP beyond the liner: Box2D stops any approach
 * to a shape whose skin it touches, so a backstop touching the liner's working range would stop
 * the core dead on every contact and let the liner throw it off again (a bouncing core).  Only the part near
 * the core can be met, and a short chain is a handful of broad-phase proxies instead of a whole ring's: the
 * shell is a moving body, and Box2D pays for each of its proxies at every step. */
static int place_backstop(Tubes *m, double at, char *err, size_t errsz)
{
    const TnGeom *g = &m->geom;
    double rw = g->r + g->w + BACKSTOP_GAP + SKIN_M, rv = rw / cos(0.5 * BACKSTOP_STEP);
    b2sVec2 v[2 * BACKSTOP_HALF + 1];
    double p[2];
    for (int i = 0; i <= 2 * BACKSTOP_HALF; i++) {
        tn_polar(rv, at + BACKSTOP_STEP * (i - BACKSTOP_HALF), p);
        v[i] = v2(p);
    }
    b2sChainDef cd = b2s_chain_default_def();
    cd.vertices = v;
    cd.count = 2 * BACKSTOP_HALF + 1;
    cd.solid_side = B2S_CHAIN_LEFT; /* counter-clockwise: the centre side is on the left */
    cd.has_ghosts = true;
    tn_polar(rv, at - BACKSTOP_STEP * (BACKSTOP_HALF + 1), p);
    cd.prev_vertex = v2(p);
    tn_polar(rv, at + BACKSTOP_STEP * (BACKSTOP_HALF + 1), p);
    cd.next_vertex = v2(p);
    if (m->backstop.id)
        b2s_fixture_destroy(m->backstop);
    b2sFixtureDef fd = wall_def(m);
    m->backstop = b2s_fixture_create_chain(m->shell, &fd, &cd, err, errsz);
    m->backstop_at = at;
    if (!m->backstop.id)
        return -1;
    if (restore_mass(m) != 0) {
        snprintf(err, errsz, "tube model: Box2D refused the shell's mass data");
        return -1;
    }
    return 0;
}

/* Keeps the backstop window round the core while the core is in the outer half of the network. */
static int follow_backstop(Tubes *m, char *err, size_t errsz)
{
    if (hypot(m->loc[0], m->loc[1]) < 0.5 * m->geom.r)
        return 0;
    double beta = atan2(m->loc[1], m->loc[0]);
    if (m->backstop.id && fabs(wrap_pi(beta - m->backstop_at)) < BACKSTOP_BAND)
        return 0;
    return place_backstop(m, beta, err, errsz);
}

/* Distance from the core centre (shell frame) to gate j's mouth edge or to a splitter, m. */
static double mouth_distance(const Tubes *m, int j)
{
    return fmin(tn_segment_distance(m->loc, m->m_pts[j][0], m->m_pts[j][1]),
                tn_segment_distance(m->loc, m->m_pts[j][1], m->m_pts[j][2]));
}

static double segment_distance(const Tubes *m, const double *a, const double *b)
{
    return tn_segment_distance(m->loc, a, b);
}

static void drop(b2sFixture *f)
{
    if (f->id)
        b2s_fixture_destroy(*f);
    f->id = 0;
}

/* Makes Box2D's edges follow gate j's function (I: M and Sp on the radius, II: M, III: Sp beside
 * the mouth): an edge that opens goes at once; one that closes is created only once the core is
 * clear of where it will stand, else it would trap the core in it or throw it out.  Until then
 * the gate is pending (telemetry gpend). */
static int apply_gate(Tubes *m, int j)
{
    bool want_m = m->gate[j] != TN_GATE_III, want_sp = m->gate[j] != TN_GATE_II;
    int side = m->gate[j] == TN_GATE_I ? 0 : m->sp_want[j];
    double clear = m->geom.rc + SKIN_M + OVERLAP_MARGIN;
    bool wait = false, changed = false;
    if (m->m_fix[j][0].id && !want_m) {
        drop(&m->m_fix[j][0]);
        drop(&m->m_fix[j][1]);
        changed = true;
    }
    if (m->sp_fix[j].id && (!want_sp || m->sp_side[j] != side)) {
        drop(&m->sp_fix[j]);
        changed = true;
    }
    b2sFixtureDef fd = wall_def(m);
    if (want_m && !m->m_fix[j][0].id) {
        if (mouth_distance(m, j) > clear) {
            for (int i = 0; i < 2; i++)
                m->m_fix[j][i] = b2s_fixture_create_edge(m->shell, &fd, v2(m->m_pts[j][i]),
                                                         v2(m->m_pts[j][i + 1]), NULL, 0);
            changed = true;
            if (!m->m_fix[j][0].id || !m->m_fix[j][1].id)
                return -1;
        } else {
            wait = true;
        }
    }
    if (want_sp && !m->sp_fix[j].id) {
        double seg[2][2];
        splitter_points(m, j, side, seg);
        if (segment_distance(m, seg[0], seg[1]) > clear) {
            m->sp_fix[j] = b2s_fixture_create_edge(m->shell, &fd, v2(seg[0]), v2(seg[1]), NULL, 0);
            memcpy(m->sp_pts[j], seg, sizeof seg);
            m->sp_side[j] = side;
            changed = true;
            if (!m->sp_fix[j].id)
                return -1;
        } else {
            wait = true;
        }
    }
    if (wait)
        m->pending |= 1u << j;
    else
        m->pending &= ~(1u << j);
    return changed ? restore_mass(m) : 0;
}

/* Where function III's splitter should stand for the core now: beyond the spoke axis from the
 * arc the core is on; for a core in the spoke that the air drives out, beyond the axis from the
 * arc the air drives it into; elsewhere where it is. */
static void update_splitter_sides(Tubes *m)
{
    for (int j = 0; j < TN_NJ; j++) {
        if (m->gate[j] != TN_GATE_III)
            continue;
        int e = m->pos.edge, want = m->sp_want[j];
        if (e == (j + TN_NJ - 1) % TN_NJ)
            want = 1;
        else if (e == j)
            want = -1;
        else if (e == TN_NJ + j && m->f_air_s > 0.0 && m->air_next >= 0)
            want = m->air_next == j ? -1 : m->air_next == (j + TN_NJ - 1) % TN_NJ ? 1 : want;
        if (want != m->sp_want[j] || m->sp_side[j] != want || !m->sp_fix[j].id) {
            m->sp_want[j] = want;
            if (m->sp_side[j] != want || !m->sp_fix[j].id)
                apply_gate(m, j);
        }
    }
}

static unsigned closed_mouths(const Tubes *m)
{
    unsigned bits = 0;
    for (int j = 0; j < TN_NJ; j++)
        if (m->m_fix[j][0].id)
            bits |= 1u << j;
    return bits;
}

/* After the core was put somewhere by hand: a closed edge it overlaps opens and waits (as a
 * closing gate does) until the core has left it; then every gate follows its function. */
static int release_overlapped(Tubes *m)
{
    double clear = m->geom.rc + SKIN_M + OVERLAP_MARGIN;
    int rc = 0;
    for (int j = 0; j < TN_NJ; j++) {
        if (m->m_fix[j][0].id && mouth_distance(m, j) <= clear) {
            drop(&m->m_fix[j][0]);
            drop(&m->m_fix[j][1]);
        }
        if (m->sp_fix[j].id && segment_distance(m, m->sp_pts[j][0], m->sp_pts[j][1]) <= clear)
            drop(&m->sp_fix[j]);
        rc |= apply_gate(m, j);
    }
    return rc | restore_mass(m);
}

/* The core's body-local position and the relative velocity from the bodies' cached state. */
static void core_local(const Tubes *m, double loc[2], double vrel[2])
{
    double c = cos(m->sa), s = sin(m->sa);
    double rx = m->cp.x - m->sp.x, ry = m->cp.y - m->sp.y;
    loc[0] = c * rx + s * ry;
    loc[1] = -s * rx + c * ry;
    if (vrel) {
        /* the core's velocity less that of the shell's material point under it */
        double wx = m->cv.x - (m->sv.x - m->sw * ry), wy = m->cv.y - (m->sv.y + m->sw * rx);
        vrel[0] = c * wx + s * wy;
        vrel[1] = -s * wx + c * wy;
    }
}

static void read_bodies(Tubes *m)
{
    b2s_body_get_transform(m->shell, &m->sp, &m->sa);
    b2s_body_get_velocity(m->shell, &m->sv, &m->sw);
    b2s_body_get_transform(m->core, &m->cp, &m->ca);
    b2s_body_get_velocity(m->core, &m->cv, &m->cw);
    core_local(m, m->loc, NULL);
}

/* Planar state from the bodies (theta and gamma accumulated across steps). */
static void write_q(ModelCtx *mc, Tubes *m)
{
    double vrel[2];
    core_local(m, m->loc, vrel);
    double beta = atan2(m->loc[1], m->loc[0]);
    m->theta -= wrap_pi(m->sa - m->last_sa);
    m->gamma -= wrap_pi(beta - m->last_beta);
    m->last_sa = m->sa;
    m->last_beta = beta;
    double rho = fmax(hypot(m->loc[0], m->loc[1]), 0.25 * m->geom.r);
    mc->q[PL_THETA] = m->theta;
    mc->q[PL_THETA_DOT] = -m->sw;
    mc->q[PL_GAMMA] = m->gamma;
    mc->q[PL_GAMMA_DOT] = -(m->loc[0] * vrel[1] - m->loc[1] * vrel[0]) / (rho * rho);
}

/* Puts the shell at x = R theta and the core on the ring at gamma, resting on the outer wall,
 * rolling on it, with the velocities mc->q says. */
static int place(ModelCtx *mc, Tubes *m, char *err, size_t errsz)
{
    const Robot *rb = mc->robot;
    double theta = mc->q[PL_THETA], td = mc->q[PL_THETA_DOT];
    double gamma = mc->q[PL_GAMMA], gd = mc->q[PL_GAMMA_DOT];
    double x = rb->R * theta;
    m->x_offset = x - fmod(x, RECENTRE_M);
    double sa = -wrap_pi(theta), sw = -td;
    b2sVec2 c = {x - m->x_offset, rb->R}, v = {rb->R * td, 0.0};
    double beta = -gamma - 0.5 * M_PI, rho = m->geom.r + m->geom.c;
    double bw = beta + sa; /* the core's direction in the world */
    b2sVec2 cp = {c.x + rho * cos(bw), c.y + rho * sin(bw)};
    double wo = sw - gd; /* the core's angular velocity about the shell centre, ccw */
    b2sVec2 cv = {v.x - wo * rho * sin(bw), v.y + wo * rho * cos(bw)};
    /* rolling on the outer wall (radius rho + rc): the contact points move together */
    double cw = (sw * (rho + m->geom.rc) - wo * rho) / m->geom.rc;
    int rc = b2s_body_set_transform(m->shell, c, sa);
    rc |= b2s_body_set_velocity(m->shell, v, sw);
    rc |= b2s_body_set_transform(m->core, cp, wrap_pi(bw));
    rc |= b2s_body_set_velocity(m->core, cv, cw);
    if (rc != 0) {
        snprintf(err, errsz, "tube model: cannot place the bodies");
        return -1;
    }
    read_bodies(m);
    m->theta = theta;
    m->gamma = gamma;
    m->last_sa = m->sa;
    m->last_beta = atan2(m->loc[1], m->loc[0]);
    m->pos = tn_locate(&m->geom, m->loc[0], m->loc[1], -1, closed_mouths(m));
    m->sens.have_prev = false;
    if (place_backstop(m, atan2(m->loc[1], m->loc[0]), err, errsz) != 0)
        return -1;
    if (release_overlapped(m) != 0) {
        snprintf(err, errsz, "tube model: cannot switch the gate edges");
        return -1;
    }
    sensors_update_rings(&m->sens, &m->geom, &m->pos);
    return 0;
}

static int tubes_init(ModelCtx *mc, char *err, size_t errsz)
{
    const Robot *rb = mc->robot;
    Tubes *m = calloc(1, sizeof *m);
    if (!m) {
        snprintf(err, errsz, "out of memory");
        return -1;
    }
    mc->data = m;
    if (tn_geom_init(&m->geom, rb->r, rb->rc, rb->clearance, err, errsz) != 0)
        goto fail;
    const TnGeom *g = &m->geom;
    if (g->r + g->w + BACKSTOP_GAP >= rb->R) {
        snprintf(err, errsz,
                 "tube model: the tube does not fit in the shell: r + rc + clearance = %g m must be below "
                 "R = %g m less %g mm (the outer wall's backstop)",
                 g->r + g->w, rb->R, 1e3 * BACKSTOP_GAP);
        goto fail;
    }
    m->Ms = rb->Ms;
    m->Is = rb->Is;
    m->mu_core = rb->mu_core;
    double mu = rb->mc * rb->Ms / (rb->mc + rb->Ms), w1 = liner_w(mc->cfg->dt, 1);
    m->liner_k = mu * w1 * w1;
    m->air_next = -1;
    m->airp = air_params(rb->p_supply, rb->p_suction, rb->t_rise, rb->tank_V, g);
    air_reset(&m->air, &m->airp);
    sensors_init(&m->sens, SENSOR_SEED);
    for (int j = 0; j < TN_NJ; j++) {
        m->gate[j] = TN_GATE_II;
        m->sp_want[j] = 1;
    }

    /* nothing here moves a skin's width per step against a static body: no continuous collision */
    B2FloorDef fdef = {.length_scale = TUBES_SCALE, .friction = FLOOR_FRICTION, .floor_half_m = FLOOR_HALF,
                       .continuous = false, .floor_category = CAT_FLOOR, .floor_mask = CAT_SHELL,
                       .shell_category = CAT_SHELL, .shell_mask = CAT_FLOOR};
    if (b2floor_build(rb, &fdef, &m->world, &m->floor, &m->shell, err, errsz) != 0)
        goto fail;
    if (build_walls(m, err, errsz) != 0 || b2floor_shell_mass(rb, m->shell, err, errsz) != 0)
        goto fail;

    b2sBodyDef bd = b2s_body_default_def();
    bd.type = B2S_BODY_DYNAMIC;
    bd.allow_sleep = false;
    bd.position = (b2sVec2){0.0, rb->R - g->r - g->c};
    m->core = b2s_body_create(m->world, &bd, err, errsz);
    b2sFixtureDef fd = b2s_fixture_default_def();
    fd.density = 1.0;
    fd.friction = rb->mu_core;
    fd.filter.category_bits = CAT_CORE;
    fd.filter.mask_bits = CAT_WALL;
    if (!m->core.id || !b2s_fixture_create_circle(m->core, &fd, (b2sVec2){0, 0}, g->rc, err, errsz).id)
        goto fail;
    /* the real ball: a solid sphere, not the thesis's Ic = (2/5) mc r^2 */
    b2sMassData md = {.mass = rb->mc, .center = {0, 0}, .inertia = 0.4 * rb->mc * g->rc * g->rc};
    if (b2s_body_set_mass_data(m->core, &md) != B2S_OK) {
        snprintf(err, errsz, "tube model: Box2D refused the core's mass data");
        goto fail;
    }
    if (place(mc, m, err, errsz) != 0)
        goto fail;
    return 0;
fail:
    tubes_destroy(mc);
    return -1;
}

static int tubes_sync(ModelCtx *mc, char *err, size_t errsz)
{
    Tubes *m = mc->data;
    return place(mc, m, err, errsz);
}

/* ---- stepping ----------------------------------------------------------------------------- */

static int recentre(Tubes *m)
{
    if (fabs(m->sp.x) < RECENTRE_M && fabs(m->sa) < 4.0 * M_PI && fabs(m->ca) < 4.0 * M_PI)
        return 0;
    double shift = RECENTRE_M * trunc(m->sp.x / RECENTRE_M);
    b2sVec2 s = {m->sp.x - shift, m->sp.y}, c = {m->cp.x - shift, m->cp.y};
    int rc = b2s_body_set_transform(m->shell, s, wrap_pi(m->sa));
    rc |= b2s_body_set_transform(m->core, c, wrap_pi(m->ca));
    rc |= b2s_body_set_velocity(m->shell, m->sv, m->sw);
    rc |= b2s_body_set_velocity(m->core, m->cv, m->cw);
    m->x_offset += shift;
    read_bodies(m);
    m->last_sa = m->sa;
    return rc;
}

/* How many sub-steps a step needs so that Box2D and the liner hold the core (docs/geometry.md,
 * "Limits"): the core moves at most SUB_TRAVEL rc against the shell per sub-step (Box2D 2.4 has
 * no speculative contacts: a thin gate edge is only met while the core overlaps it), and the
 * liner's sink under the core's load stays below SUB_SINK.  v_est is the relative speed the core
 * may reach by the end of the step; the load is gravity plus the centripetal acceleration on the
 * ring, felt through the reduced mass (1 + mc / Ms). */
static int substeps_needed(const Tubes *m, const Robot *rb, double dt, double v_est)
{
    const TnGeom *g = &m->geom;
    double n_travel = v_est * dt / (SUB_TRAVEL * g->rc);
    double load = (1.0 + rb->mc / rb->Ms) * (rb->g + v_est * v_est / g->r);
    double w1 = fmin(LINER_WDT / dt, LINER_WMAX);
    double n_sink = load / (w1 * w1) <= SUB_SINK ? 1.0 : sqrt(load / SUB_SINK) * dt / LINER_WDT;
    double n = ceil(fmax(1.0, fmax(n_travel, n_sink)));
    return n > SUB_MAX ? SUB_MAX + 1 : (int)n;
}

/* The bodies' state at the start of a sub-step (world, SI). */
typedef struct BodyState {
    b2sVec2 sp, sv;
    double sw;
    b2sVec2 cp, cv;
    double cw;
} BodyState;

/* Velocity of the point p of a body at position x moving with v, w (world).  Before and after a
 * step the same material point has the lever arm of the body's position after it. */
static b2sVec2 point_velocity(b2sVec2 x, b2sVec2 v, double w, b2sVec2 p)
{
    return (b2sVec2){v.x - w * (p.y - x.y), v.y + w * (p.x - x.x)};
}

/* J a contact's impulses took: friction's work on the mean slip (vx, vy: the relative velocity
 * of the other body's point, mean of the step's start and end), and in an impact (an approach
 * faster than Box2D's resting threshold, 1 cm/s at our scale; vn0, vn1 the normal relative
 * velocity at the start and the end, negative approaching) the normal impulse's work on the mean
 * normal velocity (restitution 0: about the approach's kinetic energy).  A resting contact's normal
 * impulse only holds the body up; what Box2D's solver leaves of its velocity is numerical (the
 * residual). */
static double impulse_loss(const b2sContactInfo *ci, double vn0, double vn1, double vx, double vy)
{
    b2sVec2 nn = ci->normal, tt = {nn.y, -nn.x};
    double lost = -ci->tangent_impulse * (tt.x * vx + tt.y * vy);
    if (vn0 < -IMPACT_SPEED)
        lost -= ci->normal_impulse * 0.5 * (vn0 + vn1);
    return lost;
}

/* J Box2D's contacts took in the sub-step that ended now: each contact impulse (normal and
 * friction) times the mean of the relative velocity of the two points at the contact before and
 * after the step, for the shell on the floor (its impulses are also summed into *floor_impulse)
 * and the core on the walls and closed gates.  Restitution is 0: an impact loses the normal part
 * of the relative motion, and a contact that slips loses its friction's work. */
static double contact_losses(Tubes *m, const BodyState *b0, double *floor_impulse)
{
    b2sContactInfo ci[8];
    double lost = 0.0;
    int n = b2s_body_get_contacts(m->floor, ci, 8);
    m->contact = false;
    for (int i = 0; i < n && i < 8; i++) {
        if (ci[i].point_count == 0 || ci[i].other.id != m->shell.id)
            continue;
        m->contact = true;
        *floor_impulse += ci[i].normal_impulse;
        b2sVec2 p = ci[i].point, nn = ci[i].normal;
        b2sVec2 v0 = point_velocity(m->sp, b0->sv, b0->sw, p), v1 = point_velocity(m->sp, m->sv, m->sw, p);
        double vx = 0.5 * (v0.x + v1.x), vy = 0.5 * (v0.y + v1.y);
        lost += impulse_loss(&ci[i], nn.x * v0.x + nn.y * v0.y, nn.x * v1.x + nn.y * v1.y, vx, vy);
    }
    n = b2s_body_get_contacts(m->core, ci, 8);
    for (int i = 0; i < n && i < 8; i++) {
        if (ci[i].point_count == 0)
            continue;
        b2sVec2 p = ci[i].point, nn = ci[i].normal;
        /* the shell's point relative to the core's: the impulse pushes the shell along +normal */
        b2sVec2 s0 = point_velocity(m->sp, b0->sv, b0->sw, p), s1 = point_velocity(m->sp, m->sv, m->sw, p);
        b2sVec2 c0 = point_velocity(m->cp, b0->cv, b0->cw, p), c1 = point_velocity(m->cp, m->cv, m->cw, p);
        double vx = 0.5 * (s0.x + s1.x - c0.x - c1.x), vy = 0.5 * (s0.y + s1.y - c0.y - c1.y);
        lost += impulse_loss(&ci[i], nn.x * (s0.x - c0.x) + nn.y * (s0.y - c0.y),
                             nn.x * (s1.x - c1.x) + nn.y * (s1.y - c1.y), vx, vy);
    }
    return lost;
}

/* The forces of one sub-step on core and shell (shell frame), what they will do (for the energy
 * budget) and Box2D's step.  Returns 0 or -1. */
static int substep(ModelCtx *mc, Tubes *m, double h, int n, double tau, double q_theta, double *floor_impulse)
{
    const Robot *rb = mc->robot;
    const TnGeom *g = &m->geom;
    double vrel[2];
    core_local(m, m->loc, vrel);
    m->pos = tn_locate(g, m->loc[0], m->loc[1], m->pos.edge, closed_mouths(m));
    char ignore[128];
    if (follow_backstop(m, ignore, sizeof ignore) != 0)
        return -1;
    if (m->pending)
        for (int j = 0; j < TN_NJ; j++)
            if (m->pending & (1u << j))
                apply_gate(m, j);

    /* forces on the core in the shell frame; the shell takes each one back at the core */
    double rho = hypot(m->loc[0], m->loc[1]);
    double ur[2] = {1.0, 0.0}, t[2];
    if (rho > 1e-9) {
        ur[0] = m->loc[0] / rho;
        ur[1] = m->loc[1] / rho;
    }
    bool arc = tn_edge_is_arc(m->pos.edge);
    if (arc) {
        t[0] = -ur[1];
        t[1] = ur[0];
    } else {
        tn_edge_point(g, m->pos.edge, 0.0, NULL, t);
    }
    double fa[2], fd[2] = {0.0, 0.0};
    air_force(&m->air, &m->airp, g, m->gate, &m->pos, m->loc, &m->cache, fa, &m->f_air_s, &m->air_next);
    /* the column: the applied force's component along the tube (within 2 w of a node the force
     * aims at the tube ahead, so it is less than the push p A exp(-L / 1 m) there) */
    m->f_air_applied = fa[0] * t[0] + fa[1] * t[1];
    update_splitter_sides(m);
    /* `torque`: tau about the centre, clockwise for tau > 0 (thesis sense): tau / rho across the
     * radius on the ring; in a spoke the tube takes it (tau / r across the spoke, on its wall) */
    if (tau != 0.0) {
        if (arc && rho > 0.5 * g->r) {
            fd[0] = tau / rho * ur[1];
            fd[1] = -tau / rho * ur[0];
        } else {
            fd[0] = tau / g->r * t[1];
            fd[1] = -tau / g->r * t[0];
        }
    }
    /* zeta: the arm rig's viscous torque zeta gamma_dot, as a force (zeta / r^2) v_t along the
     * tube.  Explicit, it diverges once it would take more than the whole relative velocity in a
     * sub-step (mc below zeta h / (2 r^2), about 4 g at the defaults: the core left the tube and
     * the energy rose to 80 J).  So it is capped to remove at most half of v_t per sub-step for the
     * relative motion's effective mass m_t (core, shell and the shell's turn about its centre; the
     * floor and the core's spin only add mass, so the cap never reverses v_t): unchanged where it
     * was stable with margin (zeta h / r^2 < m_t / 2: every core above about 16 g at the defaults),
     * a relaxation within a few sub-steps where the core is so light that the true one is faster
     * still.  Stable for every value `set` accepts. */
    double v_t = vrel[0] * t[0] + vrel[1] * t[1];
    double cz = rb->zeta / (g->r * g->r);
    double lever = m->loc[0] * t[1] - m->loc[1] * t[0];
    double m_t = 1.0 / (1.0 / rb->mc + 1.0 / rb->Ms + lever * lever / rb->Is);
    double cz_eff = fmin(cz, ZETA_CAP * m_t / h);
    double fz[2] = {-cz_eff * v_t * t[0], -cz_eff * v_t * t[1]};
    /* the shell's viscous torque -zeta theta_dot about its centre, capped in the same way */
    double zs_eff = fmin(rb->zeta, ZETA_CAP * rb->Is / h);
    /* the two-way coupling's q_theta: a torque on the shell alone, clockwise positive (thesis sense) */
    double torque_core = 0.0, torque_shell = -zs_eff * m->sw - q_theta;
    /* the liner: the smooth outer wall */
    double fl[2] = {0.0, 0.0}, f_damp = 0.0, ft = 0.0, slip0 = 0.0, vr0 = 0.0;
    double delta = rho - (g->r + g->c);
    double mu = rb->mc * rb->Ms / (rb->mc + rb->Ms);
    double wk = liner_w(h, n), k = mu * wk * wk;
    m->liner_k = k;
    if (delta > 0.0) {
        /* stiffness and damping for the relative motion of core and shell (reduced mass mu) */
        double d = 2.0 * rb->liner_damping * mu * wk;
        vr0 = vrel[0] * ur[0] + vrel[1] * ur[1];
        double fnl = k * delta + d * vr0;
        if (fnl > 0.0) {
            f_damp = fnl - k * delta; /* the damper's part (it cannot pull: clamped at 0) */
            double tc[2] = {-ur[1], ur[0]}; /* ccw tangent */
            double vt = vrel[0] * tc[0] + vrel[1] * tc[1];
            slip0 = vt + g->rc * m->cw - (g->r + g->w - rho) * m->sw;
            /* regularized Coulomb friction: removes half the slip per sub-step, at most mu_core N; the
             * slip's effective mass counts the ball's spin (I = 2/5 mc rc^2) and the shell */
            double lw = g->r + g->w;
            double m_eff = 1.0 / (3.5 / rb->mc + 1.0 / rb->Ms + lw * lw / rb->Is);
            double ct = 0.5 * m_eff / h, cap = rb->mu_core * fnl;
            ft = fmin(fmax(-ct * slip0, -cap), cap);
            fl[0] = -fnl * ur[0] + ft * tc[0];
            fl[1] = -fnl * ur[1] + ft * tc[1];
            torque_core += g->rc * ft;
            torque_shell -= (g->r + g->w - rho) * ft;
        } else {
            f_damp = -k * delta; /* clamped: the damper holds the spring off */
        }
    }
    /* rolling resistance: a torque crr N R against the shell's rotation, never reversing it */
    double tr = 0.0;
    if (rb->crr > 0.0 && m->fn > 0.0) {
        double J = rb->Is + (rb->Ms + rb->mc) * rb->R * rb->R;
        tr = fmin(rb->crr * m->fn * rb->R, fabs(m->sw) * J / h);
        torque_shell -= m->sw > 0.0 ? tr : -tr;
    }
    double f[2] = {fa[0] + fd[0] + fz[0] + fl[0], fa[1] + fd[1] + fz[1] + fl[1]};
    double c = cos(m->sa), s = sin(m->sa);
    b2sVec2 fw = {c * f[0] - s * f[1], s * f[0] + c * f[1]};
    double sw0 = m->sw;
    BodyState b0 = {m->sp, m->sv, m->sw, m->cp, m->cv, m->cw};
    int rc = b2s_body_apply_force_to_center(m->core, fw, true);
    rc |= b2s_body_apply_torque(m->core, torque_core, true);
    rc |= b2s_body_apply_force(m->shell, (b2sVec2){-fw.x, -fw.y}, m->cp, true);
    rc |= b2s_body_apply_torque(m->shell, torque_shell, true);
    rc |= b2s_world_step(m->world, h, VEL_ITERS, POS_ITERS);
    if (rc != 0)
        return -1;
    read_bodies(m);

    /* the energy budget over the sub-step: each force times the mean of the relative velocities
     * it acts on at the start and the end (exact for Box2D's update of a constant force) */
    double vrel1[2], loc1[2];
    core_local(m, loc1, vrel1);
    double vm[2] = {0.5 * (vrel[0] + vrel1[0]), 0.5 * (vrel[1] + vrel1[1])};
    double swm = 0.5 * (sw0 + m->sw);
    double work = (fa[0] + fd[0]) * vm[0] + (fa[1] + fd[1]) * vm[1] - q_theta * swm;
    double diss_zeta = -(fz[0] * vm[0] + fz[1] * vm[1]) + zs_eff * sw0 * swm;
    double diss_liner = 0.0;
    if (delta > 0.0) {
        double vr1 = vrel1[0] * ur[0] + vrel1[1] * ur[1];
        diss_liner = f_damp * 0.5 * (vr0 + vr1);
        if (ft != 0.0) {
            double tc[2] = {-ur[1], ur[0]};
            double rho1 = hypot(loc1[0], loc1[1]);
            double slip1 = vrel1[0] * tc[0] + vrel1[1] * tc[1] + g->rc * m->cw - (g->r + g->w - rho1) * m->sw;
            diss_liner += -ft * 0.5 * (slip0 + slip1);
        }
    }
    double diss_crr = tr * fabs(swm);
    *mc->work += work * h;
    *mc->dissipated += (diss_zeta + diss_liner + diss_crr) * h;
    m->diss[TUBES_DISS_ZETA] += diss_zeta * h;
    m->diss[TUBES_DISS_LINER] += diss_liner * h;
    m->diss[TUBES_DISS_CRR] += diss_crr * h;
    double diss_contacts = contact_losses(m, &b0, floor_impulse);
    m->diss[TUBES_DISS_CONTACTS] += diss_contacts;
    *mc->dissipated += diss_contacts;
    return 0;
}

static int tubes_step(ModelCtx *mc, double dt, const ModelInput *in, char *err, size_t errsz)
{
    /* the two-way coupling's q_gamma acts as the drive: a force along the tube on the core, its
     * reaction on the shell */
    double tau = in->tau + in->q_gamma;
    Tubes *m = mc->data;
    const Robot *rb = mc->robot;
    const TnGeom *g = &m->geom;
    double vrel[2];
    core_local(m, m->loc, vrel);
    /* the speed the core may reach in this step: now, plus what the air (its pressures are held
     * over the step) and the drive can add; viscous friction that acts in full at the sub-step
     * chosen holds it below the terminal speed (f + mc g) / (zeta / r^2) */
    double f_max = 0.0;
    for (int i = 0; i < TN_NJ; i++)
        f_max += fabs(m->air.p[i]);
    f_max = f_max * m->airp.bore + 2.0 * fabs(tau) / g->r;
    double v0 = hypot(vrel[0], vrel[1]), v_est = v0 + (f_max / rb->mc + rb->g) * dt;
    double cz = rb->zeta / (g->r * g->r), rho = hypot(m->loc[0], m->loc[1]);
    double m_t = 1.0 / (1.0 / rb->mc + 1.0 / rb->Ms + rho * rho / rb->Is);
    double v_fr = cz > 0.0 ? fmax(v0, (f_max + rb->mc * rb->g) / cz) : INFINITY;
    int n = substeps_needed(m, rb, dt, fmin(v_est, v_fr));
    while (n <= SUB_MAX) {
        double v_n = cz <= ZETA_CAP * m_t * n / dt ? fmin(v_est, v_fr) : v_est;
        int need = substeps_needed(m, rb, dt, v_n);
        if (need <= n)
            break;
        n = need < n + 1 ? n + 1 : need;
    }
    if (n > SUB_MAX) {
        double h = dt / SUB_MAX, w = LINER_WDT / h;
        double sink = (1.0 + rb->mc / rb->Ms) * rb->g / (w * w);
        if (sink > SUB_SINK)
            snprintf(err, errsz,
                     "t = %.6g s: a core of mc = %g kg in a shell of Ms = %g kg sinks %.2g mm into the outer wall's "
                     "liner under its weight even at %d sub-steps (the tube model holds %.2g mm); set a smaller "
                     "dt or a less extreme mass ratio",
                     *mc->t, rb->mc, rb->Ms, 1e3 * sink, SUB_MAX, 1e3 * SUB_SINK);
        else
            snprintf(err, errsz,
                     "t = %.6g s: the core may reach %.3g m/s against its tube in one step, more than the tube "
                     "model holds at dt = %g s (%d sub-steps of rc/4 each); set a smaller dt, or less pressure "
                     "or a heavier core",
                     *mc->t, v_est, dt, SUB_MAX);
        return MODEL_INVALID;
    }
    m->substeps = n;
    double h = dt / n, impulse = 0.0;
    for (int i = 0; i < n; i++)
        if (substep(mc, m, h, n, tau, in->q_theta, &impulse) != 0) {
            snprintf(err, errsz, "tube model: Box2D step failed");
            return -1;
        }
    write_q(mc, m);
    m->fn = impulse / dt;
    m->pos = tn_locate(g, m->loc[0], m->loc[1], m->pos.edge, closed_mouths(m));
    sensors_update_rings(&m->sens, g, &m->pos);
    double v[2] = {m->sv.x, m->sv.y};
    sensors_update_imu(&m->sens, dt, m->theta, -m->sw, m->sa, v, rb->g, rb->imu_noise);
    air_step(&m->air, &m->airp, dt);
    if (recentre(m) != 0) {
        snprintf(err, errsz, "tube model: re-centring failed");
        return -1;
    }
    for (int i = 0; i < PL_N; i++) {
        if (!isfinite(mc->q[i]) || !isfinite(m->cp.x) || !isfinite(m->cp.y)) {
            snprintf(err, errsz, "t = %.6g s: the tube model's state is no longer finite (try a smaller dt)", *mc->t);
            return MODEL_INVALID;
        }
    }
    return 0;
}

/* The air's generalized force on gamma at the state now (ModelOps.core_force): the torque about
 * the shell's centre, clockwise (thesis sense, as the drive), of the force the first sub-step of
 * the next step applies on the core (the pressures are held over the step).  The path cache is a
 * memo: filling it changes no result. */
static double tubes_core_force(const ModelCtx *mc)
{
    Tubes *m = mc->data;
    if (!m)
        return 0.0;
    double fa[2], along;
    int next;
    air_force(&m->air, &m->airp, &m->geom, m->gate, &m->pos, m->loc, &m->cache, fa, &along, &next);
    return m->loc[1] * fa[0] - m->loc[0] * fa[1];
}

/* What the 3D model's ball core cannot follow (ModelOps.coupling_gap): the 3D model keeps it rolling
 * on the outer wall, its centre on the circle at r + clearance, and the shell on the floor.  A core
 * that leaves the wall by more than a quarter of the clearance (an impact's bounce stays some
 * 0.05 mm off it) has fallen across the tube; in a spoke it is off the circle altogether. */
#define GAP_OFF_WALL 0.25 /* of the clearance */
static int tubes_coupling_gap(const ModelCtx *mc, char *why, size_t whysz)
{
    const Tubes *m = mc->data;
    if (!m)
        return 0;
    const TnGeom *g = &m->geom;
    double off = g->r + g->c - hypot(m->loc[0], m->loc[1]);
    if (!tn_edge_is_arc(m->pos.edge))
        snprintf(why, whysz, "the core entered spoke S%d, off the 3D model's circle", m->pos.edge - TN_NJ + 1);
    else if (off > GAP_OFF_WALL * g->c)
        snprintf(why, whysz, "the core fell off the outer wall (%.1f mm inside it; the 3D model's core rolls on it)",
                 1e3 * off);
    else if (!m->contact)
        snprintf(why, whysz, "the shell left the floor");
    else
        return 0;
    return 1;
}

/* ---- telemetry ---------------------------------------------------------------------------- */

/* J in the liner's spring now. */
static double liner_energy(const Tubes *m)
{
    double delta = hypot(m->loc[0], m->loc[1]) - (m->geom.r + m->geom.c);
    return delta > 0.0 ? 0.5 * m->liner_k * delta * delta : 0.0;
}

static void tubes_fill(const ModelCtx *mc, TmSample *s)
{
    const Tubes *m = mc->data;
    const Robot *rb = mc->robot;
    s->v[TM_X] = m->sp.x + m->x_offset;
    s->v[TM_Y] = m->sp.y;
    s->v[TM_V] = m->sv.x;
    s->v[TM_XC] = m->cp.x + m->x_offset;
    s->v[TM_YC] = m->cp.y;
    double ke = 0.5 * rb->Ms * (m->sv.x * m->sv.x + m->sv.y * m->sv.y) + 0.5 * rb->Is * m->sw * m->sw +
                0.5 * rb->mc * (m->cv.x * m->cv.x + m->cv.y * m->cv.y) +
                0.5 * 0.4 * rb->mc * m->geom.rc * m->geom.rc * m->cw * m->cw;
    double pe = rb->Ms * rb->g * (m->sp.y - rb->R) + rb->mc * rb->g * (m->cp.y - rb->R) + liner_energy(m);
    s->v[TM_ENERGY] = ke + pe;
    s->v[TM_CORE_SX] = m->loc[0];
    s->v[TM_CORE_SY] = m->loc[1];
    s->v[TM_CORE_EDGE] = m->pos.edge + 1;
    s->v[TM_CORE_S] = m->pos.s;
    s->v[TM_CORE_DEV] = m->pos.dev;
    for (int j = 0; j < TN_NJ; j++) {
        s->v[TM_G1 + j] = m->gate[j];
        s->v[TM_P1M + j] = m->air.mode[j];
        s->v[TM_P1 + j] = m->air.p[j];
        s->v[TM_S_J1 + j] = m->sens.junction[j];
        s->v[TM_S_P1 + j] = m->sens.port[j];
    }
    s->v[TM_GPEND] = m->pending;
    s->v[TM_PTANK] = m->air.p_tank;
    s->v[TM_F_AIR] = m->f_air_applied;
    s->v[TM_IMU_ATT] = m->sens.att;
    s->v[TM_IMU_RATE] = m->sens.rate;
    s->v[TM_IMU_AX] = m->sens.acc[0];
    s->v[TM_IMU_AY] = m->sens.acc[1];
    s->v[TM_GRAV_X] = m->sens.grav[0];
    s->v[TM_GRAV_Y] = m->sens.grav[1];
    s->v[TM_CONTACT] = m->contact;
    s->v[TM_FN] = m->fn;
    s->v[TM_VY] = m->sv.y;
    s->v[TM_PY] = rb->Ms * m->sv.y;
}

/* ---- actuators and queries ---------------------------------------------------------------- */

static int no_gates(const ModelCtx *mc, const char *what, char *err, size_t errsz)
{
    snprintf(err, errsz, "%s: the %s model has no gates or ports: they need `model tubes`", what,
             mc->model->name);
    return -1;
}

static int tubes_set_gate(ModelCtx *mc, int j, TnGate fn, char *err, size_t errsz)
{
    if (j < 0 || j >= TN_NJ || fn < TN_GATE_I || fn > TN_GATE_III) {
        snprintf(err, errsz, "gate: no gate %d or function %d", j + 1, (int)fn);
        return -1;
    }
    if (!tubes_active(mc))
        return no_gates(mc, "gate", err, errsz);
    Tubes *m = mc->data;
    m->gate[j] = fn;
    if (apply_gate(m, j) != 0) {
        snprintf(err, errsz, "gate G%d: Box2D refused the change", j + 1);
        return -1;
    }
    return 0;
}

static int tubes_set_port(ModelCtx *mc, int i, TnPort mode, char *err, size_t errsz)
{
    if (i < 0 || i >= TN_NJ || mode < TN_PORT_O || mode > TN_PORT_T) {
        snprintf(err, errsz, "port: no port %d or mode %d", i + 1, (int)mode);
        return -1;
    }
    if (!tubes_active(mc))
        return no_gates(mc, "port", err, errsz);
    Tubes *m = mc->data;
    m->air.mode[i] = mode;
    return 0;
}

int tubes_describe(const ModelCtx *mc, const char *what, char *buf, size_t bufsz, char *err, size_t errsz)
{
    if (!tubes_active(mc))
        return no_gates(mc, what, err, errsz);
    const Tubes *m = mc->data;
    size_t n = 0;
    for (int j = 0; j < TN_NJ && n < bufsz; j++)
        n += (size_t)snprintf(buf + n, bufsz - n, "G%d %s%s  ", j + 1, tn_gate_fn_name(m->gate[j]),
                              m->pending & (1u << j) ? " (closing: waits for the core)" : "");
    for (int i = 0; i < TN_NJ && n < bufsz; i++)
        n += (size_t)snprintf(buf + n, bufsz - n, "P%d %s %.0f Pa  ", i + 1, tn_port_mode_name(m->air.mode[i]),
                              m->air.p[i]);
    if (n < bufsz)
        snprintf(buf + n, bufsz - n, "tank %.0f Pa", m->air.p_tank);
    return 0;
}

const Sensors *tubes_sensors(const ModelCtx *mc)
{
    return tubes_active(mc) ? &((const Tubes *)mc->data)->sens : NULL;
}

const TnGeom *tubes_geom(const ModelCtx *mc)
{
    return tubes_active(mc) ? &((const Tubes *)mc->data)->geom : NULL;
}

double tubes_wall_gap(const ModelCtx *mc)
{
    if (!tubes_active(mc))
        return NAN;
    const Tubes *m = mc->data;
    const TnGeom *g = &m->geom;
    double gap = tn_wall_gap(g, m->loc[0], m->loc[1]);
    /* closed gate edges, at their ideal lines (the Box2D lines less the skin compensation) */
    for (int j = 0; j < TN_NJ; j++) {
        if (m->m_fix[j][0].id)
            gap = fmin(gap, mouth_distance(m, j) - SKIN_COMP - g->rc);
        if (m->sp_fix[j].id)
            gap = fmin(gap, segment_distance(m, m->sp_pts[j][0], m->sp_pts[j][1]) - SKIN_COMP - g->rc);
    }
    return gap;
}

/* The watchdog's check of this model (ModelOps.check): the core no deeper in a wall of its tube
 * (fixed walls, closed gate edges, or off its centre line beyond the clearance) than
 * WATCH_WALL_TOL_RC of its radius. */
static int tubes_check(const ModelCtx *mc, const TmSample *s, char *err, size_t errsz)
{
    const TnGeom *g = tubes_geom(mc);
    if (!g)
        return 0;
    double into = fmax(-tubes_wall_gap(mc), tn_centreline_distance(g, s->v[TM_CORE_SX], s->v[TM_CORE_SY]) - g->c);
    if (into > WATCH_WALL_TOL_RC * g->rc) {
        snprintf(err, errsz,
                 "t = %.6g s: the core left its tube: %.1f mm into a wall (clearance %.1f mm, tolerance rc/2 = %.1f mm)",
                 *mc->t, 1e3 * into, 1e3 * g->c, 1e3 * WATCH_WALL_TOL_RC * g->rc);
        return -1;
    }
    return 0;
}

int tubes_dissipation(const ModelCtx *mc, double out[TUBES_DISS_N])
{
    if (!tubes_active(mc))
        return -1;
    memcpy(out, ((const Tubes *)mc->data)->diss, sizeof(double) * TUBES_DISS_N);
    return 0;
}

double tubes_box2d_seconds(const ModelCtx *mc)
{
    b2sProfile prof;
    if (!tubes_active(mc) || b2s_world_get_profile(((const Tubes *)mc->data)->world, &prof) != B2S_OK)
        return 0.0;
    return 1e-3 * prof.step_total_ms; /* Box2D's own timer round b2World::Step */
}

int tubes_shell_velocity(const ModelCtx *mc, double v[2], double *omega)
{
    if (!tubes_active(mc))
        return -1;
    const Tubes *m = mc->data;
    v[0] = m->sv.x;
    v[1] = m->sv.y;
    *omega = m->sw;
    return 0;
}

int tubes_place_core(ModelCtx *mc, double x, double y, double vx, double vy, char *err, size_t errsz)
{
    if (!tubes_active(mc)) {
        snprintf(err, errsz, "tube model not running");
        return -1;
    }
    Tubes *m = mc->data;
    double c = cos(m->sa), s = sin(m->sa);
    b2sVec2 p = {m->sp.x + c * x - s * y, m->sp.y + s * x + c * y};
    /* the shell's material point there, plus the relative velocity */
    double rx = p.x - m->sp.x, ry = p.y - m->sp.y;
    b2sVec2 v = {m->sv.x - m->sw * ry + c * vx - s * vy, m->sv.y + m->sw * rx + s * vx + c * vy};
    if (b2s_body_set_transform(m->core, p, 0.0) != 0 || b2s_body_set_velocity(m->core, v, m->sw) != 0) {
        snprintf(err, errsz, "tube model: cannot place the core");
        return -1;
    }
    read_bodies(m);
    write_q(mc, m);
    m->pos = tn_locate(&m->geom, m->loc[0], m->loc[1], -1, closed_mouths(m));
    if (place_backstop(m, atan2(m->loc[1], m->loc[0]), err, errsz) != 0)
        return -1;
    release_overlapped(m);
    sensors_update_rings(&m->sens, &m->geom, &m->pos);
    watch_rebase(mc->watch); /* moved by hand: the energy is measured anew */
    return 0;
}

const ModelOps tubes_model_ops = {
    .name = "tubes",
    .help = "Box2D tube network: free core, gates G1-G4, air ports P1-P4, sensors (docs/geometry.md)",
    .flags = MODEL_HAS_TUBES | MODEL_BALL_CORE,
    .init = tubes_init,
    .destroy = tubes_destroy,
    .step = tubes_step,
    .sync_state = tubes_sync,
    .fill = tubes_fill,
    .set_gate = tubes_set_gate,
    .set_port = tubes_set_port,
    .sensors = tubes_sensors,
    .describe = tubes_describe,
    .check = tubes_check,
    .core_force = tubes_core_force,
    .coupling_gap = tubes_coupling_gap,
};

/* The turning gaits: see gait_turn.h and docs/gaits.md, "Turning gaits". */
#include "gait_turn.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gait.h"
#include "turning.h"

/* The HT ports' push on the turner core, per kg of core: above the gravity along the GB at the
 * leans the gaits reach (g sin 60 deg = 8.5 N/kg). */
#define TG_PUSH_PER_KG 14.0
/* The heading loop's gains (tuned on the default robot, docs/gaits.md): d = Kp e + Ki int e - Kd gyro,
 * m per rad, m per rad s, m per rad/s; |d| <= TG_DMAX.  A derivative term on the raw gyro only
 * excites the lean's nutation (measured), so Kd is 0. */
#ifndef TG_KP
#define TG_KP 0.15
#endif
#ifndef TG_KI
#define TG_KI 0.05
#endif
#ifndef TG_KD
#define TG_KD 0.0
#endif
#ifndef TG_DMAX
#define TG_DMAX 0.25
#endif
#define TG_CTL_DT 0.05   /* s between the heading controller's dam moves */
/* `radius R`: the curvature's low-pass time constant (s, over the forward gait's ripple) and the
 * offset correction's integral gain (per s, on the relative curvature error) */
#define TG_RADIUS_FILTER 1.0
#define TG_RADIUS_KI 1.0
#define TG_DAM_GRID 0.002 /* m: the dams' spacing along the GB */
/* Angular locomotion (docs/gaits.md): the HT ports' pressure range, kPa; the legs' braking (the
 * share of the push the brake profile plans with, the speed it arrives at, m/s, the speed error
 * that gets the full push, m/s); the aim, deg; the most moves. */
#define TG_ANG_KPA_MIN 5.0  /* `push P` */
#define TG_ANG_KPA_MAX 250.0
#define TG_ANG_BRAKE 0.6
#define TG_ANG_V_END 0.05
#define TG_ANG_V_BAND 0.05
#define TG_ANG_TOL 0.8
#define TG_ANG_MOVES 12
#define TG_ANG_MEM 8 /* the moves the gait learns from */
#ifndef TG_ANG_REST
#define TG_ANG_REST 0.003 /* rad/s: at rest, the gyros below it */
#endif
#ifndef TG_ANG_REST_T
#define TG_ANG_REST_T 0.5 /* s, for this long */
#endif
#define ANG_TABLE_PUSH 30.0, 35.0, 40.0, 50.0, 60.0, 80.0, 100.0, 120.0, 150.0, 200.0, 250.0 /* kPa */
#define ANG_TABLE_SIZE 60.39, 55.57, 52.16, 48.11, 45.35, 42.36, 40.76, 39.73, 38.62, 37.60, 36.92 /* deg */

typedef enum { TG_TURN_L, TG_TURN_R, TG_HEADING, TG_ANGULAR, TG_SLIDE_L, TG_SLIDE_R } TgKind;

typedef struct TgStep {
    const char *name;
    const char *does;
} TgStep;

typedef struct TgDef {
    const char *name;
    const char *help;
    const char *algorithm;
    const TgStep *steps;
    int nsteps;
    TgKind kind;
} TgDef;

static const TgStep turn_steps[] = {
    {"Step 1: forward locomotion (the forward gait; turner core parked at C)",
     "starts the forward gait unless it runs; until the IMU reads a rolling rate above 1 rad/s"},
    {"Step 2: turner core to the axle end (or to the GB offset of radius R)",
     "TP1/TP2 push the core along the GB; the GB end (TJL/TJR) or a blocker dam stops it"},
    {"Step 3: circular turning: the forward gait continues",
     "holds; the ball turns towards the core's side (the radius grows with the speed)"},
};
static const TgStep heading_steps[] = {
    {"Step 1: forward locomotion (the forward gait; turner core parked at C)",
     "starts the forward gait unless it runs; until the IMU reads a rolling rate above 1 rad/s"},
    {"Step 2: turn: the turner core to the offset the heading error asks",
     "every 50 ms a dam on the GB is set at d = Kp e + Ki int e (e from the integrated gyro), |d| <= 0.25 m; the ports push the core to it"},
    {"Step 3: on course: the same loop holds the heading",
     "reached when |e| < 1 deg for 2 s; the loop keeps running (back to Step 2 if |e| > 3 deg)"},
};
static const TgStep angular_steps[] = {
    {"case a: at rest; plan the next move", "until the IMU's gyros read rest (below 0.003 rad/s, yaw below 0.0015) "
                                            "for 0.5 s; then done, or the next move's size and pressure"},
    {"case b: turner core to the axle end along the GB",
     "the HT ports push it, braking on the HT's core sensor to arrive slowly; the GB end stops it"},
    {"case b: the core round an MM half to the other axle end",
     "the junction gate turns it into the MM (front and back halves alternate); pushed and braked the same way: "
     "the shell turns the other way (the drilling friction slips)"},
    {"case c: the core back to C along the GB", "the gate turns it into the GB; a dam at C stops it"},
};
static const TgStep slide_steps[] = {
    {"Step 1: initialize (at rest, turner core at C)", "until the IMU reads rest"},
    {"Step 2: turner core through the GB towards the side", "TP1 or TP2 pushes it along the GB"},
    {"Step 3: the core at the end of the TT", "the GB end holds it; the ball rolls sideways about its travel axis until its centre of mass is over the contact (the offset O)"},
};

#define NS(a) ((int)(sizeof(a) / sizeof((a)[0])))

static const char turn_algo[] =
    "Thesis ch. 2.2.2, circular turning: the forwarder core runs the forward gait while the turner\n"
    "core moves to the boundary region at the axle end (its junction, TJL or TJR, held by its\n"
    "blocker dams).  `radius R`: the core goes to the GB offset d that the small-lean closed form\n"
    "(SPEC 3.4, docs/turning.md section 4) gives for R at the rolling rate the IMU reads.";
static const char heading_algo[] =
    "Closed-loop turn to an absolute heading on the IMU.  The gait integrates the IMU's yaw-rate\n"
    "gyro into a heading (0 at the simulation's reset).  The forward gait runs; a PD loop on the\n"
    "heading error e sets the turner core's offset d on the GB through a blocker dam, and the ports\n"
    "push the core to it.  The integral is needed: on this robot the heading a fixed offset gives\n"
    "levels off (a centred core lets the ball drift back), so holding a heading keeps an offset.";
static const char angular_algo[] =
    "Thesis ch. 2.2.3, angular locomotion (Fig 2.6), our reading: the shell on its own, no forward\n"
    "gait.  A move: the turner core goes along the GB to an axle end (b), through the junction\n"
    "round one MM half to the other axle end (b), and back along the GB to C (c).  The sweep round\n"
    "the vertical is fast, so the contact's drilling friction slips and the shell turns against\n"
    "it (about 45 degrees a move); the GB legs are radial and sweep nothing; once the core rests\n"
    "at C the drilling friction stops what spin is left.  The ports' push sets a move's size (a\n"
    "harder push, less wobble, a smaller turn): each move's push comes from the turn still to go,\n"
    "through a table of move size against push that the gait corrects after every move from what\n"
    "the IMU measured.  Less than one move's worth left: a move back, then a larger one forward.\n"
    "Done within 0.8 degree of the asked change (by the integrated gyro).  Throughout, the two\n"
    "forwarder-tube ports beside the forwarder core inject and hold it, so the shell cannot roll\n"
    "under it (two-way coupling; off again at the end).  `push KPA` fixes the\n"
    "pressure (30-250 kPa: moves of 60-37 degrees) and repeats moves while over half of one is left.";
static const char slide_algo[] =
    "Thesis ch. 2.2.4, slide locomotion (Fig 2.7): Step 1 initialize; Step 2 the turner core\n"
    "passes through the GB to that side; Step 3 it reaches the end of the TT and is held there.\n"
    "The ball rolls sideways, about its direction of travel, until its centre of mass is over the\n"
    "contact: a sideways displacement (the offset O) with no change of heading.";

static const TgDef tg_defs[] = {
    {"turn-left", "circular turn to the left (turner core at TJL; forward gait)", turn_algo, turn_steps,
     NS(turn_steps), TG_TURN_L},
    {"turn-right", "circular turn to the right (turner core at TJR; forward gait)", turn_algo, turn_steps,
     NS(turn_steps), TG_TURN_R},
    {"heading", "closed-loop turn to an absolute heading on the IMU (deg, + left)", heading_algo, heading_steps,
     NS(heading_steps), TG_HEADING},
    {"angular", "angular locomotion: heading change by DEG (+ left) with no forward travel", angular_algo,
     angular_steps, NS(angular_steps), TG_ANGULAR},
    {"slide-left", "slide to the left, no turning (Fig 2.7)", slide_algo, slide_steps, NS(slide_steps), TG_SLIDE_L},
    {"slide-right", "slide to the right, no turning (Fig 2.7)", slide_algo, slide_steps, NS(slide_steps),
     TG_SLIDE_R},
};

typedef struct TgRun {
    const TgDef *def; /* NULL: none runs */
    int step;
    double t_enter;
    /* the IMU heading: the yaw-rate gyro integrated (trapezoid) every physics step */
    double psi, gyro_prev, t_last;
    bool have_gyro;
    double target;  /* rad: heading (heading), heading change (angular) */
    double psi0;    /* rad: IMU heading at the start (angular) */
    double radius;  /* m, 0: axle end */
    double offset;  /* m: the core's GB offset asked now */
    double core_y;  /* m: where the gait last sent the core on the GB (its memory, not a sensor) */
    double t_ctl, t_ok;
    double integ; /* rad s: the heading loop's integral; radius R: the offset's relative correction */
    double kappa; /* 1/m: radius R, the low-passed curvature */
    int moves;
    unsigned hold_ports; /* angular: the forwarder tube's ports that hold the forwarder core (bit i: P(i+1)) */
    /* angular locomotion: the move that runs, and what the moves so far taught */
    double kpa_fixed;  /* the HT ports' pressure for every move, kPa; 0: the gait picks each move's */
    double mv_kpa;     /* this move's, kPa */
    double mv_psi0;    /* rad, IMU heading at the move's start */
    /* the moves so far: pressure and measured size over the tabled one, on which MM half */
    struct { double kpa, ratio; int half; } seen[TG_ANG_MEM];
    int nseen;
    int mv_sense, mv_half, mv_start; /* +1: the shell turns left; 0 front, 1 back; the side it starts at */
    double leg_s;      /* the HT core sensor's last reading (NAN: none yet this leg) */
    bool done;
    char last[256];
} TgRun;

static double ang_expect(const TgRun *r, int half, double kpa);
static void ang_preview(const TgRun *r, double e, int pref, double tol, char *buf, size_t bufsz);

GaitTurnRun *gait_turn_new(void)
{
    return calloc(1, sizeof(TgRun));
}

void gait_turn_free(GaitTurnRun *r)
{
    free(r);
}

void gait_turn_reset(GaitTurnRun *r)
{
    memset(r, 0, sizeof *r);
}

static const TgDef *tg_find(const char *name)
{
    for (int i = 0; i < NS(tg_defs); i++)
        if (strcmp(tg_defs[i].name, name) == 0)
            return &tg_defs[i];
    return NULL;
}

bool gait_turn_is(const char *name)
{
    return tg_find(name) != NULL;
}

const char *gait_turn_name(int i)
{
    return i >= 0 && i < NS(tg_defs) ? tg_defs[i].name : NULL;
}

const char *gait_turn_step_name(int index, int step)
{
    if (index < 1 || index > NS(tg_defs) || step < 0 || step >= tg_defs[index - 1].nsteps)
        return NULL;
    return tg_defs[index - 1].steps[step].name;
}

/* The IMU's three gyros: how fast the shell turns, whatever the axis, rad/s. */
static double gyro_norm(const SensorView *v)
{
    const double *w = v->gyro;
    return sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
}

/* The speed over the floor from the IMU's gyros and attitude: R times the shell's angular
 * velocity about horizontal axes (rolling without slip), m/s.  (The rolling rate about the axle
 * alone overstates it once the ball leans.) */
static double floor_speed(const Sim *sim, const SensorView *v)
{
    return sim->robot.R * hypot(v->gyro[0], v->gyro[1]);
}

/* ---- actuators: the HT's ports push the core along a path, a dam (or a GB end) stops it ---- */

static void push_gb(Sim *sim, double sign, double dam)
{
    char err[160];
    sim_turner(sim, TURNER_PUSH, TURN_PATH_GB, sign * TG_PUSH_PER_KG * sim->robot.mt, dam, err, sizeof err);
}

/* Send the core to y on the GB (|y| >= ht_a: the end).  A dam stops it there. */
static void core_to(Sim *sim, TgRun *r, double y)
{
    double a = sim->robot.ht_a;
    y = fmax(-a, fmin(a, y));
    if (y == r->core_y) /* already sent there (or resting there at the start) */
        return;
    double sign = y > r->core_y ? 1.0 : -1.0;
    push_gb(sim, sign, fabs(y) >= a - 1e-9 ? NAN : y);
    r->core_y = y;
}


/* Angular locomotion holds the forwarder core where it hangs: the two ports of the forwarder tube on
 * either side of it (the gravity sensor's down against the ports' body angles) inject, so the air
 * pushes it back from each side.  Free in its tube, two-way, the core stayed hanging while the MM
 * sweep rolled the shell under it (18.6 deg, 13 cm, for `gait angular 45`); held, the shell carries
 * it as one-way. */
static void fwd_hold(Sim *sim, TgRun *r, const SensorView *v)
{
    double down = sensors_down(v), d[4];
    for (int i = 0; i < 4; i++) /* P1 at 315 deg, P2 at 45 deg ... (docs/geometry.md section 2) */
        d[i] = fabs(remainder(1.5 * M_PI + (i + 0.5) * 0.5 * M_PI - down, 2.0 * M_PI));
    int a = 0;
    for (int i = 1; i < 4; i++)
        if (d[i] < d[a])
            a = i;
    int b = (a + 1) % 4, c = (a + 3) % 4, o = d[b] < d[c] ? b : c;
    char err[160];
    r->hold_ports = 1u << a | 1u << o;
    for (int i = 0; i < 4; i++)
        sim_set_port(sim, i, r->hold_ports >> i & 1u ? TN_PORT_I : TN_PORT_O, err, sizeof err);
}

/* Its ports off again. */
static void fwd_release(Sim *sim, TgRun *r)
{
    char err[160];
    for (int i = 0; i < 4; i++)
        if (r->hold_ports >> i & 1u)
            sim_set_port(sim, i, TN_PORT_O, err, sizeof err);
    r->hold_ports = 0;
}

void gait_turn_release(GaitTurnRun *r, Sim *sim)
{
    if (r && r->hold_ports && sim_has_gates(sim))
        fwd_release(sim, r);
    if (r)
        r->hold_ports = 0;
}

/* The cross-section a port's pressure acts on: the core's. */
static double ang_port_area(const Robot *rb)
{
    return M_PI * rb->rc * rb->rc;
}

static void enter(Sim *sim, TgRun *r, int step)
{
    r->step = step;
    r->t_enter = sim->t;
    r->t_ok = -1.0;
}

static bool forward_runs(const GaitRun *fwd, const Sim *sim)
{
    GaitStatus st;
    gait_status(fwd, sim, &st);
    return st.def && strcmp(st.def->name, "forward") == 0;
}

int gait_turn_start(GaitTurnRun *r, GaitRun *fwd_run, Sim *sim, int argc, char **argv, char *err, size_t errsz)
{
    const TgDef *d = tg_find(argv[0]);
    if (!d) {
        snprintf(err, errsz, "gait: '%s' is not a turning gait", argv[0]);
        return -1;
    }
    if (!sim->cfg.turning) {
        snprintf(err, errsz, "gait %s: needs the 3D turning model (`set turning on`)", d->name);
        return -1;
    }
    double radius = 0.0, deg = NAN, push_kpa = 0.0;
    if (d->kind == TG_TURN_L || d->kind == TG_TURN_R) {
        if (argc == 3 && strcmp(argv[1], "radius") == 0) {
            char *end;
            radius = strtod(argv[2], &end);
            if (*end || !(radius > 0.05 && radius <= 1e4)) {
                snprintf(err, errsz, "gait %s: radius %s is not a number in (0.05, 1e4] m", d->name, argv[2]);
                return -1;
            }
        } else if (argc != 1) {
            snprintf(err, errsz, "usage: gait %s [radius R]", d->name);
            return -1;
        }
    } else if (d->kind == TG_HEADING || d->kind == TG_ANGULAR) {
        char *end = NULL;
        if (argc >= 2)
            deg = strtod(argv[1], &end);
        bool with_push = d->kind == TG_ANGULAR && argc == 4 && strcmp(argv[2], "push") == 0;
        if ((argc != 2 && !with_push) || *end || !isfinite(deg) || fabs(deg) > (d->kind == TG_ANGULAR ? 360.0 : 1e5)) {
            snprintf(err, errsz, "usage: gait %s DEG%s  (%s)", d->name, d->kind == TG_ANGULAR ? " [push KPA]" : "",
                     d->kind == TG_ANGULAR ? "a heading change, |DEG| <= 360, + to the left"
                                           : "an absolute heading on the IMU, deg, + to the left");
            return -1;
        }
        if (with_push) {
            push_kpa = strtod(argv[3], &end);
            if (*end || !(push_kpa >= TG_ANG_KPA_MIN && push_kpa <= TG_ANG_KPA_MAX)) {
                snprintf(err, errsz, "gait angular: push %s is not a pressure in [%g, %g] kPa", argv[3],
                         TG_ANG_KPA_MIN, TG_ANG_KPA_MAX);
                return -1;
            }
        }
    } else if (argc != 1) {
        snprintf(err, errsz, "usage: gait %s", d->name);
        return -1;
    }
    /* the forwarder: the forward gait for turn and heading (kept if it runs), nothing otherwise */
    bool fwd = d->kind == TG_TURN_L || d->kind == TG_TURN_R || d->kind == TG_HEADING;
    gait_turn_release(r, sim); /* a new turning gait: angular's hold ends */
    SensorView sv;
    bool rolling = sim_sensor_view(sim, &sv) && fabs(sv.rate) > 1.0; /* (a reset leaves a stale gait) */
    if (!sim_has_gates(sim)) { /* said for this gait (turn-left said 'gait forward: ...') */
        snprintf(err, errsz, "gait %s: needs `model tubes`", d->name);
        return -1;
    }
    if (fwd && !(forward_runs(fwd_run, sim) && rolling)) {
        GaitOptions opt = {0};
        if (gait_start(fwd_run, sim, "forward", &opt, err, errsz) != 0)
            return -1;
    } else if (!fwd) {
        gait_cancel(fwd_run);
    }
    /* a reset since the last tick zeroes the IMU heading now (the tick would take the new gait for
     * the victim of that reset) */
    if (!r->have_gyro || sim->t < r->t_last - 1e-12)
        r->psi = 0.0;
    r->have_gyro = true;
    r->gyro_prev = sv.yaw_rate;
    r->t_last = sim->t;
    r->def = d;
    r->radius = radius;
    r->target = isfinite(deg) ? deg * M_PI / 180.0 : 0.0;
    r->psi0 = r->psi;
    r->offset = 0.0;
    r->core_y = sv.ht_path == TURN_PATH_GB ? sv.ht_s : 0.0; /* the HT core sensor */
    r->t_ctl = -1.0;
    r->integ = 0.0;
    r->moves = 0;
    r->kpa_fixed = push_kpa;
    r->nseen = 0;
    r->mv_half = 1; /* the first move sweeps the front half */
    r->done = false;
    r->last[0] = '\0';
    if (d->kind == TG_ANGULAR)
        fwd_hold(sim, r, &sv);
    if (d->kind == TG_ANGULAR) /* say the plan before the first move (issue 13: a move back with no word why) */
        ang_preview(r, r->target * 180.0 / M_PI, 0, push_kpa > 0.0 ? 0.5 * ang_expect(r, 0, push_kpa) : TG_ANG_TOL,
                    r->last, sizeof r->last);
    enter(sim, r, 0);
    return 0;
}

void gait_turn_cancel(GaitTurnRun *r, Sim *sim)
{
    gait_turn_end(r, sim, NULL);
}

/* (gait_turn_end leaves the forwarder's ports to whatever set them since: a planar gait that
 * replaced this one; gaits_cancel and gaits_end release angular's hold with gait_turn_release) */

void gait_turn_end(GaitTurnRun *r, Sim *sim, const char *why)
{
    if (r && r->def) {
        if (why)
            snprintf(r->last, sizeof r->last, "gait %s: stopped: %s", r->def->name, why);
        else
            snprintf(r->last, sizeof r->last, "gait %s: ended", r->def->name);
        r->def = NULL;
        if (sim->turn_in.turner == TURNER_PUSH) { /* the ports close, the dams nearest the core hold it */
            SensorView v;
            sim_sensor_view(sim, &v);
            char err[160];
            sim_turner(sim, TURNER_HOLD, v.ht_path, v.ht_s, NAN, err, sizeof err);
        }
    }
}

static double wrap(double a)
{
    return remainder(a, 2.0 * M_PI);
}

/* The GB offset that gives a steady turn of radius R at rolling rate omega (closed form). */
static double offset_for_radius(const Sim *sim, double R, double omega)
{
    double lo = 1e-4, hi = sim->robot.ht_a;
    bool drilling = sim->robot.zeta_d > 0.0 || sim->robot.mu_drill > 0.0; /* the shell cannot spin: k = 0 */
    TurnClosedForm c = turn_closed_form_robot(&sim->robot, hi, omega, drilling);
    if (fabs(c.rho) >= R)
        return hi;
    for (int i = 0; i < 60; i++) {
        double mid = 0.5 * (lo + hi);
        c = turn_closed_form_robot(&sim->robot, mid, omega, drilling);
        if (fabs(c.rho) > R)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* The heading loop: a dam at d = Kp e + Ki int e - Kd gyro on the GB, every TG_CTL_DT. */
static void heading_loop(Sim *sim, TgRun *r, double err, double gyro)
{
    const double kp = TG_KP, ki = TG_KI, kd = TG_KD, dmax = TG_DMAX;
    if (r->t_ctl >= 0.0 && sim->t - r->t_ctl < TG_CTL_DT - 1e-9)
        return;
    double h = r->t_ctl >= 0.0 ? sim->t - r->t_ctl : 0.0;
    r->t_ctl = sim->t;
    double u = kp * err + ki * r->integ - kd * gyro;
    if (fabs(u) < dmax || u * err < 0.0) /* anti-windup: integrate only while not saturated */
        r->integ += err * h;
    u = kp * err + ki * r->integ - kd * gyro;
    double d = fmax(-dmax, fmin(dmax, u));
    d = TG_DAM_GRID * round(d / TG_DAM_GRID);
    r->offset = d;
    core_to(sim, r, d);
}

/* ---- angular locomotion ------------------------------------------------------------------ */

/* A move's size (deg, the shell's turn once at rest again) against the HT ports' pressure (kPa,
 * on the core's cross-section), measured with `gait angular D push P` on the default robot in `model tubes`
 * (docs/gaits.md, "Angular locomotion"); the size falls as the push grows. */
static const double ang_push[] = {ANG_TABLE_PUSH};
static const double ang_size[] = {ANG_TABLE_SIZE};
#define ANG_N NS(ang_push)

static double ang_size_of(double push)
{
    if (push <= ang_push[0])
        return ang_size[0];
    for (int i = 1; i < ANG_N; i++)
        if (push <= ang_push[i]) {
            double f = (push - ang_push[i - 1]) / (ang_push[i] - ang_push[i - 1]);
            return ang_size[i - 1] + f * (ang_size[i] - ang_size[i - 1]);
        }
    return ang_size[ANG_N - 1];
}

/* One tick of a leg: push the core along `path` (sense +1 or -1 in its coordinate) towards
 * `target`, at up to `push` N/kg, braking on the core sensor so that it arrives at a walking
 * pace.  While the core still sits at the junction on the other path it is pressed into the
 * junction (sense `press` in that path's coordinate) so that the gate turns it.  Returns true
 * once the stop at the target holds it. */
static bool ang_leg(Sim *sim, TgRun *r, const SensorView *sv, TurnPath path, double target, double sense,
                    double press, double push, double ts)
{
    const double L = turn_ht_length(&sim->robot), dt = sim->cfg.dt;
    /* the HT's core sensor: the path the turner core is on and its coordinate there (MM arc
     * length or GB y, m) */
    TurnPath on = sv->ht_path;
    double s = sv->ht_s;
    double ds = isfinite(r->leg_s) ? remainder(s - r->leg_s, L) : 0.0;
    r->leg_s = s;
    double v = sense * ds / dt, rem = 1.0; /* not on the path yet: full push */
    if (on == path) {
        rem = sense * (target - s);
        if (path == TURN_PATH_MM)
            rem = fmod(fmod(rem, L) + L, L);
    }
    double vwant = sqrt(2.0 * TG_ANG_BRAKE * push * fmax(rem, 0.0)) + TG_ANG_V_END;
    double gain = fmin(push / TG_ANG_V_BAND, 0.5 / dt); /* full push 5 cm/s off the profile */
    double acc = fmax(-push, fmin(push, gain * (vwant - v)));
    char err[160];
    double force = on == path ? sense * acc : press * push;
    sim_turner(sim, TURNER_PUSH, path, force * sim->robot.mt, target, err, sizeof err);
    return ts > 0.01 && on == path && sv->ht_stopped; /* the dam's (or GB end's) contact switch */
}

/* What the moves so far say of a move at kpa on this half: its measured size over the tabled one,
 * interpolated in log(pressure) between the nearest moves below and above (the other half's
 * moves if this one has none yet), 1 before any move. */
static double ang_ratio(const TgRun *r, int half, double kpa)
{
    int any = 0;
    for (int i = 0; i < r->nseen; i++)
        any |= r->seen[i].half == half;
    int lo = -1, hi = -1;
    for (int i = 0; i < r->nseen; i++) {
        if (any && r->seen[i].half != half)
            continue;
        double p = r->seen[i].kpa;
        if (p <= kpa && (lo < 0 || p > r->seen[lo].kpa))
            lo = i;
        if (p >= kpa && (hi < 0 || p < r->seen[hi].kpa))
            hi = i;
    }
    if (lo < 0 && hi < 0)
        return 1.0;
    if (lo < 0 || hi < 0 || r->seen[hi].kpa == r->seen[lo].kpa)
        return r->seen[lo < 0 ? hi : lo].ratio;
    double f = log(kpa / r->seen[lo].kpa) / log(r->seen[hi].kpa / r->seen[lo].kpa);
    return r->seen[lo].ratio + f * (r->seen[hi].ratio - r->seen[lo].ratio);
}

/* The size the gait expects of a move at kpa on this half, deg. */
static double ang_expect(const TgRun *r, int half, double kpa)
{
    return ang_size_of(kpa) * ang_ratio(r, half, kpa);
}

/* The pressure for a move of `size` deg on this half (the expected size falls with the pressure). */
static double ang_kpa_for(const TgRun *r, int half, double size)
{
    double lo = ang_push[0], hi = ang_push[ANG_N - 1];
    if (size >= ang_expect(r, half, lo))
        return lo;
    if (size <= ang_expect(r, half, hi))
        return hi;
    for (int i = 0; i < 50; i++) {
        double mid = sqrt(lo * hi);
        if (ang_expect(r, half, mid) > size)
            lo = mid;
        else
            hi = mid;
    }
    return sqrt(lo * hi);
}

/* The next move for e deg still to go, the halves taking turns from pref: its signed size (deg) and
 * half (0 front, 1 back), from what the moves so far taught.  Returns a word on why, for the plan. */
static const char *ang_choose(const TgRun *r, double e, int pref, double *size_out, int *half_out)
{
    bool fixed = r->kpa_fixed > 0.0;
    int half = pref;
    double lo[2], hi[2]; /* what a move can do on each half */
    for (int h = 0; h < 2; h++)
        lo[h] = ang_expect(r, h, ang_push[ANG_N - 1]), hi[h] = ang_expect(r, h, ang_push[0]);
    double E = fabs(e), size = NAN; /* this move's, signed */
    const char *why = "one move does it";
    if (fixed)
        size = copysign(ang_expect(r, pref, r->kpa_fixed), e), why = "the push is fixed";
    for (int i = 0; i < 2 && isnan(size); i++) { /* one move does it */
        int h = pref ^ i;
        if (E >= lo[h] && E <= hi[h])
            size = copysign(E, e), half = h;
    }
    if (isnan(size) && E > fmax(hi[0], hi[1])) { /* several moves: even ones, else the largest */
        double n = ceil(E / hi[pref]), each = E / n;
        size = copysign(each >= lo[pref] ? each : hi[pref], e);
        why = "more than one move can do";
    }
    for (int i = 0; i < 4 && isnan(size) && E < fmin(lo[0], lo[1]); i++) {
        /* less than any move: one back by A on half h1, then one forward by E + A on h2 */
        int h1 = i < 2 ? pref ^ i : pref ^ (i - 2), h2 = i < 2 ? h1 ^ 1 : h1;
        double a0 = fmax(lo[h1], lo[h2] - E), a1 = fmin(hi[h1], hi[h2] - E);
        if (a0 <= a1)
            size = -copysign(0.5 * (a0 + a1), e), half = h1, why = "less than any one move: a move back first";
    }
    if (isnan(size))
        size = copysign(lo[pref], e), why = "the smallest move, past the aim"; /* then back and forward */
    *size_out = size;
    *half_out = half;
    return why;
}

/* The moves the planner expects to make for e deg from half pref on, as text (the plan `gait angular`
 * shows before its first move: each one is planned anew at rest from what the IMU measured). */
static void ang_preview(const TgRun *r, double e, int pref, double tol, char *buf, size_t bufsz)
{
    static const char *const half_name[] = {"front", "back"};
    char moves[400] = "";
    size_t n = 0;
    int k = 0;
    const char *first_why = "";
    double e0 = e;
    while (fabs(e) > tol && k < TG_ANG_MOVES && n < sizeof moves) {
        double size;
        int half;
        const char *why = ang_choose(r, e, pref, &size, &half);
        if (k == 0)
            first_why = why;
        double kpa = r->kpa_fixed > 0.0 ? r->kpa_fixed : ang_kpa_for(r, half, fabs(size));
        n += (size_t)snprintf(moves + n, sizeof moves - n, "%s%+.1f deg on the %s half (%.0f kPa)", k ? ", then " : "",
                              size, half_name[half], kpa);
        e -= size;
        pref = half ^ 1;
        k++;
    }
    double lo = fmin(ang_expect(r, 0, ang_push[ANG_N - 1]), ang_expect(r, 1, ang_push[ANG_N - 1]));
    double hi = fmax(ang_expect(r, 0, ang_push[0]), ang_expect(r, 1, ang_push[0]));
    if (k == 0)
        snprintf(buf, bufsz, "gait angular %g: plan: no move (within %.2g deg of it already)", e, tol);
    else
        snprintf(buf, bufsz, "gait angular %g: plan: %d move%s (%s; a move turns %.1f-%.1f deg): %s", e0, k,
                 k == 1 ? "" : "s", first_why, lo, hi, moves);
}

/* At rest: the next move, or done.  Sizes in deg, + the shell's turn to the left. */
static void angular_plan(Sim *sim, TgRun *r)
{
    double changed = (r->psi - r->psi0) * 180.0 / M_PI, target = r->target * 180.0 / M_PI, e = target - changed;
    if (r->moves > 0) { /* what the last move taught */
        if (r->nseen == TG_ANG_MEM)
            memmove(r->seen, r->seen + 1, sizeof r->seen[0] * (TG_ANG_MEM - 1)), r->nseen--;
        double measured = (r->psi - r->mv_psi0) * 180.0 / M_PI * r->mv_sense;
        r->seen[r->nseen].kpa = r->mv_kpa;
        r->seen[r->nseen].ratio = measured / ang_size_of(r->mv_kpa);
        r->seen[r->nseen].half = r->mv_half;
        r->nseen++;
    }
    bool fixed = r->kpa_fixed > 0.0;
    int pref = r->mv_half ^ 1, half; /* the halves take turns where they can */
    double tol = fixed ? 0.5 * ang_expect(r, pref, r->kpa_fixed) : TG_ANG_TOL;
    if (fabs(e) <= tol || r->moves >= TG_ANG_MOVES) {
        r->done = fabs(e) <= tol;
        snprintf(r->last, sizeof r->last, "gait angular: %d move%s, heading change %.2f deg (IMU) of %.2f asked%s",
                 r->moves, r->moves == 1 ? "" : "s", changed, target, r->done ? "" : "; gave up");
        r->def = NULL;
        fwd_release(sim, r);
        return;
    }
    double size;
    ang_choose(r, e, pref, &size, &half);
    r->mv_kpa = fixed ? r->kpa_fixed : ang_kpa_for(r, half, fabs(size));
    r->mv_half = half;
    r->mv_sense = size > 0.0 ? 1 : -1;
    /* the core sweeps round the vertical against the shell's turn: clockwise (seen from above)
     * for a left turn; the front half clockwise runs from the left end to the right one */
    r->mv_start = r->mv_sense * (r->mv_half == 0 ? 1 : -1);
    r->mv_psi0 = r->psi;
    r->leg_s = NAN;
    enter(sim, r, 1);
}

static void angular_tick(Sim *sim, TgRun *r, const SensorView *v, double ts)
{
    const double a = sim->robot.ht_a, L = turn_ht_length(&sim->robot);
    double start = (double)r->mv_start;
    double push = r->mv_kpa * 1e3 * ang_port_area(&sim->robot) / sim->robot.mt; /* N/kg */
    switch (r->step) {
    case 0: {
        bool rest = gyro_norm(v) < TG_ANG_REST && fabs(v->yaw_rate) < 0.5 * TG_ANG_REST;
        if (!rest)
            r->t_ok = -1.0;
        else if (r->t_ok < 0.0)
            r->t_ok = sim->t;
        if ((rest && sim->t - r->t_ok >= TG_ANG_REST_T - 1e-9) || ts >= 30.0)
            angular_plan(sim, r);
        break;
    }
    case 1:
        if (ang_leg(sim, r, v, TURN_PATH_GB, start * a, start, start, push, ts)) {
            r->leg_s = NAN;
            enter(sim, r, 2);
        }
        break;
    case 2:
        if (ang_leg(sim, r, v, TURN_PATH_MM, -start * 0.25 * L, -(double)r->mv_sense, start, push, ts)) {
            r->leg_s = NAN;
            enter(sim, r, 3);
        }
        break;
    case 3:
        if (ang_leg(sim, r, v, TURN_PATH_GB, 0.0, start, -(double)r->mv_sense, push, ts)) {
            char err[160];
            sim_turner(sim, TURNER_HOLD, TURN_PATH_GB, 0.0, NAN, err, sizeof err); /* the dam holds it at C */
            r->core_y = 0.0;
            r->moves++;
            enter(sim, r, 0);
        }
        break;
    }
}

void gait_turn_tick(GaitTurnRun *r, const GaitRun *fwd, Sim *sim)
{
    /* the IMU heading: the gyro integrated; a reset (time going back) zeroes it */
    SensorView v;
    bool tubes = sim_sensor_view(sim, &v);
    double gyro = v.yaw_rate;
    if (!r->have_gyro || sim->t < r->t_last - 1e-12) {
        r->psi = 0.0;
        r->have_gyro = true;
        if (r->def && sim->t < r->t_last - 1e-12) {
            snprintf(r->last, sizeof r->last, "gait %s: stopped (reset)", r->def->name);
            r->def = NULL;
            r->hold_ports = 0; /* the reset closed the ports */
        }
    } else {
        r->psi += 0.5 * (gyro + r->gyro_prev) * (sim->t - r->t_last);
    }
    r->gyro_prev = gyro;
    r->t_last = sim->t;
    if (!r->def)
        return;
    if (!sim->cfg.turning || !tubes) {
        snprintf(r->last, sizeof r->last, "gait %s: stopped (needs model tubes and the 3D model)", r->def->name);
        r->def = NULL;
        gait_turn_release(r, sim); /* (no ports to close on another model) */
        return;
    }
    double ts = sim->t - r->t_enter, a = sim->robot.ht_a;
    TgKind k = r->def->kind;
    if ((k == TG_TURN_L || k == TG_TURN_R || k == TG_HEADING) && !forward_runs(fwd, sim)) {
        snprintf(r->last, sizeof r->last, "gait %s: stopped (the forward gait ended)", r->def->name);
        r->def = NULL;
        return;
    }
    switch (k) {
    case TG_TURN_L:
    case TG_TURN_R: {
        double side = k == TG_TURN_L ? 1.0 : -1.0;
        if (r->step == 0) {
            core_to(sim, r, 0.0);
            if (fabs(v.rate) > 1.0)
                enter(sim, r, 1);
        } else if (r->radius == 0.0 || r->t_ctl < 0.0 || sim->t - r->t_ctl >= TG_CTL_DT - 1e-9) {
            /* radius R: the closed form's offset for R at the IMU's rolling rate, times a
             * correction the measured curvature (gyro yaw rate / speed, low-passed over the
             * forward gait's ripple) integrates; a dam every 2 mm */
            double h = r->t_ctl >= 0.0 ? sim->t - r->t_ctl : 0.0;
            r->t_ctl = sim->t;
            double d = a;
            if (r->radius > 0.0) {
                double speed = floor_speed(sim, &v), kappa = speed > 0.05 ? fabs(v.yaw_rate) / speed : 0.0;
                double f = h / (TG_RADIUS_FILTER + h);
                r->kappa = r->step == 2 ? r->kappa + f * (kappa - r->kappa) : kappa;
                if (r->step == 2 && r->t_ok >= 0.0 && sim->t - r->t_ok > TG_RADIUS_FILTER)
                    r->integ = fmax(-0.8, fmin(3.0, r->integ + TG_RADIUS_KI * h * (1.0 - r->kappa * r->radius)));
                if (r->step == 2 && r->t_ok < 0.0)
                    r->t_ok = sim->t; /* the loop waits one filter time after the core got there */
                d = TG_DAM_GRID * round(offset_for_radius(sim, r->radius, fabs(v.rate)) * (1.0 + r->integ) / TG_DAM_GRID);
                if (d >= a && r->step == 2 && !r->done) { /* said once a turn */
                    r->done = true;
                    snprintf(r->last, sizeof r->last, "gait %s radius %g: tighter than the axle end turns at %.2f m/s",
                             r->def->name, r->radius, floor_speed(sim, &v));
                }
                d = fmin(d, a);
            }
            r->offset = side * d;
            core_to(sim, r, side * d);
            if (r->step == 1 && v.ht_stopped)
                enter(sim, r, 2);
        }
        break;
    }
    case TG_HEADING: {
        double err = wrap(r->target - r->psi);
        if (r->step == 0) {
            if (fabs(v.rate) > 1.0)
                enter(sim, r, 1);
            break;
        }
        heading_loop(sim, r, err, v.yaw_rate);
        bool ok = fabs(err) < 1.0 * M_PI / 180.0;
        if (!ok)
            r->t_ok = -1.0;
        else if (r->t_ok < 0.0)
            r->t_ok = sim->t;
        if (r->step == 1 && ok && sim->t - r->t_ok >= 2.0 - 1e-9) {
            r->done = true;
            snprintf(r->last, sizeof r->last, "gait heading: on course %.2f deg (IMU), error %.2f deg",
                     r->psi * 180.0 / M_PI, err * 180.0 / M_PI);
            enter(sim, r, 2);
        } else if (r->step == 2 && fabs(err) > 3.0 * M_PI / 180.0) {
            enter(sim, r, 1);
        }
        break;
    }
    case TG_ANGULAR:
        angular_tick(sim, r, &v, ts);
        break;
    case TG_SLIDE_L:
    case TG_SLIDE_R: {
        double side = k == TG_SLIDE_L ? 1.0 : -1.0;
        if (r->step == 0) {
            if (fabs(v.rate) < 0.05 && fabs(v.yaw_rate) < 0.02)
                enter(sim, r, 1);
        } else if (r->step == 1) {
            r->offset = side * a;
            core_to(sim, r, side * a);
            if (v.ht_stopped)
                enter(sim, r, 2);
        }
        break;
    }
    }
}

void gait_turn_status(const GaitTurnRun *r, GaitTurnStatus *st)
{
    memset(st, 0, sizeof *st);
    st->last = "";
    if (!r)
        return;
    st->heading_imu = r->psi;
    st->last = r->last;
    st->done = r->done;
    st->moves = r->moves;
    st->target = r->target;
    st->offset = r->offset;
    if (!r->def)
        return;
    st->name = r->def->name;
    st->index = (int)(r->def - tg_defs) + 1;
    st->step_index = r->step;
    st->step = r->def->steps[r->step].name;
}

bool gait_turn_describe(const GaitTurnRun *r, char *buf, size_t bufsz)
{
    GaitTurnStatus st;
    gait_turn_status(r, &st);
    if (!st.name && !st.last[0])
        return false;
    if (!st.name)
        snprintf(buf, bufsz, "no turning gait runs; last: %s", st.last);
    else
        snprintf(buf, bufsz, "gait %s: %s; IMU heading %.2f deg, turner offset %.3f m%s%s", st.name, st.step,
                 st.heading_imu * 180.0 / M_PI, st.offset, st.last[0] ? "; last: " : "", st.last);
    return true;
}

int gait_turn_explain(const char *name, char *buf, size_t bufsz, char *err, size_t errsz)
{
    const TgDef *d = tg_find(name);
    if (!d) {
        snprintf(err, errsz, "gait explain: unknown gait '%s'", name);
        return -1;
    }
    size_t n = (size_t)snprintf(buf, bufsz, "gait %s: %s\n%s\nSteps (closed loop: the exits read only the IMU, "
                                            "the HT's dams and sensors):\n", d->name, d->help, d->algorithm);
    for (int i = 0; i < d->nsteps && n < bufsz; i++)
        n += (size_t)snprintf(buf + n, bufsz - n, "  %d. %s\n       %s\n", i + 1, d->steps[i].name, d->steps[i].does);
    return 0;
}

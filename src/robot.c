#include "robot.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define OFF(f) offsetof(Robot, f)
#define FLAG(f) ((int)offsetof(Robot, f) + 1)

const RobotParam robot_params[] = {
    {"R", "m", 0.05, 5.0, OFF(R), 0, "shell radius"},
    {"Ms", "kg", 0.01, 1000.0, OFF(Ms), 0, "shell mass"},
    {"Is", "kg m^2", 1e-6, 1e4, OFF(Is), FLAG(Is_set), "shell inertia (default (2/3) Ms R^2)"},
    {"mc", "kg", 0.001, 1000.0, OFF(mc), 0, "forwarder (vertical) core mass"},
    {"r", "m", 0.01, 5.0, OFF(r), 0, "forwarder tube centre-line radius (< R - rc)"},
    {"rc", "m", 0.001, 0.5, OFF(rc), 0, "core ball radius"},
    {"Ic", "kg m^2", 0.0, 1e4, OFF(Ic), FLAG(Ic_set), "core inertia (default (2/5) mc r^2, eq 4.2)"},
    {"mt", "kg", 0.001, 1000.0, OFF(mt), FLAG(mt_set), "turner (horizontal) core mass (default 1.05 mc)"},
    {"zeta", "N m s/rad", 0.0, 100.0, OFF(zeta), 0, "viscous friction"},
    {"g", "m/s^2", 0.0, 100.0, OFF(g), 0, "gravity"},
    {"ht_a", "m", 0.001, 5.0, OFF(ht_a), FLAG(ht_a_set), "turner tube semi-axis along the axle (default r)"},
    {"ht_b", "m", 0.001, 5.0, OFF(ht_b), FLAG(ht_b_set), "turner tube semi-axis across (default 0.26/0.317 r)"},
    {"zeta_d", "N m s/rad", 0.0, 100.0, OFF(zeta_d), 0, "viscous drilling friction at the contact (default 0)"},
    {"mu_drill", "m", 0.0, 1.0, OFF(mu_drill), 0,
     "Coulomb drilling friction: torque limit / weight (default 9.4e-4 = (3 pi/16) mu a, mu 0.4, a 4 mm)"},
    {"mu_floor", "", 0.0, 10.0, OFF(mu_floor), 0,
     "floor friction coefficient: the analytic model warns when rolling needs more (default 0.4)"},
    {"floor_k", "N/m", 0.0, 1e9, OFF(floor_k), 0, "model arm: compliant floor stiffness (default 0: a rigid floor)"},
    {"floor_c", "N s/m", 0.0, 1e7, OFF(floor_c), 0, "model arm: compliant floor damping (default 0)"},
    {"clearance", "m", 0.0005, 0.01, OFF(clearance), 0, "tube model: gap between core and wall (default 2 mm)"},
    {"p_supply", "Pa", 0.0, 1e6, OFF(p_supply), 0, "tube model: injection gauge pressure (default 6 kPa)"},
    {"p_suction", "Pa", 0.0, 1e5, OFF(p_suction), 0, "tube model: suction below atmospheric (default 6 kPa)"},
    {"t_rise", "s", 0.001, 10.0, OFF(t_rise), 0, "tube model: port pressure time constant (default 30 ms)"},
    {"tank_V", "m^3", 1e-5, 1.0, OFF(tank_V), 0, "tube model: air tank volume (default 2 L)"},
    {"crr", "", 0.0, 0.5, OFF(crr), 0, "tube model: rolling resistance, torque crr N R (default 0)"},
    {"imu_noise", "", 0.0, 1.0, OFF(imu_noise), 0, "tube model: IMU noise std (rad, rad/s, x9.8 m/s^2)"},
    {"mu_core", "", 0.0, 2.0, OFF(mu_core), 0, "tube model: core-wall Coulomb friction, liner included (default 0.3)"},
    {"liner_damping", "", 0.0, 1.0, OFF(liner_damping), 0, "tube model: damping ratio of the outer wall's liner (default 0.3)"},
    {NULL, NULL, 0, 0, 0, 0, NULL},
};

void robot_update_derived(Robot *robot)
{
    if (!robot->Is_set)
        robot->Is = 2.0 / 3.0 * robot->Ms * robot->R * robot->R;
    if (!robot->Ic_set)
        robot->Ic = 2.0 / 5.0 * robot->mc * robot->r * robot->r;
    if (!robot->mt_set)
        robot->mt = 1.05 * robot->mc;
    if (!robot->ht_a_set)
        robot->ht_a = robot->r;
    if (!robot->ht_b_set)
        robot->ht_b = 0.26 / 0.317 * robot->r;
}

Robot robot_default(void)
{
    Robot robot = {
        .R = 0.36, .Ms = 3.0, .mc = 1.0, .r = 0.317, .rc = 0.0215, .zeta = 0.8, .g = 9.8,
        .mu_drill = 9.4e-4, .mu_floor = 0.4, .clearance = 0.002, .p_supply = 6000.0, .p_suction = 6000.0, .t_rise = 0.03, .tank_V = 2e-3,
        .mu_core = 0.3, .liner_damping = 0.3,
    };
    robot_update_derived(&robot);
    return robot;
}

/* Ch. 4.2.1: a 15 kg tungsten core of radius 2.85 cm, mc = Ms/3, Nylon shell. */
static void preset_adams(Robot *robot)
{
    robot->Ms = 45.0;
    robot->mc = 15.0;
    robot->rc = 0.0285;
}

const RobotPreset robot_presets[] = {
    {"simulink", "the thesis's Simulink model (Table 4.1), the default", NULL},
    {"adams", "the thesis's Adams model (Ch. 4.2.1): Ms 45 kg, mc 15 kg, rc 2.85 cm", preset_adams},
    {NULL, NULL, NULL},
};

int robot_preset(const char *name, Robot *out, char *err, size_t errsz)
{
    for (const RobotPreset *p = robot_presets; p->name; p++) {
        if (strcmp(p->name, name) != 0)
            continue;
        Robot robot = robot_default();
        if (p->apply)
            p->apply(&robot);
        robot_update_derived(&robot);
        *out = robot;
        return 0;
    }
    size_t len = (size_t)snprintf(err, errsz, "unknown preset '%s' (presets:", name);
    for (const RobotPreset *p = robot_presets; p->name && len < errsz; p++)
        len += (size_t)snprintf(err + len, errsz - len, "%s %s", p == robot_presets ? "" : ",", p->name);
    if (len < errsz)
        snprintf(err + len, errsz - len, ")");
    return -1;
}

const RobotParam *robot_param_find(const char *name)
{
    for (const RobotParam *p = robot_params; p->name; p++)
        if (strcmp(p->name, name) == 0)
            return p;
    return NULL;
}

double robot_get(const Robot *robot, const RobotParam *p)
{
    double v;
    memcpy(&v, (const char *)robot + p->offset, sizeof v);
    return v;
}

int robot_check(const Robot *robot, char *err, size_t errsz)
{
    if (robot->r + robot->rc >= robot->R) {
        snprintf(err, errsz, "the tube does not fit in the shell: r + rc = %g m must be below R = %g m",
                 robot->r + robot->rc, robot->R);
        return -1;
    }
    if (robot->ht_a + robot->rc >= robot->R || robot->ht_b + robot->rc >= robot->R) {
        snprintf(err, errsz, "the turner tube does not fit in the shell: max(ht_a, ht_b) + rc = %g m must be below R = %g m",
                 fmax(robot->ht_a, robot->ht_b) + robot->rc, robot->R);
        return -1;
    }
    if (fabs(robot->r - robot->ht_b) < robot->rc) {
        snprintf(err, errsz, "the turner tube crosses the forwarder tube: |r - ht_b| = %g m must be at least rc = %g m",
                 fabs(robot->r - robot->ht_b), robot->rc);
        return -1;
    }
    if (robot->rc >= robot->r) {
        snprintf(err, errsz, "core radius rc = %g m must be below the tube radius r = %g m", robot->rc,
                 robot->r);
        return -1;
    }
    return 0;
}

int robot_set(Robot *robot, const char *name, double value, char *err, size_t errsz)
{
    const RobotParam *p = robot_param_find(name);
    if (!p) {
        snprintf(err, errsz, "unknown parameter '%s'", name);
        return -1;
    }
    if (!isfinite(value) || value < p->min || value > p->max) {
        snprintf(err, errsz, "%s = %g is outside its range [%g, %g] %s", p->name, value, p->min, p->max,
                 p->unit);
        return -1;
    }
    Robot next = *robot;
    memcpy((char *)&next + p->offset, &value, sizeof value);
    if (p->set_flag) {
        bool yes = true;
        memcpy((char *)&next + (p->set_flag - 1), &yes, sizeof yes);
    }
    robot_update_derived(&next);
    *robot = next;
    return 0;
}

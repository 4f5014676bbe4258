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
    {NULL, NULL, 0, 0, 0, 0, NULL},
};

const char *const robot_preset_names[] = {"simulink", "adams", NULL};

void robot_update_derived(Robot *robot)
{
    if (!robot->Is_set)
        robot->Is = 2.0 / 3.0 * robot->Ms * robot->R * robot->R;
    if (!robot->Ic_set)
        robot->Ic = 2.0 / 5.0 * robot->mc * robot->r * robot->r;
    if (!robot->mt_set)
        robot->mt = 1.05 * robot->mc;
}

Robot robot_default(void)
{
    Robot robot = {
        .R = 0.36, .Ms = 3.0, .mc = 1.0, .r = 0.317, .rc = 0.0215, .zeta = 0.8, .g = 9.8,
    };
    robot_update_derived(&robot);
    return robot;
}

int robot_preset(const char *name, Robot *out, char *err, size_t errsz)
{
    Robot robot = robot_default();
    if (strcmp(name, "simulink") == 0) {
        /* Table 4.1 as it is. */
    } else if (strcmp(name, "adams") == 0) {
        /* Ch. 4.2.1: a 15 kg tungsten core of radius 2.85 cm, mc = Ms/3, Nylon shell. */
        robot.Ms = 45.0;
        robot.mc = 15.0;
        robot.rc = 0.0285;
    } else {
        snprintf(err, errsz, "unknown preset '%s' (presets: simulink, adams)", name);
        return -1;
    }
    robot_update_derived(&robot);
    *out = robot;
    return 0;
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
    if (robot_check(&next, err, errsz) != 0)
        return -1;
    *robot = next;
    return 0;
}

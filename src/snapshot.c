#include "snapshot.h"

#include <stdbool.h>
#include <string.h>

#include "robot.h"

void snapshot_setup(const Sim *sim, FILE *fp)
{
    Robot def = robot_default();
    /* shrink the tube before the shell, grow the shell before the tube: every step stays valid */
    bool shrink = sim->robot.R < def.R;
    static const char *const order_grow[] = {"R", "Ms", "mc", "r", "rc", "Is", "Ic", "mt", "zeta", "g", NULL};
    static const char *const order_shrink[] = {"r", "rc", "R", "Ms", "mc", "Is", "Ic", "mt", "zeta", "g", NULL};
    const char *const *order = shrink ? order_shrink : order_grow;
    for (int i = 0; order[i]; i++) {
        const RobotParam *p = robot_param_find(order[i]);
        if (!p)
            continue;
        double v = robot_get(&sim->robot, p), d = robot_get(&def, p);
        bool explicit_set = p->set_flag && *(const bool *)((const char *)&sim->robot + (p->set_flag - 1));
        if (p->set_flag ? explicit_set : v != d)
            fprintf(fp, "set %s %.17g\n", p->name, v);
    }
    /* the other robot parameters */
    for (const RobotParam *p = robot_params; p->name; p++) {
        bool listed = false;
        for (int i = 0; order[i]; i++)
            listed |= strcmp(order[i], p->name) == 0;
        if (!listed && robot_get(&sim->robot, p) != robot_get(&def, p))
            fprintf(fp, "set %s %.17g\n", p->name, robot_get(&sim->robot, p));
    }
    /* every setting, as `set` reads it back */
    for (const SimSetting *s = sim_settings; s->name; s++) {
        char now_v[64];
        sim_setting_format(&sim->cfg, s, now_v, sizeof now_v);
        fprintf(fp, "set %s %s\n", s->name, now_v);
    }
    if (strcmp(sim->model->name, SIM_DEFAULT_MODEL) != 0)
        fprintf(fp, "model %s\n", sim->model->name);
}

void snapshot_state(const Sim *sim, FILE *fp)
{
    static const char *const st[] = {"theta", "theta_dot", "gamma", "gamma_dot"};
    for (int i = 0; i < PL_N; i++)
        if (sim->q[i] != 0.0)
            fprintf(fp, "state %s %.17g\n", st[i], sim->q[i]);
    char turner[160]; /* after the state: a held core is placed on the shell as it now stands */
    if (sim_turner_command(sim, turner, sizeof turner))
        fprintf(fp, "%s\n", turner);
    const Drive *d = &sim->drive;
    if (d->kind == DRIVE_CONST && d->value != 0.0)
        fprintf(fp, "torque %.17g\n", d->value);
    else if (d->kind == DRIVE_PULSE && sim->t < d->t_off)
        fprintf(fp, "torque %.17g for %.17g\n", d->value, d->t_off - sim->t);
    else if (d->kind == DRIVE_STEPS)
        fprintf(fp, "# (a torque step sum was running: not reproduced)\n");
}

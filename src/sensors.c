#include "sensors.h"

#include <math.h>
#include <string.h>

void sensors_init(Sensors *s, uint64_t seed)
{
    memset(s, 0, sizeof *s);
    s->rng = seed ? seed : 1;
    s->grav[1] = -1.0;
}

static uint64_t next_u64(uint64_t *x)
{
    *x ^= *x >> 12;
    *x ^= *x << 25;
    *x ^= *x >> 27;
    return *x * 0x2545F4914F6CDD1DULL;
}

static double next_unit(uint64_t *x) /* in (0, 1) */
{
    return ((double)(next_u64(x) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double sensors_gauss(uint64_t *state)
{
    double u = next_unit(state), v = next_unit(state);
    return sqrt(-2.0 * log(u)) * cos(2.0 * M_PI * v);
}

/* Path distance from the core to a junction node, m (INFINITY unless on an edge meeting it). */
static double to_junction(const TnGeom *g, const TnPos *p, int j)
{
    double best = INFINITY;
    for (int end = 0; end < 2; end++)
        if (tn_edge_node(p->edge, end) == j)
            best = fmin(best, end ? tn_edge_length(g, p->edge) - p->s : p->s);
    return best;
}

void sensors_update_rings(Sensors *s, const TnGeom *g, const TnPos *pos)
{
    for (int i = 0; i < TN_NJ; i++) {
        s->junction[i] = to_junction(g, pos, i) <= SENSOR_HALF_WIDTH;
        s->port[i] = pos->edge == i && fabs(pos->s - tn_port_s(g)) <= SENSOR_HALF_WIDTH;
    }
}

void sensors_update_imu(Sensors *s, double dt, double theta, double theta_dot, double shell_angle,
                        const double v[2], double g, double noise)
{
    double a[2] = {0.0, 0.0};
    if (s->have_prev && dt > 0.0) {
        a[0] = (v[0] - s->v_prev[0]) / dt;
        a[1] = (v[1] - s->v_prev[1]) / dt;
    }
    s->v_prev[0] = v[0];
    s->v_prev[1] = v[1];
    s->have_prev = true;
    /* specific force a - g with g = (0, -g), turned into the shell frame */
    double fx = a[0], fy = a[1] + g, c = cos(shell_angle), sn = sin(shell_angle);
    s->acc[0] = c * fx + sn * fy;
    s->acc[1] = -sn * fx + c * fy;
    s->grav[0] = -sn;
    s->grav[1] = -c;
    s->att = theta;
    s->rate = theta_dot;
    if (noise > 0.0) {
        s->att += noise * sensors_gauss(&s->rng);
        s->rate += noise * sensors_gauss(&s->rng);
        s->acc[0] += noise * 9.8 * sensors_gauss(&s->rng);
        s->acc[1] += noise * 9.8 * sensors_gauss(&s->rng);
    }
}

void sensors_view(SensorView *v, const Sensors *s, const TurnModel *turn, const Robot *rb, bool on, bool two_way)
{
    memset(v, 0, sizeof *v);
    if (s) {
        for (int j = 0; j < SENSOR_NJ; j++) {
            v->junction[j] = s->junction[j];
            v->port[j] = s->port[j];
        }
        v->att = s->att;
        v->rate = s->rate;
        v->acc[0] = s->acc[0];
        v->acc[1] = s->acc[1];
        v->grav[0] = s->grav[0];
        v->grav[1] = s->grav[1];
    }
    if (!on)
        return;
    TurnOutputs o;
    turn_outputs(turn, rb, &o);
    v->yaw_rate = o.yaw_rate;
    for (int k = 0; k < 3; k++)
        v->gyro[k] = turn->x[TS_WX + k];
    v->ht_path = (TurnPath)o.ht_path;
    v->ht_s = o.ht_s;
    v->ht_stopped = turn->caught;
    turn_gravity_body(turn, v->grav3);
    v->grav3_carries_core = two_way;
}

double sensors_down(const SensorView *v)
{
    if (v->grav3_carries_core && (v->grav3[0] != 0.0 || v->grav3[2] != 0.0))
        return atan2(v->grav3[2], v->grav3[0]);
    return atan2(v->grav[1], v->grav[0]);
}

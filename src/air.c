#include "air.h"

#include <math.h>
#include <string.h>

#define LOOKAHEAD_W 2.0 /* pursuit distance in channel half-widths */

AirParams air_params(double p_supply, double p_suction, double t_rise, double tank_V, const TnGeom *g)
{
    double bore = M_PI * g->rc * g->rc;
    return (AirParams){.p_supply = p_supply,
                       .p_suction = p_suction,
                       .t_rise = t_rise,
                       .tank_V = tank_V,
                       .bore = bore,
                       .line_V = bore * tn_edge_length(g, 0)};
}

void air_reset(AirState *st, const AirParams *ap)
{
    memset(st, 0, sizeof *st);
    for (int i = 0; i < TN_NJ; i++)
        st->mode[i] = TN_PORT_O;
    st->p_tank = ap->p_supply;
}

double air_target(const AirState *st, const AirParams *ap, int port)
{
    switch (st->mode[port]) {
    case TN_PORT_I:
        return ap->p_supply;
    case TN_PORT_S:
        return -ap->p_suction;
    case TN_PORT_T:
        return st->p_tank;
    default:
        return 0.0;
    }
}

void air_step(AirState *st, const AirParams *ap, double dt)
{
    double k = -expm1(-dt / ap->t_rise);
    double drawn = 0.0; /* Pa of line pressure the T ports gained from the tank */
    for (int i = 0; i < TN_NJ; i++) {
        double dp = (air_target(st, ap, i) - st->p[i]) * k;
        st->p[i] += dp;
        if (st->mode[i] == TN_PORT_T)
            drawn += dp;
    }
    double kc = -expm1(-dt * AIR_CHARGE_FLOW / ap->tank_V);
    st->p_tank += (ap->p_supply - st->p_tank) * kc - ap->line_V / ap->tank_V * drawn;
    if (st->p_tank < -1e5) /* no lower than vacuum */
        st->p_tank = -1e5;
}

/* Shortest open paths from port i to the core on edge `ce` at s: Dijkstra over "arrived at end k
 * of edge e" states; the core's edge is entered but never crossed (the core blocks it). */
static void find_paths(const TnGeom *g, const TnGate gates[TN_NJ], int ce, double s, int i, AirCache *c)
{
    double(*dist)[2] = c->arrive[i];
    bool done[TN_NE][2] = {{false}};
    for (int e = 0; e < TN_NE; e++)
        dist[e][0] = dist[e][1] = INFINITY;
    c->Dm[i] = c->Dp[i] = INFINITY;
    c->direct[i] = 0;
    double s0 = tn_port_s(g), len0 = tn_edge_length(g, i);
    if (i == ce) {
        /* on the core's own arc: straight at it from one side, the long way from the other */
        c->direct[i] = s0 <= s ? -1 : 1;
        if (s0 <= s)
            dist[i][0] = s0;
        else
            dist[i][1] = len0 - s0;
    } else {
        dist[i][0] = s0;
        dist[i][1] = len0 - s0;
    }
    for (;;) {
        int a = -1, ka = 0;
        for (int e = 0; e < TN_NE; e++)
            for (int k = 0; k < 2; k++)
                if (!done[e][k] && isfinite(dist[e][k]) && (a < 0 || dist[e][k] < dist[a][ka])) {
                    a = e;
                    ka = k;
                }
        if (a < 0)
            break;
        done[a][ka] = true;
        double d = dist[a][ka];
        for (int b = 0; b < TN_NE; b++) {
            for (int kb = 0; kb < 2; kb++) {
                if (!tn_can_pass(gates, a, ka, b, kb))
                    continue;
                if (b == ce) {
                    if (kb == 0 && d < c->Dm[i])
                        c->Dm[i] = d;
                    else if (kb == 1 && d < c->Dp[i])
                        c->Dp[i] = d;
                    continue;
                }
                double nd = d + tn_edge_length(g, b);
                if (nd < dist[b][1 - kb])
                    dist[b][1 - kb] = nd;
            }
        }
    }
}

static void refresh_cache(const TnGeom *g, const TnGate gates[TN_NJ], const TnPos *core, AirCache *c)
{
    unsigned side = 0;
    for (int i = 0; i < TN_NJ; i++)
        if (core->edge == i && core->s < tn_port_s(g))
            side |= 1u << i;
    if (c->valid && c->edge == core->edge && c->side == side && memcmp(c->gates, gates, sizeof c->gates) == 0)
        return;
    for (int i = 0; i < TN_NJ; i++)
        find_paths(g, gates, core->edge, core->s, i, c);
    memcpy(c->gates, gates, sizeof c->gates);
    c->edge = core->edge;
    c->side = side;
    c->valid = true;
    c->misses++;
}

int air_continuation(const TnGate gates[TN_NJ], int edge, int end, const double *score)
{
    int cand[TN_NE], n = 0;
    for (int b = 0; b < TN_NE; b++)
        for (int kb = 0; kb < 2; kb++)
            if (tn_can_pass(gates, edge, end, b, kb))
                cand[n++] = b;
    if (n == 0)
        return -1;
    if (n == 1)
        return cand[0];
    int best = -1;
    if (score) {
        double top = -INFINITY, second = -INFINITY;
        for (int j = 0; j < n; j++) {
            double v = score[cand[j]];
            if (v > top) {
                second = top;
                top = v;
                best = cand[j];
            } else if (v > second) {
                second = v;
            }
        }
        if (!(top - second > 1e-9 * (fabs(top) + fabs(second)) + 1e-12))
            best = -1;
    }
    if (best < 0 && tn_edge_node(edge, end) == TN_NODE_C)
        best = TN_NJ + (edge - TN_NJ + 2) % TN_NJ; /* straight across the centre */
    return best;
}

void air_force(const AirState *st, const AirParams *ap, const TnGeom *g, const TnGate gates[TN_NJ],
               const TnPos *core, const double xy[2], AirCache *cache, double f[2], double *along,
               int *next_edge)
{
    f[0] = f[1] = 0.0;
    *along = 0.0;
    *next_edge = -1;
    bool any = false;
    for (int i = 0; i < TN_NJ; i++)
        any |= st->p[i] != 0.0;
    if (!any)
        return;
    refresh_cache(g, gates, core, cache);
    double s = core->s, len = tn_edge_length(g, core->edge), s0 = tn_port_s(g);
    double fs = 0.0;
    for (int i = 0; i < TN_NJ; i++) {
        if (st->p[i] == 0.0)
            continue;
        double Lm = cache->Dm[i] + s, Lp = cache->Dp[i] + (len - s);
        if (cache->direct[i] < 0)
            Lm = fmin(Lm, s - s0);
        else if (cache->direct[i] > 0)
            Lp = fmin(Lp, s0 - s);
        fs += st->p[i] * ap->bore * (exp(-Lm / AIR_ATT_LEN) - exp(-Lp / AIR_ATT_LEN));
    }
    *along = fs;
    if (fs == 0.0)
        return;
    /* the tangent at the core: the true ring direction on arcs, the axis in spokes */
    double t[2];
    if (tn_edge_is_arc(core->edge)) {
        double rho = hypot(xy[0], xy[1]);
        if (rho > 0.0) {
            t[0] = -xy[1] / rho;
            t[1] = xy[0] / rho;
        } else {
            tn_edge_point(g, core->edge, s, NULL, t);
        }
    } else {
        tn_edge_point(g, core->edge, s, NULL, t);
    }
    int end = fs > 0.0 ? 1 : 0;
    double dir[2] = {fs > 0.0 ? t[0] : -t[0], fs > 0.0 ? t[1] : -t[1]};
    double to_node = end ? len - s : s, look = LOOKAHEAD_W * g->w;
    if (to_node < look) {
        /* which way on at the node ahead: the way the suction pulls from, away from injection */
        double score[TN_NE];
        int node = tn_edge_node(core->edge, end);
        for (int b = 0; b < TN_NE; b++) {
            score[b] = 0.0;
            int kb = tn_edge_node(b, 0) == node ? 0 : tn_edge_node(b, 1) == node ? 1 : -1;
            if (kb < 0)
                continue;
            for (int i = 0; i < TN_NJ; i++)
                if (isfinite(cache->arrive[i][b][kb]))
                    score[b] -= st->p[i] * exp(-cache->arrive[i][b][kb] / AIR_ATT_LEN);
        }
        int next = air_continuation(gates, core->edge, end, score);
        *next_edge = next;
        if (next >= 0) {
            double tgt[2], nt[2];
            int kb = tn_edge_node(next, 0) == node ? 0 : 1;
            double ds = look - to_node;
            tn_edge_point(g, next, kb == 0 ? ds : tn_edge_length(g, next) - ds, tgt, nt);
            double dx = tgt[0] - xy[0], dy = tgt[1] - xy[1], n = hypot(dx, dy);
            if (n > 1e-9) {
                dir[0] = dx / n;
                dir[1] = dy / n;
            }
        }
    }
    f[0] = fabs(fs) * dir[0];
    f[1] = fabs(fs) * dir[1];
}

#include "tubenet.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <strings.h>

/* ---- names ------------------------------------------------------------------------------- */

static const char *const gate_fn_names[] = {[TN_GATE_I] = "I", [TN_GATE_II] = "II", [TN_GATE_III] = "III"};
static const char *const port_mode_names[] = {[TN_PORT_O] = "O", [TN_PORT_S] = "S", [TN_PORT_I] = "I", [TN_PORT_T] = "T"};
const char tn_gate_fn_help[] = "I: all closed, II: MM ring through, III: both arcs to the GB spoke";
const char tn_port_mode_help[] = "O off, S suction, I injection, T via the tank";

const char *tn_gate_fn_name(int fn)
{
    return fn >= TN_GATE_I && fn <= TN_GATE_III ? gate_fn_names[fn] : "?";
}

const char *tn_port_mode_name(int mode)
{
    return mode >= TN_PORT_O && mode <= TN_PORT_T ? port_mode_names[mode] : "?";
}

int tn_gate_fn_parse(const char *text, TnGate *fn)
{
    for (int f = TN_GATE_I; f <= TN_GATE_III; f++)
        if (strcasecmp(text, gate_fn_names[f]) == 0) {
            *fn = (TnGate)f;
            return 0;
        }
    return -1;
}

int tn_port_mode_parse(const char *text, TnPort *mode)
{
    for (int m = TN_PORT_O; m <= TN_PORT_T; m++)
        if (strcasecmp(text, port_mode_names[m]) == 0) {
            *mode = (TnPort)m;
            return 0;
        }
    return -1;
}

static int parse_index(const char *text, char letter)
{
    if (toupper((unsigned char)text[0]) != letter || text[1] < '1' || text[1] > '0' + TN_NJ || text[2] != '\0')
        return -1;
    return text[1] - '1';
}

int tn_gate_parse(const char *text)
{
    return parse_index(text, 'G');
}

int tn_port_parse(const char *text)
{
    return parse_index(text, 'P');
}

static double wrap_pi(double a)
{
    return a - 2.0 * M_PI * floor((a + M_PI) / (2.0 * M_PI));
}

int tn_geom_init(TnGeom *g, double r, double rc, double clearance, char *err, size_t errsz)
{
    if (!(r > 0.0 && rc > 0.0 && clearance > 0.0)) {
        snprintf(err, errsz, "tube network: r, rc and the clearance must be positive");
        return -1;
    }
    double w = rc + clearance;
    /* the pie quadrants need room: their corner (w, w) must lie well inside the inner wall, and
     * a mouth (half-angle alpha) must leave arc between it and the next one */
    if (r - w < 4.0 * w) {
        snprintf(err, errsz,
                 "tube network: the ring radius r = %g m is too small for channels of half-width "
                 "rc + clearance = %g m (need r >= 5 (rc + clearance))",
                 r, w);
        return -1;
    }
    *g = (TnGeom){.r = r, .rc = rc, .c = clearance, .w = w, .alpha = asin(w / (r - w))};
    return 0;
}

double tn_junction_angle(int j)
{
    return -0.5 * M_PI + 0.5 * M_PI * (double)j;
}

double tn_port_angle(int p)
{
    return tn_junction_angle(p) + 0.25 * M_PI;
}

double tn_port_s(const TnGeom *g)
{
    return 0.25 * M_PI * g->r;
}

bool tn_edge_is_arc(int edge)
{
    return edge >= 0 && edge < TN_NJ;
}

double tn_edge_length(const TnGeom *g, int edge)
{
    return tn_edge_is_arc(edge) ? 0.5 * M_PI * g->r : g->r;
}

int tn_edge_node(int edge, int end)
{
    if (tn_edge_is_arc(edge))
        return end == 0 ? edge : (edge + 1) % TN_NJ;
    return end == 0 ? TN_NODE_C : edge - TN_NJ;
}

void tn_polar(double radius, double angle, double p[2])
{
    p[0] = radius * cos(angle);
    p[1] = radius * sin(angle);
}

void tn_edge_point(const TnGeom *g, int edge, double s, double p[2], double t[2])
{
    if (tn_edge_is_arc(edge)) {
        double b = tn_junction_angle(edge) + s / g->r;
        if (p)
            tn_polar(g->r, b, p);
        if (t) {
            t[0] = -sin(b);
            t[1] = cos(b);
        }
    } else {
        double b = tn_junction_angle(edge - TN_NJ);
        if (p)
            tn_polar(s, b, p);
        if (t)
            tn_polar(1.0, b, t);
    }
}

void tn_node_point(const TnGeom *g, int node, double p[2])
{
    if (node == TN_NODE_C)
        p[0] = p[1] = 0.0;
    else
        tn_polar(g->r, tn_junction_angle(node), p);
}

/* The role of an edge end at junction j: 0 the arc arriving counter-clockwise (A(j-1) at its end),
 * 1 the arc leaving (A(j) at its start), 2 the spoke (H(j) at its outer end), -1 not at j. */
static int junction_role(int j, int edge, int end)
{
    if (edge == (j + TN_NJ - 1) % TN_NJ && end == 1)
        return 0;
    if (edge == j && end == 0)
        return 1;
    if (edge == TN_NJ + j && end == 1)
        return 2;
    return -1;
}

bool tn_can_pass(const TnGate gates[TN_NJ], int a, int ka, int b, int kb)
{
    if (a < 0 || a >= TN_NE || b < 0 || b >= TN_NE || (a == b && ka == kb))
        return false;
    int n = tn_edge_node(a, ka);
    if (n != tn_edge_node(b, kb))
        return false;
    if (n == TN_NODE_C)
        return a != b;
    int ra = junction_role(n, a, ka), rb = junction_role(n, b, kb);
    if (ra < 0 || rb < 0 || ra == rb)
        return false;
    switch (gates[n]) {
    case TN_GATE_II:
        return ra != 2 && rb != 2;
    case TN_GATE_III:
        return ra == 2 || rb == 2;
    default:
        return false;
    }
}

/* Position on edge e of point (x, y), and whether the point lies in e's channel (extended over the
 * crossings it shares with other channels). */
static bool on_edge(const TnGeom *g, int e, double x, double y, unsigned closed_mouths, TnPos *out)
{
    double rho = hypot(x, y);
    if (tn_edge_is_arc(e)) {
        double a = wrap_pi(atan2(y, x) - tn_junction_angle(e) - 0.25 * M_PI) + 0.25 * M_PI;
        /* a in [-3pi/4, 5pi/4): angle from the arc's start; the arc spans [0, pi/2] */
        double m = g->w / g->r;
        double len = tn_edge_length(g, e);
        out->edge = e;
        out->s = fmin(fmax(a * g->r, 0.0), len);
        out->dev = fabs(rho - g->r);
        return rho >= g->r - g->w && a >= -m && a <= 0.5 * M_PI + m;
    }
    double d[2];
    tn_polar(1.0, tn_junction_angle(e - TN_NJ), d);
    double along = x * d[0] + y * d[1], off = -x * d[1] + y * d[0];
    out->edge = e;
    out->s = fmin(fmax(along, 0.0), g->r);
    out->dev = fabs(off);
    if (along > g->r) /* in the crossing with the ring: distance to the junction point */
        out->dev = hypot(off, along - g->r);
    double top = closed_mouths & (1u << (e - TN_NJ)) ? g->r - g->w : g->r + g->w;
    return along >= -g->w && along <= top && fabs(off) <= g->w;
}

TnPos tn_locate(const TnGeom *g, double x, double y, int prev_edge, unsigned closed_mouths)
{
    TnPos p;
    if (prev_edge >= 0 && prev_edge < TN_NE && on_edge(g, prev_edge, x, y, closed_mouths, &p))
        return p;
    double rho = hypot(x, y);
    if (rho >= g->r - g->w) {
        double a = atan2(y, x) - tn_junction_angle(0);
        int e = (int)floor(a / (0.5 * M_PI));
        e = ((e % TN_NJ) + TN_NJ) % TN_NJ;
        on_edge(g, e, x, y, 0, &p);
        return p;
    }
    TnPos best = {0};
    double best_off = INFINITY;
    for (int k = 0; k < TN_NJ; k++) {
        TnPos q;
        double d[2];
        tn_polar(1.0, tn_junction_angle(k), d);
        double along = x * d[0] + y * d[1];
        on_edge(g, TN_NJ + k, x, y, 0, &q);
        double off = fabs(-x * d[1] + y * d[0]);
        if (along >= -g->w && off < best_off) {
            best_off = off;
            best = q;
        }
    }
    return best;
}

double tn_centreline_distance(const TnGeom *g, double x, double y)
{
    double best = fabs(hypot(x, y) - g->r);
    for (int k = 0; k < TN_NJ; k++) {
        double d[2];
        tn_polar(1.0, tn_junction_angle(k), d);
        double along = x * d[0] + y * d[1], off = fabs(-x * d[1] + y * d[0]);
        if (along >= 0.0 && along <= g->r && off < best)
            best = off;
    }
    return best;
}

double tn_segment_distance(const double p[2], const double a[2], const double b[2])
{
    double ex = b[0] - a[0], ey = b[1] - a[1];
    double L2 = ex * ex + ey * ey;
    double u = L2 > 0.0 ? ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / L2 : 0.0;
    u = fmin(fmax(u, 0.0), 1.0);
    return hypot(p[0] - a[0] - u * ex, p[1] - a[1] - u * ey);
}

/* Signed distance from a point to pie quadrant k (between spokes k and k+1), m. */
static double pie_distance(const TnGeom *g, int k, double x, double y)
{
    double d0[2], d1[2];
    tn_polar(1.0, tn_junction_angle(k), d0);
    tn_polar(1.0, tn_junction_angle(k) + 0.5 * M_PI, d1);
    double p[2] = {x * d0[0] + y * d0[1], x * d1[0] + y * d1[1]};
    double w = g->w, ri = g->r - g->w, rho = hypot(p[0], p[1]);
    if (p[0] >= w && p[1] >= w && rho <= ri)
        return -fmin(fmin(p[0] - w, p[1] - w), ri - rho);
    double ya = sqrt(ri * ri - w * w);
    double c[2] = {w, w}, a1[2] = {w, ya}, a2[2] = {ya, w};
    double best = fmin(tn_segment_distance(p, c, a1), tn_segment_distance(p, c, a2));
    double ang = atan2(p[1], p[0]);
    if (ang >= g->alpha && ang <= 0.5 * M_PI - g->alpha)
        best = fmin(best, fabs(rho - ri));
    else
        best = fmin(best, fmin(hypot(p[0] - a1[0], p[1] - a1[1]), hypot(p[0] - a2[0], p[1] - a2[1])));
    return best;
}

double tn_wall_gap(const TnGeom *g, double x, double y)
{
    double gap = g->r + g->w - hypot(x, y);
    for (int k = 0; k < TN_NJ; k++)
        gap = fmin(gap, pie_distance(g, k, x, y));
    return gap - g->rc;
}

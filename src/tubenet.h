/* The forwarder tube network as geometry and as a graph (SPEC 2, docs/geometry.md).  No Box2D.
 *
 * Shell frame: origin at the shell centre, x right and y up when the shell angle is 0, angles
 * counter-clockwise (Box2D's sense; the thesis's theta, gamma and phi grow clockwise, so the
 * core's body angle beta relates to gamma as gamma = -(beta + pi/2)).
 *
 *   - the MM ring: the centre-line circle of radius r, a channel of half-width w = rc + c;
 *   - two GB diameters at right angles ("+"), body-fixed, channels of half-width w;
 *   - junctions J1..J4 where the spokes meet the ring, at body angles 270, 0, 90, 180 degrees
 *     (J1 at the bottom when theta = 0);  gate Gi sits at Ji;
 *   - ports P1..P4 halfway along the arcs: Pi between Ji and Ji+1 (315, 45, 135, 225 degrees).
 *
 * Graph: nodes J1..J4 and the centre C; edges the four arcs A1..A4 (Ai from Ji counter-clockwise
 * to Ji+1) and the four half-spokes H1..H4 (Hi from C out to Ji).  Each edge has a path
 * coordinate s from 0 at its start to its length.  What passes a junction depends on its gate:
 *     I    nothing (the two arcs and the spoke are closed from each other);
 *     II   arc <-> arc (the MM ring runs through, the spoke is closed);
 *     III  arc <-> spoke for either arc (arc <-> arc closed);
 * at C every spoke connects to every other.  The same rules route the core and the air. */
#ifndef RR_TUBENET_H
#define RR_TUBENET_H

#include <stdbool.h>
#include <stddef.h>

#define TN_NJ 4     ///< junctions, gates, ports, arcs, half-spokes: 4 of each
#define TN_NE 8     ///< edges: 0..3 arcs A1..A4, 4..7 half-spokes H1..H4
#define TN_NODE_C 4 ///< node index of the centre (0..3 are J1..J4)

typedef enum TnGate { TN_GATE_I = 1, TN_GATE_II = 2, TN_GATE_III = 3 } TnGate;
typedef enum TnPort { TN_PORT_O = 0, TN_PORT_S = 1, TN_PORT_I = 2, TN_PORT_T = 3 } TnPort;

/// The one table of the actuators' names (commands, gaits, messages, the dashboard): a gate's
/// function by TnGate ("I", "II", "III"; "?" for anything else), a port's mode by TnPort ("O",
/// "S", "I", "T"; "?" likewise).
const char *tn_gate_fn_name(int fn);
const char *tn_port_mode_name(int mode);
/// The choices with what each does, for messages: "I: all closed, II: ...".
extern const char tn_gate_fn_help[];
extern const char tn_port_mode_help[];
/// Names to values, case-insensitive: a function ("II"), a mode ("S"), a gate ("G1".."G4") or a
/// port ("P1".."P4").  Return 0 (the index 0..3 for a gate or port), or -1 for no such name.
int tn_gate_fn_parse(const char *text, TnGate *fn);
int tn_port_mode_parse(const char *text, TnPort *mode);
int tn_gate_parse(const char *text);
int tn_port_parse(const char *text);

/// Sizes of the network, m.
typedef struct TnGeom {
    double r;     ///< m, ring centre-line radius (= spoke length)
    double rc;    ///< m, core radius
    double c;     ///< m, clearance: the core centre strays at most this far from a centre line
    double w;     ///< m, channel half-width, rc + c
    double alpha; ///< rad, half-angle of a spoke mouth seen from the centre, asin(w / (r - w))
} TnGeom;

/// Where the core is on the graph.
typedef struct TnPos {
    int edge;   ///< 0..7 (see TN_NE)
    double s;   ///< m, path coordinate along the edge, 0..length
    double dev; ///< m, distance of the point from that edge's centre line
} TnPos;

/// Fills g; returns 0, or -1 with a message when the sizes make no network (mouths overlap...).
int tn_geom_init(TnGeom *g, double r, double rc, double clearance, char *err, size_t errsz);

/// Body angle of junction j (0..3 = J1..J4), rad.
double tn_junction_angle(int j);
/// Body angle of port p (0..3 = P1..P4), rad.
double tn_port_angle(int p);
/// Path coordinate of port p on its arc A(p+1), m.
double tn_port_s(const TnGeom *g);

double tn_edge_length(const TnGeom *g, int edge);
bool tn_edge_is_arc(int edge);
/// Node at the start (end = 0) or end (end = 1) of an edge: 0..3 = J1..J4, TN_NODE_C.
int tn_edge_node(int edge, int end);
/// Point on the centre line at s, and the unit tangent pointing to growing s (either may be NULL).
void tn_edge_point(const TnGeom *g, int edge, double s, double p[2], double t[2]);
/// Node position, m.
void tn_node_point(const TnGeom *g, int node, double p[2]);

/// May the core or the air go from edge a (leaving it by end ka) into edge b (entering it by end
/// kb) at their common node, given the gate functions?  False if they share no node.
bool tn_can_pass(const TnGate gates[TN_NJ], int a, int ka, int b, int kb);

/// Locates a point (shell frame, m) on the graph.  prev_edge (-1: none) gives hysteresis in the
/// crossings, where the point lies in more than one channel: the previous edge is kept as long as
/// the point is still within its channel.  Bit j of closed_mouths says that spoke Hj's mouth is
/// shut (gate functions I and II): its channel then ends there.
TnPos tn_locate(const TnGeom *g, double x, double y, int prev_edge, unsigned closed_mouths);

/// Distance of a point from the nearest centre line (ring or spoke axis), m.
double tn_centreline_distance(const TnGeom *g, double x, double y);

/// Signed room of a core centred at (x, y) against the fixed walls (the outer wall and the four
/// pie quadrants inside the inner wall), ideal geometry: the smallest distance from the core's
/// surface to a wall, m; negative when the core overlaps a wall.
double tn_wall_gap(const TnGeom *g, double x, double y);

/// Distance from point p to the segment a-b, m.
double tn_segment_distance(const double p[2], const double a[2], const double b[2]);

/// The point of angle `angle` on the circle of radius `radius` about the origin.
void tn_polar(double radius, double angle, double p[2]);

#endif

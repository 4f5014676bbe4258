/* Air: the four ports' pressures, the tank, and the force the air puts on the core (SPEC 3.3,
 * docs/geometry.md section 4).  No Box2D: it works on the tube graph of tubenet.h.
 *
 *   - each port's gauge pressure p follows its target with a first-order lag of time constant
 *     t_rise: I -> +p_supply, S -> -p_suction, T -> the tank's pressure, O -> 0;
 *   - the tank (volume tank_V) charges from the supply with time constant tank_V / AIR_CHARGE_FLOW
 *     and trades air with the T ports: what a T port's line (volume line_V) gains, the tank loses,
 *     so a T port pulls a charged tank down and a port that was injecting refills it;
 *   - a port's air reaches the core along the shortest OPEN path of the graph from each side of the
 *     core (a closed gate stops it); from a side at path length L it pushes with p A exp(-L / AIR_ATT_LEN)
 *     (A = pi rc^2, the bore), away from the port for p > 0, towards it for p < 0.  The two sides
 *     oppose each other.  The force acts along the tube at the core; within 2 w of a node it aims
 *     at the tube the core is being driven into (the route the gates leave open, or the way the
 *     strongest suction comes from), so the core turns through crossings instead of stalling. */
#ifndef RR_AIR_H
#define RR_AIR_H

#include "tubenet.h"

#define AIR_ATT_LEN 1.0      ///< m: the push from a port falls by e over this much tube
#define AIR_CHARGE_FLOW 1e-3 ///< m^3/s: the supply refills the tank with time constant tank_V / this

/// Constants of the air system.
typedef struct AirParams {
    double p_supply;  ///< Pa, gauge pressure of the supply (injection)
    double p_suction; ///< Pa, how far suction pulls below atmospheric (> 0)
    double t_rise;    ///< s, time constant of a port's pressure
    double tank_V;    ///< m^3, tank volume
    double bore;      ///< m^2, the tube's bore pi rc^2: pressure -> force
    double line_V;    ///< m^3, air a port's line holds (bore times a quarter ring)
} AirParams;

/// State of the air system.
typedef struct AirState {
    TnPort mode[TN_NJ]; ///< commanded port modes
    double p[TN_NJ];    ///< Pa, gauge pressure at each port
    double p_tank;      ///< Pa, gauge pressure in the tank
} AirState;

/// Paths from each port to the core, kept while the gates and the core's edge stay the same.
typedef struct AirCache {
    bool valid;
    TnGate gates[TN_NJ];
    int edge;          ///< the core's edge the paths were found for
    unsigned side;     ///< bit i: the core was beyond port i on port i's own arc
    double Dm[TN_NJ];  ///< m, path length to the core edge's start, then into it (INFINITY: none)
    double Dp[TN_NJ];  ///< m, the same to its end
    int direct[TN_NJ]; ///< -1 the port is on the core's edge before it, +1 after it, 0 neither
    double arrive[TN_NJ][TN_NE][2]; ///< m, path length from port i arriving at end k of edge e
    long misses;                    ///< how many times the paths were recomputed
} AirCache;

AirParams air_params(double p_supply, double p_suction, double t_rise, double tank_V, const TnGeom *g);

/// Ports off, pressures 0, the tank charged to the supply pressure.
void air_reset(AirState *st, const AirParams *ap);

/// The pressure port i is driven towards, Pa.
double air_target(const AirState *st, const AirParams *ap, int port);

/// Advances the pressures and the tank by dt seconds (exact for the linear lags).
void air_step(AirState *st, const AirParams *ap, double dt);

/// The air's force on the core (shell frame, N) at graph position `core` and point xy (shell
/// frame, m), its component along the tube in the direction of growing s (N), and the edge it
/// drives the core into at the node ahead when the core is within 2 w of it (else -1).
void air_force(const AirState *st, const AirParams *ap, const TnGeom *g, const TnGate gates[TN_NJ],
               const TnPos *core, const double xy[2], AirCache *cache, double f[2], double *along, int *next);

/// Chooses where a core leaving `edge` by `end` goes on: the edge index entered (by the end at that
/// node), or -1 when the gate there is closed or the choice is open.  score[e], when not NULL,
/// prefers the candidate with the highest score; ties go straight through the centre.
int air_continuation(const TnGate gates[TN_NJ], int edge, int end, const double *score);

#endif

#include "gait.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "air.h"

/* Gate functions and port modes in the tables (tubenet.h's TnGate / TnPort values). */
enum { K = 0, I = 1, II = 2, III = 3 };          /* gates: K keeps what is set */
enum { KP = -1, PO = 0, PS = 1, PI = 2, PT = 3 }; /* ports: KP keeps */

/* The lead governor of forward and reverse: the push is cut back when the core reaches a ring more
 * than GAIT_LEAD rad ahead of the downward vertical (a light core would be carried over the top) */
#define GAIT_LEAD 1.1
#define GAIT_LEAD_K 0.5

/* `speed S`: the push trim's gains (duty per rad/s of error; per rad/s s) */
#define GAIT_TRIM_KP 0.4
#define GAIT_TRIM_KI 0.4
/* A step of forward/reverse trimmed to `speed S` may take this many times the quarter turn at S */
#define GAIT_SLOW_MARGIN 2.5
/* rad/s: below this rolling rate the port the core reaches injects only once the core has left its ring */
#define GAIT_HOLD_BELOW 1.0
/* rad: the lead the push cap holds the core at (push_cap); 1.1 - 1.57 all hold, 1.45 loses nothing
 * at 6 and 8 kPa */
#define GAIT_LEAD_CAP 1.45
/* gait jump's landing: the IMU reads the floor's support for this long (s) with the dead reckoning
 * below GAIT_LAND_NEAR (m) */
#define GAIT_LAND_S 0.03
#define GAIT_LAND_NEAR 5e-4

const char gait_mode_letters[] = "abcde";

/* Table 2.2 of the thesis, as it gives it (docs/geometry.md section 9). */
const GaitTableRow gait_table22[5] = {
#define G_(f) TN_GATE_##f
#define P_(m) TN_PORT_##m
    {'a', {G_(I), G_(II), G_(II), G_(I)}, {P_(I), P_(S), P_(O), P_(O)}, "MM"},
    {'b', {G_(I), G_(I), G_(II), G_(II)}, {P_(O), P_(I), P_(S), P_(O)}, "MM"},
    {'c', {G_(II), G_(I), G_(I), G_(II)}, {P_(S), P_(O), P_(I), P_(O)}, "MM"},
    {'d', {G_(II), G_(II), G_(I), G_(I)}, {P_(S), P_(O), P_(I), P_(O)}, "GB"},
    {'e', {G_(II), G_(I), G_(I), G_(II)}, {P_(I), P_(T), P_(S), P_(T)}, "EP"},
#undef G_
#undef P_
};

/* ---- the gaits' tables ---------------------------------------------------------------------
 * Indices are body-fixed: gates G1..G4 and ports P1..P4 as 0..3, junction sensors J1..J4 and port
 * sensors P1..P4 as 0..3 (docs/geometry.md section 2: J1 at the bottom when theta = 0, the core
 * moving counter-clockwise in the shell frame, J1 -> P1 -> J2 -> P2 ..., rolls the ball to +x). */

/* forward: the six steps of ch. 2.2.1 on Table 2.2.  X = alpha is the core's pass from P1 over J2
 * to P3 (modes a and b), X = beta its pass from P3 over J4 and J1 back to P1 (mode c); Step 5
 * swaps X, Step 6 goes back to Step 2.  A step that times out (friction or a weak push kept the
 * core from the sensor it waits for) repeats the cycle from Step 1: mode d sends the core through
 * the GB (the junction below it opens to its spoke, the core settles at the centre side of the
 * mouth), mode e lets it back to the equilibrium point, and Step 2 starts again. */
static const GaitState forward_states[] = {
    {.name = "Step 1: initialize, X = alpha (mode e: core at the EP)",
     .does = "gates II, ports off: the core hangs at J1",
     .step = 1, .mode = 5, .gate = {II, II, II, II}, .port = {PO, PO, PO, PO}, .exit = GX_TIME, .val = 0.3,
     .next = 1, .on_timeout = GAIT_NEXT},
    {.name = "Step 2: move the core to its place (P1)",
     .does = "suction at P1 draws the core from the EP onto A1",
     .step = 2, .gate = {II, II, II, II}, .port = {PS, PO, PO, PO}, .exit = GX_PORT, .arg = 0, .next = 2,
     .timeout = 4.0, .on_timeout = GAIT_RETRY, .level = true},
    {.name = "Step 3: MM alpha (mode a): P1 -> P2",
     .does = "inject P1 behind, suck P2 ahead; J1, J4 closed",
     .step = 3, .mode = 1, .gate = {I, II, II, I}, .port = {PI, PS, PO, PO}, .exit = GX_PORT, .arg = 1,
     .next = 3, .timeout = 3.0, .on_timeout = GAIT_RETRY, .coast = true},
    {.name = "Step 3: MM alpha (mode b): P2 -> P3",
     .does = "inject P2, suck P3; J1, J2 closed",
     .step = 3, .mode = 2, .gate = {I, I, II, II}, .port = {PO, PI, PS, PO}, .exit = GX_PORT, .arg = 2,
     .next = 4, .timeout = 3.0, .on_timeout = GAIT_RETRY, .coast = true},
    {.name = "Step 5: X = beta; Step 3: MM beta (mode c): P3 -> P4",
     .does = "inject P3, suck P4 (the relay); J2, J3 closed",
     .step = 3, .mode = 3, .gate = {II, I, I, II}, .port = {PO, PO, PI, PS}, .exit = GX_PORT, .arg = 3,
     .next = 5, .timeout = 3.0, .on_timeout = GAIT_RETRY, .coast = true},
    {.name = "Step 3: MM beta (mode c): P4 -> P1",
     .does = "inject P4, suck P1; J2, J3 closed",
     .step = 3, .mode = 3, .gate = {II, I, I, II}, .port = {PS, PO, PO, PI}, .exit = GX_PORT, .arg = 0,
     .next = 2, .timeout = 3.0, .on_timeout = GAIT_RETRY, .cycle_end = true, .coast = true},
    /* the repeat (thesis 2.2.1, last paragraph): reached by GAIT_RETRY */
    {.name = "Step 4: GB (mode d): release the core towards the GB",
     .does = "ports off, gates as mode d: the core falls back",
     .step = 4, .mode = 4, .gate = {II, II, I, I}, .port = {PO, PO, PO, PO}, .exit = GX_TIME, .val = 0.8,
     .next = 7, .on_timeout = GAIT_NEXT},
    {.name = "Step 6: back to the EP (mode e), then Step 2",
     .does = "gates II, ports off until the core is at J1",
     .step = 6, .mode = 5, .gate = {II, II, II, II}, .port = {PO, PO, PO, PO}, .exit = GX_JUNCTION, .arg = 0,
     .next = 1, .timeout = 3.0, .on_timeout = GAIT_NEXT, .level = true},
};

/* circulate: the "normal method" (Fig 4.19): every gate II, the core pushed round the whole MM
 * ring by the two ports behind it (injection) and the two ahead (suction), switched as it passes
 * each port ring, so the push follows it all the way round.  From p_supply = p_suction = 8 kPa the
 * core circles the ring over the top in the world frame; below, it hangs ahead (docs/gaits.md). */
static const GaitState circulate_states[] = {
    {.name = "Step 2: move the core to its place (P1)",
     .does = "suction at P1",
     .step = 2, .gate = {II, II, II, II}, .port = {PS, PO, PO, PO}, .exit = GX_PORT, .arg = 0, .next = 1,
     .timeout = 4.0, .on_timeout = GAIT_RETRY, .level = true},
    {.name = "MM ring: P1 -> P2",
     .does = "inject P1, P4, suck P2, P3; all gates II",
     .step = 3, .gate = {II, II, II, II}, .port = {PI, PS, PS, PI}, .exit = GX_PORT, .arg = 1, .next = 2,
     .timeout = 4.0, .on_timeout = GAIT_RETRY, .coast = true},
    {.name = "MM ring: P2 -> P3",
     .does = "inject P2, P1, suck P3, P4",
     .step = 3, .gate = {II, II, II, II}, .port = {PI, PI, PS, PS}, .exit = GX_PORT, .arg = 2, .next = 3,
     .timeout = 4.0, .on_timeout = GAIT_RETRY, .coast = true},
    {.name = "MM ring: P3 -> P4",
     .does = "inject P3, P2, suck P4, P1",
     .step = 3, .gate = {II, II, II, II}, .port = {PS, PI, PI, PS}, .exit = GX_PORT, .arg = 3, .next = 4,
     .timeout = 4.0, .on_timeout = GAIT_RETRY, .coast = true},
    {.name = "MM ring: P4 -> P1",
     .does = "inject P4, P3, suck P1, P2",
     .step = 3, .gate = {II, II, II, II}, .port = {PS, PS, PI, PI}, .exit = GX_PORT, .arg = 0, .next = 1,
     .timeout = 4.0, .on_timeout = GAIT_RETRY, .cycle_end = true, .coast = true},
};

/* forward-timed: the Adams run (ch. 4.2.2): the same gate and port settings as the closed loop's
 * modes, switched at fixed times (the durations the closed loop takes with the default robot,
 * measured; see docs/gaits.md), no sensing.  The times are the Adams STEP sums of eqs 4.3/4.4
 * in form: each gate's function is a sum of steps at these instants. */
#define TT_PLACE 0.744
#define TT_A0 0.755
#define TT_B0 0.773
#define TT_C10 0.637
#define TT_C20 0.600
#define TT_A 0.618
#define TT_B 0.615
#define TT_C1 0.618
#define TT_C2 0.615
static const GaitState timed_states[] = {
    {.name = "Step 1: initialize (mode e)",
     .does = "gates II, ports off",
     .step = 1, .mode = 5, .gate = {II, II, II, II}, .port = {PO, PO, PO, PO}, .exit = GX_TIME, .val = 0.3,
     .next = 1, .on_timeout = GAIT_NEXT},
    {.name = "Step 2: move the core to its place (timed)",
     .does = "suction at P1",
     .step = 2, .gate = {II, II, II, II}, .port = {PS, PO, PO, PO}, .exit = GX_TIME, .val = TT_PLACE,
     .next = 2, .on_timeout = GAIT_NEXT},
    {.name = "Step 3: mode a, first cycle (timed)",
     .does = "as mode a",
     .step = 3, .mode = 1, .gate = {I, II, II, I}, .port = {PI, PS, PO, PO}, .exit = GX_TIME, .val = TT_A0,
     .next = 3, .on_timeout = GAIT_NEXT},
    {.name = "Step 3: mode b, first cycle (timed)",
     .does = "as mode b",
     .step = 3, .mode = 2, .gate = {I, I, II, II}, .port = {PO, PI, PS, PO}, .exit = GX_TIME, .val = TT_B0,
     .next = 4, .on_timeout = GAIT_NEXT},
    {.name = "Step 3: mode c P3 -> P4, first cycle (timed)",
     .does = "as mode c",
     .step = 3, .mode = 3, .gate = {II, I, I, II}, .port = {PO, PO, PI, PS}, .exit = GX_TIME, .val = TT_C10,
     .next = 5, .on_timeout = GAIT_NEXT},
    {.name = "Step 3: mode c P4 -> P1, first cycle (timed)",
     .does = "as mode c",
     .step = 3, .mode = 3, .gate = {II, I, I, II}, .port = {PS, PO, PO, PI}, .exit = GX_TIME, .val = TT_C20,
     .next = 6, .on_timeout = GAIT_NEXT, .cycle_end = true},
    {.name = "Step 3: mode a (timed)",
     .does = "as mode a",
     .step = 3, .mode = 1, .gate = {I, II, II, I}, .port = {PI, PS, PO, PO}, .exit = GX_TIME, .val = TT_A,
     .next = 7, .on_timeout = GAIT_NEXT},
    {.name = "Step 3: mode b (timed)",
     .does = "as mode b",
     .step = 3, .mode = 2, .gate = {I, I, II, II}, .port = {PO, PI, PS, PO}, .exit = GX_TIME, .val = TT_B,
     .next = 8, .on_timeout = GAIT_NEXT},
    {.name = "Step 3: mode c P3 -> P4 (timed)",
     .does = "as mode c",
     .step = 3, .mode = 3, .gate = {II, I, I, II}, .port = {PO, PO, PI, PS}, .exit = GX_TIME, .val = TT_C1,
     .next = 9, .on_timeout = GAIT_NEXT},
    {.name = "Step 3: mode c P4 -> P1 (timed)",
     .does = "as mode c",
     .step = 3, .mode = 3, .gate = {II, I, I, II}, .port = {PS, PO, PO, PI}, .exit = GX_TIME, .val = TT_C2,
     .next = 6, .on_timeout = GAIT_NEXT, .cycle_end = true},
};

/* stop: ports off, gates II: the core swings back to its equilibrium point and the viscous
 * friction (zeta) and rolling resistance bring the ball to rest; the pressures fall with t_rise,
 * so nothing is switched hard. */
static const GaitState stop_states[] = {
    {.name = "stop: release (ports off, gates II)",
     .does = "the pressures fall with t_rise; the core swings to the EP",
     .mode = 5, .gate = {II, II, II, II}, .port = {PO, PO, PO, PO}, .exit = GX_REST, .val = 0.02,
     .next = GAIT_DONE, .timeout = 30.0, .on_timeout = GAIT_DONE},
};

/* jump (ch. 2.2.5): "moving cores in momentum maker paths for increasing the speed of them and then
 * let the event take place".  Spin-up: every gate II and all four ports pushing (the two behind the
 * core inject, the two ahead suck, as `circulate`), so the core circles the MM ring and builds up
 * speed over several turns.  Throw: after JUMP_SPIN_S, as soon as the junction ahead of the core
 * stands in the throw window (its world angle read from the gravity sensor; the core then meets
 * it moving upwards), that gate closes (I) and the core runs into its splitter: the impact's
 * impulse is mostly upwards and the shell leaves the floor.  The IMU sees the free fall and the
 * landing. */
#define JUMP_SPIN_S 4.0    /* s of spin-up before the throw may come */
#define JUMP_WIN_HI 0.0    /* rad: the throw window for the junction ahead's world angle (ccw */
#define JUMP_WIN_LO -0.5   /* from +x, the side the core climbs on): [LO, HI]; swept in 0.3 rad */
                           /* steps, this one threw highest (docs/gaits.md) */
#define JUMP_THROW 6       /* index of the first throw state (one per junction) */
static const GaitState jump_states[] = {
    {.name = "Step 1: initialize (mode e: core at the EP)",
     .does = "gates II, ports off",
     .step = 1, .mode = 5, .gate = {II, II, II, II}, .port = {PO, PO, PO, PO}, .exit = GX_TIME, .val = 0.3,
     .next = 1, .on_timeout = GAIT_NEXT},
    {.name = "Step 2: move the core to its place (P1)",
     .does = "suction at P1",
     .step = 2, .gate = {II, II, II, II}, .port = {PS, PO, PO, PO}, .exit = GX_PORT, .arg = 0, .next = 2,
     .timeout = 4.0, .on_timeout = GAIT_DONE, .level = true},
    {.name = "spin-up in the MM: P1 -> P2",
     .does = "all gates II, the two ports behind the core inject, the two ahead suck",
     .step = 3, .gate = {II, II, II, II}, .port = {PI, PS, PS, PI}, .exit = GX_PORT, .arg = 1, .next = 3,
     .timeout = 4.0, .on_timeout = GAIT_DONE, .coast = true},
    {.name = "spin-up in the MM: P2 -> P3",
     .does = "all gates II, the two ports behind the core inject, the two ahead suck",
     .step = 3, .gate = {II, II, II, II}, .port = {PI, PI, PS, PS}, .exit = GX_PORT, .arg = 2, .next = 4,
     .timeout = 4.0, .on_timeout = GAIT_DONE, .coast = true},
    {.name = "spin-up in the MM: P3 -> P4",
     .does = "all gates II, the two ports behind the core inject, the two ahead suck",
     .step = 3, .gate = {II, II, II, II}, .port = {PS, PI, PI, PS}, .exit = GX_PORT, .arg = 3, .next = 5,
     .timeout = 4.0, .on_timeout = GAIT_DONE, .coast = true},
    {.name = "spin-up in the MM: P4 -> P1",
     .does = "all gates II, the two ports behind the core inject, the two ahead suck",
     .step = 3, .gate = {II, II, II, II}, .port = {PS, PS, PI, PI}, .exit = GX_PORT, .arg = 0, .next = 2,
     .timeout = 4.0, .on_timeout = GAIT_DONE, .cycle_end = true, .coast = true},
    {.name = "throw: G1 closed (I)",
     .does = "the core runs into the closed gate's splitter moving upwards",
     .gate = {I, II, II, II}, .port = {KP, KP, KP, KP}, .exit = GX_AIRBORNE, .next = 10, .timeout = 0.6,
     .on_timeout = 11},
    {.name = "throw: G2 closed (I)",
     .does = "the core runs into the closed gate's splitter moving upwards",
     .gate = {II, I, II, II}, .port = {KP, KP, KP, KP}, .exit = GX_AIRBORNE, .next = 10, .timeout = 0.6,
     .on_timeout = 11},
    {.name = "throw: G3 closed (I)",
     .does = "the core runs into the closed gate's splitter moving upwards",
     .gate = {II, II, I, II}, .port = {KP, KP, KP, KP}, .exit = GX_AIRBORNE, .next = 10, .timeout = 0.6,
     .on_timeout = 11},
    {.name = "throw: G4 closed (I)",
     .does = "the core runs into the closed gate's splitter moving upwards",
     .gate = {II, II, II, I}, .port = {KP, KP, KP, KP}, .exit = GX_AIRBORNE, .next = 10, .timeout = 0.6,
     .on_timeout = 11},
    {.name = "flight",
     .does = "ports off, gates kept; the IMU's dead reckoning follows the rise",
     .gate = {K, K, K, K}, .port = {PO, PO, PO, PO}, .exit = GX_LANDED, .next = 11, .timeout = 2.0,
     .on_timeout = 11},
    {.name = "landing: release (ports off, gates II)",
     .does = "then stop",
     .mode = 5, .gate = {II, II, II, II}, .port = {PO, PO, PO, PO}, .exit = GX_REST, .val = 0.02,
     .next = GAIT_DONE, .timeout = 20.0, .on_timeout = GAIT_DONE},
};

#define NS(a) ((int)(sizeof(a) / sizeof((a)[0])))

static const char forward_algo[] =
    "Thesis ch. 2.2.1, the algorithm of forward locomotion:\n"
    "  Step 1: initialize the location of the core in the forwarder tube (X = alpha)\n"
    "  Step 2: move the core to the corresponding place\n"
    "  Step 3: pass the core through momentum maker (MM) X\n"
    "  Step 4: lead the core to the gravity breaker (GB) X\n"
    "  Step 5: if X = alpha change it to beta, otherwise to alpha\n"
    "  Step 6: go back to Step 2\n"
    "Our reading on the network of docs/geometry.md (docs/gaits.md): MM alpha is the core's pass\n"
    "P1 -> J2 -> P2 -> J3 -> P3 (modes a, b), MM beta the pass P3 -> J4 -> J1 -> P1 (mode c).  Each\n"
    "mode closes (I) the two junctions that seal three quarters of the ring, injects behind the core\n"
    "and sucks ahead, so both ports push it the same way; the next mode starts when the ring at the\n"
    "port ahead reads 1.  The core stays ahead of the contact point, as high as the push holds it.\n"
    "Mode d (GB) and e (EP) are the repeat of the last paragraph of 2.2.1: a step that times out\n"
    "releases the core (d), lets it back to the equilibrium point J1 (e) and starts again at Step 2;\n"
    "after 3 repeats in a row the gait gives up.  The GB spoke is not in the steady cycle: measured,\n"
    "sending the core through J4 - C - J1 costs more than it gives (docs/gaits.md).";

const GaitDef gait_defs[] = {
    {.name = "forward", .help = "forward, closed loop on the circular sensors (Table 2.2)",
     .algorithm = forward_algo, .states = forward_states, .nstates = NS(forward_states), .retry_state = 6,
     .max_retries = 3, .closed_loop = true, .shows_table = true},
    {.name = "reverse", .help = "reverse, closed loop: forward mirrored (G2<->G4, P1<->P4, P2<->P3)",
     .algorithm = forward_algo, .states = forward_states, .nstates = NS(forward_states), .retry_state = 6,
     .max_retries = 3, .mirror = true, .closed_loop = true, .shows_table = true},
    {.name = "forward-timed",
     .help = "forward, open loop: the modes at fixed times (the Adams run, eqs 4.3/4.4)",
     .algorithm = "The Adams run of ch. 4.2.2: no sensing; the gate functions are timed Adams STEP sums.\n"
         "Here each mode of the closed-loop cycle lasts a fixed time, measured on the default robot\n"
         "(the first cycle longer: spin-up).  Gate Gi's function is the STEP sum over the switch times,\n"
         "  G(t) = f0 + sum_k STEP(t, t_k, 0, t_k + 1 ms, f_k - f_(k-1)).",
     .states = timed_states, .nstates = NS(timed_states), .shows_table = true},
    {.name = "circulate", .help = "the normal method: all gates II, the core pushed round the whole MM ring",
     .algorithm = "The thesis's normal method (Fig 4.19), as air on this network: every gate II (the MM ring runs\n"
         "through every junction, the GB spokes are closed), the two ports behind the core inject and the\n"
         "two ahead suck, switched as the core passes each port's ring, so the push follows the core all\n"
         "the way round and it circles the ring, over the top in the world frame, as the Adams run's\n"
         "pendulum drove it.  That needs p_supply = p_suction >= 8 kPa; below, the core hangs at a\n"
         "steady place ahead of the contact point.  `push P` sets the level (docs/gaits.md).",
     .states = circulate_states, .nstates = NS(circulate_states), .max_retries = 3, .closed_loop = true},
    {.name = "jump",
     .help = "jump (ch. 2.2.5): the core sped up in the MM, then thrown against a closed gate",
     .algorithm = "Thesis ch. 2.2.5: the cores go through the MM to gain speed, then meet closed gates; the\n"
         "momentum they give the shell throws it into the air.  Here: Step 1, Step 2, then the spin-up:\n"
         "gates II and all four ports pushing (two behind inject, two ahead suck) so the core circles the\n"
         "ring for 4 s; then, when the junction ahead of the core stands 0 to 0.5 rad below the\n"
         "horizontal on the side the core climbs (gravity sensor), its gate closes (I) and the core runs\n"
         "into the splitter moving upwards.  The height is the IMU's dead reckoning (the vertical specific\n"
         "force less g, integrated twice).  It lifts the shell from p_supply = p_suction = 7 kPa (4.8 mm\n"
         "at 10 kPa; docs/gaits.md).",
     .states = jump_states, .nstates = NS(jump_states), .closed_loop = true},
    {.name = "stop", .help = "bring the ball to rest and the core to its equilibrium point",
     .algorithm = "Ports off and every gate II: the pressures fall with their time constant t_rise (no jolt), the\n"
         "core swings back to the equilibrium point J1 and friction brings the ball to rest; the gait ends\n"
         "when the IMU reads |rate| < 0.02 rad/s for 0.3 s.",
     .states = stop_states, .nstates = NS(stop_states), .closed_loop = true},
    {.name = NULL}, /* the end */
};

int gait_count(void)
{
    int n = 0;
    while (gait_defs[n].name)
        n++;
    return n;
}

const GaitDef *gait_find(const char *name)
{
    for (const GaitDef *d = gait_defs; d->name; d++)
        if (strcmp(d->name, name) == 0)
            return d;
    return NULL;
}

/* ---- the engine ------------------------------------------------------------------------------ */

typedef struct GaitRun {
    const GaitDef *def;       ///< NULL: none runs
    GaitOptions opt;
    int state;
    double t_enter;           ///< s, sim time the state began
    double t_last;            ///< s, sim time of the last tick (a reset goes back)
    unsigned long model_gen;  ///< the scene the settings went to (sim->model_gen; a rebuild re-applies them)
    bool seen_off;            ///< the awaited sensor read 0 since the state began
    double t_cond;            ///< s, since when a held condition (rest) has held, or -1
    int cycles, retries;
    bool coasting;
    double duty;              ///< the pushing states' valve duty now (opt.push, or the trim's output)
    double trim_i;            ///< the trim's integral part (duty)
    double rate_f;            ///< rad/s, the IMU rate low-passed for the trim
    double pwm_acc;           ///< the sigma-delta modulator's accumulator
    bool pwm_on;              ///< the pushing ports are on this step
    double lead_cap;          ///< forward/reverse: the duty the lead governor allows (0..1)
    double lead;              ///< rad, the core's lead ahead of the downward vertical at the last ring
    int held_port;            ///< forward/reverse: the port (table index) the core has just reached,
                              ///< held off until its ring reads 0, or -1
    unsigned rings;           ///< the ring bits at the last tick (J1..J4, then P1..P4)
    double t_start;           ///< s, sim time the gait began
    bool passed;              ///< jump spin-up: the junction ahead's ring has read 1 in this state
    double t_air;             ///< s, when the shell left the floor (jump), or -1
    double vz, hz, hz_max;    ///< jump: the IMU's dead reckoning of the shell's rise: m/s, m, m
    double jump_h, jump_t;
    char last[256];
    char why[128];            ///< what ended the last state (the trace, step gait)
    bool jump_weak;           ///< jump: the throw did not lift the shell (jump_too_weak said so)
} GaitRun;

static const int mirror_gate[GAIT_NJ] = {0, 3, 2, 1};
static const int mirror_port[GAIT_NJ] = {3, 2, 1, 0};

GaitRun *gait_run_new(void)
{
    return calloc(1, sizeof(GaitRun));
}

/* The push of a pushing mode with full valves, N: the port behind injecting p_supply and the one
 * ahead sucking p_suction, each through a quarter ring's half (air.h: p A exp(-L / AIR_ATT_LEN)),
 * the core midway between them. */
static double mode_push(const Robot *rb)
{
    double bore = M_PI * rb->rc * rb->rc, half = 0.25 * M_PI * rb->r;
    return bore * (rb->p_supply + rb->p_suction) * exp(-half / AIR_ATT_LEN);
}

/* Why the push must be capped (forward, reverse).  The air holds the core at its lead L against
 * its weight and zeta's drag on it, F = mc g sin L + zeta w / r (the core runs round the shell at
 * the rolling rate w); in steady rolling the weight's moment drives the ball against zeta, mc g r
 * sin L = zeta w, so F = 2 mc g sin L there.  No lead balances a push above mc g + zeta w / r: the
 * core is carried over the top, behind the contact point, and the ball slows, stalls and rolls back
 * (at 16 kPa 0.45 rad/s mean, at 20 kPa -0.15).  So the duty is capped at the push that holds the
 * core at GAIT_LEAD_CAP at the rate the IMU reads: from rest mc g sin L, rising as the ball speeds up;
 * a push the weight holds at full speed (below 2 mc g sin L) is left alone. */
static double push_cap(const Robot *rb, double rate)
{
    double weight = rb->mc * rb->g * sin(GAIT_LEAD_CAP), full = mode_push(rb);
    if (full <= 2.0 * weight) /* a push the weight holds at full speed: no cap (6 and 8 kPa as before) */
        return 1.0;
    double hold = weight + rb->zeta * fabs(rate) / rb->r;
    return full > hold ? hold / full : 1.0;
}

void gait_run_free(GaitRun *r)
{
    free(r);
}

void gait_reset(GaitRun *r)
{
    memset(r, 0, sizeof *r);
}

/* Sets a state's gates and ports (ports off instead when `coast`) through the commands' functions. */
static void apply_state(Sim *sim, GaitRun *r, bool coast)
{
    const GaitState *st = &r->def->states[r->state];
    char err[256];
    for (int j = 0; j < GAIT_NJ; j++) {
        int gj = r->def->mirror ? mirror_gate[j] : j, pj = r->def->mirror ? mirror_port[j] : j;
        if (st->gate[j] != K)
            sim_set_gate(sim, gj, (TnGate)st->gate[j], err, sizeof err);
        if (st->port[j] != KP)
            sim_set_port(sim, pj, (TnPort)(coast || j == r->held_port ? PO : st->port[j]), err, sizeof err);
    }
    r->model_gen = sim->model_gen;
}

/* Only the ports of the state (off when `off`): the valve pulses of the push level. */
static void apply_ports(Sim *sim, GaitRun *r, bool off)
{
    const GaitState *st = &r->def->states[r->state];
    char err[256];
    for (int j = 0; j < GAIT_NJ; j++) {
        int pj = r->def->mirror ? mirror_port[j] : j;
        if (st->port[j] != KP && st->port[j] != PO)
            sim_set_port(sim, pj, (TnPort)(off || j == r->held_port ? PO : st->port[j]), err, sizeof err);
    }
}

static void enter(Sim *sim, GaitRun *r, int state)
{
    r->state = state;
    r->t_enter = sim->t;
    r->seen_off = false;
    r->passed = false;
    r->t_cond = -1.0;
    r->coasting = false;
    r->held_port = -1;
    apply_state(sim, r, false);
}

/* Forward, reverse: the state after the core reached port `arrived` injects there.  The core is in
 * the port's ring, maybe not yet past the port: a slow core pushed there falls back behind the port,
 * whose injection then pushes it back against the gate closed behind it (at speed 0.42 the ball
 * stalled so and rolled back).  So below GAIT_HOLD_BELOW that port stays off, the suction ahead
 * drawing the core on, until its ring reads 0: the core has left it forwards. */
static void enter_after_port(Sim *sim, GaitRun *r, int state, int arrived, double rate)
{
    enter(sim, r, state);
    if (r->def->states == forward_states && arrived >= 0 && r->def->states[state].port[arrived] == PI &&
        fabs(rate) < GAIT_HOLD_BELOW) {
        r->held_port = arrived;
        apply_state(sim, r, false);
    }
}

static void finish(Sim *sim, GaitRun *r, const char *why)
{
    snprintf(r->last, sizeof r->last, "%s", why);
    (void)sim;
    r->def = NULL;
}

static bool sensor(const GaitRun *r, const SensorView *v, GaitExit x, int arg)
{
    if (x == GX_PORT)
        return v->port[r->def->mirror ? mirror_port[arg] : arg];
    return v->junction[r->def->mirror ? mirror_gate[arg] : arg];
}

static const char *exit_text(const GaitState *st, bool mirror, char *buf, size_t bufsz);

/* What ended state st: its exit condition as it held ("the ring at P2 reads 1"), or its timeout
 * after timed_out s (0: it did not time out). */
static void set_why(GaitRun *r, const GaitState *st, double timed_out)
{
    char buf[96];
    if (timed_out) {
        snprintf(r->why, sizeof r->why, "timeout after %g s (it waited %s)", timed_out,
                 exit_text(st, r->def->mirror, buf, sizeof buf));
        return;
    }
    const char *x = exit_text(st, r->def->mirror, buf, sizeof buf);
    if (strncmp(x, "until ", 6) == 0)
        x += 6;
    if (st->exit == GX_TIME)
        snprintf(r->why, sizeof r->why, "its time, %g s", st->val);
    else
        snprintf(r->why, sizeof r->why, "%s", x);
}

/* Does the state's exit condition hold now?  Reads only the sensors (and the clock). */
static bool exit_holds(Sim *sim, GaitRun *r, const SensorView *v)
{
    const GaitState *st = &r->def->states[r->state];
    double dt_state = sim->t - r->t_enter;
    switch (st->exit) {
    case GX_NEVER:
        return false;
    case GX_PORT:
    case GX_JUNCTION: {
        bool on = sensor(r, v, st->exit, st->arg);
        if (!on)
            r->seen_off = true;
        return on && (st->level || r->seen_off);
    }
    case GX_TIME:
        return dt_state >= st->val - 1e-9;
    case GX_REST: {
        bool ok = fabs(v->rate) < st->val; /* the core then hangs at the EP: it cannot rest elsewhere */
        if (!ok)
            r->t_cond = -1.0;
        else if (r->t_cond < 0.0)
            r->t_cond = sim->t;
        return ok && sim->t - r->t_cond >= 0.3 - 1e-9;
    }
    case GX_AIRBORNE: /* the IMU's dead reckoning (gait_tick) has the shell 0.1 mm up */
        if (r->hz > 1e-4) {
            r->t_air = sim->t;
            return true;
        }
        return false;
    case GX_LANDED: {
        /* back on the floor: the dead reckoning at 0, or (it may end a little above it: two-way
         * the shell came to rest 0.14 mm higher than it left) near it with the IMU reading the
         * floor's support, the vertical specific force above -g / 2 (in flight about -g), for
         * GAIT_LAND_S */
        double az = -(v->acc[0] * v->grav[0] + v->acc[1] * v->grav[1]) - sim->robot.g;
        bool support = r->hz < GAIT_LAND_NEAR && az > -0.5 * sim->robot.g;
        if (!support)
            r->t_cond = -1.0;
        else if (r->t_cond < 0.0)
            r->t_cond = sim->t;
        bool down = r->hz <= 0.0 || (support && sim->t - r->t_cond >= GAIT_LAND_S - 1e-9);
        if (down) {
            if (r->t_air >= 0.0) {
                double tf = (r->hz <= 0.0 ? sim->t : r->t_cond) - r->t_air;
                r->jump_t = tf;
                r->jump_h = r->hz_max;
                snprintf(r->last, sizeof r->last,
                         "gait jump: the shell rose %.1f mm and was %.3f s off the floor (IMU)", 1e3 * r->hz_max, tf);
            }
            return true;
        }
        return false;
    }
    }
    return false;
}

/* The lead governor (forward, reverse): each time the core reaches a circular sensor ring, the
 * ring's body angle and the gravity sensor give the core's angle ahead of the downward vertical
 * (in its direction of travel, in (-pi/2, 3 pi/2]: a core carried over the top reads as far
 * ahead).  The allowed duty moves by GAIT_LEAD_K per rad towards holding it at GAIT_LEAD.  Sensors
 * only: the rings and the gravity sensor. */
static void lead_governor(GaitRun *r, const SensorView *v)
{
    unsigned bits = 0;
    for (int j = 0; j < GAIT_NJ; j++)
        bits |= (v->junction[j] ? 1u : 0u) << j | (v->port[j] ? 1u : 0u) << (j + GAIT_NJ);
    unsigned rising = bits & ~r->rings;
    r->rings = bits;
    if (!rising)
        return;
    double down = sensors_down(v);
    for (int k = 0; k < 2 * GAIT_NJ; k++) {
        if (!(rising >> k & 1u))
            continue;
        /* J1 at 270 deg, P1 at 315 deg, J2 at 0 deg ... (docs/geometry.md section 2) */
        double beta = 1.5 * M_PI + (k < GAIT_NJ ? k : k - GAIT_NJ + 0.5) * 0.5 * M_PI;
        double lead = (r->def->mirror ? -1.0 : 1.0) * (beta - down);
        lead = fmod(lead + 0.5 * M_PI, 2.0 * M_PI);
        if (lead < 0.0)
            lead += 2.0 * M_PI;
        lead -= 0.5 * M_PI;
        r->lead = lead;
        r->lead_cap = fmin(1.0, fmax(0.1, r->lead_cap + GAIT_LEAD_K * (GAIT_LEAD - lead)));
    }
}

/* The jump's throw (sensors only): in spin-up state k (the core between P(k+1) and P(k+2)) the
 * junction ahead is J(k+2) until its ring reads 1; its world angle, counter-clockwise from +x, is
 * its body angle turned by the shell's angle, which the gravity sensor gives.  True: the throw
 * state for that junction was entered. */
static bool jump_throw(Sim *sim, GaitRun *r, const SensorView *v)
{
    int k = r->state - 2;
    if (k < 0 || k > 3 || sim->t - r->t_start < JUMP_SPIN_S)
        return false;
    int j = (k + 1) % GAIT_NJ;
    if (v->junction[j])
        r->passed = true;
    if (r->passed)
        return false;
    double down = sensors_down(v);  /* -pi/2 + (the shell's angle) ... */
    double a = (1.5 * M_PI + 0.5 * M_PI * j) - 0.5 * M_PI - down; /* ... so this is J's world angle */
    a = remainder(a, 2.0 * M_PI);
    if (a < JUMP_WIN_LO || a > JUMP_WIN_HI)
        return false;
    enter(sim, r, JUMP_THROW + j);
    return true;
}

/* The throw did not lift the shell: the push could not carry the core round the ring over the top,
 * so it met the closed gate moving sideways, not upwards.  Says so, and what push would: on the
 * default robot (1 kg core) 7 kPa is the least that lifts it (0.17 mm) and 10 kPa throws it 4.8 mm;
 * the push needed grows with the core's weight, about as its power 0.6 (measured: a 0.7 kg core lifts
 * from 6 kPa, 1.3 kg from 8-9). */
static void jump_too_weak(Sim *sim, GaitRun *r)
{
    const Robot *rb = &sim->robot;
    /* measured thresholds grow about as the weight to the power 0.6 */
    double w = pow(rb->mc * rb->g / (1.0 * 9.8), 0.6), p = 0.5 * (rb->p_supply + rb->p_suction);
    double least = fmax(ceil(14.0 * w) / 2.0, 0.5 * floor(2e-3 * p) + 0.5), good = fmax(ceil(20.0 * w) / 2.0, least + 2.0);
    snprintf(r->last, sizeof r->last,
             "gait jump: the shell did not leave the floor: at %.3g kPa the core cannot circle the ring over the "
             "top, so the closed gate cannot throw it upwards; p_supply = p_suction of about %.3g kPa would "
             "(%.3g kPa at least)",
             1e-3 * p, good, least);
    r->jump_weak = true;
    warn_once(&sim->warn, WARN_JUMP_WEAK, "%s", r->last);
}

void gait_tick(GaitRun *r, Sim *sim)
{
    if (!r || !r->def)
        return;
    if (!sim_has_gates(sim) || sim->t < r->t_last - 1e-12) {
        finish(sim, r, "gait: stopped (the model was switched or reset)");
        return;
    }
    r->t_last = sim->t;
    if (sim->model_gen != r->model_gen) /* the scene was rebuilt: gates II, ports O again */
    {
        apply_state(sim, r, false);
        r->coasting = false; /* the push level re-pulses from here */
    }
    SensorView v;
    sim_sensor_view(sim, &v);
    const GaitState *st = &r->def->states[r->state];
    /* two-way the 3D shell carries the core: the view's gravity sensor is then its (sensors_down) */
    if (r->def->states == forward_states)
        lead_governor(r, &v);
    if (r->def->states == jump_states && jump_throw(sim, r, &v)) {
        snprintf(r->why, sizeof r->why, "the junction ahead of the core came into the throw window (gravity sensor)");
        return;
    }
    if (st->exit == GX_AIRBORNE || st->exit == GX_LANDED) {
        /* dead reckoning on the IMU: the vertical acceleration is the specific force against
         * gravity's direction (the gravity sensor) less g, integrated twice from the throw; the
         * floor stops it at 0 */
        double dt = sim->cfg.dt, g = sim->robot.g;
        double az = -(v.acc[0] * v.grav[0] + v.acc[1] * v.grav[1]) - g;
        r->vz += az * dt;
        r->hz += r->vz * dt;
        if (r->hz <= 0.0 && st->exit == GX_AIRBORNE) {
            r->hz = 0.0;
            r->vz = fmax(r->vz, 0.0);
        }
        r->hz_max = fmax(r->hz_max, r->hz);
    }
    /* the push level: the pushing states' valves are pulsed with duty r->duty by a sigma-delta
     * modulator at the physics step; the ports' pressures follow with t_rise (30 ms), so the core
     * feels duty * p_supply (and duty * p_suction) with a ripple of about dt / t_rise.  With
     * `speed S` a PI trim on the IMU rate (low-passed over 0.5 s) sets the duty. */
    bool fwd = r->def->states == forward_states;
    double cap = fwd ? fmin(r->lead_cap, push_cap(&sim->robot, v.rate)) : 1.0;
    if (r->held_port >= 0 && !sensor(r, &v, GX_PORT, r->held_port)) { /* the core has left the ring */
        r->held_port = -1;
        apply_ports(sim, r, r->coasting && !r->pwm_on);
    }
    if (r->opt.speed > 0.0) {
        double dt = sim->cfg.dt, e;
        r->rate_f += (fabs(v.rate) - r->rate_f) * fmin(1.0, dt / 0.5);
        e = r->opt.speed - r->rate_f;
        r->trim_i = fmin(cap, fmax(0.0, r->trim_i + GAIT_TRIM_KI * e * dt)); /* no wind-up above the cap */
        r->duty = fmin(1.0, fmax(0.0, r->trim_i + GAIT_TRIM_KP * e));
    }
    double duty = fmin(r->duty, cap);
    if (st->coast && duty < 1.0) {
        r->pwm_acc += duty;
        bool on = r->pwm_acc >= 1.0;
        if (on)
            r->pwm_acc -= 1.0;
        if (on != r->pwm_on || !r->coasting) {
            r->pwm_on = on;
            r->coasting = true;
            apply_ports(sim, r, !on);
        }
    } else if (r->coasting) {
        r->coasting = false;
        r->pwm_on = true;
        apply_ports(sim, r, false);
    }
    if (exit_holds(sim, r, &v)) {
        set_why(r, st, 0.0);
        if (st->cycle_end) {
            r->cycles++;
            r->retries = 0;
            if (r->opt.cycles > 0 && r->cycles >= r->opt.cycles) {
                char why[128];
                snprintf(why, sizeof why, "gait %s: %d cycle%s done; stopping", r->def->name, r->cycles,
                         r->cycles == 1 ? "" : "s");
                const GaitDef *stop = gait_find("stop");
                r->def = stop;
                r->opt = (GaitOptions){0};
                enter(sim, r, 0);
                snprintf(r->last, sizeof r->last, "%s", why);
                return;
            }
        }
        if (st->next == GAIT_DONE) {
            char why[sizeof r->last];
            if (r->jump_weak) /* keep why it did not lift */
                snprintf(why, sizeof why, "%s", r->last);
            else if (r->jump_t > 0.0) /* keep what the jump measured */
                snprintf(why, sizeof why, "%.240s; done", r->last);
            else
                snprintf(why, sizeof why, "gait %s: done", r->def->name);
            finish(sim, r, why);
            return;
        }
        enter_after_port(sim, r, st->next, st->exit == GX_PORT ? st->arg : -1, v.rate);
        return;
    }
    /* trimmed to a low speed, a step takes a quarter turn at that speed: its timeout grows to fit */
    double timeout = st->timeout;
    if (fwd && st->coast && r->opt.speed > 0.0)
        timeout = fmax(timeout, GAIT_SLOW_MARGIN * 0.5 * M_PI / r->opt.speed);
    if (timeout > 0.0 && sim->t - r->t_enter >= timeout - 1e-9) {
        set_why(r, st, timeout);
        if (r->def->states == jump_states && st->exit == GX_AIRBORNE)
            jump_too_weak(sim, r);
        if (st->on_timeout == GAIT_DONE) {
            char why[256];
            snprintf(why, sizeof why, "gait %s: %s did not end within %g s; gait ended", r->def->name, st->name,
                     timeout);
            finish(sim, r, why);
        } else if (st->on_timeout == GAIT_RETRY) {
            r->retries++;
            if (r->retries > r->def->max_retries) {
                char why[256];
                snprintf(why, sizeof why,
                         "gait %s: gave up: %s did not reach its sensor within %g s, %d times in a row (weak push "
                         "or too much friction); ports off",
                         r->def->name, st->name, timeout, r->retries);
                const GaitDef *stop = gait_find("stop");
                r->def = stop;
                r->opt = (GaitOptions){0};
                enter(sim, r, 0);
                snprintf(r->last, sizeof r->last, "%s", why);
                return;
            }
            snprintf(r->last, sizeof r->last, "gait %s: %s timed out: repeating the cycle (%d of %d)", r->def->name,
                     st->name, r->retries, r->def->max_retries);
            enter(sim, r, r->def->retry_state);
        } else {
            enter(sim, r, st->on_timeout == GAIT_NEXT ? st->next : st->on_timeout);
        }
    }
}

int gait_start(GaitRun *r, Sim *sim, const char *name, const GaitOptions *opt, char *err, size_t errsz)
{
    const GaitDef *d = gait_find(name);
    if (!d) {
        size_t n = (size_t)snprintf(err, errsz, "gait: unknown gait '%s' (gaits:", name);
        for (const GaitDef *e = gait_defs; e->name && n < errsz; e++)
            n += (size_t)snprintf(err + n, errsz - n, " %s", e->name);
        if (n < errsz)
            snprintf(err + n, errsz - n, ")");
        return -1;
    }
    if (!sim_has_gates(sim)) {
        const ModelOps *with = sim_model_with(MODEL_HAS_TUBES); /* the models that have them */
        snprintf(err, errsz, "gait %s: the %s model has no gates or ports: gaits need `model %s`", name,
                 sim->model->name, with ? with->name : "...");
        return -1;
    }
    if (opt && (opt->cycles < 0 || !(opt->speed >= 0.0) || opt->speed > 100.0 || !(opt->push >= 0.0) ||
                opt->push > 1.0)) {
        snprintf(err, errsz, "gait %s: cycles must be >= 0, speed in [0, 100] rad/s and push in (0, 1]", name);
        return -1;
    }
    r->def = d;
    r->opt = opt ? *opt : (GaitOptions){0};
    r->cycles = r->retries = 0;
    r->duty = r->opt.push > 0.0 ? r->opt.push : 1.0;
    r->trim_i = r->duty;
    r->held_port = -1;
    if (r->opt.speed > 0.0 && d->states == forward_states) {
        /* the trim starts where the steady state needs it: F = 2 zeta S / r (push_cap's balance) */
        double need = 2.0 * sim->robot.zeta * r->opt.speed / sim->robot.r / mode_push(&sim->robot);
        r->trim_i = fmin(r->duty, fmax(0.02, need));
    }
    r->rate_f = 0.0;
    r->pwm_acc = 0.0;
    r->pwm_on = true;
    r->lead_cap = 1.0;
    r->lead = 0.0;
    r->rings = 0;
    r->t_start = sim->t;
    r->t_last = sim->t;
    r->t_air = -1.0;
    r->vz = r->hz = r->hz_max = 0.0;
    r->jump_h = r->jump_t = 0.0;
    r->jump_weak = false;
    r->last[0] = '\0';
    snprintf(r->why, sizeof r->why, "gait %s started", name);
    enter(sim, r, 0);
    return 0;
}

int gait_start_args(GaitRun *r, Sim *sim, int argc, char **argv, char *err, size_t errsz)
{
    GaitOptions opt = {0};
    for (int i = 1; i < argc; i += 2) {
        if (i + 1 >= argc ||
            (strcmp(argv[i], "cycles") != 0 && strcmp(argv[i], "speed") != 0 && strcmp(argv[i], "push") != 0)) {
            snprintf(err, errsz, "usage: gait NAME [cycles N] [speed S] [push P]  ('%s' is not an option)", argv[i]);
            return -1;
        }
        char *end;
        double v = strtod(argv[i + 1], &end);
        if (end == argv[i + 1] || *end != '\0' || !isfinite(v)) {
            snprintf(err, errsz, "%s: '%s' is not a finite number", argv[i], argv[i + 1]);
            return -1;
        }
        if (strcmp(argv[i], "cycles") == 0) {
            if (v < 0.0 || v > 1e6 || v != floor(v)) {
                snprintf(err, errsz, "gait: cycles %s is not a whole number in [0, 1e6]", argv[i + 1]);
                return -1;
            }
            opt.cycles = (int)v;
        } else if (strcmp(argv[i], "push") == 0) {
            if (!(v > 0.0 && v <= 1.0)) {
                snprintf(err, errsz, "gait: push %s is outside (0, 1] (a fraction of the supply)", argv[i + 1]);
                return -1;
            }
            opt.push = v;
        } else {
            if (v < 0.0 || v > 100.0) {
                snprintf(err, errsz, "gait: speed %s is outside [0, 100] rad/s", argv[i + 1]);
                return -1;
            }
            opt.speed = v;
        }
    }
    return gait_start(r, sim, argv[0], &opt, err, errsz);
}

void gait_cancel(GaitRun *r)
{
    if (r)
        r->def = NULL;
}

void gait_end(GaitRun *r, const char *why)
{
    if (r && r->def) {
        char msg[sizeof r->last];
        snprintf(msg, sizeof msg, "gait %s: stopped: %s", r->def->name, why);
        finish(NULL, r, msg);
    }
}

int gait_set_speed(GaitRun *r, double speed, char *err, size_t errsz)
{
    if (!r || !r->def || r->def->states != forward_states) {
        snprintf(err, errsz, "drive speed: the forward or reverse gait must run (W or S starts it)");
        return -1;
    }
    if (!(speed >= 0.0 && speed <= 100.0)) {
        snprintf(err, errsz, "drive speed: %g is outside [0, 100] rad/s", speed);
        return -1;
    }
    if (r->opt.speed <= 0.0 && speed > 0.0) { /* the trim starts from the duty now */
        r->trim_i = fmin(r->duty, r->lead_cap);
        r->rate_f = speed;
    }
    if (speed <= 0.0)
        r->duty = r->opt.push > 0.0 ? r->opt.push : 1.0;
    r->opt.speed = speed;
    return 0;
}

void gait_status(const GaitRun *r, const Sim *sim, GaitStatus *st)
{
    memset(st, 0, sizeof *st);
    st->last = st->why = "";
    if (!r)
        return;
    st->last = r->last;
    st->why = r->why;
    st->jump_h = r->jump_h;
    st->jump_t = r->jump_t;
    if (!r->def)
        return;
    st->def = r->def;
    st->index = (int)(r->def - gait_defs) + 1;
    st->state = r->state;
    st->mode = r->def->states[r->state].mode;
    st->cycles = r->cycles;
    st->retries = r->retries;
    st->t_state = sim->t - r->t_enter;
    st->coasting = r->coasting;
    st->push = fmin(r->duty, r->lead_cap);
    st->speed = r->opt.speed;
}

void gait_describe(const GaitRun *r, const Sim *sim, char *buf, size_t bufsz)
{
    GaitStatus st;
    gait_status(r, sim, &st);
    if (!st.def) {
        snprintf(buf, bufsz, "no gait runs%s%s", st.last[0] ? "; last: " : "", st.last);
        return;
    }
    const GaitState *s = &st.def->states[st.state];
    char mode[32] = "";
    if (st.mode)
        snprintf(mode, sizeof mode, ", Table 2.2 mode %c", gait_mode_letters[st.mode - 1]);
    char push[48] = "";
    if (st.push < 1.0)
        snprintf(push, sizeof push, ", push %.0f %%", 100.0 * st.push);
    snprintf(buf, bufsz, "gait %s: %s (%.2f s in it%s), %d cycle%s done%s%s%s%s", st.def->name, s->name, st.t_state,
             mode, st.cycles, st.cycles == 1 ? "" : "s", st.retries ? ", repeating" : "", push,
             st.last[0] ? "; last: " : "", st.last);
}

static const char *exit_text(const GaitState *st, bool mirror, char *buf, size_t bufsz)
{
    int a = st->arg;
    switch (st->exit) {
    case GX_NEVER:
        return "holds";
    case GX_PORT:
        snprintf(buf, bufsz, "until the ring at P%d reads 1", (mirror ? mirror_port[a] : a) + 1);
        return buf;
    case GX_JUNCTION:
        snprintf(buf, bufsz, "until the ring at J%d reads 1", (mirror ? mirror_gate[a] : a) + 1);
        return buf;
    case GX_TIME:
        snprintf(buf, bufsz, "for %g s", st->val);
        return buf;
    case GX_REST:
        snprintf(buf, bufsz, "until |IMU rate| < %g rad/s for 0.3 s", st->val);
        return buf;
    case GX_AIRBORNE:
        return "until the IMU's dead reckoning has the shell 0.1 mm off the floor";
    case GX_LANDED:
        return "until the IMU's dead reckoning has the shell back on the floor";
    }
    return "?";
}

bool gait_exit_sensor(const GaitDef *d, const GaitState *st, int *index, bool *port)
{
    if (st->exit != GX_PORT && st->exit != GX_JUNCTION)
        return false;
    *port = st->exit == GX_PORT;
    *index = d->mirror ? (*port ? mirror_port[st->arg] : mirror_gate[st->arg]) : st->arg;
    return true;
}

void gait_exit_short(const GaitDef *d, const GaitState *st, char *buf, size_t bufsz)
{
    int k;
    bool port;
    if (gait_exit_sensor(d, st, &k, &port)) {
        snprintf(buf, bufsz, "until %c%d lights", port ? 'P' : 'J', k + 1);
        return;
    }
    switch (st->exit) {
    case GX_TIME: snprintf(buf, bufsz, "for %g s", st->val); break;
    case GX_REST: snprintf(buf, bufsz, "until at rest"); break;
    case GX_AIRBORNE: snprintf(buf, bufsz, "until airborne"); break;
    case GX_LANDED: snprintf(buf, bufsz, "until landed"); break;
    default: snprintf(buf, bufsz, "holds"); break;
    }
}

void gait_state_name(const GaitDef *d, const GaitState *st, char *buf, size_t bufsz)
{
    snprintf(buf, bufsz, "%s", st->name);
    if (!d->mirror)
        return;
    for (char *p = buf; p[0] && p[1]; p++) {
        bool g = p[0] == 'G' || p[0] == 'J', port = p[0] == 'P';
        if ((g || port) && p[1] >= '1' && p[1] <= '4' && !(p[2] >= '0' && p[2] <= '9') &&
            (p == buf || !((p[-1] >= 'A' && p[-1] <= 'Z') || (p[-1] >= 'a' && p[-1] <= 'z')))) {
            int k = p[1] - '1';
            p[1] = (char)('1' + (port ? mirror_port[k] : mirror_gate[k]));
            p++;
        }
    }
}

void gait_table_row(const GaitDef *d, int mode, const char *gate[GAIT_NJ], const char *port[GAIT_NJ])
{
    const GaitTableRow *t = &gait_table22[mode >= 1 && mode <= 5 ? mode - 1 : 0];
    for (int k = 0; k < GAIT_NJ; k++) {
        gate[k] = tn_gate_fn_name(t->gate[d && d->mirror ? mirror_gate[k] : k]); /* mirrors: own inverses */
        port[k] = tn_port_mode_name(t->port[d && d->mirror ? mirror_port[k] : k]);
    }
}

int gait_explain(const char *name, char *buf, size_t bufsz, char *err, size_t errsz)
{
    const GaitDef *d = gait_find(name);
    if (!d) {
        snprintf(err, errsz, "gait explain: unknown gait '%s'", name);
        return -1;
    }
    size_t n = 0;
#define ADD(...)                                                                                                    \
    do {                                                                                                            \
        if (n < bufsz)                                                                                              \
            n += (size_t)snprintf(buf + n, bufsz - n, __VA_ARGS__);                                                 \
    } while (0)
    ADD("gait %s (%d): %s\n%s\nStates (%s):\n", d->name, (int)(d - gait_defs) + 1, d->help, d->algorithm,
        d->closed_loop ? "closed loop: the exits read only the sensors" : "open loop: the exits read only the clock");
    for (int i = 0; i < d->nstates; i++) {
        const GaitState *st = &d->states[i];
        char g[64] = "", p[64] = "", ex[128];
        size_t gn = 0, pn = 0;
        /* print in G1..G4 / P1..P4 order, after mirroring */
        for (int k = 0; k < GAIT_NJ; k++) {
            int j = k, pjx = k;
            if (d->mirror) {
                j = mirror_gate[k]; /* its own inverse */
                pjx = mirror_port[k];
            }
            gn += (size_t)snprintf(g + gn, sizeof g - gn, "%s%s", k ? " " : "", st->gate[j] ? tn_gate_fn_name(st->gate[j]) : "-");
            pn += (size_t)snprintf(p + pn, sizeof p - pn, "%s%s", k ? " " : "",
                                   st->port[pjx] >= 0 ? tn_port_mode_name(st->port[pjx]) : "-");
        }
        ADD("  %d. %s%s%c%s\n       gates %s  ports %s  %s; %s", i + 1, st->name, st->mode ? "  [mode " : "",
            st->mode ? gait_mode_letters[st->mode - 1] : ' ', st->mode ? "]" : "", g, p, exit_text(st, d->mirror, ex, sizeof ex),
            st->does);
        if (st->timeout > 0.0)
            ADD("; after %g s: %s", st->timeout,
                st->on_timeout == GAIT_RETRY ? "repeat the cycle" : st->on_timeout == GAIT_DONE ? "end" : "go on");
        ADD("\n");
    }
    if (d->shows_table) {
        ADD("Table 2.2 (thesis), gates G1-G4, ports P1-P4, core:\n");
        for (int m = 0; m < 5; m++) {
            const GaitTableRow *t = &gait_table22[m];
            ADD("  %c  %-3s %-3s %-3s %-3s  %s %s %s %s  %s\n", t->mode, tn_gate_fn_name(t->gate[0]),
                tn_gate_fn_name(t->gate[1]), tn_gate_fn_name(t->gate[2]), tn_gate_fn_name(t->gate[3]),
                tn_port_mode_name(t->port[0]), tn_port_mode_name(t->port[1]), tn_port_mode_name(t->port[2]),
                tn_port_mode_name(t->port[3]), t->core);
        }
        ADD("Our reading: a, b, c as given (the core driven P1 -> P2 -> P3 -> P1); d (GB) and e (EP) as the repeat\n"
            "of a delayed step: d releases the core with J3, J4 closed, e lets it back to J1 (docs/gaits.md).%s\n",
            d->mirror ? "\nMirrored for reverse: G2 <-> G4, P1 <-> P4, P2 <-> P3." : "");
    }
#undef ADD
    return 0;
}

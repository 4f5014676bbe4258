/* Gaits (thesis ch. 2.2, SPEC 4, docs/gaits.md): table-driven state machines on the tube model.
 *
 * A gait is a table of states named as the thesis names them (Step 1..Step 6 of the forward
 * algorithm of ch. 2.2.1, cycle modes a-e of Table 2.2).  Each state sets the four gates and the
 * four ports through the typed actuators sim_set_gate / sim_set_port (the functions behind the
 * `gate` and `port` commands, so nothing bypasses their validation) and names its exit condition.
 * Exit conditions read ONLY a SensorView (sim_sensor_view): the circular sensor bits, the IMU and
 * the gravity sensor, never the true state.  The open-loop gait (`forward-timed`) reads only the clock.
 *
 * The engine's state is a GaitRun, owned by the gaits layer (gaits.h), which ticks it once per
 * physics step before the model from the simulation's control hook.  Nothing here knows the
 * turning gaits (gait_turn.h uses this engine for its forwarder core, not the other way). */
#ifndef RR_GAIT_H
#define RR_GAIT_H

#include <stdbool.h>
#include <stddef.h>

#include "sensors.h"
#include "sim.h"

#define GAIT_NJ SENSOR_NJ ///< gates, ports, junction and port sensors

/// How a state ends.
typedef enum GaitExit {
    GX_NEVER = 0, ///< holds until another gait command
    GX_PORT,      ///< the ring at port `arg` reads 1 (rising: it must read 0 first in the state)
    GX_JUNCTION,  ///< the ring at junction `arg` reads 1 (rising)
    GX_TIME,      ///< `val` seconds in the state (the open-loop gait; and settling waits)
    GX_REST,      ///< ball at rest (|IMU rate| < val for 0.3 s): the core hangs at its EP
    GX_AIRBORNE,  ///< the IMU's dead reckoning (vertical specific force less g, integrated twice from
                  ///< the state's start) has the shell 0.1 mm off the floor
    GX_LANDED,    ///< that dead reckoning has the shell back on the floor
} GaitExit;

/// Where a state goes when its timeout runs out.
enum { GAIT_NEXT = -1, GAIT_RETRY = -2, GAIT_DONE = -3 };

/// One state of a gait.  Gate functions 1..3 (I, II, III), 0: leave as it is; port modes 0..3
/// (O, S, I, T), -1: leave.  Indices are body-fixed (G1..G4, P1..P4); the reverse gait mirrors them.
typedef struct GaitState {
    const char *name;       ///< as the thesis names it, e.g. "Step 3: MM alpha (mode a)"
    const char *does;       ///< one line for `gait explain`
    int step;               ///< the thesis's step number, 1..6 (0: not one of its steps)
    int mode;               ///< Table 2.2 row: 1..5 for a..e, 0 none
    signed char gate[GAIT_NJ];
    signed char port[GAIT_NJ];
    GaitExit exit;
    int arg;                ///< sensor index for GX_PORT / GX_JUNCTION
    double val;             ///< s for GX_TIME, rad/s for GX_REST
    int next;               ///< the state after this one (index); GAIT_DONE: the gait ends
    double timeout;         ///< s in the state before `on_timeout` (0: none)
    int on_timeout;         ///< GAIT_NEXT, GAIT_RETRY (back to the retry state) or a state index
    bool cycle_end;         ///< leaving it completes a cycle (counted for `cycles N`)
    bool coast;             ///< the speed governor may switch this state's ports off
    bool level;             ///< GX_PORT / GX_JUNCTION: the sensor reading 1 suffices (no rising edge)
} GaitState;

/// A gait: its states and what `gait explain` prints.
typedef struct GaitDef {
    const char *name;
    const char *help;        ///< one line
    const char *algorithm;   ///< the thesis's steps and our reading, several lines
    const GaitState *states;
    int nstates;
    int retry_state;         ///< where a timed-out step repeats the cycle from
    int max_retries;         ///< consecutive retries before the gait gives up
    bool mirror;             ///< reverse: G2 <-> G4, P1 <-> P4, P2 <-> P3 (and their sensors)
    bool closed_loop;        ///< reads sensors (false: the timed gait)
    bool shows_table;        ///< follows Table 2.2 (the panel shows it)
} GaitDef;

/// The gaits, ended by a row with name == NULL.  Index + 1 is the telemetry column `gait`.
extern const GaitDef gait_defs[];
/// Number of rows of gait_defs.
int gait_count(void);
const GaitDef *gait_find(const char *name);

/// Table 2.2 as the thesis gives it (rows a..e): gate functions, port modes (names: tubenet.h's
/// tn_gate_fn_name, tn_port_mode_name) and the core's location, for `gait explain` and the dashboard.
typedef struct GaitTableRow {
    char mode;
    TnGate gate[GAIT_NJ];
    TnPort port[GAIT_NJ];
    const char *core;
} GaitTableRow;
extern const GaitTableRow gait_table22[5];
/// "abcde": mode letters (mode m, 1..5, is gait_mode_letters[m - 1]).
extern const char gait_mode_letters[];

/// Options of `gait NAME [cycles N] [speed S] [push P]`.
typedef struct GaitOptions {
    int cycles;     ///< 0: run until stopped
    double speed;   ///< rad/s, target of the push trim on the IMU rate (0: none, the push stays at `push`)
    double push;    ///< push level of the pushing states' ports, a duty in (0, 1] of the valves (0: 1)
} GaitOptions;

/// The engine's state: one gait at a time (or none).
typedef struct GaitRun GaitRun;
GaitRun *gait_run_new(void);
void gait_run_free(GaitRun *r);

/// Starts gait NAME now (replacing any that runs).  Needs `model tubes`.  Returns 0, or -1 with a
/// message and nothing changed.
int gait_start(GaitRun *r, Sim *sim, const char *name, const GaitOptions *opt, char *err, size_t errsz);
/// `gait NAME [cycles N] [speed S] [push P]`: argv[0] the name, then the options.  As gait_start.
int gait_start_args(GaitRun *r, Sim *sim, int argc, char **argv, char *err, size_t errsz);
/// Ends any gait at once, leaving gates and ports as they are (model rebuilt, tests).
void gait_cancel(GaitRun *r);
/// Ends the gait that runs, if any; its last message (`gait` shows it) "gait NAME: stopped: WHY".
void gait_end(GaitRun *r, const char *why);
/// Back to no gait and no history (sim_reset).
void gait_reset(GaitRun *r);
/// One physics step of the engine: reads the sensors, advances the state, sets gates and ports.
void gait_tick(GaitRun *r, Sim *sim);

/// What runs now, for telemetry and the dashboard.
typedef struct GaitStatus {
    const GaitDef *def; ///< NULL: none
    int index;          ///< 1-based gait number (0 none)
    int state;          ///< state index in def->states
    int mode;           ///< Table 2.2 row 1..5, 0 none
    int cycles;         ///< cycles completed
    int retries;        ///< consecutive retries now
    double t_state;     ///< s in the current state
    bool coasting;      ///< the push is below full (push < 1: the valves are pulsed)
    double push;        ///< the pushing states' duty now, 0..1 (the trim's output when `speed` is set)
    double speed;       ///< rad/s, the `speed` set point (0: none, full push)
    /// jump: the highest the shell's lowest point rose above the floor (the IMU's dead reckoning),
    /// m; and the time it was off the floor, s
    double jump_h, jump_t;
    const char *last;   ///< the last message (gave up, finished), or ""
    const char *why;    ///< what ended the state before this one ("the ring at P2 read 1", a timeout), or ""
} GaitStatus;

/// Forward, reverse: a new `speed` set point now (0: full push), the gait going on where it is.
/// Returns 0, or -1 with a message when neither runs.
int gait_set_speed(GaitRun *r, double speed, char *err, size_t errsz);
/// What r runs now (r may be NULL: none).
void gait_status(const GaitRun *r, const Sim *sim, GaitStatus *st);
/// A status line for `gait` alone.
void gait_describe(const GaitRun *r, const Sim *sim, char *buf, size_t bufsz);
/// The sensor state ST of gait D waits on, body-fixed after mirroring: its index 0..3 in
/// *INDEX and *PORT true for a port ring (P1..P4), false for a junction ring (J1..J4).  Returns
/// false when the exit reads no ring (time, rest, airborne...).
bool gait_exit_sensor(const GaitDef *d, const GaitState *st, int *index, bool *port);
/// How state ST of gait D ends, short ("until P2 lights", "for 0.3 s"), mirrored for reverse.
void gait_exit_short(const GaitDef *d, const GaitState *st, char *buf, size_t bufsz);
/// Table 2.2's row for MODE (1..5) as gait D applies it: for a mirrored gait (reverse) the
/// columns G1..G4 and P1..P4 are the forward row's mirrored, so they read as the valves are set.
void gait_table_row(const GaitDef *d, int mode, const char *gate[GAIT_NJ], const char *port[GAIT_NJ]);
/// State ST's name as gait D runs it: for a mirrored gait (reverse) the gates, ports and rings it
/// names are mirrored too ("P1 -> P2" reads "P4 -> P3"), so the name matches the valves.
void gait_state_name(const GaitDef *d, const GaitState *st, char *buf, size_t bufsz);
/// `gait explain NAME` text.  Returns 0, or -1 with a message.
int gait_explain(const char *name, char *buf, size_t bufsz, char *err, size_t errsz);


#endif

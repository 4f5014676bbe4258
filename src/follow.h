/* Watching a run for the teacher (issue 13 section 4): breakpoints (`pause when EXPR`), stepping to
 * the next gait state change (`step gait`) and the gait trace (`gait trace on|off`).  Whoever steps
 * the physics (the interpreter's run/wait, the dashboard's free run) calls follow_after_step after
 * each step; the front end decides what a hit does (the dashboard pauses, a headless run stops).
 * It watches a Sim and knows no commands: the commands that set it up are rows of cmd.c's table,
 * and its trace lines go out through the print hook it was given (follow_init). */
#ifndef RR_FOLLOW_H
#define RR_FOLLOW_H

#include <stdbool.h>
#include <stddef.h>

#include "sim.h"

#define FOLLOW_MAX 8        ///< breakpoints at once
#define FOLLOW_EXPR_LEN 256 ///< bytes of a breakpoint's expression

typedef enum FollowHit {
    FOLLOW_NONE = 0,
    FOLLOW_BREAK = 1, ///< a `pause when` expression became true: Follow.msg says which
    FOLLOW_GAIT = 2,  ///< `step gait` was armed and the gait changed state: Follow.msg has the change
} FollowHit;

/// Where the gaits were when last looked at (the planar engine's gait and state, the turning gait
/// and its step), for telling a state change.
typedef struct FollowGaitPoint {
    const void *def;        ///< the planar gait's GaitDef, NULL none
    int state, mode, step;  ///< its state index, Table 2.2 mode, thesis step
    double t_state;         ///< s in the state (going back: re-entered)
    const char *tname;      ///< the turning gait, NULL none
    int tstep;              ///< its step, 0-based
    const char *tstep_name;
    const char *why;        ///< what ended the planar gait's last state
    double t;               ///< s, the simulated time it was taken (going back: a reset)
} FollowGaitPoint;

/// Where the trace lines go: one line, no newline (cmd_print_info prints through a CmdCtx).
typedef void (*FollowPrint)(void *user, const char *line);

typedef struct Follow {
    int n;                              ///< breakpoints set
    char expr[FOLLOW_MAX][FOLLOW_EXPR_LEN];
    bool was[FOLLOW_MAX];                ///< its value after the last step: it fires on false -> true
    bool gait_armed;                    ///< `step gait`: hit at the next gait state change
    bool armed_turn;                    ///< ... of the turning gait (one ran when it was armed)
    bool trace;                         ///< `gait trace on`: print every state change
    FollowGaitPoint seen;                ///< the gaits at the last look (trace and step gait)
    FollowHit last;                      ///< the last hit, for the front end (it clears it)
    char msg[600];                      ///< what the last hit was
    FollowPrint print;                  ///< the trace lines' way out (NULL: dropped)
    void *print_user;
} Follow;

/// Nothing set, trace off; the trace prints through PRINT(USER, line).
void follow_init(Follow *w, FollowPrint print, void *user);

/// `pause when EXPR`: adds a breakpoint (its value now is its start: it fires when it becomes true).
/// Returns 0, or -1 with a message (syntax, too many).
int follow_add(Follow *w, const Sim *sim, const char *expr, char *err, size_t errsz);

/// True while anything needs checking after each step.
bool follow_active(const Follow *w);

/// Arms `step gait` (the next state change of the planar or turning gait; one a command made since
/// the last step, such as starting the gait, is traced first and does not count).  Returns 0, or -1 with
/// a message when no gait runs.
int follow_arm_gait(Follow *w, const Sim *sim, char *err, size_t errsz);

/// After a physics step: prints the trace lines of new gait state changes (w->print) and checks
/// the breakpoints and an armed `step gait`.  A hit is also left in w->last.
FollowHit follow_after_step(Follow *w, const Sim *sim);

/// `gait trace on|off`: turning it off first prints a change made since the last step.
void follow_set_trace(Follow *w, const Sim *sim, bool on);

#endif

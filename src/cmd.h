/* The command table: one row per command, serving keys, the command line and macro files alike.
 * The dispatcher checks arity, resolves unambiguous prefixes, prints usage built from the table
 * and suggests the closest names for an unknown command. */
#ifndef RR_CMD_H
#define RR_CMD_H

#include <stdbool.h>
#include <stddef.h>

#include "sim.h"

typedef enum CmdStatus {
    CMD_OK = 0,
    CMD_EXPECT_FAILED = 1, ///< an `expect` did not hold (the macro goes on; exit status 1)
    CMD_BAD_INPUT = 2,     ///< bad command or argument: nothing changed (exit status 2)
    CMD_ADVANCE = 3,       ///< wants simulated time to pass: ctx->advance says how much
    CMD_QUIT = 4,          ///< stop the macro / leave the program
} CmdStatus;

typedef enum OutKind { OUT_INFO, OUT_ERROR } OutKind;

/// The longest command line (and macro file line), in characters.  A longer one is refused with
/// its length; every text a command keeps (an expression, echo's text) fits whole.
#define CMD_MAX_LINE 4000

typedef struct Interp Interp;
typedef struct CmdCtx CmdCtx;
typedef struct Follow Follow;

/// The macro interpreter as the commands reach it.  The table sits below the interpreter
/// (script.c dispatches each statement through it) and calls up only through these, which
/// interp_init fills (as sim reaches its controllers through SimControl): no include cycle.
typedef struct CmdInterpOps {
    /// The macro NAME, described ("a macro defined at FILE:LINE (N commands)") into buf when bufsz
    /// > 0; false when there is no such macro.
    bool (*macro_describe)(const Interp *in, const char *name, char *buf, size_t bufsz);
    /// `play FILE`: loads FILE to run before the next statement.  0, or -1 with the message in err.
    int (*play)(Interp *in, const char *path, char *err, size_t errsz);
} CmdInterpOps;

/// A request for simulated time to pass, filled by `run` and `wait`.
typedef struct CmdAdvance {
    double seconds;     ///< how long, s (with `until`: the timeout)
    bool until;         ///< stop early when `cond` holds
    char cond[CMD_MAX_LINE + 1]; ///< the condition, an expression (whole: never cut)
    bool gait;          ///< `step gait`: stop at the next gait state change (ctx->follow armed)
} CmdAdvance;

struct CmdCtx {
    Sim *sim;
    Interp *interp;                  ///< the interpreter running these commands (interp_init), or NULL
    const CmdInterpOps *interp_ops;  ///< how the commands reach it; NULL: no interpreter

    /// Where output goes: stdout/stderr headless, the message area in the dashboard.
    void (*print)(void *user, OutKind kind, const char *text);
    void *print_user;
    /// Breakpoints, `step gait` and the gait trace (follow.h), checked after every step; NULL: none.
    /// Its trace prints through this context when set up as follow_init(w, cmd_print_info, ctx).
    Follow *follow;
    /// Handed to the handlers a front end registered (cmd_register): the dashboard's Ui.
    void *ui_user;
    char err[1024];        ///< the message of the last CMD_BAD_INPUT / CMD_EXPECT_FAILED
    CmdAdvance advance;    ///< filled when a command returns CMD_ADVANCE
    bool sandbox;          ///< files only by plain names in the working directory (fuzzing): no '/', no '-'
    /// The file a front end is writing (the dashboard's recording, as `record` was given it), or
    /// NULL: `log` refuses to write it.
    const char *recording;
    double max_run_s;      ///< longest single `run`, s
    /// Called after each command that changed the simulation (not queries, not time passing)
    /// (its full name, its words) with the step count and dt it found: the dashboard's journal, which lets a recording
    /// replay exactly.  NULL: none.
    void (*journal)(void *user, const char *name, long steps_before, double dt_before, int argc, char **argv);
    void *journal_user;
    /// What `reset all` returns to: the robot and settings the session started with (the
    /// defaults, then --config and --set).  has_base false: the defaults.
    bool has_base;
    Robot base_robot;
    SimConfig base_cfg;
};

typedef CmdStatus (*CmdFn)(CmdCtx *ctx, int argc, char **argv);

enum {
    CMD_F_BLOCK = 1, ///< repeat / macro / end: structure, handled by the macro parser
    CMD_F_FILES = 2, ///< reads or writes the file its first argument names: confined in a sandbox
    CMD_F_UI = 4,    ///< belongs to the dashboard; headless it is accepted and does nothing
    CMD_F_STATE = 8, ///< changes the simulation (with arguments: alone most of these show it)
};

typedef struct Command {
    const char *name;
    /// usage, e.g. "NAME VALUE"; "{models}" and "{presets}" stand for the registries' names
    /// ("analytic|arm|tubes"): see cmd_usage
    const char *args;
    int min_args, max_args; ///< counts after the name; max -1: any
    const char *help;  ///< one line
    const char *more;  ///< longer help for `help NAME`, or NULL
    CmdFn fn;
    unsigned flags;
} Command;

/// The one table, ended by a row with name == NULL.
extern const Command cmd_table[];

/// Registers FN as the handler of the table's row NAME (exact name), the jimtcl way: the
/// dashboard registers its own commands (speed, pause, play, record, ...) at start, and the
/// dispatcher calls them with the row's arity and flags checked.  Rows nobody registered run
/// their own handler (headless: what each row's help says).  FN NULL restores the row's own.
/// Returns 0, or -1 when the table has no row NAME.
int cmd_register(const char *name, CmdFn fn);

/// Finds NAME exactly or as an unambiguous prefix.  NULL if none; then err says why, with the
/// closest names.
const Command *cmd_find(const char *name, char *err, size_t errsz);

/// The usage line "NAME ARGS" of a row, the registries' names filled in.
void cmd_usage(const Command *c, char *buf, size_t bufsz);

/// Checks arity; on error fills err with the usage line.  Returns 0 or -1.
int cmd_check_arity(const Command *c, int argc, char *err, size_t errsz);

/// Runs a command line already split into words (argv[0] is the name).
CmdStatus cmd_dispatch(CmdCtx *ctx, int argc, char **argv);

/// Up to `max` closest names to NAME among commands (and extra names), by edit distance.
void cmd_suggest(const char *name, const char *const *extra, char *buf, size_t bufsz);

/// Prints through ctx->print (printf style).
void cmd_printf(CmdCtx *ctx, OutKind kind, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/// Prints LINE as OUT_INFO through CTX (a CmdCtx *): the print hook follow_init takes.
void cmd_print_info(void *ctx, const char *line);

/// Sets ctx->err (printf style) and returns CMD_BAD_INPUT.
CmdStatus cmd_fail(CmdCtx *ctx, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/// Joins N words with single blanks into buf (cut to fit).  Returns the length of the whole text:
/// >= bufsz when it was cut.
size_t cmd_join(char *buf, size_t bufsz, char *const *words, int n);

/// What can be checked of a command line before anything runs: every expression it holds
/// (`expect`, `wait until`, each `{EXPR}` of `echo`) parses and fits whole; the seconds of `run`
/// and `wait` and the timeouts of `wait until` and `step gait` are numbers; `set`'s words come in
/// pairs.  0, or -1 with err.
int cmd_precheck(const Command *c, int argc, char **argv, char *err, size_t errsz);

/// `wait until EXPR [timeout S]`: the index one past EXPR's last word.
int cmd_wait_expr_end(int argc, char *const *argv);

/// Levenshtein distance, for suggestions.
int cmd_edit_distance(const char *a, const char *b);

/// Parses a finite number; on error fills ctx->err naming WHAT.  Returns 0 or -1.
int cmd_number(CmdCtx *ctx, const char *what, const char *text, double *out);

/// The drive's state in one line: steady torque (N m) or the pulse and its time left, the gait and
/// its speed set point (the dashboard's drive line, `drive`).
void cmd_drive_describe(const Sim *sim, char *buf, size_t bufsz);

/// `step gait [timeout S]` (argv[0] "step"): arms ctx->follow and asks for time to pass until the next
/// gait state change (CMD_ADVANCE), or fails when no gait runs.  The dashboard's `step` calls it too.
CmdStatus cmd_step_gait(CmdCtx *ctx, int argc, char **argv);

/// `pause when [EXPR | off]` (argv[0] "pause", argv[1] "when"): lists, clears or adds a breakpoint of
/// ctx->follow.  The dashboard's `pause` hands `when` here too.
CmdStatus cmd_pause_when(CmdCtx *ctx, int argc, char **argv);

/// `step [N]`'s count: 1 by default, else a whole number from 1 to 1e6 (headless and dashboard
/// alike).  Returns 0, or -1 with the message in ctx->err.
int cmd_step_count(CmdCtx *ctx, int argc, char **argv, long *n);
/// The start of a session: loads CONFIG (or NULL), then applies each "NAME=VALUE" of SETS as
/// `set NAME VALUE` would, in order; then records the result as what `reset all` returns to.
/// On error returns -1 with "--set NAME=VALUE: ..." or the config file's message.
int cmd_session_start(CmdCtx *ctx, const char *config, const char *const *sets, int nsets, char *err,
                      size_t errsz);

#define CMD_MAX_CONFIG ((size_t)1 << 20) ///< largest config file, bytes

/// Loads an INI config file into the simulation, all or nothing.  Errors are "FILE:LINE: ...".
/// Only a regular file of at most CMD_MAX_CONFIG bytes is read.
int cmd_load_config(Sim *sim, const char *path, char *err, size_t errsz);
/// The same from LEN bytes of TEXT, named FILE in messages.
int cmd_load_config_text(Sim *sim, const char *file, const char *text, size_t len, char *err, size_t errsz);

#endif

/* The macro language: a line lexer, a parser that builds blocks (repeat, macro) and checks every
 * command against the table before anything runs, and a resumable interpreter: it runs commands
 * until one asks for simulated time to pass, so the same macro runs headless at full speed or in
 * the dashboard in real time. */
#ifndef RR_SCRIPT_H
#define RR_SCRIPT_H

#include <stdbool.h>
#include <stddef.h>

#include "cmd.h"

#define SCRIPT_MAX_WORDS 64      ///< words on one line
#define SCRIPT_MAX_DEPTH 64      ///< nested macro calls and repeats
#define SCRIPT_MAX_REPEAT 1000000 ///< largest repeat count
#define SCRIPT_MAX_FILE ((size_t)16 << 20) ///< largest macro file, bytes

/// Splits LINE into words in place: blanks separate, "double quotes" group, # starts a comment.
/// Returns the word count, or -1 with a message (unclosed quote, too many words).
int script_split(char *line, char **argv, int max, char *err, size_t errsz);

typedef enum { ST_CMD, ST_REPEAT, ST_CALL } StmtKind;

typedef struct Block Block;
typedef struct Macro Macro;

typedef struct Stmt {
    StmtKind kind;
    const char *file; ///< for messages
    int line;
    int argc;
    char **argv;         ///< ST_CMD, ST_CALL: the words
    const Command *cmd;  ///< ST_CMD
    long count;          ///< ST_REPEAT
    Block *body;         ///< ST_REPEAT
    Macro *macro;        ///< ST_CALL (NULL when late)
    /// ST_CALL of a macro that a file played on a line before defines: bound by name when it runs,
    /// since that file's macros exist only once its `play` has run
    bool late;
} Stmt;

struct Block {
    Stmt *items;
    int n, cap;
};

struct Macro {
    char *name;
    const char *file;
    int line;
    Block body;
};

typedef enum ScriptStatus {
    SCRIPT_DONE,    ///< ran to the end
    SCRIPT_ADVANCE, ///< wants simulated time to pass: see ctx->advance; then resume
    SCRIPT_ERROR,   ///< bad input: interp->err holds "FILE:LINE: message"
    SCRIPT_QUIT,    ///< `quit`
} ScriptStatus;

typedef struct Frame {
    const Block *block;
    int pc;
    long remaining;     ///< passes left through the block, including this one
    const Stmt *site;   ///< the statement that opened this frame (NULL at top level)
    const struct Program *prog; ///< the program whose top block this is (NULL for inner frames)
} Frame;

typedef struct Program Program;

struct Interp {
    CmdCtx *ctx;
    Macro **macros;     ///< defined so far, persistent across programs
    int nmacros, capmacros;
    Program **progs;    ///< parsed programs: running, or defining macros (others are freed)
    int nprogs, capprogs;
    unsigned long macro_gen; ///< counts changes to `macros` (a program parsed before may bind otherwise)
    Frame stack[SCRIPT_MAX_DEPTH];
    int depth;
    const Stmt *current; ///< the statement running (for FILE:LINE of errors)
    long executed;       ///< statements executed in this run
    long max_executed;   ///< bound on runaway loops
    /// Statements after which interp_resume hands back a pending advance of no time, so that a
    /// front end running it in real time (the dashboard) sees its keys during a long loop of
    /// commands; 0: never.  A signal raised (sim->interrupt) does the same after any statement, and
    /// interp_advance then returns ADV_INTERRUPTED.
    long yield_every;
    long since_yield;    ///< statements since the last such hand-back
    int expect_failures;
    double adv_left;     ///< seconds of the pending `run`/`wait` still to go
    bool adv_pending;    ///< a `run`/`wait` is under way
    char err[1200];
};

void interp_init(Interp *in, CmdCtx *ctx);
void interp_free(Interp *in);

/// Parses TEXT (named FILE in messages) and, when it is valid, defines its macros and starts it.
/// Nothing runs and nothing is defined on error.  Returns 0 or -1 with interp->err set.
int interp_load(Interp *in, const char *file, const char *text);
/// The same for LEN bytes of TEXT: a NUL byte among them is refused with its line and column; a
/// UTF-8 byte-order mark at the start is skipped.
int interp_load_mem(Interp *in, const char *file, const char *text, size_t len);
/// Reads PATH ("-": standard input; a regular file or a pipe, at most SCRIPT_MAX_FILE bytes) and
/// loads it as above.
int interp_load_file(Interp *in, const char *path);

/// Runs until the program ends or a command asks for time to pass.
ScriptStatus interp_resume(Interp *in);

typedef enum AdvanceStatus {
    ADV_DONE = 0,        ///< the pending run/wait is over: call interp_resume
    ADV_MORE = 1,        ///< budget used up, more to go
    ADV_ERROR = -1,      ///< the model failed: interp->err holds "FILE:LINE: message"
    ADV_INTERRUPTED = -2, ///< sim->interrupt was raised
    ADV_BREAK = 2        ///< a `pause when` breakpoint fired (ctx->follow->msg); the run/wait is still pending
} AdvanceStatus;

/// Carries out the pending run/wait for at most `budget_s` simulated seconds (headless: all of
/// it; the dashboard: what real time allows).  A `wait until` that times out counts as a failed
/// expect and is reported.
AdvanceStatus interp_advance(Interp *in, double budget_s);

/// True while a program is loaded and not finished.
bool interp_busy(const Interp *in);
/// Drops the running program (keeps defined macros).
void interp_abort(Interp *in);

/// "FILE:LINE" of the statement running, for messages of the front end.
void interp_where(const Interp *in, char *buf, size_t bufsz);

const Macro *interp_find_macro(const Interp *in, const char *name);

#endif

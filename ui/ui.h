/* The dashboard's shared state: the simulation it drives, the interpreters that run typed lines,
 * keys and macros, the real-time clock, the message area and the overlays.  The loop (loop.c)
 * owns it; its commands (commands.c), the message area (messages.c) and recording (record.c)
 * change it; the panels (dash.c) only read it.  The command line (cmdline.c) does not know it. */
#ifndef RR_UI_H
#define RR_UI_H

#include <stdbool.h>
#include <stdio.h>

#include "cmd.h"
#include "keys.h"
#include "outfile.h"
#include "script.h"
#include "sim.h"
#include "follow.h"

#define UI_MSG_CAP 400     ///< lines kept in the message area's history
#define UI_MSG_LEN 512     ///< bytes per message line (longer ones are cut; the screen wraps them)
#define UI_PLOT_MAX 3      ///< series on the plot at once
#define UI_SPEED_MIN (1.0 / 64.0)
#define UI_SPEED_MAX 64.0
#define UI_FRAME_HZ 30.0   ///< drawing rate

/// The panels right of the cross-section (`layout`, Tab), kept for the whole run.
typedef enum UiLayout {
    UI_LAYOUT_AUTO,    ///< numbers, floor; while a gait runs the gait and the floor first (numbers if room)
    UI_LAYOUT_NUMBERS, ///< numbers and floor always; the gait when there is room
    UI_LAYOUT_GAIT,    ///< numbers and the gait; the floor when there is room
    UI_LAYOUT_N
} UiLayout;

/// Layout names for `layout` (index: UiLayout), ended by NULL.
extern const char *const ui_layout_names[];

typedef struct UiMsg {
    OutKind kind;
    char text[UI_MSG_LEN];
} UiMsg;

/// A scrollable text overlay: the key list (`keys`, `?`) or a long command output (`help`).
typedef struct UiPager {
    bool open;
    char title[80];
    char **lines;
    int n, cap;
    int top; ///< first line shown
} UiPager;

/// Figures for the status line and `make bench`, refreshed about once a second.
typedef struct UiStats {
    double fps;          ///< frames drawn per wall second
    double rtf;          ///< simulated seconds per wall second
    double step_us;      ///< wall time per physics step, us
    double draw_share;   ///< CPU time in drawing / wall time
    double cpu_share;    ///< process CPU time / wall time
    long frames;         ///< frames drawn since start
    double draw_cpu_s;   ///< CPU seconds spent drawing since start
} UiStats;

#define UI_JOURNAL_MAX (32L << 20) ///< bytes of journal kept before a recording falls back to a snapshot

typedef struct Ui {
    Sim sim;
    CmdCtx ctx;        ///< the main interpreter's context: typed lines, keys, `play`
    Interp in;
    /// While the main interpreter is busy (a macro plays, a typed `run` goes on), typed lines and
    /// keys run in this second interpreter so they cannot cut into the macro's pending wait.
    CmdCtx side_ctx;
    Interp side;
    KeyMap keys;

    /* real-time clock */
    double speed;      ///< simulated seconds per wall second
    bool paused;
    long step_req;     ///< physics steps asked for by `step` (they run even when paused)
    double owed_s;     ///< simulated seconds real time has made due and not yet stepped
    long steps_total;  ///< physics steps the dashboard has taken (never reset: for `record`)

    /* macros */
    bool playing;      ///< a `play FILE` is running in the main interpreter
    char play_file[256];
    int play_expects0; ///< the main interpreter's failed expects when the play started

    /* recording */
    FILE *rec;         ///< the recording's temporary file (record.c), renamed onto rec_path at its end
    OutfileTemp rec_tmp;
    char rec_path[512];
    long rec_step;     ///< steps_total at the last recorded line
    bool rec_failed;   ///< a write of the recording failed (said at once; `record stop` keeps the old file)
    /// The journal: every command that changed the simulation since the dashboard started (or
    /// the last `reset all`), after the time that passed before it, as a macro.  `record` writes
    /// it first, so a recording replays from exactly the state it began in.
    FILE *jfp;         ///< an open_memstream on jbuf; NULL once it outgrew UI_JOURNAL_MAX
    char *jbuf;
    size_t jlen;
    long jlast;        ///< sim.steps after the last journaled command

    /* message area */
    UiMsg msgs[UI_MSG_CAP];
    int msg_head, msg_count;
    long msg_serial;   ///< lines ever added (a key that printed nothing gets a line of its own)
    int msg_scroll;    ///< lines scrolled back (PgUp)
    int capture_lines; ///< lines printed by the command being run (for the pager)
    bool capturing;
    UiPager pager;

    UiLayout layout;

    /* plot */
    int plot_cols[UI_PLOT_MAX];
    int nplot;
    double plot_span_s; ///< seconds of history shown

    bool cmdline_open;
    bool quit;
    bool quit_ask;     ///< `q` while recording: asking whether to quit (q or y quits)
    int exit_status;
    bool redraw_all;   ///< clear and repaint everything at the next frame
    bool suspend_req;  ///< ^Z was pressed: the loop suspends before reading more keys
    bool utf8;         ///< braille and box drawing available
    bool colors;
    UiStats stats;
    /// Breakpoints (`pause when`), `step gait` and the gait trace, shared by both interpreters and
    /// the free run; a hit pauses the clock.
    Follow follow;
} Ui;

/// `quit` from a key or the command line (loop.c): quits, or while recording first asks.
void ui_request_quit(Ui *ui);
/// "; 2 expects failed" / "; no expect failed" since the play started, for its closing line.
void ui_play_tally(const Ui *ui, char *buf, size_t bufsz);

/// Runs a command line as the user typed or keyed it (loop.c).  `from_key` skips history and echo.
void ui_run_line(Ui *ui, const char *line, bool from_key);

#endif

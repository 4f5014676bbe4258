/* The command line: GNU readline through its callback interface inside curses.  Bytes from the
 * keyboard are fed one at a time; readline never touches the terminal (prep/deprep off, its
 * output into /dev/null); we draw its line ourselves.  History is kept between runs under
 * $XDG_STATE_HOME/rollroller/history (or ~/.local/state/...); Tab completes command names and
 * their arguments from the command table. */
#ifndef RR_CMDLINE_H
#define RR_CMDLINE_H

#include <curses.h>
#include <stdbool.h>

/// What the command line needs from its host (the dashboard), as callbacks: it knows no Ui.
typedef struct CmdlineHooks {
    /// Shows one line of output (the completion listing) in the message area.
    void (*message)(void *user, const char *line);
    /// The Ith macro name defined (for completion), or NULL past the last.
    const char *(*macro_name)(void *user, int i);
    /// The rows the message area shows (a longer completion listing is cut there and says so).
    int (*message_rows)(void *user);
    void *user;
} CmdlineHooks;

/// Sets readline up and loads the history.  HOOKS is copied; any of its functions may be NULL.
/// Returns 0 or -1.
int cmdline_init(const CmdlineHooks *hooks);
/// Saves the history and removes the handler.
void cmdline_free(void);

/// Opens the command line, with PREFILL typed in already (or NULL).
void cmdline_open(const char *prefill);
/// Closes it, dropping the line being edited.
void cmdline_close(void);
bool cmdline_is_open(void);
/// Around a stop (^Z, SIGTSTP): saves readline's state (the line, the point, a pending key
/// sequence) and restores it, so the command line comes back as it was.
void cmdline_suspend(void);
void cmdline_resume(void);

/// Feeds one key from curses (wgetch codes).  Enter queues the line and closes the command line;
/// Esc and ^C cancel it.
void cmdline_key(int key);
/// The next line entered, or NULL.  The caller frees it.
char *cmdline_take(void);

/// Draws the line at row Y of WIN over WIDTH columns and returns the cursor column.
int cmdline_draw(WINDOW *win, int y, int width);

/// The history file's path ("" when there is no home to put it in).
const char *cmdline_history_path(void);

#endif

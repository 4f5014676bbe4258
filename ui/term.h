/* The one file that owns curses: terminal checks, init and restore, stderr capture, signals and
 * the crash path.  Signal handlers only set flags (term_take_*) except the crash handlers, which
 * restore the terminal with async-signal-safe calls and re-raise. */
#ifndef RR_TERM_H
#define RR_TERM_H

#include <stdbool.h>
#include <stddef.h>

/// Checks that the terminal can run the dashboard (TERM known, cursor addressing).  Returns 0 or
/// -1 with a message.
int term_check(char *err, size_t errsz);
/// Captures stderr, installs the signal handlers, starts curses (raw, no echo, keypad, colours).
/// Returns 0 or -1 with a message (nothing is left changed then).
int term_open(char *err, size_t errsz);
/// Ends curses, restores the terminal settings and stderr, and replays what stderr received.
/// Safe to call twice.
void term_close(void);
/// True while curses runs.
bool term_is_open(void);

/// A SIGINT, SIGTERM or SIGHUP arrived: the signal number, or 0.
int term_quit_signal(void);
/// A SIGWINCH or SIGCONT arrived since the last call: the screen must be resized and repainted.
bool term_take_resize(void);
/// Resizes curses to the terminal's current size.
void term_resize(void);

/* Job control.  Raw mode turns ^Z into a key, so the loop calls term_suspend for it; a SIGTSTP
 * from outside only sets a flag (term_take_suspend) and the loop does the same.  A SIGSTOP
 * cannot be caught: its SIGCONT (term_take_continued) leads to term_resume. */

/// A SIGTSTP arrived since the last call.
bool term_take_suspend(void);
/// A SIGCONT arrived since the last call (one that term_suspend did not consume).
bool term_take_continued(void);
/// Restores the terminal as it was before the dashboard, stops (SIGTSTP, default action: to the
/// whole process group when WHOLE_GROUP, as the ^Z key would in cooked mode; else this process),
/// and on SIGCONT takes the screen back: the next refresh repaints it at the current size.
/// Returns false when the program was not stopped (no job control: the kernel discards the
/// stop in an orphaned process group).  Call from the loop, never from a handler.
bool term_suspend(bool whole_group);
/// After a stop we did not arrange (SIGSTOP, then SIGCONT): leaves curses so that the next
/// refresh re-enters it in full (tty modes, alternate screen, keypad) and repaints at the
/// current size.
void term_resume(void);

/// True when the locale is UTF-8 (braille and line drawing available).
bool term_utf8(void);

#endif

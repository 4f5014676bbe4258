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
/// Suspends the program (Ctrl-Z in raw mode): restores the terminal, stops, resumes curses.
void term_suspend(void);

/// True when the locale is UTF-8 (braille and line drawing available).
bool term_utf8(void);

#endif

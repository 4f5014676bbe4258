/* The message area (a ring of lines the dashboard shows at the bottom, scrolled with PgUp/PgDn)
 * and the pager (a scrollable overlay for long output: `help`, `keys`).  The dashboard draws
 * them (dash.c); this file only keeps their text. */
#ifndef RR_MESSAGES_H
#define RR_MESSAGES_H

#include "ui.h"

/// Adds a line (or several, split at '\n') to the message area.
void ui_message(Ui *ui, OutKind kind, const char *text);
/// printf into the message area.
void ui_messagef(Ui *ui, OutKind kind, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/// CmdCtx.print: command output into the message area (USER is the Ui).
void ui_print(void *user, OutKind kind, const char *text);

/// Scrolls the message area a page older (PAGES > 0) or newer (< 0), clamped to its history.
void ui_messages_scroll(Ui *ui, int pages);
/// Empties the message area.
void ui_messages_clear(Ui *ui);

/// Opens the pager with the lines given (copied).
void ui_pager_open(Ui *ui, const char *title);
void ui_pager_add(Ui *ui, const char *line);
void ui_pager_close(Ui *ui);
/// A key while the pager is open: Up/Down/k/j, PgUp/PgDn/Space, Home/End scroll, any other closes.
void ui_pager_key(Ui *ui, int key);
/// Frees the pager's storage (at the end).
void ui_pager_free(Ui *ui);

#endif

/* The dashboard's panels, drawn from the simulation's snapshot: cross-section, numbers, plots,
 * floor path, gait panel, turner tube, message area, status line, overlays.  Reads the Ui only. */
#ifndef RR_DASH_H
#define RR_DASH_H

#include "ui.h"

#define DASH_MIN_COLS 80
#define DASH_MIN_ROWS 24

/// Sets up colour pairs (when the terminal has colours).
void dash_init(Ui *ui);
void dash_free(void);
/// Draws a whole frame into stdscr (does not refresh).
void dash_draw(Ui *ui);
/// Text rows of the message area at the current size.
int dash_message_rows(void);

#endif

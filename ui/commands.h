/* The dashboard's own commands (speed, pause, step, bind, keys, plot, play, record, cmdline,
 * cycle, messages, redraw).  Their rows (usage, arity, help) are in the one command table
 * (src/cmd.c), where headless runs find them too; the dashboard registers these handlers for
 * them at start (cmd_register), the jimtcl way. */
#ifndef RR_COMMANDS_H
#define RR_COMMANDS_H

#include <stddef.h>

#include "ui.h"

/// Registers the dashboard's handlers in the command table.  Returns 0, or -1 with ERR naming a
/// command the table lacks.
int ui_commands_register(char *err, size_t errsz);

/// Plots the default series set number SET (cycled, skipping sets with no column in this build).
void ui_plot_default(Ui *ui, int set);

#endif

/* Recording (`record FILE`) and the journal it starts from.  The journal is every command that
 * changed the simulation since the dashboard started (or the last `reset all`), each after the
 * steps before it, as a macro; a recording writes it first, then what is typed and keyed, each
 * after a `run` of the whole physics steps that passed, so a replay reaches the same states. */
#ifndef RR_RECORD_H
#define RR_RECORD_H

#include <stdbool.h>
#include <stddef.h>

#include "ui.h"

/// Starts the journal again from the current state (at start, and at `reset all`).
void journal_start(Ui *ui);
/// Drops the journal (too long, or at the end).
void journal_end(Ui *ui);
/// CmdCtx.journal: a command changed the simulation (USER is the Ui).
void journal_command(void *user, const char *name, long steps, double dt, int argc, char **argv);

/// Opens PATH and writes the journal (or a snapshot) as its header.  Returns 0 or -1 with ERR.
int rec_start(Ui *ui, const char *path, char *err, size_t errsz);
/// Closes the recording (if one is open); SAY: tell the message area.
void rec_stop(Ui *ui, bool say);
/// Writes the time since the last recorded line as a `run` of whole steps.
void rec_gap(Ui *ui);
/// Writes one line as typed.
void rec_write(Ui *ui, const char *line);
/// True when LINE is to be recorded: a recording is open and the line changes the simulation.
bool rec_wanted(Ui *ui, const char *line);

#endif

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

/// Starts a recording to PATH and writes the journal (or a snapshot) as its header.  It is written
/// to a temporary file beside PATH and renamed onto it by rec_stop, so PATH keeps its old content
/// until then; PATH is replaced only under outfile.h's rules (no symbolic link, an existing file
/// only when empty or a recording) unless FORCE, and never when it is the file being logged.
/// Returns 0 or -1 with ERR.
int rec_start(Ui *ui, const char *path, bool force, char *err, size_t errsz);
/// Ends the recording (if one is open): closes it and renames it onto its path.  SAY: tell the
/// message area; a failure is said in any case (on stderr once the dashboard has closed).
void rec_stop(Ui *ui, bool say);
/// True when HEAD (the start of a file) is a recording this dashboard wrote.
bool rec_is_recording(const char *head, size_t n);
/// Writes the time since the last recorded line as a `run` of whole steps.
void rec_gap(Ui *ui);
/// Writes one line as typed.
void rec_write(Ui *ui, const char *line);
/// True when LINE is to be recorded: a recording is open and the line changes the simulation.
bool rec_wanted(Ui *ui, const char *line);

#endif

/* Output files written with care (`log`, `record`): a command in a shared macro must not be able to
 * truncate a file the user did not mean it to.  The rules (README, "What you can rely on"):
 *   - a symbolic link is refused (O_NOFOLLOW) unless forced; forced, it is written through;
 *   - an existing regular file is replaced only when it is empty or `ours` recognises its first
 *     bytes as a file of that kind we wrote (a telemetry CSV, a recording), unless forced;
 *   - a FIFO or a device (a pipe to gnuplot, /dev/null) is written as it is, never truncated;
 *   - a directory is refused.
 * No curses, no printing: errors go to the caller's err buffer. */
#ifndef RR_OUTFILE_H
#define RR_OUTFILE_H

#include <stdbool.h>
#include <stddef.h>

/// True when HEAD (the first N bytes of an existing file, N > 0) is a file of our kind.
typedef bool (*OutfileOurs)(const char *head, size_t n);

/// What the caller writes, for messages: the command ("log", "record") and the kind of file it
/// replaces without `force` ("telemetry CSV", "recording").
typedef struct OutfileKind {
    const char *command;
    const char *what;
    OutfileOurs ours;
} OutfileKind;

#define OUTFILE_HEAD 4096 ///< bytes of an existing file `ours` is shown

/// Opens PATH to write it from its start under the rules above.  Returns a descriptor (close on
/// exec) or -1 with a message in err.
int outfile_open(const char *path, const OutfileKind *kind, bool force, char *err, size_t errsz);

/// A file written whole or not at all: a temporary file beside PATH (same directory, so the rename
/// is atomic), checked under the rules above first; outfile_commit renames it onto PATH (onto the
/// link's target when forced through a symbolic link).
typedef struct OutfileTemp {
    char path[1024]; ///< the file it will become
    char temp[1100]; ///< the temporary file being written
} OutfileTemp;

/// Returns a descriptor to write the temporary file, or -1 with a message.
int outfile_temp_open(OutfileTemp *t, const char *path, const OutfileKind *kind, bool force, char *err,
                      size_t errsz);
/// Renames the temporary file onto its path.  Returns 0 or -1 with a message (the temporary file is
/// left in place then, and the message names it).
int outfile_commit(OutfileTemp *t, char *err, size_t errsz);
/// Removes the temporary file (nothing written).
void outfile_discard(OutfileTemp *t);

/// True when A and B name the same file: the same inode when both exist, else the same
/// directory and name.  For refusing to log onto the recording and the reverse.
bool outfile_same(const char *a, const char *b);

#endif

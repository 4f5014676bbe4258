/* Reading an input file whole (a macro, a config): what is not a file is refused, the size is
 * bounded, and a signal ends the wait.  Nothing here knows the file's format. */
#ifndef RR_INFILE_H
#define RR_INFILE_H

#include <stdbool.h>
#include <stddef.h>

/// Reads PATH ("-": standard input) whole into a new NUL-terminated buffer (*text, *len bytes;
/// free() it).  A regular file is read, and a pipe (a FIFO, <(...)) when ALLOW_PIPE; a directory,
/// a device (/dev/zero), a socket is refused, and so is anything over LIMIT bytes.  A signal
/// during the read ends it with an error.  WHAT ("the config file") names it in messages.
/// Returns 0, or -1 with err "PATH: why".
int infile_read(const char *path, const char *what, size_t limit, bool allow_pipe, char **text, size_t *len,
                char *err, size_t errsz);

/// Is there a NUL byte among LEN bytes of TEXT?  Then *line and *column (from 1) say where.
bool infile_find_nul(const char *text, size_t len, int *line, int *column);

/// 3 when TEXT starts with a UTF-8 byte-order mark, else 0.
size_t infile_bom(const char *text, size_t len);

/// "16 MiB", "1 MiB", "4096 bytes": LIMIT for messages.
void infile_size_text(size_t limit, char *buf, size_t bufsz);

#endif

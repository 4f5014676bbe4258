/* Reading an input file whole (a macro, a config): what is not a file is refused, the size is
 * bounded, and a signal ends the wait.  Nothing here knows the file's format. */
#ifndef RR_INFILE_H
#define RR_INFILE_H

#include <stddef.h>

/// Reads PATH ("-": standard input) whole into a new NUL-terminated buffer (*text, *len bytes;
/// free() it).  A regular file or a pipe is read; a directory, a device (/dev/zero), a socket
/// is refused, and so is anything over LIMIT bytes.  A signal during the read ends it with an
/// error.  Returns 0, or -1 with err "PATH: why".
int infile_read(const char *path, size_t limit, char **text, size_t *len, char *err, size_t errsz);

/// "16 MiB", "1 MiB", "4096 bytes": LIMIT for messages.
void infile_size_text(size_t limit, char *buf, size_t bufsz);

#endif

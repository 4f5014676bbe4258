#include "infile.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

void infile_size_text(size_t limit, char *buf, size_t bufsz)
{
    if (limit >= ((size_t)1 << 20) && limit % ((size_t)1 << 20) == 0)
        snprintf(buf, bufsz, "%zu MiB", limit >> 20);
    else
        snprintf(buf, bufsz, "%zu bytes", limit);
}

static const char *kind_of(mode_t mode)
{
    if (S_ISDIR(mode))
        return "a directory";
    if (S_ISCHR(mode))
        return "a character device";
    if (S_ISBLK(mode))
        return "a block device";
    if (S_ISSOCK(mode))
        return "a socket";
    return "a special file";
}

bool infile_find_nul(const char *text, size_t len, int *line, int *column)
{
    const char *nul = memchr(text, '\0', len);
    if (!nul)
        return false;
    const char *bol = text;
    *line = 1;
    for (const char *q = text; q < nul; q++)
        if (*q == '\n') {
            ++*line;
            bol = q + 1;
        }
    *column = (int)(nul - bol) + 1;
    return true;
}

size_t infile_bom(const char *text, size_t len)
{
    return len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0 ? 3 : 0;
}

int infile_read(const char *path, const char *what, size_t limit, bool allow_pipe, char **text, size_t *len,
                char *err, size_t errsz)
{
    *text = NULL;
    *len = 0;
    int is_stdin = strcmp(path, "-") == 0;
    if (is_stdin)
        path = "<stdin>"; /* for messages */
    /* O_NONBLOCK: opening a FIFO nobody writes to does not hang; cleared below for the read */
    int fd = is_stdin ? STDIN_FILENO : open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        snprintf(err, errsz, "%s: cannot open %s: %s", path, what, strerror(errno));
        return -1;
    }
    struct stat st;
    if (fstat(fd, &st) != 0) {
        snprintf(err, errsz, "%s: cannot read it: %s", path, strerror(errno));
        goto fail;
    }
    if (!is_stdin && !S_ISREG(st.st_mode) && !(allow_pipe && S_ISFIFO(st.st_mode))) {
        snprintf(err, errsz, "%s: %s, not a regular file: refused as %s", path,
                 S_ISFIFO(st.st_mode) ? "a pipe" : kind_of(st.st_mode), what);
        goto fail;
    }
    if (!is_stdin) {
        int fl = fcntl(fd, F_GETFL);
        if (fl >= 0)
            fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
    }
    char limit_text[32];
    infile_size_text(limit, limit_text, sizeof limit_text);
    if (S_ISREG(st.st_mode) && (unsigned long long)st.st_size > (unsigned long long)limit) {
        snprintf(err, errsz, "%s: %lld bytes, over %s: refused as %s", path, (long long)st.st_size, limit_text,
                 what);
        goto fail;
    }
    size_t cap = S_ISREG(st.st_mode) ? (size_t)st.st_size + 2 : 4096, n = 0;
    if (cap > limit + 2)
        cap = limit + 2;
    char *buf = malloc(cap);
    if (!buf) {
        snprintf(err, errsz, "%s: out of memory", path);
        goto fail;
    }
    for (;;) {
        if (n + 1 == cap) { /* room for one more byte than the limit, and the NUL */
            size_t next = cap * 2 > limit + 2 ? limit + 2 : cap * 2;
            char *grown = next > cap ? realloc(buf, next) : NULL;
            if (!grown) {
                snprintf(err, errsz, next > cap ? "%s: out of memory" : "%s: over %s: refused", path, limit_text);
                free(buf);
                goto fail;
            }
            buf = grown;
            cap = next;
        }
        ssize_t got = read(fd, buf + n, cap - n - 1);
        if (got == 0)
            break;
        if (got < 0) {
            snprintf(err, errsz, "%s: cannot read it: %s", path,
                     errno == EINTR ? "interrupted by a signal" : strerror(errno));
            free(buf);
            goto fail;
        }
        n += (size_t)got;
        if (n > limit) {
            snprintf(err, errsz, "%s: over %s: refused as %s", path, limit_text, what);
            free(buf);
            goto fail;
        }
    }
    if (!is_stdin)
        close(fd);
    buf[n] = '\0';
    *text = buf;
    *len = n;
    return 0;
fail:
    if (!is_stdin)
        close(fd);
    return -1;
}

#include "outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int refuse(char *err, size_t errsz, const OutfileKind *kind, const char *path, const char *why)
{
    snprintf(err, errsz, "%s: '%s' %s", kind->command, path, why);
    return -1;
}

/* An existing regular file, open for reading: is it empty or one of ours? */
static bool head_is_ours(int fd, const OutfileKind *kind)
{
    char head[OUTFILE_HEAD];
    ssize_t n;
    do
        n = pread(fd, head, sizeof head, 0);
    while (n < 0 && errno == EINTR);
    return n == 0 || (n > 0 && kind->ours && kind->ours(head, (size_t)n));
}

static int not_ours(char *err, size_t errsz, const OutfileKind *kind, const char *path)
{
    char why[300];
    snprintf(why, sizeof why,
             "exists and is not a %s (%s replaces only an empty file or one it wrote); add 'force' to replace it",
             kind->what, kind->command);
    return refuse(err, errsz, kind, path, why);
}

static int cannot(char *err, size_t errsz, const OutfileKind *kind, const char *path, int e)
{
    snprintf(err, errsz, "%s: cannot write '%s': %s", kind->command, path, strerror(e));
    return -1;
}

/* "" names nothing; "-" is stdin/stdout elsewhere (`--headless -`), so a file named '-' made
 * without a word would surprise: it is written ./- */
static int not_a_name(char *err, size_t errsz, const OutfileKind *kind, const char *path)
{
    if (!*path)
        return refuse(err, errsz, kind, path, "is not a file name");
    if (strcmp(path, "-") == 0)
        return refuse(err, errsz, kind, path, "is not a file name here: standard output is not written to (./- names a file '-')");
    return 0;
}

int outfile_open(const char *path, const OutfileKind *kind, bool force, char *err, size_t errsz)
{
    if (not_a_name(err, errsz, kind, path) != 0)
        return -1;
    if (force) {
        /* through a link, over anything: but a FIFO or a device is still not truncated */
        int fd = open(path, O_WRONLY | O_CREAT | O_CLOEXEC | O_NOCTTY, 0666);
        if (fd < 0)
            return cannot(err, errsz, kind, path, errno);
        struct stat st;
        if (fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ftruncate(fd, 0) != 0) {
            int e = errno;
            close(fd);
            return cannot(err, errsz, kind, path, e);
        }
        return fd;
    }
    for (int tries = 0; tries < 4; tries++) {
        int fd = open(path, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOCTTY, 0666);
        if (fd >= 0)
            return fd;
        if (errno != EEXIST)
            return cannot(err, errsz, kind, path, errno);
        struct stat st;
        if (lstat(path, &st) != 0) {
            if (errno == ENOENT)
                continue; /* removed meanwhile: create it */
            return cannot(err, errsz, kind, path, errno);
        }
        if (S_ISLNK(st.st_mode))
            return refuse(err, errsz, kind, path, "is a symbolic link; add 'force' to write through it");
        if (S_ISDIR(st.st_mode))
            return refuse(err, errsz, kind, path, "is a directory");
        if (!S_ISREG(st.st_mode)) {
            /* a FIFO or a device: written as it is (a reader on a FIFO, /dev/null) */
            fd = open(path, O_WRONLY | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY);
            if (fd < 0 && errno == ENOENT)
                continue;
            return fd >= 0 ? fd : cannot(err, errsz, kind, path, errno);
        }
        fd = open(path, O_RDWR | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY);
        if (fd < 0 && errno == EACCES) { /* writable but not readable: only an empty one is known */
            fd = open(path, O_WRONLY | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY);
            if (fd >= 0 && (fstat(fd, &st) != 0 || st.st_size != 0)) {
                close(fd);
                return refuse(err, errsz, kind, path,
                              "exists and cannot be read to see what it is; add 'force' to replace it");
            }
        }
        if (fd < 0) {
            if (errno == ENOENT)
                continue;
            if (errno == ELOOP) /* became a link since lstat */
                return refuse(err, errsz, kind, path, "is a symbolic link; add 'force' to write through it");
            return cannot(err, errsz, kind, path, errno);
        }
        if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || !head_is_ours(fd, kind)) {
            close(fd);
            return not_ours(err, errsz, kind, path);
        }
        if (ftruncate(fd, 0) != 0) {
            int e = errno;
            close(fd);
            return cannot(err, errsz, kind, path, e);
        }
        return fd;
    }
    return cannot(err, errsz, kind, path, EAGAIN);
}

/* DIR of PATH (".") and its last component, into bufs of PATH_MAX + 1. */
static void split_path(const char *path, char *dir, char *base)
{
    const char *slash = strrchr(path, '/');
    if (!slash) {
        strcpy(dir, ".");
        snprintf(base, PATH_MAX + 1, "%s", path);
    } else {
        size_t n = (size_t)(slash - path);
        if (n == 0)
            n = 1; /* "/x": the root */
        if (n > PATH_MAX)
            n = PATH_MAX;
        memcpy(dir, path, n);
        dir[n] = '\0';
        snprintf(base, PATH_MAX + 1, "%s", slash + 1);
    }
}

int outfile_temp_open(OutfileTemp *t, const char *path, const OutfileKind *kind, bool force, char *err,
                      size_t errsz)
{
    if (not_a_name(err, errsz, kind, path) != 0)
        return -1;
    char target[PATH_MAX + 1];
    snprintf(target, sizeof target, "%s", path);
    struct stat st;
    bool exists = lstat(path, &st) == 0;
    if (exists && S_ISLNK(st.st_mode)) {
        if (!force)
            return refuse(err, errsz, kind, path, "is a symbolic link; add 'force' to write through it");
        if (!realpath(path, target))
            return refuse(err, errsz, kind, path, "is a symbolic link that leads nowhere");
        exists = stat(target, &st) == 0;
    }
    if (exists && S_ISDIR(st.st_mode))
        return refuse(err, errsz, kind, path, "is a directory");
    if (exists && !S_ISREG(st.st_mode))
        return refuse(err, errsz, kind, path, "is not a regular file (a device or a FIFO)");
    if (exists && !force && st.st_size > 0) {
        int fd = open(target, O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY);
        if (fd < 0)
            return refuse(err, errsz, kind, path, "exists and cannot be read to see what it is; add 'force' to replace it");
        bool ours = head_is_ours(fd, kind);
        close(fd);
        if (!ours)
            return not_ours(err, errsz, kind, path);
    }
    char dir[PATH_MAX + 1], base[PATH_MAX + 1];
    split_path(target, dir, base);
    if (!*base)
        return refuse(err, errsz, kind, path, "is not a file name");
    if (snprintf(t->path, sizeof t->path, "%s", target) >= (int)sizeof t->path ||
        snprintf(t->temp, sizeof t->temp, "%s/.%s.XXXXXX", dir, base) >= (int)sizeof t->temp)
        return refuse(err, errsz, kind, path, "is too long a name");
    int fd = mkstemp(t->temp);
    if (fd < 0) {
        snprintf(err, errsz, "%s: cannot create a temporary file in '%s' for '%s': %s", kind->command, dir, path,
                 strerror(errno));
        return -1;
    }
    fcntl(fd, F_SETFD, FD_CLOEXEC);
    /* the mode a new file would get (mkstemp makes 0600), or the replaced file's */
    mode_t mask = umask(022);
    umask(mask);
    fchmod(fd, exists ? (st.st_mode & 07777) : (0666 & ~mask));
    return fd;
}

int outfile_commit(OutfileTemp *t, char *err, size_t errsz)
{
    if (rename(t->temp, t->path) != 0) {
        snprintf(err, errsz, "cannot rename '%s' to '%s': %s (the file written is still there)", t->temp, t->path,
                 strerror(errno));
        return -1;
    }
    return 0;
}

void outfile_discard(OutfileTemp *t)
{
    if (t->temp[0])
        unlink(t->temp);
    t->temp[0] = '\0';
}

/* The directory's real path and the name: how a file that does not exist yet is compared. */
static bool canonical(const char *path, char *out, size_t outsz)
{
    char dir[PATH_MAX + 1], base[PATH_MAX + 1], real[PATH_MAX + 1];
    split_path(path, dir, base);
    if (!realpath(dir, real))
        return false;
    return snprintf(out, outsz, "%s/%s", real, base) < (int)outsz;
}

bool outfile_same(const char *a, const char *b)
{
    struct stat sa, sb;
    if (stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino)
        return true;
    char ca[2 * PATH_MAX + 2], cb[2 * PATH_MAX + 2];
    return canonical(a, ca, sizeof ca) && canonical(b, cb, sizeof cb) && strcmp(ca, cb) == 0;
}

/* The dashboard's frame rate and CPU share at 80x24: runs `rollroller --bench-draw SECONDS` on a
 * pseudo-terminal of that size (driving forward, so every panel changes each frame), drains what
 * it draws, and prints the figures it reports plus the whole process's CPU time from wait4.
 * Usage: bench_ui BIN */
/* posix_openpt, grantpt, unlockpt, ptsname */
#define _XOPEN_SOURCE 700

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#define SECONDS "4"

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s BIN\n", argv[0]);
        return 2;
    }
    int master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) {
        fprintf(stderr, "bench_ui: no pseudo-terminal: %s\n", strerror(errno));
        return 1;
    }
    const char *slave_name = ptsname(master);
    struct winsize ws = {.ws_row = 24, .ws_col = 80};
    /* a scratch history directory, removed at the end */
    char state[] = "/tmp/rollroller-bench-XXXXXX";
    if (!mkdtemp(state))
        state[0] = '\0';
    double t0 = mono_s();
    pid_t pid = fork();
    if (pid < 0) {
        perror("bench_ui: fork");
        return 1;
    }
    if (pid == 0) {
        setsid();
        int slave = open(slave_name, O_RDWR);
        if (slave < 0)
            _exit(127);
        ioctl(slave, TIOCSCTTY, 0);
        ioctl(slave, TIOCSWINSZ, &ws);
        dup2(slave, 0);
        dup2(slave, 1);
        dup2(slave, 2);
        if (slave > 2)
            close(slave);
        close(master);
        setenv("TERM", "xterm-256color", 1);
        setenv("LC_ALL", "C.UTF-8", 1);
        if (state[0])
            setenv("XDG_STATE_HOME", state, 1);
        execl(argv[1], argv[1], "--bench-draw", SECONDS, (char *)NULL);
        _exit(127);
    }
    /* Drain the screen output like a terminal would; keep the tail for the report line. */
    static char tail[65536];
    size_t used = 0;
    long bytes = 0;
    for (;;) {
        struct pollfd pfd = {.fd = master, .events = POLLIN};
        int pr = poll(&pfd, 1, 20000);
        if (pr <= 0)
            break;
        char buf[8192];
        ssize_t n = read(master, buf, sizeof buf);
        if (n <= 0)
            break; /* EIO once the child closed the terminal */
        bytes += n;
        if (used + (size_t)n >= sizeof tail) {
            size_t keep = sizeof tail / 2;
            memmove(tail, tail + used - keep, keep);
            used = keep;
        }
        if ((size_t)n < sizeof tail - used) {
            memcpy(tail + used, buf, (size_t)n);
            used += (size_t)n;
        }
    }
    int status = 0;
    struct rusage ru;
    memset(&ru, 0, sizeof ru);
    if (wait4(pid, &status, 0, &ru) < 0) {
        perror("bench_ui: wait4");
        return 1;
    }
    double wall = mono_s() - t0;
    if (state[0]) {
        char path[128];
        snprintf(path, sizeof path, "%s/rollroller/history", state);
        unlink(path);
        snprintf(path, sizeof path, "%s/rollroller", state);
        rmdir(path);
        rmdir(state);
    }
    tail[used] = '\0';
    char *line = strstr(tail, "bench-draw:");
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !line) {
        fprintf(stderr, "bench_ui: %s --bench-draw failed (status %d)\n%s\n", argv[1], status, tail);
        return 1;
    }
    char *end = strpbrk(line, "\r\n");
    if (end)
        *end = '\0';
    double cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
                 1e-6 * (double)ru.ru_stime.tv_usec;
    printf("dashboard %s\n", line);
    printf("dashboard 80x24: %.1f %% of a core for the whole process over %.1f s (wait4), %.0f kB/s to the "
           "terminal; target: drawing under 10 %%\n",
           100.0 * cpu / wall, wall, (double)bytes / wall / 1024.0);
    return 0;
}

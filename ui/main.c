/* rollroller: terminal simulator and teleoperation console for the RollRoller spherical robot.
 * With no arguments it opens the dashboard; --headless FILE runs a macro file without one. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "headless.h"
#include "loop.h"

static int stdin_closed; /* descriptor 0 was closed at start (it is /dev/null now): `--headless -` is refused */

static void usage(FILE *fp)
{
    fputs("usage: rollroller [--config FILE] [--set NAME=VALUE]...                 open the dashboard\n"
          "       rollroller [--config FILE] [--set NAME=VALUE]... --headless FILE  run a macro file (- for stdin)\n"
          "       rollroller [--config FILE] [--set NAME=VALUE]... --play FILE      the dashboard, playing FILE\n"
          "--set: a robot parameter or setting, as `set NAME VALUE`, before the first line; `reset all`\n"
          "       returns to it (with --config)\n"
          "       rollroller --help | --version\n"
          "exit status: 0 ok, 1 an expect failed, 2 bad input\n",
          fp);
}

/* The options, then the dashboard or the headless run; SETS has room for argc entries. */
static int run(int argc, char **argv, const char **sets)
{
    const char *config = NULL, *macro = NULL, *play = NULL;
    int headless = 0, nsets = 0;
    double bench_s = 0.0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(argv[i], "--version") == 0) {
            puts("rollroller 0.1");
            return 0;
        } else if ((strcmp(argv[i], "--headless") == 0 && i + 1 < argc && macro) ||
                   (strcmp(argv[i], "--config") == 0 && i + 1 < argc && config)) {
            fprintf(stderr, "rollroller: %s given twice ('%s', then '%s'): give it once\n", argv[i],
                    argv[i][2] == 'h' ? macro : config, argv[i + 1]);
            return 2;
        } else if (strcmp(argv[i], "--headless") == 0 && i + 1 < argc) {
            headless = 1;
            macro = argv[++i];
        } else if (strcmp(argv[i], "--play") == 0 && i + 1 < argc) {
            play = argv[++i];
        } else if (strcmp(argv[i], "--bench-draw") == 0 && i + 1 < argc) {
            /* for `make bench`: the dashboard driven for N s, then its frame rate and CPU shares */
            char *end;
            bench_s = strtod(argv[++i], &end);
            if (end == argv[i] || *end || !(bench_s > 0.0 && bench_s <= 600.0)) { /* (atof took "5x" as 5) */
                fprintf(stderr, "rollroller: --bench-draw SECONDS: from 0 to 600\n");
                return 2;
            }
        } else if (strcmp(argv[i], "--set") == 0 && i + 1 < argc) {
            sets[nsets++] = argv[++i];
        } else if (strncmp(argv[i], "--set=", 6) == 0) {
            sets[nsets++] = argv[i] + 6;
        } else if (strcmp(argv[i], "--config") == 0 && i + 1 < argc) {
            config = argv[++i];
        } else {
            fprintf(stderr, "rollroller: unknown or incomplete option '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    if (headless && play) {
        fputs("rollroller: --play opens the dashboard; --headless runs without one: pick one\n", stderr);
        return 2;
    }
    if (headless && stdin_closed && strcmp(macro, "-") == 0) {
        fputs("rollroller: --headless -: standard input is closed: no macro to read\n", stderr);
        return 2;
    }
    if (headless)
        return headless_run(macro, config, sets, nsets);
    if (play && access(play, R_OK) != 0) {
        fprintf(stderr, "rollroller: --play %s: cannot read it\n", play);
        return 2;
    }
    if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
        fputs("rollroller: the dashboard needs a terminal; use --headless FILE to run a macro without one\n",
              stderr);
        return 2;
    }
    return ui_run(config, sets, nsets, bench_s, play);
}

/* Descriptors 0, 1 and 2 open before any file is: a closed one would be the next file opened (a
 * log) and what is printed would land in it.  A closed stdin or stderr becomes /dev/null; a
 * closed stdout is refused (all it should show would be lost without a word).  0, or -1. */
static int std_fds_open(void)
{
    int closed_out = 0;
    for (int fd = 0; fd <= 2; fd++) {
        if (fcntl(fd, F_GETFD) != -1 || errno != EBADF)
            continue;
        int null = open("/dev/null", O_RDWR);
        if (null != fd) { /* the lowest free descriptor is fd: anything else is beyond help */
            if (null >= 0)
                close(null);
            return -1;
        }
        closed_out |= fd == 1;
        stdin_closed |= fd == 0;
    }
    if (closed_out) {
        fputs("rollroller: standard output is closed: what the run prints would be lost (give >/dev/null to "
              "discard it)\n", stderr);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (std_fds_open() != 0)
        return 2;
    const char **sets = calloc((size_t)argc, sizeof *sets); /* --set NAME=VALUE, in order */
    if (!sets) {
        fputs("rollroller: out of memory\n", stderr);
        return 2;
    }
    int status = run(argc, argv, sets);
    free(sets);
    /* what was printed must have reached stdout (a headless run has said so itself, with exit 2) */
    errno = 0;
    if ((fflush(stdout) != 0 || ferror(stdout)) && (status == 0 || status == 1)) {
        fprintf(stderr, "rollroller: standard output: %s\n", strerror(errno ? errno : EIO));
        status = 2;
    }
    return status;
}

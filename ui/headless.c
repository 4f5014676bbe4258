#include "headless.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "cmd.h"
#include "script.h"
#include "sim.h"
#include "follow.h"

static volatile sig_atomic_t stop_signal;

static void on_signal(int sig)
{
    stop_signal = sig;
}

/* The first error writing stdout (/dev/full, EIO): the run goes on, so its logs are whole, and
 * ends with exit 2 saying so. */
static int stdout_errno;

static void stdout_check(void)
{
    if (ferror(stdout) && !stdout_errno)
        stdout_errno = errno ? errno : EIO;
}

static void print_line(void *user, OutKind kind, const char *text)
{
    (void)user;
    FILE *fp = kind == OUT_ERROR ? stderr : stdout;
    errno = 0;
    fputs(text, fp);
    fputc('\n', fp);
    if (kind == OUT_ERROR)
        fflush(stdout);
    stdout_check();
}

/* The physics' warnings (warn.h) on stderr, at the macro line that ran the steps. */
static void drain_warnings(Sim *sim, const Interp *in)
{
    char text[WARN_TEXT], where[600];
    while (warn_take(&sim->warn, text, sizeof text)) {
        interp_where(in, where, sizeof where);
        fprintf(stderr, "%s: warning: %s\n", where, text);
    }
}

int headless_run(const char *path, const char *config, const char *const *sets, int nsets)
{
    Sim sim;
    char err[1024];
    if (sim_init(&sim, err, sizeof err) != 0) {
        fprintf(stderr, "rollroller: %s\n", err);
        return 2;
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    /* SIGINT, SIGTERM, SIGHUP (the terminal closed) and SIGPIPE end the run between two steps or two
     * commands: the log keeps every row up to there, whole, and the exit status is 128 + the signal */
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
    /* the reader of stdout went away (`| head`): the same end, exit 141 (a log into a FIFO whose
     * reader went away fails with EPIPE instead: exit 2, its message) */
    sigaction(SIGPIPE, &sa, NULL);
    /* past the file size limit (ulimit -f) a write fails with EFBIG instead of killing us: the log
     * then ends on its last whole row and the run stops with the error */
    signal(SIGXFSZ, SIG_IGN);
    sim.interrupt = &stop_signal;

    Follow follow;
    CmdCtx ctx = {.sim = &sim, .print = print_line, .max_run_s = 1e5, .follow = &follow};
    follow_init(&follow, cmd_print_info, &ctx);
    Interp in;
    interp_init(&in, &ctx);
    int status = 0;
    if (cmd_session_start(&ctx, config, sets, nsets, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        status = 2;
    } else if (interp_load_file(&in, path) != 0) {
        fprintf(stderr, "%s\n", in.err);
        status = stop_signal ? 128 + (int)stop_signal : 2; /* a signal while reading a pipe */
    }
    while (status == 0) {
        ScriptStatus st = interp_resume(&in);
        drain_warnings(&sim, &in);
        if (st == SCRIPT_ADVANCE) {
            AdvanceStatus a = interp_advance(&in, 1e300);
            drain_warnings(&sim, &in);
            if (follow.last == FOLLOW_GAIT) { /* `step gait` reached a state change: say which */
                if (!follow.trace)
                    print_line(NULL, OUT_INFO, follow.msg);
                follow.last = FOLLOW_NONE;
            }
            if (a == ADV_BREAK) { /* `pause when`: the run stops here, not an error */
                char where[600];
                interp_where(&in, where, sizeof where);
                char line[sizeof where + sizeof follow.msg + 64];
                snprintf(line, sizeof line, "%s: %s; the run stops here (headless)", where, follow.msg);
                print_line(NULL, OUT_INFO, line);
                break;
            }
            if (a == ADV_ERROR) {
                fprintf(stderr, "%s\n", in.err);
                /* the watchdog stopped a well-formed run: its result failed, as an expect does */
                status = sim.watch.stopped ? 1 : 2;
            } else if (a == ADV_INTERRUPTED) {
                char where[600];
                interp_where(&in, where, sizeof where);
                fprintf(stderr, "%s: interrupted by signal %d at t = %.6g s; the log is complete up to there\n",
                        where, (int)stop_signal, sim.t);
                status = 128 + (int)stop_signal;
            }
            continue;
        }
        if (st == SCRIPT_ERROR) {
            fprintf(stderr, "%s\n", in.err);
            status = 2;
        }
        break;
    }
    const char *file = strcmp(path, "-") == 0 ? "<stdin>" : path;
    errno = 0;
    if (fflush(stdout) != 0)
        stdout_check();
    if (stdout_errno == EPIPE) { /* its reader went away (SIGPIPE, caught): as during a run, 128 + 13 */
        if (status == 0 || status == 1) { /* (a run it interrupted has said so) */
            fprintf(stderr, "%s: the reader of standard output went away (signal %d); the logs are whole\n", file,
                    SIGPIPE);
            status = 128 + SIGPIPE;
        }
    } else if (stdout_errno) {
        fprintf(stderr, "%s: standard output: %s: what the run printed is lost (its logs are whole)\n", file,
                strerror(stdout_errno));
        if (status == 0 || status == 1)
            status = 2;
    }
    /* Every sample recorded reaches the disk, whatever ended the run. */
    if (sim_log_stop_err(&sim, err, sizeof err) != 0) {
        fprintf(stderr, "%s: at the end: %s\n", file, err);
        if (status == 0 || status == 1)
            status = 2;
    }
    if (status == 0 && in.expect_failures > 0)
        status = 1;
    interp_free(&in);
    sim_free(&sim);
    return status;
}

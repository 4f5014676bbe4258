#include "term.h"

#include <curses.h>
#include <errno.h>
#include <fcntl.h>
#include <langinfo.h>
#include <locale.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <term.h>
#include <termios.h>
#include <unistd.h>

static volatile sig_atomic_t quit_sig;
static volatile sig_atomic_t resize_flag;
static volatile sig_atomic_t tstp_flag; ///< a SIGTSTP arrived (kill -TSTP; ^Z itself is a key in raw mode)
static volatile sig_atomic_t cont_flag; ///< a SIGCONT arrived
static volatile sig_atomic_t is_open;

static struct termios saved_tio;
static bool have_tio;
static int saved_stderr = -1; ///< the real stderr while curses runs
static int capture_fd = -1;   ///< the temp file stderr goes to (already unlinked)
static SCREEN *screen;
/* What the crash path writes to leave the alternate screen and show the cursor: built while all
 * is well, written with write(2) from the handler. */
static char restore_seq[256];
static size_t restore_len;

static const int crash_signals[] = {SIGSEGV, SIGABRT, SIGBUS, SIGFPE, SIGILL};

static void on_quit(int sig)
{
    quit_sig = sig;
}

static void on_resize(int sig)
{
    (void)sig;
    resize_flag = 1;
}

static void on_tstp(int sig)
{
    (void)sig;
    tstp_flag = 1;
}

static void on_cont(int sig)
{
    (void)sig;
    cont_flag = 1;
    resize_flag = 1; /* the size may have changed while stopped: SIGWINCH went to the shell */
}

static void write_all(int fd, const char *p, size_t n)
{
    while (n > 0) {
        ssize_t w = write(fd, p, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return;
        p += w;
        n -= (size_t)w;
    }
}

/* Copies what stderr received while curses ran to the real stderr.  Async-signal-safe. */
static void replay_stderr(void)
{
    if (capture_fd < 0 || saved_stderr < 0)
        return;
    char buf[4096];
    if (lseek(capture_fd, 0, SEEK_SET) == 0) {
        ssize_t n;
        while ((n = read(capture_fd, buf, sizeof buf)) > 0)
            write_all(saved_stderr, buf, (size_t)n);
    }
    dup2(saved_stderr, STDERR_FILENO);
    close(saved_stderr);
    close(capture_fd);
    saved_stderr = capture_fd = -1;
}

static void on_crash(int sig)
{
    if (is_open) {
        write_all(STDOUT_FILENO, restore_seq, restore_len);
        if (have_tio)
            tcsetattr(STDIN_FILENO, TCSANOW, &saved_tio);
        is_open = 0;
    }
    replay_stderr();
    static const char msg[] = "rollroller: crashed; the terminal was restored\n";
    write_all(STDERR_FILENO, msg, sizeof msg - 1);
    signal(sig, SIG_DFL);
    raise(sig);
}

static void add_cap(const char *cap)
{
    char *s = tigetstr((char *)cap);
    if (!s || s == (char *)-1)
        return;
    /* drop terminfo padding $<...>: the crash path cannot run tputs */
    for (const char *p = s; *p && restore_len + 1 < sizeof restore_seq; p++) {
        if (p[0] == '$' && p[1] == '<') {
            const char *close = strchr(p, '>');
            if (close) {
                p = close;
                continue;
            }
        }
        restore_seq[restore_len++] = *p;
    }
}

bool term_utf8(void)
{
    const char *cs = nl_langinfo(CODESET);
    return cs && (strcmp(cs, "UTF-8") == 0 || strcmp(cs, "utf8") == 0);
}

int term_check(char *err, size_t errsz)
{
    const char *term = getenv("TERM");
    if (!term || !term[0]) {
        snprintf(err, errsz, "TERM is not set");
        return -1;
    }
    int errret = 0;
    if (setupterm(NULL, STDOUT_FILENO, &errret) != OK) {
        snprintf(err, errsz, "the terminal type '%s' is unknown here", term);
        return -1;
    }
    char *cup = tigetstr("cup");
    bool ok = cup && cup != (char *)-1;
    del_curterm(cur_term);
    if (!ok) {
        snprintf(err, errsz, "the terminal type '%s' cannot move the cursor", term);
        return -1;
    }
    return 0;
}

static void install(int sig, void (*fn)(int), int flags)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = fn;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = flags;
    sigaction(sig, &sa, NULL);
}

static void at_exit_restore(void)
{
    term_close();
}

int term_open(char *err, size_t errsz)
{
    static bool atexit_done;
    setlocale(LC_ALL, "");
    have_tio = tcgetattr(STDIN_FILENO, &saved_tio) == 0;

    /* stderr goes to an unlinked temp file while curses owns the screen. */
    const char *tmp = getenv("TMPDIR");
    char path[512];
    snprintf(path, sizeof path, "%s/rollroller-stderr-XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
    int fd = mkstemp(path);
    if (fd >= 0) {
        unlink(path);
        fflush(stderr);
        saved_stderr = dup(STDERR_FILENO);
        if (saved_stderr >= 0 && dup2(fd, STDERR_FILENO) >= 0) {
            capture_fd = fd;
            fcntl(saved_stderr, F_SETFD, FD_CLOEXEC);
            fcntl(capture_fd, F_SETFD, FD_CLOEXEC);
        } else {
            if (saved_stderr >= 0)
                close(saved_stderr);
            saved_stderr = -1;
            close(fd);
        }
    }

    /* Ours before curses starts: ncurses installs its own only where the default is in place.
     * That holds for SIGTSTP too: ncurses's handler would call endwin() inside the signal
     * handler; ours sets a flag and the loop stops the program (term_suspend). */
    install(SIGINT, on_quit, 0);
    install(SIGTERM, on_quit, 0);
    install(SIGHUP, on_quit, 0);
    install(SIGWINCH, on_resize, SA_RESTART);
    install(SIGTSTP, on_tstp, SA_RESTART);
    install(SIGCONT, on_cont, SA_RESTART);
    install(SIGPIPE, SIG_IGN, 0);
    install(SIGXFSZ, SIG_IGN, 0); /* past ulimit -f a log write fails (EFBIG): the log ends on a whole row */
    for (size_t i = 0; i < sizeof crash_signals / sizeof crash_signals[0]; i++)
        install(crash_signals[i], on_crash, SA_RESETHAND | SA_NODEFER);

    screen = newterm(NULL, stdout, stdin);
    if (!screen) {
        replay_stderr();
        snprintf(err, errsz, "cannot start curses on this terminal (TERM=%s)", getenv("TERM") ? getenv("TERM") : "");
        return -1;
    }
    set_term(screen);
    restore_len = 0;
    add_cap("sgr0");
    add_cap("cnorm");
    add_cap("rmkx");
    add_cap("rmcup");
    is_open = 1;
    if (!atexit_done) {
        atexit(at_exit_restore);
        atexit_done = true;
    }
    raw();
    noecho();
    nonl();
    keypad(stdscr, TRUE);
    nodelay(stdscr, TRUE);
    set_escdelay(25);
    curs_set(0);
    if (has_colors()) {
        start_color();
        use_default_colors();
    }
    return 0;
}

bool term_is_open(void)
{
    return is_open;
}

void term_close(void)
{
    if (is_open) {
        is_open = 0;
        curs_set(1);
        endwin();
        if (screen) {
            delscreen(screen);
            screen = NULL;
        }
        if (have_tio)
            tcsetattr(STDIN_FILENO, TCSANOW, &saved_tio);
        fflush(stdout);
    }
    fflush(stderr);
    replay_stderr();
}

int term_quit_signal(void)
{
    return quit_sig;
}

bool term_take_resize(void)
{
    if (!resize_flag)
        return false;
    resize_flag = 0;
    return true;
}

void term_resize(void)
{
    struct winsize ws;
    if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_row > 0 && ws.ws_col > 0)
        resizeterm(ws.ws_row, ws.ws_col);
    clearok(curscr, TRUE);
}

bool term_take_suspend(void)
{
    if (!tstp_flag)
        return false;
    tstp_flag = 0;
    return true;
}

bool term_take_continued(void)
{
    if (!cont_flag)
        return false;
    cont_flag = 0;
    return true;
}

/* Back from a stop: the size may have changed, and the whole screen must be repainted (the
 * shell wrote over it). */
static void resume_screen(void)
{
    term_resize();
    clearok(curscr, TRUE);
}

bool term_suspend(bool whole_group)
{
    if (!is_open)
        return false;
    /* SIGTTOU blocked: the restore must happen even when the shell has taken the terminal back
     * already (a SIGTSTP from outside to the whole group stops a wrapper such as make first, and
     * the shell then reclaims the terminal at once); a background tcsetattr would stop us
     * half-way, the tty left raw.  No def_prog_mode(): ncurses keeps the modes raw() and
     * noecho() set, and the tty may hold the shell's by now. */
    sigset_t ttou, old;
    sigemptyset(&ttou);
    sigaddset(&ttou, SIGTTOU);
    sigprocmask(SIG_BLOCK, &ttou, &old);
    endwin(); /* leaves the alternate screen, cursor shown, the shell's tty modes */
    if (have_tio)
        tcsetattr(STDIN_FILENO, TCSADRAIN, &saved_tio);
    fflush(stdout);
    sigprocmask(SIG_SETMASK, &old, NULL);
    /* Stop as the terminal's ^Z would have: SIGTSTP with its default action, to the whole
     * process group when it stands for the key (`make run` waits for us: stopping only this
     * process would leave the shell waiting for make, the screen already given up).  In an
     * orphaned process group (no job-control shell above) the kernel discards it and
     * kill returns at once. */
    cont_flag = 0;
    struct sigaction dfl, ours;
    memset(&dfl, 0, sizeof dfl);
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(SIGTSTP, &dfl, &ours);
    sigset_t tstp;
    sigemptyset(&tstp);
    sigaddset(&tstp, SIGTSTP);
    sigprocmask(SIG_UNBLOCK, &tstp, &old);
    kill(whole_group ? 0 : getpid(), SIGTSTP);
    /* Continued (SIGCONT, whose handler ran before kill returned), or never stopped. */
    sigprocmask(SIG_SETMASK, &old, NULL);
    sigaction(SIGTSTP, &ours, NULL);
    bool stopped = cont_flag != 0;
    cont_flag = 0;
    tstp_flag = 0;
    /* Settings changed while suspended (stty) should stick, as ncurses does: take the modes
     * the shell hands back as the ones to restore at the end.  Only in the foreground: after
     * `bg` the shell may be reading its next line in its own modes. */
    struct termios now;
    if (stopped && have_tio && tcgetpgrp(STDIN_FILENO) == getpgrp() && tcgetattr(STDIN_FILENO, &now) == 0) {
        saved_tio = now;
        def_shell_mode();
    }
    resume_screen(); /* the next refresh re-enters curses: prog modes, alternate screen, keypad */
    return stopped;
}

void term_resume(void)
{
    if (!is_open)
        return;
    /* Stopped without our knowing (SIGSTOP): the shell may have changed the tty modes, left
     * the alternate screen or keypad mode.  Leave curses and let the next refresh re-enter it
     * in full; the prog modes ncurses keeps are ours (raw()...), not what the tty has now. */
    if (!isendwin())
        endwin();
    resume_screen();
}

/* wide-character curses (waddnwstr) and wcwidth */
#define _XOPEN_SOURCE 700
#define NCURSES_WIDECHAR 1

#include "cmdline.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <wchar.h>

#include <readline/history.h>
#include <readline/readline.h>

#include "cmd.h"
#include "gaits.h"
#include "keys.h"
#include "robot.h"
#include "sim.h"
#include "telemetry.h"

#define INQ_CAP 64
#define LINEQ_CAP 32
#define HISTORY_MAX 1000

static CmdlineHooks hooks;
static bool is_open;
static bool installed;
static unsigned char inq[INQ_CAP];
static int inq_head, inq_n;
static char *lineq[LINEQ_CAP];
static int lineq_n;
static bool line_done;
static char hist_path[600];
static FILE *null_out;

/* ---- input: curses keys -> bytes readline reads ------------------------------------------ */

static void inq_push(int byte)
{
    if (inq_n < INQ_CAP) {
        inq[(inq_head + inq_n) % INQ_CAP] = (unsigned char)byte;
        inq_n++;
    }
}

static int cl_getc(FILE *fp)
{
    (void)fp;
    if (inq_n == 0)
        return 0; /* never asked for more than we queued: a NUL is a harmless set-mark */
    int c = inq[inq_head];
    inq_head = (inq_head + 1) % INQ_CAP;
    inq_n--;
    return c;
}

static int cl_input_available(void)
{
    return inq_n > 0;
}

static void cl_redisplay(void)
{
    /* The dashboard redraws the line every frame, and right after each key. */
}

static void cl_on_line(char *line)
{
    line_done = true;
    if (!line)
        return; /* ^D on an empty line: just close */
    if (line[0]) {
        HIST_ENTRY *last = history_length > 0 ? history_get(history_base + history_length - 1) : NULL;
        if (!last || strcmp(last->line, line) != 0)
            add_history(line);
    }
    if (lineq_n < LINEQ_CAP)
        lineq[lineq_n++] = line;
    else
        free(line);
}

char *cmdline_take(void)
{
    if (lineq_n == 0)
        return NULL;
    char *line = lineq[0];
    memmove(lineq, lineq + 1, sizeof lineq[0] * (size_t)(lineq_n - 1));
    lineq_n--;
    return line;
}

/* ---- completion from the command table -------------------------------------------------- */

#define MAXC 1024
static const char *cands[MAXC];
static int ncands;
static char gen_buf[4096]; /* storage for candidates built here (G1..G4, alternatives) */
static size_t gen_used;

static void cand_add(const char *s)
{
    if (ncands < MAXC && s && s[0])
        cands[ncands++] = s;
}

static const char *gen_store(const char *s, size_t n)
{
    if (gen_used + n + 1 > sizeof gen_buf)
        return NULL;
    char *p = gen_buf + gen_used;
    memcpy(p, s, n);
    p[n] = '\0';
    gen_used += n + 1;
    return p;
}

static void add_commands(void)
{
    for (const Command *c = cmd_table; c->name; c++)
        cand_add(c->name);
    if (hooks.macro_name)
        for (int i = 0; hooks.macro_name(hooks.user, i); i++)
            cand_add(hooks.macro_name(hooks.user, i));
}

static void add_params(bool settings)
{
    for (const RobotParam *p = robot_params; p->name; p++)
        cand_add(p->name);
    if (settings)
        for (const SimSetting *s = sim_settings; s->name; s++)
            cand_add(s->name);
}

static void add_columns(void)
{
    for (int i = 0; i < TM_COUNT; i++)
        cand_add(telemetry_columns[i].name);
}

static void add_expr_names(void)
{
    static const char *const fns[] = {"abs", "sqrt", "sin", "cos", "deg", "mean", "std", "min", "max", "ptp",
                                      "rms", "pi", "and", "or", "not", NULL};
    add_columns();
    add_params(false);
    for (int i = 0; fns[i]; i++)
        cand_add(fns[i]);
}

/* One usage token: "a|b|c" alternatives, "G1..G4" ranges, lowercase literals. */
static void add_token_alternatives(const char *tok)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", tok);
    char *save = NULL;
    for (char *alt = strtok_r(buf, "|", &save); alt; alt = strtok_r(NULL, "|", &save)) {
        char *dots = strstr(alt, "..");
        if (dots && dots > alt && dots[-1] >= '0' && dots[-1] <= '9') {
            /* P1..P4 */
            size_t plen = (size_t)(dots - 1 - alt);
            int lo = dots[-1] - '0';
            const char *hi_s = dots + 2 + plen;
            int hi = (strlen(dots + 2) > plen && hi_s[0] >= '0' && hi_s[0] <= '9') ? hi_s[0] - '0' : lo;
            for (int k = lo; k <= hi; k++) {
                char one[64];
                snprintf(one, sizeof one, "%.*s%d", (int)plen, alt, k);
                cand_add(gen_store(one, strlen(one)));
            }
            continue;
        }
        static const char *const placeholders[] = {"FILE", "SECONDS", "NAME", "VALUE", "EXPR", "COLUMN", "COMMAND",
                                                   "KEY", "TEXT", "SCALE", "N", "S", "DEG", NULL};
        bool placeholder = false;
        for (int i = 0; placeholders[i]; i++)
            placeholder |= strncmp(alt, placeholders[i], strlen(placeholders[i])) == 0 &&
                           (alt[strlen(placeholders[i])] == '\0' || alt[strlen(placeholders[i])] == '.');
        bool literal = true;
        for (const char *p = alt; *p; p++)
            if ((*p >= 'A' && *p <= 'Z') || *p == '.')
                literal = false;
        if (!placeholder && (literal || strchr(tok, '|')))
            cand_add(gen_store(alt, strlen(alt)));
    }
}

/* Candidates for argument ARGPOS (1-based) of the command in words[0]; returns true when the
 * argument is a file name (readline's own filename completion then takes over). */
static bool arg_candidates(char **words, int nwords, int argpos)
{
    char why[256];
    const Command *c = cmd_find(words[0], why, sizeof why);
    if (!c)
        return false;
    const char *name = c->name;
    const char *prev = argpos >= 2 && argpos - 1 < nwords ? words[argpos - 1] : "";
    if (strcmp(name, "bind") == 0 || strcmp(name, "cmdline") == 0) {
        int shift = strcmp(name, "bind") == 0 ? 1 : 0;
        if (shift && argpos == 1) {
            for (int i = 0; keys_names[i]; i++)
                cand_add(keys_names[i]);
            return false;
        }
        if (argpos == 1 + shift) {
            add_commands();
            return false;
        }
        return arg_candidates(words + 1 + shift, nwords - 1 - shift, argpos - 1 - shift);
    }
    if (strcmp(name, "help") == 0) {
        add_commands();
        return false;
    }
    if (strcmp(name, "set") == 0 || strcmp(name, "get") == 0) {
        bool set = name[0] == 's'; /* set NAME VALUE [NAME VALUE ...]: names at odd places */
        if (argpos == 1 || (set && argpos % 2 == 1)) {
            add_params(true);
            if (!set)
                add_columns();
        } else if (argpos == 2 || set) {
            const SimSetting *s = sim_setting_find(prev);
            for (int i = 0; s && s->choices && s->choices[i]; i++)
                cand_add(s->choices[i]);
        }
        return false;
    }
    if (strcmp(name, "model") == 0) {
        for (int i = 0; sim_models[i]; i++)
            cand_add(sim_models[i]->name);
        return false;
    }
    if (strcmp(name, "preset") == 0) {
        for (const RobotPreset *p = robot_presets; p->name; p++)
            cand_add(p->name);
        return false;
    }
    if (strcmp(name, "gait") == 0) {
        if (argpos == 1 || (argpos == 2 && strcmp(prev, "explain") == 0)) {
            for (int i = 0; gaits_name(i); i++)
                cand_add(gaits_name(i));
            if (argpos == 1) {
                cand_add("explain");
                cand_add("stop");
            }
        } else {
            cand_add("cycles");
            cand_add("speed");
            cand_add("push");
            cand_add("radius");
        }
        return false;
    }
    if (strcmp(name, "state") == 0) {
        static const char *const st[] = {"theta", "theta_dot", "gamma", "gamma_dot", "phi", NULL};
        if (argpos == 1)
            for (int i = 0; st[i]; i++)
                cand_add(st[i]);
        return false;
    }
    if (strcmp(name, "torque") == 0) {
        if (argpos == 1) {
            cand_add("off");
            cand_add("step");
        } else if (argpos == 2) {
            cand_add("for");
        }
        return false;
    }
    if (strcmp(name, "expect") == 0 || strcmp(name, "echo") == 0) {
        add_expr_names();
        return false;
    }
    if (strcmp(name, "wait") == 0) {
        if (argpos == 1)
            cand_add("until");
        else
            add_expr_names(), cand_add("timeout");
        return false;
    }
    if (strcmp(name, "stats") == 0 || strcmp(name, "plot") == 0) {
        add_columns();
        if (argpos == 1)
            add_token_alternatives(c->args[0] == '[' ? c->args + 1 : c->args);
        return false;
    }
    /* Generic: the usage string of the table row. */
    char args[256];
    snprintf(args, sizeof args, "%s", c->args);
    char *toks[32];
    int ntok = 0;
    char *save = NULL;
    for (char *t = strtok_r(args, " ", &save); t && ntok < 32; t = strtok_r(NULL, " ", &save)) {
        while (*t == '[')
            t++;
        size_t n = strlen(t);
        while (n > 0 && (t[n - 1] == ']'))
            t[--n] = '\0';
        if (!*t || strcmp(t, "|") == 0 || strcmp(t, "...") == 0)
            continue;
        toks[ntok++] = t;
    }
    if (ntok == 0)
        return false;
    const char *tok = argpos - 1 < ntok ? toks[argpos - 1] : NULL;
    if (!tok) {
        size_t n = strlen(toks[ntok - 1]);
        if (n > 3 && strcmp(toks[ntok - 1] + n - 3, "...") == 0)
            tok = toks[ntok - 1];
        else
            return false;
    }
    if (strncmp(tok, "FILE", 4) == 0 || strstr(tok, "|FILE") || (strstr(tok, "FILE") && strchr(tok, '|'))) {
        add_token_alternatives(tok);
        return true;
    }
    if (strncmp(tok, "EXPR", 4) == 0) {
        add_expr_names();
        return false;
    }
    if (strncmp(tok, "COLUMN", 6) == 0) {
        add_columns();
        return false;
    }
    if (strncmp(tok, "COMMAND", 7) == 0) {
        add_commands();
        return false;
    }
    if (strncmp(tok, "NAME", 4) == 0) {
        add_params(true);
        return false;
    }
    add_token_alternatives(tok);
    return false;
}

static int cand_index;

static char *cand_generator(const char *text, int state)
{
    if (state == 0)
        cand_index = 0;
    size_t n = strlen(text);
    while (cand_index < ncands) {
        const char *s = cands[cand_index++];
        if (strncmp(s, text, n) == 0) {
            /* no duplicates */
            bool dup = false;
            for (int i = 0; i < cand_index - 1; i++)
                if (strcmp(cands[i], s) == 0)
                    dup = true;
            if (!dup)
                return strdup(s);
        }
    }
    return NULL;
}

static char **cl_complete(const char *text, int start, int end)
{
    (void)end;
    ncands = 0;
    gen_used = 0;
    char before[1024];
    int len = start < (int)sizeof before - 1 ? start : (int)sizeof before - 1;
    memcpy(before, rl_line_buffer, (size_t)len);
    before[len] = '\0';
    char *words[64];
    int nw = 0;
    char *save = NULL;
    for (char *w = strtok_r(before, " \t", &save); w && nw < 64; w = strtok_r(NULL, " \t", &save))
        words[nw++] = w;
    bool files = false;
    if (nw == 0)
        add_commands();
    else
        files = arg_candidates(words, nw, nw);
    if (files && (ncands == 0 || !text[0])) {
        rl_attempted_completion_over = 0;
        return NULL;
    }
    rl_attempted_completion_over = 1;
    char **m = rl_completion_matches(text, cand_generator);
    if (!m && files) {
        rl_attempted_completion_over = 0;
        return NULL;
    }
    return m;
}

/* The listing in rows of the message area's width.  One longer than the area is cut to its first
 * rows and says how many more there are (at 80x24 'set <Tab><Tab>' showed the last rows only,
 * from floor_k on: R, Ms, dt... had scrolled away). */
static void cl_display_matches(char **matches, int num, int max_len)
{
    (void)max_len;
    if (!hooks.message)
        return;
    enum { MAX_ROWS = 64 };
    char lines[MAX_ROWS][200]; /* a message line holds UI_MSG_LEN - 1 bytes */
    int last[MAX_ROWS];        /* the last match each row holds */
    int width = COLS > 20 ? COLS - 2 : 78;
    if (width >= (int)sizeof lines[0])
        width = (int)sizeof lines[0] - 1;
    int nrows = 0;
    size_t used = 0;
    for (int i = 1; i <= num && nrows <= MAX_ROWS; i++) {
        size_t n = strlen(matches[i]);
        if (nrows == 0 || (used && used + n + 2 > (size_t)width)) {
            if (nrows == MAX_ROWS)
                break;
            lines[nrows++][0] = '\0';
            used = 0;
        }
        char *line = lines[nrows - 1];
        used += (size_t)snprintf(line + used, sizeof lines[0] - used, "%s%s", used ? "  " : "", matches[i]);
        if (used >= sizeof lines[0])
            used = sizeof lines[0] - 1;
        last[nrows - 1] = i;
    }
    int rows = hooks.message_rows ? hooks.message_rows(hooks.user) : 0;
    int show = rows >= 2 && nrows > rows ? rows - 1 : nrows;
    for (int r = 0; r < show; r++)
        hooks.message(hooks.user, lines[r]);
    if (show < nrows) {
        char more[120];
        snprintf(more, sizeof more, "... and %d more: type a letter or two, then Tab", num - last[show - 1]);
        hooks.message(hooks.user, more);
    }
}

/* ---- history ---------------------------------------------------------------------------- */

static int mkdir_p(char *path)
{
    for (char *p = path + 1; *p; p++) {
        if (*p == '/') {
            *p = '\0';
            if (mkdir(path, 0700) != 0 && errno != EEXIST) {
                *p = '/';
                return -1;
            }
            *p = '/';
        }
    }
    return mkdir(path, 0700) == 0 || errno == EEXIST ? 0 : -1;
}

const char *cmdline_history_path(void)
{
    return hist_path;
}

static void history_path_find(void)
{
    const char *state = getenv("XDG_STATE_HOME");
    const char *home = getenv("HOME");
    char dir[512];
    if (state && state[0] == '/')
        snprintf(dir, sizeof dir, "%s/rollroller", state);
    else if (home && home[0])
        snprintf(dir, sizeof dir, "%s/.local/state/rollroller", home);
    else {
        hist_path[0] = '\0';
        return;
    }
    if (mkdir_p(dir) != 0) {
        hist_path[0] = '\0';
        return;
    }
    snprintf(hist_path, sizeof hist_path, "%s/history", dir);
}

/* ---- lifecycle ---------------------------------------------------------------------------- */

int cmdline_init(const CmdlineHooks *h)
{
    hooks = h ? *h : (CmdlineHooks){0};
    null_out = fopen("/dev/null", "w");
    rl_readline_name = "rollroller";
    rl_catch_signals = 0;
    rl_catch_sigwinch = 0;
    rl_change_environment = 0;
    rl_prep_term_function = NULL;
    rl_deprep_term_function = NULL;
    rl_getc_function = cl_getc;
    rl_input_available_hook = cl_input_available;
    rl_redisplay_function = cl_redisplay;
    rl_instream = stdin;
    rl_outstream = null_out ? null_out : stdout;
    rl_attempted_completion_function = cl_complete;
    rl_completion_display_matches_hook = cl_display_matches;
    rl_variable_bind("bell-style", "none");
    rl_variable_bind("horizontal-scroll-mode", "on");
    rl_completion_query_items = 10000;
    using_history();
    stifle_history(HISTORY_MAX);
    history_path_find();
    if (hist_path[0])
        read_history(hist_path);
    return 0;
}

void cmdline_free(void)
{
    if (installed) {
        rl_callback_handler_remove();
        installed = false;
    }
    is_open = false;
    if (hist_path[0] && write_history(hist_path) == 0)
        history_truncate_file(hist_path, HISTORY_MAX);
    clear_history();
    while (lineq_n > 0)
        free(cmdline_take());
    if (null_out) {
        rl_outstream = NULL;
        fclose(null_out);
        null_out = NULL;
    }
    hooks = (CmdlineHooks){0};
}

void cmdline_open(const char *prefill)
{
    inq_n = 0;
    line_done = false;
    rl_callback_handler_install(":", cl_on_line);
    installed = true;
    is_open = true;
    if (prefill && prefill[0]) {
        rl_insert_text(prefill);
        rl_point = rl_end;
    }
}

/* Esc drops the line: readline's state goes back to what Enter would have left, by its public
 * interface.  Walking the history leaves three things behind that readline's own end of a line
 * (readline_internal_teardown) cleans up and a bare handler_remove does not: the edits made to
 * history entries (each holds its undo list in ->data), the line typed before walking
 * (_rl_saved_line_for_history, with its undo list), and rl_undo_list itself, which points into one
 * of those.  Left there, the next rl_initialize frees the saved line's undo list while a history
 * entry still holds part of it: a double free a few opens later (issue 10.2). */
static void cl_drop_line(void)
{
    rl_callback_sigcleanup(); /* a half-done incremental search or key sequence */
    if (current_history())
        rl_maybe_replace_line(); /* on an entry: its edits into it, like every other entry's */
    else
        rl_free_undo_list(); /* at the end of the history: the typed line's own edits */
    /* every entry edited, back to its text (what revert-all-at-newline does at Enter) */
    for (int i = 0; i < history_length; i++) {
        HIST_ENTRY *h = history_get(history_base + i);
        if (!h || !h->data)
            continue;
        history_set_pos(i);
        rl_replace_line(h->line, 0);
        rl_undo_list = (UNDO_LIST *)h->data;
        h->data = NULL;
        while (rl_undo_list)
            rl_do_undo();
        HIST_ENTRY *old = replace_history_entry(i, rl_line_buffer, NULL);
        if (old)
            free_history_entry(old);
    }
    using_history();
    /* the line typed before walking the history, and its undo list (readline rings no bell here:
     * bell-style none) */
    if (history_length > 0)
        rl_maybe_unsave_line();
    rl_free_line_state(); /* rl_undo_list, a numeric argument, a keyboard macro half defined */
    rl_replace_line("", 1);
    rl_point = rl_end = rl_mark = 0;
}

void cmdline_close(void)
{
    if (installed) {
        cl_drop_line();
        rl_callback_handler_remove();
        installed = false;
    }
    inq_n = 0;
    is_open = false;
}

bool cmdline_is_open(void)
{
    return is_open;
}

/* Readline never owns the terminal here (prep/deprep are off, its output goes to /dev/null), so
 * a stop needs neither rl_cleanup_after_signal nor rl_reset_after_signal: the line being typed,
 * its point, mark, undo list and a half-typed key sequence are kept as they are, snapshot and
 * restored around the stop. */
static struct readline_state suspended_state;
static bool suspended;

void cmdline_suspend(void)
{
    inq_n = 0;
    suspended = installed && rl_save_state(&suspended_state) == 0;
}

void cmdline_resume(void)
{
    if (suspended && installed)
        rl_restore_state(&suspended_state);
    suspended = false;
}

void cmdline_key(int key)
{
    if (!is_open)
        return;
    if (key == 27 || key == 3 || key == 7) { /* Esc, ^C, ^G: cancel */
        cmdline_close();
        return;
    }
    switch (key) {
    case KEY_LEFT: inq_push(2); break;      /* ^B */
    case KEY_RIGHT: inq_push(6); break;     /* ^F */
    case KEY_UP: inq_push(16); break;       /* ^P */
    case KEY_DOWN: inq_push(14); break;     /* ^N */
    case KEY_HOME: inq_push(1); break;      /* ^A */
    case KEY_END: inq_push(5); break;       /* ^E */
    case KEY_BACKSPACE: inq_push(127); break;
    case KEY_DC:
        if (rl_point < rl_end)
            inq_push(4); /* ^D deletes under the cursor; on an empty line it would close */
        break;
    case KEY_ENTER: inq_push('\r'); break;
    default:
        if (key >= 0 && key < 256)
            inq_push(key);
        break;
    }
    while (inq_n > 0 && installed) {
        rl_callback_read_char();
        if (line_done) {
            line_done = false;
            /* The handler has the line; the command line closes after each line. */
            rl_callback_handler_remove();
            installed = false;
            is_open = false;
            inq_n = 0;
            break;
        }
    }
}

int cmdline_draw(WINDOW *win, int y, int width)
{
    if (width < 4)
        return 0;
    const char *buf = rl_line_buffer ? rl_line_buffer : "";
    int point = rl_point;
    /* columns of each character (rl_point is a byte offset) */
    wchar_t wbuf[1024];
    int wcol[1025];
    int nw = 0, cursor_col = 0, col = 0;
    mbstate_t st;
    memset(&st, 0, sizeof st);
    size_t off = 0, len = strlen(buf);
    while (off < len && nw < 1023) {
        if ((int)off == point)
            cursor_col = col;
        wchar_t wc;
        size_t n = mbrtowc(&wc, buf + off, len - off, &st);
        if (n == (size_t)-1 || n == (size_t)-2) {
            wc = L'?';
            n = 1;
            memset(&st, 0, sizeof st);
        } else if (n == 0) {
            break;
        }
        int w = wcwidth(wc);
        if (w < 0) {
            wc = L'?';
            w = 1;
        }
        wbuf[nw] = wc;
        wcol[nw] = col;
        nw++;
        col += w;
        off += n;
    }
    if ((int)off <= point)
        cursor_col = col;
    wcol[nw] = col;
    int avail = width - 2; /* ':' and room for the cursor */
    int first_col = cursor_col > avail ? cursor_col - avail : 0;
    wmove(win, y, 0);
    wclrtoeol(win);
    waddch(win, ':');
    for (int i = 0; i < nw; i++) {
        if (wcol[i] < first_col)
            continue;
        if (wcol[i + 1] - first_col > avail)
            break;
        waddnwstr(win, &wbuf[i], 1);
    }
    return 1 + cursor_col - first_col;
}

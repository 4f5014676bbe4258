#include "script.h"

#include <errno.h>
#include <math.h>
#include <sys/stat.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "expr.h"
#include "infile.h"
#include "follow.h"

/* ---- lexer ------------------------------------------------------------------------------ */

int script_split(char *line, char **argv, int max, char *err, size_t errsz)
{
    int argc = 0;
    char *p = line;
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')
            p++;
        if (!*p || *p == '#')
            return argc;
        if (argc == max) {
            snprintf(err, errsz, "too many words on one line (at most %d)", max);
            return -1;
        }
        if (*p == '"') {
            char *start = ++p, *w = p;
            while (*p && *p != '"') {
                if (*p == '\\' && (p[1] == '"' || p[1] == '\\'))
                    p++;
                *w++ = *p++;
            }
            if (*p != '"') {
                snprintf(err, errsz, "unclosed quote");
                return -1;
            }
            p++;
            *w = '\0';
            argv[argc++] = start;
            if (*p && *p != ' ' && *p != '\t' && *p != '\r' && *p != '\n' && *p != '#') {
                snprintf(err, errsz, "a quoted word must be followed by a blank");
                return -1;
            }
            if (*p == '#')
                return argc;
            if (*p)
                *p++ = '\0';
        } else {
            argv[argc++] = p;
            while (*p && *p != ' ' && *p != '\t' && *p != '\r' && *p != '\n' && *p != '#')
                p++;
            if (*p == '#') {
                *p = '\0';
                return argc;
            }
            if (*p)
                *p++ = '\0';
        }
    }
}

/* ---- programs: parsed files, owning their memory ---------------------------------------- */

struct Program {
    char *file;
    char *text;       ///< the file's text, split in place; argv point into it
    Block top;
    Block **blocks;   ///< repeat bodies, owned
    int nblocks, capblocks;
    char ***argvs;    ///< argv arrays, owned
    int nargvs, capargvs;
    Macro **macros;   ///< macros this file defines, owned here, registered on success
    int nmacros, capmacros;
    char *orig;       ///< programs that define macros: the text as loaded, to know it again
    size_t orig_len;
    unsigned long gen; ///< the interpreter's macro_gen when this program's bindings were last valid
};

static int grow(void **items, int *cap, int n, size_t size)
{
    if (n < *cap)
        return 0;
    int next = *cap ? *cap * 2 : 8;
    void *p = realloc(*items, (size_t)next * size);
    if (!p)
        return -1;
    *items = p;
    *cap = next;
    return 0;
}

#define PUSH(arr, n, cap, value)                                                                   \
    (grow((void **)&(arr), &(cap), (n), sizeof *(arr)) == 0 ? ((arr)[(n)++] = (value), 0) : -1)

static void block_free(Block *b)
{
    free(b->items);
    b->items = NULL;
    b->n = b->cap = 0;
}

static void program_free(Program *p)
{
    if (!p)
        return;
    block_free(&p->top);
    for (int i = 0; i < p->nblocks; i++) {
        block_free(p->blocks[i]);
        free(p->blocks[i]);
    }
    for (int i = 0; i < p->nargvs; i++)
        free(p->argvs[i]);
    for (int i = 0; i < p->nmacros; i++) {
        block_free(&p->macros[i]->body);
        free(p->macros[i]->name);
        free(p->macros[i]);
    }
    free(p->blocks);
    free(p->argvs);
    free(p->macros);
    free(p->text);
    free(p->orig);
    free(p->file);
    free(p);
}

/* ---- parser ----------------------------------------------------------------------------- */

typedef struct Parser {
    Interp *in;
    Program *prog;
    char *err;
    size_t errsz;
    /* The macros that files played on lines before define (issue: 'play lib.rr' then 'm' was
     * refused as an ambiguous prefix, since lib.rr's macros exist only once its play has run).
     * Read from the files before the run; a call of one binds by name when it runs. */
    char **played;      ///< macro names those files define, owned
    int nplayed, capplayed;
    char **scanned;     ///< the files read for them, owned (each once)
    int nscanned, capscanned;
    bool played_unread; ///< a played file could not be read before the run (a pipe, missing): any
                        ///< name after it may be its macro, bound when it runs (the play says why it failed)
} Parser;

static void parser_free(Parser *ps)
{
    for (int i = 0; i < ps->nplayed; i++)
        free(ps->played[i]);
    for (int i = 0; i < ps->nscanned; i++)
        free(ps->scanned[i]);
    free(ps->played);
    free(ps->scanned);
}

static int perr(Parser *ps, int line, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int perr(Parser *ps, int line, const char *fmt, ...)
{
    char msg[900];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(ps->err, ps->errsz, "%s:%d: %s", ps->prog->file, line, msg);
    return -1;
}

static Macro *find_macro_in(Macro **list, int n, const char *name)
{
    for (int i = 0; i < n; i++)
        if (strcmp(list[i]->name, name) == 0)
            return list[i];
    return NULL;
}

const Macro *interp_find_macro(const Interp *in, const char *name)
{
    return find_macro_in(in->macros, in->nmacros, name);
}


static bool parser_played_defines(const Parser *ps, const char *name)
{
    for (int i = 0; i < ps->nplayed; i++)
        if (strcmp(ps->played[i], name) == 0)
            return true;
    return false;
}

#define SCAN_MAX_DEPTH 8 /* files played by played files, read for their macro names */

/* The macro names file PATH defines, and those of the files it plays in turn, into ps->played. Only
 * a regular file is read (a pipe would be used up, '-' is the macro itself); one that cannot be read
 * leaves ps->played_unread set. Out of memory: the same (the names bind when they run). */
static void parser_scan_played(Parser *ps, const char *path, int depth)
{
    for (int i = 0; i < ps->nscanned; i++)
        if (strcmp(ps->scanned[i], path) == 0)
            return;
    char *copy = strdup(path);
    if (!copy || PUSH(ps->scanned, ps->nscanned, ps->capscanned, copy) != 0) {
        free(copy);
        ps->played_unread = true;
        return;
    }
    struct stat sb;
    const CmdCtx *ctx = ps->in->ctx;
    char *buf = NULL, why[600];
    size_t len;
    if (strcmp(path, "-") == 0 || (ctx && ctx->sandbox && strchr(path, '/')) || stat(path, &sb) != 0 ||
        !S_ISREG(sb.st_mode) || infile_read(path, "the macro file", SCRIPT_MAX_FILE, false, &buf, &len, why, sizeof why) != 0) {
        ps->played_unread = true;
        return;
    }
    for (char *p = buf; p && *p;) {
        char *nl = strchr(p, '\n');
        if (nl)
            *nl = '\0';
        char *argv[SCRIPT_MAX_WORDS];
        int argc = strlen(p) > CMD_MAX_LINE ? -1 : script_split(p, argv, SCRIPT_MAX_WORDS, why, sizeof why);
        p = nl ? nl + 1 : NULL;
        if (argc != 2)
            continue;
        if (strcmp(argv[0], "macro") == 0) {
            char *name = parser_played_defines(ps, argv[1]) ? NULL : strdup(argv[1]);
            if (name && PUSH(ps->played, ps->nplayed, ps->capplayed, name) != 0) {
                free(name);
                ps->played_unread = true;
            }
            continue;
        }
        const Command *c = cmd_find(argv[0], why, 0);
        if (c && strcmp(c->name, "play") == 0 && strcmp(argv[1], "stop") != 0) {
            if (depth < SCAN_MAX_DEPTH)
                parser_scan_played(ps, argv[1], depth + 1);
            else
                ps->played_unread = true;
        }
    }
    free(buf);
}

static bool macro_name_ok(const char *name)
{
    return name[0] == '_' || (name[0] >= 'a' && name[0] <= 'z') || (name[0] >= 'A' && name[0] <= 'Z');
}

typedef struct Open {
    Block *block;
    const char *what; ///< "repeat" or "macro"
    int line;
} Open;

/* Every command word seen on a line is checked here, so that a macro file with a typo or a
 * wrong argument count is refused before any of it runs. */
static int parse_command(Parser *ps, int line, int argc, char **argv, Block *into)
{
    Stmt st = {.file = ps->prog->file, .line = line, .argc = argc};
    char **copy = malloc(sizeof(char *) * (size_t)(argc + 1));
    if (!copy || PUSH(ps->prog->argvs, ps->prog->nargvs, ps->prog->capargvs, copy) != 0) {
        free(copy);
        return perr(ps, line, "out of memory");
    }
    memcpy(copy, argv, sizeof(char *) * (size_t)argc);
    copy[argc] = NULL;
    st.argv = copy;

    /* this file's macros, then those of the files it played before (a redefinition there wins
     * when it runs), then those defined before */
    Macro *m = find_macro_in(ps->prog->macros, ps->prog->nmacros, argv[0]);
    bool late = !m && parser_played_defines(ps, argv[0]);
    if (!m && !late)
        m = find_macro_in(ps->in->macros, ps->in->nmacros, argv[0]);
    char why[600];
    const Command *c = m || late ? NULL : cmd_find(argv[0], why, sizeof why);
    if (!m && !late && !c && ps->played_unread && argc == 1 && macro_name_ok(argv[0]))
        late = true; /* perhaps a macro of the file that could not be read; its play says why */
    if (m || late) { /* exact macro names win over command prefixes; full command names are refused */
        if (argc != 1)
            return perr(ps, line, "macro '%s' takes no arguments", argv[0]);
        st.kind = ST_CALL;
        st.macro = m;
        st.late = late;
    } else {
        if (!c)
            return perr(ps, line, "%s", why);
        if (c->flags & CMD_F_BLOCK)
            return perr(ps, line, "'%s' must start its own line", c->name);
        if (cmd_check_arity(c, argc - 1, why, sizeof why) != 0)
            return perr(ps, line, "%s", why);
        if (cmd_precheck(c, argc, argv, why, sizeof why) != 0)
            return perr(ps, line, "%s", why);
        st.kind = ST_CMD;
        st.cmd = c;
        if (strcmp(c->name, "play") == 0 && argc == 2 && strcmp(argv[1], "stop") != 0)
            parser_scan_played(ps, argv[1], 0);
    }
    if (PUSH(into->items, into->n, into->cap, st) != 0)
        return perr(ps, line, "out of memory");
    return 0;
}

/* program -> line*
 * line    -> REPEAT count | MACRO name | END | command word*
 * A block opened by repeat or macro is closed by end; an unclosed one is reported at the line
 * that opened it. */
static int parse_program(Parser *ps)
{
    Open open[SCRIPT_MAX_DEPTH];
    int nopen = 0;
    Block *cur = &ps->prog->top;
    char *text = ps->prog->text;
    int line = 0;
    for (char *p = text; p && *p;) {
        char *nl = strchr(p, '\n');
        if (nl)
            *nl = '\0';
        line++;
        char *argv[SCRIPT_MAX_WORDS];
        char why[300];
        size_t len = strlen(p);
        if (len > CMD_MAX_LINE)
            return perr(ps, line, "line too long: %zu characters (the limit is %d)", len, CMD_MAX_LINE);
        int argc = script_split(p, argv, SCRIPT_MAX_WORDS, why, sizeof why);
        p = nl ? nl + 1 : NULL;
        if (argc < 0)
            return perr(ps, line, "%s", why);
        if (argc == 0)
            continue;
        if (strcmp(argv[0], "repeat") == 0) {
            if (argc != 2)
                return perr(ps, line, "usage: repeat N ... end");
            char *end;
            errno = 0;
            long n = strtol(argv[1], &end, 10);
            if (*end || end == argv[1] || errno || n < 0 || n > SCRIPT_MAX_REPEAT)
                return perr(ps, line, "repeat count '%s' must be a whole number from 0 to %d", argv[1],
                            SCRIPT_MAX_REPEAT);
            if (nopen == SCRIPT_MAX_DEPTH)
                return perr(ps, line, "blocks nested deeper than %d", SCRIPT_MAX_DEPTH);
            Block *body = calloc(1, sizeof *body);
            if (!body || PUSH(ps->prog->blocks, ps->prog->nblocks, ps->prog->capblocks, body) != 0) {
                free(body);
                return perr(ps, line, "out of memory");
            }
            Stmt st = {.kind = ST_REPEAT, .file = ps->prog->file, .line = line, .count = n, .body = body};
            if (PUSH(cur->items, cur->n, cur->cap, st) != 0)
                return perr(ps, line, "out of memory");
            open[nopen++] = (Open){.block = cur, .what = "repeat", .line = line};
            cur = body;
        } else if (strcmp(argv[0], "macro") == 0) {
            if (argc != 2)
                return perr(ps, line, "usage: macro NAME ... end");
            if (nopen > 0)
                return perr(ps, line, "a macro cannot be defined inside '%s' (opened at line %d)",
                            open[0].what, open[0].line);
            const char *name = argv[1];
            if (!macro_name_ok(name))
                return perr(ps, line, "macro name '%s' must start with a letter", name);
            for (const Command *c = cmd_table; c->name; c++)
                if (strcmp(c->name, name) == 0)
                    return perr(ps, line, "'%s' is a command; pick another macro name", name);
            if (find_macro_in(ps->prog->macros, ps->prog->nmacros, name))
                return perr(ps, line, "macro '%s' is defined twice in this file", name);
            Macro *m = calloc(1, sizeof *m);
            if (!m || !(m->name = strdup(name)) ||
                PUSH(ps->prog->macros, ps->prog->nmacros, ps->prog->capmacros, m) != 0) {
                if (m)
                    free(m->name);
                free(m);
                return perr(ps, line, "out of memory");
            }
            m->file = ps->prog->file;
            m->line = line;
            open[nopen++] = (Open){.block = cur, .what = "macro", .line = line};
            cur = &m->body;
        } else if (strcmp(argv[0], "end") == 0) {
            if (argc != 1)
                return perr(ps, line, "'end' takes no arguments");
            if (nopen == 0)
                return perr(ps, line, "'end' without an open repeat or macro");
            cur = open[--nopen].block;
        } else if (parse_command(ps, line, argc, argv, cur) != 0) {
            return -1;
        }
    }
    if (nopen > 0)
        return perr(ps, open[nopen - 1].line, "'%s' opened here is never closed (missing 'end')",
                    open[nopen - 1].what);
    return 0;
}

/* ---- interpreter ------------------------------------------------------------------------ */

/* What the commands reach of the interpreter (cmd.h, CmdInterpOps): `help NAME` and the
 * dispatcher's hint name a macro, `play FILE` nests a file. */
static bool ops_macro_describe(const Interp *in, const char *name, char *buf, size_t bufsz)
{
    const Macro *m = interp_find_macro(in, name);
    if (m && bufsz > 0)
        snprintf(buf, bufsz, "a macro defined at %s:%d (%d commands)", m->file, m->line, m->body.n);
    return m != NULL;
}

static int ops_play(Interp *in, const char *path, char *err, size_t errsz)
{
    if (interp_load_file(in, path) == 0)
        return 0;
    snprintf(err, errsz, "%s", in->err);
    return -1;
}

static const CmdInterpOps interp_ops = {.macro_describe = ops_macro_describe, .play = ops_play};

void interp_init(Interp *in, CmdCtx *ctx)
{
    memset(in, 0, sizeof *in);
    in->ctx = ctx;
    in->max_executed = 100000000L;
    ctx->interp = in;
    ctx->interp_ops = &interp_ops;
}

void interp_free(Interp *in)
{
    for (int i = 0; i < in->nprogs; i++)
        program_free(in->progs[i]);
    free(in->progs);
    free(in->macros);
    in->progs = NULL;
    in->macros = NULL;
    in->nprogs = in->nmacros = 0;
}

static int interp_define(Interp *in, Macro *m)
{
    for (int i = 0; i < in->nmacros; i++) {
        if (strcmp(in->macros[i]->name, m->name) == 0) {
            if (in->macros[i] != m)
                in->macro_gen++;
            in->macros[i] = m; /* redefined: the new body wins */
            return 0;
        }
    }
    in->macro_gen++;
    return PUSH(in->macros, in->nmacros, in->capmacros, m);
}

/* ---- reuse: a file played again is not parsed again ------------------------------------- */

/* Programs that define no macros are freed once no frame runs them; those that do are kept
 * (their macros may be called from anywhere) and reused when the same text is loaded again. */
static void sweep_finished(Interp *in)
{
    int k = 0;
    for (int i = 0; i < in->nprogs; i++) {
        Program *p = in->progs[i];
        bool keep = p->nmacros > 0;
        for (int d = 0; !keep && d < in->depth; d++)
            keep = in->stack[d].prog == p;
        if (keep)
            in->progs[k++] = p;
        else
            program_free(p);
    }
    in->nprogs = k;
}

static bool owns_macro(const Program *p, const Macro *m)
{
    for (int i = 0; i < p->nmacros; i++)
        if (p->macros[i] == m)
            return true;
    return false;
}

/* Would the words of block B parse as they did?  A call of one of P's own macros always does; any
 * other word must resolve to the same macro, or still to none (then it is the same command). */
static bool block_binds_same(const Interp *in, const Program *p, const Block *b)
{
    for (int i = 0; i < b->n; i++) {
        const Stmt *st = &b->items[i];
        if (st->kind == ST_REPEAT || (st->kind == ST_CALL && (st->late || owns_macro(p, st->macro))))
            continue;
        const Macro *now = find_macro_in(in->macros, in->nmacros, st->argv[0]);
        if (st->kind == ST_CALL ? now != st->macro : now != NULL)
            return false;
    }
    return true;
}

/* The program parsed from the same FILE and TEXT, if parsing it again would give the same. */
static Program *find_reusable(Interp *in, const char *file, const char *text, size_t len)
{
    for (int i = 0; i < in->nprogs; i++) {
        Program *p = in->progs[i];
        if (!p->orig || p->orig_len != len || memcmp(p->orig, text, len) != 0 || strcmp(p->file, file) != 0)
            continue;
        if (p->gen != in->macro_gen) {
            bool same = block_binds_same(in, p, &p->top);
            for (int k = 0; same && k < p->nblocks; k++)
                same = block_binds_same(in, p, p->blocks[k]);
            for (int k = 0; same && k < p->nmacros; k++)
                same = block_binds_same(in, p, &p->macros[k]->body);
            if (!same)
                continue;
        }
        return p;
    }
    return NULL;
}

int interp_load(Interp *in, const char *file, const char *text)
{
    return interp_load_mem(in, file, text, strlen(text));
}

int interp_load_mem(Interp *in, const char *file, const char *text, size_t len)
{
    size_t bom = infile_bom(text, len); /* a UTF-8 byte-order mark */
    text += bom;
    len -= bom;
    int line, col;
    if (infile_find_nul(text, len, &line, &col)) { /* binary input: say where, rather than stop there */
        snprintf(in->err, sizeof in->err, "%s:%d: a NUL byte at column %d: not a text file?", file, line, col);
        return -1;
    }
    if (in->depth == SCRIPT_MAX_DEPTH) {
        snprintf(in->err, sizeof in->err, "%s: too many macro files playing at once", file);
        return -1;
    }
    sweep_finished(in);
    Program *prog = find_reusable(in, file, text, len);
    if (!prog) {
        prog = calloc(1, sizeof *prog);
        if (!prog || !(prog->file = strdup(file)) || !(prog->text = malloc(len + 1))) {
            program_free(prog);
            snprintf(in->err, sizeof in->err, "%s: out of memory", file);
            return -1;
        }
        memcpy(prog->text, text, len);
        prog->text[len] = '\0';
        Parser ps = {.in = in, .prog = prog, .err = in->err, .errsz = sizeof in->err};
        int rc = parse_program(&ps);
        parser_free(&ps);
        if (rc != 0) {
            program_free(prog);
            return -1;
        }
        if ((prog->nmacros > 0 && !(prog->orig = malloc(len + 1))) ||
            PUSH(in->progs, in->nprogs, in->capprogs, prog) != 0) {
            snprintf(in->err, sizeof in->err, "%s: out of memory", file);
            program_free(prog);
            return -1;
        }
        if (prog->orig) {
            memcpy(prog->orig, text, len);
            prog->orig_len = len;
        }
    }
    /* Calls to macros this file redefines must bind to the new bodies: they already do, since
     * the parser looked in this file first. */
    for (int i = 0; i < prog->nmacros; i++)
        if (interp_define(in, prog->macros[i]) != 0) {
            snprintf(in->err, sizeof in->err, "%s: out of memory", file);
            return -1;
        }
    prog->gen = in->macro_gen;
    in->stack[in->depth++] =
        (Frame){.block = &prog->top, .pc = 0, .remaining = 1, .site = in->current, .prog = prog};
    return 0;
}

int interp_load_file(Interp *in, const char *path)
{
    char *buf;
    size_t len;
    if (infile_read(path, "the macro file", SCRIPT_MAX_FILE, true, &buf, &len, in->err, sizeof in->err) != 0)
        return -1;
    int rc = interp_load_mem(in, strcmp(path, "-") == 0 ? "<stdin>" : path, buf, len);
    free(buf);
    return rc;
}

bool interp_busy(const Interp *in)
{
    return in->depth > 0;
}

void interp_abort(Interp *in)
{
    in->adv_pending = false;
    in->depth = 0;
    in->current = NULL;
}

void interp_where(const Interp *in, char *buf, size_t bufsz)
{
    if (in->current)
        snprintf(buf, bufsz, "%s:%d", in->current->file, in->current->line);
    else
        snprintf(buf, bufsz, "-");
}

static ScriptStatus interp_error(Interp *in, const char *msg)
{
    char where[600];
    interp_where(in, where, sizeof where);
    char chain[300] = "";
    /* Name the innermost macro call site and how deep the calls go, so an error deep in a macro
     * is findable without a wall of repeated frames. */
    int calls = 0;
    const Stmt *inner = NULL;
    for (int i = in->depth - 1; i > 0; i--) {
        const Stmt *s = in->stack[i].site;
        if (s && s->kind == ST_CALL) {
            if (!inner)
                inner = s;
            calls++;
        }
    }
    if (inner)
        snprintf(chain, sizeof chain, " (in macro '%s' called at %s:%d%s%d deep)", inner->argv[0], inner->file,
                 inner->line, ", ", calls);
    snprintf(in->err, sizeof in->err, "%s: %s%s", where, msg, chain);
    interp_abort(in);
    return SCRIPT_ERROR;
}

/* Time for the front end: an advance of no time, which interp_advance ends at once (with
 * ADV_INTERRUPTED when a signal is pending). */
static ScriptStatus interp_yield(Interp *in)
{
    in->ctx->advance = (CmdAdvance){.seconds = 0.0};
    in->adv_left = 0.0;
    in->adv_pending = true;
    return SCRIPT_ADVANCE;
}

/* Says so before a run makes the log huge: once per TM_LOG_WARN_BYTES it passes. */
static void warn_log_growth(Interp *in)
{
    CmdCtx *ctx = in->ctx;
    TmLog *log = &ctx->sim->log;
    if (!log->open || log->error)
        return;
    double now = (double)(log->bytes + (long long)log->len);
    double after = now + sim_log_growth(ctx->sim, ctx->advance.seconds);
    if (after < (double)log->warn_at)
        return;
    char where[600];
    interp_where(in, where, sizeof where);
    cmd_printf(ctx, OUT_ERROR, "%s: warning: this takes the log '%.400s' to about %.3g GB ('log FILE every S' writes fewer rows)",
               where, log->path, after / 1e9);
    log->warn_at = (long long)(floor(after / (double)TM_LOG_WARN_BYTES) + 1.0) * TM_LOG_WARN_BYTES;
}

ScriptStatus interp_resume(Interp *in)
{
    CmdCtx *ctx = in->ctx;
    volatile sig_atomic_t *interrupt = ctx->sim ? ctx->sim->interrupt : NULL;
    while (in->depth > 0) {
        if ((interrupt && *interrupt) || (in->yield_every > 0 && in->since_yield >= in->yield_every)) {
            in->since_yield = 0;
            return interp_yield(in);
        }
        Frame *f = &in->stack[in->depth - 1];
        if (f->pc >= f->block->n) {
            if (--f->remaining > 0) {
                f->pc = 0;
                continue;
            }
            in->depth--;
            continue;
        }
        const Stmt *st = &f->block->items[f->pc++];
        in->current = st;
        if (++in->executed > in->max_executed) {
            char msg[200];
            snprintf(msg, sizeof msg, "runaway macro: more than %ld commands executed; stopped", in->max_executed);
            return interp_error(in, msg);
        }
        in->since_yield++;
        switch (st->kind) {
        case ST_REPEAT:
            if (st->count == 0)
                break;
            if (in->depth == SCRIPT_MAX_DEPTH)
                return interp_error(in, "repeat blocks and macro calls nested deeper than 64");
            in->stack[in->depth++] = (Frame){.block = st->body, .remaining = st->count, .site = st};
            break;
        case ST_CALL: {
            const Macro *m = st->late ? interp_find_macro(in, st->argv[0]) : st->macro;
            if (!m) {
                char msg[300];
                snprintf(msg, sizeof msg, "'%.100s' is not a macro when this line runs: no file played before it "
                         "defined it", st->argv[0]);
                return interp_error(in, msg);
            }
            if (in->depth == SCRIPT_MAX_DEPTH) {
                char msg[200];
                snprintf(msg, sizeof msg, "macro '%s' recursion deeper than %d calls; stopped", m->name,
                         SCRIPT_MAX_DEPTH);
                return interp_error(in, msg);
            }
            in->stack[in->depth++] = (Frame){.block = &m->body, .remaining = 1, .site = st};
            break;
        }
        case ST_CMD: {
            CmdStatus cs = cmd_dispatch(ctx, st->argc, st->argv);
            switch (cs) {
            case CMD_OK:
                break;
            case CMD_EXPECT_FAILED: {
                char where[600];
                interp_where(in, where, sizeof where);
                in->expect_failures++;
                cmd_printf(ctx, OUT_ERROR, "%s: %s", where, ctx->err);
                break;
            }
            case CMD_BAD_INPUT:
                return interp_error(in, ctx->err);
            case CMD_ADVANCE:
                warn_log_growth(in);
                in->adv_left = ctx->advance.seconds;
                in->adv_pending = true;
                return SCRIPT_ADVANCE;
            case CMD_QUIT:
                interp_abort(in);
                return SCRIPT_QUIT;
            }
            break;
        }
        }
    }
    in->current = NULL;
    return SCRIPT_DONE;
}

AdvanceStatus interp_advance(Interp *in, double budget_s)
{
    CmdCtx *ctx = in->ctx;
    Sim *sim = ctx->sim;
    if (!in->adv_pending)
        return ADV_DONE;
    if (sim->interrupt && *sim->interrupt)
        return ADV_INTERRUPTED;
    double dt = sim->cfg.dt;
    /* whole steps; a hair of slack so 0.3 / 1e-3 is 300 steps, not 299 */
    long want = (long)floor(in->adv_left / dt + 1e-6);
    long allow = budget_s >= in->adv_left ? want : (long)floor(budget_s / dt + 1e-6);
    char why[900];
    for (long i = 0; i < allow; i++) {
        if (ctx->advance.until) {
            ExprResult r;
            if (expr_eval(ctx->advance.cond, sim, &r, why, sizeof why) != 0) {
                interp_error(in, why);
                return ADV_ERROR;
            }
            if (r.value != 0.0) {
                in->adv_pending = false;
                return ADV_DONE;
            }
        }
        if (sim->interrupt && (i & 255) == 0 && *sim->interrupt)
            return ADV_INTERRUPTED;
        if (sim_step(sim, why, sizeof why) != SIM_OK) {
            interp_error(in, why);
            return ADV_ERROR;
        }
        in->adv_left -= dt;
        if (ctx->follow && follow_active(ctx->follow)) {
            FollowHit h = follow_after_step(ctx->follow, sim);
            if (h == FOLLOW_GAIT && ctx->advance.gait) { /* the front end says what changed */
                in->adv_pending = false;
                return ADV_DONE;
            }
            if (h == FOLLOW_BREAK)
                return ADV_BREAK;
        }
    }
    if (allow < want)
        return ADV_MORE;
    in->adv_pending = false;
    if (ctx->advance.gait) {
        char where[600];
        interp_where(in, where, sizeof where);
        if (ctx->follow)
            ctx->follow->gait_armed = false;
        in->expect_failures++;
        cmd_printf(ctx, OUT_ERROR, "%s: step gait: no gait state change in %g s (t = %.6g s)", where,
                   ctx->advance.seconds, sim->t);
    }
    if (ctx->advance.until) {
        ExprResult r;
        if (expr_eval(ctx->advance.cond, sim, &r, why, sizeof why) != 0) {
            interp_error(in, why);
            return ADV_ERROR;
        }
        if (r.value == 0.0) {
            char where[600];
            interp_where(in, where, sizeof where);
            in->expect_failures++;
            cmd_printf(ctx, OUT_ERROR, "%s: wait until %s : timed out after %g s  [t = %.6g; %s]", where,
                       ctx->advance.cond, ctx->advance.seconds, sim->t, r.trace);
        }
    }
    return ADV_DONE;
}

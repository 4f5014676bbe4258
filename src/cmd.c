#include "cmd.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "expr.h"
#include "gaits.h"
#include "infile.h"
#include "outfile.h"
#include "shadow.h"
#include "follow.h"

/* ---- helpers ---------------------------------------------------------------------------- */

void cmd_printf(CmdCtx *ctx, OutKind kind, const char *fmt, ...)
{
    char buf[4096], *text = buf;
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (n >= (int)sizeof buf && (text = malloc((size_t)n + 1)) != NULL) { /* long output: whole */
        va_start(ap, fmt);
        vsnprintf(text, (size_t)n + 1, fmt, ap);
        va_end(ap);
    }
    if (ctx->print)
        ctx->print(ctx->print_user, kind, text ? text : buf);
    if (text != buf)
        free(text);
}

void cmd_print_info(void *ctx, const char *line)
{
    cmd_printf(ctx, OUT_INFO, "%s", line);
}

CmdStatus cmd_fail(CmdCtx *ctx, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ctx->err, sizeof ctx->err, fmt, ap);
    va_end(ap);
    return CMD_BAD_INPUT;
}

/* A finite number, whole word; else -1 with the message naming WHAT (the pre-run check and the
 * command itself say the same). */
static int parse_number(const char *what, const char *text, double *out, char *err, size_t errsz)
{
    char *end;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || !isfinite(v)) {
        snprintf(err, errsz, "%s: '%s' is not a finite number", what, text);
        return -1;
    }
    *out = v;
    return 0;
}

int cmd_number(CmdCtx *ctx, const char *what, const char *text, double *out)
{
    return parse_number(what, text, out, ctx->err, sizeof ctx->err);
}

/* Optimal string alignment distance: Levenshtein plus adjacent transpositions ("rnu" -> "run"). */
size_t cmd_join(char *buf, size_t bufsz, char *const *words, int n)
{
    size_t len = 0;
    if (bufsz)
        buf[0] = '\0';
    for (int i = 0; i < n; i++) {
        bool fits = len < bufsz;
        len += (size_t)snprintf(fits ? buf + len : NULL, fits ? bufsz - len : 0, "%s%s", i ? " " : "", words[i]);
    }
    return len;
}

/* Joins the words of an expression or a text whole into buf, or refuses it with its length. */
static int join_whole(char *buf, size_t bufsz, char *const *words, int n, const char *what, char *err, size_t errsz)
{
    size_t len = cmd_join(buf, bufsz, words, n);
    if (len < bufsz)
        return 0;
    snprintf(err, errsz, "%s: the text is %zu characters long (the limit is %zu)", what, len, bufsz - 1);
    return -1;
}

int cmd_wait_expr_end(int argc, char *const *argv)
{
    return argc >= 4 && strcmp(argv[argc - 2], "timeout") == 0 ? argc - 2 : argc;
}

int cmd_edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63)
        return 99;
    int d[64][64];
    for (size_t i = 0; i <= la; i++)
        d[i][0] = (int)i;
    for (size_t j = 0; j <= lb; j++)
        d[0][j] = (int)j;
    for (size_t i = 1; i <= la; i++) {
        for (size_t j = 1; j <= lb; j++) {
            int best = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            if (d[i - 1][j] + 1 < best)
                best = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < best)
                best = d[i][j - 1] + 1;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] && d[i - 2][j - 2] + 1 < best)
                best = d[i - 2][j - 2] + 1;
            d[i][j] = best;
        }
    }
    return d[la][lb];
}

static void suggest_from(const char *name, const char *cand, int *best, const char **picks, int *npicks)
{
    int d = cmd_edit_distance(name, cand);
    int limit = strlen(name) <= 3 ? 1 : 2;
    if (strncmp(cand, name, strlen(name)) == 0)
        d = 1;
    if (d > limit)
        return;
    for (int i = 0; i < *npicks; i++)
        if (strcmp(picks[i], cand) == 0)
            return;
    if (*npicks < 4) {
        best[*npicks] = d;
        picks[(*npicks)++] = cand;
    }
}

void cmd_suggest(const char *name, const char *const *extra, char *buf, size_t bufsz)
{
    int best[4];
    const char *picks[4];
    int n = 0;
    for (const Command *c = cmd_table; c->name; c++)
        suggest_from(name, c->name, best, picks, &n);
    for (int i = 0; extra && extra[i]; i++)
        suggest_from(name, extra[i], best, picks, &n);
    buf[0] = '\0';
    /* closest first */
    for (int d = 0; d <= 2; d++)
        for (int i = 0; i < n; i++)
            if (best[i] == d) {
                size_t len = strlen(buf);
                snprintf(buf + len, bufsz - len, "%s%s", len ? ", " : "", picks[i]);
            }
}

const Command *cmd_find(const char *name, char *err, size_t errsz)
{
    const Command *hit = NULL;
    int nhits = 0;
    char list[256] = "";
    for (const Command *c = cmd_table; c->name; c++) {
        if (strcmp(c->name, name) == 0)
            return c;
        if (name[0] && strncmp(c->name, name, strlen(name)) == 0) {
            hit = c;
            nhits++;
            size_t len = strlen(list);
            snprintf(list + len, sizeof list - len, "%s%s", len ? ", " : "", c->name);
        }
    }
    if (nhits == 1)
        return hit;
    if (errsz == 0)
        return NULL;
    if (nhits > 1) {
        snprintf(err, errsz, "'%s' is ambiguous: %s", name, list);
        return NULL;
    }
    char sugg[256];
    cmd_suggest(name, NULL, sugg, sizeof sugg);
    if (sugg[0])
        snprintf(err, errsz, "unknown command '%s' (did you mean: %s?)", name, sugg);
    else
        snprintf(err, errsz, "unknown command '%s' (type 'help' for the list)", name);
    return NULL;
}

/* Appends "a|b|c" to buf at *len (kept below bufsz). */
static void append_names(char *buf, size_t bufsz, size_t *len, const char *const *names, int n)
{
    for (int i = 0; i < n && *len + 1 < bufsz; i++) {
        int w = snprintf(buf + *len, bufsz - *len, "%s%s", i ? "|" : "", names[i]);
        *len = w < 0 ? *len : *len + (size_t)w < bufsz ? *len + (size_t)w : bufsz - 1;
    }
}

void cmd_usage(const Command *c, char *buf, size_t bufsz)
{
    size_t len = 0;
    const char *names[32];
    append_names(buf, bufsz, &len, &c->name, 1);
    if (c->args[0])
        append_names(buf, bufsz, &len, (const char *const[]){" "}, 1);
    for (const char *p = c->args; *p && len + 1 < bufsz;) {
        int n = 0;
        if (strncmp(p, "{models}", 8) == 0) {
            for (int i = 0; sim_models[i] && n < 32; i++)
                names[n++] = sim_models[i]->name;
            p += 8;
        } else if (strncmp(p, "{presets}", 9) == 0) {
            for (const RobotPreset *r = robot_presets; r->name && n < 32; r++)
                names[n++] = r->name;
            p += 9;
        } else {
            buf[len++] = *p++;
            buf[len] = '\0';
            continue;
        }
        append_names(buf, bufsz, &len, names, n);
    }
}

int cmd_check_arity(const Command *c, int argc, char *err, size_t errsz)
{
    if (argc < c->min_args || (c->max_args >= 0 && argc > c->max_args)) {
        char usage[512];
        cmd_usage(c, usage, sizeof usage);
        snprintf(err, errsz, "usage: %s", usage);
        return -1;
    }
    return 0;
}

/* Did this command line change the simulation?  Alone, most state commands only show it. */
static bool changes_sim(const Command *c, int argc, char **argv)
{
    if (!(c->flags & CMD_F_STATE))
        return false;
    if (strcmp(c->name, "set") == 0)
        return argc >= 3;
    if (argc == 1)
        return strcmp(c->name, "reset") == 0;
    return !(strcmp(c->name, "gait") == 0 && (strcmp(argv[1], "explain") == 0 || strcmp(argv[1], "trace") == 0));
}

/* ---- suggestions for an unknown word of any kind ------------------------------------------ */

#define POOL_MAX 400

static int pool_add(const char **pool, int n, const char *name)
{
    if (n < POOL_MAX && name && name[0])
        pool[n++] = name;
    return n;
}

static int pool_list(const char **pool, int n, const char *const *names)
{
    for (int i = 0; names[i]; i++)
        n = pool_add(pool, n, names[i]);
    return n;
}

/* The names command C takes at its arguments (ARGV: the words so far), for "did you mean". */
static int word_pool(const Command *c, int argc, char **argv, const char **pool)
{
    static const char *const expr_words[] = {"abs", "sqrt", "sin", "cos", "deg", "mean", "std", "min", "max", "ptp",
                                             "rms", "pi", "and", "or", "not", "within", "until", "timeout", NULL};
    static const char *const gait_words[] = {"explain", "stop", "cycles", "speed", "push", "radius", NULL};
    static const char *const turner_words[] = {"hold", "free", "push", "mm", "gb", "front", "back", "left", "right",
                                               "centre", "catch", NULL};
    static const char *const valve_words[] = {"G1", "G2", "G3", "G4", "P1", "P2", "P3", "P4",
                                              "I", "II", "III", "O", "S", "T", NULL};
    static const struct {
        const char *cmd;
        const char *const words[8];
    } literals[] = {
        {"torque", {"off", "for", "step", NULL}}, {"log", {"every", "off", "force", NULL}},
        {"reset", {"all", NULL}},                 {"play", {"stop", NULL}},
        {"record", {"stop", NULL}},               {"pause", {"on", "off", NULL}},
        {"speed", {"up", "down", NULL}},          {"messages", {"older", "newer", "clear", NULL}},
        {"stats", {"start", "stop", NULL}},       {"plot", {"next", NULL}},
        {"layout", {"auto", "numbers", "gait", "next", NULL}},
    };
    const char *name = c->name;
    int n = 0;
    for (size_t i = 0; i < sizeof literals / sizeof literals[0]; i++)
        if (strcmp(literals[i].cmd, name) == 0)
            n = pool_list(pool, n, literals[i].words);
    bool set = strcmp(name, "set") == 0, get = strcmp(name, "get") == 0;
    bool expr = strcmp(name, "expect") == 0 || strcmp(name, "echo") == 0 || strcmp(name, "wait") == 0 ||
                strcmp(name, "pause") == 0;
    if (set || get || expr) {
        for (const RobotParam *p = robot_params; p->name; p++)
            n = pool_add(pool, n, p->name);
        for (const SimSetting *st = sim_settings; st->name && !expr; st++)
            n = pool_add(pool, n, st->name);
        const SimSetting *st = set && argc >= 3 ? sim_setting_find(argv[1]) : NULL;
        if (st && st->choices)
            n = pool_list(pool, n, st->choices);
    }
    if (get || expr || strcmp(name, "stats") == 0 || strcmp(name, "plot") == 0)
        for (int i = 0; i < TM_COUNT; i++)
            n = pool_add(pool, n, telemetry_columns[i].name);
    if (expr)
        n = pool_list(pool, n, expr_words);
    if (strcmp(name, "model") == 0)
        for (int i = 0; sim_models[i]; i++)
            n = pool_add(pool, n, sim_models[i]->name);
    if (strcmp(name, "preset") == 0)
        for (const RobotPreset *p = robot_presets; p->name; p++)
            n = pool_add(pool, n, p->name);
    if (strcmp(name, "gait") == 0) {
        for (int i = 0; gaits_name(i); i++)
            n = pool_add(pool, n, gaits_name(i));
        n = pool_list(pool, n, gait_words);
    }
    if (strcmp(name, "state") == 0)
        n = pool_list(pool, n, sim_state_names);
    if (strcmp(name, "turner") == 0)
        n = pool_list(pool, n, turner_words);
    if (strcmp(name, "gate") == 0 || strcmp(name, "port") == 0)
        n = pool_list(pool, n, valve_words);
    pool[n] = NULL;
    return n;
}

static void suggest_among(const char *word, const char *const *pool, char *buf, size_t bufsz)
{
    int best[4], n = 0;
    const char *picks[4];
    buf[0] = '\0';
    for (int i = 0; pool[i]; i++)
        if (strcmp(pool[i], word) == 0)
            return; /* a known name: the error is about something else */
    for (int i = 0; pool[i]; i++)
        suggest_from(word, pool[i], best, picks, &n);
    for (int d = 0; d <= 2; d++)
        for (int i = 0; i < n; i++)
            if (best[i] == d) {
                size_t len = strlen(buf);
                snprintf(buf + len, bufsz - len, "%s%s", len ? ", " : "", picks[i]);
            }
}

/* After a refused command line: the closest known names for the word it did not know (the one
 * the message quotes, else the first argument close to a name), whatever kind of name it was. */
static void add_suggestion(char *err, size_t errsz, const Command *c, int argc, char **argv)
{
    if (strstr(err, "did you mean"))
        return;
    const char *pool[POOL_MAX + 1];
    if (word_pool(c, argc, argv, pool) == 0)
        return;
    char word[64] = "", sugg[256] = "";
    const char *q = strchr(err, '\''), *q2 = q ? strchr(q + 1, '\'') : NULL;
    bool quoted = q && q2 && q2 - q - 1 > 0 && q2 - q - 1 < (long)sizeof word && !memchr(q + 1, ' ', (size_t)(q2 - q - 1));
    if (quoted) {
        snprintf(word, sizeof word, "%.*s", (int)(q2 - q - 1), q + 1);
        suggest_among(word, pool, sugg, sizeof sugg);
    }
    for (int i = 1; i < argc && !sugg[0] && !quoted; i++) {
        char *end;
        strtod(argv[i], &end);
        if (end != argv[i] && *end == '\0')
            continue; /* a number */
        snprintf(word, sizeof word, "%s", argv[i]);
        suggest_among(word, pool, sugg, sizeof sugg);
    }
    size_t len = strlen(err);
    if (sugg[0] && len < errsz)
        snprintf(err + len, errsz - len, " (did you mean: %s?)", sugg);
}

/* The handlers a front end registered, by row index (cmd_register). */
#define CMD_ROWS_MAX 128
static CmdFn cmd_registered[CMD_ROWS_MAX];

int cmd_register(const char *name, CmdFn fn)
{
    for (const Command *c = cmd_table; c->name; c++) {
        if (strcmp(c->name, name) != 0)
            continue;
        if (c - cmd_table >= CMD_ROWS_MAX)
            return -1;
        cmd_registered[c - cmd_table] = fn;
        return 0;
    }
    return -1;
}

CmdStatus cmd_dispatch(CmdCtx *ctx, int argc, char **argv)
{
    ctx->err[0] = '\0';
    if (argc < 1)
        return CMD_OK;
    const Command *c = cmd_find(argv[0], ctx->err, sizeof ctx->err);
    if (!c) {
        if (ctx->interp_ops && ctx->interp_ops->macro_describe(ctx->interp, argv[0], NULL, 0))
            return cmd_fail(ctx, "'%s' is a macro: it runs from a macro file or the command line", argv[0]);
        return CMD_BAD_INPUT;
    }
    if (cmd_check_arity(c, argc - 1, ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    if ((c->flags & CMD_F_FILES) && ctx->sandbox && argc > 1 &&
        (strchr(argv[1], '/') || !strcmp(argv[1], "-") || !strcmp(argv[1], ".") || !strcmp(argv[1], "..")))
        return cmd_fail(ctx, "%s: in this sandbox a file is a plain name in the working directory, not '%s'",
                        c->name, argv[1]);
    if (c->flags & CMD_F_BLOCK)
        return cmd_fail(ctx, "'%s' only works in a macro file, on its own line", c->name);
    long steps = ctx->sim ? ctx->sim->steps : 0;
    double dt = ctx->sim ? ctx->sim->cfg.dt : 0.0;
    CmdFn fn = cmd_registered[c - cmd_table] ? cmd_registered[c - cmd_table] : c->fn;
    CmdStatus st = fn(ctx, argc, argv);
    if (st == CMD_BAD_INPUT)
        add_suggestion(ctx->err, sizeof ctx->err, c, argc, argv);
    if (ctx->journal && (st == CMD_OK || st == CMD_ADVANCE) && changes_sim(c, argc, argv))
        ctx->journal(ctx->journal_user, c->name, steps, dt, argc, argv);
    return st;
}

/* ---- the commands ----------------------------------------------------------------------- */

static void describe_more(CmdCtx *ctx, const Command *c);

static CmdStatus do_help(CmdCtx *ctx, int argc, char **argv)
{
    if (argc == 1) {
        cmd_printf(ctx, OUT_INFO, "commands (help NAME for more):");
        for (const Command *c = cmd_table; c->name; c++) {
            char usage[512];
            cmd_usage(c, usage, sizeof usage);
            if (strlen(usage) > 34) /* a long usage on its own line: the column stays aligned */
                cmd_printf(ctx, OUT_INFO, "  %s\n  %-34s %s", usage, "", c->help);
            else
                cmd_printf(ctx, OUT_INFO, "  %-34s %s", usage, c->help);
        }
        return CMD_OK;
    }
    char why[512];
    const Command *c = cmd_find(argv[1], why, sizeof why);
    if (!c) {
        char macro[600];
        if (ctx->interp_ops && ctx->interp_ops->macro_describe(ctx->interp, argv[1], macro, sizeof macro)) {
            cmd_printf(ctx, OUT_INFO, "%s: %s", argv[1], macro);
            return CMD_OK;
        }
        return cmd_fail(ctx, "help: %s", why);
    }
    char usage[512];
    cmd_usage(c, usage, sizeof usage);
    cmd_printf(ctx, OUT_INFO, "usage: %s", usage);
    cmd_printf(ctx, OUT_INFO, "  %s", c->help);
    if (c->more)
        cmd_printf(ctx, OUT_INFO, "%s", c->more);
    describe_more(ctx, c);
    return CMD_OK;
}

/* Replaces each {EXPR} of TEXT by its value into OUT (big enough: 5 x TEXT); with sim NULL only
 * checks each expression. */
static int echo_expand(const char *text, const Sim *sim, char *out, size_t outsz, char *err, size_t errsz)
{
    size_t o = 0;
    out[0] = '\0';
    for (const char *p = text; *p;) {
        if (*p != '{') {
            if (o + 1 < outsz)
                out[o++] = *p;
            p++;
            continue;
        }
        const char *close = strchr(p, '}');
        if (!close) {
            snprintf(err, errsz, "echo: '{' without '}'");
            return -1;
        }
        char expr[CMD_MAX_LINE + 1];
        size_t n = (size_t)(close - p - 1);
        if (n >= sizeof expr) {
            snprintf(err, errsz, "echo: {EXPR} is %zu characters long (the limit is %d)", n, CMD_MAX_LINE);
            return -1;
        }
        memcpy(expr, p + 1, n);
        expr[n] = '\0';
        ExprResult r;
        char why[512];
        if ((sim ? expr_eval(expr, sim, &r, why, sizeof why) : expr_check(expr, why, sizeof why)) != 0) {
            snprintf(err, errsz, "echo: %s", why);
            return -1;
        }
        if (sim && o < outsz)
            o += (size_t)snprintf(out + o, outsz - o, "%.6g", r.value);
        if (o >= outsz)
            o = outsz - 1;
        p = close + 1;
    }
    out[o] = '\0';
    return 0;
}

static CmdStatus do_echo(CmdCtx *ctx, int argc, char **argv)
{
    /* a value prints in at most 13 characters, its braces and name take at least 3 */
    char text[CMD_MAX_LINE + 1], out[5 * (CMD_MAX_LINE + 1)];
    if (join_whole(text, sizeof text, argv + 1, argc - 1, "echo", ctx->err, sizeof ctx->err) != 0 ||
        echo_expand(text, ctx->sim, out, sizeof out, ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    cmd_printf(ctx, OUT_INFO, "%s", out);
    return CMD_OK;
}

/* `set NAME VALUE [NAME VALUE ...]`: the words come in pairs (checked before a macro runs too) */
static int set_pairs_check(int argc, char **argv, char *err, size_t errsz)
{
    if (argc <= 3 || argc % 2 == 1)
        return 0;
    snprintf(err, errsz, "set: '%s' has no value (set NAME VALUE [NAME VALUE ...])", argv[argc - 1]);
    return -1;
}

/* `set`'s message for pair BAD of N refused with WHY (one pair: WHY alone) */
static void set_pair_error(char *err, size_t errsz, int bad, int n, char **argv, const char *why)
{
    if (n == 1)
        snprintf(err, errsz, "%s", why);
    else
        snprintf(err, errsz, "set: pair %d of %d (%s %s): %s; nothing was set", bad + 1, n, argv[1 + 2 * bad],
                 argv[2 + 2 * bad], why);
}

/* What `set` can be told before the run: each name a parameter or setting, given once, each value
 * a number in its fixed range or one of the setting's choices (sim_set_pairs, as `set` runs it).  The
 * robot's consistency depends on what ran before: checked when the line runs. */
static int set_check(int argc, char **argv, char *err, size_t errsz)
{
    if (set_pairs_check(argc, argv, err, errsz) != 0)
        return -1;
    if (argc == 2 && !robot_param_find(argv[1]) && !sim_setting_find(argv[1])) {
        snprintf(err, errsz, "set: unknown parameter '%s'", argv[1]);
        return -1;
    }
    Robot robot = robot_default();
    SimConfig cfg = sim_config_default();
    int n = (argc - 1) / 2, bad = 0;
    char why[600];
    if (sim_set_pairs(&robot, &cfg, n, (const char *const *)argv + 1, &bad, NULL, why, sizeof why) != 0) {
        set_pair_error(err, errsz, bad, n, argv, why);
        return -1;
    }
    return 0;
}

/* `state NAME VALUE`: a number, and what sim_set_state checks of it (the model's taking it is
 * checked when it runs) */
static int state_check(char **argv, char *err, size_t errsz)
{
    double v;
    if (parse_number("state", argv[2], &v, err, errsz) != 0)
        return -1;
    return sim_state_check(argv[1], v, err, errsz);
}

static int get_check(const char *name, char *err, size_t errsz)
{
    if (robot_param_find(name) || sim_setting_find(name) || telemetry_find(name) >= 0)
        return 0;
    snprintf(err, errsz, "get: '%s' is neither a parameter, a setting nor a telemetry column", name);
    return -1;
}

static int torque_parse(int argc, char **argv, double t_now, Drive *out, char *err, size_t errsz);

/* Checks what the words of a line can say before anything runs, with the message the line would
 * give when it runs: 0, or -1 with it in ERR. */
int cmd_precheck(const Command *c, int argc, char **argv, char *err, size_t errsz)
{
    char text[CMD_MAX_LINE + 1], why[600];
    bool wait_until = strcmp(c->name, "wait") == 0 && argc > 1 && strcmp(argv[1], "until") == 0;
    bool pause_when = strcmp(c->name, "pause") == 0 && argc > 2 && strcmp(argv[1], "when") == 0 &&
                      !(argc == 3 && strcmp(argv[2], "off") == 0);
    int rc = 0;
    Drive drive;
    if (strcmp(c->name, "set") == 0)
        rc = set_check(argc, argv, err, errsz);
    else if (strcmp(c->name, "state") == 0)
        rc = state_check(argv, err, errsz);
    else if (strcmp(c->name, "torque") == 0)
        rc = torque_parse(argc, argv, 0.0, &drive, err, errsz);
    else if (strcmp(c->name, "get") == 0)
        rc = get_check(argv[1], err, errsz);
    else if (strcmp(c->name, "model") == 0 && argc == 2)
        rc = sim_model_lookup(argv[1], err, errsz) ? 0 : -1; /* as sim_set_model says it */
    else if (strcmp(c->name, "gait") == 0 && argc >= 2 && strcmp(argv[1], "trace") != 0 &&
             strcmp(argv[1], "explain") != 0)
        rc = gaits_check_name(argv[1], err, errsz);
    else if (strcmp(c->name, "preset") == 0) {
        Robot robot;
        rc = robot_preset(argv[1], &robot, err, errsz);
    }
    if (rc != 0) {
        add_suggestion(err, errsz, c, argc, argv);
        return -1;
    }
    if (strcmp(c->name, "set") == 0 || strcmp(c->name, "state") == 0 || strcmp(c->name, "torque") == 0)
        return 0;
    /* the seconds of run and wait, and the timeouts of `wait until` and `step gait` (their bounds
     * depend on the front end: checked when the line runs) */
    double v;
    bool step_gait = strcmp(c->name, "step") == 0 && argc == 4 && strcmp(argv[1], "gait") == 0 &&
                     strcmp(argv[2], "timeout") == 0;
    if ((strcmp(c->name, "run") == 0 || (strcmp(c->name, "wait") == 0 && !wait_until && argc == 2)) &&
        parse_number(c->name, argv[1], &v, err, errsz) != 0)
        return -1;
    if (wait_until && cmd_wait_expr_end(argc, argv) < argc &&
        parse_number("wait ... timeout", argv[argc - 1], &v, err, errsz) != 0)
        return -1;
    if (step_gait && parse_number("step gait timeout", argv[3], &v, err, errsz) != 0)
        return -1;
    if (strcmp(c->name, "echo") == 0) {
        char out[1];
        if (join_whole(text, sizeof text, argv + 1, argc - 1, "echo", err, errsz) != 0 ||
            echo_expand(text, NULL, out, sizeof out, err, errsz) != 0) {
            add_suggestion(err, errsz, c, argc, argv);
            return -1;
        }
        return 0;
    }
    if (strcmp(c->name, "expect") != 0 && !wait_until && !pause_when)
        return 0;
    int first = wait_until || pause_when ? 2 : 1, last = wait_until ? cmd_wait_expr_end(argc, argv) : argc;
    if (join_whole(text, sizeof text, argv + first, last - first, c->name, err, errsz) != 0)
        return -1;
    if (expr_check(text, why, sizeof why) != 0) {
        snprintf(err, errsz, "%s", why);
        add_suggestion(err, errsz, c, argc, argv);
        return -1;
    }
    return 0;
}

static void describe_models(CmdCtx *ctx)
{
    for (int i = 0; sim_models[i]; i++)
        cmd_printf(ctx, OUT_INFO, "  %-9s %s", sim_models[i]->name, sim_models[i]->help);
}

static void describe_presets(CmdCtx *ctx)
{
    for (const RobotPreset *p = robot_presets; p->name; p++)
        cmd_printf(ctx, OUT_INFO, "  %-9s %s", p->name, p->help);
}

static CmdStatus do_model(CmdCtx *ctx, int argc, char **argv)
{
    if (argc == 1) {
        cmd_printf(ctx, OUT_INFO, "model %s", ctx->sim->model->name);
        describe_models(ctx);
        return CMD_OK;
    }
    Sim *sim = ctx->sim;
    GaitStatus gs;
    GaitTurnStatus ts;
    gaits_status(sim, &gs);
    gaits_turn_status(sim, &ts);
    const char *running = ts.name ? ts.name : gs.def ? gs.def->name : NULL;
    if (sim_set_model(sim, argv[1], ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    if (running && !sim_has_gates(sim)) {
        /* at once, and said: else the gait panel and the drive line showed the gait (its gates '?')
         * until the next step, for ever while paused, and it stopped without a word */
        const ModelOps *with = sim_model_with(MODEL_HAS_TUBES);
        const char *gated = with ? with->name : "tubes";
        char why[200];
        snprintf(why, sizeof why, "model %s has no gates (the gaits run in model %s)", sim->model->name, gated);
        gaits_end(sim, why);
        if (strcmp(running, "stop") != 0) /* the stop gait winding down: nothing the user loses */
            cmd_printf(ctx, OUT_INFO, "model %s: no gates, so gait %s stopped (the gaits run in model %s)",
                       sim->model->name, running, gated);
    }
    return CMD_OK;
}

/* A setting's values: "[lo, hi] unit" or "a|b|c". */
static void setting_values(const SimSetting *s, char *buf, size_t bufsz)
{
    size_t len = 0;
    buf[0] = '\0';
    if (s->kind == SIM_SET_REAL) {
        snprintf(buf, bufsz, "[%g, %g] %s", s->min, s->max, s->unit);
        return;
    }
    int n = 0;
    while (s->choices[n])
        n++;
    append_names(buf, bufsz, &len, s->choices, n);
}

/* `help set`: every parameter and setting, from their tables. */
static void describe_set(CmdCtx *ctx)
{
    char derived[256], values[128];
    size_t len = 0;
    derived[0] = '\0';
    for (const RobotParam *p = robot_params; p->name; p++)
        if (p->set_flag)
            len += (size_t)snprintf(derived + len, len < sizeof derived ? sizeof derived - len : 0, "%s%s",
                                    len ? ", " : "", p->name);
    cmd_printf(ctx, OUT_INFO, "  robot parameters (SI units; %s follow their inputs until set):", derived);
    for (const RobotParam *p = robot_params; p->name; p++) {
        snprintf(values, sizeof values, "[%g, %g] %s", p->min, p->max, p->unit);
        cmd_printf(ctx, OUT_INFO, "    %-10s %-26s %s", p->name, values, p->help);
    }
    cmd_printf(ctx, OUT_INFO, "  settings:");
    for (const SimSetting *s = sim_settings; s->name; s++) {
        setting_values(s, values, sizeof values);
        cmd_printf(ctx, OUT_INFO, "    %-10s %-26s %s", s->name, values, s->help);
    }
}

/* shadow [analytic|arm [torque|angle] | off] */
static CmdStatus do_shadow(CmdCtx *ctx, int argc, char **argv)
{
    Sim *sim = ctx->sim;
    if (argc == 1) {
        ShadowKind k = shadow_kind(sim);
        if (k == SHADOW_OFF) {
            cmd_printf(ctx, OUT_INFO, "shadow off");
            return CMD_OK;
        }
        TmSample s;
        sim_sample(sim, &s);
        cmd_printf(ctx, OUT_INFO, "shadow %s beside model %s, fed %s: theta_ref %.6g rad (gap %.3g), x_ref %.6g m (gap %.3g)",
                   shadow_kind_name(k), sim->model->name,
                   shadow_fed_angle(sim) ? "the core's angle" : "the drive torque", s.v[TM_THETA_REF],
                   s.v[TM_THETA_GAP], s.v[TM_X_REF], s.v[TM_X_GAP]);
        return CMD_OK;
    }
    ShadowKind k;
    ShadowFeed feed = SHADOW_FEED_AUTO;
    if (shadow_kind_parse(argv[1], &k) != 0)
        return cmd_fail(ctx, "shadow: '%s' is not one of analytic, arm, off", argv[1]);
    if (argc == 3) {
        if (k == SHADOW_OFF)
            return cmd_fail(ctx, "usage: shadow off");
        if (strcmp(argv[2], "torque") == 0)
            feed = SHADOW_FEED_TORQUE;
        else if (strcmp(argv[2], "angle") == 0)
            feed = SHADOW_FEED_ANGLE;
        else
            return cmd_fail(ctx, "shadow: feed '%s' is not one of torque, angle", argv[2]);
    }
    if (shadow_set(sim, k, feed, ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    return CMD_OK;
}

static CmdStatus do_set(CmdCtx *ctx, int argc, char **argv)
{
    Sim *sim = ctx->sim;
    char buf[64];
    if (argc == 1) {
        /* the ranges in a column of their own, so every help text starts in one column (they
         * followed ranges of any width: '[0.05, 5]  shell radius', '[0.01, 1000]  shell mass') */
        char values[128];
        int nw = 9; /* the longest name (liner_damping) */
        for (const RobotParam *p = robot_params; p->name; p++)
            nw = (int)strlen(p->name) > nw ? (int)strlen(p->name) : nw;
        for (const SimSetting *s = sim_settings; s->name; s++)
            nw = (int)strlen(s->name) > nw ? (int)strlen(s->name) : nw;
        cmd_printf(ctx, OUT_INFO, "robot parameters:");
        for (const RobotParam *p = robot_params; p->name; p++) {
            snprintf(values, sizeof values, "[%g, %g]", p->min, p->max);
            cmd_printf(ctx, OUT_INFO, "  %-*s = %-10.6g %-10s %-15s %s", nw, p->name, robot_get(&sim->robot, p),
                       p->unit, values, p->help);
        }
        cmd_printf(ctx, OUT_INFO, "settings:");
        for (const SimSetting *s = sim_settings; s->name; s++) {
            sim_setting_format(&sim->cfg, s, buf, sizeof buf);
            setting_values(s, values, sizeof values);
            cmd_printf(ctx, OUT_INFO, "  %-*s = %-10s %-26s %s", nw, s->name, buf, values, s->help);
        }
        return CMD_OK;
    }
    if (argc == 2) {
        if (sim_get(sim, argv[1], buf, sizeof buf) != 0)
            return cmd_fail(ctx, "set: unknown parameter '%s'", argv[1]);
        cmd_printf(ctx, OUT_INFO, "%s = %s", argv[1], buf);
        return CMD_OK;
    }
    if (set_pairs_check(argc, argv, ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    int n = (argc - 1) / 2, bad = 0;
    char why[sizeof ctx->err];
    GaitTurnStatus ts;
    gaits_turn_status(sim, &ts);
    const char *turning = ts.name;
    if (sim_set_many(sim, n, (const char *const *)argv + 1, &bad, why, sizeof why) != 0) {
        set_pair_error(ctx->err, sizeof ctx->err, bad, n, argv, why);
        return CMD_BAD_INPUT;
    }
    if (turning && !sim->cfg.turning) { /* at once and said, as a model switch does (it waited for a step) */
        gaits_end_turning(sim, "the 3D turning model is off (set turning on)");
        GaitStatus gs;
        gaits_status(sim, &gs);
        if (gs.def)
            cmd_printf(ctx, OUT_INFO, "set turning off: gait %s stopped (it needs the 3D turning model); gait %s goes on",
                       turning, gs.def->name);
        else
            cmd_printf(ctx, OUT_INFO, "set turning off: gait %s stopped (it needs the 3D turning model)", turning);
    }
    if (sim->robot_pending) { /* kept: its partner may come next (issue 11.6) */
        char names[256];
        size_t len = 0;
        names[0] = '\0';
        for (int i = 0; i < n && len < sizeof names; i++)
            len += (size_t)snprintf(names + len, sizeof names - len, "%s%s", i ? " " : "", argv[1 + 2 * i]);
        cmd_printf(ctx, OUT_INFO, "set %s: kept, but not consistent yet: %s; the next run, model or state refuses "
                   "until a set fixes it", names, sim->robot_why);
    }
    return CMD_OK;
}

static CmdStatus do_get(CmdCtx *ctx, int argc, char **argv)
{
    (void)argc;
    char buf[64];
    if (sim_get(ctx->sim, argv[1], buf, sizeof buf) == 0) {
        cmd_printf(ctx, OUT_INFO, "%s = %s", argv[1], buf);
        return CMD_OK;
    }
    int col = telemetry_find(argv[1]);
    if (col < 0 && get_check(argv[1], ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    TmSample s;
    sim_sample(ctx->sim, &s);
    cmd_printf(ctx, OUT_INFO, "%s = %.10g %s", argv[1], s.v[col], telemetry_columns[col].unit);
    return CMD_OK;
}

static CmdStatus do_preset(CmdCtx *ctx, int argc, char **argv)
{
    (void)argc;
    Robot robot;
    if (robot_preset(argv[1], &robot, ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    if (sim_set_robot(ctx->sim, &robot, ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    return CMD_OK;
}

/* INI config: [robot] holds parameters (and `preset = NAME`, applied where it stands), [sim]
 * holds settings.  Parsed into copies; committed only if the whole file is good. */
typedef struct ConfigLoad {
    Robot robot;
    SimConfig cfg;
    char err[600];
    int bad;
    int line, robot_line; ///< the line being read; the last that set a [robot] key
} ConfigLoad;

/* Called for each `[SECTION]` line (name NULL) and each `name = value` line; 0 stops the file. */
static int config_handler(void *user, const char *section, const char *name, const char *value)
{
    ConfigLoad *cl = user;
    if (cl->bad)
        return 1; /* report the first error only */
    int rc = 0;
    char *end;
    if (!name) {
        if (strcmp(section, "robot") != 0 && strcmp(section, "sim") != 0) {
            snprintf(cl->err, sizeof cl->err, "unknown section [%s] (sections: [robot], [sim])", section);
            rc = -1;
        }
    } else if (!section[0]) {
        snprintf(cl->err, sizeof cl->err, "'%s = %s' is outside any section: put it under [robot] or [sim]", name,
                 value);
        rc = -1;
    } else if (strcmp(section, "robot") == 0) {
        cl->robot_line = cl->line;
        if (strcmp(name, "preset") == 0) {
            rc = robot_preset(value, &cl->robot, cl->err, sizeof cl->err);
        } else {
            double v = strtod(value, &end);
            if (end == value || *end) {
                snprintf(cl->err, sizeof cl->err, "%s: '%s' is not a number", name, value);
                rc = -1;
            } else {
                rc = robot_set(&cl->robot, name, v, cl->err, sizeof cl->err);
            }
        }
    } else {
        rc = sim_config_set(&cl->cfg, name, value, cl->err, sizeof cl->err);
    }
    if (rc != 0) {
        cl->bad = 1;
        return 0;
    }
    return 1;
}

static char *trim(char *a, char *b) /* [a, b) without blanks at either end, NUL-terminated */
{
    while (a < b && (*a == ' ' || *a == '\t' || *a == '\r'))
        a++;
    while (b > a && (b[-1] == ' ' || b[-1] == '\t' || b[-1] == '\r'))
        b--;
    *b = '\0';
    return a;
}

/* The INI lines of TEXT (split in place), one by one: blank lines and lines starting with ; or #
 * are skipped, a ; or # after a blank starts a comment, `[NAME]` opens a section, `NAME = VALUE`
 * (or `NAME: VALUE`) goes to the handler with the current section.  Every line is a line of its
 * own (no continuation lines, no length limit).  Returns 0, or the number of the first line that
 * is not valid INI or that the handler refused (*syntax says which). */
static int ini_walk(char *text, ConfigLoad *cl, int *syntax)
{
    const char *section = ""; /* points into TEXT */
    cl->line = 0;
    *syntax = 0;
    for (char *p = text; p && *p;) {
        char *nl = strchr(p, '\n'), *end = nl ? nl : p + strlen(p);
        cl->line++;
        for (char *q = p; q < end; q++)
            if ((*q == ';' || *q == '#') && (q == p || q[-1] == ' ' || q[-1] == '\t')) {
                end = q; /* a comment to the end of the line */
                break;
            }
        char *s = trim(p, end);
        p = nl ? nl + 1 : NULL;
        if (!*s)
            continue;
        size_t len = strlen(s);
        if (s[0] == '[') {
            if (s[len - 1] != ']') {
                *syntax = 1;
                return cl->line;
            }
            section = trim(s + 1, s + len - 1);
            if (!config_handler(cl, section, NULL, NULL))
                return cl->line;
            continue;
        }
        char *eq = strpbrk(s, "=:");
        char *name = eq ? trim(s, eq) : NULL;
        if (!eq || !*name) {
            *syntax = 1;
            return cl->line;
        }
        if (!config_handler(cl, section, name, trim(eq + 1, s + len)))
            return cl->line;
    }
    return 0;
}

int cmd_load_config_text(Sim *sim, const char *file, const char *text, size_t len, char *err, size_t errsz)
{
    int line, col;
    if (infile_find_nul(text, len, &line, &col)) {
        snprintf(err, errsz, "%s:%d: a NUL byte at column %d: not a text file?", file, line, col);
        return -1;
    }
    size_t bom = infile_bom(text, len);
    char *copy = malloc(len - bom + 1);
    if (!copy) {
        snprintf(err, errsz, "%s: out of memory", file);
        return -1;
    }
    memcpy(copy, text + bom, len - bom);
    copy[len - bom] = '\0';
    ConfigLoad cl = {.robot = sim->robot, .cfg = sim->cfg};
    int syntax;
    line = ini_walk(copy, &cl, &syntax);
    free(copy);
    if (line > 0) {
        snprintf(err, errsz, "%s:%d: %s", file, line,
                 syntax ? "not a valid INI line (expected [SECTION], NAME = VALUE or a ; comment)" : cl.err);
        return -1;
    }
    /* the robot as a whole, and what the model makes of it: at the last line that set it */
    if (robot_check(&cl.robot, cl.err, sizeof cl.err) != 0 || sim_set_robot(sim, &cl.robot, cl.err, sizeof cl.err) != 0) {
        snprintf(err, errsz, "%s:%d: %s", file, cl.robot_line ? cl.robot_line : 1, cl.err);
        return -1;
    }
    sim_apply_config(sim, &cl.cfg);
    return 0;
}

int cmd_load_config(Sim *sim, const char *path, char *err, size_t errsz)
{
    char *text;
    size_t len;
    if (infile_read(path, "the config file", CMD_MAX_CONFIG, false, &text, &len, err, errsz) != 0)
        return -1;
    int rc = cmd_load_config_text(sim, path, text, len, err, errsz);
    free(text);
    return rc;
}

int cmd_session_start(CmdCtx *ctx, const char *config, const char *const *sets, int nsets, char *err,
                      size_t errsz)
{
    Sim *sim = ctx->sim;
    if (config && cmd_load_config(sim, config, err, errsz) != 0)
        return -1;
    for (int i = 0; i < nsets; i++) {
        const char *eq = strchr(sets[i], '=');
        char name[64], msg[600];
        size_t n = eq ? (size_t)(eq - sets[i]) : 0;
        if (!eq || n == 0 || n >= sizeof name || !eq[1]) {
            snprintf(err, errsz, "--set %s: expected NAME=VALUE (e.g. --set mc=0.5)", sets[i]);
            return -1;
        }
        memcpy(name, sets[i], n);
        name[n] = '\0';
        if (sim_set(sim, name, eq + 1, msg, sizeof msg) != 0) {
            snprintf(err, errsz, "--set %s: %s", sets[i], msg);
            return -1;
        }
    }
    if (sim_robot_usable(sim, "--set", err, errsz) != 0) /* the options together, in any order */
        return -1;
    ctx->has_base = true;
    ctx->base_robot = sim->robot;
    ctx->base_cfg = sim->cfg;
    return 0;
}

static CmdStatus do_config(CmdCtx *ctx, int argc, char **argv)
{
    (void)argc;
    if (cmd_load_config(ctx->sim, argv[1], ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    return CMD_OK;
}

static CmdStatus do_state(CmdCtx *ctx, int argc, char **argv)
{
    (void)argc;
    double v;
    if (cmd_number(ctx, "state", argv[2], &v) != 0)
        return CMD_BAD_INPUT;
    if (sim_set_state(ctx->sim, argv[1], v, ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    return CMD_OK;
}

#define TORQUE_MAX 1e4 /* N m: far beyond any robot here, but keeps the numbers finite */

/* The drive a `torque` line asks for, its times from T_NOW; -1 with the message.  Nothing in it
 * depends on the state but T_NOW, so the pre-run check runs it too (with T_NOW 0). */
static int torque_parse(int argc, char **argv, double t_now, Drive *out, char *err, size_t errsz)
{
    if (strcmp(argv[1], "off") == 0) {
        if (argc != 2) {
            snprintf(err, errsz, "usage: torque off");
            return -1;
        }
        *out = (Drive){.kind = DRIVE_CONST};
        return 0;
    }
    if (strcmp(argv[1], "step") == 0) {
        /* torque step T0 H0 T1 H1 [step T0 H0 T1 H1]...: times from now, s */
        Drive d = {.kind = DRIVE_STEPS};
        int i = 1;
        while (i < argc) {
            if (strcmp(argv[i], "step") != 0 || argc - i < 5) {
                snprintf(err, errsz, "usage: torque step T0 H0 T1 H1 [step T0 H0 T1 H1]...");
                return -1;
            }
            if (d.nsteps == DRIVE_MAX_STEPS) {
                snprintf(err, errsz, "torque: at most %d steps in a sum", DRIVE_MAX_STEPS);
                return -1;
            }
            double v[4];
            static const char *const what[] = {"torque step T0", "torque step H0", "torque step T1",
                                               "torque step H1"};
            for (int k = 0; k < 4; k++)
                if (parse_number(what[k], argv[i + 1 + k], &v[k], err, errsz) != 0)
                    return -1;
            if (!(v[2] > v[0]) || v[0] < 0.0) {
                snprintf(err, errsz, "torque step: need 0 <= T0 < T1 (got T0 = %g, T1 = %g)", v[0], v[2]);
                return -1;
            }
            if (fabs(v[1]) > TORQUE_MAX || fabs(v[3]) > TORQUE_MAX || v[2] > 1e6) {
                snprintf(err, errsz, "torque step: heights within +-%g N m, times below 1e6 s", TORQUE_MAX);
                return -1;
            }
            d.steps[d.nsteps++] = (DriveStep){t_now + v[0], v[1], t_now + v[2], v[3]};
            i += 5;
        }
        *out = d;
        return 0;
    }
    double value, dur = 0.0;
    if (parse_number("torque", argv[1], &value, err, errsz) != 0)
        return -1;
    if (fabs(value) > TORQUE_MAX) {
        snprintf(err, errsz, "torque = %g is outside its range [-%g, %g] N m", value, TORQUE_MAX, TORQUE_MAX);
        return -1;
    }
    if (argc == 2) {
        *out = (Drive){.kind = DRIVE_CONST, .value = value};
        return 0;
    }
    if (argc != 4 || strcmp(argv[2], "for") != 0) {
        snprintf(err, errsz, "usage: torque VALUE [for SECONDS] | torque step T0 H0 T1 H1 ... | torque off");
        return -1;
    }
    if (parse_number("torque ... for", argv[3], &dur, err, errsz) != 0)
        return -1;
    if (dur <= 0.0 || dur > 1e6) {
        snprintf(err, errsz, "torque ... for %g: the duration must be in (0, 1e6] s", dur);
        return -1;
    }
    *out = (Drive){.kind = DRIVE_PULSE, .value = value, .t_on = t_now, .t_off = t_now + dur};
    return 0;
}

static CmdStatus do_torque(CmdCtx *ctx, int argc, char **argv)
{
    Drive d;
    if (torque_parse(argc, argv, ctx->sim->t, &d, ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    ctx->sim->drive = d;
    return CMD_OK;
}

/* ---- drive levels (issue 13 s5): dose the torque and the gait's speed in steps ----------- */

#define DRIVE_TORQUE_STEP 0.25 /* N m a step of `drive torque up|down` */
#define DRIVE_TORQUE_TOP 5.0   /* N m: the most the steps go to */
#define DRIVE_SPEED_STEP 0.2   /* rad/s a step of `drive speed up|down` */

void cmd_drive_describe(const Sim *sim, char *buf, size_t bufsz)
{
    const Drive *d = &sim->drive;
    size_t n;
    if (d->kind == DRIVE_PULSE && sim->t < d->t_off)
        n = (size_t)snprintf(buf, bufsz, "drive: pulse %+.2f N m, %.2f s left", d->value,
                             d->t_off - fmax(sim->t, d->t_on));
    else if (d->kind == DRIVE_STEPS)
        n = (size_t)snprintf(buf, bufsz, "drive: torque step sum, %+.2f N m now", sim->tau);
    else if (d->kind == DRIVE_CONST && d->value != 0.0)
        n = (size_t)snprintf(buf, bufsz, "drive: steady torque %+.2f N m", d->value);
    else
        n = (size_t)snprintf(buf, bufsz, "drive: no torque");
    GaitStatus st;
    gaits_status(sim, &st);
    GaitTurnStatus ts;
    gaits_turn_status(sim, &ts);
    if (n < bufsz && ts.name)
        n += (size_t)snprintf(buf + n, bufsz - n, "; gait %s", ts.name);
    if (n < bufsz && st.def) {
        if (st.speed > 0.0)
            snprintf(buf + n, bufsz - n, "; gait %s, speed set point %.2f rad/s (push %.0f %%)", st.def->name, st.speed,
                     100.0 * st.push);
        else if (strcmp(st.def->name, "forward") == 0 || strcmp(st.def->name, "reverse") == 0)
            snprintf(buf + n, bufsz - n, "; gait %s, full push (no speed set point)", st.def->name);
        else /* a speed set point is forward's and reverse's alone ('gait stop, full push' said nothing) */
            snprintf(buf + n, bufsz - n, "; gait %s", st.def->name);
    } else if (n < bufsz && !ts.name) {
        snprintf(buf + n, bufsz - n, "; no gait");
    }
}

/* drive | drive torque up|down | drive speed up|down: each prints the drive's state after it */
static CmdStatus do_drive(CmdCtx *ctx, int argc, char **argv)
{
    Sim *sim = ctx->sim;
    if (argc == 3 && strcmp(argv[1], "torque") == 0 && (strcmp(argv[2], "up") == 0 || strcmp(argv[2], "down") == 0)) {
        Drive *d = &sim->drive;
        if (d->kind == DRIVE_STEPS)
            return cmd_fail(ctx, "drive torque: a torque step sum is running (torque V first)");
        bool pulse = d->kind == DRIVE_PULSE && sim->t < d->t_off;
        double v = pulse || d->kind == DRIVE_CONST ? d->value : 0.0;
        double sign = v > 0.0 ? 1.0 : -1.0; /* none yet: forward (a negative torque rolls to +x) */
        double mag = fabs(v) + (argv[2][0] == 'u' ? DRIVE_TORQUE_STEP : -DRIVE_TORQUE_STEP);
        mag = fmin(DRIVE_TORQUE_TOP, fmax(0.0, DRIVE_TORQUE_STEP * round(mag / DRIVE_TORQUE_STEP)));
        if (pulse)
            d->value = sign * mag;
        else
            *d = (Drive){.kind = DRIVE_CONST, .value = sign * mag};
    } else if (argc == 3 && strcmp(argv[1], "speed") == 0 &&
               (strcmp(argv[2], "up") == 0 || strcmp(argv[2], "down") == 0)) {
        GaitStatus st;
        gaits_status(sim, &st);
        double s = st.speed;
        if (s <= 0.0) { /* full push: the first step down starts below the rate it rolls at */
            if (argv[2][0] == 'u') {
                char line[256];
                cmd_drive_describe(sim, line, sizeof line);
                cmd_printf(ctx, OUT_INFO, "%s (full push already: speed down sets a set point)", line);
                return CMD_OK;
            }
            SensorView sv;
            double rate = sim_sensor_view(sim, &sv) ? fabs(sv.rate) : 0.0; /* the IMU, as the gait reads it */
            s = fmax(DRIVE_SPEED_STEP, DRIVE_SPEED_STEP * floor(rate / DRIVE_SPEED_STEP));
        } else {
            s += argv[2][0] == 'u' ? DRIVE_SPEED_STEP : -DRIVE_SPEED_STEP;
            s = fmax(DRIVE_SPEED_STEP, DRIVE_SPEED_STEP * round(s / DRIVE_SPEED_STEP));
        }
        if (gaits_set_speed(sim, s, ctx->err, sizeof ctx->err) != 0)
            return CMD_BAD_INPUT;
    } else if (argc != 1) {
        return cmd_fail(ctx, "usage: drive [torque up|down | speed up|down]");
    }
    char line[256];
    cmd_drive_describe(sim, line, sizeof line);
    cmd_printf(ctx, OUT_INFO, "%s", line);
    return CMD_OK;
}

/* `gate` and `port`: the tube model's gates and air ports (src/tubes.c, docs/geometry.md). */
static CmdStatus do_gate(CmdCtx *ctx, int argc, char **argv)
{
    if (argc == 1) {
        char buf[512];
        if (sim_describe_gates(ctx->sim, argv[0], buf, sizeof buf, ctx->err, sizeof ctx->err) != 0)
            return CMD_BAD_INPUT;
        cmd_printf(ctx, OUT_INFO, "%s", buf);
        return CMD_OK;
    }
    if (argc != 3)
        return cmd_fail(ctx, "usage: %s %s", argv[0], strcmp(argv[0], "gate") == 0 ? "G1..G4 I|II|III" : "P1..P4 O|S|I|T");
    /* names are parsed here, once (tubenet.h's tables); the model gets typed values */
    int rc;
    if (strcmp(argv[0], "gate") == 0) {
        int j = tn_gate_parse(argv[1]);
        TnGate fn;
        if (j < 0)
            return cmd_fail(ctx, "gate: unknown gate '%s' (gates: G1 G2 G3 G4)", argv[1]);
        if (tn_gate_fn_parse(argv[2], &fn) != 0)
            return cmd_fail(ctx, "gate G%d: a gate has no function '%s' (%s)", j + 1, argv[2], tn_gate_fn_help);
        rc = sim_set_gate(ctx->sim, j, fn, ctx->err, sizeof ctx->err);
    } else {
        int i = tn_port_parse(argv[1]);
        TnPort mode;
        if (i < 0)
            return cmd_fail(ctx, "port: unknown port '%s' (ports: P1 P2 P3 P4)", argv[1]);
        if (tn_port_mode_parse(argv[2], &mode) != 0)
            return cmd_fail(ctx, "port P%d: a port has no mode '%s' (%s)", i + 1, argv[2], tn_port_mode_help);
        rc = sim_set_port(ctx->sim, i, mode, ctx->err, sizeof ctx->err);
    }
    return rc == 0 ? CMD_OK : CMD_BAD_INPUT;
}

/* pause when EXPR | pause when off | pause when */
CmdStatus cmd_pause_when(CmdCtx *ctx, int argc, char **argv)
{
    Follow *w = ctx->follow;
    if (!w)
        return cmd_fail(ctx, "pause when: no breakpoints here");
    if (argc == 2) {
        if (w->n == 0)
            cmd_printf(ctx, OUT_INFO, "pause when: no breakpoints");
        for (int i = 0; i < w->n; i++)
            cmd_printf(ctx, OUT_INFO, "pause when %s%s", w->expr[i], w->was[i] ? "  (true now: fires when it next becomes true)" : "");
        return CMD_OK;
    }
    if (argc == 3 && strcmp(argv[2], "off") == 0) {
        cmd_printf(ctx, OUT_INFO, "pause when: %d breakpoint%s cleared", w->n, w->n == 1 ? "" : "s");
        w->n = 0;
        return CMD_OK;
    }
    char text[FOLLOW_EXPR_LEN * 2];
    cmd_join(text, sizeof text, argv + 2, argc - 2);
    if (follow_add(w, ctx->sim, text, ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    cmd_printf(ctx, OUT_INFO, "pause when %s: set (%s)", text,
               w->was[w->n - 1] ? "true now: it fires when it next becomes true" : "fires when it becomes true");
    return CMD_OK;
}

/* gait trace [on|off] */
static CmdStatus gait_trace(CmdCtx *ctx, int argc, char **argv)
{
    Follow *w = ctx->follow;
    if (!w)
        return cmd_fail(ctx, "gait trace: not available here");
    if (argc == 2) {
        cmd_printf(ctx, OUT_INFO, "gait trace %s", w->trace ? "on" : "off");
        return CMD_OK;
    }
    if (argc != 3 || (strcmp(argv[2], "on") != 0 && strcmp(argv[2], "off") != 0))
        return cmd_fail(ctx, "usage: gait trace on|off");
    bool on = strcmp(argv[2], "on") == 0;
    follow_set_trace(w, ctx->sim, on);
    cmd_printf(ctx, OUT_INFO, "gait trace %s%s", on ? "on" : "off",
               on ? ": each gait state change is printed (time, states left and entered, what ended it)" : "");
    return CMD_OK;
}

/* gait [NAME [cycles N] [speed S] [push P] | stop | explain NAME]: the gaits layer (src/gaits.h, docs/gaits.md). */
static CmdStatus do_gait(CmdCtx *ctx, int argc, char **argv)
{
    char buf[8192];
    if (argc == 1) {
        gaits_describe(ctx->sim, buf, sizeof buf);
        for (char *line = strtok(buf, "\n"); line; line = strtok(NULL, "\n"))
            cmd_printf(ctx, OUT_INFO, "%s", line);
        return CMD_OK;
    }
    if (strcmp(argv[1], "trace") == 0)
        return gait_trace(ctx, argc, argv);
    if (strcmp(argv[1], "explain") == 0) {
        if (argc != 3)
            return cmd_fail(ctx, "usage: gait explain NAME");
        if (gaits_explain(argv[2], buf, sizeof buf, ctx->err, sizeof ctx->err) != 0)
            return CMD_BAD_INPUT;
        cmd_printf(ctx, OUT_INFO, "%s", buf);
        return CMD_OK;
    }
    if (gaits_run(ctx->sim, argc - 1, argv + 1, ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    GaitTurnStatus ts;
    gaits_turn_status(ctx->sim, &ts);
    if (ts.name && strcmp(ts.name, "angular") == 0 && ts.last[0]) /* its plan, before the first move */
        cmd_printf(ctx, OUT_INFO, "%s", ts.last);
    return CMD_OK;
}

static CmdStatus do_run(CmdCtx *ctx, int argc, char **argv)
{
    (void)argc;
    double s;
    if (cmd_number(ctx, "run", argv[1], &s) != 0)
        return CMD_BAD_INPUT;
    if (s < 0.0 || s > ctx->max_run_s)
        return cmd_fail(ctx, "run %g: seconds must be in [0, %g]", s, ctx->max_run_s);
    ctx->advance = (CmdAdvance){.seconds = s};
    return CMD_ADVANCE;
}

static CmdStatus do_wait(CmdCtx *ctx, int argc, char **argv)
{
    if (strcmp(argv[1], "until") != 0) {
        if (argc != 2)
            return cmd_fail(ctx, "usage: wait SECONDS | wait until EXPR [timeout SECONDS]");
        return do_run(ctx, argc, argv);
    }
    CmdAdvance adv = {.seconds = 60.0, .until = true};
    int last = cmd_wait_expr_end(argc, argv);
    if (last < argc) {
        if (cmd_number(ctx, "wait ... timeout", argv[argc - 1], &adv.seconds) != 0)
            return CMD_BAD_INPUT;
        if (adv.seconds < 0.0 || adv.seconds > ctx->max_run_s)
            return cmd_fail(ctx, "wait: timeout must be in [0, %g] s", ctx->max_run_s);
    }
    if (join_whole(adv.cond, sizeof adv.cond, argv + 2, last - 2, "wait until", ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    char why[512];
    if (expr_check(adv.cond, why, sizeof why) != 0)
        return cmd_fail(ctx, "wait until: %s", why);
    ctx->advance = adv;
    return CMD_ADVANCE;
}

static CmdStatus do_log(CmdCtx *ctx, int argc, char **argv)
{
    if (strcmp(argv[1], "off") == 0 && argc == 2)
        return sim_log_stop_err(ctx->sim, ctx->err, sizeof ctx->err) == 0 ? CMD_OK : CMD_BAD_INPUT;
    double every = 0.0;
    bool force = false;
    TmLogFormat format = {0};
    for (int i = 2; i < argc; i++) {
        if (strcmp(argv[i], "every") == 0 && i + 1 < argc) {
            if (cmd_number(ctx, "log ... every", argv[++i], &every) != 0)
                return CMD_BAD_INPUT;
            if (every < 0.0 || every > 1e4)
                return cmd_fail(ctx, "log ... every %g: seconds must be in [0, 1e4]", every);
        } else if (strcmp(argv[i], "columns") == 0 && i + 1 < argc) {
            if (tm_log_parse_columns(&format, argv[++i], ctx->err, sizeof ctx->err) != 0)
                return CMD_BAD_INPUT;
        } else if (strcmp(argv[i], "digits") == 0 && i + 1 < argc) {
            double d;
            if (cmd_number(ctx, "log ... digits", argv[++i], &d) != 0)
                return CMD_BAD_INPUT;
            if (d < 1.0 || d > NUMFMT_DIGITS || d != floor(d))
                return cmd_fail(ctx, "log ... digits %g: a whole number from 1 to %d (default: the shortest that "
                                     "reads back exactly)", d, NUMFMT_DIGITS);
            format.digits = (int)d;
        } else if (strcmp(argv[i], "force") == 0) {
            force = true;
        } else {
            return cmd_fail(ctx, "usage: log FILE [every SECONDS] [columns NAME,...] [digits N] [force] | log off");
        }
    }
    if (ctx->recording && outfile_same(ctx->recording, argv[1]))
        return cmd_fail(ctx, "log: '%s' is the file being recorded ('record stop' first)", argv[1]);
    if (sim_log_start(ctx->sim, argv[1], every, &format, force, ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    return CMD_OK;
}

static CmdStatus do_expect(CmdCtx *ctx, int argc, char **argv)
{
    char text[CMD_MAX_LINE + 1];
    if (join_whole(text, sizeof text, argv + 1, argc - 1, "expect", ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    ExprResult r;
    char why[512];
    if (expr_eval(text, ctx->sim, &r, why, sizeof why) != 0)
        return cmd_fail(ctx, "expect: %s", why);
    if (r.value != 0.0)
        return CMD_OK;
    snprintf(ctx->err, sizeof ctx->err, "expect failed: %.600s%s  [t = %.6g; %.300s]", text,
             strlen(text) > 600 ? " ..." : "", ctx->sim->t, r.trace); /* a message may shorten the text */
    return CMD_EXPECT_FAILED;
}

static CmdStatus do_stats(CmdCtx *ctx, int argc, char **argv)
{
    Sim *sim = ctx->sim;
    if (argc == 2 && strcmp(argv[1], "start") == 0) {
        tm_stats_reset(&sim->stats);
        sim->stats_on = true;
        return CMD_OK;
    }
    if (argc == 2 && strcmp(argv[1], "stop") == 0) {
        sim->stats_on = false;
        return CMD_OK;
    }
    static const char *const defaults[] = {"theta_dot", "gamma_dot", "v", "energy", NULL};
    const char *const *names = argc > 1 ? (const char *const *)&argv[1] : defaults;
    if (sim->stats.n == 0)
        return cmd_fail(ctx, "stats: no window yet: 'stats start', then run");
    cmd_printf(ctx, OUT_INFO, "window: %ld samples, %s", sim->stats.n, sim->stats_on ? "open" : "closed");
    for (int i = 0; names[i]; i++) {
        int c = telemetry_find(names[i]);
        if (c < 0)
            return cmd_fail(ctx, "stats: unknown telemetry column '%s'", names[i]);
        cmd_printf(ctx, OUT_INFO, "  %-10s mean %-11.5g std %-11.5g min %-11.5g max %-11.5g", names[i],
                   sim->stats.mean[c], tm_stats_std(&sim->stats, c), sim->stats.min[c], sim->stats.max[c]);
    }
    return CMD_OK;
}

static CmdStatus do_columns(CmdCtx *ctx, int argc, char **argv)
{
    (void)argc, (void)argv;
    for (int i = 0; i < TM_COUNT; i++)
        cmd_printf(ctx, OUT_INFO, "  %-10s %-7s %s", telemetry_columns[i].name, telemetry_columns[i].unit,
                   telemetry_columns[i].help);
    return CMD_OK;
}

static CmdStatus do_reset(CmdCtx *ctx, int argc, char **argv)
{
    Sim *sim = ctx->sim;
    if (argc == 2) {
        if (strcmp(argv[1], "all") != 0)
            return cmd_fail(ctx, "usage: reset [all]");
        /* the state first: the model switch below carries it over (a diverged NaN state would
         * not place the tube model's bodies) */
        if (sim_reset(sim, ctx->err, sizeof ctx->err) != 0)
            return CMD_BAD_INPUT;
        /* the session's start: the defaults, then --config and --set */
        Robot robot = ctx->has_base ? ctx->base_robot : robot_default();
        if (sim_set_robot(sim, &robot, ctx->err, sizeof ctx->err) != 0)
            return CMD_BAD_INPUT;
        SimConfig cfg = ctx->has_base ? ctx->base_cfg : sim_config_default();
        sim_apply_config(sim, &cfg);
        if (sim_set_model(sim, SIM_DEFAULT_MODEL, ctx->err, sizeof ctx->err) != 0)
            return CMD_BAD_INPUT;
        shadow_set(sim, SHADOW_OFF, SHADOW_FEED_AUTO, ctx->err, sizeof ctx->err);
    }
    if (sim_reset(sim, ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    return CMD_OK;
}

static CmdStatus do_quit(CmdCtx *ctx, int argc, char **argv)
{
    (void)ctx, (void)argc, (void)argv;
    return CMD_QUIT;
}

/* turner [hold [mm|gb] [POS] | free [mm|gb] [catch POS] | push F [mm|gb] [catch POS]] */
static CmdStatus do_turner(CmdCtx *ctx, int argc, char **argv)
{
    Sim *sim = ctx->sim;
    const Robot *rb = &sim->robot;
    static const char *const mode_name[] = {"free", "push", "hold"};
    if (argc == 1) {
        TurnOutputs o;
        turn_outputs(&sim->turn, rb, &o);
        const TurnInputs *in = &sim->turn_in;
        cmd_printf(ctx, OUT_INFO, "turner: %s on %s, at %s %.6g m (shell frame %.4g, %.4g, %.4g m)%s",
                   mode_name[in->turner], in->path == TURN_PATH_GB ? "GB" : "MM",
                   o.ht_path == TURN_PATH_GB ? "GB y" : "MM s", o.ht_s,
                   o.ht_pos[0], o.ht_pos[1], o.ht_pos[2], sim->turn.caught ? ", stopped by a dam/end" : "");
        if (in->turner == TURNER_PUSH)
            cmd_printf(ctx, OUT_INFO, "  pushed with %g N", in->push_N);
        return CMD_OK;
    }
    TurnerMode mode;
    double value = 0.0;
    int i = 2;
    TurnPath path = sim->turn.path;
    if (strcmp(argv[1], "hold") == 0) {
        mode = TURNER_HOLD;
        path = TURN_PATH_GB; /* a bare number is a sideways offset on the GB */
    } else if (strcmp(argv[1], "free") == 0) {
        mode = TURNER_FREE;
    } else if (strcmp(argv[1], "push") == 0) {
        mode = TURNER_PUSH;
        if (argc < 3)
            return cmd_fail(ctx, "usage: turner push F [mm|gb] [catch POS]");
        if (cmd_number(ctx, "turner push", argv[2], &value) != 0)
            return CMD_BAD_INPUT;
        i = 3;
    } else {
        return cmd_fail(ctx, "turner: '%s' is not one of hold, free, push", argv[1]);
    }
    bool path_given = false;
    if (i < argc && (strcmp(argv[i], "mm") == 0 || strcmp(argv[i], "gb") == 0)) {
        path = strcmp(argv[i], "mm") == 0 ? TURN_PATH_MM : TURN_PATH_GB;
        path_given = true;
        i++;
    }
    if (mode == TURNER_HOLD) {
        if (i < argc && strcmp(argv[i], "catch") != 0) {
            TurnPath p = path;
            if (turn_ht_parse_position(rb, argv[i], &p, &value) != 0)
                return cmd_fail(ctx, "turner hold: '%s' is not a position (front back left right centre, or m)",
                                argv[i]);
            if (path_given && p != path)
                return cmd_fail(ctx, "turner hold: %s is not on the %s", argv[i], path == TURN_PATH_GB ? "GB" : "MM");
            path = p;
            i++;
        } else { /* where it is now */
            TurnOutputs o;
            turn_outputs(&sim->turn, rb, &o);
            path = (TurnPath)o.ht_path;
            value = o.ht_s;
        }
    }
    double catch_s = NAN;
    if (i < argc && strcmp(argv[i], "catch") == 0 && mode != TURNER_HOLD) {
        if (i + 1 >= argc)
            return cmd_fail(ctx, "turner: catch needs a position");
        TurnPath p = path;
        if (turn_ht_parse_position(rb, argv[i + 1], &p, &catch_s) != 0)
            return cmd_fail(ctx, "turner: catch '%s' is not a position (front back left right centre, or m)",
                            argv[i + 1]);
        if (p != path)
            return cmd_fail(ctx, "turner: the dam at %s is not on the %s", argv[i + 1],
                            path == TURN_PATH_GB ? "GB" : "MM");
        i += 2;
    }
    if (i != argc)
        return cmd_fail(ctx, "usage: turner [hold [mm|gb] [POS] | free [mm|gb] [catch POS] | push F [mm|gb] [catch POS]]");
    if (sim_turner(sim, mode, path, value, catch_s, ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    return CMD_OK;
}

static CmdStatus do_block(CmdCtx *ctx, int argc, char **argv)
{
    (void)argc;
    return cmd_fail(ctx, "'%s' only works in a macro file", argv[0]);
}

/* The dashboard's commands (rows at the end of the table) as they run headless; the dashboard
 * registers its own handlers for them at start (cmd_register). */
static CmdStatus do_play(CmdCtx *ctx, int argc, char **argv)
{
    (void)argc;
    if (strcmp(argv[1], "stop") == 0)
        return CMD_OK;
    if (!ctx->interp_ops)
        return cmd_fail(ctx, "play: no interpreter to run '%s'", argv[1]);
    /* a nested macro: pushed on the interpreter's stack, it runs before the next line */
    if (ctx->interp_ops->play(ctx->interp, argv[1], ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    return CMD_OK;
}

/* step gait [timeout S]: runs to the next state change of the running gait and prints it */
CmdStatus cmd_step_gait(CmdCtx *ctx, int argc, char **argv)
{
    double timeout = 60.0;
    if (argc != 2 && !(argc == 4 && strcmp(argv[2], "timeout") == 0))
        return cmd_fail(ctx, "usage: step gait [timeout S]");
    if (argc == 4 && cmd_number(ctx, "step gait timeout", argv[3], &timeout) != 0)
        return CMD_BAD_INPUT;
    if (!(timeout > 0.0 && timeout <= ctx->max_run_s))
        return cmd_fail(ctx, "step gait: timeout must be in (0, %g] s", ctx->max_run_s);
    if (!ctx->follow)
        return cmd_fail(ctx, "step gait: not available here");
    if (follow_arm_gait(ctx->follow, ctx->sim, ctx->err, sizeof ctx->err) != 0)
        return CMD_BAD_INPUT;
    ctx->advance = (CmdAdvance){.seconds = timeout, .gait = true};
    return CMD_ADVANCE;
}

int cmd_step_count(CmdCtx *ctx, int argc, char **argv, long *n)
{
    if (argc > 2) {
        cmd_fail(ctx, "usage: step [N | gait [timeout S]]");
        return -1;
    }
    double v = 1.0;
    if (argc == 2 && cmd_number(ctx, "step", argv[1], &v) != 0)
        return -1;
    if (v < 1.0 || v > 1e6 || v != floor(v)) {
        cmd_fail(ctx, "step %g: a whole number of steps from 1 to 1000000", v);
        return -1;
    }
    *n = (long)v;
    return 0;
}

static CmdStatus do_step(CmdCtx *ctx, int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "gait") == 0)
        return cmd_step_gait(ctx, argc, argv);
    long n;
    if (cmd_step_count(ctx, argc, argv, &n) != 0)
        return CMD_BAD_INPUT;
    ctx->advance = (CmdAdvance){.seconds = (double)n * ctx->sim->cfg.dt};
    return CMD_ADVANCE;
}

static CmdStatus do_record(CmdCtx *ctx, int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cmd_fail(ctx, "record: only the dashboard records (it writes what is typed and keyed there)");
}

/* pause: headless, only `pause when` does something (the dashboard registers its own, which hands
 * `when` here too) */
static CmdStatus do_pause(CmdCtx *ctx, int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "when") == 0)
        return cmd_pause_when(ctx, argc, argv);
    if (argc > 2 || (argc == 2 && strcmp(argv[1], "on") != 0 && strcmp(argv[1], "off") != 0))
        return cmd_fail(ctx, "usage: pause [on|off] | pause when EXPR | pause when off");
    return CMD_OK;
}

static CmdStatus do_ui(CmdCtx *ctx, int argc, char **argv)
{
    (void)ctx;
    (void)argc;
    (void)argv;
    return CMD_OK; /* speed, pause, bind, keys, plot, ...: nothing to do without a screen */
}

const Command cmd_table[] = {
    {"help", "[COMMAND]", 0, 1, "list the commands, or explain one", NULL, do_help, 0},
    {"echo", "[TEXT]...", 0, -1, "print text; {EXPR} is replaced by its value",
     "  example: echo speed {theta_dot} rad/s, ripple {std(theta_dot)/abs(mean(theta_dot))}", do_echo, 0},
    {"model", "[{models}]", 0, 1, "show or switch the planar physics model", NULL, do_model, CMD_F_STATE},
    {"shadow", "[analytic|arm [torque|angle] | off]", 0, 2, "run a second model beside this one, fed the same drive",
     "  fed the same drive torque (beside analytic or arm), or this model's core angle as a prescribed\n"
     "  motion (angle; the only feed beside tubes, which has no drive torque). Columns theta_ref\n"
     "  theta_dot_ref gamma_ref x_ref y_ref tau_ref and the gaps theta_gap theta_dot_gap x_gap (this\n"
     "  model minus the shadow). It starts from this model's state, and again after reset, state,\n"
     "  set and model; reset all turns it off",
     do_shadow, CMD_F_STATE},
    {"set", "[NAME [VALUE [NAME VALUE ...]]]", 0, -1, "list, show or set robot parameters and settings",
     "  set NAME VALUE NAME VALUE ... sets them all at once: every pair is checked first (nothing changes if\n"
     "  one is bad; the error names it), then the robot once, so a pair that only fits together goes in one\n"
     "  set: 'set R 0.3 r 0.26'.  One at a time works too, in any order: a robot left inconsistent is kept\n"
     "  and the next run, model or state refuses until a set fixes it.",
     do_set, CMD_F_STATE},
    {"get", "NAME", 1, 1, "print a parameter, setting or telemetry value", NULL, do_get, 0},
    {"preset", "{presets}", 1, 1, "load the robot of the thesis's Simulink (Table 4.1) or Adams model",
     NULL, do_preset, CMD_F_STATE},
    {"config", "FILE", 1, 1, "load an INI file: [robot] parameters (and preset), [sim] settings",
     "  all or nothing: a bad line is reported as FILE:LINE and nothing changes", do_config, CMD_F_FILES | CMD_F_STATE},
    {"state", "NAME VALUE", 2, 2, "set theta, theta_dot, gamma, gamma_dot or phi now (rad, rad/s)", NULL,
     do_state, CMD_F_STATE},
    {"torque", "VALUE [for S] | step T0 H0 T1 H1 ... | off", 1, -1, "drive torque on the core, N m",
     "  torque 1            constant 1 N m\n"
     "  torque 1 for 1      a 1 s pulse starting now\n"
     "  torque step 0 0 0.5 2 step 1 0 1.5 -2\n"
     "                      a sum of Adams STEP(t, T0, H0, T1, H1) cubics, times from now\n"
     "  torque off          no drive",
     do_torque, CMD_F_STATE},
    {"gate", "[G1..G4 I|II|III]", 0, 2, "set a gate's function (model tubes); alone: show gates and ports",
     "  I: all closed (the core stops at the gate)   II: the MM ring runs through, the GB spoke is closed\n"
     "  III: either MM arc connects to the GB spoke, arc to arc is closed.  A closing edge the core still\n"
     "  touches waits until it has left (telemetry gpend).  See docs/geometry.md.",
     do_gate, CMD_F_STATE},
    {"port", "[P1..P4 O|S|I|T]", 0, 2, "set an air port's mode (model tubes); alone: show gates and ports",
     "  O off, S suction, I injection, T injection/suction through the tank; pressures follow with the\n"
     "  time constant t_rise (parameters p_supply, p_suction, t_rise, tank_V)",
     do_gate, CMD_F_STATE},
    {"gait", "[NAME [cycles N] [speed S] [push P] | stop | explain NAME | trace on|off]", 0, 7,
     "run a gait (model tubes); alone: what runs now",
     "  gaits: forward reverse (closed loop, Table 2.2), forward-timed (open loop, the Adams run),\n"
     "         circulate (the normal method), jump, stop\n"
     "  turning (the 3D model, docs/gaits.md \"Turning gaits\"): turn-left|turn-right [radius R],\n"
     "         heading DEG (closed loop on the IMU), angular DEG [push KPA], slide-left|slide-right\n"
     "  cycles N   stop after N cycles        speed S   trim the push to hold |theta_dot| at S, rad/s\n"
     "  gait trace on|off   print each state change: time, step and Table 2.2 mode left and entered, and\n"
     "             the event that ended it (the sensor that lit, a timeout); `gait trace` shows the setting\n"
     "  push P     the pushing ports' level, a valve duty in (0, 1] of p_supply / p_suction (default 1)\n"
     "  gait explain NAME   the algorithm, its states (what each sets, when it ends) and Table 2.2.\n"
     "  See docs/gaits.md.",
     do_gait, CMD_F_STATE},
    {"drive", "[torque up|down | speed up|down]", 0, 2, "dose the drive in steps; alone: the drive's state",
     "  drive torque up|down  the torque applied, 0.25 N m a step (0 to 5), its direction kept (none yet:\n"
     "                        forward); a pulse running keeps its time.  Keys: ] and [\n"
     "  drive speed up|down   the running forward/reverse gait's speed set point, 0.2 rad/s a step (from\n"
     "                        full push, the first step down starts below the rate now).  Keys: } and {\n"
     "  each prints the drive's state: steady torque, pulse time left, gait and its speed set point",
     do_drive, CMD_F_STATE},
    {"run", "SECONDS", 1, 1, "advance the simulation", NULL, do_run, 0},
    {"wait", "SECONDS | until EXPR [timeout S]", 1, -1, "advance, or advance until a condition holds",
     "  a wait that times out counts as a failed expect", do_wait, 0},
    {"log", "FILE [every S] [columns NAME,...] [digits N] [force] | off", 1, 8,
     "write telemetry as CSV (a header, then a row per sample)",
     "  a row when the log starts, then at the end of the first step at or after each multiple of S\n"
     "  (counted from t = 0; every step without 'every'); FILE replaces only an empty file or a\n"
     "  telemetry CSV, and never follows a symbolic link, unless 'force' is given\n"
     "  columns t,theta,x   only these columns, in this order (default: all, as 'columns' lists them)\n"
     "  digits N            N significant digits (default: the shortest text that reads back to the\n"
     "                      same double, so a CSV holds every bit the simulation computed)",
     do_log, CMD_F_FILES},
    {"expect", "EXPR", 1, -1, "check a condition; the run exits 1 at the end if one failed",
     "  names: telemetry columns (see 'columns'), robot parameters, pi\n"
     "  operators: + - * / < <= > >= == != (a == b within TOL), and or not, ( )\n"
     "  functions: abs sqrt sin cos deg; over the stats window: mean std min max ptp rms\n"
     "  example: expect theta_dot < 0 and abs(gamma) <= pi",
     do_expect, 0},
    {"stats", "[start|stop|COLUMN...]", 0, -1, "statistics window for mean()/std()...; print it", NULL,
     do_stats, 0},
    {"columns", "", 0, 0, "list the telemetry columns and their units", NULL, do_columns, 0},
    {"reset", "[all]", 0, 1, "back to the start: state, time, scene, turner core, gaits, drive (all: also robot, settings, model)",
     "  reset       the planar state, t = 0, the model's scene rebuilt, the turner core parked, no gait,\n"
     "              no drive, the statistics window closed; parameters, settings and model stay\n"
     "  reset all   also the robot and settings of the session's start (--config, --set) and the\n"
     "              default model, " SIM_DEFAULT_MODEL " with the 3D turning model on",
     do_reset, CMD_F_STATE},
    {"turner", "[hold [mm|gb] [POS] | free [mm|gb] [catch POS] | push F [mm|gb] [catch POS]]", 0, 5,
     "hold, free or push the turner core (3D turning model); no argument: show it",
     "  paths: gb, the gravity breaker along the axle (coordinate y, m, + left); mm, the ellipse\n"
     "         (arc length s from the front point, m, + towards the left axle end)\n"
     "  POS: front back (mm), centre (gb), left right (the axle ends, on either path), or a number\n"
     "  turner hold centre   parked on the axle: rolls straight (the default)\n"
     "  turner hold 0.02     2 cm left of centre on the gb: a gentle left turn\n"
     "  turner hold right    at the right axle end (the thesis's circular turning)\n"
     "  turner push 5 gb catch 0.05   air pushes it along the gb; a dam stops it at y = 0.05\n"
     "  turner free mm       let it slide; it enters the mm at the next axle end",
     do_turner, CMD_F_STATE},
    {"quit", "", 0, 0, "stop the macro (the dashboard: leave)",
     "  the dashboard asks first while it records: q or y quits and closes the recording", do_quit, 0},
    {"repeat", "N ... end", 1, 1, "run the lines up to 'end' N times", NULL, do_block, CMD_F_BLOCK},
    {"macro", "NAME ... end", 1, 1, "define NAME as the lines up to 'end'; call it by name", NULL, do_block,
     CMD_F_BLOCK},
    {"end", "", 0, 0, "close a repeat or macro block", NULL, do_block, CMD_F_BLOCK},
    /* the dashboard's (ui/commands.c registers their handlers); headless, CMD_F_UI rows are
     * accepted and do nothing */
    {"play", "FILE|stop", 1, 1, "run a macro file (the dashboard: in real time; Esc stops it)",
     "  the dashboard's closing line counts the expects that failed in it ('2 expects failed')\n"
     "  headless: runs FILE as a nested macro, then goes on with the next line", do_play, CMD_F_FILES},
    {"record", "FILE [force] | stop", 1, 2, "the dashboard: write what is typed and keyed, with its times, as a macro",
     "  replay it with --headless FILE or play FILE: it starts from the state recording began in\n"
     "  written to a temporary file beside FILE, renamed onto it at 'record stop' or on leaving;\n"
     "  FILE replaces only an empty file or a recording, never through a symbolic link, unless 'force'", do_record,
     CMD_F_FILES | CMD_F_UI},
    {"speed", "[SCALE|up|down]", 0, 1, "the dashboard's time scale, 1/64 to 64 (1 = real time)", NULL, do_ui,
     CMD_F_UI},
    {"pause", "[on|off] | when EXPR | when off", 0, -1,
     "pause or resume the dashboard's clock (and a macro playing); a breakpoint",
     "  pause when EXPR   a breakpoint: the dashboard pauses when EXPR becomes true and says which fired;\n"
     "                    headless, the run stops there with that message (exit 0).  Checked every step.\n"
     "                    example: pause when gait_step == 4 and s_p3 == 1\n"
     "  pause when        list the breakpoints      pause when off   clear them\n"
     "  headless, pause / pause on|off do nothing: a lesson's pauses only stop the dashboard",
     do_pause, CMD_F_UI},
    {"step", "[N | gait [timeout S]]", 0, 3, "N physics steps, or to the next gait state change (the dashboard pauses)",
     "  step N            N physics steps (the dashboard pauses first); headless: runs N steps\n"
     "  step gait         runs until the running gait (planar or turning) changes state, prints the change\n"
     "                    (as the trace does) and pauses the dashboard; headless it goes on with the next\n"
     "                    line.  No change within the timeout (default 60 s) counts as a failed expect.\n"
     "                    Key: g",
     do_step, 0},
    {"bind", "KEY [COMMAND...]", 1, -1, "the dashboard: bind KEY to a command line ('-' unbinds), or show it",
     "  KEY: a character, ^X, Up Down Left Right Space Tab Enter Esc Backspace Del Ins Home End PgUp PgDn F1..F12",
     do_ui, CMD_F_UI},
    {"keys", "", 0, 0, "the dashboard: list the key bindings", NULL, do_ui, CMD_F_UI},
    {"plot", "[next|COLUMN...]", 0, 3, "the dashboard: choose the plotted series (up to 3)", NULL, do_ui,
     CMD_F_UI},
    {"cmdline", "[TEXT...]", 0, -1, "the dashboard: open the command line, TEXT typed in", NULL, do_ui, CMD_F_UI},
    {"cycle", "gate|port NAME", 2, 2, "the dashboard: next function of a gate, next mode of a port", NULL,
     do_ui, CMD_F_UI},
    {"messages", "[older|newer|clear]", 0, 1, "the dashboard: scroll or clear the message area", NULL, do_ui,
     CMD_F_UI},
    {"redraw", "", 0, 0, "the dashboard: repaint the screen", NULL, do_ui, CMD_F_UI},
    {"layout", "[auto|numbers|gait|next]", 0, 1, "the dashboard: which panels sit beside the cross-section (Tab)",
     "  auto      numbers and the floor path; while a gait runs, the gait and the path (numbers if room)\n"
     "  numbers   numbers and the path always, the gait panel when there is room\n"
     "  gait      numbers and the gait panel, the path when there is room\n"
     "  the choice holds for the run (reset and model switches keep it)",
     do_ui, CMD_F_UI},
    {NULL, NULL, 0, 0, NULL, NULL, NULL, 0},
};

/* The rest of `help NAME` for commands whose choices live in a table of their own (the robot's
 * parameters and the settings, the models, the presets): printed from those tables.  Here rather
 * than a column of cmd_table, which every row would have to spell. */
static const struct {
    CmdFn fn;
    void (*describe)(CmdCtx *ctx);
} cmd_describers[] = {{do_set, describe_set}, {do_model, describe_models}, {do_preset, describe_presets}};

static void describe_more(CmdCtx *ctx, const Command *c)
{
    for (size_t i = 0; i < sizeof cmd_describers / sizeof cmd_describers[0]; i++)
        if (cmd_describers[i].fn == c->fn)
            cmd_describers[i].describe(ctx);
}

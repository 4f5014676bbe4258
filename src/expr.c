#include "expr.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A recursive-descent parser that evaluates as it parses.  With sim == NULL it only checks.
 *   expr    -> and ('or' and)*
 *   and     -> not ('and' not)*
 *   not     -> 'not' not | cmp
 *   cmp     -> sum (('<'|'<='|'>'|'>='|'=='|'!=') sum ('within' sum)?)?
 *   sum     -> term (('+'|'-') term)*
 *   term    -> unary (('*'|'/') unary)*
 *   unary   -> '-' unary | primary
 *   primary -> NUMBER | NAME | FUNC '(' expr ')' | STAT '(' NAME ')' | '(' expr ')'          */

#define MAX_DEPTH 64

typedef struct P {
    const char *s;
    const Sim *sim;
    TmSample now;
    ExprResult *out;
    char *err;
    size_t errsz;
    int failed;
    int depth;
} P;

static void fail(P *p, const char *fmt, const char *what)
{
    if (!p->failed)
        snprintf(p->err, p->errsz, fmt, what);
    p->failed = 1;
}

static void skip_ws(P *p)
{
    while (*p->s == ' ' || *p->s == '\t')
        p->s++;
}

/* Reads a NAME into buf if one starts here. */
static int peek_name(P *p, char *buf, size_t bufsz)
{
    skip_ws(p);
    const char *q = p->s;
    if (!(isalpha((unsigned char)*q) || *q == '_'))
        return 0;
    size_t n = 0;
    while (isalnum((unsigned char)q[n]) || q[n] == '_')
        n++;
    size_t kept = n < bufsz ? n : bufsz - 1; /* a longer name is no name here: callers see n > kept */
    memcpy(buf, q, kept);
    buf[kept] = '\0';
    return (int)n;
}

static int accept_word(P *p, const char *w)
{
    char buf[32];
    int n = peek_name(p, buf, sizeof buf);
    if (n && strcmp(buf, w) == 0) {
        p->s += n;
        return 1;
    }
    return 0;
}

static int accept(P *p, const char *tok)
{
    skip_ws(p);
    size_t n = strlen(tok);
    if (strncmp(p->s, tok, n) == 0) {
        p->s += n;
        return 1;
    }
    return 0;
}

static void trace(P *p, const char *name, double v)
{
    if (!p->sim)
        return;
    size_t len = strlen(p->out->trace);
    if (strstr(p->out->trace, name) || len + 40 > sizeof p->out->trace)
        return;
    snprintf(p->out->trace + len, sizeof p->out->trace - len, "%s%s = %.6g", len ? ", " : "", name, v);
}

static double parse_expr(P *p);

static double lookup(P *p, const char *name)
{
    int col = telemetry_find(name);
    if (col >= 0) {
        double v = p->sim ? p->now.v[col] : 0.0;
        trace(p, name, v);
        return v;
    }
    if (strcmp(name, "pi") == 0)
        return M_PI;
    const RobotParam *rp = robot_param_find(name);
    if (rp) {
        double v = p->sim ? robot_get(&p->sim->robot, rp) : 0.0;
        trace(p, name, v);
        return v;
    }
    if (strcmp(name, "dt") == 0)
        return p->sim ? p->sim->cfg.dt : 0.0;
    fail(p, "unknown name '%s' in expression (telemetry columns, robot parameters, pi)", name);
    return 0.0;
}

static double stat_of(P *p, const char *fn, int col)
{
    if (!p->sim)
        return 0.0;
    const TmStats *st = &p->sim->stats;
    if (st->n == 0) {
        fail(p, "%s(): no statistics window: use 'stats start' first, then run", fn);
        return 0.0;
    }
    double v;
    if (strcmp(fn, "mean") == 0)
        v = st->mean[col];
    else if (strcmp(fn, "std") == 0)
        v = tm_stats_std(st, col);
    else if (strcmp(fn, "min") == 0)
        v = st->min[col];
    else if (strcmp(fn, "max") == 0)
        v = st->max[col];
    else if (strcmp(fn, "ptp") == 0)
        v = st->max[col] - st->min[col];
    else /* rms */
        v = sqrt(st->mean[col] * st->mean[col] + st->m2[col] / (double)st->n);
    char label[96];
    snprintf(label, sizeof label, "%.8s(%.60s)", fn, telemetry_columns[col].name);
    trace(p, label, v);
    return v;
}

static double parse_primary(P *p)
{
    skip_ws(p);
    if (p->failed)
        return 0.0;
    if (accept(p, "(")) {
        double v = parse_expr(p);
        if (!accept(p, ")"))
            fail(p, "%s", "missing ')' in expression");
        return v;
    }
    if (isdigit((unsigned char)*p->s) || *p->s == '.') {
        char *end;
        double v = strtod(p->s, &end);
        if (end == p->s) {
            fail(p, "%s", "bad number in expression");
            return 0.0;
        }
        p->s = end;
        return v;
    }
    char name[64];
    int n = peek_name(p, name, sizeof name);
    if (n >= (int)sizeof name) {
        fail(p, "a name of %s characters in expression: no name is that long", "over 63");
        return 0.0;
    }
    if (!n) {
        fail(p, *p->s ? "unexpected '%.8s' in expression" : "%sexpression ends too early", p->s);
        return 0.0;
    }
    p->s += n;
    static const char *const stats[] = {"mean", "std", "min", "max", "ptp", "rms", NULL};
    for (int i = 0; stats[i]; i++) {
        if (strcmp(name, stats[i]) == 0) {
            char col[64];
            int ncol;
            if (!accept(p, "(") || !(ncol = peek_name(p, col, sizeof col)) || ncol >= (int)sizeof col) {
                fail(p, "%s() takes a telemetry column name, as in mean(theta_dot)", name);
                return 0.0;
            }
            p->s += ncol;
            if (!accept(p, ")")) {
                fail(p, "%s", "missing ')' after the column name");
                return 0.0;
            }
            int c = telemetry_find(col);
            if (c < 0) {
                fail(p, "unknown telemetry column '%s'", col);
                return 0.0;
            }
            return stat_of(p, name, c);
        }
    }
    if (strcmp(name, "abs") == 0 || strcmp(name, "sqrt") == 0 || strcmp(name, "sin") == 0 ||
        strcmp(name, "cos") == 0 || strcmp(name, "deg") == 0) {
        if (!accept(p, "(")) {
            fail(p, "%s needs '(': abs(x)", name);
            return 0.0;
        }
        double v = parse_expr(p);
        if (!accept(p, ")"))
            fail(p, "%s", "missing ')' in expression");
        switch (name[0]) {
        case 'a': return fabs(v);
        case 's': return name[1] == 'q' ? sqrt(v) : sin(v);
        case 'c': return cos(v);
        default: return v * 180.0 / M_PI;
        }
    }
    return lookup(p, name);
}

static double parse_unary(P *p)
{
    if (++p->depth > MAX_DEPTH) {
        fail(p, "%s", "expression nested too deeply");
        return 0.0;
    }
    double v = accept(p, "-") ? -parse_unary(p) : parse_primary(p);
    p->depth--;
    return v;
}

static double parse_term(P *p)
{
    double v = parse_unary(p);
    for (;;) {
        if (accept(p, "*"))
            v *= parse_unary(p);
        else if (accept(p, "/"))
            v /= parse_unary(p);
        else
            return v;
    }
}

static double parse_sum(P *p)
{
    double v = parse_term(p);
    for (;;) {
        if (accept(p, "+"))
            v += parse_term(p);
        else if (accept(p, "-"))
            v -= parse_term(p);
        else
            return v;
    }
}

static double parse_cmp(P *p)
{
    double a = parse_sum(p);
    static const char *const ops[] = {"<=", ">=", "==", "!=", "<", ">", NULL};
    for (int i = 0; ops[i]; i++) {
        if (!accept(p, ops[i]))
            continue;
        double b = parse_sum(p);
        double tol = p->sim ? p->sim->cfg.expect_tol : 0.0;
        if (accept_word(p, "within"))
            tol = fabs(parse_sum(p));
        switch (i) {
        case 0: return a <= b;
        case 1: return a >= b;
        case 2: return fabs(a - b) <= tol;
        case 3: return fabs(a - b) > tol;
        case 4: return a < b;
        default: return a > b;
        }
    }
    return a;
}

static double parse_not(P *p)
{
    if (accept_word(p, "not")) {
        if (++p->depth > MAX_DEPTH) {
            fail(p, "%s", "expression nested too deeply");
            return 0.0;
        }
        double v = parse_not(p) == 0.0;
        p->depth--;
        return v;
    }
    return parse_cmp(p);
}

static double parse_and(P *p)
{
    double v = parse_not(p);
    while (accept_word(p, "and")) {
        double w = parse_not(p);
        v = (v != 0.0) && (w != 0.0);
    }
    return v;
}

static double parse_expr(P *p)
{
    if (++p->depth > MAX_DEPTH) {
        fail(p, "%s", "expression nested too deeply");
        return 0.0;
    }
    double v = parse_and(p);
    while (accept_word(p, "or")) {
        double w = parse_and(p);
        v = (v != 0.0) || (w != 0.0);
    }
    p->depth--;
    return v;
}

static int run(const char *text, const Sim *sim, ExprResult *out, char *err, size_t errsz)
{
    ExprResult scratch;
    if (!out)
        out = &scratch;
    memset(out, 0, sizeof *out);
    P p = {.s = text, .sim = sim, .out = out, .err = err, .errsz = errsz};
    if (sim)
        sim_sample(sim, &p.now);
    skip_ws(&p);
    if (!*p.s) {
        snprintf(err, errsz, "empty expression");
        return -1;
    }
    out->value = parse_expr(&p);
    skip_ws(&p);
    if (!p.failed && *p.s)
        fail(&p, "unexpected '%.12s' in expression", p.s);
    return p.failed ? -1 : 0;
}

int expr_eval(const char *text, const Sim *sim, ExprResult *out, char *err, size_t errsz)
{
    return run(text, sim, out, err, errsz);
}

int expr_check(const char *text, char *err, size_t errsz)
{
    return run(text, NULL, NULL, err, errsz);
}

#include "follow.h"

#include <stdio.h>
#include <string.h>

#include "expr.h"
#include "gaits.h"

void follow_init(Follow *w, FollowPrint print, void *user)
{
    memset(w, 0, sizeof *w);
    w->print = print;
    w->print_user = user;
}

static void trace_line(const Follow *w, const char *line)
{
    if (!w->print)
        return;
    char text[600];
    snprintf(text, sizeof text, "trace: %s", line);
    w->print(w->print_user, text);
}

int follow_add(Follow *w, const Sim *sim, const char *expr, char *err, size_t errsz)
{
    if (w->n == FOLLOW_MAX) {
        snprintf(err, errsz, "pause when: at most %d breakpoints ('pause when off' clears them)", FOLLOW_MAX);
        return -1;
    }
    if (strlen(expr) >= FOLLOW_EXPR_LEN) {
        snprintf(err, errsz, "pause when: the expression is longer than %d characters", FOLLOW_EXPR_LEN - 1);
        return -1;
    }
    ExprResult r;
    if (expr_eval(expr, sim, &r, err, errsz) != 0)
        return -1;
    snprintf(w->expr[w->n], FOLLOW_EXPR_LEN, "%s", expr);
    w->was[w->n] = r.value != 0.0;
    w->n++;
    return 0;
}

/* ---- gait state changes: read from the engines' status after each step ------------------------ */

typedef FollowGaitPoint GaitPoint;

static void gait_point(const Sim *sim, GaitPoint *p)
{
    GaitStatus st;
    gaits_status(sim, &st);
    GaitTurnStatus ts;
    gaits_turn_status(sim, &ts);
    *p = (GaitPoint){.def = st.def, .state = st.state, .mode = st.mode, .t_state = st.t_state,
                     .tname = ts.name, .tstep = ts.step_index, .tstep_name = ts.step, .why = st.why};
    p->step = st.def ? st.def->states[st.state].step : 0;
    p->t = sim->t;
    /* (a state re-entered shows as its time in it going back) */
}

/* The planar gait's state as the trace names it: "forward 3 (Step 3, mode a)". */
static void point_text(const GaitPoint *p, char *buf, size_t bufsz)
{
    const GaitDef *def = p->def;
    if (!def) {
        snprintf(buf, bufsz, "no gait");
        return;
    }
    char step[16] = "", mode[16] = "";
    if (p->step)
        snprintf(step, sizeof step, "Step %d", p->step);
    if (p->mode)
        snprintf(mode, sizeof mode, "%smode %c", p->step ? ", " : "", gait_mode_letters[p->mode - 1]);
    snprintf(buf, bufsz, "%s %d%s%s%s%s", def->name, p->state + 1, step[0] || mode[0] ? " (" : "", step, mode,
             step[0] || mode[0] ? ")" : "");
}

/* Did the gaits change state between a and b?  Writes the trace line. */
static bool gait_changed(const Sim *sim, const GaitPoint *a_seen, const GaitPoint *b, char *line, size_t linesz,
                         bool *turn_changed)
{
    /* after a reset (the time went back) nothing ran before */
    GaitPoint none = {.t = b->t};
    const GaitPoint *a = b->t < a_seen->t - 1e-12 ? &none : a_seen;
    bool planar = a->def != b->def || a->state != b->state || (b->def && b->t_state < a->t_state - 1e-12);
    bool turn = a->tname != b->tname || a->tstep != b->tstep;
    if (turn_changed)
        *turn_changed = turn;
    if (!planar && !turn)
        return false;
    /* the time the state was entered (the step before the one that saw it) */
    double t = planar && b->def ? sim->t - b->t_state : sim->t;
    size_t n = (size_t)snprintf(line, linesz, "t = %.3f s:", t);
    if (planar && n < linesz) {
        char from[96], to[96];
        point_text(a, from, sizeof from);
        point_text(b, to, sizeof to);
        n += (size_t)snprintf(line + n, linesz - n, " %s -> %s", from, to);
        const GaitDef *bd = b->def;
        if (bd && n < linesz)
            n += (size_t)snprintf(line + n, linesz - n, " \"%s\"", bd->states[b->state].name);
        if (b->why && b->why[0] && n < linesz)
            n += (size_t)snprintf(line + n, linesz - n, "; ended by: %s", b->why);
    }
    if (turn && n < linesz) {
        if (b->tname)
            n += (size_t)snprintf(line + n, linesz - n, "%s %s step %d -> %d \"%s\"", planar ? ";" : "", b->tname,
                                  a->tname == b->tname ? a->tstep + 1 : 0, b->tstep + 1,
                                  b->tstep_name ? b->tstep_name : "");
        else
            n += (size_t)snprintf(line + n, linesz - n, "%s %s ended", planar ? ";" : "", a->tname);
    }
    return true;
}

bool follow_active(const Follow *w)
{
    return w->n > 0 || w->gait_armed || w->trace;
}

/* Brings w->seen up to now; a change made by a command since the last step (a gait started) is
 * traced here.  Returns the point now. */
static void follow_sync(Follow *w, const Sim *sim, GaitPoint *now)
{
    gait_point(sim, now);
    char line[512];
    if (w->trace && gait_changed(sim, &w->seen, now, line, sizeof line, NULL))
        trace_line(w, line);
    w->seen = *now;
}

int follow_arm_gait(Follow *w, const Sim *sim, char *err, size_t errsz)
{
    GaitPoint p;
    follow_sync(w, sim, &p);
    if (!p.def && !p.tname) {
        snprintf(err, errsz, "step gait: no gait runs (start one: gait forward, W)");
        return -1;
    }
    w->gait_armed = true;
    w->armed_turn = p.tname != NULL;
    return 0;
}

FollowHit follow_after_step(Follow *w, const Sim *sim)
{
    if (!follow_active(w))
        return FOLLOW_NONE;
    FollowHit hit = FOLLOW_NONE;
    if (w->trace || w->gait_armed) {
        GaitPoint p;
        gait_point(sim, &p);
        char line[512];
        bool turn = false;
        if (gait_changed(sim, &w->seen, &p, line, sizeof line, &turn)) {
            if (w->trace)
                trace_line(w, line);
            /* a turning gait is the one that runs: the forward gait under it only serves it */
            if (w->gait_armed && (!w->armed_turn || turn)) { /* (the trace has printed it already) */
                w->gait_armed = false;
                snprintf(w->msg, sizeof w->msg, "step gait: %s", line);
                hit = FOLLOW_GAIT;
            }
        }
        w->seen = p;
    }
    for (int i = 0; i < w->n; i++) {
        ExprResult r;
        char why[256];
        if (expr_eval(w->expr[i], sim, &r, why, sizeof why) != 0)
            continue; /* checked when it was set; a name that vanished reads as not true */
        bool now = r.value != 0.0;
        if (now && !w->was[i] && hit != FOLLOW_BREAK) {
            snprintf(w->msg, sizeof w->msg, "pause when %s: true at t = %.6g s  [%s]", w->expr[i], sim->t,
                     r.trace);
            hit = FOLLOW_BREAK;
        }
        w->was[i] = now;
    }
    if (hit != FOLLOW_NONE)
        w->last = hit;
    return hit;
}

void follow_set_trace(Follow *w, const Sim *sim, bool on)
{
    if (on && !w->trace && !w->gait_armed)
        gait_point(sim, &w->seen);
    else if (!on && w->trace) {
        GaitPoint p;
        follow_sync(w, sim, &p);
    }
    w->trace = on;
}

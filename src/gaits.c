/* The gaits layer: see gaits.h. */
#include "gaits.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct Gaits {
    GaitRun *fwd;      ///< the forwarder core's engine (gait.c)
    GaitTurnRun *turn; ///< the turner core's (gait_turn.c)
} Gaits;

/* ---- the control hook ---------------------------------------------------------------------- */

static void gaits_before_step(Sim *sim, void *user)
{
    Gaits *g = user;
    gait_turn_tick(g->turn, g->fwd, sim); /* the turner core first, then the forwarder below */
    gait_tick(g->fwd, sim);
}

static void gaits_fill(const Sim *sim, const void *user, TmSample *s)
{
    const Gaits *g = user;
    GaitStatus st;
    gait_status(g->fwd, sim, &st);
    s->v[TM_GAIT] = st.index;
    s->v[TM_GAIT_STEP] = st.def ? st.state + 1 : 0;
    s->v[TM_MODE] = st.mode;
    GaitTurnStatus ts;
    gait_turn_status(g->turn, &ts);
    s->v[TM_TGAIT] = ts.index;
    s->v[TM_TGAIT_STEP] = ts.name ? ts.step_index + 1 : 0;
}

static void gaits_reset(Sim *sim, void *user)
{
    (void)sim;
    Gaits *g = user;
    gait_reset(g->fwd);
    gait_turn_reset(g->turn);
}

static void gaits_free(void *user)
{
    Gaits *g = user;
    if (!g)
        return;
    gait_run_free(g->fwd);
    gait_turn_free(g->turn);
    free(g);
}

/* The layer on sim, or NULL when it was never installed. */
static Gaits *gaits_of(const Sim *sim)
{
    return sim->control.before_step == gaits_before_step ? sim->control.user : NULL;
}

/* The layer, installed on sim at the first call.  NULL: out of memory. */
static Gaits *gaits_attach(Sim *sim)
{
    Gaits *g = gaits_of(sim);
    if (g)
        return g;
    g = calloc(1, sizeof *g);
    if (!g || !(g->fwd = gait_run_new()) || !(g->turn = gait_turn_new())) {
        gaits_free(g);
        return NULL;
    }
    SimControl c = {
        .before_step = gaits_before_step, .fill = gaits_fill, .reset = gaits_reset, .free = gaits_free, .user = g};
    sim_set_control(sim, &c);
    return g;
}

/* ---- commands ------------------------------------------------------------------------------ */

const char *gaits_name(int i)
{
    int n = gait_count();
    return i < 0 ? NULL : i < n ? gait_defs[i].name : gait_turn_name(i - n);
}

static int unknown(const char *name, char *err, size_t errsz)
{
    size_t n = (size_t)snprintf(err, errsz, "gait: unknown gait '%s' (gaits:", name);
    for (int i = 0; gaits_name(i) && n < errsz; i++)
        n += (size_t)snprintf(err + n, errsz - n, " %s", gaits_name(i));
    if (n < errsz)
        snprintf(err + n, errsz - n, ")");
    return -1;
}

int gaits_check_name(const char *name, char *err, size_t errsz)
{
    return gait_turn_is(name) || gait_find(name) ? 0 : unknown(name, err, errsz);
}

int gaits_run(Sim *sim, int argc, char **argv, char *err, size_t errsz)
{
    if (argc < 1)
        return unknown("", err, errsz);
    bool turning = gait_turn_is(argv[0]);
    if (gaits_check_name(argv[0], err, errsz) != 0)
        return -1;
    if (strcmp(argv[0], "stop") == 0 && argc != 1) {
        snprintf(err, errsz, "usage: gait stop");
        return -1;
    }
    bool fresh = !gaits_of(sim);
    Gaits *g = gaits_attach(sim);
    if (!g) {
        snprintf(err, errsz, "gait: out of memory");
        return -1;
    }
    int rc = turning ? gait_turn_start(g->turn, g->fwd, sim, argc, argv, err, errsz)
                     : gait_start_args(g->fwd, sim, argc, argv, err, errsz);
    if (rc != 0) {
        if (fresh) /* nothing changed: no controller either */
            sim_set_control(sim, NULL);
        return -1;
    }
    if (!turning)
        gait_turn_cancel(g->turn, sim); /* a planar gait or stop ends a turning gait */
    return 0;
}

int gaits_start(Sim *sim, const char *name, const GaitOptions *opt, char *err, size_t errsz)
{
    bool fresh = !gaits_of(sim);
    Gaits *g = gaits_attach(sim);
    if (!g) {
        snprintf(err, errsz, "gait: out of memory");
        return -1;
    }
    if (gait_start(g->fwd, sim, name, opt, err, errsz) != 0) {
        if (fresh)
            sim_set_control(sim, NULL);
        return -1;
    }
    gait_turn_cancel(g->turn, sim);
    return 0;
}

void gaits_cancel(Sim *sim)
{
    Gaits *g = gaits_of(sim);
    if (g) {
        gait_turn_release(g->turn, sim);
        gait_turn_cancel(g->turn, sim);
        gait_cancel(g->fwd);
    }
}

void gaits_end(Sim *sim, const char *why)
{
    Gaits *g = gaits_of(sim);
    if (g) {
        gait_turn_release(g->turn, sim);
        gait_turn_end(g->turn, sim, why);
        gait_end(g->fwd, why);
    }
}

void gaits_end_turning(Sim *sim, const char *why)
{
    Gaits *g = gaits_of(sim);
    if (g) {
        gait_turn_release(g->turn, sim);
        gait_turn_end(g->turn, sim, why);
    }
}

void gaits_describe(const Sim *sim, char *buf, size_t bufsz)
{
    const Gaits *g = gaits_of(sim);
    size_t n = 0;
    if (g && gait_turn_describe(g->turn, buf, bufsz)) {
        n = strlen(buf);
        if (n + 1 < bufsz)
            buf[n++] = '\n';
    }
    gait_describe(g ? g->fwd : NULL, sim, buf + n, bufsz - n);
}

int gaits_explain(const char *name, char *buf, size_t bufsz, char *err, size_t errsz)
{
    if (gait_turn_is(name))
        return gait_turn_explain(name, buf, bufsz, err, errsz);
    return gait_explain(name, buf, bufsz, err, errsz);
}

int gaits_set_speed(Sim *sim, double speed, char *err, size_t errsz)
{
    Gaits *g = gaits_of(sim);
    return gait_set_speed(g ? g->fwd : NULL, speed, err, errsz);
}

void gaits_status(const Sim *sim, GaitStatus *st)
{
    const Gaits *g = gaits_of(sim);
    gait_status(g ? g->fwd : NULL, sim, st);
}

void gaits_turn_status(const Sim *sim, GaitTurnStatus *st)
{
    const Gaits *g = gaits_of(sim);
    gait_turn_status(g ? g->turn : NULL, st);
}

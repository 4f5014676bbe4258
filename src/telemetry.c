#include "telemetry.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

const TmColumn telemetry_columns[TM_COUNT] = {
    [TM_T] = {"t", "s", "simulated time"},
    [TM_THETA] = {"theta", "rad", "shell rolling angle"},
    [TM_THETA_DOT] = {"theta_dot", "rad/s", "shell rolling rate"},
    [TM_GAMMA] = {"gamma", "rad", "core angle relative to the shell"},
    [TM_GAMMA_DOT] = {"gamma_dot", "rad/s", "core rate relative to the shell"},
    [TM_PHI] = {"phi", "rad", "core angle from the downward vertical (theta + gamma)"},
    [TM_PHI_DOT] = {"phi_dot", "rad/s", "core angular rate in the world"},
    [TM_TAU] = {"tau", "N m", "drive torque on the core"},
    [TM_X] = {"x", "m", "shell centre along the floor (R theta)"},
    [TM_Y] = {"y", "m", "shell centre height"},
    [TM_V] = {"v", "m/s", "shell centre speed along the floor"},
    [TM_XC] = {"xc", "m", "forwarder core centre, along the floor"},
    [TM_YC] = {"yc", "m", "forwarder core centre, height"},
    [TM_ENERGY] = {"energy", "J", "kinetic plus potential energy"},
    [TM_POWER] = {"power", "W", "drive power minus friction loss"},
};

int telemetry_find(const char *name)
{
    for (int i = 0; i < TM_COUNT; i++)
        if (strcmp(telemetry_columns[i].name, name) == 0)
            return i;
    return -1;
}

int tm_ring_init(TmRing *ring, size_t cap)
{
    ring->buf = calloc(cap, sizeof *ring->buf);
    ring->cap = ring->buf ? cap : 0;
    ring->head = ring->count = 0;
    return ring->buf ? 0 : -1;
}

void tm_ring_free(TmRing *ring)
{
    free(ring->buf);
    ring->buf = NULL;
    ring->cap = ring->head = ring->count = 0;
}

void tm_ring_clear(TmRing *ring)
{
    ring->head = ring->count = 0;
}

void tm_ring_push(TmRing *ring, const TmSample *s)
{
    if (!ring->cap)
        return;
    ring->buf[ring->head] = *s;
    ring->head = (ring->head + 1) % ring->cap;
    if (ring->count < ring->cap)
        ring->count++;
}

const TmSample *tm_ring_get(const TmRing *ring, size_t i)
{
    if (i >= ring->count)
        return NULL;
    return &ring->buf[(ring->head + ring->cap - ring->count + i) % ring->cap];
}

void tm_stats_reset(TmStats *st)
{
    memset(st, 0, sizeof *st);
}

void tm_stats_add(TmStats *st, const TmSample *s)
{
    st->n++;
    double inv_n = 1.0 / (double)st->n;
    for (int i = 0; i < TM_COUNT; i++) {
        double x = s->v[i];
        double d = x - st->mean[i];
        st->mean[i] += d * inv_n;
        st->m2[i] += d * (x - st->mean[i]);
        if (st->n == 1 || x < st->min[i])
            st->min[i] = x;
        if (st->n == 1 || x > st->max[i])
            st->max[i] = x;
    }
}

double tm_stats_std(const TmStats *st, int col)
{
    return st->n > 1 ? sqrt(st->m2[col] / (double)(st->n - 1)) : 0.0;
}

int tm_log_open(TmLog *log, const char *path, long every_steps, char *err, size_t errsz)
{
    FILE *fp = fopen(path, "w");
    if (!fp) {
        snprintf(err, errsz, "cannot write '%s': %s", path, strerror(errno));
        return -1;
    }
    log->fp = fp;
    snprintf(log->path, sizeof log->path, "%s", path);
    log->every_steps = every_steps < 1 ? 1 : every_steps;
    log->rows = 0;
    for (int i = 0; i < TM_COUNT; i++)
        fprintf(fp, "%s%s", i ? "," : "", telemetry_columns[i].name);
    fputc('\n', fp);
    return 0;
}

void tm_log_row(TmLog *log, const TmSample *s)
{
    if (!log->fp)
        return;
    /* %.10g keeps CSV compact and byte-for-byte repeatable for the same run. */
    for (int i = 0; i < TM_COUNT; i++)
        fprintf(log->fp, i ? ",%.10g" : "%.10g", s->v[i]);
    fputc('\n', log->fp);
    log->rows++;
}

int tm_log_flush(TmLog *log)
{
    return log->fp ? fflush(log->fp) : 0;
}

int tm_log_close(TmLog *log)
{
    if (!log->fp)
        return 0;
    int bad = ferror(log->fp);
    bad |= fclose(log->fp);
    log->fp = NULL;
    return bad ? -1 : 0;
}

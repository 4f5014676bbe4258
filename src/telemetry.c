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

static const double pow10_table[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10,
                                     1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

static double pow10i(int e)
{
    if (e >= 0 && e <= 22)
        return pow10_table[e];
    if (e < 0 && e >= -22)
        return 1.0 / pow10_table[-e];
    return pow(10.0, e);
}

/* Writes v with 10 significant digits in the shape of printf's %.10g (fixed for exponents -4..9,
 * scientific otherwise, trailing zeros dropped), about ten times faster than printf: a 2000 s
 * run logged every 10 ms writes three million numbers.  The last digit can differ from printf's
 * correctly rounded one (the value is within 1e-10 relative), and is the same on every run. */
int tm_format_double(char *buf, double v)
{
    char *p = buf;
    if (v != v)
        return sprintf(buf, "nan");
    if (v < 0) {
        *p++ = '-';
        v = -v;
    }
    if (v == 0.0) {
        *p++ = '0';
        *p = '\0';
        return (int)(p - buf);
    }
    if (v > 1.7e308)
        return (int)(p - buf) + sprintf(p, "inf");
    int e = (int)floor(log10(v));
    if (e < -280 || e > 280) /* the scaling below would overflow: rare, let printf do it */
        return (int)(p - buf) + sprintf(p, "%.10g", v);
    double scaled = e - 9 >= 0 ? v / pow10i(e - 9) : v * pow10i(9 - e);
    unsigned long long m = (unsigned long long)llround(scaled);
    if (m >= 10000000000ULL) { /* rounding carried into an 11th digit */
        m = (m + 5) / 10;
        e++;
    } else if (m < 1000000000ULL) { /* log10 rounded up */
        m = (unsigned long long)llround(v * pow10i(10 - e));
        e--;
    }
    char digits[11];
    for (int i = 9; i >= 0; i--) {
        digits[i] = (char)('0' + m % 10);
        m /= 10;
    }
    int nd = 10;
    while (nd > 1 && digits[nd - 1] == '0')
        nd--;
    if (e >= -4 && e < 10) {
        if (e < 0) {
            *p++ = '0';
            *p++ = '.';
            for (int i = -1; i > e; i--)
                *p++ = '0';
            memcpy(p, digits, (size_t)nd);
            p += nd;
        } else {
            for (int i = 0; i <= e; i++)
                *p++ = i < nd ? digits[i] : '0';
            if (nd > e + 1) {
                *p++ = '.';
                memcpy(p, digits + e + 1, (size_t)(nd - e - 1));
                p += nd - e - 1;
            }
        }
    } else {
        *p++ = digits[0];
        if (nd > 1) {
            *p++ = '.';
            memcpy(p, digits + 1, (size_t)(nd - 1));
            p += nd - 1;
        }
        p += sprintf(p, "e%c%02d", e < 0 ? '-' : '+', e < 0 ? -e : e);
    }
    *p = '\0';
    return (int)(p - buf);
}

void tm_log_row(TmLog *log, const TmSample *s)
{
    if (!log->fp)
        return;
    char line[TM_COUNT * 24 + 2];
    size_t n = 0;
    for (int i = 0; i < TM_COUNT; i++) {
        if (i)
            line[n++] = ',';
        n += (size_t)tm_format_double(line + n, s->v[i]);
    }
    line[n++] = '\n';
    fwrite(line, 1, n, log->fp);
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

#include "telemetry.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "outfile.h"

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
    [TM_XF] = {"X", "m", "shell centre on the floor (3D turning model)"},
    [TM_YF] = {"Y", "m", "shell centre on the floor, to the left of the start (3D turning model)"},
    [TM_HEADING] = {"heading", "rad", "heading, counter-clockwise from +X, unwrapped"},
    [TM_LEAN] = {"lean", "rad", "elevation of the axle's left end (negative: leaning left)"},
    [TM_YAW_RATE] = {"yaw_rate", "rad/s", "heading rate"},
    [TM_HT_S] = {"ht_s", "m", "turner core path coordinate (0 front, + towards the left axle end)"},
    [TM_HT_X] = {"ht_x", "m", "turner core in the shell frame, forward"},
    [TM_HT_Y] = {"ht_y", "m", "turner core in the shell frame, along the axle (left)"},
    [TM_HT_Z] = {"ht_z", "m", "turner core in the shell frame, up"},
    [TM_OMEGA_3D] = {"omega_3d", "rad/s", "3D model's rolling rate about the axle"},
    [TM_CORE_SX] = {"core_sx", "m", "core centre in the shell frame, x (tube model)"},
    [TM_CORE_SY] = {"core_sy", "m", "core centre in the shell frame, y (tube model)"},
    [TM_CORE_EDGE] = {"core_edge", "", "tube of the core: 1-4 arcs A1-A4, 5-8 half-spokes H1-H4"},
    [TM_CORE_S] = {"core_s", "m", "core path coordinate along its tube"},
    [TM_CORE_DEV] = {"core_dev", "m", "core centre's distance from its tube's centre line"},
    [TM_G1] = {"g1", "", "gate G1 function: 1 I, 2 II, 3 III"},
    [TM_G2] = {"g2", "", "gate G2 function"},
    [TM_G3] = {"g3", "", "gate G3 function"},
    [TM_G4] = {"g4", "", "gate G4 function"},
    [TM_GPEND] = {"gpend", "", "gates still waiting for the core to clear before closing (bit i-1: Gi)"},
    [TM_P1M] = {"p1m", "", "port P1 mode: 0 O, 1 S, 2 I, 3 T"},
    [TM_P2M] = {"p2m", "", "port P2 mode"},
    [TM_P3M] = {"p3m", "", "port P3 mode"},
    [TM_P4M] = {"p4m", "", "port P4 mode"},
    [TM_P1] = {"p1", "Pa", "port P1 gauge pressure"},
    [TM_P2] = {"p2", "Pa", "port P2 gauge pressure"},
    [TM_P3] = {"p3", "Pa", "port P3 gauge pressure"},
    [TM_P4] = {"p4", "Pa", "port P4 gauge pressure"},
    [TM_PTANK] = {"ptank", "Pa", "air tank gauge pressure"},
    [TM_F_AIR] = {"f_air", "N", "air force on the core along its tube (towards growing core_s)"},
    [TM_S_J1] = {"s_j1", "", "circular sensor at J1"},
    [TM_S_J2] = {"s_j2", "", "circular sensor at J2"},
    [TM_S_J3] = {"s_j3", "", "circular sensor at J3"},
    [TM_S_J4] = {"s_j4", "", "circular sensor at J4"},
    [TM_S_P1] = {"s_p1", "", "circular sensor at P1"},
    [TM_S_P2] = {"s_p2", "", "circular sensor at P2"},
    [TM_S_P3] = {"s_p3", "", "circular sensor at P3"},
    [TM_S_P4] = {"s_p4", "", "circular sensor at P4"},
    [TM_IMU_ATT] = {"imu_att", "rad", "IMU attitude (rolling angle)"},
    [TM_IMU_RATE] = {"imu_rate", "rad/s", "IMU angular rate"},
    [TM_IMU_AX] = {"imu_ax", "m/s^2", "IMU specific force, shell frame x"},
    [TM_IMU_AY] = {"imu_ay", "m/s^2", "IMU specific force, shell frame y"},
    [TM_GRAV_X] = {"grav_x", "", "gravity sensor: direction of gravity in the shell frame, x"},
    [TM_GRAV_Y] = {"grav_y", "", "gravity sensor: direction of gravity in the shell frame, y"},
    [TM_CONTACT] = {"contact", "", "1 while the shell touches the floor"},
    [TM_FN] = {"fn", "N", "normal force of the floor on the shell (analytic: what it needs; < 0: a pull)"},
    [TM_VY] = {"vy", "m/s", "shell centre vertical velocity"},
    [TM_PY] = {"py", "kg m/s", "shell's translational momentum along the vertical (Ms vy)"},
    [TM_GAIT] = {"gait", "", "running gait: 1-based index (gait explain), 0 none"},
    [TM_GAIT_STEP] = {"gait_step", "", "the gait's state, 1-based (gait explain lists them), 0 none"},
    [TM_MODE] = {"mode", "", "Table 2.2 row of the gait's state: 1..5 for a..e, 0 none"},
    [TM_TGAIT] = {"tgait", "", "running turning gait: 1-based (turn-left turn-right heading angular slide-left "
                               "slide-right), 0 none"},
    [TM_TGAIT_STEP] = {"tgait_step", "", "the turning gait's step, 1-based (gait explain lists them), 0 none"},
    [TM_DRILL] = {"drill", "N m", "drilling friction torque of the floor on the shell, about the vertical"},
    [TM_FT] = {"ft", "N", "friction force of the floor on the shell, along +x (analytic: what rolling needs)"},
    [TM_WORK] = {"work", "J", "energy put in by the drive torque and the air since the last reset"},
    [TM_DISSIPATED] = {"dissipated", "J", "energy the modelled frictions took since the last reset"},
    [TM_SHADOW] = {"shadow", "", "shadow model beside this one: 0 off, 1 analytic, 2 arm"},
    [TM_THETA_REF] = {"theta_ref", "rad", "the shadow model's theta"},
    [TM_THETA_DOT_REF] = {"theta_dot_ref", "rad/s", "the shadow model's theta_dot"},
    [TM_GAMMA_REF] = {"gamma_ref", "rad", "the shadow model's gamma"},
    [TM_X_REF] = {"x_ref", "m", "the shadow model's shell centre along the floor"},
    [TM_Y_REF] = {"y_ref", "m", "the shadow model's shell centre height"},
    [TM_TAU_REF] = {"tau_ref", "N m", "torque on the shadow's core (the drive, or what the tube model's core angle needs)"},
    [TM_THETA_GAP] = {"theta_gap", "rad", "theta - theta_ref"},
    [TM_THETA_DOT_GAP] = {"theta_dot_gap", "rad/s", "theta_dot - theta_dot_ref"},
    [TM_X_GAP] = {"x_gap", "m", "x - x_ref"},
};

int telemetry_find(const char *name)
{
    for (int i = 0; i < TM_COUNT; i++)
        if (strcmp(telemetry_columns[i].name, name) == 0)
            return i;
    return -1;
}

/* A ring of some 9 MB is written once round before it wraps, and in 4 kB pages that first round
 * costs two thousand page faults: some 25 ms of a 0.3 s headless run (bench_core) on the benchmark
 * machine.  Linux backs a 2 MB-aligned block it is advised of with 2 MB pages: five faults.  The
 * samples need no zeroing: only those pushed are ever read. */
static void *ring_alloc(size_t bytes)
{
#ifdef MADV_HUGEPAGE
    const size_t huge = (size_t)2 << 20;
    if (bytes >= huge) {
        void *p = aligned_alloc(huge, (bytes + huge - 1) / huge * huge);
        if (p)
            madvise(p, bytes, MADV_HUGEPAGE); /* only advice: 4 kB pages are still correct */
        return p;
    }
#endif
    return malloc(bytes);
}

int tm_ring_init(TmRing *ring, size_t cap)
{
    ring->buf = cap <= SIZE_MAX / sizeof *ring->buf ? ring_alloc(cap * sizeof *ring->buf) : NULL;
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

TmSample *tm_ring_claim(TmRing *ring)
{
    if (!ring->cap)
        return NULL;
    TmSample *slot = &ring->buf[ring->head];
    ring->head = (ring->head + 1) % ring->cap;
    if (ring->count < ring->cap)
        ring->count++;
    return slot;
}

void tm_ring_push(TmRing *ring, const TmSample *s)
{
    TmSample *slot = tm_ring_claim(ring);
    if (slot)
        *slot = *s;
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

/* A CSV this program wrote starts with a header of column names (all of them, or those chosen). */
bool tm_log_is_csv(const char *head, size_t n)
{
    const char *nl = memchr(head, '\n', n);
    if (!nl || nl == head)
        return false;
    const char *p = head;
    while (p < nl) {
        const char *e = memchr(p, ',', (size_t)(nl - p));
        if (!e)
            e = nl;
        char name[64];
        size_t len = (size_t)(e - p);
        if (len == 0 || len >= sizeof name)
            return false;
        memcpy(name, p, len);
        name[len] = '\0';
        if (telemetry_find(name) < 0)
            return false;
        p = e + 1;
    }
    return true;
}

int tm_log_parse_columns(TmLogFormat *f, const char *list, char *err, size_t errsz)
{
    TmLogFormat next = *f;
    next.ncols = 0;
    bool seen[TM_COUNT] = {false};
    for (const char *p = list;; p++) {
        const char *e = strchr(p, ',');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        char name[64];
        if (len == 0 || len >= sizeof name) {
            snprintf(err, errsz, "log ... columns: '%s' is not a list of column names NAME,NAME,...", list);
            return -1;
        }
        memcpy(name, p, len);
        name[len] = '\0';
        int c = telemetry_find(name);
        if (c < 0) {
            snprintf(err, errsz, "log ... columns: unknown telemetry column '%s' ('columns' lists them)", name);
            return -1;
        }
        if (seen[c]) {
            snprintf(err, errsz, "log ... columns: '%s' is named twice", name);
            return -1;
        }
        seen[c] = true;
        next.cols[next.ncols++] = (short)c;
        if (!e)
            break;
        p = e;
    }
    *f = next;
    return 0;
}

/* The format a log writes with: every column when none are chosen. */
static void log_set_format(TmLog *log, const TmLogFormat *format)
{
    log->format = format ? *format : (TmLogFormat){0};
    if (log->format.ncols <= 0 || log->format.ncols > TM_COUNT) {
        log->format.ncols = TM_COUNT;
        for (int i = 0; i < TM_COUNT; i++)
            log->format.cols[i] = (short)i;
    }
}

static const OutfileKind log_kind = {"log", "telemetry CSV", tm_log_is_csv};

int tm_log_open(TmLog *log, const char *path, double every_s, const TmLogFormat *format, bool force, char *err,
                size_t errsz)
{
    /* Rows are formatted straight into our own buffer and written TM_LOG_BUF bytes at a time with
     * write(2): nothing is copied twice (a 2000 s run logged every 10 ms writes 58 MB), and a
     * short write is seen where it happened, so the file can be cut back to a whole row. */
    char *buf = malloc(TM_LOG_BUF);
    if (!buf) {
        snprintf(err, errsz, "log: out of memory for the log buffer of '%s'", path);
        return -1;
    }
    int fd = outfile_open(path, &log_kind, force, err, errsz);
    if (fd < 0) {
        free(buf);
        return -1;
    }
    *log = (TmLog){.open = true, .fd = fd, .buf = buf, .every_s = every_s > 0.0 ? every_s : 0.0,
                   .warn_at = TM_LOG_WARN_BYTES};
    snprintf(log->path, sizeof log->path, "%s", path);
    log_set_format(log, format);
    for (int k = 0; k < log->format.ncols; k++) {
        const char *name = telemetry_columns[log->format.cols[k]].name;
        size_t n = strlen(name);
        if (k)
            log->buf[log->len++] = ',';
        memcpy(log->buf + log->len, name, n);
        log->len += n;
    }
    log->buf[log->len++] = '\n';
    return 0;
}

/* The buffer's bytes go to the file.  When a write fails part way (ENOSPC, EFBIG past the file
 * size limit), the file is cut back to the last whole row it received and the log takes no more:
 * a reader never sees half a row.  The buffer only ever holds whole rows. */
static void log_write_out(TmLog *log)
{
    size_t off = 0;
    while (off < log->len && !log->error) {
        ssize_t n = write(log->fd, log->buf + off, log->len - off);
        if (n > 0)
            off += (size_t)n;
        else if (n < 0 && errno == EINTR)
            continue;
        else
            log->error = n < 0 ? errno : EIO;
    }
    if (log->error) {
        size_t whole = off;
        while (whole > 0 && log->buf[whole - 1] != '\n')
            whole--;
        if (whole < off)
            (void)!ftruncate(log->fd, (off_t)(log->bytes + (long long)whole)); /* a pipe cannot be cut */
        off = whole;
    }
    log->bytes += (long long)off;
    log->len = 0;
}

void tm_log_row(TmLog *log, const TmSample *s)
{
    if (!log->open || log->error)
        return;
    if (TM_LOG_BUF - log->len < TM_LOG_ROW_MAX)
        log_write_out(log);
    char *p = log->buf + log->len;
    const TmLogFormat *f = &log->format;
    for (int k = 0; k < f->ncols; k++) {
        double v = s->v[f->cols[k]];
        /* most columns of most models are zero: spare them the formatter's call (not -0) */
        if (v == 0.0 && !signbit(v))
            *p++ = '0';
        else
            p += numfmt_double(p, v, f->digits);
        *p++ = ',';
    }
    p[-1] = '\n';
    log->len = (size_t)(p - log->buf);
    log->rows++;
}

int tm_log_close(TmLog *log)
{
    if (!log->open)
        return 0;
    log_write_out(log);
    if (close(log->fd) != 0 && !log->error)
        log->error = errno;
    free(log->buf);
    log->buf = NULL;
    log->open = false;
    return log->error ? -1 : 0;
}

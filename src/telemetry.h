/* Telemetry: the named columns every model fills, a bounded ring buffer of samples for the
 * dashboard's plots, running statistics for `expect mean(...)`, and the CSV writer behind `log`. */
#ifndef RR_TELEMETRY_H
#define RR_TELEMETRY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

/// Column indices.  Add new columns before TM_COUNT and a row to telemetry_columns[] in the same
/// order; never rename one (CSV headers are a contract, SPEC 5).
typedef enum TmCol {
    TM_T,         ///< simulated time, s
    TM_THETA,     ///< shell rolling angle, rad
    TM_THETA_DOT, ///< shell rolling rate, rad/s
    TM_GAMMA,     ///< core angle relative to the shell, rad
    TM_GAMMA_DOT, ///< core rate relative to the shell, rad/s
    TM_PHI,       ///< core angle from the downward vertical, theta + gamma, rad
    TM_PHI_DOT,   ///< rad/s
    TM_TAU,       ///< drive torque on the core, N m
    TM_X,         ///< shell centre along the floor, R theta, m
    TM_Y,         ///< shell centre height, m
    TM_V,         ///< shell centre speed along the floor, m/s
    TM_XC,        ///< forwarder core centre in the plane (world), m
    TM_YC,        ///< m
    TM_ENERGY,    ///< kinetic + potential energy, J
    TM_POWER,     ///< tau gamma_dot - zeta (theta_dot^2 + gamma_dot^2), W
    TM_COUNT
} TmCol;

typedef struct TmColumn {
    const char *name;
    const char *unit;
    const char *help;
} TmColumn;

extern const TmColumn telemetry_columns[TM_COUNT];

/// Column index of NAME, or -1.
int telemetry_find(const char *name);

typedef struct TmSample {
    double v[TM_COUNT];
} TmSample;

/// Bounded ring buffer: the newest `cap` samples.
typedef struct TmRing {
    TmSample *buf;
    size_t cap;   ///< capacity in samples
    size_t head;  ///< index of the next write
    size_t count; ///< samples held, <= cap
} TmRing;

int tm_ring_init(TmRing *ring, size_t cap);
void tm_ring_free(TmRing *ring);
void tm_ring_clear(TmRing *ring);
void tm_ring_push(TmRing *ring, const TmSample *s);
/// The i-th oldest sample held (0 = oldest), or NULL.
const TmSample *tm_ring_get(const TmRing *ring, size_t i);

/// Running statistics per column over a window of samples (Welford).
typedef struct TmStats {
    long n;
    double mean[TM_COUNT], m2[TM_COUNT], min[TM_COUNT], max[TM_COUNT];
} TmStats;

void tm_stats_reset(TmStats *st);
void tm_stats_add(TmStats *st, const TmSample *s);
double tm_stats_std(const TmStats *st, int col);

/// CSV writer: a header line of column names, then one row per sample.
typedef struct TmLog {
    FILE *fp;
    char path[512];
    long every_steps; ///< a row every so many physics steps (>= 1)
    long rows;        ///< rows written
} TmLog;

/// Opens PATH for writing (truncates) and writes the header.  Returns 0 or -1 with a message.
int tm_log_open(TmLog *log, const char *path, long every_steps, char *err, size_t errsz);
void tm_log_row(TmLog *log, const TmSample *s);
/// Formats v like %.10g into buf (at least 24 bytes); returns the length.
int tm_format_double(char *buf, double v);
/// Flushes and closes; safe to call when not open.  Returns -1 if a write failed.
int tm_log_close(TmLog *log);
int tm_log_flush(TmLog *log);

#endif

/* Telemetry: the named columns every model fills, a bounded ring buffer of samples for the
 * dashboard's plots, running statistics for `expect mean(...)`, and the CSV writer behind `log`. */
#ifndef RR_TELEMETRY_H
#define RR_TELEMETRY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "numfmt.h"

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
    /* the 3D turning model (turning.h); with `set turning off` they follow the planar model */
    TM_XF,        ///< "X": shell centre on the floor, m
    TM_YF,        ///< "Y": m
    TM_HEADING,   ///< heading (the axle's normal in the floor plane), unwrapped, rad
    TM_LEAN,      ///< elevation of the axle's left end, rad (< 0: leaning left)
    TM_YAW_RATE,  ///< d heading / dt, rad/s
    TM_HT_S,      ///< turner core path coordinate on the HT, m
    TM_HT_X,      ///< turner core in the shell frame: forward, m
    TM_HT_Y,      ///< along the axle (left), m
    TM_HT_Z,      ///< up, m
    TM_OMEGA_3D,  ///< the 3D model's rolling rate about the axle (beside theta_dot), rad/s
    /* the Box2D tube model (tubes.h, docs/geometry.md); 0 in models without a tube network */
    TM_CORE_SX,   ///< core centre in the shell frame, x (right when theta = 0), m
    TM_CORE_SY,   ///< core centre in the shell frame, y (up when theta = 0), m
    TM_CORE_EDGE, ///< tube the core is in: 1..4 arcs A1..A4, 5..8 half-spokes H1..H4
    TM_CORE_S,    ///< core path coordinate along that tube, m
    TM_CORE_DEV,  ///< core centre's distance from that tube's centre line, m
    TM_G1,        ///< gate G1 function: 1 I, 2 II, 3 III
    TM_G2,
    TM_G3,
    TM_G4,
    TM_GPEND,     ///< gates whose closing waits for the core to leave the edge: bit i-1 for Gi
    TM_P1M,       ///< port P1 mode: 0 O, 1 S, 2 I, 3 T
    TM_P2M,
    TM_P3M,
    TM_P4M,
    TM_P1,        ///< port P1 gauge pressure, Pa
    TM_P2,
    TM_P3,
    TM_P4,
    TM_PTANK,     ///< tank gauge pressure, Pa
    TM_F_AIR,     ///< air force on the core along its tube (towards growing core_s), N
    TM_S_J1,      ///< circular sensor at J1: 1 while the core passes
    TM_S_J2,
    TM_S_J3,
    TM_S_J4,
    TM_S_P1,      ///< circular sensor at P1
    TM_S_P2,
    TM_S_P3,
    TM_S_P4,
    TM_IMU_ATT,   ///< IMU attitude (rolling angle, thesis sense), rad
    TM_IMU_RATE,  ///< IMU angular rate, rad/s
    TM_IMU_AX,    ///< IMU specific force in the shell frame, x, m/s^2
    TM_IMU_AY,    ///< IMU specific force in the shell frame, y, m/s^2
    TM_GRAV_X,    ///< gravity sensor: unit vector of gravity in the shell frame, x
    TM_GRAV_Y,    ///< y
    TM_CONTACT,   ///< 1 while the shell touches the floor
    TM_FN,        ///< normal force of the floor on the shell, N
    TM_VY,        ///< shell centre vertical velocity, m/s
    TM_PY,        ///< shell's translational momentum along the vertical, Ms vy, kg m/s
    /* the gait engine (gait.h, docs/gaits.md) */
    TM_GAIT,      ///< running gait: 1-based index into gait_defs, 0 none
    TM_GAIT_STEP, ///< its state: 1-based index into the gait's states, 0 none
    TM_MODE,      ///< Table 2.2 row of that state: 1..5 for a..e, 0 none
    TM_TGAIT,      ///< running turning gait (gait_turn.h): 1-based, 0 none
    TM_TGAIT_STEP, ///< its step, 1-based, 0 none
    TM_DRILL,      ///< the contact's drilling friction torque on the shell (3D model), N m
    TM_FT,         ///< friction force of the floor on the shell, along +x, N (beside TM_FN)
    TM_WORK,       ///< energy put in by the drive torque and the air since the last reset, J
    TM_DISSIPATED, ///< energy taken by the modelled frictions since the last reset, J
    /* the shadow model (shadow.h, `shadow analytic|arm|off`); 0 while off */
    TM_SHADOW,        ///< shadow model: 0 off, 1 analytic, 2 arm
    TM_THETA_REF,     ///< the shadow's theta, rad
    TM_THETA_DOT_REF, ///< the shadow's theta_dot, rad/s
    TM_GAMMA_REF,     ///< the shadow's gamma, rad
    TM_X_REF,         ///< the shadow's shell centre along the floor, m
    TM_Y_REF,         ///< the shadow's shell centre height, m
    TM_TAU_REF,       ///< torque on the shadow's core (the drive, or what the prescribed angle needs), N m
    TM_THETA_GAP,     ///< theta - theta_ref, rad
    TM_THETA_DOT_GAP, ///< theta_dot - theta_dot_ref, rad/s
    TM_X_GAP,         ///< x - x_ref, m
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
/// Pushes a slot for the caller to fill at once (no copy of a sample built elsewhere), or NULL when
/// the ring has no room at all.  It becomes the newest sample, overwriting the oldest when full.
TmSample *tm_ring_claim(TmRing *ring);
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

/// What a log writes: which columns, in which order, and how many digits (`log FILE columns
/// NAME,... digits N`).
typedef struct TmLogFormat {
    int ncols;              ///< columns written; 0: every column, in the table's order
    short cols[TM_COUNT];   ///< their indices, the first ncols used
    int digits;             ///< 0: the shortest text that reads back to the same double; 1..17 digits
} TmLogFormat;

/// Parses "NAME,NAME,..." (telemetry column names, each at most once) into f's columns.  Returns
/// 0, or -1 with a message naming the column.
int tm_log_parse_columns(TmLogFormat *f, const char *list, char *err, size_t errsz);

/// CSV writer: a header line of column names, then one row per sample.  Rows reach the file
/// whole: a write that fails part way (disk full, the file size limit) is cut back to the last
/// whole row, and no row is written after it.
typedef struct TmLog {
    bool open;        ///< a file is open (fd valid)
    int fd;
    char path[512];
    double every_s;   ///< simulated seconds between rows (0: every step); sim.c says which steps
    long rows;        ///< rows formatted (written, unless error)
    long long bytes;  ///< bytes in the file: the header and whole rows
    int error;        ///< errno of the first failed write, 0 none
    long long warn_at; ///< size at which a `run` growing the log past it is warned of, bytes
    char *buf;        ///< rows not yet written to the file (TM_LOG_BUF bytes)
    size_t len;       ///< bytes held in buf
    TmLogFormat format; ///< the columns written (ncols of them, never 0 while open) and the digits
} TmLog;

#define TM_LOG_BUF (1 << 16)               ///< bytes of rows held before a write
#define TM_LOG_ROW_MAX (TM_COUNT * NUMFMT_MAX + 2) ///< room a row needs: numfmt_double's bytes a number
#define TM_LOG_WARN_BYTES (1LL << 30)      ///< a `run` that would grow a log past this is warned of

/// Opens PATH for writing and writes the header.  PATH is replaced only under outfile.h's rules
/// (no symbolic link, an existing file only when empty or a telemetry CSV) unless `force`.
/// `format` NULL: every column, shortest round trip.  Returns 0 or -1 with a message.
int tm_log_open(TmLog *log, const char *path, double every_s, const TmLogFormat *format, bool force, char *err,
                size_t errsz);
void tm_log_row(TmLog *log, const TmSample *s);
/// Flushes and closes; safe to call when not open.  Returns -1 if a write failed (log->error says
/// why; it stays set until the next open).
int tm_log_close(TmLog *log);
/// True when HEAD (the start of a file) begins with a line of telemetry column names: a CSV `log` wrote.
bool tm_log_is_csv(const char *head, size_t n);

#endif

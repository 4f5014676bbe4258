/* Warnings the physics raises while it runs: a model that leaves the assumptions it rests on says
 * so, once per run, and goes on (the watchdog, which stops a run, is separate).  The core never
 * prints: it queues the text here, and each front end drains the queue (headless: stderr as
 * `FILE:LINE: warning: TEXT`, the dashboard: its message area). */
#ifndef RR_WARN_H
#define RR_WARN_H

#include <stdbool.h>
#include <stddef.h>

/// The once-per-run warnings, one bit each.
typedef enum WarnId {
    WARN_FLOOR_PULL = 1u << 0, ///< the analytic model needs the floor to pull the ball down (fn < 0)
    WARN_FLOOR_SLIP = 1u << 1, ///< it needs more friction than mu_floor fn (|ft| > mu_floor fn)
    WARN_JUMP_WEAK = 1u << 2,  ///< `gait jump`: the throw did not lift the shell (the push is too weak)
    /// two-way coupling of a Box2D model: its rolling rate left the 3D model's (it did what the 3D
    /// model cannot: the tube model's ball fell off the outer wall, the shell left the floor)
    WARN_COUPLING_APART = 1u << 3,
} WarnId;

#define WARN_QUEUE 8     ///< texts held until drained; more are counted, not kept
#define WARN_TEXT 240    ///< bytes of one text

typedef struct WarnQueue {
    char text[WARN_QUEUE][WARN_TEXT];
    int head, count;     ///< oldest queued, texts queued
    long dropped;        ///< raised while the queue was full
    unsigned raised;     ///< WarnId bits raised since warn_reset
} WarnQueue;

/// Forgets what was raised (a new run: `reset`); keeps texts not yet drained.
void warn_reset(WarnQueue *w);
/// Queues a warning unless `id` was raised since warn_reset.  Returns true if queued.
bool warn_once(WarnQueue *w, WarnId id, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/// True while id was raised since warn_reset.
bool warn_raised(const WarnQueue *w, WarnId id);
/// Takes the oldest queued text into buf.  Returns 1, or 0 when the queue is empty.
int warn_take(WarnQueue *w, char *buf, size_t bufsz);

#endif

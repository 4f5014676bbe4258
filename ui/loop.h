/* The dashboard's real-time loop: physics at a fixed step accumulated from wall-clock time times
 * a time scale, input without blocking, drawing at a steady frame rate. */
#ifndef RR_LOOP_H
#define RR_LOOP_H

/// Opens the dashboard (after loading CONFIG, or NULL) and runs until `quit`.  BENCH_S > 0:
/// drive forward for that many seconds, quit, and print the frame rate and CPU shares on stdout.
/// PLAY (or NULL): a macro file played as `play FILE` once the dashboard is up (--play).
/// Returns the process exit status.
int ui_run(const char *config, const char *const *sets, int nsets, double bench_s, const char *play);

#endif

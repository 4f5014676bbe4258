/* Benchmark of the analytic 3D turning model: alone (it integrates the forwarder core itself,
 * three turner-core states), and coupled to each planar model through the simulation's step
 * (turning on against turning off).  argv[1], the program's path, is not needed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sim.h"
#include "turning.h"

/* CPU time, as bench_core and bench_tubes take it: the wall clock of this shared two-core machine
 * counts the other engineers' work too (a 20000-step arm run read 19x under a load of 4.5, where
 * its CPU time gives about 40x). */
static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Steps/s of the model alone: a 1 N m pulse for 1 s, then rolling on without friction (with
 * friction the motion decays into subnormal numbers within the run and every flop slows down). */
static double alone(long n, TurnerMode mode, TurnPath path, double hold_s, double *sink)
{
    Robot rb = robot_default();
    rb.zeta = 0.0;
    TurnModel m;
    turn_init(&m, &rb);
    TurnInputs in = turn_inputs_default();
    in.fwd = TURN_FWD_TORQUE;
    in.turner = mode;
    in.path = path;
    in.hold_s = hold_s;
    m.x[TS_WY] = -3.0; /* already rolling, so a free turner core sloshes */
    char err[256];
    double t0 = now_s();
    for (long i = 0; i < n; i++) {
        in.tau = i < 1000 ? 1.0 : 0.0;
        if (turn_step(&m, &rb, 1e-3, &in, err, sizeof err) != 0) {
            fprintf(stderr, "bench_turning: %s\n", err);
            exit(1);
        }
    }
    double rate = (double)n / (now_s() - t0);
    *sink += m.x[TS_X];
    return rate;
}

/* Steps/s of the whole simulation step with the given planar model, turning on or off, coupled one
 * way or two (docs/turning.md 5.1).  Returns 0 when the model is not available. */
static double coupled(const char *model, bool turning, bool two_way, long n, double *sink)
{
    Sim sim;
    char err[256];
    if (sim_init(&sim, err, sizeof err) != 0)
        exit(1);
    if (sim_set_model(&sim, model, err, sizeof err) != 0) {
        fprintf(stderr, "bench: model %s: %s\n", model, err);
        exit(1);
    }
    sim.cfg.turning = turning;
    sim_set(&sim, "coupling", two_way ? "two-way" : "one-way", err, sizeof err);
    sim_set(&sim, "zeta", "0", err, sizeof err); /* keeps rolling: no subnormal slow-down */
    sim.drive = (Drive){.kind = DRIVE_PULSE, .value = 1.0, .t_on = 0, .t_off = 1};
    char e2[256];
    sim_turner(&sim, TURNER_HOLD, TURN_PATH_GB, 0.02, NAN, e2, sizeof e2); /* a gentle turn */
    double t0 = now_s();
    for (long i = 0; i < n; i++) {
        if (sim_step(&sim, err, sizeof err) != SIM_OK) {
            fprintf(stderr, "bench_turning: %s: %s\n", model, err);
            exit(1);
        }
    }
    double rate = (double)n / (now_s() - t0);
    *sink += sim.turn.x[TS_X];
    sim_free(&sim);
    return rate;
}

int main(int argc, char **argv)
{
    (void)argc, (void)argv;
    double sink = 0.0;
    const long n = 1000000;
    Robot rb = robot_default();
    double left = 0.25 * turn_ht_length(&rb);
    struct {
        const char *what;
        TurnerMode mode;
        TurnPath path;
        double s;
    } cases[] = {
        {"turner core parked on the GB", TURNER_HOLD, TURN_PATH_GB, 0.0},
        {"turner core at the left axle end", TURNER_HOLD, TURN_PATH_MM, left},
        {"turner core free on the MM", TURNER_FREE, TURN_PATH_MM, 0.0},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        double best = 0.0;
        for (int rep = 0; rep < 3; rep++) /* best of three: the machine is shared */
            best = fmax(best, alone(n, cases[c].mode, cases[c].path, cases[c].s, &sink));
        printf("turning model alone: %.3g steps/s, real-time factor %.0fx at dt 1e-3 (%s)\n", best, best * 1e-3,
               cases[c].what);
    }
    const char *models[] = {"analytic", "arm", "tubes"};
    for (int k = 0; k < 3; k++) {
        long nk = k == 0 ? 1000000 : 20000;
        double on = 0.0, off = 0.0, two = 0.0;
        for (int rep = 0; rep < 3; rep++) {
            on = fmax(on, coupled(models[k], true, false, nk, &sink));
            off = fmax(off, coupled(models[k], false, false, nk, &sink));
            two = fmax(two, coupled(models[k], true, true, nk, &sink));
        }
        printf("turning model coupled to %s: %.3g steps/s, real-time factor %.0fx at dt 1e-3 "
               "(turning off: %.0fx; the 3D model costs %.2f us a step)\n",
               models[k], on, on * 1e-3, off * 1e-3, 1e6 * (1.0 / on - 1.0 / off));
        printf("  two-way: %.3g steps/s, real-time factor %.0fx (%+.2f us a step against one-way)\n", two,
               two * 1e-3, 1e6 * (1.0 / two - 1.0 / on));
    }
    if (sink == 12345.678)
        printf("%g\n", sink);
    return 0;
}

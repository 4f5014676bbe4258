/* Speed of the Box2D models stepped headless through sim_step (what `run` does), and the share of
 * the time spent inside Box2D's b2World::Step (Box2D's own profile timer for `tubes`, a wall
 * clock round the step for `arm`; both against this process's CPU time, so on a busy machine
 * the share can read high).  Then the tube model's accuracy at dt = 1 and 2 ms.
 *
 * Scenarios, 60 simulated seconds each, best of three runs (the machine is shared):
 *   arm         the Fig 4.4 drive, 1 N m for 1 s then coasting, zeta = 0 (20 + 10 iterations);
 *   tubes       the same drive on the free core in the tube network (8 + 3 iterations);
 *   tubes air   the core driven round the network by the ports and gates: a cycle of port and
 *               gate commands every 0.5 s (the air model, the path search and the gate edges in use);
 * at dt = 1 ms and 2 ms, with the 3D turning model on (the default) and off.  The reference is the
 * plain scene of bench/bench_box2d.c (two 64-vertex chain loops and a ball, 1 kHz, 8 + 3
 * iterations), run from the same directory when it is there.
 * Usage: bench_tubes [program path, ignored] */
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "arm.h"
#include "cmd.h"
#include "sim.h"
#include "tubenet.h"
#include "tubes.h"

/* CPU time of this process: the machine is shared (as bench_core.c) */
static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct Result {
    double rtf, box2d_share, wall;
} Result;

static const char *const air_cycle[][3] = {
    {"port", "P1", "I"}, {"port", "P2", "S"}, {"gate", "G2", "II"},  {"gate", "G3", "II"},
    {"port", "P2", "I"}, {"port", "P3", "S"}, {"gate", "G2", "III"}, {"port", "P1", "O"},
    {"port", "P3", "I"}, {"port", "P4", "S"}, {"gate", "G4", "II"},  {"gate", "G1", "III"},
    {"port", "P4", "I"}, {"port", "P1", "S"}, {"gate", "G3", "I"},   {"port", "P3", "T"},
};

static int command(Sim *sim, const char *const w[3], char *err, size_t errsz)
{
    TnGate fn;
    TnPort mode;
    if (strcmp(w[0], "gate") == 0)
        return tn_gate_fn_parse(w[2], &fn) == 0 ? sim_set_gate(sim, tn_gate_parse(w[1]), fn, err, errsz) : -1;
    return tn_port_mode_parse(w[2], &mode) == 0 ? sim_set_port(sim, tn_port_parse(w[1]), mode, err, errsz) : -1;
}

static Result run(const char *model, double dt, int air, int turning, double seconds)
{
    Sim sim;
    char err[256], buf[32];
    Result res = {0};
    if (sim_init(&sim, err, sizeof err) != 0 || sim_set(&sim, "zeta", "0", err, sizeof err) != 0 ||
        sim_set(&sim, "turning", turning ? "on" : "off", err, sizeof err) != 0) {
        fprintf(stderr, "bench_tubes: %s\n", err);
        exit(1);
    }
    snprintf(buf, sizeof buf, "%g", dt);
    if (sim_set(&sim, "dt", buf, err, sizeof err) != 0 || sim_set_model(&sim, model, err, sizeof err) != 0) {
        fprintf(stderr, "bench_tubes: %s\n", err);
        exit(1);
    }
    if (!air)
        sim.drive = (Drive){.kind = DRIVE_PULSE, .value = 1.0, .t_on = 0.0, .t_off = 1.0};
    long n = lround(seconds / dt), per = lround(0.5 / dt), k = 0;
    double t0 = now_s();
    for (long i = 0; i < n; i++) {
        if (air && i % per == 0 &&
            command(&sim, air_cycle[k++ % (sizeof air_cycle / sizeof air_cycle[0])], err, sizeof err) != 0) {
            fprintf(stderr, "bench_tubes: %s\n", err);
            exit(1);
        }
        if (sim_step(&sim, err, sizeof err) != SIM_OK) {
            fprintf(stderr, "bench_tubes: %s at t = %g s\n", err, sim.t);
            exit(1);
        }
    }
    res.wall = now_s() - t0;
    double b2 = strcmp(model, "arm") == 0 ? arm_box2d_seconds(&sim.mc) : tubes_box2d_seconds(&sim.mc);
    res.rtf = seconds / res.wall;
    res.box2d_share = b2 / res.wall;
    if (strcmp(model, "tubes") == 0 && !(tubes_wall_gap(&sim.mc) > -2e-3)) {
        fprintf(stderr, "bench_tubes: the core left the tubes (gap %g m): the scene is broken\n",
                tubes_wall_gap(&sim.mc));
        exit(1);
    }
    sim_free(&sim);
    return res;
}

static Result best_of(const char *model, double dt, int air, int turning)
{
    Result best = {0};
    for (int rep = 0; rep < 3; rep++) {
        Result r = run(model, dt, air, turning, 60.0);
        if (r.rtf > best.rtf)
            best = r;
    }
    return best;
}

/* The real-time factor bench_box2d prints, or 0 when it cannot be run. */
static double reference_rtf(const char *argv0)
{
    char path[4096], cmd[4200];
    snprintf(path, sizeof path, "%s", argv0);
    snprintf(cmd, sizeof cmd, "%s/bench_box2d 2>/dev/null", dirname(path));
    double best = 0.0;
    for (int rep = 0; rep < 3; rep++) {
        FILE *p = popen(cmd, "r");
        if (!p)
            return 0.0;
        char line[512];
        while (fgets(line, sizeof line, p)) {
            const char *k = strstr(line, "real-time factor ");
            double v;
            if (k && sscanf(k, "real-time factor %lf", &v) == 1 && v > best)
                best = v;
        }
        pclose(p);
    }
    return best;
}

/* Accuracy at a step: the Fig 4.4 drive in `tubes` for 10 s, zeta = 0.  After the pulse the mean
 * rolling rate must be -tau Tp / (J + (2/5) mc (r + w)^2) (docs/geometry.md), the energy is
 * conserved but for the contacts' losses, and the core keeps to its centre line. */
static void accuracy(double dt)
{
    Sim sim;
    char err[256], buf[32];
    snprintf(buf, sizeof buf, "%g", dt);
    if (sim_init(&sim, err, sizeof err) != 0 || sim_set(&sim, "zeta", "0", err, sizeof err) != 0 ||
        sim_set(&sim, "dt", buf, err, sizeof err) != 0 ||
        sim_set_model(&sim, "tubes", err, sizeof err) != 0) {
        fprintf(stderr, "bench_tubes: %s\n", err);
        exit(1);
    }
    sim.drive = (Drive){.kind = DRIVE_PULSE, .value = 1.0, .t_on = 0.0, .t_off = 1.0};
    double sum = 0, emin = 1e9, emax = -1e9, dev = 0;
    long n = 0;
    while (sim.t < 10.0 - 0.5 * dt) {
        if (sim_step(&sim, err, sizeof err) != SIM_OK) {
            fprintf(stderr, "bench_tubes: %s\n", err);
            exit(1);
        }
        TmSample s;
        sim_sample(&sim, &s);
        dev = fmax(dev, s.v[TM_CORE_DEV]);
        if (sim.t > 1.0 + 0.5 * dt) {
            sum += s.v[TM_THETA_DOT];
            n++;
            emin = fmin(emin, s.v[TM_ENERGY]);
            emax = fmax(emax, s.v[TM_ENERGY]);
        }
    }
    const Robot *rb = &sim.robot;
    const TnGeom *g = tubes_geom(&sim.mc);
    double J = rb->Ms * rb->R * rb->R + rb->Is + rb->mc * rb->R * rb->R +
               0.4 * rb->mc * (g->r + g->w) * (g->r + g->w);
    double mean = sum / n, want = -1.0 / J;
    printf("  accuracy, tubes, Fig 4.4 drive, dt %g ms: mean rate %.4f rad/s (closed form %.4f, %+.2f %%), "
           "energy ptp %.3f %% after the pulse, core at most %.2f mm off its centre line (clearance %.1f)\n",
           dt * 1e3, mean, want, 100.0 * (mean / want - 1.0), 100.0 * (emax - emin) / fabs(emin), dev * 1e3,
           g->c * 1e3);
    sim_free(&sim);
}

int main(int argc, char **argv)
{
    (void)argc;
    double ref = reference_rtf(argv[0]);
    printf("tube model bench: 60 simulated s per run, best of 3, stepped with sim_step\n");
    if (ref > 0.0)
        printf("  reference: bench_box2d plain scene (2 x 64-vertex chains + ball, 1 kHz, 8+3): %.0fx real "
               "time\n",
               ref);
    static const struct {
        const char *model;
        int air;
        const char *label;
    } cases[] = {{"arm", 0, "arm, Fig 4.4 drive"},
                 {"tubes", 0, "tubes, Fig 4.4 drive"},
                 {"tubes", 1, "tubes, ports and gates cycling"}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        for (int turning = 1; turning >= 0; turning--) {
            for (int d = 0; d < 2; d++) {
                double dt = d ? 2e-3 : 1e-3;
                Result r = best_of(cases[c].model, dt, cases[c].air, turning);
                printf("  %-31s dt %g ms, turning %-3s: real-time factor %5.0fx (%5.2f us/step), %4.1f%% "
                       "inside Box2D",
                       cases[c].label, dt * 1e3, turning ? "on" : "off", r.rtf, 1e6 * dt / r.rtf,
                       100.0 * r.box2d_share);
                if (ref > 0.0)
                    printf(", %.2fx the reference", r.rtf / ref);
                printf("\n");
            }
        }
    }
    accuracy(1e-3);
    accuracy(2e-3);
    printf(
        "  (the reference scene's 64-segment chain ring, by comparison, takes 60 %% of a free ball's kinetic "
        "energy in 1.5 turns: docs/geometry.md section 5)\n");
    return 0;
}

/* Benchmark of the analytic planar model: a bare C loop of the equations as the yardstick, the
 * simulation's own RK4 step, the adaptive pair, and a 2000 s headless run as a whole process. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "numfmt.h"
#include "sim.h"

/* CPU time, not wall-clock: other work on this shared two-core machine then barely moves the
 * figures. */
static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double children_cpu_s(void)
{
    struct rusage ru;
    getrusage(RUSAGE_CHILDREN, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
           1e-6 * (double)ru.ru_stime.tv_usec;
}

/* CPU time of `bin --headless macro`, started directly: through system() the shell's own start
 * (some 10 ms on this machine) counted as the program's.  -1 unless it exits 0. */
static double headless_cpu_s(const char *bin, const char *macro)
{
    double t0 = children_cpu_s();
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        execl(bin, bin, "--headless", macro, (char *)NULL);
        _exit(127);
    }
    int status;
    if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return -1;
    return children_cpu_s() - t0;
}

/* The yardstick: the equations and RK4 written out in one function, no indirection. */
static void bare_f(const double *x, double tau, const PlanarCoef *c, double *dx)
{
    double phi = x[0] + x[2], s = sin(phi), co = cos(phi);
    double td = x[1], gd = x[3];
    double A = c->a + 2 * c->b * co, B = c->D + c->b * co, E = A * c->D - B * B, C = (td + gd) * (td + gd);
    dx[0] = td;
    dx[2] = gd;
    dx[1] = (c->b * s * (C * c->D + c->h * co) - B * tau + c->zeta * (gd * B - td * c->D)) / E;
    dx[3] = (-s * (c->b * C * B + (c->a - c->D + c->b * co) * c->h) + A * tau + c->zeta * (td * B - gd * A)) / E;
}

static double bare_loop(long n, double h, double *sink)
{
    Robot r = robot_default();
    PlanarCoef c = planar_coef(&r, PLANAR_CONSISTENT);
    double x[4] = {0, 0, 0, 0}, k1[4], k2[4], k3[4], k4[4], y[4];
    double t0 = now_s();
    for (long i = 0; i < n; i++) {
        double tau = i < 1000 ? 1.0 : 0.0;
        bare_f(x, tau, &c, k1);
        for (int j = 0; j < 4; j++) y[j] = x[j] + 0.5 * h * k1[j];
        bare_f(y, tau, &c, k2);
        for (int j = 0; j < 4; j++) y[j] = x[j] + 0.5 * h * k2[j];
        bare_f(y, tau, &c, k3);
        for (int j = 0; j < 4; j++) y[j] = x[j] + h * k3[j];
        bare_f(y, tau, &c, k4);
        for (int j = 0; j < 4; j++) x[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
    *sink += x[0];
    return (double)n / (now_s() - t0);
}

static double sim_loop(long n, OdeMethod integ, bool turning, double *sink)
{
    Sim sim;
    char err[256];
    if (sim_init(&sim, err, sizeof err) != 0 || sim_set_model(&sim, "analytic", err, sizeof err) != 0)
        exit(1);
    sim.cfg.integrator = integ;
    sim.cfg.turning = turning;
    sim.drive = (Drive){.kind = DRIVE_PULSE, .value = 1.0, .t_on = 0, .t_off = 1};
    double t0 = now_s();
    for (long i = 0; i < n; i++)
        sim_step(&sim, err, sizeof err);
    double rate = (double)n / (now_s() - t0);
    *sink += sim.q[0];
    sim_free(&sim);
    return rate;
}

int main(int argc, char **argv)
{
    const char *bin = argc > 1 ? argv[1] : "build/rollroller";
    double sink = 0;
    const long n = 4000000;
    double bare = 0, ours = 0;
    for (int rep = 0; rep < 3; rep++) { /* best of three: the machine is shared */
        bare = fmax(bare, bare_loop(n, 1e-3, &sink));
        ours = fmax(ours, sim_loop(n, ODE_RK4, false, &sink));
    }
    double dp = sim_loop(200000, ODE_DOPRI5, false, &sink);
    double with3d = sim_loop(1000000, ODE_RK4, true, &sink);
    printf("analytic model, bare C loop of the equations: %.3g RK4 steps/s (real-time factor %.0f at dt 1e-3)\n",
           bare, bare * 1e-3);
    printf("analytic model, sim_step (RK4, telemetry ring on, turning off): %.3g steps/s, real-time factor %.0f at dt 1e-3,"
           " time per step %.2fx the bare loop's\n",
           ours, ours * 1e-3, bare / ours);
    printf("analytic model, sim_step (dopri5 rtol 1e-10): %.3g steps/s, real-time factor %.0f\n", dp, dp * 1e-3);
    printf("analytic model + 3D turning model, sim_step (RK4): %.3g steps/s, real-time factor %.0f\n", with3d,
           with3d * 1e-3);

    /* the CSV's numbers (numfmt.h over {fmt}): time per number against printf */
    {
        char buf[64];
        const long m = 2000000;
        double x = 0.1234567, len = 0, t[4];
        t[0] = now_s();
        for (long i = 0; i < m; i++, x = x * 1.0000001 + 1e-9)
            len += numfmt_double(buf, x, 0);
        t[1] = now_s();
        for (long i = 0; i < m; i++, x = x * 1.0000001 + 1e-9)
            len += numfmt_double(buf, x, 10);
        t[2] = now_s();
        for (long i = 0; i < m; i++, x = x * 1.0000001 + 1e-9)
            len += snprintf(buf, sizeof buf, "%.17g", x);
        t[3] = now_s();
        sink += len;
        printf("CSV numbers: shortest round trip %.0f ns each, digits 10 %.0f ns, printf %%.17g %.0f ns\n",
               (t[1] - t[0]) / (double)m * 1e9, (t[2] - t[1]) / (double)m * 1e9, (t[3] - t[2]) / (double)m * 1e9);
    }

    /* the whole program: 2000 s headless, telemetry ring on, a CSV row every 10 ms (all columns,
     * the shortest text that reads back exactly); the planar model alone without a log, with it,
     * with four columns, and with the 3D turning model beside it (the default) */
    static const struct {
        const char *label, *setup, *log_opts;
    } runs[] = {
        {"planar only (set turning off), no CSV", "set turning off\n", NULL},
        {"planar only (set turning off), CSV every 10 ms", "set turning off\n", ""},
        {"planar only, CSV every 10 ms, columns t,theta,theta_dot,x", "set turning off\n", " columns t,theta,theta_dot,x"},
        {"with the 3D turning model (default), CSV every 10 ms", "", ""},
    };
    for (size_t k = 0; k < sizeof runs / sizeof runs[0]; k++) {
        char macro[] = "/tmp/rr_bench_XXXXXX";
        int fd = mkstemp(macro);
        if (fd < 0)
            return 1;
        char csv[64];
        snprintf(csv, sizeof csv, "%s.csv", macro);
        /* the model named: the default is the tube model since 2026-12-17 (SIM_DEFAULT_MODEL) */
        dprintf(fd, "model analytic\nset zeta 0\n%storque 1 for 1\n", runs[k].setup);
        if (runs[k].log_opts)
            dprintf(fd, "log %s every 0.01%s\n", csv, runs[k].log_opts);
        dprintf(fd, "run 2000\nexpect abs(theta_dot) > 0.5\n");
        close(fd);
        double best = 1e9;
        for (int rep = 0; rep < 3; rep++) {
            /* each run writes a new file, as a single run does: truncating the last run's 58 MB
             * would cost this one kernel time */
            unlink(csv);
            double el = headless_cpu_s(bin, macro);
            if (el < 0) {
                fprintf(stderr, "bench: '%s --headless %s' failed\n", bin, macro);
                return 1;
            }
            best = fmin(best, el);
        }
        unlink(macro);
        unlink(csv);
        double steps = 2000.0 / 1e-3;
        printf("headless 2000 s scenario, %s: %.3f s CPU, %.3g steps/s, real-time factor %.0f,"
               " %.2fx the bare loop's time\n",
               runs[k].label, best, steps / best, 2000.0 / best, bare / (steps / best));
    }
    printf("(sink %g)\n", sink);
    return 0;
}

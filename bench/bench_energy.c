/* The energy budget's residual (issue 11.3, docs/geometry.md "Energy budget"): E(t) - E(0) - work
 * + dissipated, the part of the energy change no modelled term explains, per simulated second, at
 * dt = 1, 0.5 and 0.25 ms.  Scenarios, 30 simulated seconds each:
 *   tubes, no friction   zeta, mu_core, liner_damping 0; the core swinging (gamma_dot 3 rad/s at
 *                        the start): no impacts, so nothing is dissipated;
 *   tubes, circulating   the same, gamma_dot 12 rad/s: the core goes round, hops the shell and
 *                        falls onto the inner walls (impacts counted in dissipated);
 *   tubes, defaults      Fig 4.8: 1 N m for 1 s, every friction at its default;
 *   tubes, air           Fig 4.19's circulate gait at 8 kPa (the air's work, impacts on gates);
 *   arm, analytic        Fig 4.8.
 * Usage: bench_energy [program path, ignored] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "gait.h"
#include "sim.h"

typedef struct Case {
    const char *name, *model;
    const char *sets[12];
    double gamma_dot; ///< rad/s at the start
    double tau_1s;    ///< N m for the first second
    const char *gait; ///< or NULL
} Case;

static const Case cases[] = {
    {"tubes, no friction", "tubes", {"zeta", "0", "mu_core", "0", "liner_damping", "0", NULL}, 3.0, 0.0, NULL},
    {"tubes, circulating", "tubes", {"zeta", "0", "mu_core", "0", "liner_damping", "0", NULL}, 12.0, 0.0, NULL},
    {"tubes, defaults", "tubes", {NULL}, 0.0, 1.0, NULL},
    {"tubes, air (circulate)", "tubes", {"p_supply", "8000", "p_suction", "8000", NULL}, 0.0, 0.0, "circulate"},
    {"arm", "arm", {NULL}, 0.0, 1.0, NULL},
    {"analytic", "analytic", {NULL}, 0.0, 1.0, NULL},
};

static void fail(const char *err)
{
    fprintf(stderr, "bench_energy: %s\n", err);
    exit(1);
}

int main(void)
{
    static const char *const dts[] = {"1e-3", "5e-4", "2.5e-4"};
    const double T = 30.0;
    printf("energy budget residual E - E0 - work + dissipated over %.0f s (J/s: worst |residual| / T; end value / T)\n", T);
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        for (int k = 0; k < 3; k++) {
            Sim sim;
            char err[512];
            if (sim_init(&sim, err, sizeof err) != 0)
                fail(err);
            for (int i = 0; cases[c].sets[i]; i += 2)
                if (sim_set(&sim, cases[c].sets[i], cases[c].sets[i + 1], err, sizeof err) != 0)
                    fail(err);
            if (sim_set(&sim, "dt", dts[k], err, sizeof err) != 0 || sim_set_model(&sim, cases[c].model, err, sizeof err) != 0)
                fail(err);
            if (cases[c].gamma_dot != 0.0 && sim_set_state(&sim, "gamma_dot", cases[c].gamma_dot, err, sizeof err) != 0)
                fail(err);
            if (cases[c].tau_1s != 0.0)
                sim.drive = (Drive){.kind = DRIVE_PULSE, .value = cases[c].tau_1s, .t_on = 0.0, .t_off = 1.0};
            if (cases[c].gait) {
                CmdCtx ctx = {.sim = &sim};
                char *argv[2] = {"gait", (char *)cases[c].gait};
                if (cmd_dispatch(&ctx, 2, argv) != CMD_OK)
                    fail(ctx.err);
            }
            TmSample s;
            sim_sample(&sim, &s);
            double e0 = s.v[TM_ENERGY], worst = 0.0, res = 0.0;
            long n = lround(T / sim.cfg.dt), every = lround(0.01 / sim.cfg.dt);
            for (long i = 1; i <= n; i++) {
                if (sim_step(&sim, err, sizeof err) != SIM_OK)
                    fail(err);
                if (i % every == 0) {
                    sim_sample(&sim, &s);
                    res = s.v[TM_ENERGY] - e0 - s.v[TM_WORK] + s.v[TM_DISSIPATED];
                    worst = fmax(worst, fabs(res));
                }
            }
            printf("  %-24s dt %-7s residual %9.2e J/s (end %+9.2e J/s); work %8.3f J, dissipated %8.3f J\n",
                   cases[c].name, dts[k], worst / T, res / T, s.v[TM_WORK], s.v[TM_DISSIPATED]);
            sim_free(&sim);
        }
    }
    return 0;
}

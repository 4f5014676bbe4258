/* Helpers the unit tests share, once instead of copied into each file: a simulation started on a
 * model with settings, running it (a failed step fails the test), the sample now, and the tube
 * model's gates and ports set by name through the typed setters.  Header-only: every test file is
 * one program.  Include it after <cmocka.h>. */
#ifndef RR_TEST_SUPPORT_H
#define RR_TEST_SUPPORT_H

#include <stdio.h>
#include <string.h>

#include "cmd.h"
#include "sim.h"
#include "tubenet.h"

/// Fails the test with WHAT and ERR unless rc is 0.
static inline void must(int rc, const char *what, const char *err)
{
    if (rc != 0)
        fail_msg("%s: %s", what, err);
}

/// A simulation of MODEL with the settings given as "name", "value" pairs, NULL-ended (sets may be
/// NULL), applied before the model is built.
static inline void start_model(Sim *sim, const char *model, const char *const *sets)
{
    char err[512];
    must(sim_init(sim, err, sizeof err), "sim_init", err);
    for (int i = 0; sets && sets[i]; i += 2)
        must(sim_set(sim, sets[i], sets[i + 1], err, sizeof err), sets[i], err);
    must(sim_set_model(sim, model, err, sizeof err), model, err);
}

/// Advances `seconds`; any step that fails fails the test.
static inline void run(Sim *sim, double seconds)
{
    char err[256];
    if (sim_run(sim, seconds, err, sizeof err) != SIM_OK)
        fail_msg("run: %s", err);
}

/// The telemetry sample now.
static inline TmSample sample(const Sim *sim)
{
    TmSample s;
    sim_sample(sim, &s);
    return s;
}

/// Gate G ("G1".."G4") to function F ("I", "II", "III").
static inline void gate(Sim *sim, const char *g, const char *f)
{
    char err[256];
    TnGate fn;
    assert_int_equal(tn_gate_fn_parse(f, &fn), 0);
    must(sim_set_gate(sim, tn_gate_parse(g), fn, err, sizeof err), "gate", err);
}

/// Port P ("P1".."P4") to mode MD ("O", "S", "I", "T").
static inline void port(Sim *sim, const char *p, const char *md)
{
    char err[256];
    TnPort mode;
    assert_int_equal(tn_port_mode_parse(md, &mode), 0);
    must(sim_set_port(sim, tn_port_parse(p), mode, err, sizeof err), "port", err);
}

/// Runs one command line (words split at blanks, at most 16) through the one table, as a key,
/// the command line or a macro does.
static inline CmdStatus dispatch_line(CmdCtx *ctx, const char *line)
{
    char buf[256], *argv[16];
    int argc = 0;
    snprintf(buf, sizeof buf, "%s", line);
    for (char *w = strtok(buf, " "); w && argc < 16; w = strtok(NULL, " "))
        argv[argc++] = w;
    return cmd_dispatch(ctx, argc, argv);
}

#endif

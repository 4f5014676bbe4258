/* libFuzzer target: the macro parser and interpreter on arbitrary bytes (NUL bytes included), in
 * a sandbox directory where `log`, `play` and `config` read and write real files by plain names;
 * simulated time and statement counts are bounded so every input finishes quickly. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "fuzz_sandbox.h"
#include "script.h"
#include "sim.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void discard(void *user, OutKind kind, const char *text)
{
    (void)user, (void)kind, (void)text;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_sandbox_reset();
    Sim sim;
    char err[256];
    if (sim_init(&sim, err, sizeof err) == 0 && sim_set_model(&sim, "analytic", err, sizeof err) == 0) {
        CmdCtx ctx = {.sim = &sim, .print = discard, .sandbox = true, .max_run_s = 2.0};
        Interp in;
        interp_init(&in, &ctx);
        in.max_executed = 20000;
        double budget = 2.0; /* simulated seconds for the whole input */
        if (interp_load_mem(&in, "fuzz", (const char *)data, size) == 0) {
            for (;;) {
                ScriptStatus st = interp_resume(&in);
                if (st != SCRIPT_ADVANCE)
                    break;
                double left = in.adv_left;
                AdvanceStatus a = interp_advance(&in, budget);
                budget -= left - in.adv_left;
                if (a != ADV_DONE)
                    break;
            }
        }
        interp_free(&in);
        sim_log_stop(&sim);
        sim_free(&sim);
    }
    return 0;
}

/* libFuzzer target: the macro parser and interpreter on arbitrary text, with file access off and
 * simulated time and statement counts bounded so every input finishes quickly. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "script.h"
#include "sim.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void discard(void *user, OutKind kind, const char *text)
{
    (void)user, (void)kind, (void)text;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    Sim sim;
    char err[256];
    if (sim_init(&sim, err, sizeof err) == 0) {
        CmdCtx ctx = {.sim = &sim, .print = discard, .sandbox = true, .max_run_s = 2.0};
        Interp in;
        interp_init(&in, &ctx);
        in.max_executed = 20000;
        double budget = 5.0; /* simulated seconds for the whole input */
        if (interp_load(&in, "fuzz", text) == 0) {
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
        sim_free(&sim);
    }
    free(text);
    return 0;
}

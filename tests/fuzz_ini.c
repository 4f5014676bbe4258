/* libFuzzer target: the INI config loader on arbitrary bytes, from memory (cmd_load_config_text)
 * and, for a share of the inputs, through the file reader (cmd_load_config) in a sandbox. */
#include <ctype.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "fuzz_sandbox.h"
#include "sim.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static Sim sim;
static Robot robot0;
static SimConfig cfg0;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int ready;
    char err[1024];
    if (!ready) {
        if (sim_init(&sim, err, sizeof err) != 0 || sim_set_model(&sim, "analytic", err, sizeof err) != 0)
            abort();
        robot0 = sim.robot;
        cfg0 = sim.cfg;
        ready = 1;
    }
    int rc;
    if ((size & 3) == 0) { /* a quarter through the file: the reader too */
        fuzz_sandbox_reset();
        FILE *fp = fopen("fuzz.ini", "wb");
        if (!fp)
            abort();
        fwrite(data, 1, size, fp);
        fclose(fp);
        rc = cmd_load_config(&sim, "fuzz.ini", err, sizeof err);
    } else {
        rc = cmd_load_config_text(&sim, "fuzz.ini", (const char *)data, size, err, sizeof err);
    }
    /* an error names the file and its line; a success leaves a robot the model takes */
    if (rc != 0 && (strncmp(err, "fuzz.ini:", 9) != 0 || !isdigit((unsigned char)err[9])))
        abort();
    if (rc == 0) {
        char why[600];
        if (robot_check(&sim.robot, why, sizeof why) != 0 || sim_reset(&sim, why, sizeof why) != 0)
            abort();
        if (sim_set_robot(&sim, &robot0, err, sizeof err) != 0)
            abort();
        sim_apply_config(&sim, &cfg0);
    }
    return 0;
}

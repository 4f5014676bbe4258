/* Expressions of `expect`, `wait until` and `echo {...}`: numbers, telemetry names, robot
 * parameters, + - * /, comparisons < <= > >= == != (== within a tolerance), and/or/not,
 * abs() sqrt(), and window statistics mean() std() min() max() ptp() rms() of a column. */
#ifndef RR_EXPR_H
#define RR_EXPR_H

#include <stddef.h>

#include "sim.h"

typedef struct ExprResult {
    double value;     ///< 1 or 0 for comparisons and logic
    char trace[256];  ///< "name = value" of each name looked up, for failure messages
} ExprResult;

/// Evaluates TEXT against the simulation now.  Returns 0, or -1 with a message (syntax, unknown name).
int expr_eval(const char *text, const Sim *sim, ExprResult *out, char *err, size_t errsz);

/// Checks TEXT's syntax and names without a simulation.  Returns 0 or -1 with a message.
int expr_check(const char *text, char *err, size_t errsz);

#endif

/* Integrators behind one derivative signature: fixed-step RK4 for real time, and the adaptive
 * Dormand-Prince 5(4) pair with error control for reference runs. */
#ifndef RR_ODE_H
#define RR_ODE_H

#include <stddef.h>

#define ODE_MAX_N 32 ///< largest state vector the integrators take

/// The integrators a model can step with: one enum for every model (`set integrator`).
typedef enum OdeMethod {
    ODE_RK4 = 0,    ///< classical RK4 at the fixed step dt
    ODE_DOPRI5 = 1, ///< adaptive Dormand-Prince 5(4) over each step (rtol, atol)
} OdeMethod;

/// Their names as `set integrator` takes them, indexed by OdeMethod, ended by NULL.
extern const char *const ode_method_names[];

/// dx/dt = f(t, x).  ctx carries the model and its inputs.
typedef void (*OdeDeriv)(double t, const double *x, double *dxdt, void *ctx);

/// One classical RK4 step of size h: x(t) -> x(t + h) in place.
void ode_rk4_step(OdeDeriv f, void *ctx, int n, double t, double *x, double h);

typedef struct OdeAdaptive {
    double rtol;    ///< relative tolerance per component
    double atol;    ///< absolute tolerance per component
    double h;       ///< step the controller will try next, s (0: choose one)
    double h_min;   ///< smallest step allowed, s
    long steps;     ///< accepted steps so far
    long rejected;  ///< rejected steps so far
    long evals;     ///< derivative evaluations so far
} OdeAdaptive;

/// Defaults: rtol 1e-10, atol 1e-12.
OdeAdaptive ode_adaptive_default(void);

/// Integrates from t0 to t1 with Dormand-Prince 5(4), local extrapolation and a PI step-size
/// controller, landing exactly on t1.  Returns 0, or -1 when the step would fall below h_min.
int ode_dopri5(OdeDeriv f, void *ctx, int n, double t0, double t1, double *x, OdeAdaptive *opt);

#endif

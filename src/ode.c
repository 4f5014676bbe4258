#include "ode.h"

#include <math.h>
#include <string.h>

const char *const ode_method_names[] = {[ODE_RK4] = "rk4", [ODE_DOPRI5] = "dopri5", NULL};

void ode_rk4_step(OdeDeriv f, void *ctx, int n, double t, double *x, double h)
{
    double k1[ODE_MAX_N], k2[ODE_MAX_N], k3[ODE_MAX_N], k4[ODE_MAX_N], y[ODE_MAX_N];
    f(t, x, k1, ctx);
    for (int i = 0; i < n; i++)
        y[i] = x[i] + 0.5 * h * k1[i];
    f(t + 0.5 * h, y, k2, ctx);
    for (int i = 0; i < n; i++)
        y[i] = x[i] + 0.5 * h * k2[i];
    f(t + 0.5 * h, y, k3, ctx);
    for (int i = 0; i < n; i++)
        y[i] = x[i] + h * k3[i];
    f(t + h, y, k4, ctx);
    for (int i = 0; i < n; i++)
        x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

OdeAdaptive ode_adaptive_default(void)
{
    return (OdeAdaptive){.rtol = 1e-10, .atol = 1e-12, .h = 0.0, .h_min = 1e-12};
}

/* Dormand & Prince (1980) coefficients, the pair used by ode45 / dopri5. */
static const double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
static const double a21 = 1.0 / 5;
static const double a31 = 3.0 / 40, a32 = 9.0 / 40;
static const double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
static const double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
static const double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                    a65 = -5103.0 / 18656;
static const double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
/* e = b(5th) - b(4th) */
static const double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                    e6 = 22.0 / 525, e7 = -1.0 / 40;

int ode_dopri5(OdeDeriv f, void *ctx, int n, double t0, double t1, double *x, OdeAdaptive *opt)
{
    double k1[ODE_MAX_N], k2[ODE_MAX_N], k3[ODE_MAX_N], k4[ODE_MAX_N], k5[ODE_MAX_N], k6[ODE_MAX_N],
        k7[ODE_MAX_N], y[ODE_MAX_N], xn[ODE_MAX_N];
    double t = t0, span = t1 - t0;
    if (span <= 0.0)
        return 0;
    double h = opt->h > 0.0 ? opt->h : fmin(span, 1e-3);
    double err_prev = 1e-4;
    f(t, x, k1, ctx);
    opt->evals++;
    while (t < t1) {
        int last = 0;
        double h_try = h; /* the controller's step, kept when the last step is shortened */
        if (t + 1.01 * h >= t1) {
            h = t1 - t;
            last = 1;
        }
        for (int i = 0; i < n; i++) y[i] = x[i] + h * a21 * k1[i];
        f(t + c2 * h, y, k2, ctx);
        for (int i = 0; i < n; i++) y[i] = x[i] + h * (a31 * k1[i] + a32 * k2[i]);
        f(t + c3 * h, y, k3, ctx);
        for (int i = 0; i < n; i++) y[i] = x[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
        f(t + c4 * h, y, k4, ctx);
        for (int i = 0; i < n; i++)
            y[i] = x[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
        f(t + c5 * h, y, k5, ctx);
        for (int i = 0; i < n; i++)
            y[i] = x[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
        f(t + h, y, k6, ctx);
        for (int i = 0; i < n; i++)
            xn[i] = x[i] + h * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]);
        f(t + h, xn, k7, ctx);
        opt->evals += 6;
        double err = 0.0;
        for (int i = 0; i < n; i++) {
            double sc = opt->atol + opt->rtol * fmax(fabs(x[i]), fabs(xn[i]));
            double ei = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]) / sc;
            err += ei * ei;
        }
        err = sqrt(err / n);
        if (!(err == err)) /* NaN: treat as a huge error */
            err = 1e10;
        if (err <= 1.0) {
            t = last ? t1 : t + h;
            memcpy(x, xn, sizeof(double) * (size_t)n);
            memcpy(k1, k7, sizeof(double) * (size_t)n); /* first same as last */
            opt->steps++;
            /* PI controller (Hairer, Norsett & Wanner II.4): beta = 0.04, alpha = 1/5 - 0.75 beta */
            double fac = 0.9 * pow(err < 1e-10 ? 1e-10 : err, -(0.2 - 0.75 * 0.04)) * pow(err_prev, 0.04);
            fac = fmin(5.0, fmax(0.2, fac));
            err_prev = fmax(err, 1e-4);
            h = (last ? fmax(h_try, h) : h) * fac;
        } else {
            opt->rejected++;
            h *= fmax(0.1, 0.9 * pow(err, -0.2));
            if (h < opt->h_min)
                return -1;
        }
    }
    opt->h = h;
    return 0;
}

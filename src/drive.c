#include "drive.h"

double drive_adams_step(double x, double x0, double h0, double x1, double h1)
{
    if (x <= x0)
        return h0;
    if (x >= x1)
        return h1;
    double d = (x - x0) / (x1 - x0);
    return h0 + (h1 - h0) * d * d * (3.0 - 2.0 * d);
}

double drive_eval(const Drive *d, double t)
{
    switch (d->kind) {
    case DRIVE_CONST:
        return d->value;
    case DRIVE_PULSE:
        return (t >= d->t_on && t < d->t_off) ? d->value : 0.0;
    case DRIVE_STEPS: {
        double sum = 0.0;
        for (int i = 0; i < d->nsteps; i++)
            sum += drive_adams_step(t, d->steps[i].t0, d->steps[i].h0, d->steps[i].t1, d->steps[i].h1);
        return sum;
    }
    }
    return 0.0;
}

#include "planar.h"

#include <math.h>
#include <string.h>

PlanarCoef planar_coef(const Robot *robot, PlanarVariant variant)
{
    double b = robot->mc * robot->R * robot->r;
    return (PlanarCoef){
        .b = variant == PLANAR_THESIS ? b : -b,
        .h = robot->mc * robot->g * robot->r,
        .D = robot->Ic + robot->mc * robot->r * robot->r,
        .a = robot->Ms * robot->R * robot->R + robot->Is + robot->Ic + robot->mc * robot->R * robot->R +
             robot->mc * robot->r * robot->r,
        .zeta = robot->zeta,
    };
}

void planar_accel(const PlanarCoef *c, const double *x, double tau, double *theta_dd, double *gamma_dd)
{
    double phi = x[PL_THETA] + x[PL_GAMMA];
    double s = sin(phi), co = cos(phi);
    double td = x[PL_THETA_DOT], gd = x[PL_GAMMA_DOT];
    double A = c->a + 2.0 * c->b * co;
    double B = c->D + c->b * co;
    double inv_E = 1.0 / (A * c->D - B * B);
    double C = (td + gd) * (td + gd);
    *theta_dd = (c->b * s * (C * c->D + c->h * co) - B * tau + c->zeta * (gd * B - td * c->D)) * inv_E;
    *gamma_dd = (-s * (c->b * C * B + (c->a - c->D + c->b * co) * c->h) + A * tau +
                 c->zeta * (td * B - gd * A)) * inv_E;
}

void planar_accel_q(const PlanarCoef *c, const double *x, double tau, double q_theta, double q_gamma,
                    double *theta_dd, double *gamma_dd)
{
    /* M a = f + q: q_gamma adds to the drive; q_theta's share by Cramer's rule, (D, -B) / E */
    planar_accel(c, x, tau + q_gamma, theta_dd, gamma_dd);
    double co = cos(x[PL_THETA] + x[PL_GAMMA]);
    double A = c->a + 2.0 * c->b * co;
    double B = c->D + c->b * co;
    double inv_E = 1.0 / (A * c->D - B * B);
    *theta_dd += c->D * q_theta * inv_E;
    *gamma_dd -= B * q_theta * inv_E;
}

void planar_residual(const PlanarCoef *c, const double *x, double tau, double theta_dd, double gamma_dd,
                     double *q_theta, double *q_gamma)
{
    double phi = x[PL_THETA] + x[PL_GAMMA];
    double s = sin(phi), co = cos(phi);
    double td = x[PL_THETA_DOT], gd = x[PL_GAMMA_DOT];
    double A = c->a + 2.0 * c->b * co;
    double B = c->D + c->b * co;
    double C = (td + gd) * (td + gd);
    double f1 = c->b * s * C - c->h * s - c->zeta * td;
    double f2 = tau - c->h * s - c->zeta * gd;
    *q_theta = A * theta_dd + B * gamma_dd - f1;
    *q_gamma = B * theta_dd + c->D * gamma_dd - f2;
}

double planar_energy(const PlanarCoef *c, const double *x)
{
    double phi = x[PL_THETA] + x[PL_GAMMA];
    double co = cos(phi);
    double td = x[PL_THETA_DOT], gd = x[PL_GAMMA_DOT];
    double A = c->a + 2.0 * c->b * co;
    double B = c->D + c->b * co;
    return 0.5 * (A * td * td + 2.0 * B * td * gd + c->D * gd * gd) - c->h * co;
}

double planar_power(const PlanarCoef *c, const double *x, double tau)
{
    double td = x[PL_THETA_DOT], gd = x[PL_GAMMA_DOT];
    return tau * gd - c->zeta * (td * td + gd * gd);
}

void planar_floor_force(const PlanarCoef *c, const Robot *rb, const double *x, double tau, double *fn, double *ft)
{
    double tdd, gdd;
    planar_accel(c, x, tau, &tdd, &gdd);
    double phi = x[PL_THETA] + x[PL_GAMMA], s = sin(phi), co = cos(phi);
    double pd = x[PL_THETA_DOT] + x[PL_GAMMA_DOT], pdd = tdd + gdd;
    double side = c->b < 0.0 ? -1.0 : 1.0; /* xc = R theta + side r sin phi, yc = R - r cos phi */
    double xc_dd = rb->R * tdd + side * rb->r * (pdd * co - pd * pd * s);
    double yc_dd = rb->r * (pdd * s + pd * pd * co);
    *fn = (rb->Ms + rb->mc) * rb->g + rb->mc * yc_dd;
    *ft = rb->Ms * rb->R * tdd + rb->mc * xc_dd;
}

const char *const planar_variant_names[] = {[PLANAR_CONSISTENT] = "consistent", [PLANAR_THESIS] = "thesis", NULL};

const char *planar_variant_name(PlanarVariant v)
{
    return planar_variant_names[v == PLANAR_THESIS ? PLANAR_THESIS : PLANAR_CONSISTENT];
}

#include "planar.h"

#include <math.h>
#include <string.h>

PlanarCoef planar_coef(const Robot *robot, PlanarVariant variant)
{
    double b = robot->mc * robot->R * robot->r, D = robot->Ic + robot->mc * robot->r * robot->r;
    return (PlanarCoef){
        .b = variant == PLANAR_THESIS ? b : -b,
        .h = robot->mc * robot->g * robot->r,
        .D = D,
        .a = robot->Ms * robot->R * robot->R + robot->Is + robot->Ic + robot->mc * robot->R * robot->R +
             robot->mc * robot->r * robot->r,
        .zeta = robot->zeta,
        .Bc = D,
        .Dg = D,
        .zeta_g = robot->zeta,
    };
}

PlanarCoef planar_coef_core(const Robot *robot, PlanarVariant variant, double r, double Ic, double spin,
                            double zeta_g)
{
    Robot rb = *robot;
    rb.r = r;
    rb.Ic = Ic;
    PlanarCoef c = planar_coef(&rb, variant);
    /* T holds 1/2 Ic (theta_dot + spin gamma_dot)^2: Ic in A as before, spin Ic in B, spin^2 Ic in D */
    double mr2 = robot->mc * r * r;
    c.Bc = mr2 + spin * Ic;
    c.Dg = mr2 + spin * spin * Ic;
    c.zeta_g = zeta_g;
    return c;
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

/* The terms of eqs. (1), (2) of docs/models.md that are not the accelerations': f1, f2 of M a = f,
 * and M's entries, for any core spin. */
static void planar_system(const PlanarCoef *c, const double *x, double tau, double *A, double *B, double *f1,
                          double *f2)
{
    double phi = x[PL_THETA] + x[PL_GAMMA];
    double s = sin(phi), co = cos(phi);
    double td = x[PL_THETA_DOT], gd = x[PL_GAMMA_DOT];
    double C = (td + gd) * (td + gd);
    *A = c->a + 2.0 * c->b * co;
    *B = c->Bc + c->b * co;
    *f1 = c->b * s * C - c->h * s - c->zeta * td;
    *f2 = tau - c->h * s - c->zeta_g * gd;
}

void planar_accel_q(const PlanarCoef *c, const double *x, double tau, double q_theta, double q_gamma,
                    double *theta_dd, double *gamma_dd)
{
    double A, B, f1, f2;
    planar_system(c, x, tau, &A, &B, &f1, &f2);
    f1 += q_theta;
    f2 += q_gamma;
    double inv_E = 1.0 / (A * c->Dg - B * B);
    *theta_dd = (c->Dg * f1 - B * f2) * inv_E;
    *gamma_dd = (A * f2 - B * f1) * inv_E;
}

void planar_residual(const PlanarCoef *c, const double *x, double tau, double theta_dd, double gamma_dd,
                     double *q_theta, double *q_gamma)
{
    double A, B, f1, f2;
    planar_system(c, x, tau, &A, &B, &f1, &f2);
    *q_theta = A * theta_dd + B * gamma_dd - f1;
    *q_gamma = B * theta_dd + c->Dg * gamma_dd - f2;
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

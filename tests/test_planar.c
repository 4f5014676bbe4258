/* The analytic planar model's extra generalized forces (src/planar.c, docs/turning.md section
 * 5.1): planar_accel_q adds forces conjugate to theta and gamma to eqs. (1), (2) of
 * docs/models.md, planar_residual is its inverse (the forces a state needs for given
 * accelerations), and both agree with the drive torque where they must. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>

#include "ode.h"
#include "planar.h"
#include "robot.h"

/* A spread of states: core angles all round, both signs of the rates. */
static void state_of(int i, double x[PL_N])
{
    x[PL_THETA] = 0.7 * i - 3.0;
    x[PL_THETA_DOT] = 2.5 * sin(1.3 * i);
    x[PL_GAMMA] = 1.1 * i + 0.2;
    x[PL_GAMMA_DOT] = -4.0 * cos(0.9 * i);
}

/* No extra force: planar_accel's closed form (docs/models.md 2.5), to rounding; and the thesis's
 * core (spin 1, the robot's Ic) is planar_coef's. */
static void test_accel_q_zero_is_accel(void **state)
{
    (void)state;
    Robot rb = robot_default();
    double worst = 0.0;
    for (int v = 0; v < 2; v++) {
        PlanarCoef c = planar_coef(&rb, (PlanarVariant)v), cc = planar_coef_core(&rb, (PlanarVariant)v, rb.r, rb.Ic, 1.0, rb.zeta);
        assert_true(cc.a == c.a && cc.D == c.D && fabs(cc.Bc - c.Bc) < 1e-16 && fabs(cc.Dg - c.Dg) < 1e-16);
        for (int i = 0; i < 20; i++) {
            double x[PL_N], a0, b0, a1, b1;
            state_of(i, x);
            planar_accel(&c, x, 1.7, &a0, &b0);
            planar_accel_q(&c, x, 1.7, 0.0, 0.0, &a1, &b1);
            worst = fmax(worst, fmax(fabs(a1 - a0), fabs(b1 - b0)) / fmax(1.0, fmax(fabs(a0), fabs(b0))));
        }
    }
    print_message("planar_accel_q without extra forces against planar_accel: %.1e (relative)\n", worst);
    assert_true(worst < 1e-13);
}

static void accel_q_deriv(double t, const double *x, double *dx, void *vctx)
{
    (void)t;
    dx[PL_THETA] = x[PL_THETA_DOT];
    dx[PL_GAMMA] = x[PL_GAMMA_DOT];
    planar_accel_q(vctx, x, 0.0, 0.0, 0.0, &dx[PL_THETA_DOT], &dx[PL_GAMMA_DOT]);
}

/* A core that spins at theta_dot + k gamma_dot (a ball rolling on the outer wall: k = -rho / rc):
 * the equations are Lagrange's for T = T_shell + 1/2 mc |v_c|^2 + 1/2 Ic (theta_dot + k gamma_dot)^2,
 * checked by the energy balance: with no friction and no drive, H = T + V stays put. */
static void test_spinning_core_energy(void **state)
{
    (void)state;
    Robot rb = robot_default();
    rb.zeta = 0.0;
    double Ic = 0.4 * rb.mc * rb.rc * rb.rc, k = -(rb.r + rb.clearance) / rb.rc;
    PlanarCoef c = planar_coef_core(&rb, PLANAR_CONSISTENT, rb.r + rb.clearance, Ic, k, 0.0);
    double x[PL_N] = {0.0, 2.0, 0.3, -1.0}, h = 1e-4;
    double H0 = NAN, drift = 0.0;
    for (int i = 0; i <= 30000; i++) { /* 3 s */
        double phi = x[PL_THETA] + x[PL_GAMMA], co = cos(phi);
        double A = c.a + 2.0 * c.b * co, B = c.Bc + c.b * co, td = x[PL_THETA_DOT], gd = x[PL_GAMMA_DOT];
        double H = 0.5 * (A * td * td + 2.0 * B * td * gd + c.Dg * gd * gd) - c.h * co;
        if (i == 0)
            H0 = H;
        drift = fmax(drift, fabs(H - H0));
        ode_rk4_step(accel_q_deriv, &c, PL_N, 0.0, x, h);
    }
    print_message("ball core (spin %.2f, Ic %.3g kg m^2): energy drift %.1e J of %.4f J over 3 s\n", k, Ic, drift, H0);
    assert_true(drift < 1e-9);
}

/* q_gamma acts as the drive does (Q_gamma = tau); q_theta is a torque on the shell alone: the
 * shell's angle is theta, so a torque T on it does work T dtheta (docs/models.md 2.3).  Checked
 * against the equations written out: M a = f + q. */
static void test_accel_q_is_generalized_force(void **state)
{
    (void)state;
    Robot rb = robot_default();
    double worst = 0.0;
    for (int v = 0; v < 2; v++) {
        PlanarCoef c = planar_coef(&rb, (PlanarVariant)v);
        for (int i = 0; i < 20; i++) {
            double x[PL_N], a, b, ad, bd;
            state_of(i, x);
            planar_accel_q(&c, x, 0.5, 0.0, 2.0, &a, &b);
            planar_accel(&c, x, 2.5, &ad, &bd);
            assert_true(fabs(a - ad) < 1e-12 && fabs(b - bd) < 1e-12);
            double qt = -1.3 + 0.2 * i, qg = 0.8 - 0.1 * i;
            planar_accel_q(&c, x, 0.5, qt, qg, &a, &b);
            double phi = x[PL_THETA] + x[PL_GAMMA], s = sin(phi), co = cos(phi);
            double td = x[PL_THETA_DOT], gd = x[PL_GAMMA_DOT], C = (td + gd) * (td + gd);
            double A = c.a + 2.0 * c.b * co, B = c.D + c.b * co;
            double r1 = A * a + B * b - (c.b * s * C - c.h * s - c.zeta * td + qt);
            double r2 = B * a + c.D * b - (0.5 - c.h * s - c.zeta * gd + qg);
            worst = fmax(worst, fmax(fabs(r1), fabs(r2)));
        }
    }
    print_message("planar_accel_q against M a = f + q: worst residual %.1e N m\n", worst);
    assert_true(worst < 1e-12);
}

/* planar_residual inverts planar_accel_q: the forces it finds give back the accelerations, and
 * the model's own accelerations need none. */
static void test_residual_inverts_accel(void **state)
{
    (void)state;
    Robot rb = robot_default();
    double worst = 0.0, own = 0.0;
    for (int v = 0; v < 2; v++) {
        PlanarCoef c = planar_coef(&rb, (PlanarVariant)v);
        for (int i = 0; i < 20; i++) {
            double x[PL_N], a, b, qt, qg;
            state_of(i, x);
            planar_accel(&c, x, -1.2, &a, &b);
            planar_residual(&c, x, -1.2, a, b, &qt, &qg);
            own = fmax(own, fmax(fabs(qt), fabs(qg)));
            double at = 0.3 * i - 2.0, bt = 5.0 - 0.4 * i;
            planar_residual(&c, x, -1.2, at, bt, &qt, &qg);
            planar_accel_q(&c, x, -1.2, qt, qg, &a, &b);
            worst = fmax(worst, fmax(fabs(a - at), fabs(b - bt)));
        }
    }
    print_message("planar_residual: own accelerations need %.1e N m; round trip %.1e rad/s^2\n", own, worst);
    assert_true(own < 1e-12 && worst < 1e-11);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_accel_q_zero_is_accel),
        cmocka_unit_test(test_spinning_core_energy),
        cmocka_unit_test(test_accel_q_is_generalized_force),
        cmocka_unit_test(test_residual_inverts_accel),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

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

/* No extra force: exactly planar_accel (the one-way models' numbers do not move). */
static void test_accel_q_zero_is_accel(void **state)
{
    (void)state;
    Robot rb = robot_default();
    for (int v = 0; v < 2; v++) {
        PlanarCoef c = planar_coef(&rb, (PlanarVariant)v);
        for (int i = 0; i < 20; i++) {
            double x[PL_N], a0, b0, a1, b1;
            state_of(i, x);
            planar_accel(&c, x, 1.7, &a0, &b0);
            planar_accel_q(&c, x, 1.7, 0.0, 0.0, &a1, &b1);
            assert_true(a0 == a1 && b0 == b1);
        }
    }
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
        cmocka_unit_test(test_accel_q_is_generalized_force),
        cmocka_unit_test(test_residual_inverts_accel),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

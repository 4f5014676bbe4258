/* Physics checks of the analytic planar model and the integrators: invariants, orders of
 * accuracy, cross-integrator agreement, symmetry and the small-oscillation frequency. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "drive.h"
#include "ode.h"
#include "planar.h"
#include "sim.h"

typedef struct Ctx {
    PlanarCoef c;
    Drive drive;
} Ctx;

static void deriv(double t, const double *x, double *dx, void *vctx)
{
    Ctx *ctx = vctx;
    dx[PL_THETA] = x[PL_THETA_DOT];
    dx[PL_GAMMA] = x[PL_GAMMA_DOT];
    planar_accel(&ctx->c, x, drive_eval(&ctx->drive, t), &dx[PL_THETA_DOT], &dx[PL_GAMMA_DOT]);
}

static Ctx make_ctx(PlanarVariant v, double zeta)
{
    Robot r = robot_default();
    r.zeta = zeta;
    Ctx ctx = {.c = planar_coef(&r, v), .drive = {.kind = DRIVE_CONST}};
    return ctx;
}

static void rk4_run(Ctx *ctx, double *x, double T, double h)
{
    long n = lround(T / h);
    for (long i = 0; i < n; i++)
        ode_rk4_step(deriv, ctx, PL_N, (double)i * h, x, h);
}

/* A smooth drive (an Adams STEP up and down) so the solution is smooth and RK4 shows order 4. */
static Ctx smooth_drive_ctx(PlanarVariant v)
{
    Ctx ctx = make_ctx(v, 0.3);
    ctx.drive = (Drive){.kind = DRIVE_STEPS, .nsteps = 2};
    ctx.drive.steps[0] = (DriveStep){0.0, 0.0, 0.5, 2.0};
    ctx.drive.steps[1] = (DriveStep){1.0, 0.0, 1.5, -2.0};
    return ctx;
}

static void test_rk4_order(void **state)
{
    (void)state;
    for (int v = 0; v < 2; v++) {
        Ctx ctx = smooth_drive_ctx((PlanarVariant)v);
        double ref[PL_N] = {0, 0, 0.3, 0};
        OdeAdaptive opt = ode_adaptive_default();
        opt.rtol = 1e-13;
        opt.atol = 1e-14;
        assert_int_equal(ode_dopri5(deriv, &ctx, PL_N, 0.0, 3.0, ref, &opt), 0);
        double err[3];
        const double hs[3] = {0.02, 0.01, 0.005};
        for (int k = 0; k < 3; k++) {
            double x[PL_N] = {0, 0, 0.3, 0};
            rk4_run(&ctx, x, 3.0, hs[k]);
            err[k] = 0;
            for (int i = 0; i < PL_N; i++)
                err[k] = fmax(err[k], fabs(x[i] - ref[i]));
        }
        double r1 = err[0] / err[1], r2 = err[1] / err[2];
        print_message("variant %d: RK4 errors %.3e %.3e %.3e, ratios %.2f %.2f\n", v, err[0], err[1], err[2], r1, r2);
        assert_true(r1 > 13.0 && r1 < 19.0);
        assert_true(r2 > 13.0 && r2 < 19.0);
    }
}

static void test_energy_conserved(void **state)
{
    (void)state;
    for (int v = 0; v < 2; v++) {
        Ctx ctx = make_ctx((PlanarVariant)v, 0.0);
        double x[PL_N] = {0.0, 1.5, 0.8, -2.0};
        double e0 = planar_energy(&ctx.c, x), worst = 0.0;
        for (long i = 0; i < 20000; i++) {
            ode_rk4_step(deriv, &ctx, PL_N, (double)i * 1e-3, x, 1e-3);
            worst = fmax(worst, fabs(planar_energy(&ctx.c, x) - e0));
        }
        print_message("variant %d: E0 = %.6f J, worst drift %.3e (relative %.3e)\n", v, e0, worst, worst / fabs(e0));
        assert_true(worst / fabs(e0) < 1e-9);
        /* the motion is not trivial: the core went round the tube */
        assert_true(fabs(x[PL_GAMMA]) > 1.0);
    }
}

/* dE/dt along the vector field equals the power balance, at arbitrary states: this checks the
 * equations of motion against the energy function term by term. */
static void test_power_balance_pointwise(void **state)
{
    (void)state;
    uint64_t seed = 12345;
    for (int v = 0; v < 2; v++) {
        Ctx ctx = make_ctx((PlanarVariant)v, 0.8);
        ctx.drive.value = 1.7;
        for (int trial = 0; trial < 200; trial++) {
            double x[PL_N], f[PL_N], xp[PL_N], xm[PL_N];
            for (int i = 0; i < PL_N; i++) {
                seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
                x[i] = ((double)(seed >> 11) / 9007199254740992.0 - 0.5) * 8.0;
            }
            deriv(0.0, x, f, &ctx);
            const double eps = 1e-6;
            for (int i = 0; i < PL_N; i++) {
                xp[i] = x[i] + eps * f[i];
                xm[i] = x[i] - eps * f[i];
            }
            double dEdt = (planar_energy(&ctx.c, xp) - planar_energy(&ctx.c, xm)) / (2 * eps);
            double p = planar_power(&ctx.c, x, 1.7);
            assert_true(fabs(dEdt - p) < 1e-6 * (1.0 + fabs(p)));
        }
    }
}

/* Integrated: E(T) - E(0) equals the integral of the power, with drive pulses and friction. */
static void test_power_balance_integrated(void **state)
{
    (void)state;
    Ctx ctx = make_ctx(PLANAR_CONSISTENT, 0.8);
    ctx.drive = (Drive){.kind = DRIVE_PULSE, .value = 3.0, .t_on = 0.0, .t_off = 1.0};
    double x[PL_N] = {0};
    double h = 1e-4, work = 0.0, drive_work = 0.0, e0 = planar_energy(&ctx.c, x);
    for (long i = 0; i < 15000; i++) {
        double t = (double)i * h;
        /* Simpson on the step: power at the ends and the middle (RK4 reaches it to O(h^4)) */
        double tau = drive_eval(&ctx.drive, t + 0.5 * h);
        Ctx held = ctx;
        held.drive = (Drive){.kind = DRIVE_CONST, .value = tau};
        double p0 = planar_power(&ctx.c, x, tau);
        double xm[PL_N];
        memcpy(xm, x, sizeof xm);
        ode_rk4_step(deriv, &held, PL_N, t, xm, 0.5 * h);
        double pm = planar_power(&ctx.c, xm, tau);
        ode_rk4_step(deriv, &held, PL_N, t, x, h);
        double p1 = planar_power(&ctx.c, x, tau);
        work += h / 6.0 * (p0 + 4.0 * pm + p1);
        drive_work += h * tau * xm[PL_GAMMA_DOT];
    }
    double de = planar_energy(&ctx.c, x) - e0;
    print_message("E(1.5) - E(0) = %.9f J, integral of power = %.9f J (drive work %.4f J)\n", de, work,
                  drive_work);
    assert_true(fabs(de - work) < 1e-7);
    assert_true(drive_work > 1.0 && drive_work - de > 0.5); /* the drive worked and friction took a share */
}

static void test_rk4_matches_dopri5(void **state)
{
    (void)state;
    for (int v = 0; v < 2; v++) {
        Ctx ctx = make_ctx((PlanarVariant)v, 0.0);
        ctx.drive = (Drive){.kind = DRIVE_PULSE, .value = 1.0, .t_on = 0.0, .t_off = 1.0};
        double a[PL_N] = {0}, b[PL_N] = {0};
        OdeAdaptive opt = ode_adaptive_default();
        opt.rtol = 1e-12;
        opt.atol = 1e-13;
        /* the pulse ends on a step boundary: integrate the two smooth pieces separately */
        for (int piece = 0; piece < 2; piece++) {
            double t0 = piece ? 1.0 : 0.0, t1 = piece ? 5.0 : 1.0;
            Ctx held = ctx;
            held.drive = (Drive){.kind = DRIVE_CONST, .value = piece ? 0.0 : 1.0};
            assert_int_equal(ode_dopri5(deriv, &held, PL_N, t0, t1, b, &opt), 0);
            long n = lround((t1 - t0) / 1e-3);
            for (long i = 0; i < n; i++)
                ode_rk4_step(deriv, &held, PL_N, t0 + (double)i * 1e-3, a, 1e-3);
        }
        print_message("variant %d: theta rk4 %.12f dopri5 %.12f (%ld steps, %ld rejected)\n", v, a[0], b[0],
                      opt.steps, opt.rejected);
        assert_true(fabs(a[PL_THETA] - b[PL_THETA]) < 1e-8);
        assert_true(fabs(a[PL_GAMMA] - b[PL_GAMMA]) < 1e-8);
        assert_true(opt.steps > 50);
    }
}

static void test_dopri5_tolerance_scaling(void **state)
{
    (void)state;
    /* error falls as the tolerance falls, and the run lands on t1 exactly */
    Ctx ctx = smooth_drive_ctx(PLANAR_CONSISTENT);
    double ref[PL_N] = {0, 0, 0.3, 0};
    OdeAdaptive o = ode_adaptive_default();
    o.rtol = 1e-13;
    o.atol = 1e-14;
    ode_dopri5(deriv, &ctx, PL_N, 0.0, 3.0, ref, &o);
    double prev = 1e9;
    for (double tol = 1e-5; tol >= 1e-10; tol *= 1e-1) {
        double x[PL_N] = {0, 0, 0.3, 0};
        OdeAdaptive opt = ode_adaptive_default();
        opt.rtol = tol;
        opt.atol = tol * 1e-2;
        assert_int_equal(ode_dopri5(deriv, &ctx, PL_N, 0.0, 3.0, x, &opt), 0);
        double err = fabs(x[PL_THETA] - ref[PL_THETA]);
        assert_true(err < 1e3 * tol);
        assert_true(err < prev);
        prev = err;
    }
}

/* The model is symmetric under x -> -x: reversing the drive mirrors the motion exactly. */
static void test_mirror_symmetry(void **state)
{
    (void)state;
    for (int v = 0; v < 2; v++) {
        Ctx p = make_ctx((PlanarVariant)v, 0.8), m = p;
        p.drive = (Drive){.kind = DRIVE_PULSE, .value = 2.0, .t_on = 0.0, .t_off = 1.0};
        m.drive = (Drive){.kind = DRIVE_PULSE, .value = -2.0, .t_on = 0.0, .t_off = 1.0};
        double a[PL_N] = {0}, b[PL_N] = {0};
        rk4_run(&p, a, 5.0, 1e-3);
        rk4_run(&m, b, 5.0, 1e-3);
        for (int i = 0; i < PL_N; i++)
            assert_true(fabs(a[i] + b[i]) < 1e-12 * (1 + fabs(a[i])));
        assert_true(fabs(a[PL_THETA]) > 0.1);
    }
}

/* The sign of b is the erratum: the consistent model rolls away from the raised core's side
 * (tau > 0 -> theta_dot < 0 at first) and the two variants part ways. */
static void test_variants_differ(void **state)
{
    (void)state;
    Ctx c = make_ctx(PLANAR_CONSISTENT, 0.0), t = make_ctx(PLANAR_THESIS, 0.0);
    double x[PL_N] = {0}, dx[PL_N];
    c.drive.value = t.drive.value = 1.0;
    deriv(0.0, x, dx, &c);
    assert_true(dx[PL_THETA_DOT] < 0.0 && dx[PL_GAMMA_DOT] > 0.0);
    /* from rest theta'' = -(B/E) tau with B = D -+ b: the variants' kicks differ by (D-b)/(D+b) */
    double dt_[PL_N];
    deriv(0.0, x, dt_, &t);
    double bb = fabs(c.c.b), D = c.c.D;
    assert_true(fabs(dx[PL_THETA_DOT] / dt_[PL_THETA_DOT] - (D - bb) / (D + bb)) < 1e-12);
    c.drive = t.drive = (Drive){.kind = DRIVE_PULSE, .value = 1.0, .t_on = 0.0, .t_off = 1.0};
    double a[PL_N] = {0}, b[PL_N] = {0};
    rk4_run(&c, a, 5.0, 1e-3);
    rk4_run(&t, b, 5.0, 1e-3);
    print_message("theta(5): consistent %.4f, thesis %.4f; gamma(5): %.4f, %.4f\n", a[0], b[0], a[2], b[2]);
    assert_true(fabs(a[PL_GAMMA] - b[PL_GAMMA]) > 0.05);
}

/* Small oscillations about phi = 0: the rolling mode is free, the swing has
 * omega^2 = h u' M^-1 u with u = (1, 1), M the mass matrix at rest. */
static void test_small_oscillation_frequency(void **state)
{
    (void)state;
    for (int v = 0; v < 2; v++) {
        Ctx ctx = make_ctx((PlanarVariant)v, 0.0);
        const PlanarCoef *k = &ctx.c;
        double m11 = k->a + 2 * k->b, m12 = k->D + k->b, m22 = k->D;
        double det = m11 * m22 - m12 * m12;
        double w2 = k->h * (m22 - 2 * m12 + m11) / det;
        double period = 2 * M_PI / sqrt(w2);
        double x[PL_N] = {0, 0, 1e-4, 0};
        double h = 1e-4, t = 0, last_cross = -1, first_cross = -1;
        int crossings = 0;
        double prev = x[PL_THETA_DOT] + x[PL_GAMMA_DOT];
        while (crossings < 9) {
            ode_rk4_step(deriv, &ctx, PL_N, t, x, h);
            t += h;
            double phid = x[PL_THETA_DOT] + x[PL_GAMMA_DOT];
            if (prev < 0 && phid >= 0) {
                double tc = t - h * phid / (phid - prev);
                if (first_cross < 0)
                    first_cross = tc;
                last_cross = tc;
                crossings++;
            }
            prev = phid;
        }
        double measured = (last_cross - first_cross) / (crossings - 1);
        print_message("variant %d: small-swing period %.6f s (linear theory %.6f s)\n", v, measured, period);
        assert_true(fabs(measured - period) < 1e-4 * period);
    }
}

/* theta drops out of the equations once phi is the other coordinate, so its momentum obeys
 * d/dt [J theta_dot + b cos(phi) phi_dot] = -tau - zeta (theta_dot - gamma_dot), J = Ms R^2 + Is + mc R^2:
 * J theta_dot + b cos(phi) phi_dot + zeta (theta - gamma) = -integral of tau, in both variants
 * with each variant's sign of b. */
static void test_rolling_momentum_balance(void **state)
{
    (void)state;
    Robot rb = robot_default();
    double J = rb.Ms * rb.R * rb.R + rb.Is + rb.mc * rb.R * rb.R;
    for (int v = 0; v < 2; v++) {
        Ctx ctx = make_ctx((PlanarVariant)v, 0.8);
        double x[PL_N] = {0}, impulse = 0.0, worst = 0.0;
        for (long i = 0; i < 6000; i++) {
            double t = (double)i * 1e-3;
            double tau = t < 1.0 ? 2.0 : 0.0;
            Ctx held = ctx;
            held.drive = (Drive){.kind = DRIVE_CONST, .value = tau};
            ode_rk4_step(deriv, &held, PL_N, t, x, 1e-3);
            impulse += tau * 1e-3;
            double phi = x[PL_THETA] + x[PL_GAMMA], phid = x[PL_THETA_DOT] + x[PL_GAMMA_DOT];
            double p = J * x[PL_THETA_DOT] + ctx.c.b * cos(phi) * phid + 0.8 * (x[PL_THETA] - x[PL_GAMMA]);
            worst = fmax(worst, fabs(p + impulse));
        }
        print_message("variant %d: rolling momentum balance holds to %.2e N m s\n", v, worst);
        assert_true(worst < 1e-9);
    }
}

static void test_adams_step(void **state)
{
    (void)state;
    assert_true(drive_adams_step(-1, 0, 2, 1, 5) == 2);
    assert_true(drive_adams_step(0, 0, 2, 1, 5) == 2);
    assert_true(drive_adams_step(1, 0, 2, 1, 5) == 5);
    assert_true(fabs(drive_adams_step(0.5, 0, 2, 1, 5) - 3.5) < 1e-15);
    /* C1: zero slope at both ends, monotone between */
    double e = 1e-6;
    assert_true(fabs(drive_adams_step(e, 0, 2, 1, 5) - 2) < 1e-10);
    assert_true(fabs(drive_adams_step(1 - e, 0, 2, 1, 5) - 5) < 1e-10);
    double prev = 2;
    for (int i = 1; i <= 100; i++) {
        double y = drive_adams_step(i / 100.0, 0, 2, 1, 5);
        assert_true(y >= prev);
        prev = y;
    }
    Drive d = {.kind = DRIVE_STEPS, .nsteps = 2};
    d.steps[0] = (DriveStep){0, 0, 1, 1};
    d.steps[1] = (DriveStep){2, 0, 3, -1};
    assert_true(drive_eval(&d, 1.5) == 1.0 && drive_eval(&d, 3.5) == 0.0);
    Drive p = {.kind = DRIVE_PULSE, .value = 2, .t_on = 1, .t_off = 2};
    assert_true(drive_eval(&p, 0.999) == 0 && drive_eval(&p, 1.0) == 2 && drive_eval(&p, 2.0) == 0);
}

/* Through the simulation: a held pulse gives the same state whatever rounding t carries, and
 * the same run gives the same bits. */
static void test_sim_determinism_and_pulse(void **state)
{
    (void)state;
    char err[256];
    double out[2][PL_N];
    for (int k = 0; k < 2; k++) {
        Sim sim;
        assert_int_equal(sim_init(&sim, err, sizeof err), 0);
        assert_int_equal(sim_set_model(&sim, "analytic", err, sizeof err), 0);
        sim.drive = (Drive){.kind = DRIVE_PULSE, .value = 1.0, .t_on = 0.0, .t_off = 1.0};
        assert_int_equal(sim_run(&sim, 20.0, err, sizeof err), SIM_OK);
        assert_true(fabs(sim.t - 20.0) < 1e-12);
        assert_int_equal(sim.steps, 20000);
        memcpy(out[k], sim.q, sizeof sim.q);
        sim_free(&sim);
    }
    assert_memory_equal(out[0], out[1], sizeof out[0]);
    /* the pulse delivered exactly 1 s of torque: compare with a direct RK4 of the pieces */
    Ctx ctx = make_ctx(PLANAR_CONSISTENT, 0.8);
    ctx.drive.value = 1.0;
    double x[PL_N] = {0};
    rk4_run(&ctx, x, 1.0, 1e-3);
    ctx.drive.value = 0.0;
    for (long i = 0; i < 19000; i++)
        ode_rk4_step(deriv, &ctx, PL_N, 1.0 + (double)i * 1e-3, x, 1e-3);
    for (int i = 0; i < PL_N; i++)
        assert_true(fabs(x[i] - out[0][i]) < 1e-12);
}

/* The floor force the analytic model needs (columns fn, ft): at rest the weight and no friction;
 * in motion Newton's law for shell and core, checked against second differences of the
 * simulated positions (x, xc, yc) on both variants; and the once-per-run warnings: the thesis's
 * Fig 4.6b drive (6 N m for 1 s) needs the floor to pull and to grip beyond mu_floor, each said
 * once with its time; the 1 N m pulse of Fig 4.4 needs neither; a reset lets them come again. */
static void sim_sample_at(Sim *sim, TmSample *s)
{
    char err[256];
    assert_int_equal(sim_step(sim, err, sizeof err), SIM_OK);
    sim_sample(sim, s);
}

static void test_floor_force_and_warnings(void **state)
{
    (void)state;
    char err[256], text[WARN_TEXT];
    Sim sim;
    assert_int_equal(sim_init(&sim, err, sizeof err), 0);
    assert_int_equal(sim_set_model(&sim, "analytic", err, sizeof err), 0);
    TmSample s[3];
    sim_sample(&sim, &s[0]);
    const Robot *rb = &sim.robot;
    assert_true(fabs(s[0].v[TM_FN] - (rb->Ms + rb->mc) * rb->g) < 1e-12 && s[0].v[TM_FT] == 0.0);
    for (int variant = 0; variant < 2; variant++) {
        assert_int_equal(sim_reset(&sim, err, sizeof err), 0);
        assert_int_equal(sim_set(&sim, "variant", variant ? "thesis" : "consistent", err, sizeof err), 0);
        assert_int_equal(sim_set(&sim, "zeta", "0.3", err, sizeof err), 0);
        sim.drive = (Drive){.kind = DRIVE_CONST, .value = 2.0};
        double dt = sim.cfg.dt, worst_n = 0.0, worst_t = 0.0, big = 0.0;
        sim_sample_at(&sim, &s[0]);
        sim_sample_at(&sim, &s[1]);
        for (int i = 0; i < 3000; i++) {
            sim_sample_at(&sim, &s[2]);
            /* the shell and the core: second differences of their positions */
            double ax = (s[2].v[TM_X] - 2.0 * s[1].v[TM_X] + s[0].v[TM_X]) / (dt * dt);
            double axc = (s[2].v[TM_XC] - 2.0 * s[1].v[TM_XC] + s[0].v[TM_XC]) / (dt * dt);
            double ayc = (s[2].v[TM_YC] - 2.0 * s[1].v[TM_YC] + s[0].v[TM_YC]) / (dt * dt);
            double ft = rb->Ms * ax + rb->mc * axc, fn = (rb->Ms + rb->mc) * rb->g + rb->mc * ayc;
            worst_t = fmax(worst_t, fabs(ft - s[1].v[TM_FT]));
            worst_n = fmax(worst_n, fabs(fn - s[1].v[TM_FN]));
            big = fmax(big, fabs(s[1].v[TM_FT]));
            s[0] = s[1], s[1] = s[2];
        }
        print_message("%s, 2 N m for 3 s: fn, ft against Newton on second differences of x, xc, yc: %.1e N, %.1e N "
                      "(|ft| up to %.2f N)\n", variant ? "thesis" : "consistent", worst_n, worst_t, big);
        assert_true(worst_n < 1e-4 && worst_t < 1e-4 && big > 1.0);
        assert_false(warn_take(&sim.warn, text, sizeof text)); /* 2 N m: on the floor, within mu_floor */
    }
    /* Fig 4.6b: 6 N m for 1 s, no friction */
    assert_int_equal(sim_set(&sim, "variant", "consistent", err, sizeof err), 0);
    for (int pass = 0; pass < 2; pass++) {
        assert_int_equal(sim_reset(&sim, err, sizeof err), 0);
        assert_int_equal(sim_set(&sim, "zeta", "0", err, sizeof err), 0);
        sim.drive = (Drive){.kind = DRIVE_PULSE, .value = 6.0, .t_on = 0.0, .t_off = 1.0};
        double t_pull = -1.0, t_slip = -1.0, most_down = 0.0;
        long rows = 0, pulling = 0;
        for (int i = 0; i < 10000; i++) {
            sim_sample_at(&sim, &s[0]);
            rows++;
            pulling += s[0].v[TM_FN] < 0.0;
            most_down = fmin(most_down, s[0].v[TM_FN]);
            if (t_pull < 0.0 && s[0].v[TM_FN] < 0.0)
                t_pull = sim.t;
            if (t_slip < 0.0 && fabs(s[0].v[TM_FT]) > rb->mu_floor * s[0].v[TM_FN])
                t_slip = sim.t;
        }
        char want[64];
        assert_int_equal(warn_take(&sim.warn, text, sizeof text), 1);
        snprintf(want, sizeof want, "t = %.6g s: ", t_slip);
        assert_true(strncmp(text, want, strlen(want)) == 0 && strstr(text, "slip"));
        assert_int_equal(warn_take(&sim.warn, text, sizeof text), 1);
        snprintf(want, sizeof want, "t = %.6g s: ", t_pull);
        assert_true(strncmp(text, want, strlen(want)) == 0 && strstr(text, "pull"));
        assert_int_equal(warn_take(&sim.warn, text, sizeof text), 0); /* once per run */
        print_message("Fig 4.6b drive: fn < 0 in %.0f %% of the steps, down to %.0f N; warned at t = %g s (slip) and "
                      "%g s (pull)\n", 100.0 * pulling / rows, most_down, t_slip, t_pull);
        assert_true(most_down < -400.0 && pulling > rows / 3);
    }
    /* Fig 4.4: 1 N m for 1 s, default friction: no warning */
    assert_int_equal(sim_reset(&sim, err, sizeof err), 0);
    assert_int_equal(sim_set(&sim, "zeta", "0.8", err, sizeof err), 0);
    sim.drive = (Drive){.kind = DRIVE_PULSE, .value = 1.0, .t_on = 0.0, .t_off = 1.0};
    assert_int_equal(sim_run(&sim, 10.0, err, sizeof err), SIM_OK);
    assert_int_equal(warn_take(&sim.warn, text, sizeof text), 0);
    sim_free(&sim);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rk4_order),
        cmocka_unit_test(test_energy_conserved),
        cmocka_unit_test(test_power_balance_pointwise),
        cmocka_unit_test(test_power_balance_integrated),
        cmocka_unit_test(test_rk4_matches_dopri5),
        cmocka_unit_test(test_dopri5_tolerance_scaling),
        cmocka_unit_test(test_mirror_symmetry),
        cmocka_unit_test(test_variants_differ),
        cmocka_unit_test(test_small_oscillation_frequency),
        cmocka_unit_test(test_rolling_momentum_balance),
        cmocka_unit_test(test_adams_step),
        cmocka_unit_test(test_sim_determinism_and_pulse),
        cmocka_unit_test(test_floor_force_and_warnings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

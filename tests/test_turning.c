/* The analytic 3D turning model (src/turning.c, docs/turning.md): energy, symmetry, the planar
 * limit, the small-lean closed form of steady turns, the axle-end turn, the coupling API, the
 * turner tube's geometry, its dams, ends and junctions, and the hook into the simulation. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "coupling.h"
#include "gaits.h"
#include "ode.h"
#include "planar.h"
#include "sim.h"
#include "turning.h"

#define DEG (180.0 / M_PI)

static void step_ok(TurnModel *m, const Robot *rb, double dt, const TurnInputs *in)
{
    char err[256];
    if (turn_step(m, rb, dt, in, err, sizeof err) != 0)
        fail_msg("turn_step: %s", err);
}

static TurnInputs torque_inputs(TurnerMode mode, TurnPath path, double s)
{
    TurnInputs in = turn_inputs_default();
    in.fwd = TURN_FWD_TORQUE;
    in.turner = mode;
    in.path = path;
    in.hold_s = s;
    return in;
}

/* A model whose turner core is free on the given path at coordinate xi. */
static void free_turner(TurnModel *m, TurnPath path, double xi, double xi_dot)
{
    m->path = path;
    m->held = false;
    m->x[TS_U] = xi;
    m->x[TS_U_DOT] = xi_dot;
}

/* ---- planar limit ------------------------------------------------------------------------ */

typedef struct PlanarRun {
    PlanarCoef c;
    double tau;
} PlanarRun;

static void planar_deriv(double t, const double *x, double *dx, void *vctx)
{
    (void)t;
    PlanarRun *p = vctx;
    dx[PL_THETA] = x[PL_THETA_DOT];
    dx[PL_GAMMA] = x[PL_GAMMA_DOT];
    planar_accel(&p->c, x, p->tau, &dx[PL_THETA_DOT], &dx[PL_GAMMA_DOT]);
}

/* No turner mass, same drive: the 3D model is the consistent planar model.  Its rolling angle
 * is X / R (no slip) and its forwarder core angle gamma. */
static void test_planar_limit(void **state)
{
    (void)state;
    for (int z = 0; z < 2; z++) {
        for (int v = 0; v < 2; v++) {
            Robot rb = robot_default();
            rb.mt = 0.0;
            rb.zeta = z ? 0.8 : 0.0;
            double tau0 = v ? 6.0 : 1.0; /* 6 N m throws the core over the top */
            TurnModel m;
            turn_init(&m, &rb);
            TurnInputs in = torque_inputs(TURNER_HOLD, TURN_PATH_GB, 0.0);
            PlanarRun p = {.c = planar_coef(&rb, PLANAR_CONSISTENT)};
            double q[PL_N] = {0}, worst = 0.0, worst_g = 0.0, worst_w = 0.0;
            for (int i = 0; i < 5000; i++) {
                in.tau = p.tau = i < 1000 ? tau0 : 0.0;
                step_ok(&m, &rb, 1e-3, &in);
                ode_rk4_step(planar_deriv, &p, PL_N, 0.0, q, 1e-3);
                worst = fmax(worst, fabs(m.x[TS_X] / rb.R - q[PL_THETA]));
                worst_g = fmax(worst_g, fabs(m.x[TS_GAMMA] - q[PL_GAMMA]));
                worst_w = fmax(worst_w, fabs(m.x[TS_WY] - q[PL_THETA_DOT]));
            }
            print_message("planar limit, tau %g for 1 s, zeta %.1f: theta(5 s) %.9f (planar %.9f), max |dtheta| %.2e, "
                          "|dgamma| %.2e, |dtheta_dot| %.2e\n",
                          tau0, rb.zeta, m.x[TS_X] / rb.R, q[PL_THETA], worst, worst_g, worst_w);
            assert_true(worst < 1e-6);
            assert_true(worst_g < 1e-6);
            assert_true(fabs(m.x[TS_Y]) < 1e-12 && fabs(m.heading) < 1e-12);
        }
    }
}

/* ---- energy ------------------------------------------------------------------------------ */

static void test_energy_conserved(void **state)
{
    (void)state;
    Robot rb = robot_default();
    rb.zeta = 0.0;
    rb.mu_drill = 0.0;
    struct {
        const char *what;
        TurnerMode mode;
        TurnPath path;
        double s;
        bool ball; /* the forwarder core a ball rolling on the tube's outer wall (turn_core_ball) */
    } cases[] = {
        {"turner core free on the MM (sloshing)", TURNER_FREE, TURN_PATH_MM, 0.0, false},
        {"turner core held at the right axle end", TURNER_HOLD, TURN_PATH_GB, -0.317, false},
        {"turner core held on the MM, off the axle", TURNER_HOLD, TURN_PATH_MM, 0.3, false},
        {"turner core free on the MM, forwarder core a rolling ball", TURNER_FREE, TURN_PATH_MM, 0.0, true},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        TurnModel m;
        turn_init(&m, &rb);
        turn_core_ball(&m, &rb, cases[c].ball);
        TurnInputs in = torque_inputs(cases[c].mode, cases[c].path, cases[c].s);
        if (cases[c].mode == TURNER_FREE)
            free_turner(&m, cases[c].path, cases[c].path == TURN_PATH_MM ? 0.7 : 0.1, 0.5);
        else
            turn_place_turner(&m, &rb, cases[c].path, cases[c].s, true, TURN_FWD_TORQUE);
        /* rolling, with a sideways spin and the forwarder core swinging: a wobbling, turning ball */
        m.x[TS_WY] = 2.0, m.x[TS_WX] = 0.3, m.x[TS_WZ] = 0.2;
        m.x[TS_GAMMA] = 0.4;
        double E0 = turn_energy(&m, &rb), worst = 0.0;
        for (int i = 0; i < 10000; i++) {
            step_ok(&m, &rb, 1e-3, &in);
            worst = fmax(worst, fabs(turn_energy(&m, &rb) - E0));
        }
        TurnOutputs o;
        turn_outputs(&m, &rb, &o);
        print_message("energy, %s: E0 = %.6f J, max |E - E0| over 10 s = %.2e J (relative %.2e); "
                      "heading %.3f rad, lean %.3f rad at the end\n",
                      cases[c].what, E0, worst, worst / fabs(E0), o.heading, o.lean);
        assert_true(fabs(E0) > 0.5);
        assert_true(worst / fabs(E0) < 1e-8);
    }
    /* Free on the GB the core slides to an end and stops there, a plastic impact: conserved up
     * to it, lower after it. */
    TurnModel m;
    turn_init(&m, &rb);
    free_turner(&m, TURN_PATH_GB, 0.1, 0.5);
    m.x[TS_WY] = 2.0, m.x[TS_WX] = 0.3, m.x[TS_WZ] = 0.2;
    TurnInputs in = torque_inputs(TURNER_FREE, TURN_PATH_GB, 0.0);
    double E0 = turn_energy(&m, &rb), worst = 0.0, E = E0;
    int i = 0;
    for (; i < 10000 && !m.held; i++) {
        worst = fmax(worst, fabs(E - E0));
        step_ok(&m, &rb, 1e-3, &in);
        E = turn_energy(&m, &rb);
    }
    print_message("energy, turner core free on the GB: max |E - E0| %.2e J until it hits an end at %.3f s, then "
                  "%.4f J lost in the impact\n", worst, 1e-3 * i, E0 - E);
    assert_true(m.held && worst / fabs(E0) < 1e-8 && E < E0 - 1e-4);
}

/* E(t) - E(0) equals the work of drive, push and friction (rolling, drilling, tube). */
static void test_power_balance(void **state)
{
    (void)state;
    Robot rb = robot_default();
    rb.zeta = 0.3;
    rb.zeta_d = 0.1;
    rb.mu_drill = 0.0; /* Coulomb's stick and slip: test_coulomb_drilling */
    TurnModel m;
    turn_init(&m, &rb);
    free_turner(&m, TURN_PATH_MM, 0.5, 0.0);
    m.x[TS_WY] = 1.5, m.x[TS_WX] = 0.2;
    TurnInputs in = torque_inputs(TURNER_PUSH, TURN_PATH_MM, 0.0);
    const double h = 1e-3;
    double E0 = turn_energy(&m, &rb), W = 0.0, worst = 0.0;
    for (int i = 0; i < 4000; i++) {
        in.tau = sin(1.3 * i * h);
        in.push_N = 2.0 * cos(0.7 * i * h);
        /* Simpson on the step: power at the start, middle and end (the inputs are held) */
        TurnModel mid = m;
        double p0 = turn_power(&m, &rb, &in);
        step_ok(&mid, &rb, 0.5 * h, &in);
        double pm = turn_power(&mid, &rb, &in);
        step_ok(&m, &rb, h, &in);
        double p1 = turn_power(&m, &rb, &in);
        W += h / 6.0 * (p0 + 4.0 * pm + p1);
        worst = fmax(worst, fabs(turn_energy(&m, &rb) - E0 - W));
    }
    print_message("power balance over 4 s (drive, push, rolling, drilling and tube friction): "
                  "work %.6f J, max |E - E0 - W| = %.2e J\n", W, worst);
    assert_true(fabs(W) > 0.1);
    assert_true(worst < 1e-7);
}

/* Coulomb drilling friction (mu_drill): a free spin about the vertical stops at a constant rate
 * tau / J_zz and stays stopped; the energy lost is tau times the angle turned; a slow internal
 * motion leaves the shell stuck (the torque the contact gives stays below the limit); a fast one
 * breaks it loose and the contact gives exactly the limit. */
static void test_coulomb_drilling(void **state)
{
    (void)state;
    Robot rb = robot_default();
    rb.zeta = 0.0;
    const double tau = rb.mu_drill * (rb.Ms + rb.mc + rb.mt) * rb.g, J = rb.Is + rb.Ic, w0 = 1.0;
    TurnModel m;
    turn_init(&m, &rb);
    m.x[TS_WZ] = w0;
    TurnInputs in = torque_inputs(TURNER_HOLD, TURN_PATH_GB, 0.0);
    double E0 = turn_energy(&m, &rb), t_stop = J * w0 / tau, worst_rate = 0.0, t = 0.0, t_seen = -1.0;
    const double h = 1e-3;
    while (t < t_stop + 1.0) {
        double w_before = m.x[TS_WZ];
        step_ok(&m, &rb, h, &in);
        t += h;
        if (m.x[TS_WZ] > 0.0)
            worst_rate = fmax(worst_rate, fabs((w_before - m.x[TS_WZ]) / h - tau / J));
        else if (t_seen < 0.0)
            t_seen = t;
    }
    double psi = m.heading, dE = turn_energy(&m, &rb) - E0;
    print_message("Coulomb drilling, limit %.4f N m: spin-down at %.6f rad/s^2 (tau/J %.6f, worst step %.1e), stopped "
                  "at %.3f s (J w0 / tau %.3f), turned %.6f rad (J w0^2 / 2 tau %.6f), energy %.3e J (-tau psi %.3e)\n",
                  tau, tau / J, tau / J, worst_rate, t_seen, t_stop, psi, J * w0 * w0 / (2.0 * tau), dE, -tau * psi);
    assert_true(tau > 0.04 && tau < 0.06);
    assert_true(worst_rate < 1e-9 * tau / J);
    assert_true(fabs(t_seen - t_stop) <= h + 1e-12 && m.x[TS_WZ] == 0.0);
    assert_true(fabs(psi / (J * w0 * w0 / (2.0 * tau)) - 1.0) < 1e-3);
    assert_true(fabs(dE + tau * psi) < 1e-6 * fabs(dE));
    /* a slow push along the MM: stuck; the torque it needs is below the limit */
    turn_init(&m, &rb);
    turn_place_turner(&m, &rb, TURN_PATH_MM, 0.0, false, TURN_FWD_TORQUE);
    TurnInputs push = torque_inputs(TURNER_PUSH, TURN_PATH_MM, 0.0);
    push.push_N = 0.1;
    double most = 0.0;
    for (int i = 0; i < 500; i++) {
        step_ok(&m, &rb, h, &push);
        assert_true(m.x[TS_WZ] == 0.0);
        most = fmax(most, fabs(m.drill_torque));
    }
    print_message("  0.1 N push along the MM for 0.5 s: stuck, the contact gives up to %.4f N m\n", most);
    assert_true(most > 0.1 * tau && most <= tau);
    /* a hard one: it breaks loose at once, the contact gives exactly the limit */
    push.push_N = 20.0;
    step_ok(&m, &rb, h, &push);
    print_message("  20 N push: slips, spin %.4f rad/s, contact torque %.6f N m\n", m.x[TS_WZ], m.drill_torque);
    assert_true(m.x[TS_WZ] != 0.0 && fabs(fabs(m.drill_torque) - tau) < 1e-15);
    assert_true(m.x[TS_WZ] * m.drill_torque < 0.0);
}

/* A coupled turn (model analytic, 3 rad/s, turner core held at d = 0.1 m, no rolling resistance,
 * from an upright start) with the contact always stuck (mu_drill 0.1) records the torque the
 * contact must hold, step by step; its largest is H.  Then with the limit mu_drill m g set a
 * little above H the contact never slips and the run is the stuck one; set at a fraction of H it
 * slips first in the step the stuck run needed more than the limit (not later), gives exactly the
 * limit while it slips, and really spins (mrad/s to 0.1 rad/s). */
static void coupled_turn_drill(const char *coupling, double mu_drill, long n, double *held, double *wz, double *lean)
{
    Sim sim;
    char err[256], buf[32];
    assert_int_equal(sim_init(&sim, err, sizeof err), 0);
    assert_int_equal(sim_set_model(&sim, "analytic", err, sizeof err), 0);
    assert_int_equal(sim_set(&sim, "coupling", coupling, err, sizeof err), 0);
    assert_int_equal(sim_set(&sim, "zeta", "0", err, sizeof err), 0);
    snprintf(buf, sizeof buf, "%.17g", mu_drill);
    assert_int_equal(sim_set(&sim, "mu_drill", buf, err, sizeof err), 0);
    assert_int_equal(sim_set_state(&sim, "theta_dot", 3.0, err, sizeof err), 0);
    assert_int_equal(sim_set_state(&sim, "gamma_dot", -3.0, err, sizeof err), 0);
    assert_int_equal(sim_turner(&sim, TURNER_HOLD, TURN_PATH_GB, 0.1, NAN, err, sizeof err), 0);
    for (long i = 0; i < n; i++) {
        assert_int_equal(sim_step(&sim, err, sizeof err), SIM_OK);
        held[i] = sim.turn.drill_torque;
        wz[i] = sim.turn.x[TS_WZ];
        TurnOutputs o;
        turn_outputs(&sim.turn, &sim.robot, &o);
        lean[i] = o.lean;
    }
    sim_free(&sim);
}

static void drilling_slips_at_its_limit(const char *coupling);

static void test_drilling_slips_at_its_limit(void **state)
{
    (void)state;
    for (int two = 0; two < 2; two++)
        drilling_slips_at_its_limit(two ? "two-way" : "one-way");
}

static void drilling_slips_at_its_limit(const char *coupling)
{
    enum { N = 20000 }; /* 20 s */
    static double held[N], wz[N], lean[N], h2[N], w2[N], l2[N];
    Robot rb = robot_default();
    const double W = (rb.Ms + rb.mc + rb.mt) * rb.g;
    coupled_turn_drill(coupling, 0.1, N, held, wz, lean);
    double H = 0.0;
    for (int i = 0; i < N; i++) {
        assert_true(wz[i] == 0.0);
        H = fmax(H, fabs(held[i]));
    }
    print_message("%s coupled turn, d = 0.1 m, 3 rad/s, always stuck: the contact holds up to H = %.5f N m (the "
                  "default limit %.5f N m)\n", coupling, H, rb.mu_drill * W);
    assert_true(H > rb.mu_drill * W); /* the default limit lets it slip in this turn */
    /* just above H: never slips, the same run to the last bit */
    coupled_turn_drill(coupling, 1.001 * H / W, N, h2, w2, l2);
    for (int i = 0; i < N; i++)
        assert_true(w2[i] == 0.0 && l2[i] == lean[i]);
    const double fr[] = {0.9, 0.5};
    for (int j = 0; j < 2; j++) {
        double limit = fr[j] * H / W * W;
        coupled_turn_drill(coupling, fr[j] * H / W, N, h2, w2, l2);
        int first_need = -1, first_slip = -1, slipping = 0, at_limit = 0;
        double most = 0.0;
        for (int i = 0; i < N; i++) {
            if (first_need < 0 && fabs(held[i]) > limit)
                first_need = i;
            if (first_slip < 0 && w2[i] != 0.0)
                first_slip = i;
            if (w2[i] != 0.0) {
                slipping++;
                at_limit += fabs(fabs(h2[i]) - limit) < 1e-12 * limit;
            }
            assert_true(fabs(h2[i]) <= limit * (1.0 + 1e-12)); /* never beyond the Coulomb bound */
            most = fmax(most, fabs(w2[i]));
        }
        print_message("  limit %.2f H: the stuck run needs more first at step %d, this one slips first at step %d; "
                      "slipping %.1f %% of the steps (%.1f %% of them at exactly the limit), spin up to %.4f rad/s\n",
                      fr[j], first_need, first_slip, 100.0 * slipping / N, 100.0 * at_limit / (slipping ? slipping : 1),
                      most);
        assert_int_equal(first_slip, first_need);
        assert_true(most > 1e-3); /* the old snap to 0 of any spin below tau_d dt / J held it under 2e-4 */
    }
}

/* ---- symmetry ---------------------------------------------------------------------------- */

/* Turner core centred (parked on the GB's centre, or on the MM's front point, held or free):
 * the mass distribution stays symmetric about the sagittal plane, so the ball rolls straight. */
static void test_straight_when_centred(void **state)
{
    (void)state;
    Robot rb = robot_default();
    double L = turn_ht_length(&rb);
    struct {
        const char *what;
        TurnerMode mode;
        TurnPath path;
        double s;
    } cases[] = {
        {"parked at the GB centre", TURNER_HOLD, TURN_PATH_GB, 0.0},
        {"free on the GB at its centre", TURNER_FREE, TURN_PATH_GB, 0.0},
        {"held at the MM back point", TURNER_HOLD, TURN_PATH_MM, 0.5 * L},
        {"free on the MM at the front point", TURNER_FREE, TURN_PATH_MM, 0.0},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        TurnModel m;
        turn_init(&m, &rb);
        turn_place_turner(&m, &rb, cases[c].path, cases[c].s, cases[c].mode == TURNER_HOLD, TURN_FWD_TORQUE);
        TurnInputs in = torque_inputs(cases[c].mode, cases[c].path, cases[c].s);
        double worst_h = 0.0, worst_y = 0.0;
        for (int i = 0; i < 10000; i++) {
            in.tau = i < 1000 ? 3.0 : (i < 6000 ? 0.0 : -2.0);
            step_ok(&m, &rb, 1e-3, &in);
            TurnOutputs o;
            turn_outputs(&m, &rb, &o);
            worst_h = fmax(worst_h, fabs(o.heading));
            worst_y = fmax(worst_y, fabs(o.Y) + fabs(o.lean));
        }
        print_message("centred (%s): X(10 s) = %.4f m, max |heading| %.1e rad, max |Y| + |lean| %.1e\n",
                      cases[c].what, m.x[TS_X], worst_h, worst_y);
        assert_true(fabs(m.x[TS_X]) > 0.1);
        assert_true(worst_h < 1e-9);
        assert_true(worst_y < 1e-9);
    }
}

/* Mirror images: the core at +y and at -y turn the ball by opposite angles. */
static void test_mirror(void **state)
{
    (void)state;
    Robot rb = robot_default();
    double heading[2], Y[2], lean[2];
    for (int k = 0; k < 2; k++) {
        TurnModel m;
        turn_init(&m, &rb);
        TurnInputs in = torque_inputs(TURNER_HOLD, TURN_PATH_GB, k ? -0.05 : 0.05);
        for (int i = 0; i < 5000; i++) {
            in.tau = i < 1000 ? -2.0 : 0.0;
            step_ok(&m, &rb, 1e-3, &in);
        }
        TurnOutputs o;
        turn_outputs(&m, &rb, &o);
        heading[k] = o.heading, Y[k] = o.Y, lean[k] = o.lean;
    }
    print_message("mirror: heading %+.6f / %+.6f rad, Y %+.6f / %+.6f m, lean %+.6f / %+.6f rad\n", heading[0],
                  heading[1], Y[0], Y[1], lean[0], lean[1]);
    assert_true(heading[0] > 0.01); /* towards the core's side: left */
    assert_true(lean[0] < 0.0);     /* and leaning to it */
    assert_true(fabs(heading[0] + heading[1]) < 1e-12 && fabs(Y[0] + Y[1]) < 1e-12 && fabs(lean[0] + lean[1]) < 1e-12);
}

/* ---- steady turns and the closed form ----------------------------------------------------- */

/* The SPEC 3.4 reference: pendulum-type frame, mc = 1 at r = 0.317 below the axle with the thesis's
 * Ic, m_t = 1.05 on a lateral ring of radius 0.317 below the axle at offset d, no drilling
 * friction.  J_P, S and I_int as docs/turning.md section 4 derives them. */
static void test_closed_form_reference(void **state)
{
    (void)state;
    const double R = 0.36, Ms = 3.0, Is = 2.0 / 3.0 * Ms * R * R, mc = 1.0, r = 0.317, mt = 1.05, g = 9.8;
    const double Ic = 0.4 * mc * r * r;
    struct {
        double d, omega, rho, lean_deg;
    } ref[] = {{0.02, 2.0, 17.6, -1.35}, {0.05, 4.0, 12.8, -1.88}};
    for (int i = 0; i < 2; i++) {
        double d = ref[i].d, zt = sqrt(r * r - d * d);
        double S = mc * r + mt * zt;
        double J_P = Is + Ms * R * R + mc * R * (R - r) + mt * R * (R - zt);
        double I_int = Ic + mt * d * d;
        TurnClosedForm cf = turn_closed_form(R, g, Is, J_P, S, I_int, mt * d, ref[i].omega, false);
        print_message("SPEC 3.4 reference, d = %.2f m, omega = %.0f rad/s: rho %.3f m (SPEC %.1f), lean %.3f deg "
                      "(SPEC %.2f); J_P %.5f, S %.5f, k %.5f\n",
                      d, ref[i].omega, cf.rho, ref[i].rho, cf.lean * DEG, ref[i].lean_deg, cf.J_P, cf.S, cf.k);
        assert_true(fabs(cf.rho - ref[i].rho) < 0.05);
        assert_true(fabs(cf.lean * DEG - ref[i].lean_deg) < 0.005);
    }
}

typedef struct TurnMeasure {
    double rho, lean, omega, lean_lo, lean_hi;
} TurnMeasure;

/* Turner core held on the GB at y = d, forwarder core free in its tube, no rolling resistance,
 * rolling at omega; drilling friction viscous (zeta_d), Coulomb (mu_drill) or none.  steady:
 * start in the closed form's turn (lean, heading rate, shell spin with H_z = 0); else upright
 * and straight.  Means over the last 80 % of T: rho = path / heading change. */
static TurnMeasure steady_turn(double d, double omega, double zeta_d, double mu_drill, bool steady, double T)
{
    Robot rb = robot_default();
    rb.zeta = 0.0;
    rb.zeta_d = zeta_d;
    rb.mu_drill = mu_drill;
    TurnClosedForm cf = turn_closed_form_robot(&rb, d, omega, zeta_d > 0.0 || mu_drill > 0.0);
    double a = steady ? cf.lean : 0.0, Om = steady ? cf.Omega : 0.0;
    TurnModel m;
    turn_init(&m, &rb);
    m.x[TS_QW] = cos(0.5 * a), m.x[TS_QX] = sin(0.5 * a); /* axle (0, cos a, sin a) */
    m.x[TS_WX] = 0.0, m.x[TS_WY] = omega * cos(a), m.x[TS_WZ] = omega * sin(a) + Om;
    m.x[TS_GAMMA_DOT] = -omega; /* the forwarder core hangs: it does not turn about the axle */
    TurnInputs in = torque_inputs(TURNER_HOLD, TURN_PATH_GB, d);
    turn_place_turner(&m, &rb, TURN_PATH_GB, d, true, TURN_FWD_TORQUE);
    const double dt = 1e-3;
    long n = lround(T / dt), n0 = n / 5;
    double path = 0.0, lean = 0.0, h0 = 0.0, lo = 1e9, hi = -1e9;
    TurnOutputs o;
    turn_outputs(&m, &rb, &o);
    double px = o.X, py = o.Y;
    for (long i = 0; i < n; i++) {
        step_ok(&m, &rb, dt, &in);
        turn_outputs(&m, &rb, &o);
        if (i == n0)
            h0 = o.heading, path = 0.0, lean = 0.0;
        path += hypot(o.X - px, o.Y - py);
        px = o.X, py = o.Y;
        lean += o.lean;
        lo = fmin(lo, o.lean), hi = fmax(hi, o.lean);
    }
    double span = (double)(n - n0) * dt;
    TurnMeasure r = {.rho = path / (o.heading - h0), .lean = lean / (double)(n - n0),
                     .omega = path / span / rb.R, .lean_lo = lo, .lean_hi = hi};
    return r;
}

static void test_steady_turns_match_closed_form(void **state)
{
    (void)state;
    Robot rb = robot_default();
    const double ds[] = {0.005, 0.01, 0.02, 0.04};
    const double ws[] = {0.3, 1.0, 2.0, 4.0, 8.0};
    double rho[4][5];
    print_message("steady turns, turner core held on the GB at y = d, started in the closed form's turn, 40 s:\n");
    print_message("   d (m)  omega   rho model   rho closed   diff    lean model  lean closed  diff\n");
    double worst = 0.0;
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 5; j++) {
            TurnMeasure t = steady_turn(ds[i], ws[j], 0.0, 0.0, true, 40.0);
            TurnClosedForm cf = turn_closed_form_robot(&rb, ds[i], t.omega, false);
            double er = t.rho / cf.rho - 1.0, el = t.lean / cf.lean - 1.0;
            print_message("  %6.3f  %5.2f  %10.4f  %11.4f  %+6.2f%%  %9.4f deg %9.4f deg %+6.2f%%\n", ds[i], t.omega,
                          t.rho, cf.rho, 100.0 * er, t.lean * DEG, cf.lean * DEG, 100.0 * el);
            assert_true(fabs(er) < 0.02);
            assert_true(fabs(el) < 0.02);
            worst = fmax(worst, fmax(fabs(er), fabs(el)));
            rho[i][j] = t.rho;
        }
    }
    /* drilling friction at the contact: k = 0 */
    for (int j = 0; j < 5; j++) {
        TurnMeasure t = steady_turn(0.02, ws[j], 0.05, 0.0, true, 40.0);
        TurnClosedForm cf = turn_closed_form_robot(&rb, 0.02, t.omega, true);
        double er = t.rho / cf.rho - 1.0, el = t.lean / cf.lean - 1.0;
        print_message("  %6.3f  %5.2f  %10.4f  %11.4f  %+6.2f%%  %9.4f deg %9.4f deg %+6.2f%%  (drilling friction, k = 0)\n",
                      0.02, t.omega, t.rho, cf.rho, 100.0 * er, t.lean * DEG, cf.lean * DEG, 100.0 * el);
        assert_true(fabs(er) < 0.02 && fabs(el) < 0.02);
        worst = fmax(worst, fmax(fabs(er), fabs(el)));
    }
    /* Coulomb drilling friction, the default: it holds the spin (no-spin rolling), k = 0 again */
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 5; j++) {
            TurnMeasure t = steady_turn(ds[i], ws[j], 0.0, rb.mu_drill, true, 40.0);
            TurnClosedForm cf = turn_closed_form_robot(&rb, ds[i], t.omega, true);
            double er = t.rho / cf.rho - 1.0, el = t.lean / cf.lean - 1.0;
            print_message("  %6.3f  %5.2f  %10.4f  %11.4f  %+6.2f%%  %9.4f deg %9.4f deg %+6.2f%%  (Coulomb drilling, "
                          "k = 0)\n", ds[i], t.omega, t.rho, cf.rho, 100.0 * er, t.lean * DEG, cf.lean * DEG, 100.0 * el);
            assert_true(fabs(er) < 0.02 && fabs(el) < 0.02);
            worst = fmax(worst, fmax(fabs(er), fabs(el)));
        }
    }
    print_message("  worst difference over the grid: %.2f %%\n", 100.0 * worst);
    /* the two regimes: at low speed the lean sets the radius (rho -> R (1 + k) S / (m_t d), no
     * omega in it); at high speed it grows as omega^2 */
    for (int i = 0; i < 4; i++) {
        TurnClosedForm slow = turn_closed_form_robot(&rb, ds[i], 1e-6, false);
        double low = rho[i][0] / slow.rho, high = rho[i][4] / rho[i][3];
        print_message("  d %.3f: rho(0.3) / rho(omega -> 0) = %.3f (lean-set), rho(8) / rho(4) = %.2f (gyroscopic, "
                      "-> 4)\n", ds[i], low, high);
        assert_true(low > 0.97 && low < 1.05);
        assert_true(high > 3.0);
    }
}

/* The same from an upright, straight start: the ball falls into the turn by itself and nutates
 * about it (no damping), so the lean swings between 0 and about twice its mean. */
static void test_turn_from_straight_start(void **state)
{
    (void)state;
    Robot rb = robot_default();
    const double ws[] = {1.0, 2.0, 4.0, 8.0};
    print_message("from a straight start, d = 0.01 m, 40 s:\n");
    for (int j = 0; j < 4; j++) {
        TurnMeasure t = steady_turn(0.01, ws[j], 0.0, 0.0, false, 40.0);
        TurnClosedForm cf = turn_closed_form_robot(&rb, 0.01, t.omega, false);
        double er = t.rho / cf.rho - 1.0, el = t.lean / cf.lean - 1.0;
        print_message("  omega %.2f: rho %.4f m (closed form %.4f, %+.2f%%), mean lean %.4f deg (%.4f, %+.2f%%), lean "
                      "swings %.3f..%.3f deg\n",
                      t.omega, t.rho, cf.rho, 100.0 * er, t.lean * DEG, cf.lean * DEG, 100.0 * el, t.lean_lo * DEG,
                      t.lean_hi * DEG);
        assert_true(fabs(er) < 0.02 && fabs(el) < 0.02);
    }
}

/* The thesis's circular turning: the core at the axle end (d = ht_a = 0.317 m).  The lean is not
 * small; the closed form does not hold at low speed.  Reported, with loose sanity checks. */
static void test_axle_end_turn(void **state)
{
    (void)state;
    Robot rb = robot_default();
    const double ws[] = {1.0, 2.0, 4.0, 8.0, 12.0};
    print_message("turner core at the left axle end (d = %.3f m), from a straight start, 30 s, no friction:\n", rb.ht_a);
    for (int j = 0; j < 5; j++) {
        TurnMeasure t = steady_turn(rb.ht_a, ws[j], 0.0, 0.0, false, 30.0);
        TurnClosedForm cf = turn_closed_form_robot(&rb, rb.ht_a, t.omega, false);
        print_message("  omega %5.2f rad/s (mean; started at %.0f): radius %.3f m, mean lean %.2f deg (swings "
                      "%.2f..%.2f); closed form %.3f m (%+.0f%%), %.2f deg (%+.0f%%)\n",
                      t.omega, ws[j], t.rho, t.lean * DEG, t.lean_lo * DEG, t.lean_hi * DEG, cf.rho,
                      100.0 * (t.rho / cf.rho - 1.0), cf.lean * DEG, 100.0 * (t.lean / cf.lean - 1.0));
        assert_true(t.rho > 0.2 && t.lean < 0.0);
        if (ws[j] <= 2.0)
            assert_true(fabs(t.lean / cf.lean - 1.0) > 0.1); /* only the full model holds here */
        if (ws[j] >= 12.0)
            assert_true(fabs(t.rho / cf.rho - 1.0) < 0.02); /* gyroscopic: the lean is small again */
    }
}

/* ---- coupling API ------------------------------------------------------------------------ */

/* A model driven by the forwarder core's motion (as the planar model supplies it) reproduces the
 * model that integrates that core itself. */
static void test_prescribed_matches_torque(void **state)
{
    (void)state;
    Robot rb = robot_default();
    for (int quintic = 0; quintic < 2; quintic++) {
        TurnModel a, b;
        turn_init(&a, &rb);
        turn_place_turner(&a, &rb, TURN_PATH_GB, -0.05, true, TURN_FWD_TORQUE);
        b = a;
        TurnInputs ia = torque_inputs(TURNER_HOLD, TURN_PATH_GB, -0.05);
        TurnInputs ib = ia;
        ib.fwd = TURN_FWD_PRESCRIBED;
        const double h = 1e-3;
        for (int i = 0; i < 5000; i++) {
            ia.tau = i < 1000 ? 2.0 : 0.0;
            /* the accelerations from the torque model's own derivative, by a tiny step difference */
            ib.gamma0 = a.x[TS_GAMMA], ib.gamma_dot0 = a.x[TS_GAMMA_DOT];
            double acc0 = NAN, acc1 = NAN;
            if (quintic) {
                TurnModel probe = a;
                step_ok(&probe, &rb, 1e-7, &ia);
                acc0 = (probe.x[TS_GAMMA_DOT] - a.x[TS_GAMMA_DOT]) / 1e-7;
            }
            step_ok(&a, &rb, h, &ia);
            if (quintic) {
                TurnModel probe = a;
                TurnInputs back = ia;
                step_ok(&probe, &rb, 1e-7, &back);
                acc1 = (probe.x[TS_GAMMA_DOT] - a.x[TS_GAMMA_DOT]) / 1e-7;
            }
            ib.gamma1 = a.x[TS_GAMMA], ib.gamma_dot1 = a.x[TS_GAMMA_DOT];
            ib.gamma_ddot0 = acc0, ib.gamma_ddot1 = acc1;
            step_ok(&b, &rb, h, &ib);
        }
        double dX = fabs(a.x[TS_X] - b.x[TS_X]), dY = fabs(a.x[TS_Y] - b.x[TS_Y]), dh = fabs(a.heading - b.heading);
        print_message("prescribed forwarder core (%s Hermite) against the torque model, 5 s: |dX| %.1e m, |dY| %.1e m, "
                      "|dheading| %.1e rad (heading %.4f)\n",
                      quintic ? "quintic" : "cubic", dX, dY, dh, a.heading);
        assert_true(fabs(a.heading) > 0.05);
        assert_true(dX < 1e-5 && dY < 1e-5 && dh < 1e-5);
    }
}

/* ---- turner tube geometry ---------------------------------------------------------------- */

static void test_ht_geometry(void **state)
{
    (void)state;
    Robot rb = robot_default();
    double a = rb.ht_a, b = rb.ht_b;
    assert_true(fabs(a - 0.317) < 1e-12 && fabs(b - 0.26) < 1e-12);
    /* Ramanujan's second perimeter approximation: error ~ 3 h^5 / 2^17 * pi (a+b), < 1e-12 m here */
    double hh = (a - b) * (a - b) / ((a + b) * (a + b));
    double ram = M_PI * (a + b) * (1.0 + 3.0 * hh / (10.0 + sqrt(4.0 - 3.0 * hh)));
    double L = turn_ht_length(&rb);
    print_message("HT perimeter %.12f m (Ramanujan %.12f)\n", L, ram);
    assert_true(fabs(L - ram) < 1e-10);
    TurnModel m;
    turn_init(&m, &rb);
    double worst = 0.0, worst_inv = 0.0;
    for (int i = -40; i <= 40; i++) {
        double u = 0.173 * i;
        free_turner(&m, TURN_PATH_MM, u, 0.0);
        TurnOutputs o;
        turn_outputs(&m, &rb, &o);
        double s = turn_ht_s_of_u(&rb, u);
        double sw = s - L * ceil(s / L - 0.5);
        worst = fmax(worst, fabs(o.ht_s - sw));
        double uu = turn_ht_u_of_s(&rb, sw);
        worst_inv = fmax(worst_inv, fabs(remainder(uu - u, 2.0 * M_PI)));
    }
    print_message("arc length: series against quadrature %.1e m, u(s(u)) - u %.1e rad\n", worst, worst_inv);
    assert_true(worst < 1e-12 && worst_inv < 1e-12);
    /* named points */
    TurnPath p = TURN_PATH_GB;
    double s;
    assert_int_equal(turn_ht_parse_position(&rb, "left", &p, &s), 0);
    assert_true(p == TURN_PATH_GB && s == a);
    p = TURN_PATH_MM;
    assert_int_equal(turn_ht_parse_position(&rb, "right", &p, &s), 0);
    assert_true(p == TURN_PATH_MM && fabs(s + 0.25 * L) < 1e-15);
    assert_int_equal(turn_ht_parse_position(&rb, "back", &p, &s), 0);
    turn_place_turner(&m, &rb, p, s, true, TURN_FWD_TORQUE);
    TurnOutputs o;
    turn_outputs(&m, &rb, &o);
    assert_true(fabs(o.ht_pos[0] + b) < 1e-15 && fabs(o.ht_pos[1]) < 1e-15);
    assert_int_equal(turn_ht_parse_position(&rb, "centre", &p, &s), 0);
    assert_true(p == TURN_PATH_GB && s == 0.0);
    assert_int_equal(turn_ht_parse_position(&rb, "sideways", &p, &s), -1);
}

/* ---- dams, GB ends, junctions ------------------------------------------------------------- */

static void test_dams_ends_junctions(void **state)
{
    (void)state;
    Robot rb = robot_default();
    rb.zeta = 0.0;
    TurnModel m;
    turn_init(&m, &rb);
    m.x[TS_WY] = 2.0;
    m.x[TS_GAMMA_DOT] = -2.0;
    /* pushed along the GB, a dam at y = 0.05 stops it: a plastic impact, energy lost */
    TurnInputs in = torque_inputs(TURNER_PUSH, TURN_PATH_GB, 0.0);
    in.push_N = 5.0;
    in.catch_s = 0.05;
    turn_place_turner(&m, &rb, TURN_PATH_GB, 0.0, false, TURN_FWD_TORQUE);
    int i = 0;
    double E_before = 0.0;
    while (!m.held && i++ < 5000) {
        E_before = turn_energy(&m, &rb);
        step_ok(&m, &rb, 1e-3, &in);
    }
    double E_after = turn_energy(&m, &rb);
    TurnOutputs o;
    turn_outputs(&m, &rb, &o);
    print_message("push 5 N along the GB, dam at 0.05 m: stopped after %d ms at y = %.6f m, energy %.6f -> %.6f J\n", i,
                  o.ht_s, E_before, E_after);
    assert_true(m.held && m.caught && o.ht_path == TURN_PATH_GB && o.ht_s == 0.05);
    assert_true(E_after < E_before);
    for (int k = 0; k < 500; k++)
        step_ok(&m, &rb, 1e-3, &in);
    turn_outputs(&m, &rb, &o);
    assert_true(m.held && o.ht_s == 0.05); /* stays while the dam is closed */
    /* dam open: it runs to the left end and stays there while pushed against it */
    in.catch_s = NAN;
    for (int k = 0; k < 3000; k++)
        step_ok(&m, &rb, 1e-3, &in);
    turn_outputs(&m, &rb, &o);
    assert_true(m.held && m.caught && o.ht_s == rb.ht_a);
    /* pushed back gently, it stays: the ball leans towards it and the GB slopes down to the end */
    TurnOutputs lo;
    turn_outputs(&m, &rb, &lo);
    in.push_N = -0.5 * rb.mt * rb.g * fabs(sin(lo.lean));
    for (int k = 0; k < 50; k++)
        step_ok(&m, &rb, 1e-3, &in);
    assert_true(m.held);
    /* pushed back hard, it leaves the end */
    in.push_N = -30.0;
    for (int k = 0; k < 200; k++)
        step_ok(&m, &rb, 1e-3, &in);
    turn_outputs(&m, &rb, &o);
    print_message("at the left end the ball leans %.1f deg; pushed back with 30 N: y = %.4f m after 0.2 s\n",
                  lo.lean * DEG, o.ht_s);
    assert_true(!m.held && o.ht_s < rb.ht_a - 0.01);
    /* freed towards the MM: at the right end the junction gate diverts it into the ellipse */
    in.turner = TURNER_PUSH;
    in.path = TURN_PATH_MM;
    for (int k = 0; k < 3000 && m.path == TURN_PATH_GB; k++)
        step_ok(&m, &rb, 1e-3, &in);
    turn_outputs(&m, &rb, &o);
    print_message("asked into the MM: now on %s at s = %.4f m (shell frame %.3f, %.3f, %.3f)\n",
                  o.ht_path == TURN_PATH_MM ? "MM" : "GB", o.ht_s, o.ht_pos[0], o.ht_pos[1], o.ht_pos[2]);
    assert_true(o.ht_path == TURN_PATH_MM && fabs(o.ht_pos[1] + rb.ht_a) < 1e-12);
    /* and back: free on the MM, asked into the GB, it is diverted at the next axle end */
    in.turner = TURNER_FREE;
    in.path = TURN_PATH_GB;
    free_turner(&m, TURN_PATH_MM, 0.2, 3.0);
    for (int k = 0; k < 3000 && m.path == TURN_PATH_MM; k++)
        step_ok(&m, &rb, 1e-3, &in);
    turn_outputs(&m, &rb, &o);
    assert_true(o.ht_path == TURN_PATH_GB && fabs(fabs(o.ht_s) - rb.ht_a) < 1e-12);
}

/* ---- the simulation's hook ---------------------------------------------------------------- */

static void test_sim_hook(void **state)
{
    (void)state;
    Sim sim;
    char err[256];
    assert_int_equal(sim_init(&sim, err, sizeof err), 0);
    assert_int_equal(sim_set_model(&sim, "analytic", err, sizeof err), 0);
    static const char *const cols[] = {"X", "Y", "heading", "lean", "yaw_rate", "ht_s", "ht_x", "ht_y", "ht_z", "omega_3d"};
    for (size_t i = 0; i < sizeof cols / sizeof cols[0]; i++)
        assert_true(telemetry_find(cols[i]) >= 0);
    char buf[32];
    assert_int_equal(sim_get(&sim, "turning", buf, sizeof buf), 0);
    assert_string_equal(buf, "on");
    /* parked turner core: straight, and the path follows the planar model closely */
    sim.drive = (Drive){.kind = DRIVE_PULSE, .value = 1.0, .t_on = 0.0, .t_off = 1.0};
    assert_int_equal(sim_run(&sim, 5.0, err, sizeof err), SIM_OK);
    TmSample s;
    sim_sample(&sim, &s);
    print_message("coupled, parked turner core, 1 N m for 1 s, zeta 0.8: planar x %.5f m, 3D X %.5f m, Y %.1e m, "
                  "heading %.1e rad\n",
                  s.v[TM_X], s.v[TM_XF], s.v[TM_YF], s.v[TM_HEADING]);
    assert_true(fabs(s.v[TM_XF] - s.v[TM_X]) < 0.05 * fabs(s.v[TM_X]));
    assert_true(fabs(s.v[TM_YF]) < 1e-9 && fabs(s.v[TM_HEADING]) < 1e-9);
    /* `state` carries over */
    assert_int_equal(sim_set_state(&sim, "theta_dot", -3.0, err, sizeof err), 0);
    sim_sample(&sim, &s);
    assert_true(fabs(s.v[TM_OMEGA_3D] + 3.0) < 1e-12);
    /* at the right axle end it turns right while rolling forward */
    assert_int_equal(sim_reset(&sim, err, sizeof err), 0);
    assert_int_equal(sim_set(&sim, "zeta", "0", err, sizeof err), 0);
    assert_int_equal(sim_turner(&sim, TURNER_HOLD, TURN_PATH_GB, -sim.robot.ht_a, NAN, err, sizeof err), 0);
    assert_int_equal(sim_set_state(&sim, "theta_dot", 4.0, err, sizeof err), 0);
    assert_int_equal(sim_set_state(&sim, "gamma_dot", -4.0, err, sizeof err), 0);
    double lean_mean = 0.0;
    for (int i = 0; i < 300; i++) { /* the lean nutates: its mean over the run */
        assert_int_equal(sim_run(&sim, 0.01, err, sizeof err), SIM_OK);
        TurnOutputs to;
        turn_outputs(&sim.turn, &sim.robot, &to);
        lean_mean += to.lean / 300.0;
    }
    sim_sample(&sim, &s);
    print_message("coupled, turner core at the right axle end, theta_dot 4: X %.3f Y %.3f m, heading %.1f deg, mean "
                  "lean %.1f deg over 3 s\n",
                  s.v[TM_XF], s.v[TM_YF], s.v[TM_HEADING] * DEG, lean_mean * DEG);
    assert_true(s.v[TM_HEADING] < -0.3 && s.v[TM_YF] < 0.0 && lean_mean > 0.0);
    assert_true(fabs(s.v[TM_HT_Y] + sim.robot.ht_a) < 1e-12);
    char line[128];
    assert_int_equal(sim_turner_command(&sim, line, sizeof line), 1);
    assert_string_equal(line, "turner hold gb -0.317");
    /* reset parks the turner core again (issue 13: it stayed at the axle end and the ball rolled
     * sideways with no gait asked for) */
    assert_int_equal(sim_reset(&sim, err, sizeof err), 0);
    sim_sample(&sim, &s);
    assert_true(s.v[TM_HT_Y] == 0.0 && s.v[TM_HT_S] == 0.0 && s.v[TM_XF] == 0.0);
    assert_int_equal(sim_turner_command(&sim, line, sizeof line), 0);
    /* off: the floor path is the planar straight line */
    assert_int_equal(sim_set(&sim, "turning", "off", err, sizeof err), 0);
    assert_int_equal(sim_set_state(&sim, "theta_dot", 2.0, err, sizeof err), 0);
    assert_int_equal(sim_run(&sim, 1.0, err, sizeof err), SIM_OK);
    sim_sample(&sim, &s);
    assert_true(s.v[TM_XF] == s.v[TM_X] && s.v[TM_HEADING] == 0.0 && s.v[TM_OMEGA_3D] == s.v[TM_THETA_DOT]);
    assert_int_equal(sim_set(&sim, "turning", "sideways", err, sizeof err), -1);
    assert_int_equal(sim_turner(&sim, TURNER_PUSH, TURN_PATH_MM, 2.5, 0.1, err, sizeof err), 0);
    assert_int_equal(sim_turner_command(&sim, line, sizeof line), 1);
    assert_string_equal(line, "turner push 2.5 mm catch 0.10000000000000001");
    assert_int_equal(sim_turner(&sim, TURNER_HOLD, TURN_PATH_GB, 0.0, NAN, err, sizeof err), 0);
    assert_int_equal(sim_turner_command(&sim, line, sizeof line), 0);
    sim_free(&sim);
}

/* The GB offset the closed form gives for radius R at rolling rate omega (bisection, as the gait). */
static double offset_for_radius(const Robot *rb, double R, double omega, bool drilling)
{
    double lo = 1e-4, hi = rb->ht_a;
    for (int i = 0; i < 60; i++) {
        double mid = 0.5 * (lo + hi);
        if (fabs(turn_closed_form_robot(rb, mid, omega, drilling).rho) > R)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

typedef struct RadiusWin {
    double rho, lean; ///< path length / heading change, m; mean lean, rad
} RadiusWin;

/* Steps the coupled simulation (own == NULL) or a standalone model driven by *in, from t0 to t1
 * (s after the start), and measures over (t0, t1]. */
/* One step of the coupled simulation (own == NULL) or of the standalone model. */
static void window_step(Sim *sim, TurnModel *own, const TurnInputs *in, double *t)
{
    char err[256];
    if (own)
        step_ok(own, &sim->robot, sim->cfg.dt, in);
    else if (sim_step(sim, err, sizeof err) != SIM_OK)
        fail_msg("sim_step: %s", err);
    *t += sim->cfg.dt;
}

static RadiusWin radius_window(Sim *sim, TurnModel *own, const TurnInputs *in, double *t, double t0, double t1)
{
    TurnModel *m = own ? own : &sim->turn;
    TurnOutputs o;
    while (*t < t0 - 1e-9)
        window_step(sim, own, in, t);
    turn_outputs(m, &sim->robot, &o);
    double h0 = o.heading, px = o.X, py = o.Y, len = 0.0, lean = 0.0;
    long n = 0;
    while (*t < t1 - 1e-9) {
        window_step(sim, own, in, t);
        turn_outputs(m, &sim->robot, &o);
        len += hypot(o.X - px, o.Y - py);
        px = o.X, py = o.Y;
        lean += o.lean;
        n++;
    }
    return (RadiusWin){.rho = len / fabs(o.heading - h0), .lean = lean / (double)n};
}

/* A driven turn at a held offset (docs/turning.md, "Driven turns and the contact"): the analytic
 * planar model, a constant drive against rolling resistance, the turner core held at the offset
 * the closed form gives for 5 m.  With the contact's Coulomb drilling friction (the default) the
 * shell cannot spin about the vertical, the ball must turn to lean, and the radius holds: the
 * k = 0 closed form within 10 % over 40 s.  Without drilling friction the same turn unwinds to a
 * straight roll at the lean that puts the centre of mass over the contact, in the coupled run
 * (the planar model prescribes gamma) and in a standalone 3D model that integrates the forwarder
 * core under the same torque alike: the one-way coupling is not the cause. */
static void test_driven_turn_radius(void **state)
{
    (void)state;
    const double tau = 2.0, Rwant = 5.0;
    char err[256];
    for (int coulomb = 1; coulomb >= 0; coulomb--) {
        Sim sim;
        assert_int_equal(sim_init(&sim, err, sizeof err), 0);
        assert_int_equal(sim_set_model(&sim, "analytic", err, sizeof err), 0);
        if (!coulomb)
            assert_int_equal(sim_set(&sim, "mu_drill", "0", err, sizeof err), 0);
        sim.drive = (Drive){.kind = DRIVE_CONST, .value = tau};
        assert_int_equal(sim_run(&sim, 15.0, err, sizeof err), SIM_OK); /* straight, steady */
        const Robot *rb = &sim.robot;
        double w = fabs(sim.turn.x[TS_WY]), phi = remainder(sim.q[PL_THETA] + sim.q[PL_GAMMA], 2.0 * M_PI);
        double d = offset_for_radius(rb, Rwant, w, coulomb);
        TurnModel own = sim.turn;
        TurnInputs in = torque_inputs(TURNER_HOLD, TURN_PATH_GB, d);
        in.tau = tau;
        turn_place_turner(&own, rb, TURN_PATH_GB, d, true, TURN_FWD_TORQUE);
        assert_int_equal(sim_turner(&sim, TURNER_HOLD, TURN_PATH_GB, d, NAN, err, sizeof err), 0);
        double tp = 0.0, to = 0.0;
        RadiusWin p0 = radius_window(&sim, NULL, NULL, &tp, 0.0, 2.0), p1 = radius_window(&sim, NULL, NULL, &tp, 18.0, 38.0);
        RadiusWin o0 = radius_window(&sim, &own, &in, &to, 0.0, 2.0), o1 = radius_window(&sim, &own, &in, &to, 18.0, 38.0);
        /* the centre of mass over the contact: mt d cos a = mc r cos(phi) sin a */
        double lean_com = -atan(rb->mt * d / (rb->mc * rb->r * cos(phi)));
        print_message("%s: drive %g N m, zeta %g, rolling at %.3f rad/s, core lifted %.1f deg; turner core at %.4f m "
                      "(closed form %.1f m): radius over 0-2 s / 18-38 s: prescribed gamma %.2f / %.2f m, own forwarder "
                      "core %.2f / %.2f m; lean over 18-38 s %.2f / %.2f deg (centre of mass over the contact %.2f)\n",
                      coulomb ? "Coulomb drilling friction" : "no drilling friction", tau, rb->zeta, w, phi * DEG, d,
                      Rwant, p0.rho, p1.rho, o0.rho, o1.rho, p1.lean * DEG, o1.lean * DEG, lean_com * DEG);
        assert_true(fabs(o0.rho / p0.rho - 1.0) < 0.05 && fabs(o1.rho / p1.rho - 1.0) < 0.05);
        if (coulomb) {
            assert_true(fabs(p0.rho / Rwant - 1.0) < 0.1 && fabs(p1.rho / Rwant - 1.0) < 0.1);
        } else {
            assert_true(p0.rho < 1.3 * Rwant && p1.rho > 5.0 * Rwant); /* starts near R, unwinds */
            assert_true(fabs(p1.lean - lean_com) < 0.5 / DEG && fabs(o1.lean - lean_com) < 0.5 / DEG);
            /* no rolling resistance, no drive: the coupled run holds the closed form */
            assert_int_equal(sim_reset(&sim, err, sizeof err), 0);
            assert_int_equal(sim_set(&sim, "zeta", "0", err, sizeof err), 0);
            assert_int_equal(sim_turner(&sim, TURNER_HOLD, TURN_PATH_GB, 0.0, NAN, err, sizeof err), 0);
            assert_int_equal(sim_set_state(&sim, "theta_dot", -w, err, sizeof err), 0);
            assert_int_equal(sim_set_state(&sim, "gamma_dot", w, err, sizeof err), 0);
            d = offset_for_radius(rb, Rwant, w, false);
            assert_int_equal(sim_turner(&sim, TURNER_HOLD, TURN_PATH_GB, d, NAN, err, sizeof err), 0);
            tp = 0.0;
            RadiusWin f = radius_window(&sim, NULL, NULL, &tp, 8.0, 38.0);
            print_message("no drilling friction, no rolling resistance, no drive, coupled: radius over 8-38 s %.2f m "
                          "(closed form %.1f m)\n", f.rho, Rwant);
            assert_true(fabs(f.rho / Rwant - 1.0) < 0.05);
        }
        sim_free(&sim);
    }
}

/* ---- two-way coupling --------------------------------------------------------------------- */

/* A coupled turn in model analytic: from upright at 3 rad/s, the turner core held on the GB at d,
 * no rolling resistance, no drilling friction; radius (path / heading change) and mean lean over
 * 8-40 s, as the MuJoCo reference of issue 11 measures them. */
static RadiusWin mujoco_turn_in(const char *model, const char *coupling, double d, TurnModel *own, double *residual)
{
    Sim sim;
    char err[256];
    assert_int_equal(sim_init(&sim, err, sizeof err), 0);
    assert_int_equal(sim_set_model(&sim, model, err, sizeof err), 0);
    assert_int_equal(sim_set(&sim, "coupling", coupling, err, sizeof err), 0);
    assert_int_equal(sim_set(&sim, "zeta", "0", err, sizeof err), 0);
    assert_int_equal(sim_set(&sim, "mu_drill", "0", err, sizeof err), 0);
    assert_int_equal(sim_set_state(&sim, "theta_dot", 3.0, err, sizeof err), 0);
    assert_int_equal(sim_set_state(&sim, "gamma_dot", -3.0, err, sizeof err), 0);
    assert_int_equal(sim_turner(&sim, TURNER_HOLD, TURN_PATH_GB, d, NAN, err, sizeof err), 0);
    TurnInputs in = torque_inputs(TURNER_HOLD, TURN_PATH_GB, d);
    if (own)
        *own = sim.turn;
    TmSample s0;
    sim_sample(&sim, &s0);
    double t = 0.0, to = 0.0;
    RadiusWin w = radius_window(&sim, NULL, NULL, &t, 8.0, 40.0);
    if (residual) { /* E(t) - E(0) - work + dissipated, J */
        TmSample s1;
        sim_sample(&sim, &s1);
        *residual = s1.v[TM_ENERGY] - s0.v[TM_ENERGY] - s1.v[TM_WORK] + s1.v[TM_DISSIPATED];
    }
    if (own) { /* the same turn in a standalone 3D model that integrates the forwarder core */
        radius_window(&sim, own, &in, &to, 8.0, 40.0);
        TmSample s;
        sim_sample(&sim, &s);
        double res = s.v[TM_ENERGY] - (s.v[TM_WORK] - s.v[TM_DISSIPATED]), e0 = turn_energy(own, &sim.robot);
        print_message("  two-way, d = %.3f: the coupled run against a standalone 3D model: |dX| %.1e m, |dY| %.1e m; "
                      "planar theta_dot %.6f = omega_3d %.6f; energy %.6f J (standalone %.6f)\n", d,
                      fabs(s.v[TM_XF] - own->x[TS_X]), fabs(s.v[TM_YF] - own->x[TS_Y]), s.v[TM_THETA_DOT],
                      s.v[TM_OMEGA_3D], res, e0);
        assert_true(fabs(s.v[TM_XF] - own->x[TS_X]) < 1e-9 && fabs(s.v[TM_YF] - own->x[TS_Y]) < 1e-9);
        assert_true(s.v[TM_THETA_DOT] == s.v[TM_OMEGA_3D]);
        assert_true(fabs(res - e0) < 1e-9);
    }
    sim_free(&sim);
    return w;
}

static RadiusWin mujoco_turn(const char *coupling, double d, TurnModel *own)
{
    return mujoco_turn_in("analytic", coupling, d, own, NULL);
}

/* Issue 11's MuJoCo 3.12 model of the robot (free shell, hinge-driven forwarder core free to swing,
 * welded turner core, stiff contact, RK4 at 1 ms): 3.888 m at d = 0.1 m, 1.486 m at the axle end
 * with a mean lean of -20.4 deg.  The two-way coupling meets them; the one-way form (the planar
 * model's gamma prescribed: the core does not feel the lean) is 3.9 % and 18 % short. */
static void test_two_way_against_mujoco(void **state)
{
    (void)state;
    const double ds[2] = {0.1, 0.317}, mj[2] = {3.888, 1.486};
    for (int i = 0; i < 2; i++) {
        TurnModel own;
        RadiusWin two = mujoco_turn("two-way", ds[i], &own), one = mujoco_turn("one-way", ds[i], NULL);
        print_message("d = %.3f m: radius two-way %.4f m, one-way %.4f m, MuJoCo %.3f m (%+.2f %%, %+.2f %%); mean lean "
                      "%.2f / %.2f deg\n", ds[i], two.rho, one.rho, mj[i], 100.0 * (two.rho / mj[i] - 1.0),
                      100.0 * (one.rho / mj[i] - 1.0), two.lean * DEG, one.lean * DEG);
        assert_true(fabs(two.rho / mj[i] - 1.0) < 0.01);
        assert_true(fabs(one.rho / mj[i] - 1.0) > 0.03);
        if (i == 1)
            assert_true(fabs(two.lean * DEG + 20.4) < 0.2);
    }
}

/* The Box2D arm rig, two-way (docs/turning.md section 5.1): the 3D effects enter its step as the
 * generalized forces of coupling.h, so the rig turns as the analytic two-way run, in which the 3D
 * model moves the forwarder core itself: within 0.1 % of its radius and 0.1 deg of its mean lean
 * (measured 0.005 % and 0.03 %), where the one-way rig is 3.9 % and 18 % short of MuJoCo.  The
 * energy budget stays closed (the coupling forces' work is in `work`): E - E0 - work + dissipated
 * within 0.05 J over 40 s (measured 9e-3 J). */
static void test_two_way_arm_against_mujoco(void **state)
{
    (void)state;
    const double ds[2] = {0.1, 0.317}, mj[2] = {3.888, 1.486};
    for (int i = 0; i < 2; i++) {
        double res_two, res_one;
        RadiusWin an = mujoco_turn("two-way", ds[i], NULL);
        RadiusWin two = mujoco_turn_in("arm", "two-way", ds[i], NULL, &res_two);
        RadiusWin one = mujoco_turn_in("arm", "one-way", ds[i], NULL, &res_one);
        print_message("d = %.3f m: arm two-way %.4f m (analytic two-way %.4f m, %+.3f %%; MuJoCo %.3f m, %+.2f %%), "
                      "lean %.2f deg (analytic %.2f); arm one-way %.4f m (%+.2f %%); energy residual %.1e J two-way, "
                      "%.1e J one-way\n", ds[i], two.rho, an.rho, 100.0 * (two.rho / an.rho - 1.0), mj[i],
                      100.0 * (two.rho / mj[i] - 1.0), two.lean * DEG, an.lean * DEG, one.rho,
                      100.0 * (one.rho / mj[i] - 1.0), res_two, res_one);
        assert_true(fabs(two.rho / an.rho - 1.0) < 1e-3);
        assert_true(fabs(two.lean - an.lean) * DEG < 0.1);
        assert_true(fabs(one.rho / mj[i] - 1.0) > 0.03);
        assert_true(fabs(res_two) < 0.05 && fabs(res_one) < 0.05);
    }
}

/* The tube model, two-way, in a driven turn its core can follow: 2 N m against the default
 * rolling resistance, no drilling friction, from rest, the turner core held at d = 0.05 and
 * 0.1 m, radius over 8-20 s.
 * Its core is a ball rolling on the tube's outer wall: the 3D model takes it so
 * (turn_core_ball), and the reference is that 3D model alone, moving the ball itself under the
 * same drive: within 0.1 % (measured 0.008 %), where the one-way tube model is 3.1 % and 10 % short.  (In
 * the MuJoCo turn the undamped core climbs past the horizontal at a crawl and the ball falls off
 * the outer wall, which no ring model holds: docs/turning.md section 5.1.) */
static void test_two_way_tubes_driven_turn(void **state)
{
    (void)state;
    const double ds[2] = {0.05, 0.1}, tau = 2.0; /* beyond 0.1 m the core passes the horizontal */
    for (int i = 0; i < 2; i++) {
        RadiusWin w[2], ref = {0};
        double dw = 0.0, res = 0.0;
        for (int two = 0; two < 2; two++) {
            Sim sim;
            char err[256];
            assert_int_equal(sim_init(&sim, err, sizeof err), 0);
            assert_int_equal(sim_set_model(&sim, "tubes", err, sizeof err), 0);
            assert_int_equal(sim_set(&sim, "coupling", two ? "two-way" : "one-way", err, sizeof err), 0);
            assert_int_equal(sim_set(&sim, "mu_drill", "0", err, sizeof err), 0);
            assert_int_equal(sim_turner(&sim, TURNER_HOLD, TURN_PATH_GB, ds[i], NAN, err, sizeof err), 0);
            sim.drive = (Drive){.kind = DRIVE_CONST, .value = tau};
            TurnModel own = sim.turn;
            turn_core_ball(&own, &sim.robot, true);
            TurnInputs in = torque_inputs(TURNER_HOLD, TURN_PATH_GB, ds[i]);
            in.tau = tau;
            TmSample s0, s1;
            sim_sample(&sim, &s0);
            double t = 0.0, to = 0.0;
            w[two] = radius_window(&sim, NULL, NULL, &t, 8.0, 20.0);
            if (two) {
                ref = radius_window(&sim, &own, &in, &to, 8.0, 20.0);
                TurnOutputs o;
                turn_outputs(&sim.turn, &sim.robot, &o);
                dw = fabs(sim.q[PL_THETA_DOT] - o.omega_roll);
                sim_sample(&sim, &s1);
                res = s1.v[TM_ENERGY] - s0.v[TM_ENERGY] - s1.v[TM_WORK] + s1.v[TM_DISSIPATED];
                assert_false(warn_raised(&sim.warn, WARN_COUPLING_APART));
            }
            sim_free(&sim);
        }
        print_message("d = %.2f m, %g N m: tubes two-way %.4f m, ball-core 3D model alone %.4f m (%+.3f %%), one-way "
                      "%.4f m (%+.1f %%); lean %.2f / %.2f deg; |theta_dot - omega_3d| %.1e rad/s at 20 s; energy "
                      "residual %.1e J\n", ds[i], tau, w[1].rho, ref.rho, 100.0 * (w[1].rho / ref.rho - 1.0), w[0].rho,
                      100.0 * (w[0].rho / ref.rho - 1.0), w[1].lean * DEG, ref.lean * DEG, dw, res);
        assert_true(fabs(w[1].rho / ref.rho - 1.0) < 1e-3);
        if (i == 1)
            assert_true(fabs(w[0].rho / ref.rho - 1.0) > 0.05);
        assert_true(dw < 5e-3 && fabs(res) < 0.05);
    }
}

/* One-way (the default) the planar models feel nothing of the 3D one: with the turner core at the
 * axle end, turning on, their planar state is bit for bit the one with turning off, in each
 * model; two-way it is not (the coupling reaches them). */
static void test_one_way_planar_untouched(void **state)
{
    (void)state;
    const char *models[] = {"analytic", "arm", "tubes"};
    for (int k = 0; k < 3; k++) {
        double q[3][PL_N];
        for (int run = 0; run < 3; run++) { /* turning off, on one-way, on two-way */
            Sim sim;
            char err[256];
            assert_int_equal(sim_init(&sim, err, sizeof err), 0);
            assert_int_equal(sim_set_model(&sim, models[k], err, sizeof err), 0);
            assert_int_equal(sim_set(&sim, "turning", run ? "on" : "off", err, sizeof err), 0);
            assert_int_equal(sim_set(&sim, "coupling", run == 2 ? "two-way" : "one-way", err, sizeof err), 0);
            assert_int_equal(sim_turner(&sim, TURNER_HOLD, TURN_PATH_GB, sim.robot.ht_a, NAN, err, sizeof err), 0);
            sim.drive = (Drive){.kind = DRIVE_PULSE, .value = 2.0, .t_on = 0.0, .t_off = 1.0};
            assert_int_equal(sim_set_state(&sim, "theta_dot", 2.0, err, sizeof err), 0);
            assert_int_equal(sim_run(&sim, 3.0, err, sizeof err), SIM_OK);
            memcpy(q[run], sim.q, sizeof q[run]);
            sim_free(&sim);
        }
        print_message("%s: theta after 3 s: turning off %.15f, one-way %.15f, two-way %.15f rad\n", models[k],
                      q[0][PL_THETA], q[1][PL_THETA], q[2][PL_THETA]);
        assert_memory_equal(q[0], q[1], sizeof q[0]);
        assert_true(fabs(q[2][PL_THETA] - q[0][PL_THETA]) > 1e-3);
    }
}

/* Two-way, a Box2D model's rolling rate and the 3D model's agree to its accuracy; where the model
 * does what the 3D model cannot, they part, and the run says so once, naming it (and goes on): in
 * the MuJoCo turn at the axle end the tube model's ball, its core lifted past the horizontal at a
 * crawl, falls off the outer wall after about 5 s; the arm rig's core stays on its circle for all
 * 40 s. */
static void test_two_way_says_when_apart(void **state)
{
    (void)state;
    for (int k = 0; k < 2; k++) {
        Sim sim;
        char err[256], text[WARN_TEXT];
        assert_int_equal(sim_init(&sim, err, sizeof err), 0);
        assert_int_equal(sim_set_model(&sim, k ? "tubes" : "arm", err, sizeof err), 0);
        assert_int_equal(sim_set(&sim, "coupling", "two-way", err, sizeof err), 0);
        assert_int_equal(sim_set(&sim, "zeta", "0", err, sizeof err), 0);
        assert_int_equal(sim_set(&sim, "mu_drill", "0", err, sizeof err), 0);
        assert_int_equal(sim_set_state(&sim, "theta_dot", 3.0, err, sizeof err), 0);
        assert_int_equal(sim_set_state(&sim, "gamma_dot", -3.0, err, sizeof err), 0);
        assert_int_equal(sim_turner(&sim, TURNER_HOLD, TURN_PATH_GB, sim.robot.ht_a, NAN, err, sizeof err), 0);
        assert_int_equal(sim_run(&sim, k ? 10.0 : 40.0, err, sizeof err), SIM_OK);
        bool apart = warn_raised(&sim.warn, WARN_COUPLING_APART);
        int got = warn_take(&sim.warn, text, sizeof text);
        print_message("%s two-way, MuJoCo turn at the axle end: %s\n", k ? "tubes" : "arm",
                      got ? text : "no warning");
        assert_true(apart == (k == 1));
        if (k) { /* it names what happened, and when (measured: 4.687 s) */
            assert_non_null(strstr(text, "two-way coupling: the core fell off the outer wall"));
            double t = atof(text + strlen("t = "));
            assert_true(t > 4.0 && t < 5.5);
        }
        sim_free(&sim);
    }
}

/* The tube model driven by its gaits, two-way (docs/turning.md section 5.1): the forward gait for
 * 8 s, then turn-left for 16 s.  The air at the ports drives the core, so the 3D model is driven by
 * it too (ModelOps.core_force), and what the prediction cannot know (the turner core's plastic stop
 * at the axle end: 0.013 rad/s in one step; the core's impacts on closed gates and its rest against
 * them) is caught up each step (coupling_forces' sync).  The pair stays together: theta_dot within
 * 2e-3 rad/s of omega_3d at 8 and 24 s (measured 7e-6 and 3e-6), and the run converges in dt:
 * the heading after 24 s at 0.5 ms within 1 deg of the one at 1 ms (measured 0.68 deg).  The turn
 * rolls on (3.05 rad/s, 404.9 deg at 24 s) since the forward gait reads the 3D shell's gravity
 * sensor (before: it stalled, 80 deg at 24 s); one warning, the core 0.5 mm off the outer wall at
 * 10.08 s at every dt, which the catch-up takes up.  Before, the pair parted at 1.578 s (the air missing from the 3D model: 0.157 rad/s
 * apart at 8 s) and ended with opposite signs. */
static void test_two_way_tubes_gaits(void **state)
{
    (void)state;
    double heading[2], rate[2];
    for (int k = 0; k < 2; k++) {
        Sim sim;
        char err[256], text[WARN_TEXT], dt[16];
        assert_int_equal(sim_init(&sim, err, sizeof err), 0);
        assert_int_equal(sim_set_model(&sim, "tubes", err, sizeof err), 0);
        assert_int_equal(sim_set(&sim, "coupling", "two-way", err, sizeof err), 0);
        snprintf(dt, sizeof dt, "%g", k ? 5e-4 : 1e-3);
        assert_int_equal(sim_set(&sim, "dt", dt, err, sizeof err), 0);
        char *fwd[] = {"forward"}, *left[] = {"turn-left"};
        TurnOutputs o;
        assert_int_equal(gaits_run(&sim, 1, fwd, err, sizeof err), 0);
        assert_int_equal(sim_run(&sim, 8.0, err, sizeof err), SIM_OK);
        turn_outputs(&sim.turn, &sim.robot, &o);
        double d8 = fabs(sim.q[PL_THETA_DOT] - o.omega_roll), w8 = o.omega_roll;
        assert_int_equal(gaits_run(&sim, 1, left, err, sizeof err), 0);
        assert_int_equal(sim_run(&sim, 16.0, err, sizeof err), SIM_OK);
        turn_outputs(&sim.turn, &sim.robot, &o);
        double d24 = fabs(sim.q[PL_THETA_DOT] - o.omega_roll);
        heading[k] = o.heading;
        rate[k] = o.omega_roll;
        int got = warn_take(&sim.warn, text, sizeof text);
        print_message("tubes two-way, dt %s: forward 8 s: omega_3d %.5f rad/s, |theta_dot - omega_3d| %.1e; then "
                      "turn-left 16 s: omega_3d %.5f rad/s, apart %.1e, heading %.3f deg, lean %.2f deg; %s\n", dt, w8,
                      d8, o.omega_roll, d24, o.heading * DEG, o.lean * DEG, got ? text : "no warning");
        /* the one episode: the core 0.5 mm off the wall at 10.08 s (every dt), the pair rejoined */
        double t_off = got ? strtod(text + 4, NULL) : 0.0;
        assert_true(!got || (strstr(text, "the core fell off the outer wall") && t_off > 10.0 && t_off < 10.2));
        assert_true(d8 < 2e-3 && d24 < 2e-3);
        assert_true(w8 > 2.0 && o.omega_roll > 2.0); /* it rolls, and turning too (the gait's 3D gravity sensor) */
        assert_true(o.heading * DEG > 300.0);
        sim_free(&sim);
    }
    assert_true(fabs(heading[0] - heading[1]) * DEG < 1.0);
    assert_true(fabs(rate[0] - rate[1]) < 0.01);
}

/* `gait jump` after 8 s of the forward gait, two-way: the core strikes the closed gate at 12.5 s,
 * bounces off the outer wall (by more than a quarter of the clearance, for some 20 ms), which the
 * 3D model's ball core cannot do: the run says so, naming it and the time, and once the ball is
 * back on the wall the catch-up brings the rolling rates together again (within 2e-3 rad/s at
 * 13 s; measured 1e-6). */
static void test_two_way_tubes_jump_rejoins(void **state)
{
    (void)state;
    Sim sim;
    char err[256], text[WARN_TEXT];
    assert_int_equal(sim_init(&sim, err, sizeof err), 0);
    assert_int_equal(sim_set_model(&sim, "tubes", err, sizeof err), 0);
    assert_int_equal(sim_set(&sim, "coupling", "two-way", err, sizeof err), 0);
    char *fwd[] = {"forward"}, *jump[] = {"jump"};
    assert_int_equal(gaits_run(&sim, 1, fwd, err, sizeof err), 0);
    assert_int_equal(sim_run(&sim, 8.0, err, sizeof err), SIM_OK);
    assert_int_equal(gaits_run(&sim, 1, jump, err, sizeof err), 0);
    assert_int_equal(sim_run(&sim, 5.0, err, sizeof err), SIM_OK);
    TurnOutputs o;
    turn_outputs(&sim.turn, &sim.robot, &o);
    double d = fabs(sim.q[PL_THETA_DOT] - o.omega_roll);
    bool got = false;
    while (warn_take(&sim.warn, text, sizeof text))
        if (strstr(text, "two-way coupling")) {
            got = true;
            break;
        }
    print_message("tubes two-way, forward 8 s then jump 5 s: %s; at 13 s theta_dot %.5f, omega_3d %.5f rad/s\n",
                  got ? text : "no coupling warning", sim.q[PL_THETA_DOT], o.omega_roll);
    assert_true(got);
    assert_non_null(strstr(text, "the core fell off the outer wall"));
    double t = atof(text + strlen("t = "));
    assert_true(t > 12.0 && t < 13.0);
    assert_true(d < 2e-3);
    sim_free(&sim);
}

/* Rolling straight (Fig 4.4: 1 N m for 1 s, no friction, 5 s) with the turner core's mass all but
 * gone (mt 1 g, its least), the two-way planar state is the one-way one (the planar model's own
 * equations) to 3e-4 of theta (mt R^2 over the rolling inertia: 1.7e-4): the 3D equations reduce
 * to the planar ones.  With the 1.05 kg turner core the ball rolls as the 3D model says, 15 %
 * slower: more inertia about the contact, a mass the planar model does not have. */
static void test_two_way_planar_limit(void **state)
{
    (void)state;
    double th[2][2];
    for (int heavy = 0; heavy < 2; heavy++) {
        for (int two = 0; two < 2; two++) {
            Sim sim;
            char err[256];
            assert_int_equal(sim_init(&sim, err, sizeof err), 0);
            assert_int_equal(sim_set_model(&sim, "analytic", err, sizeof err), 0);
            if (!heavy)
                assert_int_equal(sim_set(&sim, "mt", "0.001", err, sizeof err), 0);
            assert_int_equal(sim_set(&sim, "zeta", "0", err, sizeof err), 0);
            assert_int_equal(sim_set(&sim, "coupling", two ? "two-way" : "one-way", err, sizeof err), 0);
            sim.drive = (Drive){.kind = DRIVE_PULSE, .value = 1.0, .t_on = 0.0, .t_off = 1.0};
            assert_int_equal(sim_run(&sim, 5.0, err, sizeof err), SIM_OK);
            th[heavy][two] = sim.q[PL_THETA];
            sim_free(&sim);
        }
    }
    print_message("Fig 4.4 drive, 5 s: theta one-way / two-way: mt 1 g %.8f / %.8f rad, mt 1.05 kg %.6f / %.6f rad\n",
                  th[0][0], th[0][1], th[1][0], th[1][1]);
    assert_true(fabs(th[0][1] - th[0][0]) < 3e-4 * fabs(th[0][0]));
    assert_true(th[1][1] / th[1][0] < 0.9);
    /* the Box2D models, two-way, feel the turner core's mass too (they ran one-way before): the arm
     * rig as the analytic two-way run, the tube model as the 3D model alone with its core, a ball
     * rolling on the outer wall (which rolls 5 % less far than the thesis's core one-way) */
    Robot rb = robot_default();
    rb.zeta = 0.0;
    TurnModel ball;
    turn_init(&ball, &rb);
    turn_core_ball(&ball, &rb, true);
    TurnInputs bin = torque_inputs(TURNER_HOLD, TURN_PATH_GB, 0.0);
    double th_ball = 0.0;
    for (int i = 0; i < 5000; i++) {
        TurnOutputs o0, o1;
        turn_outputs(&ball, &rb, &o0);
        bin.tau = i < 1000 ? 1.0 : 0.0;
        step_ok(&ball, &rb, 1e-3, &bin);
        turn_outputs(&ball, &rb, &o1);
        th_ball += 0.5 * (o0.omega_roll + o1.omega_roll) * 1e-3;
    }
    for (int k = 0; k < 2; k++) {
        double bx[2];
        for (int two = 0; two < 2; two++) {
            Sim sim;
            char err[256];
            assert_int_equal(sim_init(&sim, err, sizeof err), 0);
            assert_int_equal(sim_set_model(&sim, k ? "tubes" : "arm", err, sizeof err), 0);
            assert_int_equal(sim_set(&sim, "zeta", "0", err, sizeof err), 0);
            assert_int_equal(sim_set(&sim, "coupling", two ? "two-way" : "one-way", err, sizeof err), 0);
            sim.drive = (Drive){.kind = DRIVE_PULSE, .value = 1.0, .t_on = 0.0, .t_off = 1.0};
            assert_int_equal(sim_run(&sim, 5.0, err, sizeof err), SIM_OK);
            bx[two] = sim.q[PL_THETA];
            sim_free(&sim);
        }
        double want = k ? th_ball : th[1][1];
        print_message("  %s: one-way %.5f rad, two-way %.5f rad (%.4f of one-way; %s %.5f rad, %+.3f %%)\n",
                      k ? "tubes" : "arm", bx[0], bx[1], bx[1] / bx[0], k ? "ball-core 3D model alone" : "analytic two-way",
                      want, 100.0 * (bx[1] / want - 1.0));
        assert_true(bx[1] / bx[0] < 0.9);
        assert_true(fabs(bx[1] / want - 1.0) < 2e-3);
    }
}

/* ---- two-way coupling by generalized forces (the Box2D models' form) ---------------------- */

/* d(omega . e)/dt and gamma'' of a standalone torque-model step of length h, by difference. */
static void torque_step_accel(const TurnModel *m, const Robot *rb, const TurnInputs *in, double h, double *tdd,
                              double *gdd)
{
    TurnModel a = *m;
    TurnOutputs o0, o1;
    turn_outputs(&a, rb, &o0);
    step_ok(&a, rb, h, in);
    turn_outputs(&a, rb, &o1);
    *tdd = (o1.omega_roll - o0.omega_roll) / h;
    *gdd = (a.x[TS_GAMMA_DOT] - m->x[TS_GAMMA_DOT]) / h;
}

/* turn_coupled_accel is the torque model's own acceleration: held turner core at the GB's centre,
 * at d = 0.1 m and at the axle end, free on the MM; leaning and turning; the Coulomb drilling
 * friction stuck and slipping; with drive and friction. */
static void test_coupled_accel_is_torque_model(void **state)
{
    (void)state;
    Robot rb = robot_default();
    double worst = 0.0;
    for (int k = 0; k < 5; k++) {
        TurnModel m;
        turn_init(&m, &rb);
        turn_sync_planar(&m, 0.0, 3.0, 0.4, -2.0);
        TurnInputs in = torque_inputs(TURNER_HOLD, TURN_PATH_GB, k == 1 ? 0.1 : k == 2 ? rb.ht_a : 0.0);
        in.tau = k == 3 ? 0.0 : 1.5;
        turn_place_turner(&m, &rb, TURN_PATH_GB, in.hold_s, true, TURN_FWD_TORQUE);
        if (k == 3) {
            in.turner = TURNER_FREE, in.path = TURN_PATH_MM;
            free_turner(&m, TURN_PATH_MM, 0.6, 1.2);
        }
        for (int i = 0; i < 400; i++) /* into the turn: leaning, heading, the contact stuck or not */
            step_ok(&m, &rb, 1e-3, &in);
        if (k == 4)
            m.x[TS_WZ] += 0.3; /* slipping */
        double tdd, gdd, td_ref, gd_ref;
        turn_coupled_accel(&m, &rb, &in, m.x[TS_GAMMA], m.x[TS_GAMMA_DOT], in.tau, 0.0, &tdd, &gdd);
        torque_step_accel(&m, &rb, &in, 1e-7, &td_ref, &gd_ref);
        double e = fmax(fabs(tdd - td_ref), fabs(gdd - gd_ref)) / fmax(1.0, fabs(gd_ref));
        TurnOutputs o;
        turn_outputs(&m, &rb, &o);
        print_message("case %d (lean %.2f deg, spin %.3g rad/s): theta'' %.6f / %.6f, gamma'' %.6f / %.6f\n", k,
                      o.lean * DEG, m.x[TS_WZ], tdd, td_ref, gdd, gd_ref);
        worst = fmax(worst, e);
    }
    print_message("turn_coupled_accel against the torque model's step: worst %.1e (relative)\n", worst);
    assert_true(worst < 1e-5);
}

/* In the planar limit (no turner mass, upright, rolling straight) the 3D model is the planar
 * one: the coupling forces vanish, whatever the state, for either forwarder core. */
static void test_coupling_forces_vanish_in_planar_limit(void **state)
{
    (void)state;
    Robot rb = robot_default();
    rb.mt = 0.0;
    TurnInputs in = torque_inputs(TURNER_HOLD, TURN_PATH_GB, 0.0);
    double worst[2] = {0.0, 0.0};
    for (int i = 0; i < 24; i++) { /* the thesis's core, then a ball rolling on the outer wall */
        TurnModel m;
        turn_init(&m, &rb);
        turn_core_ball(&m, &rb, i >= 12);
        double q[PL_N] = {0.5 * i, 3.0 * sin(i), 0.9 * i - 4.0, 5.0 * cos(1.7 * i)};
        turn_sync_planar(&m, q[PL_THETA], q[PL_THETA_DOT], q[PL_GAMMA], q[PL_GAMMA_DOT]);
        for (int lead = 0; lead < 2; lead++) {
            double qt, qg;
            coupling_forces(&m, &rb, &in, q, 0.7 * (i - 6), lead * 5e-4, 0.0, &qt, &qg);
            worst[lead] = fmax(worst[lead], fmax(fabs(qt), fabs(qg)));
        }
    }
    /* half a step ahead, the Euler-predicted quaternion turns by 2 atan(w h / 2), not w h: the
     * two predictions part by (w h)^3 / 12 */
    print_message("coupling forces in the planar limit: worst %.1e N m now, %.1e N m half a step of 1 ms ahead\n",
                  worst[0], worst[1]);
    assert_true(worst[0] < 1e-12 && worst[1] < 1e-8);
}

/* The planar model with extra generalized forces held over the step. */
typedef struct PlanarQRun {
    PlanarCoef c;
    double qt, qg; ///< N m
} PlanarQRun;

static void planar_q_deriv(double t, const double *x, double *dx, void *vctx)
{
    (void)t;
    const PlanarQRun *p = vctx;
    dx[PL_THETA] = x[PL_THETA_DOT];
    dx[PL_GAMMA] = x[PL_GAMMA_DOT];
    planar_accel_q(&p->c, x, 0.0, p->qt, p->qg, &dx[PL_THETA_DOT], &dx[PL_GAMMA_DOT]);
}

typedef struct CoupledRun {
    double rho, rho_ref; ///< radius over 8-40 s: planar + coupling forces, and the 3D model alone
    double dX;           ///< the largest distance between their paths, m
    double dw;           ///< the largest |theta_dot - omega_3d|, rad/s
} CoupledRun;

/* The cross-model check of the Box2D models' coupling, without Box2D: the analytic planar model
 * (RK4) with the coupling forces held over each step, and the 3D model following its gamma(t),
 * against the 3D model that moves the forwarder core itself (the analytic two-way run).  The
 * MuJoCo turn of issue 11: from upright at 3 rad/s, turner core held at d, zeta 0, mu_drill 0. */
static CoupledRun coupled_turn(double d, double dt, double lead, bool ball)
{
    Robot rb = robot_default();
    rb.zeta = 0.0, rb.mu_drill = 0.0;
    TurnModel a, b;
    turn_init(&a, &rb);
    turn_core_ball(&a, &rb, ball);
    turn_sync_planar(&a, 0.0, 3.0, 0.0, -3.0);
    turn_place_turner(&a, &rb, TURN_PATH_GB, d, true, TURN_FWD_PRESCRIBED);
    b = a;
    TurnInputs in = turn_inputs_default(), ib = torque_inputs(TURNER_HOLD, TURN_PATH_GB, d);
    in.hold_s = d;
    PlanarQRun pq = {.c = ball ? planar_coef_core(&rb, PLANAR_CONSISTENT, a.fwd_r, a.fwd_Ic, a.fwd_spin, a.fwd_zeta)
                               : planar_coef(&rb, PLANAR_CONSISTENT)};
    double q[PL_N] = {0.0, 3.0, 0.0, -3.0}, h0a = 0.0, h0b = 0.0, la = 0.0, lb = 0.0, pa[2] = {0}, pb[2] = {0};
    CoupledRun r = {0};
    long n = lround(40.0 / dt), n8 = lround(8.0 / dt);
    for (long i = 1; i <= n; i++) {
        double q0[PL_N];
        memcpy(q0, q, sizeof q0);
        coupling_forces(&a, &rb, &in, q, 0.0, lead * dt, 0.0, &pq.qt, &pq.qg);
        ode_rk4_step(planar_q_deriv, &pq, PL_N, 0.0, q, dt);
        in.gamma0 = q0[PL_GAMMA], in.gamma_dot0 = q0[PL_GAMMA_DOT];
        in.gamma1 = q[PL_GAMMA], in.gamma_dot1 = q[PL_GAMMA_DOT];
        step_ok(&a, &rb, dt, &in);
        step_ok(&b, &rb, dt, &ib);
        TurnOutputs oa, ob;
        turn_outputs(&a, &rb, &oa);
        turn_outputs(&b, &rb, &ob);
        r.dX = fmax(r.dX, hypot(oa.X - ob.X, oa.Y - ob.Y));
        r.dw = fmax(r.dw, fabs(q[PL_THETA_DOT] - oa.omega_roll));
        if (i == n8)
            h0a = oa.heading, h0b = ob.heading;
        else if (i > n8)
            la += hypot(oa.X - pa[0], oa.Y - pa[1]), lb += hypot(ob.X - pb[0], ob.Y - pb[1]);
        pa[0] = oa.X, pa[1] = oa.Y, pb[0] = ob.X, pb[1] = ob.Y;
        if (i == n) {
            r.rho = la / fabs(oa.heading - h0a);
            r.rho_ref = lb / fabs(ob.heading - h0b);
        }
    }
    return r;
}

/* The analytic planar model plus the coupling forces is the analytic two-way run: evaluated at
 * the step's midpoint (the default) to 1e-6 of the radius, second order in dt; at the step's
 * start (a one-step hold) first order, 5e-4 at d = 0.1 m and 2.6e-3 at the axle end at 1 ms. */
static void test_coupling_forces_reproduce_two_way(void **state)
{
    (void)state;
    const double ds[2] = {0.1, 0.317};
    for (int i = 0; i < 2; i++) {
        CoupledRun mid = coupled_turn(ds[i], 1e-3, 0.5, false), mid2 = coupled_turn(ds[i], 5e-4, 0.5, false);
        CoupledRun start = coupled_turn(ds[i], 1e-3, 0.0, false), start2 = coupled_turn(ds[i], 5e-4, 0.0, false);
        double em = fabs(mid.rho / mid.rho_ref - 1.0), em2 = fabs(mid2.rho / mid2.rho_ref - 1.0);
        double es = fabs(start.rho / start.rho_ref - 1.0), es2 = fabs(start2.rho / start2.rho_ref - 1.0);
        print_message("d = %.3f m: 3D alone %.5f m; planar + forces at the midpoint %.5f m (%.1e; dt/2 %.1e; path %.1e m, "
                      "|theta_dot - omega_3d| %.1e rad/s), at the start %.5f m (%.1e; dt/2 %.1e; path %.1e m)\n", ds[i],
                      mid.rho_ref, mid.rho, em, em2, mid.dX, mid.dw, start.rho, es, es2, start.dX);
        assert_true(em < 2e-6 && mid.dX < 1e-4 && mid.dw < 1e-5);
        assert_true(es < 5e-3 && es > 10.0 * em);
        assert_true(es2 / es > 0.4 && es2 / es < 0.6);   /* first order */
        assert_true(mid2.dX / mid.dX < 0.35);            /* second order */
        /* the tube model's core, a ball rolling on the outer wall: the same agreement */
        CoupledRun ball = coupled_turn(ds[i], 1e-3, 0.5, true);
        double eb = fabs(ball.rho / ball.rho_ref - 1.0);
        print_message("  ball core: 3D alone %.5f m, planar + forces %.5f m (%.1e; path %.1e m)\n", ball.rho_ref,
                      ball.rho, eb, ball.dX);
        assert_true(eb < 2e-6 && ball.dX < 1e-4);
    }
}

/* The adaptive integrator and RK4 agree on a turning run. */
static void test_dopri5_matches_rk4(void **state)
{
    (void)state;
    Robot rb = robot_default();
    TurnModel a, b;
    turn_init(&a, &rb);
    a.x[TS_WY] = 3.0;
    a.x[TS_GAMMA_DOT] = -3.0;
    turn_place_turner(&a, &rb, TURN_PATH_GB, 0.1, true, TURN_FWD_TORQUE);
    b = a;
    b.integrator = ODE_DOPRI5;
    TurnInputs in = torque_inputs(TURNER_HOLD, TURN_PATH_GB, 0.1);
    for (int i = 0; i < 3000; i++) {
        step_ok(&a, &rb, 1e-3, &in);
        step_ok(&b, &rb, 1e-3, &in);
    }
    double d = fmax(fabs(a.x[TS_X] - b.x[TS_X]), fmax(fabs(a.x[TS_Y] - b.x[TS_Y]), fabs(a.heading - b.heading)));
    print_message("RK4 against dopri5 over 3 s of turning: %.1e (heading %.4f rad)\n", d, a.heading);
    assert_true(d < 1e-8);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_planar_limit),
        cmocka_unit_test(test_energy_conserved),
        cmocka_unit_test(test_power_balance),
        cmocka_unit_test(test_coulomb_drilling),
        cmocka_unit_test(test_drilling_slips_at_its_limit),
        cmocka_unit_test(test_straight_when_centred),
        cmocka_unit_test(test_mirror),
        cmocka_unit_test(test_closed_form_reference),
        cmocka_unit_test(test_steady_turns_match_closed_form),
        cmocka_unit_test(test_turn_from_straight_start),
        cmocka_unit_test(test_axle_end_turn),
        cmocka_unit_test(test_prescribed_matches_torque),
        cmocka_unit_test(test_driven_turn_radius),
        cmocka_unit_test(test_ht_geometry),
        cmocka_unit_test(test_dams_ends_junctions),
        cmocka_unit_test(test_sim_hook),
        cmocka_unit_test(test_dopri5_matches_rk4),
        cmocka_unit_test(test_two_way_against_mujoco),
        cmocka_unit_test(test_two_way_planar_limit),
        cmocka_unit_test(test_two_way_arm_against_mujoco),
        cmocka_unit_test(test_two_way_tubes_driven_turn),
        cmocka_unit_test(test_two_way_says_when_apart),
        cmocka_unit_test(test_two_way_tubes_gaits),
        cmocka_unit_test(test_two_way_tubes_jump_rejoins),
        cmocka_unit_test(test_one_way_planar_untouched),
        cmocka_unit_test(test_coupled_accel_is_torque_model),
        cmocka_unit_test(test_coupling_forces_vanish_in_planar_limit),
        cmocka_unit_test(test_coupling_forces_reproduce_two_way),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

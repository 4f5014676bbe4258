#include "coupling.h"

#include "planar.h"

/* q = M_p a_3D - f_p = M_p (a_3D - a_p): the 3D model's accelerations through the planar mass
 * matrix, less the planar model's own forces, both at the same state and drive.  Evaluated at the
 * step's midpoint, predicted by an explicit Euler half-step of both models from the step's start
 * (with the 3D accelerations, which the coupled planar model then has): held over the step, the
 * midpoint value makes the coupling second order in dt (at the start: first order).  Its inertial
 * part acts through the solve, not through a lagged acceleration, so it adds no stability limit
 * of its own: what stays explicit is the 3D-minus-planar difference of the forces. */
void coupling_forces(const TurnModel *m, const Robot *rb, const TurnInputs *in, const double *q, double tau,
                     double lead, double sync, double *q_theta, double *q_gamma)
{
    double r, Ic, zeta;
    turn_fwd_core(m, rb, &r, &Ic, &zeta);
    PlanarCoef c = planar_coef_core(rb, PLANAR_CONSISTENT, r, Ic, m->fwd_spin, zeta);
    double tdd, gdd, x[PL_N];
    turn_coupled_accel(m, rb, in, q[PL_GAMMA], q[PL_GAMMA_DOT], tau, 0.0, &tdd, &gdd);
    x[PL_THETA] = q[PL_THETA] + lead * q[PL_THETA_DOT];
    x[PL_THETA_DOT] = q[PL_THETA_DOT] + lead * tdd;
    x[PL_GAMMA] = q[PL_GAMMA] + lead * q[PL_GAMMA_DOT];
    x[PL_GAMMA_DOT] = q[PL_GAMMA_DOT] + lead * gdd;
    if (lead != 0.0)
        turn_coupled_accel(m, rb, in, q[PL_GAMMA], q[PL_GAMMA_DOT], tau, lead, &tdd, &gdd);
    /* sync: the rolling rate the model is to catch up on over the step, as an acceleration; through
     * M_p it leaves the core's motion relative to the shell as it was */
    planar_residual(&c, x, tau, tdd + sync, gdd, q_theta, q_gamma);
}

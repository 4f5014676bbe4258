/* Analytic planar model: the thesis's Simulink model (eqs 3.22-3.25, with friction 3.31-3.34),
 * in the variant as published (`thesis`) and the kinematically consistent one (b -> -b).
 * State x = [theta, theta_dot, gamma, gamma_dot]; phi = theta + gamma.  See docs/models.md. */
#ifndef RR_PLANAR_H
#define RR_PLANAR_H

#include "robot.h"

typedef enum { PLANAR_CONSISTENT = 0, PLANAR_THESIS = 1 } PlanarVariant;

enum { PL_THETA, PL_THETA_DOT, PL_GAMMA, PL_GAMMA_DOT, PL_N };

/// The constants of the equations, computed once from a Robot and a variant.
typedef struct PlanarCoef {
    double b;    ///< +-mc R r (sign by variant), kg m^2
    double h;    ///< mc g r, N m
    double D;    ///< Ic + mc r^2, kg m^2
    double a;    ///< Ms R^2 + Is + Ic + mc R^2 + mc r^2, kg m^2
    double zeta; ///< viscous friction, N m s/rad
    /// The core's spin (planar_coef_core): B = Bc + b cos(phi) and M_gamma,gamma = Dg, and its tube
    /// friction zeta_g gamma_dot.  The thesis's core turns with its arm, spin 1: Bc = Dg = D,
    /// zeta_g = zeta (planar_coef).
    double Bc, Dg, zeta_g;
} PlanarCoef;

PlanarCoef planar_coef(const Robot *robot, PlanarVariant variant);
/// The coefficients for a core on a circle of radius r whose spin is theta_dot + spin gamma_dot,
/// with inertia Ic and tube friction zeta_g (instead of the robot's r, Ic, spin 1 and zeta): a ball
/// rolling on the tube's outer wall has spin = -r / rc (docs/turning.md section 5.1).  Only
/// planar_accel_q and planar_residual read Bc, Dg and zeta_g.
PlanarCoef planar_coef_core(const Robot *robot, PlanarVariant variant, double r, double Ic, double spin,
                            double zeta_g);

/// theta'' and gamma'' for state x and drive torque tau (N m).
void planar_accel(const PlanarCoef *c, const double *x, double tau, double *theta_dd, double *gamma_dd);

/// theta'' and gamma'' with extra generalized forces q_theta, q_gamma (N m, conjugate to theta and
/// gamma) beside the model's own: the two-way coupling's (docs/turning.md section 5.1).  The 2x2
/// system M a = f + q solved as it stands (any core spin, Bc and Dg).
void planar_accel_q(const PlanarCoef *c, const double *x, double tau, double q_theta, double q_gamma,
                    double *theta_dd, double *gamma_dd);

/// The extra generalized forces (N m) the state x needs, beyond the drive tau, friction and gravity,
/// to move with the accelerations theta_dd, gamma_dd: M a - f, the residual of eqs. (1), (2) of
/// docs/models.md.  planar_accel_q with them gives back theta_dd, gamma_dd.
void planar_residual(const PlanarCoef *c, const double *x, double tau, double theta_dd, double gamma_dd,
                     double *q_theta, double *q_gamma);

/// Energy H = T + V, J, with V = -mc g r cos(phi) (zero-friction, zero-drive invariant).
double planar_energy(const PlanarCoef *c, const double *x);

/// dH/dt the model must satisfy: tau gamma_dot - zeta (theta_dot^2 + gamma_dot^2), W.
double planar_power(const PlanarCoef *c, const double *x, double tau);

/// The floor's force on the shell the model needs for the state x under drive tau: the shell
/// centre stays at height R and rolls without slip, so Newton's law for shell and core gives the
/// normal force fn (N, up; < 0: the floor would have to pull) and the friction force ft (N, along
/// +x).  The core's position is the variant's (sim_sample's xc, yc).
void planar_floor_force(const PlanarCoef *c, const Robot *rb, const double *x, double tau, double *fn, double *ft);

/// The variants' names as `set variant` takes them, indexed by PlanarVariant, ended by NULL.
extern const char *const planar_variant_names[];
const char *planar_variant_name(PlanarVariant v);

#endif

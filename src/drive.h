/* Drive inputs: the torque tau(t) on the core about the tube centre.  A constant, a pulse
 * (`torque V for S`), or a sum of Adams STEP cubics, as the thesis's gate functions use them. */
#ifndef RR_DRIVE_H
#define RR_DRIVE_H

#define DRIVE_MAX_STEPS 16

/// Adams/View STEP(x, x0, h0, x1, h1): h0 before x0, h1 after x1, a C1 cubic in between.
double drive_adams_step(double x, double x0, double h0, double x1, double h1);

typedef struct DriveStep {
    double t0, h0, t1, h1; ///< times in s (absolute simulated time), values in N m
} DriveStep;

typedef enum { DRIVE_CONST, DRIVE_PULSE, DRIVE_STEPS } DriveKind;

typedef struct Drive {
    DriveKind kind;
    double value;      ///< N m: the constant, or the pulse height
    double t_on;       ///< s: pulse start (absolute)
    double t_off;      ///< s: pulse end (absolute); tau = 0 from then on
    int nsteps;        ///< number of STEP terms summed, for DRIVE_STEPS
    DriveStep steps[DRIVE_MAX_STEPS];
} Drive;

/// tau(t), N m.
double drive_eval(const Drive *d, double t);

#endif

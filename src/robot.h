/* Robot description: the constant parameters of RollRoller (SPEC section 2), their units, physical
 * ranges, presets and validation.  Like MuJoCo's mjModel: read by the simulation, written only by
 * `set`, presets and config files.  No I/O here. */
#ifndef RR_ROBOT_H
#define RR_ROBOT_H

#include <stdbool.h>
#include <stddef.h>

typedef struct Robot {
    double R;    ///< shell radius, m
    double Ms;   ///< shell mass, kg
    double Is;   ///< shell inertia about its centre, kg m^2 (derived: (2/3) Ms R^2 unless set)
    double mc;   ///< forwarder (vertical) core mass, kg
    double r;    ///< forwarder tube centre-line radius, m
    double rc;   ///< core ball radius, m
    double Ic;   ///< core inertia as the thesis uses it, kg m^2 (derived: (2/5) mc r^2 unless set)
    double mt;   ///< turner (horizontal) core mass, kg (derived: 1.05 mc unless set)
    double zeta; ///< viscous friction coefficient, N m s/rad
    double g;    ///< gravity, m/s^2
    double ht_a; ///< turner tube (HT) semi-axis along the axle, m (derived: r unless set)
    double ht_b; ///< HT semi-axis across, along the travel, m (derived: (0.26/0.317) r unless set)
    double zeta_d; ///< drilling friction at the contact (spin about the vertical), N m s/rad
    /// Coulomb drilling friction as a lever arm: the contact resists spin about the vertical with up
    /// to mu_drill times the weight, m ((3 pi/16) mu a for a Hertz contact of radius a)
    double mu_drill;
    /// floor Coulomb friction coefficient the analytic model checks its no-slip force against
    double mu_floor;
    /// model arm: a compliant floor, stiffness (N/m, 0: rigid) and damping (N s/m) of its contact
    double floor_k, floor_c;
    double clearance; ///< tube model: gap between the core and each tube wall, m
    double p_supply;  ///< tube model: supply (injection) gauge pressure, Pa
    double p_suction; ///< tube model: suction depth below atmospheric, Pa
    double t_rise;    ///< tube model: time constant of a port's pressure, s
    double tank_V;    ///< tube model: air tank volume, m^3
    double crr;       ///< tube model: rolling-resistance coefficient of the shell on the floor
    double imu_noise; ///< tube model: IMU noise, rad, rad/s and (x 9.8) m/s^2 standard deviation
    double mu_core;   ///< tube model: Coulomb friction of the core on the liner and the walls
    double liner_damping; ///< tube model: damping ratio of the outer wall's spring liner
    bool Is_set; ///< Is was given explicitly, so it no longer follows Ms and R
    bool Ic_set; ///< Ic was given explicitly, so it no longer follows mc and r
    bool mt_set; ///< mt was given explicitly, so it no longer follows mc
    bool ht_a_set; ///< ht_a was given explicitly, so it no longer follows r
    bool ht_b_set; ///< ht_b was given explicitly, so it no longer follows r
} Robot;

/// One row of the parameter table: the single place a parameter's name, unit, range and help live.
typedef struct RobotParam {
    const char *name;
    const char *unit;
    double min, max; ///< physical range, inclusive
    size_t offset;   ///< offset of the double in Robot
    int set_flag;    ///< 0, or offset+1 of the bool that marks an explicitly set derived value
    const char *help;
} RobotParam;

/// The parameter table, ended by a row with name == NULL.
extern const RobotParam robot_params[];

/// The default robot: preset `simulink` (Table 4.1 of the thesis).
Robot robot_default(void);

/// A preset: the default robot with some parameters changed.
typedef struct RobotPreset {
    const char *name;
    const char *help;           ///< where it comes from
    void (*apply)(Robot *robot); ///< changes the default robot into this one (NULL: the default)
} RobotPreset;

/// The presets ("simulink", the default, and "adams"), ended by a row with name == NULL.
extern const RobotPreset robot_presets[];

/// Loads preset NAME into *out.  Returns 0, or -1 with a message in err.
int robot_preset(const char *name, Robot *out, char *err, size_t errsz);

const RobotParam *robot_param_find(const char *name);
double robot_get(const Robot *robot, const RobotParam *p);

/// Sets NAME to VALUE if finite and in its range; consistency with the rest of the robot (the
/// tube fits inside the shell...) is robot_check's, where the robot is used, so that parameters
/// can be set in any order.  On error returns -1, writes a message naming the parameter and its
/// range, and leaves *robot unchanged.  Derived values (Is, Ic, mt) follow their inputs until set.
int robot_set(Robot *robot, const char *name, double value, char *err, size_t errsz);

/// Recomputes derived values that were not set explicitly.
void robot_update_derived(Robot *robot);

/// Checks cross-parameter consistency.  Returns 0 or -1 with a message.
int robot_check(const Robot *robot, char *err, size_t errsz);

#endif

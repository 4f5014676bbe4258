/* b2shim.h: the one C interface to Box2D 2.4 (the implementation, b2shim.cc, is the project's only
 * C++ file and the only file that includes a Box2D header).
 *
 * Shape of the API
 *   - Objects are named by handles (index + generation packed in 32 bits, id 0 = null), never by
 *     pointers. A handle of a destroyed object is stale: every call refuses it with B2S_ERR_HANDLE
 *     (or returns a null handle); nothing crashes. Destroying a world invalidates everything in
 *     it (a model rebuilds its scene as a new world).
 *   - It offers what the models (src/arm.c, src/tubes.c, src/b2floor.c) and bench/bench_box2d.c
 *     use, and no more: add a function when a model needs it, with its input checks and a test.
 *   - Creation takes a definition struct; b2s_*_default_def() is the one place defaults live.
 *     Creation functions return a null handle on failure and write a message to (err, errsz) when
 *     err is not NULL.
 *   - Other functions return int: B2S_OK (0) or a negative b2sStatus. Output pointers marked
 *     "may be NULL" are optional; all others are required.
 *   - Every input is checked before it reaches Box2D (finite numbers, positive sizes, vertex spacing
 *     above Box2D's linear slop, convexity, inertia about the centre > 0, ...) so no Box2D assertion
 *     is ever reached through this interface. Values whose magnitude in Box2D units exceeds
 *     B2S_MAX_ABS are refused.
 *   - Not thread-safe: the handle tables are process-wide. Use the shim from one thread.
 *
 * Units: the caller works in SI (m, kg, s, rad, N, N m). The world's length_scale s (Box2D metres
 * per SI metre) is applied inside the shim, in both directions, consistently:
 *
 *     quantity                         SI -> Box2D          note
 *     time, angle, angular velocity    unchanged            dt, rad, rad/s
 *     mass                             unchanged            kg
 *     length, position, vertex         L * s
 *     linear velocity                  v * s
 *     acceleration, gravity            a * s
 *     force                            F * s                (kg * m/s^2)
 *     linear impulse                   J * s
 *     torque                           T * s^2              (force * length)
 *     angular impulse                  H * s^2
 *     rotational inertia               I * s^2              (mass * length^2)
 *     density (mass per area)          rho / s^2            so that mass stays unchanged
 *     friction, restitution, damping   unchanged            (damping is 1/s)
 *     restitution threshold            v * s
 *
 * With every input scaled this way the Box2D motion is the SI motion times s, so results do not
 * depend on s except through Box2D's fixed tolerances, which are in Box2D units. In SI they are:
 *     linear slop 0.005/s m, polygon/edge/chain skin 0.01/s m, largest translation per step 2/s m,
 *     sleep tolerance 0.01/s m/s, smallest chain/polygon vertex spacing 0.005/s m.
 * Box2D is tuned for moving objects of 0.1..10 Box2D metres. Example: a 2 cm core in a tube with
 * 3 mm clearance needs s >= 10 (skin 1 mm SI, slop 0.5 mm SI); at s = 1 the 1 cm skin of the tube
 * walls alone is wider than the clearance. The largest rotation per step is pi/2 at any scale.
 * A resting contact overlaps the skin by up to the slop, and Box2D puts the contact point (where
 * friction acts) midway in the overlap: a circle of radius r rolls on radius r - slop/2 or so.
 *
 * Chain winding rule (Box2D 2.4 chains are one-sided): walking along the chain from vertex i to
 * vertex i+1, a shape collides with the chain only from the RIGHT-hand side; from the left it passes
 * through. Hence a counter-clockwise loop (positive area, y up) is solid from OUTSIDE and a clockwise
 * loop is solid from INSIDE. b2sChainDef.solid_side states which side must be solid; the shim
 * reverses the vertex order when needed, so the caller may give either winding:
 *     B2S_CHAIN_RIGHT    the vertices as given (Box2D's native rule);
 *     B2S_CHAIN_LEFT     the reverse order (the ghost vertices are swapped too);
 *     B2S_CHAIN_INSIDE   loops only: solid for shapes inside the loop (a container, a tube's
 *                        outer wall);
 *     B2S_CHAIN_OUTSIDE  loops only: solid for shapes outside the loop (an obstacle, a tube's
 *                        inner wall).
 * A shape that gets past a one-sided wall (pushed through, or created on its open side) is not
 * pushed back. Edges made with b2s_fixture_create_edge are two-sided.
 */
#ifndef RR_B2SHIM_H
#define RR_B2SHIM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- handles, vectors, status */

/// A world. id 0 = null; otherwise a slot index (low 20 bits) and a generation (high 12 bits).
typedef struct b2sWorld {
    uint32_t id; ///< opaque; 0 means null
} b2sWorld;

/// A rigid body in a world.
typedef struct b2sBody {
    uint32_t id; ///< opaque; 0 means null
} b2sBody;

/// A joint between two bodies of one world (revolute or prismatic).
typedef struct b2sJoint {
    uint32_t id; ///< opaque; 0 means null
} b2sJoint;

/// A fixture: one shape attached to a body, with its material and collision filter.
typedef struct b2sFixture {
    uint32_t id; ///< opaque; 0 means null
} b2sFixture;

/// A 2D vector; its unit is given where it is used.
typedef struct b2sVec2 {
    double x; ///< x component (right)
    double y; ///< y component (up)
} b2sVec2;

/// Return codes. B2S_OK is 0, errors are negative.
typedef enum b2sStatus {
    B2S_OK = 0,
    B2S_ERR_HANDLE = -1,   ///< null or stale handle
    B2S_ERR_ARG = -2,      ///< bad argument: NULL pointer, NaN/inf, out of range, bad enum
    B2S_ERR_GEOMETRY = -3, ///< degenerate shape: vertices too close, not convex, too small
    B2S_ERR_STATE = -4,    ///< valid arguments but not now: wrong body type, different worlds
    B2S_ERR_NOMEM = -5,    ///< out of memory
    B2S_ERR_LIMIT = -6     ///< handle table full (2^20 objects of one kind)
} b2sStatus;

/// Largest magnitude accepted for any value once converted to Box2D units.
#define B2S_MAX_ABS 1e15

/* ---------------------------------------------------------------- world */

/// World definition. Get one from b2s_world_default_def() and change what you need.
typedef struct b2sWorldDef {
    b2sVec2 gravity;       ///< m/s^2; default (0, -9.8)
    double length_scale;   ///< Box2D metres per SI metre, in [1e-3, 1e3]; default 1.0
    bool allow_sleep;      ///< let resting bodies sleep (Box2D default); default true
    bool warm_starting;    ///< reuse last step's impulses; default true
    bool continuous;       ///< continuous collision (time of impact) for dynamic vs static; true
    bool sub_stepping;     ///< Box2D sub-stepping of TOI events (debugging aid); default false
} b2sWorldDef;

/// Timing of the last step in milliseconds (Box2D's b2Profile), plus totals kept by the shim.
typedef struct b2sProfile {
    double step_ms;           ///< ms, whole b2World::Step of the last step
    double collide_ms;        ///< ms, narrow phase
    double solve_ms;          ///< ms, island solver
    double solve_init_ms;     ///< ms, constraint set-up
    double solve_velocity_ms; ///< ms, velocity iterations
    double solve_position_ms; ///< ms, position iterations
    double broadphase_ms;     ///< ms, broad phase
    double solve_toi_ms;      ///< ms, continuous collision
    double step_total_ms;     ///< ms, sum of step_ms over every step since the world was created
    uint64_t step_count;      ///< number of b2s_world_step calls so far
} b2sProfile;

/// The defaults listed in b2sWorldDef.
b2sWorldDef b2s_world_default_def(void);

/// Create a world. Returns a null handle (and a message in err) on bad input.
b2sWorld b2s_world_create(const b2sWorldDef *def, char *err, size_t errsz);

/// Destroy a world and everything in it; all its handles become stale.
int b2s_world_destroy(b2sWorld world);

/// Advance by dt_s seconds (>= 0; 0 only updates contacts). velocity_iterations in [1, 1000],
/// position_iterations in [0, 1000]; Box2D suggests 8 and 3.
int b2s_world_step(b2sWorld world, double dt_s, int velocity_iterations, int position_iterations);

/// Timing of the last step and the running totals.
int b2s_world_get_profile(b2sWorld world, b2sProfile *profile);

/* ---------------------------------------------------------------- bodies */

/// Body type: static (never moves, infinite mass), kinematic (moves with the velocity you set,
/// infinite mass), dynamic (moved by forces and contacts).
typedef enum b2sBodyType {
    B2S_BODY_STATIC = 0,
    B2S_BODY_KINEMATIC = 1,
    B2S_BODY_DYNAMIC = 2
} b2sBodyType;

/// Body definition. Get one from b2s_body_default_def().
typedef struct b2sBodyDef {
    b2sBodyType type;         ///< default B2S_BODY_STATIC
    b2sVec2 position;         ///< m, world position of the body origin; default (0, 0)
    double angle;             ///< rad, counter-clockwise; default 0
    b2sVec2 linear_velocity;  ///< m/s, of the origin (= centre of mass at creation); default 0
    double angular_velocity;  ///< rad/s, counter-clockwise; default 0
    double linear_damping;    ///< 1/s, >= 0: dv/dt = -c v (applied as v /= 1 + dt c); default 0
    double angular_damping;   ///< 1/s, >= 0, same form for the angular velocity; default 0
    double gravity_scale;     ///< multiplies world gravity for this body (1); default 1
    bool allow_sleep;         ///< may this body sleep; default true
    bool awake;               ///< starts awake; default true
    bool fixed_rotation;      ///< never rotates (infinite inertia); default false
    bool bullet;              ///< continuous collision against other dynamic bodies; default false
    bool enabled;             ///< takes part in the simulation; default true
} b2sBodyDef;

/// Mass properties of a body, in the body's own (local) frame.
typedef struct b2sMassData {
    double mass;    ///< kg, > 0 when set
    b2sVec2 center; ///< m, centre of mass in body-local coordinates
    double inertia; ///< kg m^2, rotational inertia about the body ORIGIN (not the centre of
                    ///< mass), as Box2D's b2MassData.I; inertia about the centre is
                    ///< inertia - mass * |center|^2
} b2sMassData;

/// The defaults listed in b2sBodyDef.
b2sBodyDef b2s_body_default_def(void);

/// Create a body in a world. Returns a null handle (and a message in err) on bad input.
b2sBody b2s_body_create(b2sWorld world, const b2sBodyDef *def, char *err, size_t errsz);

/// Position of the body origin (m) and angle (rad). Either pointer may be NULL.
int b2s_body_get_transform(b2sBody body, b2sVec2 *position, double *angle);

/// Teleport the body origin to position (m) with angle (rad). Contacts update at the next step.
/// Wakes the body (Box2D would leave a sleeping body hanging where it was put).
int b2s_body_set_transform(b2sBody body, b2sVec2 position, double angle);

/// World position of the centre of mass, m.
int b2s_body_get_world_center(b2sBody body, b2sVec2 *center);

/// Linear velocity of the centre of mass (m/s) and angular velocity (rad/s). Either may be NULL.
int b2s_body_get_velocity(b2sBody body, b2sVec2 *linear, double *angular);

/// Set the linear velocity of the centre of mass (m/s) and the angular velocity (rad/s).
/// Wakes the body. Static bodies cannot move (B2S_ERR_STATE).
int b2s_body_set_velocity(b2sBody body, b2sVec2 linear, double angular);

/// Apply a force (N, world frame) at a world point (m) until the end of the next step.
/// Dynamic bodies only (others: B2S_ERR_STATE). wake: wake the body if it sleeps; with
/// wake = false a sleeping body ignores the force (Box2D's rule, for all the apply functions).
int b2s_body_apply_force(b2sBody body, b2sVec2 force, b2sVec2 point, bool wake);

/// Apply a force (N, world frame) at the centre of mass until the end of the next step.
int b2s_body_apply_force_to_center(b2sBody body, b2sVec2 force, bool wake);

/// Apply a torque (N m, counter-clockwise) until the end of the next step.
int b2s_body_apply_torque(b2sBody body, double torque, bool wake);

/// Override the mass properties of a dynamic body (others: B2S_ERR_STATE). Requires mass > 0 and
/// inertia either 0 (the body cannot rotate) or larger than mass * |center|^2 (inertia about the
/// centre must be > 0). Creating or destroying a fixture later recomputes the mass from the
/// fixtures' densities and discards this override.
int b2s_body_set_mass_data(b2sBody body, const b2sMassData *mass_data);

/* ---------------------------------------------------------------- fixtures */

/// Collision filter. Two fixtures collide when (a.mask & b.category) and (b.mask & a.category)
/// are both non-zero, except that fixtures sharing the same non-zero group always collide
/// (group > 0) or never collide (group < 0), whatever the bits say.
typedef struct b2sFilter {
    uint16_t category_bits; ///< the categories this fixture is in; default 0x0001
    uint16_t mask_bits;     ///< the categories it collides with; default 0xFFFF
    int16_t group_index;    ///< see above; default 0 (no group)
} b2sFilter;

/// Material and filter of a fixture; the shape is given to the create function.
typedef struct b2sFixtureDef {
    double density;               ///< kg/m^2 (mass per area of the 2D shape), >= 0; default 0
    double friction;              ///< Coulomb coefficient, >= 0; mixed as sqrt(a*b); default 0.2
    double restitution;           ///< >= 0 (0 plastic, 1 elastic); mixed as max(a,b); default 0
    double restitution_threshold; ///< m/s, >= 0: slower impacts do not bounce; default 1.0
    bool is_sensor;               ///< detects overlap only, no collision response; default false
    b2sFilter filter;             ///< default: category 1, mask 0xFFFF, group 0
} b2sFixtureDef;

/// Which side of a chain is solid; see "Chain winding rule" at the top of this file.
typedef enum b2sChainSide {
    B2S_CHAIN_RIGHT = 0,  ///< right of the direction vertex[i] -> vertex[i+1] (Box2D native)
    B2S_CHAIN_LEFT = 1,   ///< left of that direction (the shim reverses the vertices)
    B2S_CHAIN_INSIDE = 2, ///< loops only: solid for shapes inside the loop
    B2S_CHAIN_OUTSIDE = 3 ///< loops only: solid for shapes outside the loop
} b2sChainSide;

/// A chain of edges: an open polyline or a closed loop, one-sided (see the winding rule).
typedef struct b2sChainDef {
    const b2sVec2 *vertices; ///< m, body-local; consecutive vertices (and, for a loop, the last
                             ///< and the first) more than 0.005/length_scale m apart; the shim
                             ///< copies them; default NULL
    int count;               ///< number of vertices: >= 3 for a loop, >= 2 for an open chain
    bool loop;               ///< close the chain (do not repeat the first vertex); default false
    b2sChainSide solid_side; ///< default B2S_CHAIN_RIGHT
    bool has_ghosts;         ///< open chains: use prev_vertex/next_vertex; default false:
                             ///< free ends, the end vertices collide as convex corners (the
                             ///< shim puts each ghost at a right angle on the open side)
    b2sVec2 prev_vertex;     ///< m, ghost vertex before vertices[0]: where the wall this chain
                             ///< joins comes from (smooth joins); used if has_ghosts
    b2sVec2 next_vertex;     ///< m, ghost vertex after vertices[count-1]; used if has_ghosts
} b2sChainDef;

/// The defaults listed in b2sFixtureDef.
b2sFixtureDef b2s_fixture_default_def(void);

/// The defaults listed in b2sChainDef.
b2sChainDef b2s_chain_default_def(void);

/// Attach a circle of radius_m (> 0) centred at center_m (body-local, m).
b2sFixture b2s_fixture_create_circle(b2sBody body, const b2sFixtureDef *def, b2sVec2 center,
                                     double radius, char *err, size_t errsz);

/// Attach a box of half sizes (m, each > 0.0025/length_scale) centred at center (body-local, m),
/// rotated by angle (rad). Box2D adds a skin of 0.01/length_scale m around polygons.
b2sFixture b2s_fixture_create_box(b2sBody body, const b2sFixtureDef *def, double half_width,
                                  double half_height, b2sVec2 center, double angle, char *err,
                                  size_t errsz);

/// Attach a strictly convex polygon of 3..8 vertices (body-local, m), either winding; every pair
/// of vertices more than 0.005/length_scale m apart, area above (0.005/length_scale m)^2.
b2sFixture b2s_fixture_create_polygon(b2sBody body, const b2sFixtureDef *def,
                                      const b2sVec2 *vertices, int count, char *err,
                                      size_t errsz);

/// Attach a two-sided segment v1-v2 (body-local, m), longer than 0.005/length_scale m.
b2sFixture b2s_fixture_create_edge(b2sBody body, const b2sFixtureDef *def, b2sVec2 v1,
                                   b2sVec2 v2, char *err, size_t errsz);

/// Attach a chain or loop (one-sided, zero mass whatever the density); see b2sChainDef.
b2sFixture b2s_fixture_create_chain(b2sBody body, const b2sFixtureDef *def,
                                    const b2sChainDef *chain, char *err, size_t errsz);

/// Destroy a fixture (the body's mass is recomputed if the fixture had density). Refused with
/// B2S_ERR_GEOMETRY, changing nothing, if the remaining fixtures would leave a dynamic body with
/// an inertia about its centre below 1e-4 of its inertia about the origin (tiny shapes far from the
/// centre of mass, where Box2D's float arithmetic would reach its assertion); fixture creation
/// applies the same check.
int b2s_fixture_destroy(b2sFixture fixture);

/* ---------------------------------------------------------------- revolute joints */

/// Revolute joint (pin) definition. The joint angle is angle_b - angle_a minus its value at
/// creation, so it starts at 0.
typedef struct b2sRevoluteDef {
    b2sBody body_a;          ///< first body; default null (must be set)
    b2sBody body_b;          ///< second body, same world, not body_a; default null
    b2sVec2 anchor;          ///< m, world point where the bodies are pinned; default (0, 0)
    bool collide_connected;  ///< let the two bodies collide with each other; default false
    bool enable_limit;       ///< limit the joint angle to [lower_angle, upper_angle]; false
    double lower_angle;      ///< rad, <= upper_angle; default 0
    double upper_angle;      ///< rad; default 0
    bool enable_motor;       ///< drive the joint speed; default false
    double motor_speed;      ///< rad/s, target of angular speed b - a; default 0
    double max_motor_torque; ///< N m, >= 0, largest torque the motor may use; default 0
} b2sRevoluteDef;

/// The defaults listed in b2sRevoluteDef.
b2sRevoluteDef b2s_revolute_default_def(void);

/// Create a revolute joint. Returns a null handle (and a message in err) on bad input.
b2sJoint b2s_revolute_create(const b2sRevoluteDef *def, char *err, size_t errsz);

/* ---------------------------------------------------------------- prismatic joints */

/// A prismatic joint: body_b slides along `axis` relative to body_a and does not turn.
typedef struct b2sPrismaticDef {
    b2sBody body_a;          ///< first body; default null (must be set)
    b2sBody body_b;          ///< second body, same world, not body_a; default null
    b2sVec2 anchor;          ///< m, world point on the axis; default (0, 0)
    b2sVec2 axis;            ///< world direction of the slide, non-zero; default (0, 1)
    bool collide_connected;  ///< let the two bodies collide with each other; default false
} b2sPrismaticDef;

/// The defaults listed in b2sPrismaticDef.
b2sPrismaticDef b2s_prismatic_default_def(void);

/// Create a prismatic joint. Returns a null handle (and a message in err) on bad input.
b2sJoint b2s_prismatic_create(const b2sPrismaticDef *def, char *err, size_t errsz);

/* ---------------------------------------------------------------- contacts */

/// One touching contact of a body, as seen from that body.
typedef struct b2sContactInfo {
    b2sBody other;          ///< the other body
    b2sFixture fixture;     ///< this body's fixture
    b2sFixture other_fixture; ///< the other body's fixture
    int point_count;        ///< manifold points, 0..2 (0 for sensor overlaps)
    b2sVec2 point;          ///< m, world contact point (mean of the manifold points; 0 if none)
    b2sVec2 normal;         ///< unit, world frame, from this body towards the other (0 if none)
    double normal_impulse;  ///< N s, non-penetration impulse of the last step, summed over the
                            ///< points; it pushes the other body along +normal
    double tangent_impulse; ///< N s, friction impulse of the last step, summed over the points;
                            ///< it pushes the other body along (normal.y, -normal.x)
    double separation;      ///< m, smallest separation of the points (negative = overlap)
    bool is_sensor;         ///< either fixture is a sensor
} b2sContactInfo;

/// Touching contacts of a body (one per fixture pair, and per edge for chains). Writes at most
/// capacity entries to out (out may be NULL when capacity is 0) and returns the total number of
/// touching contacts, which may exceed capacity, or a negative b2sStatus.
int b2s_body_get_contacts(b2sBody body, b2sContactInfo *out, int capacity);

#ifdef __cplusplus
}
#endif

#endif /* RR_B2SHIM_H */

/* A shell rolling on a floor in Box2D, built the one way that rolls on radius R: shared by the
 * arm rig and the tube model.  Box2D gives an edge a skin of two linear slops, lets a circle rest
 * one slop deep in it, and holds friction at the point midway between the circle's surface and
 * the skin's (b2WorldManifold), 0.75 slop below the surface.  A circle of radius R + slop/2 on a
 * floor 1.5 slop below y = 0 therefore rides with its centre at height R and rolls on radius R,
 * as the analytic model's shell does (docs/models.md section 7). */
#ifndef RR_B2FLOOR_H
#define RR_B2FLOOR_H

#include <stddef.h>
#include <stdint.h>

#include "b2shim.h"
#include "robot.h"

typedef struct B2FloorDef {
    double length_scale;     ///< Box2D metres per metre
    double friction;         ///< shell/floor Coulomb coefficient
    double floor_half_m;     ///< floor half-length, m
    bool continuous;         ///< Box2D continuous collision
    uint16_t floor_category, floor_mask, shell_category, shell_mask; ///< collision filter bits
    /// Compliant floor (docs/models.md section 7, "A compliant floor"): stiffness > 0 makes the
    /// floor a body of mass B2FLOOR_MASS on a vertical prismatic joint, held by a spring and a
    /// damper (b2floor_spring, each Box2D step) that carry `preload` at the rigid floor's height.
    double stiffness;        ///< N/m; 0: a rigid, static floor
    double damping;          ///< N s/m
    double preload;          ///< N, the weight it carries at rest (the robot's)
} B2FloorDef;

#define B2FLOOR_MASS 1.0 ///< kg, the compliant floor's moving mass

/// The compliant floor's spring and damper force, applied to `floor` for the next Box2D step.
/// Returns 0, or -1 when Box2D refused it.  Nothing to do (0) for a rigid floor.
int b2floor_spring(b2sBody floor, const B2FloorDef *def);

/// Creates the world (gravity -g, no sleeping), the floor edge and the shell (a dynamic circle at
/// (0, R) with mass Ms and inertia Is about its centre).  Returns 0, or -1 with a message; the
/// caller destroys the world on failure.  Set the shell's mass data again after adding fixtures
/// with density (b2floor_shell_mass).
int b2floor_build(const Robot *rb, const B2FloorDef *def, b2sWorld *world, b2sBody *floor, b2sBody *shell,
                  char *err, size_t errsz);

/// Sets the shell's mass Ms and inertia Is about its centre.  Returns 0 or -1 with a message.
int b2floor_shell_mass(const Robot *rb, b2sBody shell, char *err, size_t errsz);

#endif

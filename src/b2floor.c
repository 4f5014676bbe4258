#include "b2floor.h"

#include <stdio.h>

int b2floor_shell_mass(const Robot *rb, b2sBody shell, char *err, size_t errsz)
{
    b2sMassData md = {.mass = rb->Ms, .center = {0, 0}, .inertia = rb->Is};
    if (b2s_body_set_mass_data(shell, &md) != B2S_OK) {
        snprintf(err, errsz, "Box2D refused the shell's mass data (Ms = %g kg, Is = %g kg m^2)", rb->Ms, rb->Is);
        return -1;
    }
    return 0;
}

int b2floor_build(const Robot *rb, const B2FloorDef *def, b2sWorld *world, b2sBody *floor, b2sBody *shell,
                  char *err, size_t errsz)
{
    const double slop = 0.005 / def->length_scale; /* Box2D's b2_linearSlop, in metres */
    b2sWorldDef wd = b2s_world_default_def();
    wd.gravity = (b2sVec2){0.0, -rb->g};
    wd.allow_sleep = false;
    wd.length_scale = def->length_scale;
    wd.continuous = def->continuous;
    *world = b2s_world_create(&wd, err, errsz);
    if (!world->id)
        return -1;

    b2sBodyDef bd = b2s_body_default_def();
    b2sBody ground = {0};
    if (def->stiffness > 0.0) {
        ground = b2s_body_create(*world, &bd, err, errsz); /* static, no fixture: the spring's anchor */
        if (!ground.id)
            return -1;
        bd.type = B2S_BODY_DYNAMIC;
        bd.allow_sleep = false;
        bd.fixed_rotation = true;
        bd.gravity_scale = 0.0; /* the spring carries the preload, the floor's own weight is not modelled */
    }
    *floor = b2s_body_create(*world, &bd, err, errsz);
    b2sFixtureDef fd = b2s_fixture_default_def();
    fd.friction = def->friction;
    fd.filter.category_bits = def->floor_category;
    fd.filter.mask_bits = def->floor_mask;
    if (!floor->id || !b2s_fixture_create_edge(*floor, &fd, (b2sVec2){-def->floor_half_m, -1.5 * slop},
                                               (b2sVec2){def->floor_half_m, -1.5 * slop}, err, errsz)
                          .id)
        return -1;

    if (def->stiffness > 0.0) {
        b2sMassData md = {.mass = B2FLOOR_MASS, .center = {0, 0}, .inertia = 1.0};
        b2sPrismaticDef pd = b2s_prismatic_default_def();
        pd.body_a = ground;
        pd.body_b = *floor;
        if (b2s_body_set_mass_data(*floor, &md) != B2S_OK || !b2s_prismatic_create(&pd, err, errsz).id)
            return -1;
    }
    bd = b2s_body_default_def();
    bd.type = B2S_BODY_DYNAMIC;
    bd.allow_sleep = false;
    bd.position = (b2sVec2){0.0, rb->R};
    *shell = b2s_body_create(*world, &bd, err, errsz);
    fd.density = 1.0; /* replaced by the mass data */
    fd.filter.category_bits = def->shell_category;
    fd.filter.mask_bits = def->shell_mask;
    if (!shell->id || !b2s_fixture_create_circle(*shell, &fd, (b2sVec2){0, 0}, rb->R + 0.5 * slop, err, errsz).id)
        return -1;
    return b2floor_shell_mass(rb, *shell, err, errsz);
}

int b2floor_spring(b2sBody floor, const B2FloorDef *def)
{
    if (!(def->stiffness > 0.0))
        return 0;
    b2sVec2 p, v;
    if (b2s_body_get_transform(floor, &p, NULL) != B2S_OK || b2s_body_get_velocity(floor, &v, NULL) != B2S_OK)
        return -1;
    double f = def->preload - def->stiffness * p.y - def->damping * v.y;
    return b2s_body_apply_force_to_center(floor, (b2sVec2){0.0, f}, true) == B2S_OK ? 0 : -1;
}

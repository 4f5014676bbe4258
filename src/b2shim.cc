// b2shim.cc: the project's only C++ and the only file that includes Box2D. See b2shim.h.
//
// Safety rules kept here:
//   - no exceptions: -fno-exceptions, allocation by malloc/realloc and new (std::nothrow);
//   - no Box2D assertion reachable: every input is checked (finite, in range, geometry above
//     Box2D's tolerances, mass properties that keep the inertia about the centre positive) before
//     Box2D sees it;
//   - handles: process-wide tables of records; a handle packs a slot index (low 20 bits) and the
//     slot's generation (high 12 bits). Freed slots go to the back of a FIFO free list and are
//     reused only once more than kReuseAfter slots are free, so a stale handle meets a new
//     generation only after very many reuses of its slot.
//   - Box2D objects carry their own handle id in userData.pointer, so Box2D lists (fixtures of a
//     body, joints, contacts) map back to handles.

#include "b2shim.h"

#include <box2d/box2d.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

namespace {

constexpr uint32_t kIndexBits = 20;
constexpr uint32_t kIndexMask = (1u << kIndexBits) - 1u;
constexpr uint32_t kMaxSlots = kIndexMask + 1u;
constexpr uint32_t kGenMax = (1u << (32u - kIndexBits)) - 1u;
constexpr uint32_t kReuseAfter = 64;

// Smallest inertia about the centre, relative to the inertia about the origin, that Box2D's float
// arithmetic in b2Body::ResetMassData can compute as positive with a wide margin.
constexpr double kMinCentralInertiaRatio = 1e-4;
// Smallest mass or central inertia (Box2D units) whose inverse is safely finite in float.
constexpr double kMinMassProperty = 1e-30;

struct WorldRec {
    b2World *world;
    double scale;
    double last_dt;
    double step_total_ms;
    uint64_t step_count;
};

struct BodyRec {
    b2Body *body;
    uint32_t world; // slot index of the owning world
};

struct FixtureRec {
    b2Fixture *fixture;
    uint32_t world;
    b2sFilter filter; // the filter the caller asked for
    bool collide;    // false: Box2D holds the filter {0, 0, 0}
};

struct JointRec {
    b2Joint *joint;
    uint32_t world;
};

template <typename T> struct Slot {
    T rec;
    uint32_t gen;
    uint32_t next_free;
    bool live;
};

template <typename T> struct Table {
    Slot<T> *slots;
    uint32_t used;
    uint32_t cap;
    uint32_t free_head;
    uint32_t free_tail;
    uint32_t free_count;
};

Table<WorldRec> g_worlds;
Table<BodyRec> g_bodies;
Table<FixtureRec> g_fixtures;
Table<JointRec> g_joints;

template <typename T> uint32_t make_id(const Table<T> &t, uint32_t index)
{
    return (t.slots[index].gen << kIndexBits) | index;
}

// Reserve a slot; its record is zeroed and it is live. Returns B2S_OK or an error.
template <typename T> int table_alloc(Table<T> &t, uint32_t *index)
{
    uint32_t i;
    if (t.free_count > kReuseAfter) {
        i = t.free_head;
        t.free_head = t.slots[i].next_free;
        t.free_count--;
    } else {
        if (t.used == kMaxSlots)
            return B2S_ERR_LIMIT;
        if (t.used == t.cap) {
            uint32_t ncap = t.cap ? t.cap * 2u : 64u;
            if (ncap > kMaxSlots)
                ncap = kMaxSlots;
            void *p = std::realloc(t.slots, sizeof(Slot<T>) * ncap);
            if (!p)
                return B2S_ERR_NOMEM;
            t.slots = static_cast<Slot<T> *>(p);
            t.cap = ncap;
        }
        i = t.used++;
        t.slots[i].gen = 1;
    }
    std::memset(&t.slots[i].rec, 0, sizeof(T));
    t.slots[i].live = true;
    t.slots[i].next_free = 0;
    *index = i;
    return B2S_OK;
}

template <typename T> void table_release(Table<T> &t, uint32_t i)
{
    Slot<T> &s = t.slots[i];
    s.live = false;
    s.gen = s.gen >= kGenMax ? 1u : s.gen + 1u;
    s.next_free = 0;
    if (t.free_count == 0)
        t.free_head = i;
    else
        t.slots[t.free_tail].next_free = i;
    t.free_tail = i;
    t.free_count++;
}

template <typename T> T *table_get(Table<T> &t, uint32_t id, uint32_t *index = nullptr)
{
    uint32_t i = id & kIndexMask;
    uint32_t gen = id >> kIndexBits;
    if (gen == 0 || i >= t.used)
        return nullptr;
    Slot<T> &s = t.slots[i];
    if (!s.live || s.gen != gen)
        return nullptr;
    if (index)
        *index = i;
    return &s.rec;
}

template <typename T> void table_release_id(Table<T> &t, uintptr_t id)
{
    uint32_t i;
    if (id <= 0xFFFFFFFFu && table_get(t, static_cast<uint32_t>(id), &i))
        table_release(t, i);
}

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
void set_err(char *err, size_t errsz, const char *fmt, ...)
{
    if (!err || errsz == 0)
        return;
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(err, errsz, fmt, ap);
    va_end(ap);
}

// A finite value whose magnitude times k (the conversion factor to Box2D units) is acceptable.
bool num_ok(double v, double k = 1.0)
{
    return std::isfinite(v) && std::fabs(v) * k <= B2S_MAX_ABS;
}

bool vec_ok(b2sVec2 v, double k)
{
    return num_ok(v.x, k) && num_ok(v.y, k);
}

b2Vec2 to_b2(b2sVec2 v, double k)
{
    return b2Vec2(static_cast<float>(v.x * k), static_cast<float>(v.y * k));
}

b2sVec2 from_b2(const b2Vec2 &v, double k)
{
    b2sVec2 r;
    r.x = static_cast<double>(v.x) / k;
    r.y = static_cast<double>(v.y) / k;
    return r;
}

b2sWorld world_handle(uint32_t index)
{
    b2sWorld h;
    h.id = make_id(g_worlds, index);
    return h;
}

b2sBody body_handle_of(b2Body *b)
{
    b2sBody h;
    h.id = static_cast<uint32_t>(b->GetUserData().pointer);
    return h;
}

b2sFixture fixture_handle_of(b2Fixture *f)
{
    b2sFixture h;
    h.id = static_cast<uint32_t>(f->GetUserData().pointer);
    return h;
}

WorldRec *get_world(b2sWorld h, uint32_t *index = nullptr)
{
    return table_get(g_worlds, h.id, index);
}

struct BodyCtx {
    b2Body *body;
    WorldRec *world;
    uint32_t world_index;
    double s;
};

bool get_body(b2sBody h, BodyCtx *c)
{
    BodyRec *r = table_get(g_bodies, h.id);
    if (!r)
        return false;
    Slot<WorldRec> &ws = g_worlds.slots[r->world];
    if (!ws.live)
        return false;
    c->body = r->body;
    c->world = &ws.rec;
    c->world_index = r->world;
    c->s = ws.rec.scale;
    return true;
}

struct FixtureCtx {
    FixtureRec *rec;
    uint32_t index;
    b2Fixture *fixture;
    double s;
};

bool get_fixture(b2sFixture h, FixtureCtx *c)
{
    uint32_t i;
    FixtureRec *r = table_get(g_fixtures, h.id, &i);
    if (!r || !g_worlds.slots[r->world].live)
        return false;
    c->rec = r;
    c->index = i;
    c->fixture = r->fixture;
    c->s = g_worlds.slots[r->world].rec.scale;
    return true;
}

const char *status_text(int status)
{
    switch (status) {
    case B2S_ERR_HANDLE:
        return "null or stale handle";
    case B2S_ERR_ARG:
        return "bad argument";
    case B2S_ERR_GEOMETRY:
        return "degenerate geometry";
    case B2S_ERR_STATE:
        return "not allowed in this state";
    case B2S_ERR_NOMEM:
        return "out of memory";
    case B2S_ERR_LIMIT:
        return "handle table full";
    default:
        return "unknown error";
    }
}

bool locked(const b2Body *b)
{
    return b->GetWorld()->IsLocked();
}

// Would b2Body::ResetMassData, run over the body's fixtures without `skip` and with an extra shape
// `extra` of density `extra_density` (Box2D units), reach its assertion m_I > 0 or produce a mass
// or inertia too small to invert? Computed in double, demanding a wide margin.
bool mass_reset_safe(const b2Body *b, const b2Fixture *skip, const b2Shape *extra,
                     float extra_density)
{
    if (b->GetType() != b2_dynamicBody)
        return true;
    double mass = 0.0, cx = 0.0, cy = 0.0, inertia = 0.0;
    auto add = [&](const b2MassData &md) {
        mass += md.mass;
        cx += static_cast<double>(md.mass) * md.center.x;
        cy += static_cast<double>(md.mass) * md.center.y;
        inertia += md.I;
    };
    for (const b2Fixture *f = b->GetFixtureList(); f; f = f->GetNext()) {
        if (f == skip || f->GetDensity() == 0.0f)
            continue;
        b2MassData md;
        f->GetMassData(&md);
        add(md);
    }
    if (extra && extra_density > 0.0f) {
        b2MassData md;
        extra->ComputeMass(&md, extra_density);
        add(md);
    }
    if (mass <= 0.0)
        return true; // Box2D then uses 1 kg and no rotational inertia from shapes
    if (mass < kMinMassProperty || !std::isfinite(mass) || mass > B2S_MAX_ABS)
        return false;
    if (b->IsFixedRotation() || inertia <= 0.0)
        return true;
    cx /= mass;
    cy /= mass;
    double central = inertia - mass * (cx * cx + cy * cy);
    return central > kMinCentralInertiaRatio * inertia && central > kMinMassProperty;
}

bool fixture_def_ok(const b2sFixtureDef *fd, double s, char *err, size_t errsz)
{
    if (!fd) {
        set_err(err, errsz, "fixture definition is NULL");
        return false;
    }
    if (!(num_ok(fd->density, 1.0 / (s * s)) && fd->density >= 0.0)) {
        set_err(err, errsz, "density must be finite and >= 0 kg/m^2 (got %g)", fd->density);
        return false;
    }
    if (!(num_ok(fd->friction) && fd->friction >= 0.0)) {
        set_err(err, errsz, "friction must be finite and >= 0 (got %g)", fd->friction);
        return false;
    }
    if (!(num_ok(fd->restitution) && fd->restitution >= 0.0)) {
        set_err(err, errsz, "restitution must be finite and >= 0 (got %g)", fd->restitution);
        return false;
    }
    if (!(num_ok(fd->restitution_threshold, s) && fd->restitution_threshold >= 0.0)) {
        set_err(err, errsz, "restitution threshold must be finite and >= 0 m/s (got %g)",
                fd->restitution_threshold);
        return false;
    }
    return true;
}

// The raw value of an enum field written by C code: C may store any int there, and loading an
// out-of-range value as the C++ enum type is undefined, so copy the bytes instead.
template <typename E> unsigned enum_raw(const E &e)
{
    static_assert(sizeof(E) == sizeof(unsigned), "enum is not int-sized");
    unsigned v;
    std::memcpy(&v, &e, sizeof v);
    return v;
}

b2Filter to_filter(b2sFilter f)
{
    b2Filter r;
    r.categoryBits = f.category_bits;
    r.maskBits = f.mask_bits;
    r.groupIndex = f.group_index;
    return r;
}

b2sFixture null_fixture()
{
    b2sFixture h;
    h.id = 0;
    return h;
}

// Shared tail of the fixture creators: the shape is valid, in Box2D units.
b2sFixture attach_shape(b2sBody body, const b2sFixtureDef *fd, const b2Shape &shape,
                        char *err, size_t errsz)
{
    BodyCtx bc;
    if (!get_body(body, &bc)) {
        set_err(err, errsz, "stale or null body handle");
        return null_fixture();
    }
    if (locked(bc.body)) {
        set_err(err, errsz, "world is locked (inside a step)");
        return null_fixture();
    }
    const double s = bc.s;
    b2FixtureDef d;
    d.shape = &shape;
    d.density = static_cast<float>(fd->density / (s * s));
    d.friction = static_cast<float>(fd->friction);
    d.restitution = static_cast<float>(fd->restitution);
    d.restitutionThreshold = static_cast<float>(fd->restitution_threshold * s);
    d.isSensor = fd->is_sensor;
    d.filter = to_filter(fd->filter);
    if (!mass_reset_safe(bc.body, nullptr, &shape, d.density)) {
        set_err(err, errsz,
                "fixture would leave the body with a mass or an inertia about its centre too "
                "small for Box2D (tiny shape, or far from the centre of mass)");
        return null_fixture();
    }
    uint32_t idx;
    int rc = table_alloc(g_fixtures, &idx);
    if (rc != B2S_OK) {
        set_err(err, errsz, "%s", status_text(rc));
        return null_fixture();
    }
    b2sFixture h;
    h.id = make_id(g_fixtures, idx);
    d.userData.pointer = h.id;
    b2Fixture *f = bc.body->CreateFixture(&d);
    if (!f) {
        table_release(g_fixtures, idx);
        set_err(err, errsz, "Box2D refused the fixture");
        return null_fixture();
    }
    FixtureRec &r = g_fixtures.slots[idx].rec;
    r.fixture = f;
    r.world = bc.world_index;
    r.filter = fd->filter;
    r.collide = true;
    return h;
}

float slop_sq()
{
    return b2_linearSlop * b2_linearSlop;
}

bool far_enough(const b2Vec2 &a, const b2Vec2 &b)
{
    // The same float expression as Box2D's assertion in b2ChainShape.
    return b2DistanceSquared(a, b) > slop_sq();
}

double cross3(const b2Vec2 &o, const b2Vec2 &a, const b2Vec2 &b)
{
    return (static_cast<double>(a.x) - o.x) * (static_cast<double>(b.y) - o.y) -
           (static_cast<double>(a.y) - o.y) * (static_cast<double>(b.x) - o.x);
}

// Common checks of the force/impulse functions: valid handle, dynamic body.
int dynamic_body(b2sBody body, BodyCtx *c)
{
    if (!get_body(body, c))
        return B2S_ERR_HANDLE;
    if (c->body->GetType() != b2_dynamicBody)
        return B2S_ERR_STATE;
    return B2S_OK;
}

} // namespace

extern "C" {

/* ------------------------------------------------------------------ general */

/* ------------------------------------------------------------------ world */

b2sWorldDef b2s_world_default_def(void)
{
    b2sWorldDef d;
    d.gravity.x = 0.0;
    d.gravity.y = -9.8;
    d.length_scale = 1.0;
    d.allow_sleep = true;
    d.warm_starting = true;
    d.continuous = true;
    d.sub_stepping = false;
    return d;
}

b2sWorld b2s_world_create(const b2sWorldDef *def, char *err, size_t errsz)
{
    b2sWorld none;
    none.id = 0;
    if (!def) {
        set_err(err, errsz, "world definition is NULL");
        return none;
    }
    const double s = def->length_scale;
    if (!(std::isfinite(s) && s >= 1e-3 && s <= 1e3)) {
        set_err(err, errsz, "length_scale must be in [1e-3, 1e3] (got %g)", s);
        return none;
    }
    if (!vec_ok(def->gravity, s)) {
        set_err(err, errsz, "gravity must be finite");
        return none;
    }
    uint32_t idx;
    int rc = table_alloc(g_worlds, &idx);
    if (rc != B2S_OK) {
        set_err(err, errsz, "%s", status_text(rc));
        return none;
    }
    /* Box2D 2.4 does not check its own allocations (b2Alloc's malloc is used as it comes): short of
     * memory, it would crash in a body's fixture or the first contact instead of saying so.  What can
     * be checked is checked here: a scene and the contacts a run makes take well under
     * kBox2dReserve, and if that much address space cannot be had now the world is refused. */
    const size_t kBox2dReserve = size_t(4) << 20;
    void *probe = std::malloc(kBox2dReserve);
    if (!probe) {
        table_release(g_worlds, idx);
        set_err(err, errsz, "out of memory (a Box2D scene needs some 4 MB more than there is)");
        return none;
    }
    std::free(probe);
    b2World *w = new (std::nothrow) b2World(to_b2(def->gravity, s));
    if (!w) {
        table_release(g_worlds, idx);
        set_err(err, errsz, "out of memory");
        return none;
    }
    w->SetAllowSleeping(def->allow_sleep);
    w->SetWarmStarting(def->warm_starting);
    w->SetContinuousPhysics(def->continuous);
    w->SetSubStepping(def->sub_stepping);
    WorldRec &r = g_worlds.slots[idx].rec;
    r.world = w;
    r.scale = s;
    r.last_dt = 0.0;
    r.step_total_ms = 0.0;
    r.step_count = 0;
    return world_handle(idx);
}

int b2s_world_destroy(b2sWorld world)
{
    uint32_t idx;
    WorldRec *r = get_world(world, &idx);
    if (!r)
        return B2S_ERR_HANDLE;
    b2World *w = r->world;
    if (w->IsLocked())
        return B2S_ERR_STATE;
    for (b2Joint *j = w->GetJointList(); j; j = j->GetNext())
        table_release_id(g_joints, j->GetUserData().pointer);
    for (b2Body *b = w->GetBodyList(); b; b = b->GetNext()) {
        for (b2Fixture *f = b->GetFixtureList(); f; f = f->GetNext())
            table_release_id(g_fixtures, f->GetUserData().pointer);
        table_release_id(g_bodies, b->GetUserData().pointer);
    }
    delete w;
    table_release(g_worlds, idx);
    return B2S_OK;
}

int b2s_world_step(b2sWorld world, double dt_s, int velocity_iterations, int position_iterations)
{
    WorldRec *r = get_world(world);
    if (!r)
        return B2S_ERR_HANDLE;
    if (!(num_ok(dt_s) && dt_s >= 0.0))
        return B2S_ERR_ARG;
    if (velocity_iterations < 1 || velocity_iterations > 1000 || position_iterations < 0 ||
        position_iterations > 1000)
        return B2S_ERR_ARG;
    if (r->world->IsLocked())
        return B2S_ERR_STATE;
    r->world->Step(static_cast<float>(dt_s), velocity_iterations, position_iterations);
    if (dt_s > 0.0)
        r->last_dt = dt_s;
    r->step_count++;
    r->step_total_ms += r->world->GetProfile().step;
    return B2S_OK;
}

int b2s_world_get_profile(b2sWorld world, b2sProfile *profile)
{
    WorldRec *r = get_world(world);
    if (!r)
        return B2S_ERR_HANDLE;
    if (!profile)
        return B2S_ERR_ARG;
    const b2Profile &p = r->world->GetProfile();
    profile->step_ms = p.step;
    profile->collide_ms = p.collide;
    profile->solve_ms = p.solve;
    profile->solve_init_ms = p.solveInit;
    profile->solve_velocity_ms = p.solveVelocity;
    profile->solve_position_ms = p.solvePosition;
    profile->broadphase_ms = p.broadphase;
    profile->solve_toi_ms = p.solveTOI;
    profile->step_total_ms = r->step_total_ms;
    profile->step_count = r->step_count;
    return B2S_OK;
}

/* ------------------------------------------------------------------ bodies */

b2sBodyDef b2s_body_default_def(void)
{
    b2sBodyDef d;
    d.type = B2S_BODY_STATIC;
    d.position.x = 0.0;
    d.position.y = 0.0;
    d.angle = 0.0;
    d.linear_velocity.x = 0.0;
    d.linear_velocity.y = 0.0;
    d.angular_velocity = 0.0;
    d.linear_damping = 0.0;
    d.angular_damping = 0.0;
    d.gravity_scale = 1.0;
    d.allow_sleep = true;
    d.awake = true;
    d.fixed_rotation = false;
    d.bullet = false;
    d.enabled = true;
    return d;
}

b2sBody b2s_body_create(b2sWorld world, const b2sBodyDef *def, char *err, size_t errsz)
{
    b2sBody none;
    none.id = 0;
    uint32_t widx;
    WorldRec *w = get_world(world, &widx);
    if (!w) {
        set_err(err, errsz, "stale or null world handle");
        return none;
    }
    if (!def) {
        set_err(err, errsz, "body definition is NULL");
        return none;
    }
    const double s = w->scale;
    const unsigned type = enum_raw(def->type);
    if (type > B2S_BODY_DYNAMIC) {
        set_err(err, errsz, "unknown body type %d", static_cast<int>(type));
        return none;
    }
    if (!vec_ok(def->position, s) || !num_ok(def->angle)) {
        set_err(err, errsz, "position and angle must be finite");
        return none;
    }
    if (!vec_ok(def->linear_velocity, s) || !num_ok(def->angular_velocity)) {
        set_err(err, errsz, "velocities must be finite");
        return none;
    }
    if (!(num_ok(def->linear_damping) && def->linear_damping >= 0.0 &&
          num_ok(def->angular_damping) && def->angular_damping >= 0.0)) {
        set_err(err, errsz, "damping must be finite and >= 0 1/s");
        return none;
    }
    if (!num_ok(def->gravity_scale)) {
        set_err(err, errsz, "gravity_scale must be finite");
        return none;
    }
    if (w->world->IsLocked()) {
        set_err(err, errsz, "world is locked (inside a step)");
        return none;
    }
    uint32_t idx;
    int rc = table_alloc(g_bodies, &idx);
    if (rc != B2S_OK) {
        set_err(err, errsz, "%s", status_text(rc));
        return none;
    }
    b2sBody h;
    h.id = make_id(g_bodies, idx);
    b2BodyDef bd;
    bd.type = static_cast<b2BodyType>(type);
    bd.position = to_b2(def->position, s);
    bd.angle = static_cast<float>(def->angle);
    bd.linearVelocity = to_b2(def->linear_velocity, s);
    bd.angularVelocity = static_cast<float>(def->angular_velocity);
    bd.linearDamping = static_cast<float>(def->linear_damping);
    bd.angularDamping = static_cast<float>(def->angular_damping);
    bd.gravityScale = static_cast<float>(def->gravity_scale);
    bd.allowSleep = def->allow_sleep;
    bd.awake = def->awake;
    bd.fixedRotation = def->fixed_rotation;
    bd.bullet = def->bullet;
    bd.enabled = def->enabled;
    bd.userData.pointer = h.id;
    b2Body *b = w->world->CreateBody(&bd);
    if (!b) {
        table_release(g_bodies, idx);
        set_err(err, errsz, "Box2D refused the body");
        return none;
    }
    g_bodies.slots[idx].rec.body = b;
    g_bodies.slots[idx].rec.world = widx;
    return h;
}

int b2s_body_get_transform(b2sBody body, b2sVec2 *position, double *angle)
{
    BodyCtx c;
    if (!get_body(body, &c))
        return B2S_ERR_HANDLE;
    if (position)
        *position = from_b2(c.body->GetPosition(), c.s);
    if (angle)
        *angle = c.body->GetAngle();
    return B2S_OK;
}

int b2s_body_set_transform(b2sBody body, b2sVec2 position, double angle)
{
    BodyCtx c;
    if (!get_body(body, &c))
        return B2S_ERR_HANDLE;
    if (!vec_ok(position, c.s) || !num_ok(angle))
        return B2S_ERR_ARG;
    if (locked(c.body))
        return B2S_ERR_STATE;
    c.body->SetTransform(to_b2(position, c.s), static_cast<float>(angle));
    c.body->SetAwake(true); // a sleeping body moved elsewhere would otherwise hang there
    return B2S_OK;
}

int b2s_body_get_world_center(b2sBody body, b2sVec2 *center)
{
    BodyCtx c;
    if (!get_body(body, &c))
        return B2S_ERR_HANDLE;
    if (!center)
        return B2S_ERR_ARG;
    *center = from_b2(c.body->GetWorldCenter(), c.s);
    return B2S_OK;
}

int b2s_body_get_velocity(b2sBody body, b2sVec2 *linear, double *angular)
{
    BodyCtx c;
    if (!get_body(body, &c))
        return B2S_ERR_HANDLE;
    if (linear)
        *linear = from_b2(c.body->GetLinearVelocity(), c.s);
    if (angular)
        *angular = c.body->GetAngularVelocity();
    return B2S_OK;
}

int b2s_body_set_velocity(b2sBody body, b2sVec2 linear, double angular)
{
    BodyCtx c;
    if (!get_body(body, &c))
        return B2S_ERR_HANDLE;
    if (!vec_ok(linear, c.s) || !num_ok(angular))
        return B2S_ERR_ARG;
    if (c.body->GetType() == b2_staticBody)
        return B2S_ERR_STATE;
    c.body->SetLinearVelocity(to_b2(linear, c.s));
    c.body->SetAngularVelocity(static_cast<float>(angular));
    c.body->SetAwake(true); // Box2D wakes only for a non-zero velocity
    return B2S_OK;
}

int b2s_body_apply_force(b2sBody body, b2sVec2 force, b2sVec2 point, bool wake)
{
    BodyCtx c;
    int rc = dynamic_body(body, &c);
    if (rc != B2S_OK)
        return rc;
    if (!vec_ok(force, c.s) || !vec_ok(point, c.s))
        return B2S_ERR_ARG;
    c.body->ApplyForce(to_b2(force, c.s), to_b2(point, c.s), wake);
    return B2S_OK;
}

int b2s_body_apply_force_to_center(b2sBody body, b2sVec2 force, bool wake)
{
    BodyCtx c;
    int rc = dynamic_body(body, &c);
    if (rc != B2S_OK)
        return rc;
    if (!vec_ok(force, c.s))
        return B2S_ERR_ARG;
    c.body->ApplyForceToCenter(to_b2(force, c.s), wake);
    return B2S_OK;
}

int b2s_body_apply_torque(b2sBody body, double torque, bool wake)
{
    BodyCtx c;
    int rc = dynamic_body(body, &c);
    if (rc != B2S_OK)
        return rc;
    if (!num_ok(torque, c.s * c.s))
        return B2S_ERR_ARG;
    c.body->ApplyTorque(static_cast<float>(torque * c.s * c.s), wake);
    return B2S_OK;
}

int b2s_body_set_mass_data(b2sBody body, const b2sMassData *mass_data)
{
    BodyCtx c;
    int rc = dynamic_body(body, &c);
    if (rc != B2S_OK)
        return rc;
    if (!mass_data)
        return B2S_ERR_ARG;
    const double s = c.s;
    if (!(num_ok(mass_data->mass) && mass_data->mass >= kMinMassProperty))
        return B2S_ERR_ARG;
    if (!vec_ok(mass_data->center, s))
        return B2S_ERR_ARG;
    if (!(num_ok(mass_data->inertia, s * s) && mass_data->inertia >= 0.0))
        return B2S_ERR_ARG;
    if (locked(c.body))
        return B2S_ERR_STATE;
    b2MassData md;
    md.mass = static_cast<float>(mass_data->mass);
    md.center = to_b2(mass_data->center, s);
    md.I = static_cast<float>(mass_data->inertia * s * s);
    if (md.I > 0.0f && !c.body->IsFixedRotation()) {
        // Box2D computes m_I = I - m |c|^2 in float and asserts m_I > 0: check both precisions.
        const float central_f = md.I - md.mass * b2Dot(md.center, md.center);
        const double central = mass_data->inertia * s * s -
                               mass_data->mass * (static_cast<double>(md.center.x) * md.center.x +
                                                  static_cast<double>(md.center.y) * md.center.y);
        if (!(central_f > 0.0f) || !(central >= kMinMassProperty) ||
            !(static_cast<double>(central_f) >= kMinMassProperty))
            return B2S_ERR_ARG;
    }
    c.body->SetMassData(&md);
    return B2S_OK;
}

/* ------------------------------------------------------------------ fixtures */

b2sFixtureDef b2s_fixture_default_def(void)
{
    b2sFixtureDef d;
    d.density = 0.0;
    d.friction = 0.2;
    d.restitution = 0.0;
    d.restitution_threshold = 1.0;
    d.is_sensor = false;
    d.filter.category_bits = 0x0001;
    d.filter.mask_bits = 0xFFFF;
    d.filter.group_index = 0;
    return d;
}

b2sChainDef b2s_chain_default_def(void)
{
    b2sChainDef d;
    d.vertices = nullptr;
    d.count = 0;
    d.loop = false;
    d.solid_side = B2S_CHAIN_RIGHT;
    d.has_ghosts = false;
    d.prev_vertex.x = 0.0;
    d.prev_vertex.y = 0.0;
    d.next_vertex.x = 0.0;
    d.next_vertex.y = 0.0;
    return d;
}

b2sFixture b2s_fixture_create_circle(b2sBody body, const b2sFixtureDef *def, b2sVec2 center,
                                     double radius, char *err, size_t errsz)
{
    BodyCtx bc;
    if (!get_body(body, &bc)) {
        set_err(err, errsz, "stale or null body handle");
        return null_fixture();
    }
    const double s = bc.s;
    if (!fixture_def_ok(def, s, err, errsz))
        return null_fixture();
    if (!vec_ok(center, s)) {
        set_err(err, errsz, "circle centre must be finite");
        return null_fixture();
    }
    if (!(num_ok(radius, s) && radius > 0.0 && static_cast<float>(radius * s) > 0.0f)) {
        set_err(err, errsz, "circle radius must be finite and > 0 m (got %g)", radius);
        return null_fixture();
    }
    b2CircleShape shape;
    shape.m_p = to_b2(center, s);
    shape.m_radius = static_cast<float>(radius * s);
    return attach_shape(body, def, shape, err, errsz);
}

b2sFixture b2s_fixture_create_box(b2sBody body, const b2sFixtureDef *def, double half_width,
                                  double half_height, b2sVec2 center, double angle, char *err,
                                  size_t errsz)
{
    BodyCtx bc;
    if (!get_body(body, &bc)) {
        set_err(err, errsz, "stale or null body handle");
        return null_fixture();
    }
    const double s = bc.s;
    if (!fixture_def_ok(def, s, err, errsz))
        return null_fixture();
    if (!vec_ok(center, s) || !num_ok(angle)) {
        set_err(err, errsz, "box centre and angle must be finite");
        return null_fixture();
    }
    const double min_half = 0.5 * b2_linearSlop / s;
    if (!(num_ok(half_width, s) && num_ok(half_height, s) && half_width > min_half &&
          half_height > min_half)) {
        set_err(err, errsz, "box half sizes must be finite and > %g m (got %g x %g)", min_half,
                half_width, half_height);
        return null_fixture();
    }
    b2PolygonShape shape;
    shape.SetAsBox(static_cast<float>(half_width * s), static_cast<float>(half_height * s),
                   to_b2(center, s), static_cast<float>(angle));
    return attach_shape(body, def, shape, err, errsz);
}

b2sFixture b2s_fixture_create_polygon(b2sBody body, const b2sFixtureDef *def,
                                      const b2sVec2 *vertices, int count, char *err,
                                      size_t errsz)
{
    BodyCtx bc;
    if (!get_body(body, &bc)) {
        set_err(err, errsz, "stale or null body handle");
        return null_fixture();
    }
    const double s = bc.s;
    if (!fixture_def_ok(def, s, err, errsz))
        return null_fixture();
    if (!vertices || count < 3 || count > b2_maxPolygonVertices) {
        set_err(err, errsz, "polygon needs 3..%d vertices (got %d)", b2_maxPolygonVertices,
                count);
        return null_fixture();
    }
    b2Vec2 v[b2_maxPolygonVertices];
    for (int i = 0; i < count; ++i) {
        if (!vec_ok(vertices[i], s)) {
            set_err(err, errsz, "polygon vertex %d is not finite", i);
            return null_fixture();
        }
        v[i] = to_b2(vertices[i], s);
    }
    for (int i = 0; i < count; ++i)
        for (int j = i + 1; j < count; ++j)
            if (!far_enough(v[i], v[j])) {
                set_err(err, errsz, "polygon vertices %d and %d are closer than %g m", i, j,
                        b2_linearSlop / s);
                return null_fixture();
            }
    // Strict convex hull (Andrew's monotone chain): every vertex must be on it.
    int order[b2_maxPolygonVertices];
    for (int i = 0; i < count; ++i)
        order[i] = i;
    for (int i = 1; i < count; ++i) // insertion sort by (x, y)
        for (int j = i; j > 0; --j) {
            const b2Vec2 &a = v[order[j - 1]], &b = v[order[j]];
            if (a.x < b.x || (a.x == b.x && a.y <= b.y))
                break;
            int t = order[j - 1];
            order[j - 1] = order[j];
            order[j] = t;
        }
    int hull[2 * b2_maxPolygonVertices];
    int k = 0;
    for (int i = 0; i < count; ++i) {
        while (k >= 2 && cross3(v[hull[k - 2]], v[hull[k - 1]], v[order[i]]) <= 0.0)
            --k;
        hull[k++] = order[i];
    }
    for (int i = count - 2, lower = k + 1; i >= 0; --i) {
        while (k >= lower && cross3(v[hull[k - 2]], v[hull[k - 1]], v[order[i]]) <= 0.0)
            --k;
        hull[k++] = order[i];
    }
    const int hull_count = k - 1; // the last point repeats the first
    if (hull_count != count) {
        set_err(err, errsz, "polygon is not strictly convex (%d of %d vertices on the hull)",
                hull_count < 0 ? 0 : hull_count, count);
        return null_fixture();
    }
    b2Vec2 ccw[b2_maxPolygonVertices];
    double area2 = 0.0;
    for (int i = 0; i < count; ++i) {
        ccw[i] = v[hull[i]];
        area2 += cross3(b2Vec2(0.0f, 0.0f), v[hull[i]], v[hull[(i + 1) % count]]);
    }
    if (!(0.5 * area2 > static_cast<double>(slop_sq()))) {
        set_err(err, errsz, "polygon area %g m^2 is too small", 0.5 * area2 / (s * s));
        return null_fixture();
    }
    b2PolygonShape shape;
    shape.Set(ccw, count);
    return attach_shape(body, def, shape, err, errsz);
}

b2sFixture b2s_fixture_create_edge(b2sBody body, const b2sFixtureDef *def, b2sVec2 v1,
                                   b2sVec2 v2, char *err, size_t errsz)
{
    BodyCtx bc;
    if (!get_body(body, &bc)) {
        set_err(err, errsz, "stale or null body handle");
        return null_fixture();
    }
    const double s = bc.s;
    if (!fixture_def_ok(def, s, err, errsz))
        return null_fixture();
    if (!vec_ok(v1, s) || !vec_ok(v2, s)) {
        set_err(err, errsz, "edge vertices must be finite");
        return null_fixture();
    }
    const b2Vec2 a = to_b2(v1, s), b = to_b2(v2, s);
    if (!far_enough(a, b)) {
        set_err(err, errsz, "edge is shorter than %g m", b2_linearSlop / s);
        return null_fixture();
    }
    b2EdgeShape shape;
    shape.SetTwoSided(a, b);
    return attach_shape(body, def, shape, err, errsz);
}

b2sFixture b2s_fixture_create_chain(b2sBody body, const b2sFixtureDef *def,
                                    const b2sChainDef *chain, char *err, size_t errsz)
{
    BodyCtx bc;
    if (!get_body(body, &bc)) {
        set_err(err, errsz, "stale or null body handle");
        return null_fixture();
    }
    const double s = bc.s;
    if (!fixture_def_ok(def, s, err, errsz))
        return null_fixture();
    if (!chain) {
        set_err(err, errsz, "chain definition is NULL");
        return null_fixture();
    }
    const unsigned side = enum_raw(chain->solid_side);
    if (side > B2S_CHAIN_OUTSIDE) {
        set_err(err, errsz, "unknown chain side %d", static_cast<int>(side));
        return null_fixture();
    }
    const int min_count = chain->loop ? 3 : 2;
    if (!chain->vertices || chain->count < min_count || chain->count > (1 << 24)) {
        set_err(err, errsz, "%s needs at least %d vertices (got %d)",
                chain->loop ? "a loop" : "an open chain", min_count, chain->count);
        return null_fixture();
    }
    if (!chain->loop && (side == B2S_CHAIN_INSIDE || side == B2S_CHAIN_OUTSIDE)) {
        set_err(err, errsz, "inside/outside needs a loop; use right/left for open chains");
        return null_fixture();
    }
    const int n = chain->count;
    b2Vec2 *v = static_cast<b2Vec2 *>(std::malloc(sizeof(b2Vec2) * static_cast<size_t>(n)));
    if (!v) {
        set_err(err, errsz, "out of memory");
        return null_fixture();
    }
    b2sFixture result = null_fixture();
    bool ok = true;
    for (int i = 0; i < n && ok; ++i) {
        if (!vec_ok(chain->vertices[i], s)) {
            set_err(err, errsz, "chain vertex %d is not finite", i);
            ok = false;
        } else {
            v[i] = to_b2(chain->vertices[i], s);
        }
    }
    b2Vec2 prev(0.0f, 0.0f), next(0.0f, 0.0f);
    bool reverse = side == B2S_CHAIN_LEFT;
    if (ok && chain->loop && (side == B2S_CHAIN_INSIDE || side == B2S_CHAIN_OUTSIDE)) {
        double area2 = 0.0;
        for (int i = 0; i < n; ++i)
            area2 += cross3(v[0], v[i], v[(i + 1) % n]);
        if (!(std::fabs(0.5 * area2) > static_cast<double>(slop_sq()))) {
            set_err(err, errsz, "loop encloses no area: its winding is undefined");
            ok = false;
        }
        const bool ccw = area2 > 0.0;
        // Right-hand side solid: a clockwise loop is solid inside, a counter-clockwise outside.
        reverse = side == B2S_CHAIN_INSIDE ? ccw : !ccw;
    }
    if (ok && !chain->loop && chain->has_ghosts) {
        if (!vec_ok(chain->prev_vertex, s) || !vec_ok(chain->next_vertex, s)) {
            set_err(err, errsz, "ghost vertices must be finite");
            ok = false;
        } else {
            prev = to_b2(chain->prev_vertex, s);
            next = to_b2(chain->next_vertex, s);
        }
    }
    if (ok && reverse) {
        for (int i = 0, j = n - 1; i < j; ++i, --j) {
            b2Vec2 t = v[i];
            v[i] = v[j];
            v[j] = t;
        }
        b2Vec2 t = prev;
        prev = next;
        next = t;
    }
    if (ok && !chain->loop && !chain->has_ghosts) {
        // Free ends: each ghost makes a right-angle bend towards the open (left) side, so that
        // Box2D treats the end vertices as convex corners that collide, instead of as joints to
        // a wall that goes on (which lets a shape just past the end slip by).
        const b2Vec2 d0 = v[1] - v[0], d1 = v[n - 1] - v[n - 2];
        prev = v[0] + b2Vec2(-d0.y, d0.x);
        next = v[n - 1] + b2Vec2(-d1.y, d1.x);
    }
    for (int i = 1; i < n && ok; ++i)
        if (!far_enough(v[i - 1], v[i])) {
            set_err(err, errsz, "chain vertices %d and %d are closer than %g m",
                    reverse ? n - i : i - 1, reverse ? n - 1 - i : i, b2_linearSlop / s);
            ok = false;
        }
    if (ok && chain->loop && !far_enough(v[n - 1], v[0])) {
        set_err(err, errsz, "the last and the first loop vertices are closer than %g m "
                            "(do not repeat the first vertex)", b2_linearSlop / s);
        ok = false;
    }
    if (ok && !chain->loop && (!far_enough(prev, v[0]) || !far_enough(v[n - 1], next))) {
        set_err(err, errsz, "ghost vertices are closer than %g m to their neighbours",
                b2_linearSlop / s);
        ok = false;
    }
    if (ok) {
        b2ChainShape shape;
        if (chain->loop)
            shape.CreateLoop(v, n);
        else
            shape.CreateChain(v, n, prev, next);
        result = attach_shape(body, def, shape, err, errsz);
    }
    std::free(v);
    return result;
}

int b2s_fixture_destroy(b2sFixture fixture)
{
    FixtureCtx c;
    if (!get_fixture(fixture, &c))
        return B2S_ERR_HANDLE;
    b2Body *b = c.fixture->GetBody();
    if (locked(b))
        return B2S_ERR_STATE;
    if (c.fixture->GetDensity() > 0.0f && !mass_reset_safe(b, c.fixture, nullptr, 0.0f))
        return B2S_ERR_GEOMETRY;
    table_release(g_fixtures, c.index);
    b->DestroyFixture(c.fixture);
    return B2S_OK;
}

/* ------------------------------------------------------------------ revolute joints */

b2sRevoluteDef b2s_revolute_default_def(void)
{
    b2sRevoluteDef d;
    d.body_a.id = 0;
    d.body_b.id = 0;
    d.anchor.x = 0.0;
    d.anchor.y = 0.0;
    d.collide_connected = false;
    d.enable_limit = false;
    d.lower_angle = 0.0;
    d.upper_angle = 0.0;
    d.enable_motor = false;
    d.motor_speed = 0.0;
    d.max_motor_torque = 0.0;
    return d;
}

/* The checks every joint's two bodies pass: live handles, one world, two bodies. */
static bool joint_bodies(b2sBody ha, b2sBody hb, BodyCtx *a, BodyCtx *b, char *err, size_t errsz)
{
    if (!get_body(ha, a) || !get_body(hb, b)) {
        set_err(err, errsz, "stale or null body handle");
        return false;
    }
    if (a->world_index != b->world_index) {
        set_err(err, errsz, "the two bodies are in different worlds");
        return false;
    }
    if (a->body == b->body) {
        set_err(err, errsz, "a joint needs two different bodies");
        return false;
    }
    return true;
}

/* Creates the joint JD (filled but for its user data) in A's world and gives it a handle. */
static b2sJoint joint_add(const BodyCtx &a, b2JointDef *jd, char *err, size_t errsz)
{
    b2sJoint none;
    none.id = 0;
    if (locked(a.body)) {
        set_err(err, errsz, "world is locked (inside a step)");
        return none;
    }
    uint32_t idx;
    int rc = table_alloc(g_joints, &idx);
    if (rc != B2S_OK) {
        set_err(err, errsz, "%s", status_text(rc));
        return none;
    }
    b2sJoint h;
    h.id = make_id(g_joints, idx);
    jd->userData.pointer = h.id;
    b2Joint *j = a.world->world->CreateJoint(jd);
    if (!j) {
        table_release(g_joints, idx);
        set_err(err, errsz, "Box2D refused the joint");
        return none;
    }
    g_joints.slots[idx].rec.joint = j;
    g_joints.slots[idx].rec.world = a.world_index;
    return h;
}

b2sJoint b2s_revolute_create(const b2sRevoluteDef *def, char *err, size_t errsz)
{
    b2sJoint none;
    none.id = 0;
    if (!def) {
        set_err(err, errsz, "revolute definition is NULL");
        return none;
    }
    BodyCtx a, b;
    if (!joint_bodies(def->body_a, def->body_b, &a, &b, err, errsz))
        return none;
    const double s = a.s;
    if (!vec_ok(def->anchor, s)) {
        set_err(err, errsz, "anchor must be finite");
        return none;
    }
    if (!(num_ok(def->lower_angle) && num_ok(def->upper_angle) &&
          def->lower_angle <= def->upper_angle)) {
        set_err(err, errsz, "limits must be finite with lower <= upper (got %g, %g)",
                def->lower_angle, def->upper_angle);
        return none;
    }
    if (!num_ok(def->motor_speed) ||
        !(num_ok(def->max_motor_torque, s * s) && def->max_motor_torque >= 0.0)) {
        set_err(err, errsz, "motor speed must be finite and max torque finite and >= 0");
        return none;
    }
    b2RevoluteJointDef jd;
    jd.Initialize(a.body, b.body, to_b2(def->anchor, s));
    jd.collideConnected = def->collide_connected;
    jd.enableLimit = def->enable_limit;
    jd.lowerAngle = static_cast<float>(def->lower_angle);
    jd.upperAngle = static_cast<float>(def->upper_angle);
    jd.enableMotor = def->enable_motor;
    jd.motorSpeed = static_cast<float>(def->motor_speed);
    jd.maxMotorTorque = static_cast<float>(def->max_motor_torque * s * s);
    return joint_add(a, &jd, err, errsz);
}

/* ------------------------------------------------------------------ prismatic joints */

b2sPrismaticDef b2s_prismatic_default_def(void)
{
    b2sPrismaticDef d;
    d.body_a.id = 0;
    d.body_b.id = 0;
    d.anchor.x = 0.0;
    d.anchor.y = 0.0;
    d.axis.x = 0.0;
    d.axis.y = 1.0;
    d.collide_connected = false;
    return d;
}

b2sJoint b2s_prismatic_create(const b2sPrismaticDef *def, char *err, size_t errsz)
{
    b2sJoint none;
    none.id = 0;
    if (!def) {
        set_err(err, errsz, "prismatic definition is NULL");
        return none;
    }
    BodyCtx a, b;
    if (!joint_bodies(def->body_a, def->body_b, &a, &b, err, errsz))
        return none;
    const double s = a.s;
    double n = std::hypot(def->axis.x, def->axis.y);
    if (!vec_ok(def->anchor, s) || !num_ok(n) || !(n > 0.0)) {
        set_err(err, errsz, "anchor must be finite and the axis finite and non-zero");
        return none;
    }
    b2PrismaticJointDef jd;
    jd.Initialize(a.body, b.body, to_b2(def->anchor, s),
                  b2Vec2(static_cast<float>(def->axis.x / n), static_cast<float>(def->axis.y / n)));
    jd.collideConnected = def->collide_connected;
    return joint_add(a, &jd, err, errsz);
}

/* ------------------------------------------------------------------ contacts */

int b2s_body_get_contacts(b2sBody body, b2sContactInfo *out, int capacity)
{
    BodyCtx bc;
    if (!get_body(body, &bc))
        return B2S_ERR_HANDLE;
    if (capacity < 0 || (capacity > 0 && !out))
        return B2S_ERR_ARG;
    const double s = bc.s;
    int n = 0;
    for (b2ContactEdge *ce = bc.body->GetContactList(); ce; ce = ce->next) {
        b2Contact *c = ce->contact;
        if (!c->IsTouching())
            continue;
        if (n < capacity) {
            b2Fixture *fa = c->GetFixtureA(), *fb = c->GetFixtureB();
            const bool mine_is_a = fa->GetBody() == bc.body;
            b2Fixture *mine = mine_is_a ? fa : fb, *theirs = mine_is_a ? fb : fa;
            b2sContactInfo &ci = out[n];
            std::memset(&ci, 0, sizeof ci);
            ci.other = body_handle_of(ce->other);
            ci.fixture = fixture_handle_of(mine);
            ci.other_fixture = fixture_handle_of(theirs);
            ci.is_sensor = fa->IsSensor() || fb->IsSensor();
            const b2Manifold *m = c->GetManifold();
            ci.point_count = m->pointCount;
            if (m->pointCount > 0) {
                b2WorldManifold wm;
                c->GetWorldManifold(&wm);
                const double sign = mine_is_a ? 1.0 : -1.0;
                ci.normal.x = sign * wm.normal.x;
                ci.normal.y = sign * wm.normal.y;
                double px = 0.0, py = 0.0, sep = 0.0;
                for (int i = 0; i < m->pointCount; ++i) {
                    px += wm.points[i].x;
                    py += wm.points[i].y;
                    if (i == 0 || wm.separations[i] < sep)
                        sep = wm.separations[i];
                    ci.normal_impulse += m->points[i].normalImpulse;
                    ci.tangent_impulse += m->points[i].tangentImpulse;
                }
                ci.point.x = px / m->pointCount / s;
                ci.point.y = py / m->pointCount / s;
                ci.separation = sep / s;
                ci.normal_impulse /= s;
                ci.tangent_impulse /= s;
            }
        }
        ++n;
    }
    return n;
}

} // extern "C"

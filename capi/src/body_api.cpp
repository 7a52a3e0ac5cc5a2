// Rigid bodies and their fixtures (Box2D 2.4, owned by the world). Every value Box2D
// asserts on is checked here first.
#include <box2d/b2_body.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_world.h>

#include <algorithm>
#include <string>
#include <vector>

#include "checks.h"
#include "errors.h"
#include "shapes.h"
#include "world.h"

using namespace surge;
using namespace surge::capi;

namespace {


surge_shape_type shapeTypeOf(b2Shape::Type type) {
  switch (type) {
    case b2Shape::e_circle:
      return SURGE_SHAPE_CIRCLE;
    case b2Shape::e_edge:
      return SURGE_SHAPE_EDGE;
    case b2Shape::e_polygon:
      return SURGE_SHAPE_POLYGON;
    default:
      return SURGE_SHAPE_CHAIN;
  }
}

// The ids of a list of Box2D objects (given newest first), into a caller's array.
template <class Object, class Next>
void listIds(const World& world, Object* first, Next next, auto* out, uint32_t capacity, uint32_t* count,
             bool oldestFirst) {
  requirePointer(count, "count");
  if (capacity > 0) requirePointer(out, "out");
  std::vector<Object*> objects;
  for (Object* o = first; o != nullptr; o = next(o)) objects.push_back(o);
  if (oldestFirst) std::reverse(objects.begin(), objects.end());
  const std::size_t n = std::min<std::size_t>(capacity, objects.size());
  for (std::size_t k = 0; k < n; ++k) out[k] = world.idOf(objects[k]);
  *count = static_cast<uint32_t>(objects.size());
}

}  // namespace

extern "C" {

surge_body_def surge_default_body_def(void) {
  const b2BodyDef d;
  surge_body_def def{};
  def.type = static_cast<surge_body_type>(d.type);
  def.position = capi::toC(d.position);
  def.angle = d.angle;
  def.linear_velocity = capi::toC(d.linearVelocity);
  def.angular_velocity = d.angularVelocity;
  def.linear_damping = d.linearDamping;
  def.angular_damping = d.angularDamping;
  def.gravity_scale = d.gravityScale;
  def.allow_sleep = d.allowSleep;
  def.awake = d.awake;
  def.fixed_rotation = d.fixedRotation;
  def.bullet = d.bullet;
  def.user_data = 0;
  def.internal_value = kDefCookie;
  return def;
}

surge_status surge_body_create(surge_world_id world, const surge_body_def* def, surge_body_id* out) {
  return guard("surge_body_create", [&] {
    World& w = changeable(world);
    const surge_body_def& d = requireDef(def, "def", "surge_default_body_def");
    const long long type = rawEnum(d.type);
    if (type != SURGE_BODY_STATIC && type != SURGE_BODY_KINEMATIC && type != SURGE_BODY_DYNAMIC)
      refuse(SURGE_ERROR_INVALID_ARGUMENT, "def.type: " + std::to_string(type) + " is not a surge_body_type");
    requireFinite(d.position, "def.position");
    requireFinite(d.angle, "def.angle");
    requireFinite(d.linear_velocity, "def.linear_velocity");
    requireFinite(d.angular_velocity, "def.angular_velocity");
    requireNonNegative(d.linear_damping, "def.linear_damping");
    requireNonNegative(d.angular_damping, "def.angular_damping");
    requireFinite(d.gravity_scale, "def.gravity_scale");
    b2BodyDef b;
    b.type = static_cast<b2BodyType>(type);
    b.position = toBox2D(d.position);
    b.angle = d.angle;
    b.linearVelocity = toBox2D(d.linear_velocity);
    b.angularVelocity = d.angular_velocity;
    b.linearDamping = d.linear_damping;
    b.angularDamping = d.angular_damping;
    b.gravityScale = d.gravity_scale;
    b.allowSleep = d.allow_sleep;
    b.awake = d.awake;
    b.fixedRotation = d.fixed_rotation;
    b.bullet = d.bullet;
    w.bodies.reserveOne();
    b2Body* body = w.box2d().CreateBody(&b);
    w.bodies.add(body, d.user_data);
    if (out != nullptr) *out = w.idOf(body);
  });
}

surge_status surge_body_destroy(surge_world_id world, surge_body_id body) {
  return guard("surge_body_destroy", [&] {
    World& w = changeable(world);
    b2Body& b = w.body(body);
    std::size_t fixtureCount = 0;
    for (const b2Fixture* f = b.GetFixtureList(); f != nullptr; f = f->GetNext()) ++fixtureCount;
    w.fixtures.reserveRelease(fixtureCount);
    w.bodies.reserveRelease(1);
    // A scene's scripted motion refers to its body: it goes with it.
    auto& motions = w.scene.motions;
    motions.erase(
        std::remove_if(motions.begin(), motions.end(), [&](const scenes::BodyMotion& m) { return m.body == &b; }),
        motions.end());
    for (const b2Fixture* f = b.GetFixtureList(); f != nullptr; f = f->GetNext()) w.fixtures.release(f);
    w.bodies.release(&b);
    w.box2d().DestroyBody(&b);
  });
}

bool surge_body_is_valid(surge_world_id world, surge_body_id body) {
  const World* w = findWorld(world);
  return w != nullptr && w->activity.load() != Activity::kStepping && w->bodies.find(body.slot, body.generation);
}

surge_status surge_world_get_bodies(surge_world_id world, surge_body_id* out, uint32_t capacity, uint32_t* count) {
  return guard("surge_world_get_bodies", [&] {
    World& w = readable(world);
    listIds(
        w, w.box2d().GetBodyList(), [](b2Body* b) { return b->GetNext(); }, out, capacity, count, true);
  });
}

surge_status surge_body_get_type(surge_world_id world, surge_body_id body, surge_body_type* out) {
  return guard("surge_body_get_type",
               [&] { capi::out(out) = static_cast<surge_body_type>(readable(world).body(body).GetType()); });
}

surge_status surge_body_get_transform(surge_world_id world, surge_body_id body, surge_transform* out) {
  return guard("surge_body_get_transform", [&] {
    const b2Body& b = readable(world).body(body);
    capi::out(out) = {capi::toC(b.GetPosition()), b.GetAngle()};
  });
}

surge_status surge_body_set_transform(surge_world_id world, surge_body_id body, surge_transform transform) {
  return guard("surge_body_set_transform", [&] {
    b2Body& b = changeable(world).body(body);
    requireFinite(transform.position, "transform.position");
    requireFinite(transform.angle, "transform.angle");
    b.SetTransform(toBox2D(transform.position), transform.angle);
  });
}

surge_status surge_body_get_linear_velocity(surge_world_id world, surge_body_id body, surge_vec2* out) {
  return guard("surge_body_get_linear_velocity",
               [&] { capi::out(out) = capi::toC(readable(world).body(body).GetLinearVelocity()); });
}

surge_status surge_body_set_linear_velocity(surge_world_id world, surge_body_id body, surge_vec2 velocity) {
  return guard("surge_body_set_linear_velocity", [&] {
    b2Body& b = changeable(world).body(body);
    requireFinite(velocity, "velocity");
    b.SetLinearVelocity(toBox2D(velocity));
  });
}

surge_status surge_body_get_angular_velocity(surge_world_id world, surge_body_id body, float* out) {
  return guard("surge_body_get_angular_velocity",
               [&] { capi::out(out) = readable(world).body(body).GetAngularVelocity(); });
}

surge_status surge_body_set_angular_velocity(surge_world_id world, surge_body_id body, float velocity) {
  return guard("surge_body_set_angular_velocity", [&] {
    b2Body& b = changeable(world).body(body);
    requireFinite(velocity, "velocity");
    b.SetAngularVelocity(velocity);
  });
}

surge_status surge_body_get_world_center(surge_world_id world, surge_body_id body, surge_vec2* out) {
  return guard("surge_body_get_world_center",
               [&] { capi::out(out) = capi::toC(readable(world).body(body).GetWorldCenter()); });
}

surge_status surge_body_get_mass(surge_world_id world, surge_body_id body, float* out) {
  return guard("surge_body_get_mass", [&] { capi::out(out) = readable(world).body(body).GetMass(); });
}

surge_status surge_body_get_inertia(surge_world_id world, surge_body_id body, float* out) {
  return guard("surge_body_get_inertia", [&] {
    const b2Body& b = readable(world).body(body);
    // b2Body::GetInertia is about the body origin; this API's is about the centre of mass.
    const b2Vec2 c = b.GetLocalCenter();
    capi::out(out) = b.GetInertia() - b.GetMass() * b2Dot(c, c);
  });
}

surge_status surge_body_get_user_data(surge_world_id world, surge_body_id body, uintptr_t* out) {
  return guard("surge_body_get_user_data", [&] {
    World& w = readable(world);
    capi::out(out) = w.bodies.userData(&w.body(body));
  });
}

surge_status surge_body_is_awake(surge_world_id world, surge_body_id body, bool* out) {
  return guard("surge_body_is_awake", [&] { capi::out(out) = readable(world).body(body).IsAwake(); });
}

surge_status surge_body_set_awake(surge_world_id world, surge_body_id body, bool awake) {
  return guard("surge_body_set_awake", [&] { changeable(world).body(body).SetAwake(awake); });
}

surge_status surge_body_apply_force(surge_world_id world, surge_body_id body, surge_vec2 force, surge_vec2 point,
                                    bool wake) {
  return guard("surge_body_apply_force", [&] {
    b2Body& b = changeable(world).body(body);
    requireFinite(force, "force");
    requireFinite(point, "point");
    b.ApplyForce(toBox2D(force), toBox2D(point), wake);
  });
}

surge_status surge_body_apply_force_to_center(surge_world_id world, surge_body_id body, surge_vec2 force, bool wake) {
  return guard("surge_body_apply_force_to_center", [&] {
    b2Body& b = changeable(world).body(body);
    requireFinite(force, "force");
    b.ApplyForceToCenter(toBox2D(force), wake);
  });
}

surge_status surge_body_apply_torque(surge_world_id world, surge_body_id body, float torque, bool wake) {
  return guard("surge_body_apply_torque", [&] {
    b2Body& b = changeable(world).body(body);
    requireFinite(torque, "torque");
    b.ApplyTorque(torque, wake);
  });
}

surge_status surge_body_apply_linear_impulse(surge_world_id world, surge_body_id body, surge_vec2 impulse,
                                             surge_vec2 point, bool wake) {
  return guard("surge_body_apply_linear_impulse", [&] {
    b2Body& b = changeable(world).body(body);
    requireFinite(impulse, "impulse");
    requireFinite(point, "point");
    b.ApplyLinearImpulse(toBox2D(impulse), toBox2D(point), wake);
  });
}

surge_status surge_body_apply_linear_impulse_to_center(surge_world_id world, surge_body_id body, surge_vec2 impulse,
                                                       bool wake) {
  return guard("surge_body_apply_linear_impulse_to_center", [&] {
    b2Body& b = changeable(world).body(body);
    requireFinite(impulse, "impulse");
    b.ApplyLinearImpulseToCenter(toBox2D(impulse), wake);
  });
}

surge_status surge_body_apply_angular_impulse(surge_world_id world, surge_body_id body, float impulse, bool wake) {
  return guard("surge_body_apply_angular_impulse", [&] {
    b2Body& b = changeable(world).body(body);
    requireFinite(impulse, "impulse");
    b.ApplyAngularImpulse(impulse, wake);
  });
}

surge_status surge_body_get_fixtures(surge_world_id world, surge_body_id body, surge_fixture_id* out, uint32_t capacity,
                                     uint32_t* count) {
  return guard("surge_body_get_fixtures", [&] {
    World& w = readable(world);
    b2Body& b = w.body(body);
    listIds(
        w, b.GetFixtureList(), [](b2Fixture* f) { return f->GetNext(); }, out, capacity, count, false);
  });
}

surge_fixture_def surge_default_fixture_def(void) {
  const b2FixtureDef d;
  surge_fixture_def def{};
  def.density = d.density;
  def.friction = d.friction;
  def.restitution = d.restitution;
  def.restitution_threshold = d.restitutionThreshold;
  def.is_sensor = d.isSensor;
  def.filter = {d.filter.categoryBits, d.filter.maskBits, d.filter.groupIndex};
  def.user_data = 0;
  def.internal_value = kDefCookie;
  return def;
}

surge_status surge_fixture_create(surge_world_id world, surge_body_id body, const surge_fixture_def* def,
                                  const surge_shape* shape, surge_fixture_id* out) {
  return guard("surge_fixture_create", [&] {
    World& w = changeable(world);
    b2Body& b = w.body(body);
    const surge_fixture_def& d = requireDef(def, "def", "surge_default_fixture_def");
    requireNonNegative(d.density, "def.density");
    requireNonNegative(d.friction, "def.friction");
    requireNonNegative(d.restitution, "def.restitution");
    requireNonNegative(d.restitution_threshold, "def.restitution_threshold");
    const FixtureShape built(shape, "shape");
    requireMassResettable(b, &built.shape(), d.density, nullptr, "shape");
    b2FixtureDef f;
    f.shape = &built.shape();
    f.density = d.density;
    f.friction = d.friction;
    f.restitution = d.restitution;
    f.restitutionThreshold = d.restitution_threshold;
    f.isSensor = d.is_sensor;
    f.filter.categoryBits = d.filter.category_bits;
    f.filter.maskBits = d.filter.mask_bits;
    f.filter.groupIndex = d.filter.group_index;
    w.fixtures.reserveOne();
    b2Fixture* fixture = b.CreateFixture(&f);
    w.fixtures.add(fixture, d.user_data);
    if (out != nullptr) *out = w.idOf(fixture);
  });
}

surge_status surge_fixture_destroy(surge_world_id world, surge_fixture_id fixture) {
  return guard("surge_fixture_destroy", [&] {
    World& w = changeable(world);
    b2Fixture& f = w.fixture(fixture);
    b2Body& b = *f.GetBody();
    requireMassResettable(b, nullptr, 0.0f, &f, "fixture");
    w.fixtures.reserveRelease(1);
    w.fixtures.release(&f);
    b.DestroyFixture(&f);
  });
}

bool surge_fixture_is_valid(surge_world_id world, surge_fixture_id fixture) {
  const World* w = findWorld(world);
  return w != nullptr && w->activity.load() != Activity::kStepping &&
         w->fixtures.find(fixture.slot, fixture.generation);
}

surge_status surge_fixture_get_body(surge_world_id world, surge_fixture_id fixture, surge_body_id* out) {
  return guard("surge_fixture_get_body", [&] {
    World& w = readable(world);
    capi::out(out) = w.idOf(w.fixture(fixture).GetBody());
  });
}

surge_status surge_fixture_get_shape_type(surge_world_id world, surge_fixture_id fixture, surge_shape_type* out) {
  return guard("surge_fixture_get_shape_type",
               [&] { capi::out(out) = shapeTypeOf(readable(world).fixture(fixture).GetType()); });
}

surge_status surge_fixture_get_user_data(surge_world_id world, surge_fixture_id fixture, uintptr_t* out) {
  return guard("surge_fixture_get_user_data", [&] {
    World& w = readable(world);
    capi::out(out) = w.fixtures.userData(&w.fixture(fixture));
  });
}

surge_status surge_fixture_get_filter(surge_world_id world, surge_fixture_id fixture, surge_filter* out) {
  return guard("surge_fixture_get_filter", [&] {
    const b2Filter& f = readable(world).fixture(fixture).GetFilterData();
    capi::out(out) = {f.categoryBits, f.maskBits, f.groupIndex};
  });
}

surge_status surge_fixture_set_filter(surge_world_id world, surge_fixture_id fixture, surge_filter filter) {
  return guard("surge_fixture_set_filter", [&] {
    b2Filter f;
    f.categoryBits = filter.category_bits;
    f.maskBits = filter.mask_bits;
    f.groupIndex = filter.group_index;
    changeable(world).fixture(fixture).SetFilterData(f);
  });
}

}  // extern "C"

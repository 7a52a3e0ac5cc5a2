// Every kind of misuse of the C API: the right status, a message naming the argument, and a
// world left exactly as it was. (A missing check shows up as a wrong status, or as Box2D's
// own assert aborting the test program.)
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "capi_world.h"
#include "surge/surge.h"

namespace surge::capi_test {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

void expectRefused(const TestWorld& tw, const std::function<surge_status()>& call, surge_status status,
                   const std::string& text) {
  const Snapshot before = tw.snapshot();
  const surge_status got = call();
  const std::string message = surge_last_error();
  EXPECT_EQ(got, status) << surge_status_name(got) << ": " << message;
  EXPECT_NE(message.find(text), std::string::npos) << "message: " << message << "\nexpected to contain: " << text;
  EXPECT_TRUE(tw.snapshot() == before) << "the refused call changed the world";
}

#define EXPECT_REFUSED(call, status, text)         \
  do {                                             \
    SCOPED_TRACE(#call);                           \
    expectRefused(                                 \
        tw, [&] { return (call); }, status, text); \
  } while (false)

// The shape refers to `vertices`, which must outlive it.
surge_shape polygon(const std::vector<surge_vec2>& vertices) {
  surge_shape s{};
  s.type = SURGE_SHAPE_POLYGON;
  s.vertices = vertices.data();
  s.vertex_count = static_cast<uint32_t>(vertices.size());
  return s;
}

surge_shape circle(float radius, surge_vec2 center = {0.0f, 0.0f}) {
  surge_shape s{};
  s.type = SURGE_SHAPE_CIRCLE;
  s.radius = radius;
  s.center = center;
  return s;
}

surge_shape box(float halfWidth, float halfHeight) {
  surge_shape s{};
  s.type = SURGE_SHAPE_BOX;
  s.half_width = halfWidth;
  s.half_height = halfHeight;
  return s;
}

TEST(CApiErrors, NullPointers) {
  TestWorld tw;
  const surge_world_def worldDef = surge_default_world_def();
  surge_world_id newWorld{};
  EXPECT_REFUSED(surge_world_create(nullptr, &newWorld), SURGE_ERROR_INVALID_ARGUMENT, "def: must not be NULL");
  EXPECT_REFUSED(surge_world_create(&worldDef, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "out: must not be NULL");
  EXPECT_REFUSED(surge_particle_create(tw.world, nullptr, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def: must not");
  EXPECT_REFUSED(surge_particles_create(tw.world, nullptr, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def: must not");
  surge_particle_batch_def batch = surge_default_particle_batch_def();
  batch.count = 3;
  EXPECT_REFUSED(surge_particles_create(tw.world, &batch, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def.positions");
  EXPECT_REFUSED(surge_group_create(tw.world, nullptr, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def: must not");
  surge_group_def group = surge_default_group_def();
  group.position_count = 4;
  EXPECT_REFUSED(surge_group_create(tw.world, &group, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def.positions");
  EXPECT_REFUSED(surge_body_create(tw.world, nullptr, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def: must not");
  const surge_fixture_def fixtureDef = surge_default_fixture_def();
  const surge_shape square = box(0.1f, 0.1f);
  EXPECT_REFUSED(surge_fixture_create(tw.world, tw.box, nullptr, &square, nullptr), SURGE_ERROR_INVALID_ARGUMENT,
                 "def: must not");
  EXPECT_REFUSED(surge_fixture_create(tw.world, tw.box, &fixtureDef, nullptr, nullptr), SURGE_ERROR_INVALID_ARGUMENT,
                 "shape: must not");
  surge_shape noVertices = polygon({});
  noVertices.vertex_count = 3;
  EXPECT_REFUSED(surge_fixture_create(tw.world, tw.box, &fixtureDef, &noVertices, nullptr),
                 SURGE_ERROR_INVALID_ARGUMENT, "shape.vertices: NULL");
  EXPECT_REFUSED(surge_particles_destroy_in_shape(tw.world, nullptr, {}, nullptr), SURGE_ERROR_INVALID_ARGUMENT,
                 "shape: must not");
  EXPECT_REFUSED(surge_particle_get_position(tw.world, tw.particle, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "out");
  EXPECT_REFUSED(surge_body_get_transform(tw.world, tw.box, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "out");
  EXPECT_REFUSED(surge_world_get_state_hash(tw.world, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "out");
  EXPECT_REFUSED(surge_world_get_profile(tw.world, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "out");
  EXPECT_REFUSED(surge_group_get_info(tw.world, tw.water, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "out");
  EXPECT_REFUSED(surge_group_get_particles(tw.world, tw.water, nullptr, 0, nullptr), SURGE_ERROR_INVALID_ARGUMENT,
                 "count");
  uint32_t count = 0;
  EXPECT_REFUSED(surge_group_get_particles(tw.world, tw.water, nullptr, 5, &count), SURGE_ERROR_INVALID_ARGUMENT,
                 "out");
  surge_stage_figures figures;
  EXPECT_REFUSED(surge_world_get_stage_figures_by_name(tw.world, nullptr, &figures), SURGE_ERROR_INVALID_ARGUMENT,
                 "name");
  EXPECT_REFUSED(surge_world_query_particles(tw.world, {{0, 0}, {1, 1}}, nullptr, nullptr),
                 SURGE_ERROR_INVALID_ARGUMENT, "fn");
  EXPECT_REFUSED(surge_world_ray_cast(tw.world, {0, 0}, {1, 1}, nullptr, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "fn");
  EXPECT_REFUSED(surge_world_get_contact_events(tw.world, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "out");
  EXPECT_REFUSED(surge_particles_get_flags(tw.world, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "out");
  EXPECT_REFUSED(surge_recommended_particle_iterations({0, -10}, 0.1f, 0.01f, nullptr), SURGE_ERROR_INVALID_ARGUMENT,
                 "out");
  const surge_scene_def sceneDef = surge_default_scene_def();
  EXPECT_REFUSED(surge_scene_load(nullptr, &sceneDef, &newWorld), SURGE_ERROR_INVALID_ARGUMENT, "path");
  EXPECT_REFUSED(surge_scene_parse("{}", 2, nullptr, &sceneDef, &newWorld), SURGE_ERROR_INVALID_ARGUMENT,
                 "source_name");
}

TEST(CApiErrors, StaleAndNullHandles) {
  TestWorld tw;
  // A particle removed now (destroy in a shape), a destroyed group, body and fixture.
  surge_particle_def def = surge_default_particle_def();
  def.position = {5.0f, 5.0f};
  surge_particle_id gone{};
  SURGE_OK_OR_FAIL(surge_particle_create(tw.world, &def, &gone));
  const surge_shape around = circle(0.1f);
  SURGE_OK_OR_FAIL(surge_particles_destroy_in_shape(tw.world, &around, {{5.0f, 5.0f}, 0.0f}, nullptr));
  EXPECT_FALSE(surge_particle_is_valid(tw.world, gone));
  surge_vec2 v;
  EXPECT_REFUSED(surge_particle_get_position(tw.world, gone, &v), SURGE_ERROR_INVALID_HANDLE,
                 "particle: null or stale");
  EXPECT_REFUSED(surge_particle_set_velocity(tw.world, gone, {1, 0}), SURGE_ERROR_INVALID_HANDLE, "particle");
  EXPECT_REFUSED(surge_particle_destroy(tw.world, gone), SURGE_ERROR_INVALID_HANDLE, "particle");
  EXPECT_REFUSED(surge_particle_get_position(tw.world, surge_particle_id{}, &v), SURGE_ERROR_INVALID_HANDLE,
                 "particle");

  surge_group_def g = surge_default_group_def();
  const surge_shape blob = circle(0.1f);
  g.shape = &blob;
  g.position = {3.0f, 3.0f};
  surge_group_id group{};
  SURGE_OK_OR_FAIL(surge_group_create(tw.world, &g, &group));
  SURGE_OK_OR_FAIL(surge_group_destroy(tw.world, group));
  surge_group_info info;
  EXPECT_REFUSED(surge_group_get_info(tw.world, group, &info), SURGE_ERROR_INVALID_HANDLE, "group: null or stale");
  EXPECT_REFUSED(surge_group_destroy(tw.world, group), SURGE_ERROR_INVALID_HANDLE, "group");
  surge_particle_def member = surge_default_particle_def();
  member.group = group;
  EXPECT_REFUSED(surge_particle_create(tw.world, &member, nullptr), SURGE_ERROR_INVALID_HANDLE, "def.group");

  const surge_body_def bd = surge_default_body_def();
  surge_body_id body{};
  SURGE_OK_OR_FAIL(surge_body_create(tw.world, &bd, &body));
  const surge_fixture_def fd = surge_default_fixture_def();
  const surge_shape small = box(0.1f, 0.1f);
  surge_fixture_id fixture{};
  SURGE_OK_OR_FAIL(surge_fixture_create(tw.world, body, &fd, &small, &fixture));
  SURGE_OK_OR_FAIL(surge_body_destroy(tw.world, body));
  EXPECT_FALSE(surge_body_is_valid(tw.world, body));
  EXPECT_FALSE(surge_fixture_is_valid(tw.world, fixture));  // Went with its body.
  surge_transform xf;
  EXPECT_REFUSED(surge_body_get_transform(tw.world, body, &xf), SURGE_ERROR_INVALID_HANDLE, "body: null or stale");
  EXPECT_REFUSED(surge_body_destroy(tw.world, body), SURGE_ERROR_INVALID_HANDLE, "body");
  EXPECT_REFUSED(surge_body_apply_force_to_center(tw.world, body, {1, 0}, true), SURGE_ERROR_INVALID_HANDLE, "body");
  EXPECT_REFUSED(surge_fixture_create(tw.world, body, &fd, &small, nullptr), SURGE_ERROR_INVALID_HANDLE, "body");
  surge_body_id owner;
  EXPECT_REFUSED(surge_fixture_get_body(tw.world, fixture, &owner), SURGE_ERROR_INVALID_HANDLE, "fixture: null or");
  EXPECT_REFUSED(surge_fixture_destroy(tw.world, fixture), SURGE_ERROR_INVALID_HANDLE, "fixture");
  EXPECT_REFUSED(surge_body_get_transform(tw.world, surge_body_id{}, &xf), SURGE_ERROR_INVALID_HANDLE, "body");
  // A forged generation and a slot beyond the table are stale too.
  EXPECT_REFUSED(surge_body_get_transform(tw.world, {tw.box.slot, tw.box.generation + 1}, &xf),
                 SURGE_ERROR_INVALID_HANDLE, "body");
  EXPECT_REFUSED(surge_body_get_transform(tw.world, {1000, 1}, &xf), SURGE_ERROR_INVALID_HANDLE, "body");
  EXPECT_REFUSED(surge_world_step(surge_world_id{}, 0.01f), SURGE_ERROR_INVALID_HANDLE, "world: null or stale");
  EXPECT_REFUSED(surge_world_step({tw.world.slot, tw.world.generation + 1}, 0.01f), SURGE_ERROR_INVALID_HANDLE,
                 "world");
}

TEST(CApiErrors, DestroyedWorld) {
  surge_world_def def = surge_default_world_def();
  surge_world_id world{};
  SURGE_OK_OR_FAIL(surge_world_create(&def, &world));
  const surge_body_def bd = surge_default_body_def();
  surge_body_id body{};
  SURGE_OK_OR_FAIL(surge_body_create(world, &bd, &body));
  SURGE_OK_OR_FAIL(surge_world_destroy(world));
  EXPECT_FALSE(surge_world_is_valid(world));
  EXPECT_FALSE(surge_body_is_valid(world, body));
  uint64_t hash = 0;
  EXPECT_EQ(surge_world_get_state_hash(world, &hash), SURGE_ERROR_INVALID_HANDLE);
  EXPECT_NE(std::string(surge_last_error()).find("world: null or stale"), std::string::npos) << surge_last_error();
  EXPECT_EQ(surge_world_step(world, 0.01f), SURGE_ERROR_INVALID_HANDLE);
  EXPECT_EQ(surge_body_set_linear_velocity(world, body, {1, 0}), SURGE_ERROR_INVALID_HANDLE);
  EXPECT_EQ(surge_world_destroy(world), SURGE_ERROR_INVALID_HANDLE);
  // A new world may reuse the slot; the old handle stays stale.
  surge_world_id next{};
  SURGE_OK_OR_FAIL(surge_world_create(&def, &next));
  EXPECT_FALSE(surge_world_is_valid(world));
  EXPECT_EQ(surge_world_get_state_hash(world, &hash), SURGE_ERROR_INVALID_HANDLE);
  SURGE_EXPECT_OK(surge_world_destroy(next));
}

TEST(CApiErrors, DefsNotMadeByTheDefaultFunctions) {
  TestWorld tw;
  const std::string cookie = "was not made by ";
  surge_world_def worldDef{};
  surge_world_id newWorld{};
  EXPECT_REFUSED(surge_world_create(&worldDef, &newWorld), SURGE_ERROR_INVALID_ARGUMENT,
                 "def: " + cookie + "surge_default_world_def()");
  surge_particle_def particleDef{};
  EXPECT_REFUSED(surge_particle_create(tw.world, &particleDef, nullptr), SURGE_ERROR_INVALID_ARGUMENT,
                 "def: " + cookie + "surge_default_particle_def()");
  surge_particle_batch_def batchDef{};
  EXPECT_REFUSED(surge_particles_create(tw.world, &batchDef, nullptr), SURGE_ERROR_INVALID_ARGUMENT,
                 cookie + "surge_default_particle_batch_def()");
  surge_group_def groupDef{};
  EXPECT_REFUSED(surge_group_create(tw.world, &groupDef, nullptr), SURGE_ERROR_INVALID_ARGUMENT,
                 cookie + "surge_default_group_def()");
  surge_body_def bodyDef{};
  EXPECT_REFUSED(surge_body_create(tw.world, &bodyDef, nullptr), SURGE_ERROR_INVALID_ARGUMENT,
                 cookie + "surge_default_body_def()");
  surge_fixture_def fixtureDef{};
  const surge_shape square = box(0.1f, 0.1f);
  EXPECT_REFUSED(surge_fixture_create(tw.world, tw.box, &fixtureDef, &square, nullptr), SURGE_ERROR_INVALID_ARGUMENT,
                 cookie + "surge_default_fixture_def()");
  surge_scene_def sceneDef{};
  EXPECT_REFUSED(surge_scene_load("x.json", &sceneDef, &newWorld), SURGE_ERROR_INVALID_ARGUMENT,
                 cookie + "surge_default_scene_def()");
  // A copy of a default def is a default def.
  const surge_body_def made = surge_default_body_def();
  surge_body_def copy = made;
  surge_body_id body{};
  EXPECT_EQ(surge_body_create(tw.world, &copy, &body), SURGE_OK) << surge_last_error();
}

TEST(CApiErrors, NonFiniteAndOutOfRangeNumbers) {
  TestWorld tw;
  surge_world_id newWorld{};
  {
    surge_world_def def = surge_default_world_def();
    def.gravity.y = kNaN;
    EXPECT_REFUSED(surge_world_create(&def, &newWorld), SURGE_ERROR_INVALID_ARGUMENT, "def.gravity");
    def = surge_default_world_def();
    def.particle_system.radius = kInf;
    EXPECT_REFUSED(surge_world_create(&def, &newWorld), SURGE_ERROR_INVALID_ARGUMENT, "def.particle_system.radius");
    def = surge_default_world_def();
    def.particle_system.surface_tension_pressure_strength = -1.0f;
    EXPECT_REFUSED(surge_world_create(&def, &newWorld), SURGE_ERROR_INVALID_ARGUMENT,
                   "def.particle_system.surface_tension_pressure_strength");
    def = surge_default_world_def();
    def.thread_count = 0;
    EXPECT_REFUSED(surge_world_create(&def, &newWorld), SURGE_ERROR_INVALID_ARGUMENT, "def.thread_count");
    def = surge_default_world_def();
    def.velocity_iterations = 0;
    EXPECT_REFUSED(surge_world_create(&def, &newWorld), SURGE_ERROR_INVALID_ARGUMENT, "def.velocity_iterations");
    def = surge_default_world_def();
    def.particle_iterations = -1;
    EXPECT_REFUSED(surge_world_create(&def, &newWorld), SURGE_ERROR_INVALID_ARGUMENT, "def.particle_iterations");
  }
  {
    surge_particle_def def = surge_default_particle_def();
    def.position.x = kInf;
    EXPECT_REFUSED(surge_particle_create(tw.world, &def, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def.position");
    def = surge_default_particle_def();
    def.velocity.y = kNaN;
    EXPECT_REFUSED(surge_particle_create(tw.world, &def, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def.velocity");
    def = surge_default_particle_def();
    def.lifetime = -1.0f;
    EXPECT_REFUSED(surge_particle_create(tw.world, &def, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def.lifetime");
    def = surge_default_particle_def();
    def.flags = 1u;  // Bit 0 is no flag.
    EXPECT_REFUSED(surge_particle_create(tw.world, &def, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def.flags");
  }
  {
    const std::vector<surge_vec2> positions = {{0, 1}, {0, 2}, {kNaN, 3}};
    surge_particle_batch_def def = surge_default_particle_batch_def();
    def.positions = positions.data();
    def.count = 3;
    EXPECT_REFUSED(surge_particles_create(tw.world, &def, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def.positions[2]");
  }
  {
    surge_group_def def = surge_default_group_def();
    const surge_shape blob = circle(0.1f);
    def.shape = &blob;
    def.angle = kNaN;
    EXPECT_REFUSED(surge_group_create(tw.world, &def, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def.angle");
    def.angle = 0.0f;
    def.strength = -1.0f;
    EXPECT_REFUSED(surge_group_create(tw.world, &def, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def.strength");
    def.strength = 1.0f;
    def.group_flags = 1u << 7;
    EXPECT_REFUSED(surge_group_create(tw.world, &def, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def.group_flags");
  }
  {
    surge_body_def def = surge_default_body_def();
    def.position.y = kNaN;
    EXPECT_REFUSED(surge_body_create(tw.world, &def, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def.position");
    def = surge_default_body_def();
    def.linear_damping = -0.5f;
    EXPECT_REFUSED(surge_body_create(tw.world, &def, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def.linear_damping");
    def = surge_default_body_def();
    def.angular_velocity = kInf;
    EXPECT_REFUSED(surge_body_create(tw.world, &def, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def.angular_velocity");
    def = surge_default_body_def();
    const int seven = 7;  // Any int, as C allows; stored bytewise (a C++ enum cast would be out of range).
    static_assert(sizeof def.type == sizeof seven);
    std::memcpy(&def.type, &seven, sizeof seven);
    EXPECT_REFUSED(surge_body_create(tw.world, &def, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "def.type");
  }
  {
    surge_fixture_def def = surge_default_fixture_def();
    const surge_shape square = box(0.1f, 0.1f);
    def.density = kNaN;
    EXPECT_REFUSED(surge_fixture_create(tw.world, tw.box, &def, &square, nullptr), SURGE_ERROR_INVALID_ARGUMENT,
                   "def.density");
    def = surge_default_fixture_def();
    def.friction = -1.0f;
    EXPECT_REFUSED(surge_fixture_create(tw.world, tw.box, &def, &square, nullptr), SURGE_ERROR_INVALID_ARGUMENT,
                   "def.friction");
  }
  EXPECT_REFUSED(surge_world_step(tw.world, kNaN), SURGE_ERROR_INVALID_ARGUMENT, "time_step");
  EXPECT_REFUSED(surge_world_step(tw.world, -0.01f), SURGE_ERROR_INVALID_ARGUMENT, "time_step");
  EXPECT_REFUSED(surge_world_set_gravity(tw.world, {0, kInf}), SURGE_ERROR_INVALID_ARGUMENT, "gravity");
  EXPECT_REFUSED(surge_world_set_iterations(tw.world, 0, 3, 0), SURGE_ERROR_INVALID_ARGUMENT, "velocity_iterations");
  EXPECT_REFUSED(surge_world_set_iterations(tw.world, 8, 3, 2000), SURGE_ERROR_INVALID_ARGUMENT, "particle_iterations");
  EXPECT_REFUSED(surge_world_set_thread_count(tw.world, 0), SURGE_ERROR_INVALID_ARGUMENT, "thread_count");
  EXPECT_REFUSED(surge_world_set_particle_radius(tw.world, 0.0f), SURGE_ERROR_INVALID_ARGUMENT, "radius");
  EXPECT_REFUSED(surge_world_set_particle_radius(tw.world, kNaN), SURGE_ERROR_INVALID_ARGUMENT, "radius");
  EXPECT_REFUSED(surge_world_set_particle_damping(tw.world, -1.0f), SURGE_ERROR_INVALID_ARGUMENT, "damping_strength");
  EXPECT_REFUSED(surge_world_set_particle_gravity_scale(tw.world, kNaN), SURGE_ERROR_INVALID_ARGUMENT, "gravity_scale");
  EXPECT_REFUSED(surge_particle_set_position(tw.world, tw.particle, {kNaN, 0}), SURGE_ERROR_INVALID_ARGUMENT,
                 "position");
  EXPECT_REFUSED(surge_particle_set_velocity(tw.world, tw.particle, {0, kInf}), SURGE_ERROR_INVALID_ARGUMENT,
                 "velocity");
  EXPECT_REFUSED(surge_particle_set_flags(tw.world, tw.particle, 1u << 30), SURGE_ERROR_INVALID_ARGUMENT, "flags");
  EXPECT_REFUSED(surge_body_set_transform(tw.world, tw.box, {{kNaN, 0}, 0}), SURGE_ERROR_INVALID_ARGUMENT,
                 "transform.position");
  EXPECT_REFUSED(surge_body_set_transform(tw.world, tw.box, {{0, 0}, kInf}), SURGE_ERROR_INVALID_ARGUMENT,
                 "transform.angle");
  EXPECT_REFUSED(surge_body_set_linear_velocity(tw.world, tw.box, {kNaN, 0}), SURGE_ERROR_INVALID_ARGUMENT, "velocity");
  EXPECT_REFUSED(surge_body_set_angular_velocity(tw.world, tw.box, kInf), SURGE_ERROR_INVALID_ARGUMENT, "velocity");
  EXPECT_REFUSED(surge_body_apply_force(tw.world, tw.box, {kNaN, 0}, {0, 0}, true), SURGE_ERROR_INVALID_ARGUMENT,
                 "force");
  EXPECT_REFUSED(surge_body_apply_force(tw.world, tw.box, {1, 0}, {0, kInf}, true), SURGE_ERROR_INVALID_ARGUMENT,
                 "point");
  EXPECT_REFUSED(surge_body_apply_torque(tw.world, tw.box, kNaN, true), SURGE_ERROR_INVALID_ARGUMENT, "torque");
  EXPECT_REFUSED(surge_body_apply_linear_impulse_to_center(tw.world, tw.box, {kInf, 0}, true),
                 SURGE_ERROR_INVALID_ARGUMENT, "impulse");
  EXPECT_REFUSED(surge_body_apply_angular_impulse(tw.world, tw.box, kNaN, true), SURGE_ERROR_INVALID_ARGUMENT,
                 "impulse");
  const surge_shape around = circle(0.5f);
  EXPECT_REFUSED(surge_particles_destroy_in_shape(tw.world, &around, {{kNaN, 0}, 0}, nullptr),
                 SURGE_ERROR_INVALID_ARGUMENT, "transform.position");
  auto ignore = [](void*, surge_particle_id, uint32_t) { return true; };
  EXPECT_REFUSED(surge_world_query_particles(tw.world, {{kNaN, 0}, {1, 1}}, ignore, nullptr),
                 SURGE_ERROR_INVALID_ARGUMENT, "aabb.lower");
  EXPECT_REFUSED(surge_world_query_particles(tw.world, {{1, 1}, {0, 0}}, ignore, nullptr), SURGE_ERROR_INVALID_ARGUMENT,
                 "aabb: lower");
  auto hit = [](void*, surge_fixture_id, surge_vec2, surge_vec2, float) { return 1.0f; };
  EXPECT_REFUSED(surge_world_ray_cast(tw.world, {kNaN, 0}, {1, 1}, hit, nullptr), SURGE_ERROR_INVALID_ARGUMENT, "p1");
  // A zero-length ray: b2DynamicTree::RayCast asserts on it.
  EXPECT_REFUSED(surge_world_ray_cast(tw.world, {1, 1}, {1, 1}, hit, nullptr), SURGE_ERROR_INVALID_ARGUMENT,
                 "p2: must differ");
  int32_t iterations = 0;
  EXPECT_REFUSED(surge_recommended_particle_iterations({0, -10}, 0.0f, 0.01f, &iterations),
                 SURGE_ERROR_INVALID_ARGUMENT, "radius");
  surge_stage_figures figures;
  EXPECT_REFUSED(surge_world_get_stage_figures(tw.world, surge_stage_count(), &figures), SURGE_ERROR_INVALID_ARGUMENT,
                 "stage_index");
  EXPECT_REFUSED(surge_world_get_stage_figures_by_name(tw.world, "noSuchStage", &figures), SURGE_ERROR_INVALID_ARGUMENT,
                 "name: no stage is named 'noSuchStage'");
  surge_particle_id at{};
  EXPECT_REFUSED(surge_particle_at_index(tw.world, 100000, &at), SURGE_ERROR_INVALID_ARGUMENT, "index");
}

// Shapes Box2D would assert on (the Debian libbox2d keeps its asserts: without the checks
// these calls abort the test program) and shapes Surge refuses for particle groups.
TEST(CApiErrors, DegenerateShapes) {
  TestWorld tw;
  const surge_fixture_def def = surge_default_fixture_def();
  auto fixture = [&](const surge_shape& shape) {
    return surge_fixture_create(tw.world, tw.floor, &def, &shape, nullptr);
  };
  std::vector<surge_vec2> nonagon;
  for (int k = 0; k < 9; ++k) nonagon.push_back({std::cos(0.698f * k), std::sin(0.698f * k)});
  EXPECT_REFUSED(fixture(polygon(nonagon)), SURGE_ERROR_INVALID_SHAPE,
                 "shape.vertex_count: a fixture polygon has at most 8");
  EXPECT_REFUSED(fixture(polygon({{0, 0}, {1, 0}})), SURGE_ERROR_INVALID_SHAPE, "shape.vertex_count");
  EXPECT_REFUSED(fixture(polygon({{0, 0}, {1, 0}, {1, 0}, {0, 1}})), SURGE_ERROR_INVALID_SHAPE, "shape");
  EXPECT_REFUSED(fixture(polygon({{0, 0}, {1, 0}, {2, 0}})), SURGE_ERROR_INVALID_SHAPE, "shape");  // Collinear.
  EXPECT_REFUSED(fixture(polygon({{0, 0}, {2, 0}, {1, 0.3f}, {1, 2}})), SURGE_ERROR_INVALID_SHAPE, "shape");  // Dart.
  EXPECT_REFUSED(fixture(polygon({{0, 0}, {0.003f, 0}, {0, 0.003f}})), SURGE_ERROR_INVALID_SHAPE, "shape");
  EXPECT_REFUSED(fixture(polygon({{0, 0}, {1, 0}, {0.5f, kNaN}})), SURGE_ERROR_INVALID_SHAPE, "shape.vertices[2]");
  EXPECT_REFUSED(fixture(polygon({{1e4f, 1e4f}, {1e4f + 0.1f, 1e4f}, {1e4f + 0.1f, 1e4f + 0.1f}, {1e4f, 1e4f + 0.1f}})),
                 SURGE_ERROR_INVALID_SHAPE, "too far from the body origin");
  EXPECT_REFUSED(fixture(box(0.001f, 1.0f)), SURGE_ERROR_INVALID_SHAPE, "shape.half_width");
  EXPECT_REFUSED(fixture(box(1.0f, kNaN)), SURGE_ERROR_INVALID_SHAPE, "shape.half_height");
  EXPECT_REFUSED(fixture(circle(0.0f)), SURGE_ERROR_INVALID_SHAPE, "shape.radius");
  EXPECT_REFUSED(fixture(circle(1.0f, {kInf, 0})), SURGE_ERROR_INVALID_SHAPE, "shape.center");
  const std::vector<surge_vec2> points = {{0, 0}, {0, 0}, {1, 0}};
  surge_shape edge{};
  edge.type = SURGE_SHAPE_EDGE;
  edge.vertices = points.data();
  edge.vertex_count = 3;
  EXPECT_REFUSED(fixture(edge), SURGE_ERROR_INVALID_SHAPE, "shape.vertex_count: an edge has exactly 2");
  edge.vertex_count = 2;
  EXPECT_REFUSED(fixture(edge), SURGE_ERROR_INVALID_SHAPE, "shape.vertices[1]: is not more than b2_linearSlop");
  surge_shape chain{};
  chain.type = SURGE_SHAPE_CHAIN;
  chain.vertices = points.data();
  chain.vertex_count = 3;
  EXPECT_REFUSED(fixture(chain), SURGE_ERROR_INVALID_SHAPE, "shape.vertices[1]");
  chain.vertex_count = 1;
  EXPECT_REFUSED(fixture(chain), SURGE_ERROR_INVALID_SHAPE, "shape.vertex_count");
  const std::vector<surge_vec2> closing = {{0, 0}, {1, 0}, {1, 1}, {0.001f, 0.001f}};
  chain.vertices = closing.data();
  chain.vertex_count = 4;
  chain.loop = true;
  EXPECT_REFUSED(fixture(chain), SURGE_ERROR_INVALID_SHAPE, "closing the loop");
  surge_shape untyped{};
  EXPECT_REFUSED(fixture(untyped), SURGE_ERROR_INVALID_ARGUMENT, "shape.type: 0 is not a surge_shape_type");
  // A dynamic body whose inertia about its centre of mass rounds away (b2Body::ResetMassData
  // asserts it is positive): a small disc far from the body origin.
  surge_body_def spinnerDef = surge_default_body_def();
  spinnerDef.type = SURGE_BODY_DYNAMIC;
  surge_body_id spinner{};
  SURGE_OK_OR_FAIL(surge_body_create(tw.world, &spinnerDef, &spinner));
  surge_fixture_def dense = def;
  dense.density = 1.0f;
  const surge_shape farDisc = circle(0.01f, {1e4f, 0.0f});
  EXPECT_REFUSED(surge_fixture_create(tw.world, spinner, &dense, &farDisc, nullptr), SURGE_ERROR_INVALID_SHAPE,
                 "rotational inertia");

  // Particle groups.
  surge_group_def group = surge_default_group_def();
  const std::vector<surge_vec2> collinear = {{0, 0}, {1, 0}, {2, 0}};
  const surge_shape flat = polygon(collinear);
  group.shape = &flat;
  EXPECT_REFUSED(surge_group_create(tw.world, &group, nullptr), SURGE_ERROR_INVALID_SHAPE, "def.shape");
  const surge_shape negative = circle(-1.0f);
  group.shape = &negative;
  EXPECT_REFUSED(surge_group_create(tw.world, &group, nullptr), SURGE_ERROR_INVALID_SHAPE, "def.shape");
  surge_shape shortLoop{};
  shortLoop.type = SURGE_SHAPE_CHAIN;
  shortLoop.vertices = points.data() + 1;
  shortLoop.vertex_count = 2;
  shortLoop.loop = true;
  group.shape = &shortLoop;
  EXPECT_REFUSED(surge_group_create(tw.world, &group, nullptr), SURGE_ERROR_INVALID_SHAPE,
                 "def.shape.vertex_count: a loop chain needs at least 3");
  EXPECT_REFUSED(surge_particles_destroy_in_shape(tw.world, &flat, {}, nullptr), SURGE_ERROR_INVALID_SHAPE, "shape");
}

TEST(CApiErrors, CapacityExhausted) {
  TestWorld tw;  // max_count 400, about 65 used.
  surge_group_def group = surge_default_group_def();
  const surge_shape big = box(1.0f, 1.0f);
  group.shape = &big;
  EXPECT_REFUSED(surge_group_create(tw.world, &group, nullptr), SURGE_ERROR_CAPACITY_EXCEEDED, "capacity exceeded");
  std::vector<surge_vec2> positions(400, {0.0f, 2.0f});
  surge_particle_batch_def batch = surge_default_particle_batch_def();
  batch.positions = positions.data();
  batch.count = 400;
  EXPECT_REFUSED(surge_particles_create(tw.world, &batch, nullptr), SURGE_ERROR_CAPACITY_EXCEEDED, "capacity exceeded");
  // Filling up to the limit works, and one more does not.
  uint32_t count = 0;
  SURGE_OK_OR_FAIL(surge_world_get_particle_count(tw.world, &count));
  batch.count = 400 - count;
  SURGE_OK_OR_FAIL(surge_particles_create(tw.world, &batch, nullptr));
  const surge_particle_def one = surge_default_particle_def();
  EXPECT_REFUSED(surge_particle_create(tw.world, &one, nullptr), SURGE_ERROR_CAPACITY_EXCEEDED, "capacity exceeded");
}

// The changing calls a callback tries; each must be refused while the world is busy.
std::vector<std::pair<const char*, surge_status>> tryChanges(const TestWorld& tw) {
  std::vector<std::pair<const char*, surge_status>> results;
  const surge_particle_def particle = surge_default_particle_def();
  const surge_body_def body = surge_default_body_def();
  const surge_fixture_def fixture = surge_default_fixture_def();
  const surge_shape square = box(0.1f, 0.1f);
  results.emplace_back("particle_create", surge_particle_create(tw.world, &particle, nullptr));
  results.emplace_back("particle_destroy", surge_particle_destroy(tw.world, tw.particle));
  results.emplace_back("particle_set_position", surge_particle_set_position(tw.world, tw.particle, {0, 3}));
  results.emplace_back("particles_destroy_in_shape",
                       surge_particles_destroy_in_shape(tw.world, &square, {{0.5f, 0.5f}, 0}, nullptr));
  results.emplace_back("group_destroy", surge_group_destroy(tw.world, tw.water));
  results.emplace_back("body_create", surge_body_create(tw.world, &body, nullptr));
  results.emplace_back("body_destroy", surge_body_destroy(tw.world, tw.box));
  results.emplace_back("body_set_transform", surge_body_set_transform(tw.world, tw.box, {{0, 5}, 0}));
  results.emplace_back("body_apply_force", surge_body_apply_force_to_center(tw.world, tw.box, {0, 100}, true));
  results.emplace_back("fixture_create", surge_fixture_create(tw.world, tw.box, &fixture, &square, nullptr));
  results.emplace_back("fixture_destroy", surge_fixture_destroy(tw.world, tw.boxFixture));
  results.emplace_back("world_set_gravity", surge_world_set_gravity(tw.world, {0, 10}));
  results.emplace_back("world_step", surge_world_step(tw.world, 0.01f));
  results.emplace_back("world_destroy", surge_world_destroy(tw.world));
  return results;
}

struct CallbackRecord {
  const TestWorld* tw = nullptr;
  int calls = 0;
  std::vector<std::pair<const char*, surge_status>> refusals;
  std::string message;
  surge_status readStatus = SURGE_ERROR_INTERNAL;
  surge_status nestedQueryStatus = SURGE_ERROR_INTERNAL;
};

void expectRefusedInCallback(const CallbackRecord& record, const char* phrase) {
  EXPECT_GT(record.calls, 0);
  EXPECT_EQ(record.refusals.size(), 14u);
  for (const auto& [name, status] : record.refusals)
    EXPECT_EQ(status, SURGE_ERROR_INVALID_STATE) << name << ": " << surge_status_name(status);
  EXPECT_NE(record.message.find(phrase), std::string::npos) << record.message;
}

TEST(CApiErrors, ChangesFromInsideQueryCallbacksAreRefused) {
  TestWorld tw;
  const Snapshot before = tw.snapshot();
  CallbackRecord record;
  record.tw = &tw;
  auto onParticle = [](void* context, surge_particle_id particle, uint32_t) {
    auto& r = *static_cast<CallbackRecord*>(context);
    if (r.calls++ > 0) return false;
    r.refusals = tryChanges(*r.tw);
    r.message = surge_last_error();
    surge_vec2 p;
    r.readStatus = surge_particle_get_position(r.tw->world, particle, &p);  // Reads are allowed.
    auto any = [](void*, surge_fixture_id) { return true; };
    r.nestedQueryStatus = surge_world_query_fixtures(r.tw->world, {{-5, -5}, {5, 5}}, any, nullptr);
    return true;
  };
  SURGE_OK_OR_FAIL(surge_world_query_particles(tw.world, {{-5, -5}, {5, 5}}, onParticle, &record));
  expectRefusedInCallback(record, "world: is inside a query or ray-cast callback");
  EXPECT_EQ(record.readStatus, SURGE_OK);
  EXPECT_EQ(record.nestedQueryStatus, SURGE_OK);
  EXPECT_TRUE(tw.snapshot() == before);

  CallbackRecord fixtures;
  fixtures.tw = &tw;
  auto onFixture = [](void* context, surge_fixture_id) {
    auto& r = *static_cast<CallbackRecord*>(context);
    if (r.calls++ == 0) r.refusals = tryChanges(*r.tw), r.message = surge_last_error();
    return true;
  };
  SURGE_OK_OR_FAIL(surge_world_query_fixtures(tw.world, {{-5, -5}, {5, 5}}, onFixture, &fixtures));
  expectRefusedInCallback(fixtures, "query or ray-cast callback");
  EXPECT_TRUE(tw.snapshot() == before);

  CallbackRecord ray;
  ray.tw = &tw;
  auto onHit = [](void* context, surge_fixture_id, surge_vec2, surge_vec2, float) {
    auto& r = *static_cast<CallbackRecord*>(context);
    if (r.calls++ == 0) r.refusals = tryChanges(*r.tw), r.message = surge_last_error();
    return 1.0f;
  };
  SURGE_OK_OR_FAIL(surge_world_ray_cast(tw.world, {0.0f, 3.0f}, {0.0f, -3.0f}, onHit, &ray));
  expectRefusedInCallback(ray, "query or ray-cast callback");
  EXPECT_TRUE(tw.snapshot() == before);

  // After the callbacks the world takes changes again.
  SURGE_EXPECT_OK(surge_world_set_gravity(tw.world, {0.0f, -9.0f}));
}

// The fixture filter runs inside the step, on worker threads: every call on the world is
// refused there, reads included.
TEST(CApiErrors, CallsFromInsideTheStepAreRefused) {
  struct Record {
    surge_world_id world{};
    std::atomic<int> calls{0};
    std::atomic<int> refused{0};
    std::atomic<bool> letThrough{false};
  } record;
  surge_world_def def = surge_default_world_def();
  def.particle_system.radius = 0.05f;
  def.thread_count = 2;
  def.fixture_filter = [](void* context, surge_fixture_id, uint32_t) {
    auto& r = *static_cast<Record*>(context);
    ++r.calls;
    const surge_particle_def particle = surge_default_particle_def();
    uint32_t count = 0;
    if (surge_particle_create(r.world, &particle, nullptr) == SURGE_ERROR_INVALID_STATE &&
        surge_world_get_particle_count(r.world, &count) == SURGE_ERROR_INVALID_STATE &&
        surge_world_step(r.world, 0.01f) == SURGE_ERROR_INVALID_STATE &&
        surge_world_destroy(r.world) == SURGE_ERROR_INVALID_STATE &&
        std::string(surge_last_error()).find("world: is stepping") != std::string::npos)
      ++r.refused;
    return !r.letThrough.load();
  };
  def.fixture_filter_context = &record;
  SURGE_OK_OR_FAIL(surge_world_create(&def, &record.world));
  const surge_body_def floorDef = surge_default_body_def();
  surge_body_id floor{};
  SURGE_OK_OR_FAIL(surge_body_create(record.world, &floorDef, &floor));
  const surge_fixture_def fixtureDef = surge_default_fixture_def();
  surge_shape slab = box(2.0f, 0.1f);
  slab.center = {0.0f, -0.1f};
  SURGE_OK_OR_FAIL(surge_fixture_create(record.world, floor, &fixtureDef, &slab, nullptr));
  surge_group_def water = surge_default_group_def();
  const surge_shape block = box(0.3f, 0.2f);
  water.shape = &block;
  water.position = {0.0f, 0.3f};
  water.flags = SURGE_PARTICLE_FIXTURE_CONTACT_FILTER;
  SURGE_OK_OR_FAIL(surge_group_create(record.world, &water, nullptr));
  for (int step = 0; step < 60; ++step) SURGE_OK_OR_FAIL(surge_world_step(record.world, 1.0f / 60.0f));
  EXPECT_GT(record.calls.load(), 0);
  EXPECT_EQ(record.refused.load(), record.calls.load());
  // The filter acts: the floor holds the water, and passes it once the filter lets it through.
  surge_float_array y;
  SURGE_OK_OR_FAIL(surge_particles_get_positions(record.world, nullptr, &y));
  EXPECT_GT(*std::min_element(y.data, y.data + y.count), -0.1f);  // The slab spans [-0.2, 0].
  record.letThrough = true;
  for (int step = 0; step < 60; ++step) SURGE_OK_OR_FAIL(surge_world_step(record.world, 1.0f / 60.0f));
  SURGE_OK_OR_FAIL(surge_particles_get_positions(record.world, nullptr, &y));
  EXPECT_LT(*std::min_element(y.data, y.data + y.count), -0.5f);
  SURGE_EXPECT_OK(surge_world_destroy(record.world));
}

TEST(CApiErrors, HeaderAndLibraryVersionsMustMatch) {
  const surge_world_def def = surge_default_world_def();
  surge_world_id world{};
  EXPECT_EQ(surge_world_create_with_version(&def, SURGE_VERSION + 1000000, &world), SURGE_ERROR_INVALID_STATE);
  EXPECT_NE(std::string(surge_last_error()).find("header_version"), std::string::npos) << surge_last_error();
  EXPECT_EQ(surge_world_create_with_version(&def, SURGE_VERSION + 1000, &world), SURGE_ERROR_INVALID_STATE);
  const surge_scene_def sceneDef = surge_default_scene_def();
  EXPECT_EQ(surge_scene_load_with_version("x.json", &sceneDef, SURGE_VERSION + 1000000, &world),
            SURGE_ERROR_INVALID_STATE);
  EXPECT_FALSE(surge_world_is_valid(world));
  // Another patch level of the same version is accepted.
  ASSERT_EQ(surge_world_create_with_version(&def, SURGE_VERSION - SURGE_VERSION_PATCH + 999, &world), SURGE_OK)
      << surge_last_error();
  SURGE_EXPECT_OK(surge_world_destroy(world));
}

TEST(CApiErrors, LastErrorIsPerThreadAndClearedBySuccess) {
  uint64_t hash = 0;
  EXPECT_EQ(surge_world_get_state_hash(surge_world_id{}, &hash), SURGE_ERROR_INVALID_HANDLE);
  const std::string mine = surge_last_error();
  EXPECT_NE(mine.find("surge_world_get_state_hash: world"), std::string::npos) << mine;
  std::string theirs;
  std::thread other([&] {
    const surge_world_def def = surge_default_world_def();
    surge_world_id w{};
    theirs = std::string(surge_last_error()) + "|";
    EXPECT_EQ(surge_world_create(nullptr, &w), SURGE_ERROR_INVALID_ARGUMENT);
    theirs += surge_last_error();
    (void)def;
  });
  other.join();
  EXPECT_EQ(theirs, "|surge_world_create: def: must not be NULL");
  EXPECT_EQ(surge_last_error(), mine);
  EXPECT_EQ(surge_recommended_particle_iterations({0, -10}, 0.1f, 0.01f, nullptr), SURGE_ERROR_INVALID_ARGUMENT);
  int32_t iterations = 0;
  SURGE_EXPECT_OK(surge_recommended_particle_iterations({0, -10}, 0.1f, 0.01f, &iterations));
  EXPECT_STREQ(surge_last_error(), "");
  EXPECT_STREQ(surge_status_name(SURGE_ERROR_CAPACITY_EXCEEDED), "SURGE_ERROR_CAPACITY_EXCEEDED");
  EXPECT_STREQ(surge_status_name(static_cast<surge_status>(42)), "unknown status");
}

}  // namespace
}  // namespace surge::capi_test

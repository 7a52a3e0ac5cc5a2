// World: defs, creation and destruction, stepping, settings, counts and the state hash.
#include <box2d/b2_world.h>

#include <algorithm>
#include <cctype>
#include <memory>
#include <string>
#include <vector>

#include "checks.h"
#include "errors.h"
#include "state_hash.h"
#include "surge/box2d/bridge.h"
#include "surge/particle_system.h"
#include "world.h"

using namespace surge;
using namespace surge::capi;

namespace {

surge_particle_system_def toC(const ParticleSystemDef& d) {
  surge_particle_system_def c;
  c.radius = d.radius;
  c.density = d.density;
  c.gravity_scale = d.gravityScale;
  c.max_count = d.maxCount;
  c.destroy_by_age = d.destroyByAge;
  c.lifetime_granularity = d.lifetimeGranularity;
  c.pressure_strength = d.pressureStrength;
  c.damping_strength = d.dampingStrength;
  c.elastic_strength = d.elasticStrength;
  c.spring_strength = d.springStrength;
  c.viscous_strength = d.viscousStrength;
  c.surface_tension_pressure_strength = d.surfaceTensionPressureStrength;
  c.surface_tension_normal_strength = d.surfaceTensionNormalStrength;
  c.repulsive_strength = d.repulsiveStrength;
  c.powder_strength = d.powderStrength;
  c.ejection_strength = d.ejectionStrength;
  c.static_pressure_strength = d.staticPressureStrength;
  c.static_pressure_relaxation = d.staticPressureRelaxation;
  c.static_pressure_iterations = d.staticPressureIterations;
  c.color_mixing_strength = d.colorMixingStrength;
  c.body_contact_offset = d.bodyContactOffset;
  c.enable_sleep = d.enableSleep;
  c.linear_sleep_tolerance = d.linearSleepTolerance;
  c.max_sleep_speed = d.maxSleepSpeed;
  c.angular_sleep_tolerance = d.angularSleepTolerance;
  c.time_to_sleep = d.timeToSleep;
  return c;
}

ParticleSystemDef toSurge(const surge_world_def& w) {
  const surge_particle_system_def& c = w.particle_system;
  ParticleSystemDef d;
  d.radius = c.radius;
  d.density = c.density;
  d.gravity = capi::toSurge(w.gravity);
  d.gravityScale = c.gravity_scale;
  d.maxCount = c.max_count;
  d.destroyByAge = c.destroy_by_age;
  d.lifetimeGranularity = c.lifetime_granularity;
  d.pressureStrength = c.pressure_strength;
  d.dampingStrength = c.damping_strength;
  d.elasticStrength = c.elastic_strength;
  d.springStrength = c.spring_strength;
  d.viscousStrength = c.viscous_strength;
  d.surfaceTensionPressureStrength = c.surface_tension_pressure_strength;
  d.surfaceTensionNormalStrength = c.surface_tension_normal_strength;
  d.repulsiveStrength = c.repulsive_strength;
  d.powderStrength = c.powder_strength;
  d.ejectionStrength = c.ejection_strength;
  d.staticPressureStrength = c.static_pressure_strength;
  d.staticPressureRelaxation = c.static_pressure_relaxation;
  d.staticPressureIterations = c.static_pressure_iterations;
  d.colorMixingStrength = c.color_mixing_strength;
  d.bodyContactOffset = c.body_contact_offset;
  d.enableSleep = c.enable_sleep;
  d.linearSleepTolerance = c.linear_sleep_tolerance;
  d.maxSleepSpeed = c.max_sleep_speed;
  d.angularSleepTolerance = c.angular_sleep_tolerance;
  d.timeToSleep = c.time_to_sleep;
  d.threadCount = w.thread_count;
  return d;
}

// "ParticleSystemDef.pressureStrength: ..." -> "def.particle_system.pressure_strength: ...":
// the C fields are the C++ ones in snake case.
[[noreturn]] void refuseSystemDef(const Error& e) {
  const std::string message = e.what();
  const std::string prefix = "ParticleSystemDef.";
  const std::size_t colon = message.find(':');
  if (message.rfind(prefix, 0) != 0 || colon == std::string::npos) throw e;
  const std::string field = message.substr(prefix.size(), colon - prefix.size());
  std::string snake;
  for (char ch : field) {
    if (std::isupper(static_cast<unsigned char>(ch))) {
      snake += '_';
      snake += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    } else {
      snake += ch;
    }
  }
  const std::string name = field == "gravity"       ? "def.gravity"
                           : field == "threadCount" ? "def.thread_count"
                                                    : "def.particle_system." + snake;
  refuse(SURGE_ERROR_INVALID_ARGUMENT, name + message.substr(colon));
}

void requireIterations(std::int32_t velocity, std::int32_t position, std::int32_t particle, const char* prefix) {
  const std::string p = prefix;
  if (velocity < 1) refuse(SURGE_ERROR_INVALID_ARGUMENT, p + "velocity_iterations: must be >= 1");
  if (position < 1) refuse(SURGE_ERROR_INVALID_ARGUMENT, p + "position_iterations: must be >= 1");
  if (particle < 0 || particle > 1024)
    refuse(SURGE_ERROR_INVALID_ARGUMENT, p + "particle_iterations: must be in [0, 1024]");
}


}  // namespace

extern "C" {

surge_version surge_get_version(void) { return {SURGE_VERSION_MAJOR, SURGE_VERSION_MINOR, SURGE_VERSION_PATCH}; }

surge_status surge_apply_preset(surge_particle_system_def* def, int32_t preset) {
  return guard("surge_apply_preset", [&] {
    requirePointer(def, "def");
    if (preset != SURGE_PRESET_LIQUIDFUN && preset != SURGE_PRESET_ACCURATE_WATER)
      refuse(SURGE_ERROR_INVALID_ARGUMENT, "preset: " + std::to_string(preset) +
                                               " is not a surge_model_preset (SURGE_PRESET_LIQUIDFUN, SURGE_PRESET_ACCURATE_WATER)");
    ParticleSystemDef d;
    d.pressureStrength = def->pressure_strength;
    d.bodyContactOffset = def->body_contact_offset;
    applyPreset(d, preset == SURGE_PRESET_ACCURATE_WATER ? ModelPreset::kAccurateWater : ModelPreset::kLiquidFun);
    def->pressure_strength = d.pressureStrength;
    def->body_contact_offset = d.bodyContactOffset;
  });
}

surge_world_def surge_default_world_def(void) {
  const ParticleSystemDef particles;
  const b2Filter filter;
  surge_world_def def{};
  def.gravity = capi::toC(particles.gravity);
  def.velocity_iterations = 8;
  def.position_iterations = 3;
  def.particle_iterations = 0;
  def.thread_count = particles.threadCount;
  def.allow_sleeping = true;
  def.continuous_physics = true;
  def.particle_system = ::toC(particles);
  def.particle_filter = {filter.categoryBits, filter.maskBits, filter.groupIndex};
  def.strict_contact_check = box2d::BridgeOptions{}.strictContactCheck;
  def.fixture_filter = nullptr;
  def.fixture_filter_context = nullptr;
  def.internal_value = kDefCookie;
  return def;
}

surge_status surge_world_create_with_version(const surge_world_def* def, int32_t header_version, surge_world_id* out) {
  return guard("surge_world_create", [&] {
    requireVersion(header_version);
    const surge_world_def& d = requireDef(def, "def", "surge_default_world_def");
    requirePointer(out, "out");
    requireFinite(d.gravity, "def.gravity");
    requireIterations(d.velocity_iterations, d.position_iterations, d.particle_iterations, "def.");
    const ParticleSystemDef systemDef = toSurge(d);
    try {
      validate(systemDef);
    } catch (const Error& e) {
      refuseSystemDef(e);
    }
    auto world = std::make_unique<World>();
    world->scene.name = "c-api";
    world->scene.world = std::make_unique<b2World>(toBox2D(d.gravity));
    world->scene.world->SetAllowSleeping(d.allow_sleeping);
    world->scene.world->SetContinuousPhysics(d.continuous_physics);
    world->scene.particles = std::make_unique<ParticleSystem>(systemDef);
    world->scene.velocityIterations = d.velocity_iterations;
    world->scene.positionIterations = d.position_iterations;
    world->scene.particleIterations = d.particle_iterations;
    world->fixtureFilter = d.fixture_filter;
    world->fixtureFilterContext = d.fixture_filter_context;
    box2d::BridgeOptions options;
    options.particleFilter.categoryBits = d.particle_filter.category_bits;
    options.particleFilter.maskBits = d.particle_filter.mask_bits;
    options.particleFilter.groupIndex = d.particle_filter.group_index;
    options.strictContactCheck = d.strict_contact_check;
    world->attachBridge(std::move(options));
    *out = addWorld(std::move(world));
  });
}

surge_status surge_world_destroy(surge_world_id world) {
  return guard("surge_world_destroy", [&] {
    changeable(world);
    std::unique_ptr<World> taken = takeWorld(world);  // Destroyed outside the table's lock.
  });
}

bool surge_world_is_valid(surge_world_id world) { return findWorld(world) != nullptr; }

surge_status surge_world_step(surge_world_id world, float time_step) {
  return guard("surge_world_step", [&] {
    World& w = changeable(world);
    requireNonNegative(time_step, "time_step");
    w.pendingBegin.clear();
    w.pendingEnd.clear();
    {
      const ActivityScope stepping(w, Activity::kStepping);
      w.scene.bridge->step(time_step, w.scene.velocityIterations, w.scene.positionIterations,
                           w.scene.particleIterations);
    }
    w.beginEvents.swap(w.pendingBegin);
    w.endEvents.swap(w.pendingEnd);
  });
}

surge_status surge_world_set_gravity(surge_world_id world, surge_vec2 gravity) {
  return guard("surge_world_set_gravity", [&] {
    World& w = changeable(world);
    requireFinite(gravity, "gravity");
    w.particles().setGravity(capi::toSurge(gravity));
    w.box2d().SetGravity(toBox2D(gravity));
  });
}

surge_status surge_world_set_particles_paused(surge_world_id world, bool paused) {
  return guard("surge_world_set_particles_paused", [&] { changeable(world).particles().setPaused(paused); });
}

surge_status surge_world_get_particles_paused(surge_world_id world, bool* out) {
  return guard("surge_world_get_particles_paused", [&] { capi::out(out) = readable(world).particles().paused(); });
}

surge_status surge_world_get_particles_asleep(surge_world_id world, bool* out) {
  return guard("surge_world_get_particles_asleep", [&] { capi::out(out) = readable(world).particles().asleep(); });
}

surge_status surge_world_wake_particles(surge_world_id world) {
  return guard("surge_world_wake_particles", [&] { changeable(world).particles().wake(); });
}

surge_status surge_world_get_gravity(surge_world_id world, surge_vec2* out) {
  return guard("surge_world_get_gravity", [&] { capi::out(out) = capi::toC(readable(world).box2d().GetGravity()); });
}

surge_status surge_world_set_iterations(surge_world_id world, int32_t velocity_iterations, int32_t position_iterations,
                                        int32_t particle_iterations) {
  return guard("surge_world_set_iterations", [&] {
    World& w = changeable(world);
    requireIterations(velocity_iterations, position_iterations, particle_iterations, "");
    w.scene.velocityIterations = velocity_iterations;
    w.scene.positionIterations = position_iterations;
    w.scene.particleIterations = particle_iterations;
  });
}

surge_status surge_world_get_iterations(surge_world_id world, int32_t* velocity_iterations,
                                        int32_t* position_iterations, int32_t* particle_iterations) {
  return guard("surge_world_get_iterations", [&] {
    const World& w = readable(world);
    if (velocity_iterations != nullptr) *velocity_iterations = w.scene.velocityIterations;
    if (position_iterations != nullptr) *position_iterations = w.scene.positionIterations;
    if (particle_iterations != nullptr) *particle_iterations = w.scene.particleIterations;
  });
}

surge_status surge_world_set_thread_count(surge_world_id world, int32_t thread_count) {
  return guard("surge_world_set_thread_count", [&] {
    World& w = changeable(world);
    if (thread_count < 1 || thread_count > 256)
      refuse(SURGE_ERROR_INVALID_ARGUMENT, "thread_count: must be in [1, 256], not " + std::to_string(thread_count));
    w.particles().setThreadCount(thread_count);
  });
}

surge_status surge_world_get_thread_count(surge_world_id world, int32_t* out) {
  return guard("surge_world_get_thread_count", [&] { capi::out(out) = readable(world).particles().threadCount(); });
}

surge_status surge_world_set_particle_radius(surge_world_id world, float radius) {
  return guard("surge_world_set_particle_radius", [&] {
    World& w = changeable(world);
    if (!(radius >= SURGE_MIN_RADIUS && radius <= SURGE_MAX_RADIUS))
      refuse(SURGE_ERROR_INVALID_ARGUMENT,
             "radius: must be within [SURGE_MIN_RADIUS, SURGE_MAX_RADIUS] (1e-6, 1e3 m), not " + describe(radius));
    about("radius", [&] { w.particles().setRadius(radius); });
  });
}

surge_status surge_world_set_particle_damping(surge_world_id world, float damping_strength) {
  return guard("surge_world_set_particle_damping", [&] {
    World& w = changeable(world);
    requireNonNegative(damping_strength, "damping_strength");
    about("damping_strength", [&] { w.particles().setDamping(damping_strength); });
  });
}

surge_status surge_world_set_particle_gravity_scale(surge_world_id world, float gravity_scale) {
  return guard("surge_world_set_particle_gravity_scale", [&] {
    World& w = changeable(world);
    requireFinite(gravity_scale, "gravity_scale");
    about("gravity_scale", [&] { w.particles().setGravityScale(gravity_scale); });
  });
}

surge_status surge_world_set_simd_enabled(surge_world_id world, bool enabled) {
  return guard("surge_world_set_simd_enabled", [&] { changeable(world).particles().setSimdEnabled(enabled); });
}

surge_status surge_world_get_simd_enabled(surge_world_id world, bool* out) {
  return guard("surge_world_get_simd_enabled", [&] { capi::out(out) = readable(world).particles().simdEnabled(); });
}

surge_status surge_simd_widths(uint32_t* out, uint32_t capacity, uint32_t* count) {
  return guard("surge_simd_widths", [&] {
    const std::vector<std::size_t> widths = simdWidths();
    requirePointer(count, "count");
    if (capacity > 0) requirePointer(out, "out");
    const std::size_t n = std::min<std::size_t>(capacity, widths.size());
    for (std::size_t k = 0; k < n; ++k) out[k] = static_cast<uint32_t>(widths[k]);
    *count = static_cast<uint32_t>(widths.size());
  });
}

surge_status surge_world_set_simd_width(surge_world_id world, uint32_t lanes) {
  return guard("surge_world_set_simd_width", [&] {
    World& w = changeable(world);
    about("lanes", [&] { w.particles().setSimdWidth(lanes); });
  });
}

surge_status surge_world_get_simd_width(surge_world_id world, uint32_t* out) {
  return guard("surge_world_get_simd_width",
               [&] { capi::out(out) = static_cast<uint32_t>(readable(world).particles().simdWidth()); });
}

surge_status surge_world_get_particle_system_def(surge_world_id world, surge_particle_system_def* out) {
  return guard("surge_world_get_particle_system_def", [&] { capi::out(out) = ::toC(readable(world).particles().def()); });
}

surge_status surge_world_get_time(surge_world_id world, double* out) {
  return guard("surge_world_get_time", [&] { capi::out(out) = readable(world).particles().time(); });
}

surge_status surge_recommended_particle_iterations(surge_vec2 gravity, float radius, float time_step, int32_t* out) {
  return guard("surge_recommended_particle_iterations", [&] {
    requireFinite(gravity, "gravity");
    if (!std::isfinite(radius) || !(radius > 0.0f))
      refuse(SURGE_ERROR_INVALID_ARGUMENT, "radius: must be finite and > 0, not " + describe(radius));
    requireNonNegative(time_step, "time_step");
    capi::out(out) = recommendedParticleIterations(capi::toSurge(gravity), radius, time_step);
  });
}

surge_status surge_world_get_particle_count(surge_world_id world, uint32_t* out) {
  return guard("surge_world_get_particle_count", [&] { capi::out(out) = readable(world).particles().particleCount(); });
}

surge_status surge_world_get_group_count(surge_world_id world, uint32_t* out) {
  return guard("surge_world_get_group_count", [&] { capi::out(out) = readable(world).particles().groupCount(); });
}

surge_status surge_world_get_body_count(surge_world_id world, uint32_t* out) {
  return guard("surge_world_get_body_count",
               [&] { capi::out(out) = static_cast<uint32_t>(readable(world).box2d().GetBodyCount()); });
}

surge_status surge_world_get_state_hash(surge_world_id world, uint64_t* out) {
  return guard("surge_world_get_state_hash", [&] {
    World& w = readable(world);
    capi::out(out) = scenes::sceneStateHash(w.particles(), w.box2d());
  });
}

surge_status surge_world_get_particle_state_hash(surge_world_id world, uint64_t* out) {
  return guard("surge_world_get_particle_state_hash",
               [&] { capi::out(out) = scenes::particleStateHash(readable(world).particles()); });
}

}  // extern "C"

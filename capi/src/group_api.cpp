// Particle groups.
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "checks.h"
#include "errors.h"
#include "shapes.h"
#include "surge/particle_system.h"
#include "world.h"

using namespace surge;
using namespace surge::capi;

namespace {

GroupHandle requireGroup(const ParticleSystem& system, surge_group_id id) {
  const GroupHandle handle = toSurge(id);
  if (!system.isValid(handle)) refuse(SURGE_ERROR_INVALID_HANDLE, "group: null or stale group handle");
  return handle;
}

}  // namespace

extern "C" {

surge_group_def surge_default_group_def(void) {
  const ParticleGroupDef d;
  surge_group_def def{};
  def.flags = d.flags;
  def.group_flags = d.groupFlags;
  def.position = capi::toC(d.position);
  def.angle = d.angle;
  def.linear_velocity = capi::toC(d.linearVelocity);
  def.angular_velocity = d.angularVelocity;
  def.color = capi::toC(d.color);
  def.strength = d.strength;
  def.stride = d.stride;
  def.lifetime = d.lifetime;
  def.user_data = d.userData;
  def.shape = nullptr;
  def.positions = nullptr;
  def.position_count = 0;
  def.internal_value = kDefCookie;
  return def;
}

surge_status surge_group_create(surge_world_id world, const surge_group_def* def, surge_group_id* out) {
  return guard("surge_group_create", [&] {
    ParticleSystem& system = changeable(world).particles();
    const surge_group_def& d = requireDef(def, "def", "surge_default_group_def");
    requireParticleFlags(d.flags, "def.flags");
    requireGroupFlags(d.group_flags, "def.group_flags");
    requireFinite(d.position, "def.position");
    requireFinite(d.angle, "def.angle");
    requireFinite(d.linear_velocity, "def.linear_velocity");
    requireFinite(d.angular_velocity, "def.angular_velocity");
    requireNonNegative(d.strength, "def.strength");
    requireNonNegative(d.stride, "def.stride");
    requireNonNegative(d.lifetime, "def.lifetime");
    std::optional<Shape> shape;
    std::vector<Vec2> positions;
    if (d.shape != nullptr) {
      shape = toParticleShape(d.shape, "def.shape");
    } else {
      if (d.position_count > 0 && d.positions == nullptr)
        refuse(SURGE_ERROR_INVALID_ARGUMENT,
               "def.positions: NULL with position_count " + std::to_string(d.position_count) + " (and no def.shape)");
      positions.resize(d.position_count);
      for (uint32_t k = 0; k < d.position_count; ++k) {
        requireFinite(d.positions[k], "def.positions[" + std::to_string(k) + "]");
        positions[k] = capi::toSurge(d.positions[k]);
      }
    }
    ParticleGroupDef g;
    g.flags = d.flags;
    g.groupFlags = d.group_flags;
    g.position = capi::toSurge(d.position);
    g.angle = d.angle;
    g.linearVelocity = capi::toSurge(d.linear_velocity);
    g.angularVelocity = d.angular_velocity;
    g.color = capi::toSurge(d.color);
    g.strength = d.strength;
    g.stride = d.stride;
    g.lifetime = d.lifetime;
    g.userData = d.user_data;
    g.shape = shape ? &*shape : nullptr;
    g.positions = positions;
    const GroupHandle group = about("def", [&] { return system.createGroup(g); });
    if (out != nullptr) *out = capi::toC(group);
  });
}

surge_status surge_group_destroy(surge_world_id world, surge_group_id group) {
  return guard("surge_group_destroy", [&] {
    ParticleSystem& system = changeable(world).particles();
    system.destroyGroup(requireGroup(system, group));
  });
}

bool surge_group_is_valid(surge_world_id world, surge_group_id group) {
  const World* w = findWorld(world);
  return w != nullptr && w->activity.load() != Activity::kStepping && w->scene.particles->isValid(toSurge(group));
}

surge_status surge_group_get_info(surge_world_id world, surge_group_id group, surge_group_info* out) {
  return guard("surge_group_get_info", [&] {
    const ParticleSystem& system = readable(world).particles();
    const ParticleGroupInfo info = system.groupInfo(requireGroup(system, group));
    requirePointer(out, "out");
    *out = {info.flags,          info.groupFlags,        info.count,
            info.strength,       info.userData,          info.mass,
            info.inertia,        capi::toC(info.center), capi::toC(info.linearVelocity),
            info.angularVelocity, capi::toC(info.position), info.angle};
  });
}

surge_status surge_group_apply_force(surge_world_id world, surge_group_id group, surge_vec2 force) {
  return guard("surge_group_apply_force", [&] {
    ParticleSystem& system = changeable(world).particles();
    system.applyForce(requireGroup(system, group), toSurge(force));
  });
}

surge_status surge_group_apply_linear_impulse(surge_world_id world, surge_group_id group, surge_vec2 impulse) {
  return guard("surge_group_apply_linear_impulse", [&] {
    ParticleSystem& system = changeable(world).particles();
    system.applyLinearImpulse(requireGroup(system, group), toSurge(impulse));
  });
}

surge_status surge_group_join(surge_world_id world, surge_group_id a, surge_group_id b) {
  return guard("surge_group_join", [&] {
    ParticleSystem& system = changeable(world).particles();
    system.joinGroups(requireGroup(system, a), requireGroup(system, b));
  });
}

surge_status surge_group_split(surge_world_id world, surge_group_id group, surge_group_id* out, uint32_t capacity,
                               uint32_t* count) {
  return guard("surge_group_split", [&] {
    ParticleSystem& system = changeable(world).particles();
    const GroupHandle handle = requireGroup(system, group);
    requirePointer(count, "count");
    if (capacity > 0) requirePointer(out, "out");
    const std::vector<GroupHandle> made = system.splitGroup(handle);
    const std::size_t n = std::min<std::size_t>(capacity, made.size());
    for (std::size_t k = 0; k < n; ++k) out[k] = toC(made[k]);
    *count = static_cast<uint32_t>(made.size());
  });
}

surge_status surge_group_get_particles(surge_world_id world, surge_group_id group, surge_particle_id* out,
                                       uint32_t capacity, uint32_t* count) {
  return guard("surge_group_get_particles", [&] {
    const ParticleSystem& system = readable(world).particles();
    const std::vector<ParticleHandle> members = system.groupParticles(requireGroup(system, group));
    requirePointer(count, "count");
    if (capacity > 0) requirePointer(out, "out");
    const std::size_t n = std::min<std::size_t>(capacity, members.size());
    for (std::size_t k = 0; k < n; ++k) out[k] = capi::toC(members[k]);
    *count = static_cast<uint32_t>(members.size());
  });
}

}  // extern "C"

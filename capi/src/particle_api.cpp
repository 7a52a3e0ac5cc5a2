// Particles: creation, destruction, per-particle access and the zero-copy arrays.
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


ParticleHandle requireParticle(const ParticleSystem& system, surge_particle_id id, const char* argument = "particle") {
  const ParticleHandle handle = toSurge(id);
  if (!system.isValid(handle))
    refuse(SURGE_ERROR_INVALID_HANDLE, std::string(argument) + ": null or stale particle handle");
  return handle;
}

GroupHandle requireGroupOrNull(const ParticleSystem& system, surge_group_id id, const char* argument) {
  const GroupHandle handle = toSurge(id);
  if (handle != GroupHandle{} && !system.isValid(handle))
    refuse(SURGE_ERROR_INVALID_HANDLE, std::string(argument) + ": stale group handle (use the null handle for none)");
  return handle;
}

void requireLifetime(float lifetime, const char* argument) { requireNonNegative(lifetime, argument); }

template <class T>
void view(std::span<const T> span, const T*& data, uint32_t& count) {
  data = span.empty() ? nullptr : span.data();
  count = static_cast<uint32_t>(span.size());
}

}  // namespace

extern "C" {

surge_particle_def surge_default_particle_def(void) {
  const ParticleDef d;
  surge_particle_def def{};
  def.flags = d.flags;
  def.position = capi::toC(d.position);
  def.velocity = capi::toC(d.velocity);
  def.color = capi::toC(d.color);
  def.user_data = d.userData;
  def.lifetime = d.lifetime;
  def.group = {0, 0};
  def.internal_value = kDefCookie;
  return def;
}

surge_particle_batch_def surge_default_particle_batch_def(void) {
  const ParticleBatchDef d;
  surge_particle_batch_def def{};
  def.flags = d.flags;
  def.positions = nullptr;
  def.velocities = nullptr;
  def.count = 0;
  def.color = capi::toC(d.color);
  def.user_data = d.userData;
  def.lifetime = d.lifetime;
  def.group = {0, 0};
  def.internal_value = kDefCookie;
  return def;
}

surge_status surge_particle_create(surge_world_id world, const surge_particle_def* def, surge_particle_id* out) {
  return guard("surge_particle_create", [&] {
    ParticleSystem& system = changeable(world).particles();
    const surge_particle_def& d = requireDef(def, "def", "surge_default_particle_def");
    requireParticleFlags(d.flags, "def.flags");
    requireFinite(d.position, "def.position");
    requireFinite(d.velocity, "def.velocity");
    requireLifetime(d.lifetime, "def.lifetime");
    ParticleDef p;
    p.flags = d.flags;
    p.position = capi::toSurge(d.position);
    p.velocity = capi::toSurge(d.velocity);
    p.color = capi::toSurge(d.color);
    p.userData = d.user_data;
    p.lifetime = d.lifetime;
    p.group = requireGroupOrNull(system, d.group, "def.group");
    const ParticleHandle handle = about("def", [&] { return system.createParticle(p); });
    if (out != nullptr) *out = capi::toC(handle);
  });
}

surge_status surge_particles_create(surge_world_id world, const surge_particle_batch_def* def,
                                    surge_particle_id* ids_out) {
  return guard("surge_particles_create", [&] {
    ParticleSystem& system = changeable(world).particles();
    const surge_particle_batch_def& d = requireDef(def, "def", "surge_default_particle_batch_def");
    requireParticleFlags(d.flags, "def.flags");
    requireLifetime(d.lifetime, "def.lifetime");
    if (d.count > 0 && d.positions == nullptr)
      refuse(SURGE_ERROR_INVALID_ARGUMENT, "def.positions: NULL with count " + std::to_string(d.count));
    std::vector<Vec2> positions(d.count), velocities(d.velocities != nullptr ? d.count : 0);
    for (uint32_t k = 0; k < d.count; ++k) {
      requireFinite(d.positions[k], "def.positions[" + std::to_string(k) + "]");
      positions[k] = capi::toSurge(d.positions[k]);
      if (d.velocities != nullptr) {
        requireFinite(d.velocities[k], "def.velocities[" + std::to_string(k) + "]");
        velocities[k] = capi::toSurge(d.velocities[k]);
      }
    }
    ParticleBatchDef b;
    b.flags = d.flags;
    b.positions = positions;
    b.velocities = velocities;
    b.color = capi::toSurge(d.color);
    b.userData = d.user_data;
    b.lifetime = d.lifetime;
    b.group = requireGroupOrNull(system, d.group, "def.group");
    std::vector<ParticleHandle> handles(ids_out != nullptr ? d.count : 0);
    about("def", [&] { system.createParticles(b, handles); });
    for (std::size_t k = 0; k < handles.size(); ++k) ids_out[k] = capi::toC(handles[k]);
  });
}

surge_status surge_particle_destroy(surge_world_id world, surge_particle_id particle) {
  return guard("surge_particle_destroy", [&] {
    ParticleSystem& system = changeable(world).particles();
    system.destroyParticle(requireParticle(system, particle));
  });
}

surge_status surge_particles_destroy_in_shape(surge_world_id world, const surge_shape* shape, surge_transform transform,
                                              uint32_t* destroyed_count) {
  return guard("surge_particles_destroy_in_shape", [&] {
    ParticleSystem& system = changeable(world).particles();
    const Shape s = toParticleShape(shape, "shape");
    requireFinite(transform.position, "transform.position");
    requireFinite(transform.angle, "transform.angle");
    const std::uint32_t n = about("shape", [&] {
      return system.destroyParticlesInShape(s, {toSurge(transform.position), transform.angle});
    });
    if (destroyed_count != nullptr) *destroyed_count = n;
  });
}

bool surge_particle_is_valid(surge_world_id world, surge_particle_id particle) {
  const World* w = findWorld(world);
  return w != nullptr && w->activity.load() != Activity::kStepping && w->scene.particles->isValid(toSurge(particle));
}

surge_status surge_particle_get_index(surge_world_id world, surge_particle_id particle, uint32_t* out) {
  return guard("surge_particle_get_index", [&] {
    const ParticleSystem& system = readable(world).particles();
    capi::out(out) = system.indexOf(requireParticle(system, particle));
  });
}

surge_status surge_particle_at_index(surge_world_id world, uint32_t index, surge_particle_id* out) {
  return guard("surge_particle_at_index", [&] {
    const ParticleSystem& system = readable(world).particles();
    requirePointer(out, "out");
    if (index >= system.particleCount())
      refuse(SURGE_ERROR_INVALID_ARGUMENT, "index: " + std::to_string(index) + " is not below the particle count " +
                                               std::to_string(system.particleCount()));
    *out = capi::toC(system.handleAt(index));
  });
}

surge_status surge_particle_get_position(surge_world_id world, surge_particle_id particle, surge_vec2* out) {
  return guard("surge_particle_get_position", [&] {
    const ParticleSystem& system = readable(world).particles();
    capi::out(out) = capi::toC(system.position(requireParticle(system, particle)));
  });
}

surge_status surge_particle_get_rest_offset(surge_world_id world, surge_particle_id particle, surge_vec2* out) {
  return guard("surge_particle_get_rest_offset", [&] {
    const ParticleSystem& system = readable(world).particles();
    capi::out(out) = capi::toC(system.restOffset(requireParticle(system, particle)));
  });
}

surge_status surge_particle_set_position(surge_world_id world, surge_particle_id particle, surge_vec2 position) {
  return guard("surge_particle_set_position", [&] {
    ParticleSystem& system = changeable(world).particles();
    const ParticleHandle handle = requireParticle(system, particle);
    requireFinite(position, "position");
    system.setPosition(handle, capi::toSurge(position));
  });
}

surge_status surge_particle_get_velocity(surge_world_id world, surge_particle_id particle, surge_vec2* out) {
  return guard("surge_particle_get_velocity", [&] {
    const ParticleSystem& system = readable(world).particles();
    capi::out(out) = capi::toC(system.velocity(requireParticle(system, particle)));
  });
}

surge_status surge_particle_set_velocity(surge_world_id world, surge_particle_id particle, surge_vec2 velocity) {
  return guard("surge_particle_set_velocity", [&] {
    ParticleSystem& system = changeable(world).particles();
    const ParticleHandle handle = requireParticle(system, particle);
    requireFinite(velocity, "velocity");
    system.setVelocity(handle, capi::toSurge(velocity));
  });
}

surge_status surge_particle_apply_force(surge_world_id world, surge_particle_id particle, surge_vec2 force) {
  return guard("surge_particle_apply_force", [&] {
    ParticleSystem& system = changeable(world).particles();
    system.applyForce(requireParticle(system, particle), capi::toSurge(force));
  });
}

surge_status surge_particle_apply_linear_impulse(surge_world_id world, surge_particle_id particle, surge_vec2 impulse) {
  return guard("surge_particle_apply_linear_impulse", [&] {
    ParticleSystem& system = changeable(world).particles();
    system.applyLinearImpulse(requireParticle(system, particle), capi::toSurge(impulse));
  });
}

surge_status surge_particle_get_flags(surge_world_id world, surge_particle_id particle, uint32_t* out) {
  return guard("surge_particle_get_flags", [&] {
    const ParticleSystem& system = readable(world).particles();
    capi::out(out) = system.flags()[system.indexOf(requireParticle(system, particle))];
  });
}

surge_status surge_particle_set_flags(surge_world_id world, surge_particle_id particle, uint32_t flags) {
  return guard("surge_particle_set_flags", [&] {
    ParticleSystem& system = changeable(world).particles();
    const ParticleHandle handle = requireParticle(system, particle);
    requireParticleFlags(flags, "flags");
    system.setFlags(handle, flags);
  });
}

surge_status surge_particle_get_color(surge_world_id world, surge_particle_id particle, surge_color* out) {
  return guard("surge_particle_get_color", [&] {
    const ParticleSystem& system = readable(world).particles();
    capi::out(out) = capi::toC(system.colors()[system.indexOf(requireParticle(system, particle))]);
  });
}

surge_status surge_particle_get_user_data(surge_world_id world, surge_particle_id particle, uintptr_t* out) {
  return guard("surge_particle_get_user_data", [&] {
    const ParticleSystem& system = readable(world).particles();
    capi::out(out) = system.userData()[system.indexOf(requireParticle(system, particle))];
  });
}

surge_status surge_particle_get_lifetime(surge_world_id world, surge_particle_id particle, float* out) {
  return guard("surge_particle_get_lifetime", [&] {
    const ParticleSystem& system = readable(world).particles();
    capi::out(out) = system.lifetime(requireParticle(system, particle));
  });
}

surge_status surge_particles_get_positions(surge_world_id world, surge_float_array* x, surge_float_array* y) {
  return guard("surge_particles_get_positions", [&] {
    const ParticleSystem& system = readable(world).particles();
    if (x != nullptr) view(system.positionX(), x->data, x->count);
    if (y != nullptr) view(system.positionY(), y->data, y->count);
  });
}

surge_status surge_particles_get_velocities(surge_world_id world, surge_float_array* x, surge_float_array* y) {
  return guard("surge_particles_get_velocities", [&] {
    const ParticleSystem& system = readable(world).particles();
    if (x != nullptr) view(system.velocityX(), x->data, x->count);
    if (y != nullptr) view(system.velocityY(), y->data, y->count);
  });
}

surge_status surge_particles_get_flags(surge_world_id world, surge_uint32_array* out) {
  return guard("surge_particles_get_flags", [&] {
    const ParticleSystem& system = readable(world).particles();
    surge_uint32_array& o = capi::out(out);
    view(system.flags(), o.data, o.count);
  });
}

surge_status surge_particles_get_colors(surge_world_id world, surge_color_array* out) {
  static_assert(sizeof(surge_color) == sizeof(Color) && alignof(surge_color) == alignof(Color));
  return guard("surge_particles_get_colors", [&] {
    const ParticleSystem& system = readable(world).particles();
    surge_color_array& o = capi::out(out);
    const std::span<const Color> colors = system.colors();
    // surge_color and surge::Color are both four uint8_t r, g, b, a: the same bytes.
    o.data = colors.empty() ? nullptr : reinterpret_cast<const surge_color*>(colors.data());
    o.count = static_cast<uint32_t>(colors.size());
  });
}

surge_status surge_particles_get_weights(surge_world_id world, surge_float_array* out) {
  return guard("surge_particles_get_weights", [&] {
    const ParticleSystem& system = readable(world).particles();
    surge_float_array& o = capi::out(out);
    view(system.weights(), o.data, o.count);
  });
}

surge_status surge_particles_get_user_data(surge_world_id world, surge_uintptr_array* out) {
  return guard("surge_particles_get_user_data", [&] {
    const ParticleSystem& system = readable(world).particles();
    surge_uintptr_array& o = capi::out(out);
    view(system.userData(), o.data, o.count);
  });
}

surge_status surge_particles_get_group_slots(surge_world_id world, surge_int32_array* out) {
  return guard("surge_particles_get_group_slots", [&] {
    const ParticleSystem& system = readable(world).particles();
    surge_int32_array& o = capi::out(out);
    view(system.groupSlots(), o.data, o.count);
  });
}

surge_status surge_world_get_particle_contacts(surge_world_id world, surge_particle_contacts* out) {
  return guard("surge_world_get_particle_contacts", [&] {
    World& w = readable(world);
    requirePointer(out, "out");
    w.contacts = w.particles().contacts();
    const ParticleSystem::ContactList& c = w.contacts;
    const bool empty = c.a.empty();
    *out = {empty ? nullptr : c.a.data(),       empty ? nullptr : c.b.data(),       empty ? nullptr : c.weight.data(),
            empty ? nullptr : c.normalX.data(), empty ? nullptr : c.normalY.data(), static_cast<uint32_t>(c.a.size())};
  });
}

surge_status surge_world_get_particle_pairs(surge_world_id world, surge_particle_pairs* out) {
  return guard("surge_world_get_particle_pairs", [&] {
    const ParticleSystem::PairView p = readable(world).particles().pairs();
    requirePointer(out, "out");
    const bool empty = p.a.empty();
    *out = {empty ? nullptr : p.a.data(), empty ? nullptr : p.b.data(), empty ? nullptr : p.restLength.data(),
            empty ? nullptr : p.strength.data(), static_cast<uint32_t>(p.a.size())};
  });
}

surge_status surge_world_get_particle_triads(surge_world_id world, surge_particle_triads* out) {
  return guard("surge_world_get_particle_triads", [&] {
    const ParticleSystem::TriadView t = readable(world).particles().triads();
    requirePointer(out, "out");
    const bool empty = t.a.empty();
    *out = {empty ? nullptr : t.a.data(), empty ? nullptr : t.b.data(), empty ? nullptr : t.c.data(),
            empty ? nullptr : t.strength.data(), static_cast<uint32_t>(t.a.size())};
  });
}

}  // extern "C"

// The particle system's own events, filter and queries through the grid (shape, ray, box
// of all particles, collision energy), and its stuck-particle candidates.
#include <cmath>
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

void convert(std::span<const ParticleSystem::ParticleContactEvent> events,
             std::vector<surge_particle_contact_event>& out) {
  out.clear();
  for (const ParticleSystem::ParticleContactEvent& e : events) out.push_back({capi::toC(e.a), capi::toC(e.b)});
}

}  // namespace

extern "C" {

surge_status surge_world_get_particle_contact_events(surge_world_id world, surge_particle_contact_events* out) {
  return guard("surge_world_get_particle_contact_events", [&] {
    World& w = readable(world);
    requirePointer(out, "out");
    convert(w.particles().particleContactsBegun(), w.particleBegin);
    convert(w.particles().particleContactsEnded(), w.particleEnd);
    *out = {w.particleBegin.empty() ? nullptr : w.particleBegin.data(), static_cast<uint32_t>(w.particleBegin.size()),
            w.particleEnd.empty() ? nullptr : w.particleEnd.data(), static_cast<uint32_t>(w.particleEnd.size())};
  });
}

surge_status surge_world_set_particle_contact_filter(surge_world_id world, surge_particle_filter_fn* fn,
                                                     void* context) {
  return guard("surge_world_set_particle_contact_filter", [&] {
    ParticleSystem& system = changeable(world).particles();
    if (fn == nullptr) {
      system.setParticleContactFilter({});
      return;
    }
    system.setParticleContactFilter(
        [fn, context](ParticleHandle a, ParticleHandle b) { return fn(context, capi::toC(a), capi::toC(b)); });
  });
}

surge_status surge_world_set_stuck_threshold(surge_world_id world, int32_t substeps) {
  return guard("surge_world_set_stuck_threshold",
               [&] { changeable(world).particles().setStuckThreshold(substeps); });
}

surge_status surge_world_get_stuck_candidates(surge_world_id world, const surge_particle_id** particles,
                                              uint32_t* count) {
  return guard("surge_world_get_stuck_candidates", [&] {
    World& w = readable(world);
    requirePointer(particles, "particles");
    requirePointer(count, "count");
    w.stuckCandidates.clear();
    for (const ParticleHandle h : w.particles().stuckCandidates()) w.stuckCandidates.push_back(capi::toC(h));
    *particles = w.stuckCandidates.empty() ? nullptr : w.stuckCandidates.data();
    *count = static_cast<uint32_t>(w.stuckCandidates.size());
  });
}

surge_status surge_world_query_particles_in_shape(surge_world_id world, const surge_shape* shape,
                                                  surge_transform transform, surge_particle_query_fn* fn,
                                                  void* context) {
  return guard("surge_world_query_particles_in_shape", [&] {
    World& w = readable(world);
    const Shape s = toParticleShape(shape, "shape");
    requireFinite(transform.position, "transform.position");
    requireFinite(transform.angle, "transform.angle");
    requirePointer(fn, "fn");
    const ParticleSystem& system = w.particles();
    const std::vector<std::uint32_t> inside = system.queryShape(s, {toSurge(transform.position), transform.angle});
    const ActivityScope querying(w, Activity::kQuerying);
    for (const std::uint32_t i : inside)
      if (!fn(context, capi::toC(system.handleAt(i)), i)) return;
  });
}

surge_status surge_world_ray_cast_particles(surge_world_id world, surge_vec2 p1, surge_vec2 p2,
                                            surge_particle_ray_fn* fn, void* context) {
  return guard("surge_world_ray_cast_particles", [&] {
    World& w = readable(world);
    requireFinite(p1, "p1");
    requireFinite(p2, "p2");
    requirePointer(fn, "fn");
    const ParticleSystem& system = w.particles();
    const std::vector<ParticleSystem::RayHit> hits = system.rayCast(toSurge(p1), toSurge(p2));
    const ActivityScope querying(w, Activity::kQuerying);
    for (const ParticleSystem::RayHit& hit : hits)
      if (!fn(context, capi::toC(system.handleAt(hit.index)), hit.index, capi::toC(hit.point), capi::toC(hit.normal),
              hit.fraction))
        return;
  });
}

surge_status surge_world_compute_particle_aabb(surge_world_id world, surge_aabb* out) {
  return guard("surge_world_compute_particle_aabb", [&] {
    const Aabb box = readable(world).particles().computeAabb();
    capi::out(out) = {capi::toC(box.lower), capi::toC(box.upper)};
  });
}

surge_status surge_world_get_collision_energy(surge_world_id world, double* out) {
  return guard("surge_world_get_collision_energy",
               [&] { capi::out(out) = readable(world).particles().collisionEnergy(); });
}

}  // extern "C"

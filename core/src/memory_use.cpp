// ParticleSystem::memoryUse: what each buffer of the system holds, grouped by what it is for.

#include <vector>

#include "surge/particle_system.h"
#include "system_state.h"

namespace surge {
namespace {

template <class T>
std::size_t bytes(const detail::AlignedArray<T>& a) {
  return a.capacity() * sizeof(T);
}
template <class T>
std::size_t bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

std::size_t bytes(const detail::ParticleStore& p) {
  return bytes(p.positionX) + bytes(p.positionY) + bytes(p.velocityX) + bytes(p.velocityY) + bytes(p.flags) +
         bytes(p.weight) + bytes(p.staticWeight) + bytes(p.group) + bytes(p.depth) + bytes(p.staticPressure) +
         bytes(p.slot) + bytes(p.color) + bytes(p.userData) + bytes(p.lifetime);
}

std::size_t bytes(const detail::CellKeys& k) { return bytes(k.narrow) + bytes(k.wide) + bytes(k.order); }

std::size_t bytes(const detail::ContactBuffer& c) {
  return bytes(c.a) + bytes(c.b) + bytes(c.weight) + bytes(c.normalX) + bytes(c.normalY) + bytes(c.wallBits);
}

std::size_t bytes(const detail::SearchHits& h) { return bytes(h.a) + bytes(h.b) + bytes(h.dx) + bytes(h.dy); }

std::size_t bytes(const detail::MaterialContacts& m) {
  return bytes(m.viscous) + bytes(m.powder) + bytes(m.repulsive) + bytes(m.tensile) + bytes(m.ejection) +
         bytes(m.rigid);
}

std::size_t bytes(const detail::ParticlePairs& p) {
  return bytes(p.a) + bytes(p.b) + bytes(p.flags) + bytes(p.strength) + bytes(p.restLength);
}

std::size_t bytes(const detail::ParticleTriads& t) {
  return bytes(t.a) + bytes(t.b) + bytes(t.c) + bytes(t.flags) + bytes(t.strength) + bytes(t.restAX) +
         bytes(t.restAY) + bytes(t.restBX) + bytes(t.restBY) + bytes(t.restCX) + bytes(t.restCY);
}

std::size_t bytes(const BodyContacts& c) {
  return bytes(c.particle) + bytes(c.body) + bytes(c.weight) + bytes(c.normalX) + bytes(c.normalY) + bytes(c.mass);
}

}  // namespace

std::vector<ParticleSystem::MemoryUse> ParticleSystem::memoryUse() const {
  const detail::SystemState& s = *state_;
  std::size_t contacts = 0, materials = 0, search = 0, solve = 0;
  for (const detail::ContactBuffer& c : s.tileContacts) contacts += bytes(c);
  for (const detail::MaterialContacts& m : s.tileMaterials) materials += bytes(m);
  for (const detail::SearchHits& h : s.workers.search) search += bytes(h);
  for (const detail::AlignedArray<float>& a : s.workers.solve) solve += bytes(a);
  std::size_t groups = bytes(s.groups);
  for (const detail::GroupRecord& g : s.groups) groups += bytes(g.memberSlots);
  const detail::ResortScratch& resort = s.sortCache.scratch;
  const detail::StuckCounts& stuck = s.stuck;
  const detail::ReactiveScratch& reactive = s.reactive;
  std::size_t rareStages = bytes(s.barrier.hits) + bytes(s.barrier.ranges) + bytes(s.barrier.rigidSums) +
                           bytes(s.barrier.rigidMotions) + bytes(reactive.reactiveIndices) + bytes(reactive.gathered) +
                           bytes(reactive.existingPairs) + bytes(reactive.newPairs) + bytes(reactive.existingTriads) +
                           bytes(reactive.near) + bytes(reactive.ranges) + bytes(reactive.x) + bytes(reactive.y) +
                           bytes(reactive.flags) + bytes(reactive.triads) + bytes(s.rigidDamping.rigidOf) +
                           bytes(s.rigidSums) + bytes(s.rigidMotions) +
                           bytes(s.rigidMotionsBefore) + bytes(s.depthScratch.groupWeight) + bytes(s.depthScratch.a) +
                           bytes(s.depthScratch.b) + bytes(s.depthScratch.step);
  return {
      {"particle arrays", bytes(s.particles)},
      {"spare particle arrays (reorder targets)", bytes(s.spare)},
      {"cell keys and sort order", bytes(s.keys)},
      {"radix sort scratch", s.sorter.reservedBytes()},
      {"incremental sort (last keys, scratch)", bytes(s.sortCache.previousKeys) + bytes(resort.stayKeys) +
                                                    bytes(resort.stayIndices) + bytes(resort.movedKeys) +
                                                    bytes(resort.movedIndices) + bytes(resort.sortedKeys) +
                                                    bytes(resort.chunks)},
      {"cold order", bytes(s.cold.order) + bytes(s.cold.spare)},
      {"contact buffers", contacts},
      {"contact search scratch", search},
      {"material contact lists", materials},
      {"solve arrays (velocity pairs, pressure, impulses, tension)",
       bytes(s.velocityPairs) + bytes(s.pressure) + solve + bytes(s.tensionX) + bytes(s.tensionY)},
      {"static pressure", bytes(s.staticPressure.sums) + bytes(s.staticPressure.next)},
      {"compaction and remapping", bytes(s.keep) + bytes(s.newIndexOfOld)},
      {"pairs and triads", bytes(s.pairs) + bytes(s.triads)},
      {"handles and groups", s.particleHandles.reservedBytes() + s.groupHandles.reservedBytes() + groups},
      {"per-slot records (rest offsets, stuck counts)",
       bytes(s.restOffsets) + bytes(stuck.contacts) + bytes(stuck.consecutive) + bytes(stuck.countedIn) +
           bytes(stuck.lastTouched) + bytes(stuck.candidates)},
      {"body contacts", bytes(s.bodyContacts)},
      {"query grid", bytes(s.queryIndex.keys)},
      {"events", bytes(s.touchingParticles) + bytes(s.particleContactsBegun) + bytes(s.particleContactsEnded) +
                     bytes(s.destructionEvents) + bytes(s.pendingForces)},
      {"scratch of the rarer stages", rareStages},
  };
}

}  // namespace surge

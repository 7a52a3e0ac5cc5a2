// Public API of ParticleSystem: validation, creation, destruction, access. Every call that
// can fail checks all of its input before it changes anything.

#include "surge/particle_system.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>
#include <utility>

#include "shape_fill.h"
#include "surge/limits.h"
#include "system_state.h"

namespace surge {

using detail::kNoGroup;
using detail::kNoIndex;
using detail::SystemState;

namespace {

[[noreturn]] void fail(ErrorCode code, const std::string& message) { throw Error(code, message); }

void checkFlags(std::uint32_t flags, const char* where) {
  if ((flags & ~kAllParticleFlags) != 0)
    fail(ErrorCode::kInvalidArgument, std::string(where) + ": unknown particle flag bits");
}

// Barrier particles act in pairs, and only createGroup makes pairs: a lone barrier
// particle would be water that says it is a barrier.
void checkNoNewBarrier(std::uint32_t flags, std::uint32_t had, const char* where) {
  if ((flags & kBarrierParticle) && !(had & kBarrierParticle))
    fail(ErrorCode::kInvalidArgument, std::string(where) +
                                          ": kBarrierParticle acts only between paired particles, which createGroup "
                                          "makes; a lone barrier particle would act as plain water");
}

// A reactive particle that cannot be connected would lose the flag and make nothing.
void checkReactiveConnects(std::uint32_t flags, bool rigidGroup, const char* where) {
  if ((flags & kReactiveParticle) && !(flags & detail::kConnectableFlags) && !rigidGroup)
    fail(ErrorCode::kInvalidArgument,
         std::string(where) + ": kReactiveParticle needs kSpringParticle, kElasticParticle or kWallParticle, or a "
                              "rigid group, to be connected (LiquidFun's rule); it would make nothing");
}

// The pairs (springs, barriers) among a new group's points, indexed from 0 and made before
// any particle exists, so a barrier group that would get none is refused before it changes
// anything.
detail::ParticlePairs groupPairs(const std::vector<Vec2>& points, std::uint32_t flags, float strength, float diameter) {
  detail::ParticlePairs pairs;
  if (!(flags & detail::kPairFlags)) return pairs;
  std::vector<float> x(points.size()), y(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) x[k] = points[k].x, y[k] = points[k].y;
  const std::vector<std::uint32_t> allFlags(points.size(), flags);
  if (!detail::appendPairs(x.data(), y.data(), allFlags.data(), {0, static_cast<std::uint32_t>(points.size()), strength},
                           diameter, detail::kPairFlags, pairs, detail::kMaxPairsPerParticle))
    fail(ErrorCode::kInvalidArgument,
         "createGroup: a particle would be paired (spring or barrier) with more than " +
             std::to_string(detail::kMaxPairsPerParticle) +
             " others closer than a diameter; the points are packed too densely (a square lattice at a stride of "
             "at least 0.34 diameters stays within the bound)");
  if ((flags & kBarrierParticle) && pairs.size() == 0)
    fail(ErrorCode::kInvalidArgument,
         "createGroup: kBarrierParticle: no two of the group's particles are closer than a diameter, so none is "
         "paired (a stride below the diameter pairs neighbours); unpaired they would act as plain water");
  return pairs;
}

void checkLifetime(float lifetime, const char* where) {
  if (!std::isfinite(lifetime) || lifetime < 0.0f)
    fail(ErrorCode::kInvalidArgument, std::string(where) + ": lifetime must be finite and >= 0");
}

float gridExtentMetres(float radius) { return kGridExtent * 2.0f * radius; }

bool withinGrid(const SystemState& s, Vec2 p) {
  const float extent = gridExtentMetres(s.def.radius);
  return std::fabs(p.x) <= extent && std::fabs(p.y) <= extent;  // False for NaN too.
}

bool speedAllowed(Vec2 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::hypot(double{v.x}, double{v.y}) <= kMaxSpeed;
}

constexpr const char* kPositionRule = " must be finite and within kGridExtent (2^30) diameters of the origin on each axis";
constexpr const char* kVelocityRule = " must be finite and at most kMaxSpeed (1e8 m/s)";

void checkPosition(const SystemState& s, Vec2 p, const char* what) {
  if (!withinGrid(s, p)) fail(ErrorCode::kInvalidArgument, std::string(what) + kPositionRule);
}

void checkVelocity(Vec2 v, const char* what) {
  if (!speedAllowed(v)) fail(ErrorCode::kInvalidArgument, std::string(what) + kVelocityRule);
}

void checkNotStepping(const SystemState& s) {
  if (s.stepping) fail(ErrorCode::kInvalidState, "ParticleSystem: not allowed during a step");
}

std::uint32_t findParticle(const SystemState& s, ParticleHandle h) {
  const std::uint32_t index = s.particleHandles.find(h.slot, h.generation);
  if (index == kNoIndex) fail(ErrorCode::kInvalidHandle, "invalid or stale particle handle");
  return index;
}

std::uint32_t findGroup(const SystemState& s, GroupHandle g) {
  const std::uint32_t index = s.groupHandles.find(g.slot, g.generation);
  if (index == kNoIndex || !s.groups[index].alive) fail(ErrorCode::kInvalidHandle, "invalid or stale group handle");
  return index;
}

std::size_t capacityOf(const SystemState& s) { return s.def.maxCount == 0 ? kMaxParticleCount : s.def.maxCount; }

void checkCapacity(const SystemState& s, std::size_t extra) {
  const std::size_t limit = capacityOf(s);
  if (s.particles.size() + extra > limit)
    fail(ErrorCode::kCapacityExceeded, "particle capacity exceeded: " + std::to_string(s.particles.size()) + " + " +
                                           std::to_string(extra) + " > " + std::to_string(limit));
}

float quantisedLifetime(const SystemState& s, float lifetime) {
  if (lifetime <= 0.0f) return std::numeric_limits<float>::infinity();
  const float g = s.def.lifetimeGranularity;
  return std::max(g, std::ceil(lifetime / g) * g);
}

// Appends already-validated particles; returns the first new index.
// What is kept per handle slot starts afresh for a new particle (slots are reused).
void resetSlotRecords(SystemState& s, std::uint32_t slot) {
  if (s.restOffsets.size() <= slot) s.restOffsets.resize(s.particleHandles.slotCount());
  s.restOffsets[slot] = {};
  detail::StuckCounts& stuck = s.stuck;
  if (slot < stuck.contacts.size())
    stuck.contacts[slot] = 0, stuck.consecutive[slot] = 0, stuck.countedIn[slot] = 0, stuck.lastTouched[slot] = 0;
}

std::size_t appendParticles(SystemState& s, std::size_t n, std::uint32_t flags, Color color, std::uintptr_t userData,
                            float lifetime, std::int32_t group) {
  detail::ParticleStore& p = s.particles;
  s.particleHandles.reserve(s.particleHandles.slotCount() + n);
  if (n > 0) detail::invalidateCaches(s, detail::Change::kParticlesAdded);
  const std::size_t first = p.grow(n);
  const float life = quantisedLifetime(s, lifetime);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = first + k;
    p.flags[i] = flags;
    p.weight[i] = 0.0f;
    p.color[i] = color;
    p.userData[i] = userData;
    p.lifetime[i] = life;
    p.group[i] = group;
    p.depth[i] = 0.0f;
    p.staticPressure[i] = 0.0f;
    p.slot[i] = s.particleHandles.acquire(static_cast<std::uint32_t>(i));
    resetSlotRecords(s, p.slot[i]);
  }
  if (std::isfinite(life)) s.finiteLifetimeCount += static_cast<std::uint32_t>(n);
  if (group != kNoGroup) {
    detail::GroupRecord& record = s.groups[static_cast<std::size_t>(group)];
    for (std::size_t k = 0; k < n; ++k) record.memberSlots.push_back(p.slot[first + k]);
    record.depthStale = true;
  }
  return first;
}

ParticleHandle handleOfSlot(const SystemState& s, std::uint32_t slot) {
  return {slot, s.particleHandles.generation(slot)};
}

std::int32_t groupSlotOf(const SystemState& s, GroupHandle g) {
  if (g == GroupHandle{}) return kNoGroup;
  return static_cast<std::int32_t>(findGroup(s, g));
}

Transform groupFrame(const SystemState& s, std::int32_t slot) {
  const detail::GroupRecord& g = s.groups[static_cast<std::size_t>(slot)];
  return {{static_cast<float>(g.frameX), static_cast<float>(g.frameY)}, static_cast<float>(g.frameAngle)};
}

bool isRigidGroup(const SystemState& s, std::int32_t slot) {
  return slot != kNoGroup && (s.groups[static_cast<std::size_t>(slot)].groupFlags & kRigidParticleGroup);
}

}  // namespace

namespace detail {

std::uint32_t removeParticles(SystemState& s, std::span<const std::uint8_t> keep) {
  ParticleStore& p = s.particles;
  std::uint32_t removed = 0;
  bool groupsTouched = false;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (keep[i]) continue;
    ++removed;
    if (p.flags[i] & kDestructionListenerParticle) {
      const ParticleHandle gone{p.slot[i], s.particleHandles.generation(p.slot[i])};
      s.destructionEvents.push_back({gone, p.userData[i], {p.positionX[i], p.positionY[i]}});
    }
    s.particleHandles.release(p.slot[i]);
    if (std::isfinite(p.lifetime[i])) --s.finiteLifetimeCount;
    groupsTouched |= p.group[i] != kNoGroup;
  }
  if (removed == 0) return 0;
  invalidateCaches(s, Change::kParticlesRemoved);
  if (s.pairs.size() != 0 || s.triads.size() != 0) {
    // Pairs and triads follow the survivors and lose the removed.
    s.newIndexOfOld.resize(keep.size());
    std::uint32_t next = 0;
    for (std::size_t i = 0; i < keep.size(); ++i) s.newIndexOfOld[i] = keep[i] ? next++ : kRemovedIndex;
    remapPairs(s.pairs, s.newIndexOfOld.span());
    remapTriads(s.triads, s.newIndexOfOld.span());
  }
  p.compact(keep);
  for (std::size_t i = 0; i < p.size(); ++i) s.particleHandles.setIndex(p.slot[i], static_cast<std::uint32_t>(i));
  if (groupsTouched) {
    for (std::size_t g = 0; g < s.groups.size(); ++g) {
      GroupRecord& group = s.groups[g];
      if (!group.alive) continue;
      const std::size_t before = group.memberSlots.size();
      std::erase_if(group.memberSlots, [&](std::uint32_t slot) {
        return s.particleHandles.find(slot, s.particleHandles.generation(slot)) == kNoIndex;
      });
      if (group.memberSlots.size() != before) group.depthStale = true;  // Its surface may have changed.
      if (group.memberSlots.empty() && !(group.groupFlags & kParticleGroupCanBeEmpty)) {
        group.alive = false;
        s.groupHandles.release(static_cast<std::uint32_t>(g));
        --s.liveGroupCount;
      }
    }
  }
  return removed;
}

}  // namespace detail

ParticleSystem::ParticleSystem(const ParticleSystemDef& def) {
  validate(def);
  state_ = std::make_unique<SystemState>(def);
}

ParticleSystem::~ParticleSystem() = default;
ParticleSystem::ParticleSystem(ParticleSystem&&) noexcept = default;
ParticleSystem& ParticleSystem::operator=(ParticleSystem&&) noexcept = default;

const ParticleSystemDef& ParticleSystem::def() const { return state_->def; }

ParticleHandle ParticleSystem::createParticle(const ParticleDef& def) {
  SystemState& s = *state_;
  checkNotStepping(s);
  checkFlags(def.flags, "createParticle");
  checkNoNewBarrier(def.flags, 0, "createParticle");
  checkPosition(s, def.position, "createParticle: position");
  checkVelocity(def.velocity, "createParticle: velocity");
  checkLifetime(def.lifetime, "createParticle");
  const std::int32_t group = groupSlotOf(s, def.group);
  checkReactiveConnects(def.flags, isRigidGroup(s, group), "createParticle");
  checkCapacity(s, 1);
  const std::size_t i = appendParticles(s, 1, def.flags, def.color, def.userData, def.lifetime, group);
  s.particles.positionX[i] = def.position.x, s.particles.positionY[i] = def.position.y;
  if (group != kNoGroup) s.restOffsets[s.particles.slot[i]] = groupFrame(s, group).applyInverse(def.position);
  s.particles.velocityX[i] = def.velocity.x, s.particles.velocityY[i] = def.velocity.y;
  return handleOfSlot(s, s.particles.slot[i]);
}

void ParticleSystem::createParticles(const ParticleBatchDef& def, std::span<ParticleHandle> handlesOut) {
  SystemState& s = *state_;
  checkNotStepping(s);
  checkFlags(def.flags, "createParticles");
  checkNoNewBarrier(def.flags, 0, "createParticles");
  checkLifetime(def.lifetime, "createParticles");
  const std::size_t n = def.positions.size();
  if (!def.velocities.empty() && def.velocities.size() != n)
    fail(ErrorCode::kInvalidArgument, "createParticles: velocities must be empty or one per position");
  if (!handlesOut.empty() && handlesOut.size() != n)
    fail(ErrorCode::kInvalidArgument, "createParticles: handlesOut must be empty or one per position");
  for (std::size_t k = 0; k < n; ++k) {
    if (!withinGrid(s, def.positions[k]))
      fail(ErrorCode::kInvalidArgument, "createParticles: position " + std::to_string(k) + kPositionRule);
    if (!def.velocities.empty() && !speedAllowed(def.velocities[k]))
      fail(ErrorCode::kInvalidArgument, "createParticles: velocity " + std::to_string(k) + kVelocityRule);
  }
  const std::int32_t group = groupSlotOf(s, def.group);
  checkReactiveConnects(def.flags, isRigidGroup(s, group), "createParticles");
  checkCapacity(s, n);
  const std::size_t first = appendParticles(s, n, def.flags, def.color, def.userData, def.lifetime, group);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = first + k;
    s.particles.positionX[i] = def.positions[k].x, s.particles.positionY[i] = def.positions[k].y;
    if (group != kNoGroup) s.restOffsets[s.particles.slot[i]] = groupFrame(s, group).applyInverse(def.positions[k]);
    const Vec2 v = def.velocities.empty() ? Vec2{} : def.velocities[k];
    s.particles.velocityX[i] = v.x, s.particles.velocityY[i] = v.y;
    if (!handlesOut.empty()) handlesOut[k] = handleOfSlot(s, s.particles.slot[i]);
  }
}

GroupHandle ParticleSystem::createGroup(const ParticleGroupDef& def) {
  SystemState& s = *state_;
  checkNotStepping(s);
  checkFlags(def.flags, "createGroup");
  if ((def.groupFlags & ~kAllGroupFlags) != 0)
    fail(ErrorCode::kInvalidArgument, "createGroup: unknown group flag bits");
  checkReactiveConnects(def.flags, (def.groupFlags & kRigidParticleGroup) != 0, "createGroup");
  if ((def.flags & kBarrierParticle) && !(def.flags & detail::kConnectableFlags) &&
      !(def.groupFlags & kRigidParticleGroup))
    fail(ErrorCode::kInvalidArgument,
         "createGroup: kBarrierParticle needs kSpringParticle, kElasticParticle or kWallParticle, or a rigid group, "
         "for its particles to be paired (LiquidFun's rule); unpaired they would act as plain water");
  checkLifetime(def.lifetime, "createGroup");
  if (!isFinite(def.position) || !std::isfinite(def.angle) || !isFinite(def.linearVelocity) ||
      !std::isfinite(def.angularVelocity))
    fail(ErrorCode::kInvalidArgument, "createGroup: position, angle and velocities must be finite");
  if (!(def.strength >= 0.0f && def.strength <= kMaxStrength))
    fail(ErrorCode::kInvalidArgument, "createGroup: strength must be within [0, 1e4] (kMaxStrength)");
  if (!std::isfinite(def.stride) || def.stride < 0.0f)
    fail(ErrorCode::kInvalidArgument, "createGroup: stride must be finite and >= 0");
  const Transform xf{def.position, def.angle};
  std::vector<Vec2> points;
  if (def.shape != nullptr) {
    validateShape(*def.shape);
    const float stride = def.stride > 0.0f ? def.stride : 0.75f * 2.0f * s.def.radius;
    // Refused before the points exist when they would not fit (a huge shape would otherwise
    // allocate up to kMaxFillPoints points only to be refused).
    const std::size_t limit = capacityOf(s);
    const std::size_t room = limit > s.particles.size() ? limit - s.particles.size() : 0;
    if (room < kMaxFillPoints && !detail::fillShapeAtMost(*def.shape, xf, stride, room, points)) {
      fail(ErrorCode::kCapacityExceeded, "particle capacity exceeded: " + std::to_string(s.particles.size()) +
                                             " + the group's points > " + std::to_string(limit));
    }
    if (room >= kMaxFillPoints) fillShape(*def.shape, xf, stride, points);
  } else {
    points.reserve(def.positions.size());
    for (std::size_t k = 0; k < def.positions.size(); ++k) {
      if (!isFinite(def.positions[k]))
        fail(ErrorCode::kInvalidArgument, "createGroup: position " + std::to_string(k) + " is not finite");
      points.push_back(xf.apply(def.positions[k]));
    }
  }
  checkCapacity(s, points.size());
  const detail::ParticlePairs pairs = groupPairs(points, def.flags, def.strength, 2.0f * s.def.radius);
  // Velocities from the group's rigid motion about its origin.
  std::vector<Vec2> velocities(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!withinGrid(s, points[k])) fail(ErrorCode::kInvalidArgument, std::string("createGroup: a particle position") + kPositionRule);
    const Vec2 r = points[k] - def.position;
    velocities[k] = def.linearVelocity + Vec2{-def.angularVelocity * r.y, def.angularVelocity * r.x};
    if (!speedAllowed(velocities[k]))
      fail(ErrorCode::kInvalidArgument, std::string("createGroup: a particle velocity (linear + angular x offset)") + kVelocityRule);
  }

  const std::uint32_t slot = s.groupHandles.acquire(0);
  if (slot >= s.groups.size()) s.groups.resize(slot + 1);
  s.groupHandles.setIndex(slot, slot);
  detail::GroupRecord& group = s.groups[slot];
  group = detail::GroupRecord{def.flags, def.groupFlags, def.strength, def.userData, {}, true};
  group.frameX = def.position.x, group.frameY = def.position.y, group.frameAngle = def.angle;
  ++s.liveGroupCount;
  const std::size_t first = appendParticles(s, points.size(), def.flags, def.color, def.userData, def.lifetime,
                                            static_cast<std::int32_t>(slot));
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::size_t i = first + k;
    s.particles.positionX[i] = points[k].x, s.particles.positionY[i] = points[k].y;
    s.particles.velocityX[i] = velocities[k].x, s.particles.velocityY[i] = velocities[k].y;
    s.restOffsets[s.particles.slot[i]] = xf.applyInverse(points[k]);
  }
  // Springs and elastic triads join the new particles as they were created.
  const detail::GroupRange range{static_cast<std::uint32_t>(first), static_cast<std::uint32_t>(points.size()),
                                 def.strength};
  const float diameter = 2.0f * s.def.radius;
  const std::size_t linksBefore = s.pairs.size() + s.triads.size();
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    s.pairs.a.push_back(range.first + pairs.a[k]), s.pairs.b.push_back(range.first + pairs.b[k]);
    s.pairs.flags.push_back(pairs.flags[k]), s.pairs.strength.push_back(pairs.strength[k]);
    s.pairs.restLength.push_back(pairs.restLength[k]);
  }
  if (def.flags & kElasticParticle)
    detail::appendElasticTriads(s.particles.positionX.data(), s.particles.positionY.data(),
                                s.particles.flags.data(), range, detail::kMaxTriadDiameters * diameter, s.triads);
  if (s.pairs.size() + s.triads.size() != linksBefore) ++s.linksAdded;  // A group of water adds none.
  return {slot, s.groupHandles.generation(slot)};
}

void ParticleSystem::destroyParticle(ParticleHandle handle) {
  SystemState& s = *state_;
  checkNotStepping(s);
  s.particles.flags[findParticle(s, handle)] |= kZombieParticle;
  s.sleep.wakeUp();  // The next step removes it.
}

std::uint32_t ParticleSystem::destroyParticlesInShape(const Shape& shape, const Transform& transform) {
  SystemState& s = *state_;
  checkNotStepping(s);
  validateShape(shape);
  if (!isFinite(transform.position) || !std::isfinite(transform.angle))
    fail(ErrorCode::kInvalidArgument, "destroyParticlesInShape: transform must be finite");
  const std::size_t n = s.particles.size();
  s.keep.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p{s.particles.positionX[i], s.particles.positionY[i]};
    s.keep[i] = shapeContains(shape, transform, p) ? 0 : 1;
  }
  return detail::removeParticles(s, s.keep.span());
}

void ParticleSystem::destroyGroup(GroupHandle group) {
  SystemState& s = *state_;
  checkNotStepping(s);
  const std::int32_t slot = static_cast<std::int32_t>(findGroup(s, group));
  const std::size_t n = s.particles.size();
  s.keep.resize(n);
  for (std::size_t i = 0; i < n; ++i) s.keep[i] = s.particles.group[i] == slot ? 0 : 1;
  detail::removeParticles(s, s.keep.span());
  detail::GroupRecord& record = s.groups[static_cast<std::size_t>(slot)];
  if (record.alive) {  // A can-be-empty group, or one that had no particles.
    record.alive = false;
    record.memberSlots.clear();
    s.groupHandles.release(static_cast<std::uint32_t>(slot));
    --s.liveGroupCount;
  }
}

std::uint32_t ParticleSystem::particleCount() const { return static_cast<std::uint32_t>(state_->particles.size()); }
std::uint32_t ParticleSystem::groupCount() const { return state_->liveGroupCount; }

bool ParticleSystem::isValid(ParticleHandle handle) const {
  return state_->particleHandles.find(handle.slot, handle.generation) != kNoIndex;
}

bool ParticleSystem::isValid(GroupHandle group) const {
  const std::uint32_t index = state_->groupHandles.find(group.slot, group.generation);
  return index != kNoIndex && state_->groups[index].alive;
}

std::uint32_t ParticleSystem::indexOf(ParticleHandle handle) const { return findParticle(*state_, handle); }

ParticleHandle ParticleSystem::handleAt(std::uint32_t index) const {
  if (index >= state_->particles.size()) fail(ErrorCode::kInvalidArgument, "handleAt: index out of range");
  return handleOfSlot(*state_, state_->particles.slot[index]);
}

std::span<const float> ParticleSystem::positionX() const { return state_->particles.positionX.span(); }
std::span<const float> ParticleSystem::positionY() const { return state_->particles.positionY.span(); }
std::span<const float> ParticleSystem::velocityX() const { return state_->particles.velocityX.span(); }
std::span<const float> ParticleSystem::velocityY() const { return state_->particles.velocityY.span(); }
std::span<const std::uint32_t> ParticleSystem::flags() const { return state_->particles.flags.span(); }
std::span<const float> ParticleSystem::weights() const { return state_->particles.weight.span(); }
std::span<const Color> ParticleSystem::colors() const { return state_->particles.color.span(); }
std::span<const std::uintptr_t> ParticleSystem::userData() const { return state_->particles.userData.span(); }
std::span<const std::int32_t> ParticleSystem::groupSlots() const { return state_->particles.group.span(); }

Vec2 ParticleSystem::position(ParticleHandle handle) const {
  const std::uint32_t i = findParticle(*state_, handle);
  return {state_->particles.positionX[i], state_->particles.positionY[i]};
}

Vec2 ParticleSystem::velocity(ParticleHandle handle) const {
  const std::uint32_t i = findParticle(*state_, handle);
  return {state_->particles.velocityX[i], state_->particles.velocityY[i]};
}

void ParticleSystem::setPosition(ParticleHandle handle, Vec2 position) {
  checkNotStepping(*state_);
  checkPosition(*state_, position, "setPosition: position");
  const std::uint32_t i = findParticle(*state_, handle);
  state_->particles.positionX[i] = position.x, state_->particles.positionY[i] = position.y;
  detail::invalidateCaches(*state_, detail::Change::kPositionsSet);
}

void ParticleSystem::setVelocity(ParticleHandle handle, Vec2 velocity) {
  checkNotStepping(*state_);
  checkVelocity(velocity, "setVelocity: velocity");
  const std::uint32_t i = findParticle(*state_, handle);
  state_->particles.velocityX[i] = velocity.x, state_->particles.velocityY[i] = velocity.y;
  state_->sleep.wakeUp();
}

void ParticleSystem::setFlags(ParticleHandle handle, std::uint32_t flags) {
  checkNotStepping(*state_);
  checkFlags(flags, "setFlags");
  const std::uint32_t i = findParticle(*state_, handle);
  checkNoNewBarrier(flags, state_->particles.flags[i], "setFlags");
  checkReactiveConnects(flags, isRigidGroup(*state_, state_->particles.group[i]), "setFlags");
  state_->particles.flags[i] = flags;
  detail::invalidateCaches(*state_, detail::Change::kFlagsSet);
}

float ParticleSystem::lifetime(ParticleHandle handle) const {
  const float life = state_->particles.lifetime[findParticle(*state_, handle)];
  return std::isfinite(life) ? life : 0.0f;
}

ParticleGroupInfo ParticleSystem::groupInfo(GroupHandle group) const {
  const SystemState& s = *state_;
  const detail::GroupRecord& g = s.groups[findGroup(s, group)];
  ParticleGroupInfo info;
  info.flags = g.flags, info.groupFlags = g.groupFlags, info.strength = g.strength, info.userData = g.userData;
  info.count = static_cast<std::uint32_t>(g.memberSlots.size());
  info.position = {static_cast<float>(g.frameX), static_cast<float>(g.frameY)};
  info.angle = static_cast<float>(std::atan2(std::sin(g.frameAngle), std::cos(g.frameAngle)));
  // LiquidFun's group statistics, in double over the members.
  double n = 0, x = 0, y = 0, vx = 0, vy = 0, cross = 0, squares = 0;
  for (std::uint32_t slot : g.memberSlots) {
    const std::uint32_t i = s.particleHandles.indexOf(slot);
    const double px = s.particles.positionX[i], py = s.particles.positionY[i];
    const double qx = s.particles.velocityX[i], qy = s.particles.velocityY[i];
    n += 1, x += px, y += py, vx += qx, vy += qy, cross += px * qy - py * qx, squares += px * px + py * py;
  }
  if (n == 0) return info;
  const double stride = 0.75 * 2.0 * s.def.radius;
  const double m = s.def.density * stride * stride;
  const double cx = x / n, cy = y / n, cvx = vx / n, cvy = vy / n;
  const double unitInertia = squares - n * (cx * cx + cy * cy);
  const double unitMomentum = cross - n * (cx * cvy - cy * cvx);
  info.mass = static_cast<float>(m * n);
  info.inertia = static_cast<float>(m * unitInertia);
  info.center = {static_cast<float>(cx), static_cast<float>(cy)};
  info.linearVelocity = {static_cast<float>(cvx), static_cast<float>(cvy)};
  info.angularVelocity = unitInertia > 0 ? static_cast<float>(unitMomentum / unitInertia) : 0.0f;
  return info;
}

std::span<const ParticleSystem::ParticleContactEvent> ParticleSystem::particleContactsBegun() const {
  return state_->particleContactsBegun;
}

std::span<const ParticleSystem::ParticleContactEvent> ParticleSystem::particleContactsEnded() const {
  return state_->particleContactsEnded;
}

Vec2 ParticleSystem::restOffset(ParticleHandle handle) const {
  const SystemState& s = *state_;
  findParticle(s, handle);  // Throws for a stale handle.
  return handle.slot < s.restOffsets.size() ? s.restOffsets[handle.slot] : Vec2{};
}

void ParticleSystem::setParticleContactFilter(ParticleContactFilter filter) {
  detail::requireBetweenSteps(*state_, "setParticleContactFilter");
  state_->particleContactFilter = std::move(filter);
  state_->sleep.wakeUp();  // It may drop contacts that held particles up.
}

void ParticleSystem::setStuckThreshold(std::int32_t substeps) {
  detail::requireBetweenSteps(*state_, "setStuckThreshold");
  if (substeps < 0) fail(ErrorCode::kInvalidArgument, "setStuckThreshold: substeps must be >= 0");
  state_->stuck.threshold = substeps;
  state_->sleep.wakeUp();  // Its candidates are counted in the substeps to come.
  if (substeps == 0) state_->stuck.candidates.clear();
}

std::span<const ParticleHandle> ParticleSystem::stuckCandidates() const { return state_->stuck.candidates; }

std::vector<ParticleSystem::DestructionEvent> ParticleSystem::takeDestructionEvents() {
  checkNotStepping(*state_);
  return std::exchange(state_->destructionEvents, {});
}

std::vector<ParticleHandle> ParticleSystem::groupParticles(GroupHandle group) const {
  const detail::GroupRecord& g = state_->groups[findGroup(*state_, group)];
  std::vector<ParticleHandle> handles;
  handles.reserve(g.memberSlots.size());
  for (std::uint32_t slot : g.memberSlots) handles.push_back(handleOfSlot(*state_, slot));
  return handles;
}

namespace {

float particleMassOf(const ParticleSystemDef& def) {
  const float stride = 0.75f * 2.0f * def.radius;
  return def.density * stride * stride;
}

// Finite, and per particle within the bound, in double (a finite float product can overflow).
void checkShare(Vec2 value, std::size_t sharers, float mass, double bound, const char* what, const char* rule) {
  const double perParticle = std::hypot(double{value.x}, double{value.y}) / (double(sharers) * mass);
  if (!isFinite(value) || perParticle > bound) fail(ErrorCode::kInvalidArgument, std::string(what) + rule);
}

constexpr const char* kForceRule = " must be finite, and at most kMaxAcceleration (1e8 m/s^2) x mass per particle";
constexpr const char* kImpulseRule = " must be finite, and at most kMaxSpeed (1e8 m/s) x mass per particle";

// The indices of the movable particles among `handles` (all checked before any is used).
std::vector<std::uint32_t> movableIndices(const SystemState& s, std::span<const ParticleHandle> handles) {
  std::vector<std::uint32_t> indices;
  indices.reserve(handles.size());
  for (const ParticleHandle h : handles) {
    const std::uint32_t i = findParticle(s, h);
    if (!(s.particles.flags[i] & kWallParticle)) indices.push_back(i);
  }
  return indices;
}

void addForces(SystemState& s, std::span<const std::uint32_t> indices, Vec2 force) {
  if (indices.empty()) return;
  s.sleep.wakeUp();
  const float share = 1.0f / static_cast<float>(indices.size());
  for (const std::uint32_t i : indices) {
    const std::uint32_t slot = s.particles.slot[i];
    s.pendingForces.push_back({slot, s.particleHandles.generation(slot), {force.x * share, force.y * share}});
  }
}

void addImpulses(SystemState& s, std::span<const std::uint32_t> indices, Vec2 impulse) {
  if (indices.empty()) return;
  s.sleep.wakeUp();
  const float perMass = 1.0f / (static_cast<float>(indices.size()) * particleMassOf(s.def));
  for (const std::uint32_t i : indices) {
    s.particles.velocityX[i] += impulse.x * perMass;
    s.particles.velocityY[i] += impulse.y * perMass;
  }
}

}  // namespace

void ParticleSystem::applyForce(ParticleHandle particle, Vec2 force) { applyForce(std::span(&particle, 1), force); }

void ParticleSystem::applyForce(std::span<const ParticleHandle> particles, Vec2 force) {
  SystemState& s = *state_;
  checkNotStepping(s);
  const std::vector<std::uint32_t> indices = movableIndices(s, particles);
  checkShare(force, std::max<std::size_t>(indices.size(), 1), particleMassOf(s.def), kMaxAcceleration, "applyForce: force",
             kForceRule);
  addForces(s, indices, force);
}

void ParticleSystem::applyForce(GroupHandle group, Vec2 force) {
  checkNotStepping(*state_);
  const std::vector<ParticleHandle> members = groupParticles(group);
  applyForce(std::span<const ParticleHandle>(members), force);
}

void ParticleSystem::applyLinearImpulse(ParticleHandle particle, Vec2 impulse) {
  applyLinearImpulse(std::span(&particle, 1), impulse);
}

void ParticleSystem::applyLinearImpulse(std::span<const ParticleHandle> particles, Vec2 impulse) {
  SystemState& s = *state_;
  checkNotStepping(s);
  const std::vector<std::uint32_t> indices = movableIndices(s, particles);
  checkShare(impulse, std::max<std::size_t>(indices.size(), 1), particleMassOf(s.def), kMaxSpeed,
             "applyLinearImpulse: impulse", kImpulseRule);
  addImpulses(s, indices, impulse);
}

void ParticleSystem::applyLinearImpulse(GroupHandle group, Vec2 impulse) {
  checkNotStepping(*state_);
  const std::vector<ParticleHandle> members = groupParticles(group);
  applyLinearImpulse(std::span<const ParticleHandle>(members), impulse);
}

void ParticleSystem::setPaused(bool paused) {
  checkNotStepping(*state_);
  state_->paused = paused;
}

bool ParticleSystem::paused() const { return state_->paused; }

bool ParticleSystem::asleep() const { return state_->sleep.asleep; }

void ParticleSystem::wake() {
  checkNotStepping(*state_);
  state_->sleep.wakeUp();
}

ParticleSystem::ContactList ParticleSystem::contacts() const {
  ContactList list;
  const SystemState& s = *state_;
  for (std::size_t t = 0; t < s.tiles.size(); ++t) {
    const detail::ContactBuffer& c = s.tileContacts[t];
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (detail::isPaddingContact(c.a[k], c.b[k])) continue;
      list.a.push_back(c.a[k]), list.b.push_back(c.b[k]), list.weight.push_back(c.weight[k]);
      list.normalX.push_back(c.normalX[k]), list.normalY.push_back(c.normalY[k]);
    }
  }
  return list;
}

ParticleSystem::PairView ParticleSystem::pairs() const {
  const detail::ParticlePairs& p = state_->pairs;
  return {p.a.span(), p.b.span(), p.restLength.span(), p.strength.span()};
}

ParticleSystem::TriadView ParticleSystem::triads() const {
  const detail::ParticleTriads& t = state_->triads;
  return {t.a.span(), t.b.span(), t.c.span(), t.strength.span()};
}

void ParticleSystem::step(float timeStep, std::int32_t particleIterations) {
  SystemState& s = *state_;
  checkNotStepping(s);
  static_assert(kMinTimeStep == 1e-6f && kMaxTimeStep == 1e3f, "the message below names the limits");
  if (!(timeStep == 0.0f || (timeStep >= kMinTimeStep && timeStep <= kMaxTimeStep)))
    fail(ErrorCode::kInvalidArgument, "step: timeStep must be 0 or within [1e-6, 1e3] s (kMinTimeStep, kMaxTimeStep)");
  if (particleIterations < 0 || particleIterations > 1024)
    fail(ErrorCode::kInvalidArgument, "step: particleIterations must be in [0, 1024]");
  if (timeStep == 0.0f || s.paused) return;  // LiquidFun: a zero step or a paused system does nothing.
  const std::int32_t iterations = particleIterations > 0
                                      ? particleIterations
                                      : recommendedParticleIterations(s.def.gravity, s.def.radius, timeStep);
  s.stepping = true;
  try {
    detail::runStep(s, timeStep, iterations);
  } catch (...) {
    s.stepping = false;
    throw;
  }
  s.stepping = false;
}

const StepProfile& ParticleSystem::profile() const { return state_->profile; }

void ParticleSystem::setBodyCoupling(BodyCoupling* coupling) {
  checkNotStepping(*state_);
  state_->coupling = coupling;
  state_->bodyContacts.clear();
  state_->sleep.wakeUp();
}

BodyCoupling* ParticleSystem::bodyCoupling() const { return state_->coupling; }

void ParticleSystem::setThreadCount(std::int32_t threads) {
  checkNotStepping(*state_);
  if (threads < 1 || threads > 256) fail(ErrorCode::kInvalidArgument, "setThreadCount: must be in [1, 256]");
  state_->executor.setThreadCount(threads);
  state_->def.threadCount = threads;
}

std::int32_t ParticleSystem::threadCount() const { return state_->def.threadCount; }

namespace {

// Applies a change to a copy of the def, validates it, and only then keeps it.
template <class Edit>
void updateDef(SystemState& s, Edit edit) {
  checkNotStepping(s);
  ParticleSystemDef def = s.def;
  edit(def);
  validate(def);
  s.def = def;
  detail::invalidateCaches(s, detail::Change::kSettingsSet);
}

}  // namespace

void ParticleSystem::setRadius(float radius) {
  SystemState& s = *state_;
  // The grid's extent is in diameters: a smaller radius must still hold every particle.
  if (radius >= kMinRadius && radius <= kMaxRadius) {
    const float extent = gridExtentMetres(radius);
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
      if (std::fabs(s.particles.positionX[i]) > extent || std::fabs(s.particles.positionY[i]) > extent)
        fail(ErrorCode::kInvalidArgument,
             "setRadius: particle " + std::to_string(i) + " would lie beyond kGridExtent (2^30) diameters");
    }
  }
  updateDef(s, [&](ParticleSystemDef& d) { d.radius = radius; });
}

void ParticleSystem::setDamping(float dampingStrength) {
  updateDef(*state_, [&](ParticleSystemDef& d) { d.dampingStrength = dampingStrength; });
}

void ParticleSystem::setGravityScale(float gravityScale) {
  updateDef(*state_, [&](ParticleSystemDef& d) { d.gravityScale = gravityScale; });
}

void ParticleSystem::setDensity(float density) {
  updateDef(*state_, [&](ParticleSystemDef& d) { d.density = density; });
}

void ParticleSystem::setStaticPressureIterations(std::int32_t iterations) {
  updateDef(*state_, [&](ParticleSystemDef& d) { d.staticPressureIterations = iterations; });
}

void ParticleSystem::setDestroyByAge(bool destroyByAge) {
  updateDef(*state_, [&](ParticleSystemDef& d) { d.destroyByAge = destroyByAge; });
}

void ParticleSystem::setDef(const ParticleSystemDef& def) {
  SystemState& s = *state_;
  checkNotStepping(s);
  validate(def);
  const std::size_t capacity = def.maxCount == 0 ? kMaxParticleCount : def.maxCount;
  if (capacity < s.particles.size())
    fail(ErrorCode::kInvalidArgument, "setDef: maxCount " + std::to_string(def.maxCount) + " is below the " +
                                          std::to_string(s.particles.size()) + " particles there are");
  if (def.radius != s.def.radius) setRadius(def.radius);  // Checks the grid's extent.
  if (def.threadCount != s.def.threadCount) setThreadCount(def.threadCount);
  updateDef(s, [&](ParticleSystemDef& d) { d = def; });
}

void ParticleSystem::setGravity(Vec2 gravity) {
  updateDef(*state_, [&](ParticleSystemDef& d) { d.gravity = gravity; });
}

std::vector<std::size_t> simdWidths() {
  std::vector<std::size_t> widths;
  for (const detail::KernelTable* table : detail::availableKernels()) widths.push_back(table->width);
  return widths;
}

void ParticleSystem::setSimdWidth(std::size_t lanes) {
  checkNotStepping(*state_);
  const detail::KernelTable* table = detail::kernelsOfWidth(lanes);
  if (table == nullptr) {
    fail(ErrorCode::kInvalidArgument, "setSimdWidth: " + std::to_string(lanes) +
                                          " lanes is not a kernel width of this build and CPU (available: " +
                                          detail::kernelWidthList() + ")");
  }
  state_->kernels = table;
}

std::size_t ParticleSystem::simdWidth() const { return state_->kernels->width; }

void ParticleSystem::setSimdEnabled(bool enabled) {
  checkNotStepping(*state_);
  state_->kernels = enabled ? &detail::widestKernels() : &detail::scalarKernels();
}

bool ParticleSystem::simdEnabled() const { return state_->kernels->width > 1; }

double ParticleSystem::time() const { return state_->time; }

}  // namespace surge

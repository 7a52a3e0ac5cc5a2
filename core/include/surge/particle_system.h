#pragma once
/// @file particle_system.h
/// surge::ParticleSystem: particles of one radius, their materials and groups, and the step.
///
/// Storage is structure-of-arrays, 64-byte aligned. The arrays are reordered by grid cell
/// every substep (for memory locality) and compacted when particles are destroyed, so a
/// particle's *index* is only valid until the next step or destruction; its *handle* is
/// stable. The buffer accessors return zero-copy spans valid until the next call that
/// creates, destroys or steps.
///
/// Thread safety: one thread at a time may call into a system. The system runs its own work
/// on `threadCount` threads; results are bit-identical for any thread count.

#include <compare>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <tuple>
#include <string_view>
#include <vector>

#include "surge/body_coupling.h"
#include "surge/error.h"
#include "surge/export.h"
#include "surge/handles.h"
#include "surge/math.h"
#include "surge/particle_defs.h"
#include "surge/particle_flags.h"
#include "surge/particle_system_def.h"
#include "surge/shapes.h"
#include "surge/step_profile.h"

namespace surge {

namespace detail {
struct SystemState;
struct TestAccess;  // Internals for tests and benchmarks (core/src/test_access.h).
}

/// The kernel widths (float lanes) this build and CPU can run, 1 (the scalar path) first:
/// on x86-64, 4 (SSE2), 8 (AVX2) and 16 (AVX-512) as the CPU has them; {1} in a build with
/// SURGE_SIMD off. See ParticleSystem::setSimdWidth.
SURGE_API std::vector<std::size_t> simdWidths();

/// A group's summary, computed on request.
struct ParticleGroupInfo {
  std::uint32_t flags = 0;       ///< OR of ParticleFlag bits its particles were created with.
  std::uint32_t groupFlags = 0;  ///< ParticleGroupFlag bits.
  std::uint32_t count = 0;       ///< Particles in the group now.
  float strength = 1.0f;
  std::uintptr_t userData = 0;
  float mass = 0.0f;             ///< Sum of its particles' masses (unit: kg; per metre of depth).
  float inertia = 0.0f;          ///< About its centre of mass (unit: kg m^2).
  Vec2 center;                   ///< Centre of mass (unit: metre).
  Vec2 linearVelocity;           ///< Of the centre of mass (unit: m/s).
  float angularVelocity = 0.0f;  ///< Angular momentum over inertia (unit: rad/s).
  /// The group's frame (LiquidFun's transform): where createGroup placed it, moved with the
  /// group's rigid motion every substep for a rigid group, fixed for others. A particle's
  /// restOffset placed by this frame is where a renderer draws it on the group.
  Vec2 position;
  float angle = 0.0f;  ///< unit: radian, in (-pi, pi].
};

class SURGE_API ParticleSystem {
 public:
  /// Creates a system; throws surge::Error(kInvalidArgument) for an invalid def.
  explicit ParticleSystem(const ParticleSystemDef& def = {});
  ~ParticleSystem();
  ParticleSystem(ParticleSystem&&) noexcept;
  ParticleSystem& operator=(ParticleSystem&&) noexcept;
  ParticleSystem(const ParticleSystem&) = delete;
  ParticleSystem& operator=(const ParticleSystem&) = delete;

  /// The def the system was created with, with any later changes (radius, damping ...).
  const ParticleSystemDef& def() const;

  // ---- Creation -------------------------------------------------------------------------
  /// Creates one particle. Throws (and changes nothing) for non-finite position or velocity,
  /// unknown flags, negative lifetime, an invalid group, or capacity exceeded.
  ParticleHandle createParticle(const ParticleDef& def);
  /// Creates many particles at once; all or nothing. Writes their handles to `handlesOut`
  /// when it is not empty (it must then hold one per position).
  void createParticles(const ParticleBatchDef& def, std::span<ParticleHandle> handlesOut = {});
  /// Creates a group from a filled shape (lattice), a stroked edge/chain, or explicit
  /// positions. All or nothing. Particle velocity is linearVelocity + angularVelocity x (p - position).
  /// Spring and barrier particles packed so densely that one would be paired with more than
  /// 32 others closer than a diameter (a square lattice at a stride below about D / 3) are refused
  /// (kInvalidArgument): LiquidFun would pair all N^2 / 2 of a pile.
  GroupHandle createGroup(const ParticleGroupDef& def);

  // ---- Destruction ----------------------------------------------------------------------
  /// Marks a particle for removal at the start of the next step (it becomes a zombie).
  void destroyParticle(ParticleHandle handle);
  /// Removes now every particle whose centre lies inside the shape; returns the count.
  std::uint32_t destroyParticlesInShape(const Shape& shape, const Transform& transform);
  /// Removes now every particle of the group, and the group.
  void destroyGroup(GroupHandle group);

  // ---- Joining and splitting groups ----------------------------------------------------
  /// LiquidFun's JoinParticleGroups: `b`'s particles join `a` (after a's, in creation order),
  /// the group flags and particle flags unite, and springs and elastic triads are made
  /// across the two where their particles have the flags (pairs closer than a diameter,
  /// Delaunay triads with sides under 2 diameters, strength the smaller of the two groups');
  /// `b` is gone. Both must be live and different (kInvalidHandle, kInvalidArgument), and
  /// overlap no more densely than createGroup's pair bound allows (kInvalidArgument).
  void joinGroups(GroupHandle a, GroupHandle b);
  /// LiquidFun's SplitParticleGroup: the group's connected parts (particles closer than a
  /// diameter, both walls, springs or elastic, or any in a solid group) become groups of
  /// their own with the group's flags, strength and user data. The largest part (the first
  /// in creation order of the equally large) stays in `group`; returns the new groups in the
  /// order of their first particle. Pairs and triads are kept.
  std::vector<GroupHandle> splitGroup(GroupHandle group);

  // ---- Access ---------------------------------------------------------------------------
  /// Live particles (zombies included until the next step removes them).
  std::uint32_t particleCount() const;
  std::uint32_t groupCount() const;
  /// True while the handle names a live particle.
  bool isValid(ParticleHandle handle) const;
  bool isValid(GroupHandle group) const;
  /// Current index of a particle in the buffers; throws kInvalidHandle if stale.
  std::uint32_t indexOf(ParticleHandle handle) const;
  /// Handle of the particle now at `index`; throws kInvalidArgument if out of range.
  ParticleHandle handleAt(std::uint32_t index) const;

  std::span<const float> positionX() const;  ///< unit: metre.
  std::span<const float> positionY() const;  ///< unit: metre.
  std::span<const float> velocityX() const;  ///< unit: m/s.
  std::span<const float> velocityY() const;  ///< unit: m/s.
  std::span<const std::uint32_t> flags() const;
  /// Sum of contact weights of each particle in the last substep (dimensionless).
  std::span<const float> weights() const;
  std::span<const Color> colors() const;
  std::span<const std::uintptr_t> userData() const;
  /// Group slot of each particle, or -1.
  std::span<const std::int32_t> groupSlots() const;

  Vec2 position(ParticleHandle handle) const;
  Vec2 velocity(ParticleHandle handle) const;
  /// Sets a particle's position / velocity; throws for a non-finite value or a stale handle.
  void setPosition(ParticleHandle handle, Vec2 position);
  void setVelocity(ParticleHandle handle, Vec2 velocity);
  /// Replaces a particle's flags; throws for unknown bits.
  void setFlags(ParticleHandle handle, std::uint32_t flags);
  /// Lifetime left (unit: second), 0 for forever.
  float lifetime(ParticleHandle handle) const;

  /// Summary of a group; throws kInvalidHandle if stale.
  ParticleGroupInfo groupInfo(GroupHandle group) const;
  /// Where the particle sits in its group's frame: its place at creation relative to the
  /// group's position and angle then (after joinGroups, in the joined group's frame; after
  /// splitGroup, the new groups' frames are the world's). Zero for a particle of no group.
  Vec2 restOffset(ParticleHandle handle) const;
  /// The group's particles in the order they were created.
  std::vector<ParticleHandle> groupParticles(GroupHandle group) const;

  /// Particle-particle contacts of the last substep, joined in tile order (indices into the
  /// current buffers). Empty from a removal of particles until the next step: removal moves
  /// the survivors, so the contacts' indices would name other particles. Pairs of two wall particles are left out once their weights
  /// are stored (they exchange nothing). Copies; for inspection and tests, not the hot path.
  struct ContactList {
    std::vector<std::uint32_t> a, b;
    std::vector<float> weight, normalX, normalY;
  };
  ContactList contacts() const;

  /// Spring pairs, made when a group with kSpringParticle is created (its particles closer
  /// than a diameter). Indices into the buffers as they are now (valid until the next
  /// change or step); rest length in metres.
  struct PairView {
    std::span<const std::uint32_t> a, b;
    std::span<const float> restLength, strength;
  };
  PairView pairs() const;
  /// Elastic triads, made when a group with kElasticParticle is created (a Delaunay
  /// triangulation of its particles, triangles with sides under 2 diameters). In no set
  /// order: a step may sort them for its solve (the results do not depend on it).
  struct TriadView {
    std::span<const std::uint32_t> a, b, c;
    std::span<const float> strength;
  };
  TriadView triads() const;

  // ---- Events ------------------------------------------------------------------------------
  struct DestructionEvent {
    ParticleHandle particle;     ///< Stale by now: for matching what the program kept.
    std::uintptr_t userData = 0;
    Vec2 position;               ///< Where it was when removed.
  };
  /// Two particles that touch (closer than a diameter), one of them at least with
  /// kParticleContactListenerParticle; `a` has the smaller handle slot.
  struct ParticleContactEvent {
    ParticleHandle a, b;
    friend auto operator<=>(const ParticleContactEvent& x, const ParticleContactEvent& y) {
      return std::tie(x.a.slot, x.a.generation, x.b.slot, x.b.generation) <=>
             std::tie(y.a.slot, y.a.generation, y.b.slot, y.b.generation);
    }
    friend bool operator==(const ParticleContactEvent&, const ParticleContactEvent&) = default;
  };
  /// The pairs that began touching in the last step (touching after it, not before), and
  /// those that ended (touching before it, not after, a destroyed particle's included),
  /// from the last substep's contacts, ordered by (a, b): the same for any thread count.
  std::span<const ParticleContactEvent> particleContactsBegun() const;
  std::span<const ParticleContactEvent> particleContactsEnded() const;

  /// Decides whether two touching particles, one of them at least with
  /// kParticleContactFilterParticle, are a contact (LiquidFun's ShouldCollide): false drops
  /// the contact for that substep (no pressure, damping or material force between them).
  /// Called during the step, once per such pair and substep, on one thread, in the contact
  /// order (the same for any thread count); the handles are valid then, but the system must
  /// not be used from it. An exception from it ends the step as a coupling's does. Wall
  /// pairs (which exchange nothing) are not asked. Empty (the default): all collide.
  using ParticleContactFilter = std::function<bool(ParticleHandle a, ParticleHandle b)>;
  void setParticleContactFilter(ParticleContactFilter filter);

  /// LiquidFun's stuck-particle candidates: particles that touched two or more body
  /// fixtures in more than `substeps` consecutive substeps (0, the default, turns the count
  /// off). The list is the last substep's, by handle slot.
  void setStuckThreshold(std::int32_t substeps);
  std::span<const ParticleHandle> stuckCandidates() const;

  /// The particles with kDestructionListenerParticle destroyed since the last call, however
  /// they went (destroyParticle, a lifetime, destroyParticlesInShape, destroyGroup), each
  /// once, in the order they were removed: a step removes its zombies in index order, the
  /// immediate calls their particles in index order. The list is handed over and cleared.
  std::vector<DestructionEvent> takeDestructionEvents();

  // ---- Queries -----------------------------------------------------------------------------
  // Between steps (kInvalidState during one). They search a grid of the current positions,
  // built on the first query after the positions changed, so a query visits the cells it
  // overlaps, not every particle. Indices are those of positionX() and the other arrays.
  /// The box of every particle centre grown by a diameter (LiquidFun's ComputeAABB); with no
  /// particles, lower = +inf and upper = -inf.
  Aabb computeAabb() const;
  /// The particles whose centre lies strictly inside `box` (LiquidFun's rule), in the grid's
  /// order; `visit` returns false to stop. A non-finite box is kInvalidArgument.
  void queryAabb(const Aabb& box, const std::function<bool(std::uint32_t index)>& visit) const;
  /// The same, as ascending indices.
  std::vector<std::uint32_t> queryAabb(const Aabb& box) const;
  /// The particles whose centre lies in `shape` placed by `xf` (shapeContains with its
  /// default tolerance), ascending.
  std::vector<std::uint32_t> queryShape(const Shape& shape, const Transform& xf) const;
  struct RayHit {
    std::uint32_t index = 0;
    Vec2 point;            ///< Where the segment first comes within a diameter of the centre.
    Vec2 normal;           ///< Unit, from the centre to `point`.
    float fraction = 0.0f; ///< Of the segment, in [0, 1].
  };
  /// Every particle the segment from `from` to `to` passes within a diameter of (LiquidFun's
  /// rule; one whose reach holds `from` is not hit), by fraction, then index.
  std::vector<RayHit> rayCast(Vec2 from, Vec2 to) const;
  /// The first of rayCast's hits, if any.
  std::optional<RayHit> rayCastClosest(Vec2 from, Vec2 to) const;
  /// LiquidFun's ComputeCollisionEnergy: m / 2 x the sum over the last substep's contacts of
  /// vn^2 for the pairs closing in (vn = (v_b - v_a) . n < 0), with the current velocities (unit:
  /// J per metre of depth). Summed in double, in contact order.
  double collisionEnergy() const;

  // ---- Forces and impulses ---------------------------------------------------------------
  // A particle's mass is density x (0.75 diameter)^2 (LiquidFun's); wall particles are
  // infinitely massive, so forces and impulses leave them still. Values must be finite; a
  // force above kMaxAcceleration x mass or an impulse above kMaxSpeed x mass (per particle,
  // surge/limits.h) is refused (kInvalidArgument); stale handles are kInvalidHandle.
  /// Acts during the next step: the velocity changes by force x dt / mass at its start, so
  /// momentum changes by exactly force x dt (LiquidFun spreads it over the first substep
  /// only). Forces add up until that step; one on a particle destroyed before it is dropped.
  void applyForce(ParticleHandle particle, Vec2 force);
  /// `force` shared equally among the particles (LiquidFun's range form), e.g. a group's.
  void applyForce(std::span<const ParticleHandle> particles, Vec2 force);
  void applyForce(GroupHandle group, Vec2 force);
  /// Changes the velocity now by impulse / mass: momentum changes by exactly `impulse`.
  void applyLinearImpulse(ParticleHandle particle, Vec2 impulse);
  /// `impulse` shared equally: every particle's velocity changes by impulse / total mass.
  void applyLinearImpulse(std::span<const ParticleHandle> particles, Vec2 impulse);
  void applyLinearImpulse(GroupHandle group, Vec2 impulse);

  // ---- Stepping -------------------------------------------------------------------------
  /// Advances by `timeStep` seconds in `particleIterations` substeps (0: LiquidFun's
  /// recommended count). Throws kInvalidArgument for a non-finite or negative step. A
  /// paused system checks the arguments and does nothing else (its time stands still too).
  void step(float timeStep, std::int32_t particleIterations = 0);
  /// LiquidFun's pause: while paused, step() costs nothing and changes nothing.
  void setPaused(bool paused);
  bool paused() const;
  /// Sleep (ParticleSystemDef::enableSleep): whether the system is asleep, so that a step
  /// changes nothing but the time; and a way to wake it (any change through this API does).
  bool asleep() const;
  void wake();
  /// Figures of the last step.
  const StepProfile& profile() const;
  /// The memory the system holds, by what it is for (bytes reserved: buffers only grow, so
  /// after the first steps of a scene this is its steady state). Sums to the heap memory of
  /// the particle system, not counting the C++ objects themselves.
  struct MemoryUse {
    std::string_view name;
    std::size_t bytes = 0;
  };
  std::vector<MemoryUse> memoryUse() const;

  // ---- Settings -------------------------------------------------------------------------
  /// Worker threads (>= 1); takes effect from the next step. Results do not depend on it.
  void setThreadCount(std::int32_t threads);
  std::int32_t threadCount() const;
  /// Changes the radius between steps (> 0, finite).
  void setRadius(float radius);
  void setDamping(float dampingStrength);
  void setGravityScale(float gravityScale);
  void setGravity(Vec2 gravity);
  /// LiquidFun's other setters; masses, critical pressures and speeds follow from the next
  /// step, as they are derived from these each step.
  void setDensity(float density);
  void setStaticPressureIterations(std::int32_t iterations);
  void setDestroyByAge(bool destroyByAge);
  /// Every setting at once (each strength LiquidFun lets you set, and the rest), validated
  /// as a whole before any applies. `maxCount` may not fall below the particles there are;
  /// `threadCount` applies as setThreadCount.
  void setDef(const ParticleSystemDef& def);
  /// Runs the kernels of `lanes` float lanes: 1 (the scalar path) or a width of
  /// simdWidths(). Every width gives bit-identical results; the choice is for measuring and
  /// testing. A new system runs the widest (or SURGE_SIMD_WIDTH's, when that environment
  /// variable is set). Throws InvalidArgument for a width this build and CPU do not have.
  void setSimdWidth(std::size_t lanes);
  std::size_t simdWidth() const;
  /// setSimdWidth(the widest width) for true, setSimdWidth(1) for false.
  void setSimdEnabled(bool enabled);
  /// simdWidth() > 1.
  bool simdEnabled() const;
  /// Joins a rigid-body engine to the step (see body_coupling.h), or detaches it with
  /// nullptr. Not owned: it must outlive its use. Takes effect from the next step.
  void setBodyCoupling(BodyCoupling* coupling);
  BodyCoupling* bodyCoupling() const;
  /// Total simulated time (unit: second).
  double time() const;

 private:
  friend struct detail::TestAccess;
  std::unique_ptr<detail::SystemState> state_;
};

}  // namespace surge

#pragma once
/// @file body_coupling.h
/// How a rigid-body engine plugs into the particle step, without core knowing the engine.
/// The Box2D bridge (box2d_bridge/) implements BodyCoupling; core calls it at fixed points
/// of each substep and does the particle side of the exchange itself:
///
///   beginStep                      once, before the substeps: snapshot the bodies
///   per substep:
///     findContacts                 after the sort, beside the particle contact search
///     (core) body-contact weights, pressure and damping, against the snapshot
///     collide                      after the velocity limit: stop motion at body surfaces
///   endStep                        once, after the substeps: hand the bodies' new velocities back
///
/// Impulses on bodies land in CoupledBodies (velocities), in a fixed order, so results do
/// not depend on the thread count. Units: metre, second, kilogram, radian.

#include <cstdint>
#include <span>
#include <vector>

#include "surge/export.h"
#include "surge/math.h"

namespace surge {

namespace detail {
struct SystemState;
struct SubstepParticlesAccess;  // Core's constructor of SubstepParticles (core/src/body_solve.h).
}

/// Rigid bodies as the particle solver sees them during one step (SoA, indexed by the
/// coupling's own body numbering). Filled by BodyCoupling::beginStep; particle impulses
/// change the velocities in place.
struct SURGE_API CoupledBodies {
  std::vector<float> centerX, centerY;      ///< Centre of mass (m), fixed during the step.
  std::vector<float> velocityX, velocityY;  ///< Linear velocity of the centre (m/s).
  std::vector<float> angularVelocity;       ///< rad/s.
  std::vector<float> inverseMass;           ///< 1/kg; 0 for static and kinematic bodies.
  std::vector<float> inverseInertia;        ///< About the centre of mass; 0 if it cannot turn.

  std::size_t size() const { return centerX.size(); }
  void resize(std::size_t n);
  /// Velocity of the body's material at world point p.
  Vec2 pointVelocity(std::uint32_t body, Vec2 p) const;
  /// Applies impulse (kg m/s) at world point p.
  void applyImpulse(std::uint32_t body, Vec2 impulse, Vec2 p);
};

/// Particle-body contacts of one substep (SoA), in the order the coupling emits them (that
/// order is the order the solver applies them in).
struct SURGE_API BodyContacts {
  std::vector<std::uint32_t> particle;  ///< Particle index in this substep's sorted order.
  std::vector<std::uint32_t> body;      ///< Index into CoupledBodies.
  std::vector<float> weight;            ///< 1 - d / D (above 1 when the centre is inside).
  std::vector<float> normalX, normalY;  ///< Unit normal from the particle into the body.
  std::vector<float> mass;              ///< Effective mass 1 / (invM_p + invM_b + invI_b (r x n)^2), or 0.

  std::size_t size() const { return particle.size(); }
  void clear();
  void push(std::uint32_t particleIndex, std::uint32_t bodyIndex, float w, Vec2 normal, float effectiveMass);
  /// Appends all of `other`.
  void append(const BodyContacts& other);
};

/// A run [begin, end) of particle indices in the current sorted order.
struct IndexRange {
  std::uint32_t begin = 0;
  std::uint32_t end = 0;
};

/// The particles during one substep, as a coupling sees them: sorted order (indices are
/// valid for this substep only), positions before this substep's move.
class SURGE_API SubstepParticles {
 public:
  std::span<const float> positionX, positionY;  ///< m.
  std::span<float> velocityX, velocityY;        ///< m/s; collide may change them.
  std::span<const std::uint32_t> flags;
  float dt = 0.0f;            ///< Substep (s).
  float diameter = 0.0f;      ///< D (m).
  float particleMass = 0.0f;  ///< density * (0.75 D)^2 (kg); wall particles count as infinite.
  std::uint32_t substep = 0;  ///< 0 for the first substep of the step.

  /// Runs of particles whose grid cells overlap the box [lo, hi]; they hold every particle
  /// inside it (and some near it: check the positions). Appends to `out`.
  void rangesInBox(Vec2 lo, Vec2 hi, std::vector<IndexRange>& out) const;

 private:
  friend struct detail::SubstepParticlesAccess;
  SubstepParticles() = default;
  const detail::SystemState* state_ = nullptr;  // Its grid and sorted keys, for rangesInBox.
};

/// A rigid-body engine joined to a ParticleSystem (ParticleSystem::setBodyCoupling).
/// Called from inside the step, on the system's worker threads: an implementation may use
/// surge::parallel helpers, and must write its results in an order that does not depend
/// on the thread count.
class SURGE_API BodyCoupling {
 public:
  virtual ~BodyCoupling() = default;
  /// Before the substeps: fill `bodies` (resize and set every field). May throw
  /// surge::Error; the step is then abandoned before any particle changes.
  virtual void beginStep(float timeStep, CoupledBodies& bodies) = 0;
  /// Writes this substep's particle-body contacts (closer than D) to `out` (cleared).
  virtual void findContacts(const SubstepParticles& particles, const CoupledBodies& bodies, BodyContacts& out) = 0;
  /// Continuous collision: changes the velocity of every particle whose motion over dt
  /// would cross a body, so it stops at the surface, and applies the opposite impulse to
  /// the body in `bodies`.
  virtual void collide(SubstepParticles& particles, CoupledBodies& bodies) = 0;
  /// After the substeps: the bodies' velocities as the particles left them.
  virtual void endStep(const CoupledBodies& bodies) = 0;
};

}  // namespace surge

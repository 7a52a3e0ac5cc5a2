#pragma once
/// @file bridge.h
/// surge::box2d::Bridge: two-way coupling of a surge::ParticleSystem with a user-owned
/// Box2D 2.4 b2World.
///
/// Bridge::step runs, in this order:
///  1. the particle step (ParticleSystem::step) with the world's bodies as they are now:
///     per substep, particle-body contacts (weight, pressure, damping, as LiquidFun's body
///     contacts) and continuous collision (a particle whose motion over the substep would
///     cross a fixture stops at its surface); the particles' impulses change the bodies'
///     velocities, summed in a fixed order;
///  2. b2World::Step, so the bodies integrate those impulses in the same step.
/// The body transforms before and after each b2World::Step are kept, so the first
/// substep of the next step sweeps particles against the body's motion over the last
/// step (a moving or kinematic body pushes fluid instead of passing through it). A body
/// moved by the user between steps (SetTransform) is taken where it is now.
///
/// Bodies are enumerated afresh every step (created or destroyed bodies are picked up and
/// no reference outlives a step). Sensors are ignored; fixtures are filtered against
/// BridgeOptions::particleFilter with Box2D's rule (b2ContactFilter::ShouldCollide).
///
/// Units: metre, second, kilogram, radian (Box2D's).

#include <box2d/b2_body.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_world.h>

#include <cstdint>
#include <functional>
#include <vector>

#include "surge/body_coupling.h"
#include "surge/export.h"
#include "surge/particle_system.h"

namespace surge::box2d {

/// A particle (with kFixtureContactListenerParticle) starting or ending a contact with one
/// child of a fixture: see BridgeOptions::onBeginContact.
struct FixtureContactEvent {
  ParticleHandle particle;  ///< Stale in an end event if the particle was destroyed.
  const b2Fixture* fixture = nullptr;
  std::int32_t childIndex = 0;
};

struct BridgeOptions {
  /// Category, mask and group of every particle against fixtures' b2Filter.
  b2Filter particleFilter;
  /// Optional per-particle test for particles with kFixtureContactFilterParticle: return
  /// false to ignore the fixture for that particle (contacts and collision). Called from
  /// the particle system's worker threads, possibly at once: it must be thread-safe.
  std::function<bool(const b2Fixture& fixture, std::uint32_t particleIndex)> shouldCollide;
  /// Contact events for particles with kFixtureContactListenerParticle: a pair "touches"
  /// when the particle is closer than D to the fixture child in the last substep of a step.
  /// Collected during Bridge::step and delivered after it (after b2World::Step), begins then
  /// ends, each in (particle slot, body, fixture, child) order. Pairs whose fixture left the
  /// world get no end event.
  std::function<void(const FixtureContactEvent&)> onBeginContact;
  std::function<void(const FixtureContactEvent&)> onEndContact;
  /// LiquidFun's strictContactCheck: a particle keeps only its 4 nearest body contacts whose
  /// surface point lies on the fixture, which drops the extra pushes where fixtures meet.
  bool strictContactCheck = false;
};

class SURGE_API Bridge final : public BodyCoupling {
 public:
  /// Joins `particles` and `world` (both must outlive the bridge) and attaches the bridge
  /// to the particle system (ParticleSystem::setBodyCoupling).
  Bridge(ParticleSystem& particles, b2World& world, BridgeOptions options = {});
  /// Detaches from the particle system.
  ~Bridge() override;
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  /// Steps particles, then the world, by `timeStep` seconds. Throws surge::Error
  /// (kInvalidArgument), before anything changes, for a bad step or a body or fixture
  /// the particles cannot be coupled to (non-finite transform or velocity, degenerate shape).
  void step(float timeStep, std::int32_t velocityIterations, std::int32_t positionIterations,
            std::int32_t particleIterations = 0);

  ParticleSystem& particles() { return particles_; }
  b2World& world() { return world_; }
  /// Bodies of the last step, in the numbering CoupledBodies and BodyContacts use.
  const std::vector<b2Body*>& bodies() const { return bodies_; }
  const BridgeOptions& options() const { return options_; }

 private:
  // BodyCoupling: called by the particle step (through the base class) inside step().
  void beginStep(float timeStep, CoupledBodies& bodies) override;
  void findContacts(const SubstepParticles& particles, const CoupledBodies& bodies, BodyContacts& out) override;
  void collide(SubstepParticles& particles, CoupledBodies& bodies) override;
  void endStep(const CoupledBodies& bodies) override;

  // One child of a non-sensor fixture that may touch particles.
  struct Child {
    const b2Fixture* fixture = nullptr;
    std::int32_t index = 0;
    std::uint32_t body = 0;
    b2AABB box;       // At the current transform.
    b2AABB sweptBox;  // Covering the previous transform too.
  };
  // Where a particle's motion meets a fixture.
  struct Hit {
    std::uint32_t particle = 0;
    b2Vec2 point;  // Surface point plus linear slop along the normal.
  };
  // A body's transforms around the last b2World::Step.
  struct Motion {
    const b2Body* body = nullptr;
    b2Transform before, after;
  };

  // A listener particle touching a fixture child, identified across steps.
  struct Touch {
    std::uint32_t slot = 0, generation = 0;
    std::uint32_t body = 0;  // This step's numbering, for the delivery order.
    std::uint32_t child = 0;
    const b2Fixture* fixture = nullptr;
    std::int32_t childIndex = 0;
  };

  bool collides(const Child& child, const SubstepParticles& particles, std::uint32_t index) const;
  void removeSpuriousContacts(const SubstepParticles& particles, BodyContacts& contacts);
  void deliverContactEvents();
  void recordTransforms(std::vector<Motion>& into) const;
  // FNV-1a over what the particles see of the world but its velocities: every body (pointer,
  // type, transform) and fixture (pointer, sensor, filter). A sleeping particle system is
  // woken when it changed between steps (SetTransform, a turn in place, fixtures made or
  // destroyed, filters), which its own check of the bodies' centres and velocities misses.
  std::uint64_t worldSignature() const;

  ParticleSystem& particles_;
  b2World& world_;
  BridgeOptions options_;

  // This step's bodies and fixture children.
  std::vector<b2Body*> bodies_;
  std::vector<b2Transform> current_, previous_;
  std::vector<b2Vec2> startVelocity_;
  std::vector<float> startAngularVelocity_;
  std::vector<Child> children_;
  std::vector<Motion> lastMotion_;  // Sorted by body pointer.
  std::uint64_t signatureAsleep_ = 0;  // worldSignature() after the last step, while the particles sleep.

  // Per-child scratch, reused across substeps.
  std::vector<std::vector<IndexRange>> childRanges_;
  std::vector<BodyContacts> childContacts_;
  std::vector<std::vector<Hit>> childHits_;
  std::vector<std::uint8_t> stopped_;  // Particles stopped in this substep (all 0 between substeps).
  std::vector<std::uint32_t> stoppedList_;

  // Contact events: listener particles' contacts of the latest substep (particle index,
  // child), and the touching pairs of the last step.
  bool listening_ = false;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> latestTouches_;
  std::vector<Touch> touching_;
  std::vector<std::uint32_t> contactOrder_;  // strictContactCheck scratch.
  std::vector<std::uint8_t> keepContact_;
  std::vector<std::uint32_t> contactChild_;  // Child of each contact of the joined list.
  BodyContacts strictScratch_;
};

}  // namespace surge::box2d

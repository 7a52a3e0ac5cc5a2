// A system refuses every changing call made while it steps (kInvalidState, error.h): a
// body coupling makes each such call from inside the step, part-way through it, and the
// step ends with the same bits as a twin system's whose coupling made none.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "surge/body_coupling.h"
#include "surge/error.h"
#include "surge/particle_system.h"

namespace surge {
namespace {

constexpr float kTimeStep = 1.0f / 60.0f;

// A coupling with no bodies that, in the second substep's contact search, runs `calls`
// on the system it is attached to and keeps what each threw.
class CallsFromInsideTheStep : public BodyCoupling {
 public:
  std::vector<std::pair<std::string, std::function<void()>>> calls;
  std::vector<std::pair<std::string, ErrorCode>> refusals;  // ErrorCode::kOk: it did not throw.

  void beginStep(float, CoupledBodies& bodies) override { bodies.resize(0); }
  void findContacts(const SubstepParticles& particles, const CoupledBodies&, BodyContacts& out) override {
    out.clear();
    if (particles.substep != 1) return;
    for (const auto& [name, call] : calls) {
      ErrorCode code = ErrorCode::kOk;
      try {
        call();
      } catch (const Error& error) {
        code = error.code();
      }
      refusals.emplace_back(name, code);
    }
  }
  void collide(SubstepParticles&, CoupledBodies&) override {}
  void endStep(const CoupledBodies&) override {}
};

struct Scene {
  ParticleSystem system;
  GroupHandle group;
  std::vector<ParticleHandle> members;
};

Scene makeScene() {
  ParticleSystemDef def;
  def.radius = 0.05f;
  Scene scene{ParticleSystem(def), {}, {}};
  const Shape box = Shape::box(0.4f, 0.3f);
  ParticleGroupDef group;
  group.shape = &box;
  group.position = {0.37f, 0.21f};  // Off the lattice's symmetry, so the sort reorders.
  group.color = {10, 20, 30, 255};
  group.linearVelocity = {0.5f, -0.2f};
  group.angularVelocity = 1.5f;
  scene.group = scene.system.createGroup(group);
  scene.members = scene.system.groupParticles(scene.group);
  return scene;
}

template <class T>
bool sameBits(std::span<const T> a, std::span<const T> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(CallsDuringStep, EveryChangingCallIsRefusedAndChangesNothing) {
  Scene scene = makeScene(), twin = makeScene();
  ParticleSystem& s = scene.system;
  const ParticleHandle someone = scene.members[3];
  CallsFromInsideTheStep coupling, quiet;
  const Shape circle = Shape::circle({0.0f, 0.0f}, 0.2f);
  ParticleDef particle;
  particle.position = {2.0f, 2.0f};
  const Vec2 batch[] = {{3.0f, 3.0f}, {3.1f, 3.0f}};
  ParticleBatchDef batchDef;
  batchDef.positions = batch;
  ParticleGroupDef groupDef;
  groupDef.shape = &circle;
  groupDef.position = {4.0f, 4.0f};
  coupling.calls = {
      {"createParticle", [&] { s.createParticle(particle); }},
      {"createParticles", [&] { s.createParticles(batchDef); }},
      {"createGroup", [&] { s.createGroup(groupDef); }},
      {"destroyParticle", [&] { s.destroyParticle(someone); }},
      {"destroyParticlesInShape", [&] { s.destroyParticlesInShape(circle, Transform{}); }},
      {"destroyGroup", [&] { s.destroyGroup(scene.group); }},
      {"setPosition",
       [&] {
         s.setPosition(someone, {9.0f, 9.0f});
       }},
      {"setVelocity",
       [&] {
         s.setVelocity(someone, {9.0f, 9.0f});
       }},
      {"setFlags", [&] { s.setFlags(someone, kViscousParticle); }},
      {"step", [&] { s.step(kTimeStep, 1); }},
      {"setBodyCoupling", [&] { s.setBodyCoupling(nullptr); }},
      {"setThreadCount", [&] { s.setThreadCount(2); }},
      {"setRadius", [&] { s.setRadius(0.1f); }},
      {"setDamping", [&] { s.setDamping(0.3f); }},
      {"setGravityScale", [&] { s.setGravityScale(2.0f); }},
      {"setGravity",
       [&] {
         s.setGravity({1.0f, 1.0f});
       }},
      {"setSimdEnabled", [&] { s.setSimdEnabled(!s.simdEnabled()); }},
  };
  scene.system.setBodyCoupling(&coupling);
  twin.system.setBodyCoupling(&quiet);
  const bool simd = s.simdEnabled();

  scene.system.step(kTimeStep, 3);
  twin.system.step(kTimeStep, 3);

  ASSERT_EQ(coupling.refusals.size(), coupling.calls.size()) << "the calls did not all run";
  for (const auto& [name, code] : coupling.refusals)
    EXPECT_EQ(code, ErrorCode::kInvalidState) << name << " was not refused as a call during a step";

  // Nothing the calls would have changed did change: the twin ran the same step without them.
  const ParticleSystem &a = scene.system, &b = twin.system;
  EXPECT_EQ(a.particleCount(), b.particleCount());
  EXPECT_EQ(a.groupCount(), b.groupCount());
  EXPECT_TRUE(a.isValid(scene.group));
  EXPECT_TRUE(a.isValid(someone));
  EXPECT_TRUE(sameBits(a.positionX(), b.positionX()));
  EXPECT_TRUE(sameBits(a.positionY(), b.positionY()));
  EXPECT_TRUE(sameBits(a.velocityX(), b.velocityX()));
  EXPECT_TRUE(sameBits(a.velocityY(), b.velocityY()));
  EXPECT_TRUE(sameBits(a.flags(), b.flags()));
  EXPECT_TRUE(sameBits(a.colors(), b.colors()));
  EXPECT_TRUE(sameBits(a.groupSlots(), b.groupSlots()));
  EXPECT_EQ(a.time(), b.time());
  EXPECT_TRUE(sameBits(a.def().radius, b.def().radius));
  EXPECT_TRUE(sameBits(a.def().dampingStrength, b.def().dampingStrength));
  EXPECT_TRUE(sameBits(a.def().gravityScale, b.def().gravityScale));
  EXPECT_TRUE(sameBits(a.def().gravity.x, b.def().gravity.x) && sameBits(a.def().gravity.y, b.def().gravity.y));
  EXPECT_EQ(a.threadCount(), 1);
  EXPECT_EQ(a.simdEnabled(), simd);
  EXPECT_EQ(a.bodyCoupling(), &coupling);

  // Between steps the same calls are allowed again.
  coupling.calls.clear();
  EXPECT_NO_THROW(scene.system.setDamping(0.3f));
  EXPECT_NO_THROW(scene.system.createParticle(particle));
  EXPECT_NO_THROW(scene.system.step(kTimeStep, 3));
}

}  // namespace
}  // namespace surge

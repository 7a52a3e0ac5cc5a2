// No silent no-ops: every supported particle flag and every ParticleSystemDef field, set
// away from its default, changes something measurable in a scene that has what it acts on
// (positions, velocities, colours, lifetimes, the particle count, group masses, events); the
// thread count is the one field that must change nothing. The unsupported flags are refused
// (particle_api_test.cpp). A field added to ParticleSystemDef stops the build at the
// static_assert below until this test covers it.

#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <bit>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "surge/box2d/bridge.h"
#include "surge/particle_system.h"

namespace surge {
namespace {

constexpr float kDt = 1.0f / 60.0f;
constexpr int kSteps = 40;

// Everything a setting could change, after the scene's steps.
struct Observation {
  std::vector<float> x, y, vx, vy, lifetimes, masses;
  std::vector<std::uint32_t> colors;
  std::size_t particles = 0, destroyed = 0, contactEvents = 0, fixtureEvents = 0;
  std::string refused;  // The scene could not be made (a smaller maxCount).
  bool operator==(const Observation&) const = default;
};

// How the scene is stepped: alone, or through a bridge with a box on a floor of bodies.
struct Coupling {
  bool bodies = false;
  std::function<bool(const b2Fixture&, std::uint32_t)> shouldCollide;
  ParticleSystem::ParticleContactFilter particleFilter;
};

// A floor of wall particles; touching blocks of water and of every material, two
// overlapping solid groups, two colour-mixing blocks of different colours and a block with
// a lifetime, dropped onto it. `extraFlags` go to every block but the floor.
Observation observe(const ParticleSystemDef& def, std::uint32_t extraFlags, const Coupling& coupling = {}) {
  Observation o;
  try {
    ParticleSystem s(def);
    const Shape floor = Shape::box(3.0f, 0.05f);
    ParticleGroupDef ground;
    ground.shape = &floor, ground.flags = kWallParticle;
    s.createGroup(ground);
    const Shape cube = Shape::box(0.15f, 0.15f);
    std::vector<GroupHandle> groups;
    auto add = [&](float x, float y, std::uint32_t flags, Color color = {}, std::uint32_t groupFlags = 0,
                   float lifetime = 0.0f) {
      ParticleGroupDef g;
      g.shape = &cube, g.position = {x, y}, g.flags = flags | extraFlags, g.color = color;
      g.groupFlags = groupFlags, g.lifetime = lifetime;
      groups.push_back(s.createGroup(g));
    };
    const std::uint32_t materials[] = {0, kSpringParticle, kElasticParticle, kViscousParticle, kPowderParticle,
                                       kTensileParticle, kStaticPressureParticle, kRepulsiveParticle};
    float x = -2.6f;
    for (const std::uint32_t m : materials) add(x += 0.31f, 0.3f, m);
    add(x += 0.31f, 0.3f, kColorMixingParticle, {255, 0, 0, 255});
    add(x += 0.31f, 0.3f, kColorMixingParticle, {0, 0, 255, 255});
    add(x += 0.31f, 0.3f, kElasticParticle, {}, kSolidParticleGroup);
    add(x + 0.2f, 0.3f, kElasticParticle, {}, kSolidParticleGroup);  // Overlapping: ejection.
    add(x += 0.62f, 0.3f, 0, {}, 0, 1.03f);  // Quantised differently by another granularity.
    if (coupling.particleFilter) s.setParticleContactFilter(coupling.particleFilter);
    std::unique_ptr<b2World> world;
    std::unique_ptr<box2d::Bridge> bridge;
    if (coupling.bodies) {
      world = std::make_unique<b2World>(b2Vec2(def.gravity.x, def.gravity.y));
      b2BodyDef boxDef;
      boxDef.type = b2_dynamicBody, boxDef.position.Set(-1.5f, 1.0f);
      b2PolygonShape box;
      box.SetAsBox(0.3f, 0.1f);
      world->CreateBody(&boxDef)->CreateFixture(&box, 2.0f);
      box2d::BridgeOptions options;
      options.shouldCollide = coupling.shouldCollide;
      options.onBeginContact = [&](const box2d::FixtureContactEvent&) { ++o.fixtureEvents; };
      bridge = std::make_unique<box2d::Bridge>(s, *world, options);
    }
    for (int k = 0; k < kSteps; ++k) {
      if (bridge) {
        bridge->step(kDt, 8, 3, 3);
      } else {
        s.step(kDt, 3);
      }
      o.contactEvents += s.particleContactsBegun().size();
      o.destroyed += s.takeDestructionEvents().size();
    }
    for (std::uint32_t i = 0; i < s.particleCount(); ++i) {
      o.x.push_back(s.positionX()[i]), o.y.push_back(s.positionY()[i]);
      o.vx.push_back(s.velocityX()[i]), o.vy.push_back(s.velocityY()[i]);
      o.colors.push_back(std::bit_cast<std::uint32_t>(s.colors()[i]));
      o.lifetimes.push_back(s.lifetime(s.handleAt(i)));
    }
    for (const GroupHandle g : groups)
      if (s.isValid(g)) o.masses.push_back(s.groupInfo(g).mass);
    o.particles = s.particleCount();
    const Shape everything = Shape::box(100.0f, 100.0f);
    s.destroyParticlesInShape(everything, Transform{});
    o.destroyed += s.takeDestructionEvents().size();
  } catch (const Error& e) {
    o.refused = e.what();
  }
  return o;
}

ParticleSystemDef baseDef() {
  ParticleSystemDef def;
  def.radius = 0.05f;
  def.threadCount = 2;
  return def;
}

TEST(NoSilentSettings, EverySupportedFlagChangesSomething) {
  const ParticleSystemDef def = baseDef();
  const Observation plain = observe(def, 0);
  ASSERT_TRUE(plain.refused.empty()) << plain.refused;
  std::uint32_t covered = 0;
  for (std::uint32_t bits = kAllParticleFlags; bits != 0; bits &= bits - 1) {
    const std::uint32_t flag = bits & (~bits + 1);
    covered |= flag;
    if (flag == kFixtureContactListenerParticle || flag == kFixtureContactFilterParticle) {
      // These act between particles and fixtures: a body is needed, and the filter is asked.
      Coupling coupling;
      coupling.bodies = true;
      coupling.shouldCollide = [](const b2Fixture&, std::uint32_t) { return false; };
      EXPECT_NE(observe(def, flag, coupling), observe(def, 0, coupling)) << "flag 0x" << std::hex << flag;
      continue;
    }
    if (flag == kParticleContactFilterParticle) {
      // The filter is asked for the pairs with the flag, and refuses them.
      Coupling coupling;
      coupling.particleFilter = [](ParticleHandle, ParticleHandle) { return false; };
      EXPECT_NE(observe(def, flag, coupling), observe(def, 0, coupling)) << "flag 0x" << std::hex << flag;
      continue;
    }
    if (flag == kBarrierParticle || flag == kReactiveParticle) {
      // Barriers need their particles paired and reactive particles connectable: every
      // block gets springs too (without them createGroup refuses the flag, which must not
      // pass for a change).
      const Observation springs = observe(def, kSpringParticle), barriers = observe(def, kSpringParticle | flag);
      ASSERT_TRUE(barriers.refused.empty()) << barriers.refused;
      EXPECT_NE(barriers, springs) << "flag 0x" << std::hex << flag;
      continue;
    }
    EXPECT_NE(observe(def, flag), plain) << "flag 0x" << std::hex << flag;
  }
  EXPECT_EQ(covered, kAllParticleFlags);
}

TEST(NoSilentSettings, EveryDefFieldChangesSomethingButTheThreadCount) {
  // Sized for the fields below; a new field changes it and must get its line here.
  static_assert(sizeof(ParticleSystemDef) == 116, "a ParticleSystemDef field without a line in this test");
  const ParticleSystemDef def = baseDef();
  const Observation plain = observe(def, 0);
  ASSERT_TRUE(plain.refused.empty()) << plain.refused;
  using Edit = std::function<void(ParticleSystemDef&)>;
  const std::vector<std::pair<const char*, Edit>> fields = {
      {"radius", [](ParticleSystemDef& d) { d.radius = 0.06f; }},
      {"density", [](ParticleSystemDef& d) { d.density = 2.0f; }},
      {"gravity", [](ParticleSystemDef& d) { d.gravity = {1.0f, -10.0f}; }},
      {"gravityScale", [](ParticleSystemDef& d) { d.gravityScale = 0.5f; }},
      {"maxCount", [](ParticleSystemDef& d) { d.maxCount = 100; }},
      {"destroyByAge", [](ParticleSystemDef& d) { d.destroyByAge = false; }},
      {"lifetimeGranularity", [](ParticleSystemDef& d) { d.lifetimeGranularity = 0.1f; }},
      {"pressureStrength", [](ParticleSystemDef& d) { d.pressureStrength = 0.1f; }},
      {"dampingStrength", [](ParticleSystemDef& d) { d.dampingStrength = 0.5f; }},
      {"elasticStrength", [](ParticleSystemDef& d) { d.elasticStrength = 0.5f; }},
      {"springStrength", [](ParticleSystemDef& d) { d.springStrength = 0.5f; }},
      {"viscousStrength", [](ParticleSystemDef& d) { d.viscousStrength = 0.5f; }},
      {"surfaceTensionPressureStrength", [](ParticleSystemDef& d) { d.surfaceTensionPressureStrength = 0.4f; }},
      {"surfaceTensionNormalStrength", [](ParticleSystemDef& d) { d.surfaceTensionNormalStrength = 0.4f; }},
      {"repulsiveStrength", [](ParticleSystemDef& d) { d.repulsiveStrength = 2.0f; }},
      {"powderStrength", [](ParticleSystemDef& d) { d.powderStrength = 1.0f; }},
      {"ejectionStrength", [](ParticleSystemDef& d) { d.ejectionStrength = 1.0f; }},
      {"staticPressureStrength", [](ParticleSystemDef& d) { d.staticPressureStrength = 0.4f; }},
      {"staticPressureRelaxation", [](ParticleSystemDef& d) { d.staticPressureRelaxation = 0.4f; }},
      {"staticPressureIterations", [](ParticleSystemDef& d) { d.staticPressureIterations = 3; }},
      {"colorMixingStrength", [](ParticleSystemDef& d) { d.colorMixingStrength = 0.9f; }},
  };
  for (const auto& [name, edit] : fields) {
    ParticleSystemDef changed = def;
    edit(changed);
    EXPECT_NE(observe(changed, 0), plain) << name;
  }
  // The body contact offset acts on body contacts: a body is needed.
  Coupling withBodies;
  withBodies.bodies = true;
  ParticleSystemDef offset = def;
  offset.bodyContactOffset = 0.5f;
  EXPECT_NE(observe(offset, 0, withBodies), observe(def, 0, withBodies)) << "bodyContactOffset";
  // Sleep: a system allowed to fall asleep at once (every particle counts as still) against
  // the plain one; then each threshold set so that it stays awake. Lifetimes keep a system
  // awake, so the scene's lifetime block must not count.
  ParticleSystemDef sleepy = def;
  sleepy.destroyByAge = false;
  const Observation awake = observe(sleepy, 0);
  sleepy.enableSleep = true, sleepy.linearSleepTolerance = 1e3f, sleepy.maxSleepSpeed = 1e3f;
  sleepy.timeToSleep = 0.0f;
  const Observation asleep = observe(sleepy, 0);
  EXPECT_NE(asleep, awake) << "enableSleep";
  const std::vector<std::pair<const char*, Edit>> sleepFields = {
      {"linearSleepTolerance", [](ParticleSystemDef& d) { d.linearSleepTolerance = 1e-3f; }},
      {"maxSleepSpeed", [](ParticleSystemDef& d) { d.maxSleepSpeed = 1e-3f; }},
      {"timeToSleep", [](ParticleSystemDef& d) { d.timeToSleep = 10.0f; }},
  };
  for (const auto& [name, edit] : sleepFields) {
    ParticleSystemDef changed = sleepy;
    edit(changed);
    EXPECT_NE(observe(changed, 0), asleep) << name;
  }
  // angularSleepTolerance acts on turning bodies only: sleep_test.cpp,
  // Sleep.ABodyTurningFasterThanTheToleranceWakesTheParticles.
  ParticleSystemDef otherThreads = def;
  otherThreads.threadCount = 3;
  EXPECT_EQ(observe(otherThreads, 0), plain) << "threadCount changes nothing, by design";
}

}  // namespace
}  // namespace surge

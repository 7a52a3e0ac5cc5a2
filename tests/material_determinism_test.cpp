// Thread and SIMD determinism of every material, both group kinds, particle removal (by
// lifetime, as zombies and by shape) and the Box2D coupling, all in one scene that is big
// enough for the step's loops to really run in parallel: more than one chunk of 16,384
// particles (the per-particle loops and the reductions split only above that), and at least
// three tiles (with fewer, each parity phase of the tile loops holds a single tile and runs
// inline). Smaller scenes run every loop inline on the calling thread, whatever the thread
// count, and cannot tell a thread-dependent loop from a correct one.
#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "state_compare.h"
#include "surge/box2d/bridge.h"
#include "surge/particle_system.h"
#include "wall_bin.h"
#include "worker_threads.h"

namespace surge {
namespace {

constexpr float kRadius = 0.025f;
constexpr float kTimeStep = 1.0f / 60.0f;
constexpr int kSubsteps = 3;
constexpr int kSteps = 30;
constexpr std::size_t kParticleChunk = 16384;  // core/src/step_pipeline.cpp's chunk of the per-particle loops.

// A contact event as the bridge delivered it, with the fixture named by its body's id.
struct ContactEvent {
  std::uint32_t begin, slot, generation, body, child;
};

struct MixedScene {
  std::unique_ptr<b2World> world;
  std::unique_ptr<ParticleSystem> particles;
  std::unique_ptr<box2d::Bridge> bridge;
  std::unique_ptr<std::vector<ContactEvent>> events = std::make_unique<std::vector<ContactEvent>>();
  GroupHandle tensile, spring, lifetime;
  std::vector<ParticleHandle> recoloured;  // Water particles that start mixing colours mid-run.

  void step() { bridge->step(kTimeStep, 8, 3, kSubsteps); }
};

// A block of half extents (hw, hh) centred at `center`; a margin of 0.005 m on each side
// keeps the lattices of neighbouring blocks from sharing a point.
GroupHandle addBlock(ParticleSystem& system, Vec2 center, float hw, float hh, std::uint32_t flags,
                     std::uint32_t groupFlags, Color color, float lifetime = 0.0f, std::uintptr_t userData = 0) {
  const Shape box = Shape::box(hw - 0.005f, hh - 0.005f, center);
  ParticleGroupDef def;
  def.shape = &box;
  def.flags = flags;
  def.groupFlags = groupFlags;
  def.color = color;
  def.lifetime = lifetime;
  def.userData = userData;
  return system.createGroup(def);
}

b2Body* addBody(b2World& world, b2BodyType type, b2Vec2 position, const b2Shape& shape, float density,
                std::uintptr_t id) {
  b2BodyDef def;
  def.type = type;
  def.position = position;
  def.userData.pointer = id;
  b2Body* body = world.CreateBody(&def);
  body->CreateFixture(&shape, density);
  return body;
}

// A pool of wall particles, 8.4 m wide and 2.8 m deep, of upright columns 0.3 m wide, one
// per material, between columns of water 0.4 m wide: tiles are bands of whole grid rows, so
// every tile holds every material and a tile loop taken by a worker always has material
// contacts to get wrong. Loose particles above the surface, and Box2D bodies: three dynamic
// ones falling in, a kinematic paddle turning in the water and a static obstacle on the
// floor. About 18,900 particles.
// The scene on `threads` threads with the kernels of `simdWidth` lanes (0: the widest).
MixedScene mixedScene(std::int32_t threads, bool simd, std::size_t simdWidth = 0) {
  MixedScene scene;
  ParticleSystemDef def;
  def.radius = kRadius;
  def.threadCount = threads;
  scene.particles = std::make_unique<ParticleSystem>(def);
  ParticleSystem& p = *scene.particles;
  p.setSimdEnabled(simd);
  if (simdWidth != 0) p.setSimdWidth(simdWidth);
  constexpr float kWidth = 8.4f, kDepth = 2.8f, kWall = 0.1f;
  // Four layers at a pitch of one radius (scenes::makeWaterBox's walls).
  testing::addWallBin(p, kRadius, kWidth, 1.2f * kDepth, kWall, {90, 90, 100, 255});
  struct Column {
    std::uint32_t flags, groupFlags;
    Color color;
    float lifetime = 0.0f;
  };
  const Column columns[] = {
      {kViscousParticle | kColorMixingParticle | kStaticPressureParticle, 0, {255, 0, 0, 255}},
      {kPowderParticle | kColorMixingParticle, 0, {0, 0, 255, 255}},
      {kTensileParticle, 0, {0, 255, 0, 255}},
      {kRepulsiveParticle, 0, {255, 255, 0, 255}},  // Split into two groups below.
      {kElasticParticle, kSolidParticleGroup, {0, 255, 255, 255}},
      {kSpringParticle, kSolidParticleGroup, {128, 0, 0, 255}},
      {0, kRigidParticleGroup | kSolidParticleGroup, {0, 128, 0, 255}},
      {0, kRigidParticleGroup, {0, 0, 128, 255}},
      {0, 0, {9, 9, 9, 255}, 0.3f},  // Gone at step 18.
      {kElasticParticle | kViscousParticle | kColorMixingParticle, 0, {128, 128, 0, 255}},
      {kTensileParticle | kPowderParticle, 0, {0, 128, 128, 255}},
      {kSpringParticle | kStaticPressureParticle, 0, {128, 0, 128, 255}},
  };
  const float halfDepth = 0.5f * kDepth, y = halfDepth;
  for (std::size_t k = 0; k < std::size(columns); ++k) {
    const float x = 0.7f * static_cast<float>(k);
    // The first two water columns mix colours with the red and blue columns beside them.
    const std::uint32_t waterFlags = k < 2 ? std::uint32_t{kColorMixingParticle} : 0u;
    addBlock(p, {x + 0.2f, y}, 0.2f, halfDepth, waterFlags, 0, {40, static_cast<std::uint8_t>(120 + 60 * k), 230, 255});
    const Column& c = columns[k];
    if (c.flags == kRepulsiveParticle) {
      addBlock(p, {x + 0.475f, y}, 0.075f, halfDepth, c.flags, 0, c.color);
      addBlock(p, {x + 0.625f, y}, 0.075f, halfDepth, c.flags, 0, {255, 128, 0, 255});
    } else if (c.lifetime > 0.0f) {
      scene.lifetime = addBlock(p, {x + 0.55f, y}, 0.15f, halfDepth, c.flags, c.groupFlags, c.color, c.lifetime, 7);
    } else {
      const GroupHandle g = addBlock(p, {x + 0.55f, y}, 0.15f, halfDepth, c.flags, c.groupFlags, c.color);
      if (c.flags == kTensileParticle) scene.tensile = g;
      if (c.flags == kSpringParticle) scene.spring = g;
    }
  }
  // Loose particles, each with its own user data and colour, filtered against and reporting
  // contacts with the fixtures.
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j < 12; ++j) {
      ParticleDef particle;
      particle.flags = kFixtureContactFilterParticle | kFixtureContactListenerParticle;
      particle.position = {6.5f + 0.04f * static_cast<float>(i), kDepth + 0.1f + 0.04f * static_cast<float>(j)};
      particle.userData = static_cast<std::uintptr_t>(100 + 12 * i + j);
      particle.color = {static_cast<std::uint8_t>(20 * i), static_cast<std::uint8_t>(20 * j), 0, 255};
      p.createParticle(particle);
    }
  }

  scene.world = std::make_unique<b2World>(b2Vec2(0.0f, -10.0f));
  b2World& world = *scene.world;
  b2PolygonShape box;
  box.SetAsBox(0.3f, 0.15f);
  addBody(world, b2_dynamicBody, {1.4f, 3.2f}, box, 0.8f, 1)->SetAngularVelocity(2.0f);
  b2CircleShape circle;
  circle.m_radius = 0.2f;
  addBody(world, b2_dynamicBody, {3.2f, 3.1f}, circle, 0.5f, 2);
  b2PolygonShape triangle;
  const b2Vec2 vertices[3] = {{-0.3f, -0.2f}, {0.3f, -0.2f}, {0.0f, 0.35f}};
  triangle.Set(vertices, 3);
  addBody(world, b2_dynamicBody, {6.7f, 3.7f}, triangle, 1.5f, 3);
  b2PolygonShape paddle;
  paddle.SetAsBox(0.5f, 0.04f);
  addBody(world, b2_kinematicBody, {6.8f, 1.2f}, paddle, 0.0f, 4)->SetAngularVelocity(3.0f);
  b2PolygonShape obstacle;
  obstacle.SetAsBox(0.3f, 0.3f);
  addBody(world, b2_staticBody, {2.0f, 0.6f}, obstacle, 0.0f, 5);
  // No particles where the obstacle stands, nor within a diameter of it.
  p.destroyParticlesInShape(Shape::box(0.3f + 2.0f * kRadius, 0.3f + 2.0f * kRadius, {2.0f, 0.6f}), Transform{});
  for (std::uint32_t index = 0; index < p.particleCount(); index += 97)
    if (p.flags()[index] == 0) scene.recoloured.push_back(p.handleAt(index));
  // The water around the obstacle reports its contacts with it (and with the other fixtures).
  for (std::uint32_t index = 0; index < p.particleCount(); ++index) {
    const Vec2 x{p.positionX()[index], p.positionY()[index]};
    if (std::abs(x.x - 2.0f) < 0.45f && std::abs(x.y - 0.6f) < 0.45f && p.flags()[index] == 0)
      p.setFlags(p.handleAt(index), kFixtureContactFilterParticle | kFixtureContactListenerParticle);
  }

  box2d::BridgeOptions options;
  // Filter particles pass through the paddle.
  options.shouldCollide = [](const b2Fixture& fixture, std::uint32_t) {
    return fixture.GetBody()->GetType() != b2_kinematicBody;
  };
  auto record = [events = scene.events.get()](std::uint32_t begin) {
    return [events, begin](const box2d::FixtureContactEvent& e) {
      // Box2D 2.4 has no const access to a body's user data.
      const std::uintptr_t body = const_cast<b2Body*>(e.fixture->GetBody())->GetUserData().pointer;
      events->push_back({begin, e.particle.slot, e.particle.generation, static_cast<std::uint32_t>(body),
                         static_cast<std::uint32_t>(e.childIndex)});
    };
  };
  options.onBeginContact = record(1);
  options.onEndContact = record(0);
  scene.bridge = std::make_unique<box2d::Bridge>(p, world, options);
  return scene;
}

// The same changes to every scene between its steps: particles made zombies, removed by
// shape, given new flags, and created (into the slots the removed ones freed).
void changeBetweenSteps(MixedScene& scene, int step) {
  ParticleSystem& p = *scene.particles;
  if (step == 5) {
    const std::vector<ParticleHandle> members = p.groupParticles(scene.tensile);
    for (std::size_t k = 0; k < members.size(); k += 5) p.destroyParticle(members[k]);
  } else if (step == 10) {
    const ParticleGroupInfo spring = p.groupInfo(scene.spring);
    p.destroyParticlesInShape(Shape::circle(spring.center, 0.08f), Transform{});
  } else if (step == 15) {
    for (ParticleHandle h : scene.recoloured) p.setFlags(h, kColorMixingParticle);
  } else if (step == 20) {
    std::vector<Vec2> positions, velocities;
    for (int k = 0; k < 60; ++k) {
      positions.push_back({0.5f + 0.11f * static_cast<float>(k), 3.1f});
      velocities.push_back({0.0f, -1.0f});
    }
    ParticleBatchDef batch;
    batch.positions = positions;
    batch.velocities = velocities;
    batch.lifetime = 0.15f;
    batch.userData = 9;
    p.createParticles(batch);
  }
}

std::string firstDifference(const MixedScene& a, const MixedScene& b) {
  std::string diff = testing::firstStateDifference(*a.particles, *b.particles);
  if (diff.empty()) diff = testing::firstBodyDifference(*a.world, *b.world);
  if (diff.empty()) {
    testing::Differences events;
    events.compare("contact events", *a.events, *b.events);
    diff = events.first();
  }
  return diff;
}

// Steps every scene once, with the changes between steps of `step`. Returns the first
// scene k > 0 whose state then differs from scenes[0], with the difference, or {0, ""}.
std::pair<std::size_t, std::string> stepAllAndCompare(std::vector<MixedScene>& scenes, int step) {
  for (MixedScene& scene : scenes) {
    changeBetweenSteps(scene, step);
    scene.step();
  }
  for (std::size_t k = 1; k < scenes.size(); ++k) {
    std::string diff = firstDifference(scenes[0], scenes[k]);
    if (!diff.empty()) return {k, std::move(diff)};
  }
  return {0, ""};
}

constexpr std::string_view kMaterialStages[] = {
    "viscous",      "repulsive",      "powder",      "tensile",      "ejection",
    "colorMixing",  "staticPressure", "elastic",     "spring",       "rigid",
    "bodyContacts", "bodyPressure",   "bodyDamping", "bodyCollision"};

TEST(Determinism, EveryMaterialAndBodyBitIdenticalOnOneTwoSevenThreadsAndScalar) {
  const auto control = testing::allowThreads(7);
  ASSERT_TRUE(testing::allThreadsMeet(7)) << "7 threads did not run at once: the comparison would be vacuous";
  struct Config {
    std::int32_t threads;
    bool simd;
  };
  const Config configs[] = {{1, true}, {2, true}, {7, true}, {1, false}, {7, false}};
  std::vector<MixedScene> scenes;
  for (const Config& c : configs) scenes.push_back(mixedScene(c.threads, c.simd));
  auto name = [&](std::size_t k) {
    return std::to_string(configs[k].threads) + (configs[k].threads == 1 ? " thread" : " threads") +
           (configs[k].simd ? " SIMD" : " scalar");
  };
  const std::uint32_t initialCount = scenes[0].particles->particleCount();
  for (std::size_t k = 1; k < scenes.size(); ++k) {
    const std::string diff = firstDifference(scenes[0], scenes[k]);
    ASSERT_TRUE(diff.empty()) << name(k) << ": initial states differ: " << diff;
  }
  std::uint32_t fewestTiles = ~0u, fewestParticles = ~0u;
  std::uint64_t bodyContacts = 0, springsBesideElastic = 0;
  for (int step = 1; step <= kSteps; ++step) {
    const auto [k, diff] = stepAllAndCompare(scenes, step);
    ASSERT_TRUE(diff.empty()) << name(k) << " diverges from " << name(0) << " at step " << step << ": " << diff;
    const StepProfile& profile = scenes[0].particles->profile();
    fewestTiles = std::min(fewestTiles, profile.tileCount);
    fewestParticles = std::min(fewestParticles, profile.particleCount);
    bodyContacts += profile.bodyContactCount;
    springsBesideElastic += profile.springsBesideElastic;
    if (step == 1) {
      EXPECT_EQ(profile.runs("depth"), 1u);
    }
  }
  // The loops had several chunks and both parity phases several tiles, in every step.
  EXPECT_GT(fewestParticles, kParticleChunk);
  EXPECT_GE(fewestTiles, 3u);
  // Every material and body stage ran in the last step, and removal happened.
  const ParticleSystem& reference = *scenes[0].particles;
  for (std::string_view stage : kMaterialStages) {
    EXPECT_EQ(reference.profile().runs(stage), static_cast<std::uint32_t>(kSubsteps)) << stage;
  }
  EXPECT_GT(bodyContacts, 0u);
  EXPECT_GT(springsBesideElastic, 0u);  // The springs' second task ran (and ThreadSanitizer saw it).
  EXPECT_FALSE(reference.isValid(scenes[0].lifetime)) << "the group whose lifetime ran out is still there";
  EXPECT_FALSE(scenes[0].events->empty());
  EXPECT_LT(reference.particleCount(), initialCount);
}

// Each kernel width the build and CPU have (on x86-64: SSE2, AVX2, AVX-512, each its own
// object, see core/kernel_sets.cmake) against the scalar path, on 2 threads: the whole
// state after every step of every material and the bodies.
TEST(Dispatch, EveryMaterialAndBodyBitIdenticalAtEveryKernelWidth) {
  const std::vector<std::size_t> widths = simdWidths();
  ASSERT_EQ(widths.front(), 1u);
#if SURGE_SIMD && (defined(__x86_64__) || defined(_M_X64))
  ASSERT_GE(widths.size(), 2u) << "an x86-64 SIMD build always has the SSE2 kernels";
  EXPECT_EQ(widths[1], 4u);
#endif
  std::vector<MixedScene> scenes;
  for (const std::size_t width : widths) {
    scenes.push_back(mixedScene(2, true, width));
    ASSERT_EQ(scenes.back().particles->simdWidth(), width);
  }
  for (int step = 1; step <= kSteps; ++step) {
    const auto [k, diff] = stepAllAndCompare(scenes, step);
    ASSERT_TRUE(diff.empty()) << widths[k] << " lanes diverge from the scalar path at step " << step << ": " << diff;
  }
}

}  // namespace
}  // namespace surge

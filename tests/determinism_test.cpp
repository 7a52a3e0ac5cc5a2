// Determinism, Jolt-style: the same scene stepped side by side on different thread counts
// (and with the scalar instead of the SIMD kernels) must give the same bits after every
// step. Plus a slot-order state hash and a golden hash that pins the model's arithmetic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "state_compare.h"
#include "state_hash.h"
#include "surge/particle_system.h"
#include "water_box.h"
#include "worker_threads.h"

namespace surge {
namespace {

constexpr float kTimeStep = 1.0f / 60.0f;

using testing::allowThreads;

// The whole state, bitwise (state_compare.h).
std::string compareStates(const ParticleSystem& a, const ParticleSystem& b) {
  return testing::firstStateDifference(a, b);
}

// The state hash is tools/scenes/state_hash.h's (slot order, so independent of the
// internal sorted order of the arrays).
std::uint64_t stateHash(const ParticleSystem& system) { return scenes::particleStateHash(system); }

ParticleSystem waterBox(std::int32_t threads, std::uint32_t water = 1000) {
  scenes::WaterBoxOptions options = scenes::waterBoxForCount(water);
  options.threads = threads;
  return scenes::makeWaterBox(options);
}

// ~3000 free particles with random velocities, dense enough to overlap strongly, under
// gravity: exercises pressure caps, damping, the velocity limit and reordering every substep.
ParticleSystem randomVelocityScene(std::int32_t threads, std::uint32_t count = 3000, float extent = 1.2f) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  def.threadCount = threads;
  ParticleSystem system(def);
  std::mt19937 rng(12345);  // Same stream for every system in one run: only equality matters.
  std::uniform_real_distribution<float> coord(-extent, extent);
  std::uniform_real_distribution<float> speed(-3.0f, 3.0f);
  std::vector<Vec2> positions(count), velocities(count);
  for (std::uint32_t k = 0; k < count; ++k) {
    positions[k] = {coord(rng), coord(rng)};
    velocities[k] = {speed(rng), speed(rng)};
  }
  ParticleBatchDef batch;
  batch.positions = positions;
  batch.velocities = velocities;
  system.createParticles(batch);
  return system;
}

// Steps all systems side by side and compares each with the first after every step.
void stepSideBySide(std::vector<ParticleSystem>& systems, const std::vector<std::string>& names, int steps,
                    std::int32_t iterations) {
  ASSERT_GE(systems.size(), 2u);
  {
    const std::string diff0 = compareStates(systems[0], systems[1]);
    ASSERT_TRUE(diff0.empty()) << "initial states differ: " << diff0;
  }
  for (int step = 1; step <= steps; ++step) {
    for (ParticleSystem& s : systems) s.step(kTimeStep, iterations);
    for (std::size_t k = 1; k < systems.size(); ++k) {
      const std::string diff = compareStates(systems[0], systems[k]);
      ASSERT_TRUE(diff.empty()) << names[k] << " diverges from " << names[0] << " first at step " << step << ": "
                                << diff;
    }
  }
}

TEST(Determinism, WaterBoxBitIdenticalOnOneTwoThreeAndEightThreads) {
  const auto control = allowThreads(8);
  std::vector<ParticleSystem> systems;
  std::vector<std::string> names;
  for (std::int32_t threads : {1, 2, 3, 8}) {
    systems.push_back(waterBox(threads));
    names.push_back(std::to_string(threads) + " threads");
  }
  ASSERT_GT(systems[0].particleCount(), 2500u);  // ~1000 water + ~1650 wall particles.
  stepSideBySide(systems, names, 40, 2);
  // The scene did something: many contacts, in two tiles or more, which the contact search
  // takes as one task each. Each parity phase of the tile loops then holds one tile and the
  // per-particle loops one chunk, so those run inline here: material_determinism_test.cpp
  // has the scene on which they run in parallel.
  EXPECT_GE(systems[0].profile().tileCount, 2u);
  EXPECT_GT(systems[0].profile().contactCount, systems[0].particleCount());
}

TEST(Determinism, RandomVelocitiesBitIdenticalOnOneTwoThreeAndEightThreads) {
  const auto control = allowThreads(8);
  std::vector<ParticleSystem> systems;
  std::vector<std::string> names;
  for (std::int32_t threads : {1, 2, 3, 8}) {
    systems.push_back(randomVelocityScene(threads));
    names.push_back(std::to_string(threads) + " threads");
  }
  stepSideBySide(systems, names, 30, 2);
  EXPECT_GE(systems[0].profile().tileCount, 2u);
}

// Above the 16384-particle chunk size every per-particle loop, the cell-key reduction and
// the radix sort run on several chunks; a few steps only, to stay fast under sanitizers.
TEST(Determinism, MultiChunkSceneBitIdenticalOnOneAndThreeThreads) {
  const auto control = allowThreads(3);
  std::vector<ParticleSystem> systems;
  systems.push_back(randomVelocityScene(1, 20000, 3.0f));
  systems.push_back(randomVelocityScene(3, 20000, 3.0f));
  stepSideBySide(systems, {"1 thread", "3 threads"}, 4, 1);
}

TEST(Determinism, ChangingThreadCountBetweenStepsMatchesOneThread) {
  const auto control = allowThreads(3);
  ParticleSystem reference = randomVelocityScene(1);
  ParticleSystem changing = randomVelocityScene(1);
  const std::int32_t schedule[] = {1, 2, 3, 1, 3, 2};
  for (int step = 1; step <= 48; ++step) {
    const std::int32_t threads = schedule[(step - 1) / 8];
    changing.setThreadCount(threads);
    ASSERT_EQ(changing.threadCount(), threads);
    reference.step(kTimeStep, 2);
    changing.step(kTimeStep, 2);
    const std::string diff = compareStates(reference, changing);
    ASSERT_TRUE(diff.empty()) << "after switching to " << threads << " threads, diverges at step " << step << ": "
                              << diff;
  }
}

TEST(Determinism, StateHashEqualForAllThreadCountsAfter100Steps) {
  const auto control = allowThreads(8);
  std::vector<std::uint64_t> hashes;
  for (std::int32_t threads : {1, 2, 3, 8}) {
    ParticleSystem system = waterBox(threads, 600);
    for (int step = 0; step < 100; ++step) system.step(kTimeStep, 1);
    hashes.push_back(stateHash(system));
  }
  for (std::size_t k = 1; k < hashes.size(); ++k) EXPECT_EQ(hashes[k], hashes[0]) << "thread count index " << k;
}

// The state hash covers each particle's position and velocity and which handle (slot and
// generation) holds them: a change to any one of these must change it, or the hash
// comparisons above and the goldens below could pass vacuously. It does not cover flags,
// colours, lifetimes or groups; the side-by-side tests compare those bitwise.
TEST(Determinism, StateHashSeesPositionsVelocitiesAndHandles) {
  ParticleSystem system = randomVelocityScene(1, 64, 0.5f);
  system.step(kTimeStep, 1);
  const std::uint64_t base = stateHash(system);
  const ParticleHandle h = system.handleAt(5), other = system.handleAt(40);
  const Vec2 p = system.position(h), v = system.velocity(h);
  auto put = [&](ParticleHandle handle, Vec2 position, Vec2 velocity) {
    system.setPosition(handle, position);
    system.setVelocity(handle, velocity);
  };
  // Each component by one ulp, and back.
  for (int component = 0; component < 4; ++component) {
    Vec2 state[2] = {p, v};
    float& value =
        component < 2 ? (component == 0 ? state[0].x : state[0].y) : (component == 2 ? state[1].x : state[1].y);
    value = std::nextafter(value, 1e9f);
    put(h, state[0], state[1]);
    EXPECT_NE(stateHash(system), base) << "component " << component << " of (x, y, vx, vy)";
    put(h, p, v);
    EXPECT_EQ(stateHash(system), base);
  }
  // Two particles trade states: the same positions and velocities, held by other handles.
  const Vec2 po = system.position(other), vo = system.velocity(other);
  put(h, po, vo);
  put(other, p, v);
  EXPECT_NE(stateHash(system), base) << "the hash does not see which handle holds which state";
  put(h, p, v);
  put(other, po, vo);
  ASSERT_EQ(stateHash(system), base);
  // The particle removed and made again with the same state: it takes back its slot (the
  // most recently freed) with the next generation, and nothing else the hash covers changes.
  ASSERT_EQ(system.destroyParticlesInShape(Shape::circle(p, 1e-4f), Transform{}), 1u);
  ParticleDef again;
  again.position = p;
  again.velocity = v;
  const ParticleHandle reborn = system.createParticle(again);
  ASSERT_EQ(reborn.slot, h.slot);
  ASSERT_NE(reborn.generation, h.generation);
  EXPECT_NE(stateHash(system), base) << "the hash does not see the handle's generation";
}

// A fixed small scene built without random-number distributions (whose output is
// implementation-defined): a 24 x 16 water block with a deterministic velocity pattern,
// falling onto a floor of wall particles.
ParticleSystem goldenScene(std::int32_t threads) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  def.threadCount = threads;
  ParticleSystem system(def);
  std::vector<Vec2> floor;
  for (int i = -4; i < 44; ++i)
    for (int j = 0; j < 3; ++j) floor.push_back({0.05f * static_cast<float>(i), -0.05f * static_cast<float>(j)});
  ParticleBatchDef walls;
  walls.flags = kWallParticle;
  walls.positions = floor;
  system.createParticles(walls);
  std::vector<Vec2> positions, velocities;
  std::uint32_t lcg = 1u;
  auto next = [&lcg] {  // Numerical Recipes LCG -> [-1, 1) exactly in float.
    lcg = lcg * 1664525u + 1013904223u;
    return static_cast<float>(static_cast<std::int32_t>(lcg >> 8) - (1 << 23)) / static_cast<float>(1 << 23);
  };
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 24; ++i) {
      positions.push_back({0.2f + 0.075f * static_cast<float>(i), 0.1f + 0.075f * static_cast<float>(j)});
      velocities.push_back({0.5f * next(), 0.5f * next()});
    }
  ParticleBatchDef water;
  water.positions = positions;
  water.velocities = velocities;
  system.createParticles(water);
  return system;
}

// GOLDEN HASH: this constant pins the model's exact arithmetic (stage order, formulas,
// summation order, contact order, rounding). Every build (SIMD and scalar, SURGE_SIMD ON or
// OFF, any -march, any thread count) must reproduce it bit for bit. If this test fails and you
// did NOT mean to change the model, you broke determinism or the arithmetic. If you changed
// the model on purpose, regenerate: run
//   surge_tests --gtest_filter='Determinism.GoldenHash*'
// and copy the "measured" value printed in the failure message here (and note the change in
// docs/), after checking that a SURGE_SIMD=OFF build and another thread count measure the
// same value. Measured at 610c222 with gcc 12, Release: SURGE_SIMD=ON (AVX-512) and
// SURGE_SIMD=OFF agree, on 1 and 3 threads.
// History: 0x68427e6a287b04f7 at 8f03d0a (contact-by-contact Gauss-Seidel damping); changed on
// purpose by a86b1e4 (batched solve layout) and 610c222 (wall particles take no share of a
// pair exchange; the golden scene stands on a wall floor).
constexpr std::uint64_t kGoldenHash60Steps = 0xb5a4d13fbb996794ull;

TEST(Determinism, GoldenHashAfter60Steps) {
  const auto control = allowThreads(3);
  for (std::int32_t threads : {1, 3}) {
    ParticleSystem system = goldenScene(threads);
    ASSERT_EQ(system.particleCount(), 48u * 3u + 24u * 16u);
    for (int step = 0; step < 60; ++step) system.step(kTimeStep, 3);
    const std::uint64_t measured = stateHash(system);
    EXPECT_EQ(measured, kGoldenHash60Steps)
        << "threads " << threads << ", measured 0x" << std::hex << measured << "ull";
  }
}

// A second golden over several tiles: the golden scene above fits in one tile, so it does
// not pin the order in which tiles (even, then odd) add to the particles they share. The
// water box is built from lattices only (no random-number distributions). Same rules as
// kGoldenHash60Steps for changing it. First measured at 1dd2cb7 with gcc 12, Release: SIMD
// (AVX-512) and scalar kernels agree, on 1 and 3 threads (the changes since 763a436 kept
// the six bundled scenes' state hashes, so this is 763a436's arithmetic too).
constexpr std::uint64_t kGoldenHashTiled = 0x0ac5405da2e4c110ull;

std::uint64_t tiledGoldenRun(std::int32_t threads, bool simd) {
  ParticleSystem system = waterBox(threads, 6000);
  system.setSimdEnabled(simd);
  std::uint32_t incrementalSorts = 0;
  for (int step = 0; step < 40; ++step) {
    system.step(kTimeStep, 3);
    incrementalSorts += system.profile().incrementalSorts;
  }
  EXPECT_GE(system.profile().tileCount, 3u);
  // The hash was recorded when every substep ran the full radix sort: the incremental sort
  // (resort.h) must give the same bits, so this run has to use it.
  EXPECT_GE(incrementalSorts, 60u) << "of 120 substeps";
  return stateHash(system);
}

TEST(Determinism, GoldenHashOverSeveralTiles) {
  const auto control = allowThreads(3);
  for (std::int32_t threads : {1, 3}) {
    for (bool simd : {true, false}) {
      const std::uint64_t measured = tiledGoldenRun(threads, simd);
      EXPECT_EQ(measured, kGoldenHashTiled)
          << "threads " << threads << (simd ? " simd" : " scalar") << ", measured 0x" << std::hex << measured << "ull";
    }
  }
}

#if SURGE_SIMD
// The scalar instantiation of every kernel (setSimdEnabled(false)) gives the same bits as
// the SIMD one, for the whole step, every step.
TEST(Determinism, ScalarKernelsMatchSimdKernelsEveryStep) {
  for (int scene = 0; scene < 2; ++scene) {
    std::vector<ParticleSystem> systems;
    systems.push_back(scene == 0 ? waterBox(1) : randomVelocityScene(1));
    systems.push_back(scene == 0 ? waterBox(1) : randomVelocityScene(1));
    ASSERT_TRUE(systems[0].simdEnabled());
    systems[1].setSimdEnabled(false);
    stepSideBySide(systems, {"SIMD", "scalar"}, 30, 2);
  }
}

TEST(Determinism, GoldenHashWithScalarKernels) {
  ParticleSystem system = goldenScene(1);
  system.setSimdEnabled(false);
  for (int step = 0; step < 60; ++step) system.step(kTimeStep, 3);
  const std::uint64_t measured = stateHash(system);
  EXPECT_EQ(measured, kGoldenHash60Steps) << "measured 0x" << std::hex << measured << "ull";
}
#endif

}  // namespace
}  // namespace surge

#pragma once
// A small C API world for the tests (a floor, a dynamic box, water and one particle), and a
// snapshot of everything a refused call must leave as it was.

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "surge/surge.h"

namespace surge::capi_test {

inline bool operator==(surge_vec2 a, surge_vec2 b) { return a.x == b.x && a.y == b.y; }

/// Everything observable that a refused call must not change.
struct Snapshot {
  std::uint64_t hash = 0;
  std::uint32_t particles = 0, groups = 0, bodies = 0, fixtures = 0;
  surge_vec2 gravity{};
  std::int32_t velocityIterations = 0, positionIterations = 0, particleIterations = 0, threads = 0;
  float radius = 0, damping = 0, gravityScale = 0;
  std::vector<std::uint32_t> flags;
  bool operator==(const Snapshot&) const = default;
};

class TestWorld {
 public:
  /// max_count 400; a static floor (box fixture) at y = 0, a dynamic box above it, a water
  /// group and one particle.
  TestWorld();
  ~TestWorld();
  TestWorld(const TestWorld&) = delete;
  TestWorld& operator=(const TestWorld&) = delete;

  Snapshot snapshot() const;

  surge_world_id world{};
  surge_body_id floor{}, box{};
  surge_fixture_id floorFixture{}, boxFixture{};
  surge_group_id water{};
  surge_particle_id particle{};
};

/// Fails the test (at the caller's line) unless `status` is SURGE_OK.
#define SURGE_OK_OR_FAIL(call) ASSERT_EQ((call), SURGE_OK) << #call << ": " << surge_last_error()
#define SURGE_EXPECT_OK(call) EXPECT_EQ((call), SURGE_OK) << #call << ": " << surge_last_error()

}  // namespace surge::capi_test

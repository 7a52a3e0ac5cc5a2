// The step's kernels one by one: the scalar instantiation against the SIMD one on random
// input (bitwise, with odd lengths and unaligned starts so the tails run; for the contact
// solve, contact counts that leave the last batch partly padding), and each kernel against a
// tiny hand-computed case. The hand-computed checks run for every lane set that is
// built, so a scalar-only build (SURGE_SIMD=OFF) still tests the kernels' physics.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "cell_grid.h"
#include "contact_buffer.h"
#include "contacts.h"
#include "integrate.h"
#include "kernels/contact_search.h"
#include "kernels/integrate_kernels.h"
#include "kernels/kernel_table.h"
#include "kernels/pressure_kernels.h"
#include "pressure.h"
#include "surge/particle_flags.h"
#include "surge/particle_system.h"
#include "surge/simd/wide.h"
#include "system_state.h"
#include "test_access.h"

namespace surge::detail {
namespace {

using simd::ScalarLanes;

template <class T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

template <class T>
std::size_t firstDifference(const std::vector<T>& a, const std::vector<T>& b) {
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(T)) != 0) return i;
  return std::min(a.size(), b.size());
}

std::uint32_t bits(float f) { return std::bit_cast<std::uint32_t>(f); }

[[maybe_unused]] std::vector<float> randomFloats(std::mt19937& rng, std::size_t n, float lo, float hi) {
  std::uniform_real_distribution<float> d(lo, hi);
  std::vector<float> v(n);
  for (float& f : v) f = d(rng);
  return v;
}

struct RawContact {
  std::uint32_t a, b;
  float w, nx, ny;
};

// Lays contacts out as the solver expects (contact_buffer.h): kSolveBatch segments of
// consecutive contacts, slot i * kSolveBatch + s holding contact i of segment s, and unused
// slots of the last rows filled with padding contacts (a == b == `pad`, zero weight/normal).
ContactBuffer batchedLayout(const std::vector<RawContact>& list, std::uint32_t pad) {
  const std::size_t rows = (list.size() + kSolveBatch - 1) / kSolveBatch;
  ContactBuffer c;
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t segment = 0; segment < kSolveBatch; ++segment) {
      const std::size_t k = segment * rows + i;
      const RawContact r = k < list.size() ? list[k] : RawContact{pad, pad, 0.0f, 0.0f, 0.0f};
      c.a.push_back(r.a), c.b.push_back(r.b), c.weight.push_back(r.w);
      c.normalX.push_back(r.nx), c.normalY.push_back(r.ny);
    }
  }
  return c;
}

[[maybe_unused]] ContactBuffer randomContacts(std::mt19937& rng, std::size_t count, std::uint32_t particles) {
  std::vector<RawContact> list;
  std::uniform_int_distribution<std::uint32_t> index(0, particles - 2);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f), angle(0.0f, 6.2831853f);
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t a = index(rng);
    std::uniform_int_distribution<std::uint32_t> above(a + 1, particles - 1);
    const float t = angle(rng);
    list.push_back({a, above(rng), unit(rng), std::cos(t), std::sin(t)});
  }
  return batchedLayout(list, 0);
}

// ---- Hand-computed physics (every built lane set) ---------------------------------------

template <class Lanes>
void checkPressureFieldByHand() {
  // weights -> pressure = min(2 * max(0, w - 1), 1.5); gravity adds (0.25, -0.1) to v.
  std::vector<float> weight{0.0f, 0.5f, 1.0f, 1.25f, 1.5f, 1.75f, 5.0f};
  std::vector<float> expected{0.0f, 0.0f, 0.0f, 0.5f, 1.0f, 1.5f, 1.5f};
  const std::size_t n = weight.size();
  std::vector<float> pressure(n, -1.0f), vx(n, 1.0f), vy(n, 2.0f);
  PressureFieldParams p;
  p.gravityVelocityX = 0.25f;
  p.gravityVelocityY = -0.125f;
  p.pressurePerWeight = 2.0f;
  p.maxPressure = 1.5f;
  computePressureField<Lanes>(0, n, weight.data(), pressure.data(), vx.data(), vy.data(), p);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(pressure[i], expected[i]) << "weight " << weight[i];
    EXPECT_EQ(vx[i], 1.25f);
    EXPECT_EQ(vy[i], 1.875f);
  }
}

// Two particles in contact: w = 0.4, n = (0.6, 0.8), pressures 2 and 3, at rest. The impulse
// is dt / (density D) * w * (h_a + h_b) * n, applied -f to a and +f to b; afterwards they
// separate, so there is no damping.
template <class Lanes>
void checkPairPressureByHand() {
  const double dt = 0.01, density = 1.5, diameter = 0.1, w = 0.4, ha = 2.0, hb = 3.0;
  // Padding contacts name particle 2, which must stay untouched.
  const ContactBuffer c = batchedLayout({{0, 1, 0.4f, 0.6f, 0.8f}}, 2);
  ASSERT_EQ(c.size(), kSolveBatch);
  std::vector<float> pressure{2.0f, 3.0f, 7.0f}, vx{0.0f, 0.0f, 0.25f}, vy{0.0f, 0.0f, -0.25f};
  ContactSolveParams p;
  p.velocityPerPressure = static_cast<float>(dt / (density * diameter));
  p.linearDamping = 1.0f;
  p.quadraticDamping = 1.0f / 10.0f;
  solvePressureAndDamping<Lanes>(c, pressure.data(), vx.data(), vy.data(), p);
  const double f = dt / (density * diameter) * w * (ha + hb);
  EXPECT_NEAR(vx[1], f * 0.6, 1e-6);
  EXPECT_NEAR(vy[1], f * 0.8, 1e-6);
  EXPECT_GT(vx[1], 0.0f);
  // Equal and opposite, to the bit.
  EXPECT_EQ(bits(vx[0]), bits(-vx[1]));
  EXPECT_EQ(bits(vy[0]), bits(-vy[1]));
  EXPECT_EQ(vx[2], 0.25f);  // Padding contacts add nothing.
  EXPECT_EQ(vy[2], -0.25f);
}

// Damping: v_a = (u, 0), v_b = (-u, 0), n = (1, 0), so vn = -2u; the factor is
// max(dampingStrength * w, min(-vn / v_c, 0.5)) and each side loses factor * 2u.
template <class Lanes>
void checkDampingByHand() {
  struct Case {
    float w, u;
    float expectedA;  // v_a.x after damping.
  };
  // v_c = 10: (w 0.3, u 1): max(0.3, 0.2) = 0.3 -> 1 - 0.6; (w 0.05, u 1): max(0.05, 0.2) = 0.2
  // -> 1 - 0.4; (w 0.05, u 10): max(0.05, min(2, 0.5)) = 0.5 -> 10 - 10 = 0 (fully inelastic).
  for (const Case k : {Case{0.3f, 1.0f, 0.4f}, Case{0.05f, 1.0f, 0.6f}, Case{0.05f, 10.0f, 0.0f}}) {
    const ContactBuffer c = batchedLayout({{0, 1, k.w, 1.0f, 0.0f}}, 0);
    std::vector<float> pressure{0.0f, 0.0f}, vx{k.u, -k.u}, vy{0.5f, 0.5f};
    ContactSolveParams p;
    p.velocityPerPressure = 0.1f;
    p.linearDamping = 1.0f;
    p.quadraticDamping = 0.1f;
    solvePressureAndDamping<Lanes>(c, pressure.data(), vx.data(), vy.data(), p);
    EXPECT_NEAR(vx[0], k.expectedA, 1e-6) << "w " << k.w << " u " << k.u;
    EXPECT_EQ(vx[1], -vx[0]);  // Equal and opposite (value, so +0 and -0 compare equal).
    EXPECT_EQ(vy[0], 0.5f);    // Only the normal component is damped.
    EXPECT_EQ(vy[1], 0.5f);
  }
  // Separating or sliding pairs are not damped at all.
  for (const auto& v : {std::vector<float>{-1.0f, 1.0f}, std::vector<float>{0.0f, 0.0f}}) {
    const ContactBuffer c = batchedLayout({{0, 1, 0.9f, 1.0f, 0.0f}}, 0);
    std::vector<float> pressure{0.0f, 0.0f}, vx = v, vy{3.0f, -3.0f};
    ContactSolveParams p;
    p.linearDamping = 1.0f;
    p.quadraticDamping = 0.1f;
    solvePressureAndDamping<Lanes>(c, pressure.data(), vx.data(), vy.data(), p);
    EXPECT_EQ(vx, v);
    EXPECT_EQ(vy, (std::vector<float>{3.0f, -3.0f}));
  }
}

// The batched Gauss-Seidel of contact_buffer.h: contacts of one batch take their damping
// from the velocities at the start of the batch; a later batch sees the earlier batch's
// result. Particles 0, 1, 2 on a line, v = (1, 0, -1), contacts (0, 1) and (1, 2) with w 0.3,
// n = +x, v_c = 10 (factor max(0.3, min(-vn / 10, 0.5))).
template <class Lanes>
void checkBatchOrderByHand() {
  ContactSolveParams p;
  p.linearDamping = 1.0f;
  p.quadraticDamping = 0.1f;
  const std::vector<float> pressure(3, 0.0f);
  {  // Same batch (two segments of one row): both see v = (1, 0, -1).
    const ContactBuffer c = batchedLayout({{0, 1, 0.3f, 1.0f, 0.0f}, {1, 2, 0.3f, 1.0f, 0.0f}}, 0);
    ASSERT_EQ(c.size(), kSolveBatch);
    std::vector<float> vx{1.0f, 0.0f, -1.0f}, vy(3, 0.0f);
    solvePressureAndDamping<Lanes>(c, pressure.data(), vx.data(), vy.data(), p);
    EXPECT_NEAR(vx[0], 0.7f, 1e-6f);
    EXPECT_NEAR(vx[1], 0.0f, 1e-6f);
    EXPECT_NEAR(vx[2], -0.7f, 1e-6f);
  }
  {  // Two batches: (0, 1) first, then (1, 2) sees v_1 = 0.3: vn = -1.3, f = 0.3 * -1.3.
    ContactBuffer c = batchedLayout({{0, 1, 0.3f, 1.0f, 0.0f}}, 0);
    const ContactBuffer second = batchedLayout({{1, 2, 0.3f, 1.0f, 0.0f}}, 0);
    for (std::size_t k = 0; k < second.size(); ++k) {
      c.a.push_back(second.a[k]), c.b.push_back(second.b[k]), c.weight.push_back(second.weight[k]);
      c.normalX.push_back(second.normalX[k]), c.normalY.push_back(second.normalY[k]);
    }
    std::vector<float> vx{1.0f, 0.0f, -1.0f}, vy(3, 0.0f);
    solvePressureAndDamping<Lanes>(c, pressure.data(), vx.data(), vy.data(), p);
    EXPECT_NEAR(vx[0], 0.7f, 1e-6f);
    EXPECT_NEAR(vx[1], -0.09f, 1e-6f);
    EXPECT_NEAR(vx[2], -0.61f, 1e-6f);
  }
}

// With wall flags a wall particle (inverse mass 0) takes no share and its partner takes the
// whole exchange (2f).
template <class Lanes>
void checkWallShareByHand() {
  const std::vector<std::uint32_t> flags{0u, kWallParticle};
  ContactSolveParams p;
  p.velocityPerPressure = 0.1f;
  p.linearDamping = 1.0f;
  p.quadraticDamping = 0.1f;
  {  // Pressure at rest: f = 0.1 * 0.4 * (2 + 3) = 0.2 along n = +x, all of it on particle 0.
    ContactBuffer c = batchedLayout({{0, 1, 0.4f, 1.0f, 0.0f}}, 0);
    computeWallBits(c, flags.data());
    const std::vector<float> pressure{2.0f, 3.0f};
    std::vector<float> vx(2, 0.0f), vy(2, 0.0f);
    solvePressureAndDamping<Lanes>(c, pressure.data(), vx.data(), vy.data(), p, true);
    EXPECT_NEAR(vx[0], -0.4f, 1e-6f);
    EXPECT_EQ(vx[1], 0.0f);
    EXPECT_EQ(vy[1], 0.0f);
  }
  {  // Damping of particle 0 running into the wall at 1 m/s: factor 0.3, v_0 = 1 - 2 * 0.3.
    ContactBuffer c = batchedLayout({{0, 1, 0.3f, 1.0f, 0.0f}}, 0);
    computeWallBits(c, flags.data());
    const std::vector<float> pressure{0.0f, 0.0f};
    std::vector<float> vx{1.0f, 0.0f}, vy(2, 0.0f);
    solvePressureAndDamping<Lanes>(c, pressure.data(), vx.data(), vy.data(), p, true);
    EXPECT_NEAR(vx[0], 0.4f, 1e-6f);
    EXPECT_EQ(vx[1], 0.0f);
  }
}

// Speeds above the limit are scaled to exactly the limit (direction kept); speeds at or below
// it are left alone; then p += dt v.
template <class Lanes>
void checkVelocityLimitByHand() {
  std::vector<float> vx{20.0f, 30.0f, 6.0f, 3.0f, -40.0f, 0.0f, 1e30f};
  std::vector<float> vy{0.0f, 40.0f, 8.0f, -4.0f, 0.0f, 0.0f, 1e30f};
  const std::size_t n = vx.size();
  std::vector<float> x(n, 1.0f), y(n, -1.0f);
  const std::vector<float> vx0 = vx, vy0 = vy;
  limitVelocityAndMove<Lanes>(0, n, x.data(), y.data(), vx.data(), vy.data(), 0.5f, 10.0f);
  EXPECT_EQ(vx[0], 10.0f);  // 20 -> exactly 10 (sqrt(100 / 400) = 0.5)
  EXPECT_EQ(vy[0], 0.0f);
  EXPECT_NEAR(std::hypot(vx[1], vy[1]), 10.0, 1e-5);  // (30, 40) -> (6, 8)
  EXPECT_NEAR(vx[1], 6.0f, 1e-5f);
  EXPECT_NEAR(vy[1], 8.0f, 1e-5f);
  EXPECT_EQ(vx[2], 6.0f);  // |(6, 8)| = 10 is not above the limit: untouched.
  EXPECT_EQ(vy[2], 8.0f);
  EXPECT_EQ(vx[3], 3.0f);
  EXPECT_EQ(vy[3], -4.0f);
  EXPECT_EQ(vx[4], -10.0f);
  EXPECT_EQ(vx[5], 0.0f);
  EXPECT_TRUE(std::isfinite(vx[6]) && std::isfinite(vy[6]));  // |v|^2 overflows: still finite.
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_LE(std::hypot(vx[i], vy[i]), 10.0 * (1 + 1e-6)) << i;
    EXPECT_EQ(x[i], 1.0f + 0.5f * vx[i]) << i;
    EXPECT_EQ(y[i], -1.0f + 0.5f * vy[i]) << i;
  }
}

TEST(Kernels, PressureFieldByHandScalar) { checkPressureFieldByHand<ScalarLanes>(); }
TEST(Kernels, PairPressureImpulseByHandScalar) { checkPairPressureByHand<ScalarLanes>(); }
TEST(Kernels, DampingByHandScalar) { checkDampingByHand<ScalarLanes>(); }
TEST(Kernels, BatchOrderByHandScalar) { checkBatchOrderByHand<ScalarLanes>(); }
TEST(Kernels, WallShareByHandScalar) { checkWallShareByHand<ScalarLanes>(); }
TEST(Kernels, VelocityLimitByHandScalar) { checkVelocityLimitByHand<ScalarLanes>(); }

TEST(Kernels, CellKeysByHandScalar) {
  // D = 0.5: columns/rows floor(x / 0.5). Box: columns -2..1, rows -1..2, rowStride 4 + 2.
  const std::vector<float> x{-1.0f, 0.9f, -0.01f, 0.0f, 0.74f};
  const std::vector<float> y{-0.5f, 1.2f, 0.0f, -0.01f, 1.0f};
  const CellGrid grid = computeCellGrid(x, y, 0.5f);
  EXPECT_EQ(grid.minColumn, -2);
  EXPECT_EQ(grid.minRow, -1);
  EXPECT_EQ(grid.rowStride, 6u);
  ASSERT_TRUE(grid.narrowKeys);
  CellKeys keys;
  EXPECT_FALSE(computeCellKeys(detail::scalarKernels(), grid, x, y, keys));
  // key = (row + 1) * 6 + (column + 2 + 1)
  const std::vector<std::uint32_t> expected{0 * 6 + 1, 3 * 6 + 4, 1 * 6 + 2, 0 * 6 + 3, 3 * 6 + 4};
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(keys.narrow[i], expected[i]) << i;
    EXPECT_EQ(keys.order[i], i);
    EXPECT_EQ(cellKeyOf(grid, x[i], y[i]), expected[i]);
  }
  EXPECT_EQ(keys.narrow[x.size()], 0xFFFFFFFFu);  // sentinel
}

#if SURGE_SIMD
using simd::WideLanes;
constexpr std::size_t W = WideLanes::width;

TEST(Kernels, PressureFieldByHandSimd) { checkPressureFieldByHand<WideLanes>(); }
TEST(Kernels, PairPressureImpulseByHandSimd) { checkPairPressureByHand<WideLanes>(); }
TEST(Kernels, DampingByHandSimd) { checkDampingByHand<WideLanes>(); }
TEST(Kernels, BatchOrderByHandSimd) { checkBatchOrderByHand<WideLanes>(); }
TEST(Kernels, WallShareByHandSimd) { checkWallShareByHand<WideLanes>(); }
TEST(Kernels, VelocityLimitByHandSimd) { checkVelocityLimitByHand<WideLanes>(); }

// Lengths around the vector width and a few odd larger ones, with unaligned starts.
std::vector<std::pair<std::size_t, std::size_t>> ranges() {
  std::vector<std::pair<std::size_t, std::size_t>> r;
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, W - 1, W, W + 1, 2 * W + 3, 3 * W - 1, std::size_t{1001}})
    for (std::size_t begin : {std::size_t{0}, std::size_t{1}, std::size_t{5}}) r.emplace_back(begin, begin + n);
  return r;
}

TEST(Kernels, PressureFieldScalarMatchesSimd) {
  std::mt19937 rng(1);
  for (const auto& [begin, end] : ranges()) {
    const std::size_t size = end + 7;
    const std::vector<float> weight = randomFloats(rng, size, 0.0f, 6.0f);
    std::vector<float> vx = randomFloats(rng, size, -5.0f, 5.0f), vy = randomFloats(rng, size, -5.0f, 5.0f);
    std::vector<float> pressure(size, 123.0f);
    PressureFieldParams p;
    p.gravityVelocityX = 0.001f;
    p.gravityVelocityY = -10.0f / 180.0f;
    p.pressurePerWeight = 0.05f * 3240.0f;
    p.maxPressure = 0.25f * 3240.0f;
    std::vector<float> vxS = vx, vyS = vy, pS = pressure, vxW = vx, vyW = vy, pW = pressure;
    computePressureField<ScalarLanes>(begin, end, weight.data(), pS.data(), vxS.data(), vyS.data(), p);
    computePressureField<WideLanes>(begin, end, weight.data(), pW.data(), vxW.data(), vyW.data(), p);
    EXPECT_TRUE(sameBits(pS, pW)) << "[" << begin << ", " << end << ") pressure at " << firstDifference(pS, pW);
    EXPECT_TRUE(sameBits(vxS, vxW)) << "[" << begin << ", " << end << ") vx at " << firstDifference(vxS, vxW);
    EXPECT_TRUE(sameBits(vyS, vyW)) << "[" << begin << ", " << end << ") vy at " << firstDifference(vyS, vyW);
    // Outside the range nothing was written.
    for (std::size_t i = 0; i < begin; ++i) ASSERT_EQ(pW[i], 123.0f);
    for (std::size_t i = end; i < size; ++i) ASSERT_EQ(pW[i], 123.0f);
  }
}

// With LiquidFun's exceptions: no weight pressure for powder and tensile particles, static
// pressure added where flagged (both on some particles), against the rule by hand.
TEST(Kernels, PressureFieldFlagExceptionsScalarMatchesSimdAndTheRule) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> pick(0, 3);
  for (const auto& [begin, end] : ranges()) {
    const std::size_t size = end + 7;
    const std::vector<float> weight = randomFloats(rng, size, 0.0f, 6.0f);
    const std::vector<float> extra = randomFloats(rng, size, 0.0f, 50.0f);
    std::vector<std::uint32_t> flags(size);
    for (std::uint32_t& f : flags) {
      const int k = pick(rng);
      f = k == 0 ? 0u : k == 1 ? kPowderParticle : k == 2 ? kStaticPressureParticle : kTensileParticle | kStaticPressureParticle;
    }
    std::vector<float> vx = randomFloats(rng, size, -5.0f, 5.0f), vy = vx;
    PressureFieldParams p;
    p.pressurePerWeight = 0.05f * 3240.0f;
    p.maxPressure = 0.25f * 3240.0f;
    p.flags = flags.data();
    p.noPressureFlags = kPowderParticle | kTensileParticle;
    p.staticPressureFlag = kStaticPressureParticle;
    p.staticPressure = extra.data();
    std::vector<float> pS(size, 123.0f), pW(size, 123.0f), vxS = vx, vyS = vy, vxW = vx, vyW = vy;
    computePressureField<ScalarLanes>(begin, end, weight.data(), pS.data(), vxS.data(), vyS.data(), p);
    computePressureField<WideLanes>(begin, end, weight.data(), pW.data(), vxW.data(), vyW.data(), p);
    EXPECT_TRUE(sameBits(pS, pW)) << "[" << begin << ", " << end << ") pressure at " << firstDifference(pS, pW);
    for (std::size_t i = begin; i < end; ++i) {
      float h = std::min(p.pressurePerWeight * std::max(weight[i] - 1.0f, 0.0f), p.maxPressure);
      if (flags[i] & p.noPressureFlags) h = 0.0f;
      if (flags[i] & kStaticPressureParticle) h += extra[i];
      ASSERT_EQ(pS[i], h) << i;
    }
  }
}

TEST(Kernels, PressureAndDampingScalarMatchesSimdOnRandomContacts) {
  std::mt19937 rng(2);
  // Contact counts around the batch size (the last row partly padding) and larger odd ones.
  const std::size_t batch = kSolveBatch;
  for (std::size_t count :
       {std::size_t{0}, std::size_t{1}, batch - 1, batch, batch + 1, 3 * batch + 5, std::size_t{1237}}) {
    for (std::uint32_t particles : {2u, 7u, 500u}) {  // Few particles: many contacts share one.
      const ContactBuffer contacts = randomContacts(rng, count, particles);
      const std::vector<float> pressure = randomFloats(rng, particles, 0.0f, 800.0f);
      const std::vector<float> vx = randomFloats(rng, particles, -3.0f, 3.0f);
      const std::vector<float> vy = randomFloats(rng, particles, -3.0f, 3.0f);
      ContactSolveParams p;
      p.velocityPerPressure = (1.0f / 180.0f) / (1.0f * 0.1f);
      p.linearDamping = 1.0f;
      p.quadraticDamping = 1.0f / 18.0f;
      // Every third particle is a wall, for the inverse-mass-sharing variant.
      std::vector<std::uint32_t> flags(particles, 0u);
      for (std::uint32_t i = 0; i < particles; i += 3) flags[i] = kWallParticle;
      const std::uint32_t* const variants[] = {nullptr, flags.data()};
      for (const std::uint32_t* wallFlags : variants) {
        std::vector<float> vxS = vx, vyS = vy, vxW = vx, vyW = vy;
        ContactBuffer withShares = contacts;
        if (wallFlags != nullptr) computeWallBits(withShares, wallFlags);
        const bool shares = wallFlags != nullptr;
        solvePressureAndDamping<ScalarLanes>(withShares, pressure.data(), vxS.data(), vyS.data(), p, shares);
        solvePressureAndDamping<WideLanes>(withShares, pressure.data(), vxW.data(), vyW.data(), p, shares);
        const char* variant = wallFlags ? " (walls)" : "";
        EXPECT_TRUE(sameBits(vxS, vxW)) << count << " contacts, " << particles << " particles" << variant << ": vx at "
                                        << firstDifference(vxS, vxW);
        EXPECT_TRUE(sameBits(vyS, vyW)) << count << " contacts, " << particles << " particles" << variant << ": vy at "
                                        << firstDifference(vyS, vyW);
        if (count > 0) {
          EXPECT_FALSE(sameBits(vx, vxW));  // The kernel did something.
        }
      }
    }
  }
}

// The same on the real contacts (in the layout the contact stage writes) and pressures of a
// compressed block in motion.
TEST(Kernels, PressureAndDampingScalarMatchesSimdOnSceneContacts) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  ParticleSystem system(def);
  std::vector<Vec2> positions;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i)  // Compressed: pitch 0.06 < 0.75 D, so pressures are not 0.
      positions.push_back({0.06f * static_cast<float>(i), 0.06f * static_cast<float>(j)});
  ParticleBatchDef batch;
  batch.positions = positions;
  system.createParticles(batch);
  for (int step = 0; step < 3; ++step) system.step(1.0f / 60.0f, 3);
  SystemState& s = TestAccess::state(system);
  const std::size_t n = system.particleCount();
  ASSERT_GE(s.tiles.size(), 1u);
  ContactSolveParams p;
  p.velocityPerPressure = s.substep.dt / (s.def.density * s.substep.diameter);
  p.linearDamping = s.def.dampingStrength;
  p.quadraticDamping = 1.0f / s.substep.criticalVelocity;
  const std::vector<float> pressure(s.pressure.begin(), s.pressure.end());
  ASSERT_EQ(pressure.size(), n);
  ASSERT_GT(*std::max_element(pressure.begin(), pressure.end()), 0.0f);
  std::vector<float> vxS(s.particles.velocityX.begin(), s.particles.velocityX.end());
  std::vector<float> vyS(s.particles.velocityY.begin(), s.particles.velocityY.end());
  std::vector<float> vxW = vxS, vyW = vyS;
  for (std::size_t t = 0; t < s.tiles.size(); ++t) {
    ASSERT_EQ(s.tileContacts[t].size() % kSolveBatch, 0u);
    solvePressureAndDamping<ScalarLanes>(s.tileContacts[t], pressure.data(), vxS.data(), vyS.data(), p);
    solvePressureAndDamping<WideLanes>(s.tileContacts[t], pressure.data(), vxW.data(), vyW.data(), p);
  }
  EXPECT_TRUE(sameBits(vxS, vxW)) << "vx at " << firstDifference(vxS, vxW);
  EXPECT_TRUE(sameBits(vyS, vyW)) << "vy at " << firstDifference(vyS, vyW);
}

TEST(Kernels, VelocityLimitAndMoveScalarMatchesSimd) {
  std::mt19937 rng(3);
  const float maxSpeed = 18.0f;
  for (const auto& [begin, end] : ranges()) {
    const std::size_t size = end + 3;
    // Speeds up to 3x the limit, so about half the particles are clamped.
    std::vector<float> vx = randomFloats(rng, size, -40.0f, 40.0f), vy = randomFloats(rng, size, -40.0f, 40.0f);
    if (size > 4) vx[begin] = maxSpeed, vy[begin] = 0.0f;  // exactly at the limit
    if (size > 4) vx[end - 1 > begin ? end - 1 : begin] = 1e30f;
    std::vector<float> x = randomFloats(rng, size, -100.0f, 100.0f), y = randomFloats(rng, size, -100.0f, 100.0f);
    std::vector<float> xS = x, yS = y, vxS = vx, vyS = vy, xW = x, yW = y, vxW = vx, vyW = vy;
    limitVelocityAndMove<ScalarLanes>(begin, end, xS.data(), yS.data(), vxS.data(), vyS.data(), 1.0f / 180.0f,
                                      maxSpeed);
    limitVelocityAndMove<WideLanes>(begin, end, xW.data(), yW.data(), vxW.data(), vyW.data(), 1.0f / 180.0f, maxSpeed);
    EXPECT_TRUE(sameBits(vxS, vxW)) << "[" << begin << ", " << end << ") vx at " << firstDifference(vxS, vxW);
    EXPECT_TRUE(sameBits(vyS, vyW)) << "[" << begin << ", " << end << ") vy at " << firstDifference(vyS, vyW);
    EXPECT_TRUE(sameBits(xS, xW)) << "[" << begin << ", " << end << ") x at " << firstDifference(xS, xW);
    EXPECT_TRUE(sameBits(yS, yW)) << "[" << begin << ", " << end << ") y at " << firstDifference(yS, yW);
    for (std::size_t i = begin; i < end; ++i) ASSERT_LE(std::hypot(vxW[i], vyW[i]), maxSpeed * (1.0 + 1e-6)) << i;
    for (std::size_t i = end; i < size; ++i) ASSERT_EQ(vxW[i], vx[i]);  // Outside untouched.
  }
}

struct KeyResult {
  std::vector<std::uint32_t> narrow, order;
  std::vector<std::uint64_t> wide;
  bool sorted = false;
};

KeyResult keysOf(const detail::KernelTable& kernels, const CellGrid& grid, const std::vector<float>& x,
                 const std::vector<float>& y) {
  CellKeys keys;
  KeyResult r;
  r.sorted = computeCellKeys(kernels, grid, x, y, keys);
  const std::size_t n = x.size();
  if (grid.narrowKeys)
    r.narrow.assign(keys.narrow.data(), keys.narrow.data() + n + 1);
  else
    r.wide.assign(keys.wide.data(), keys.wide.data() + n + 1);
  r.order.assign(keys.order.data(), keys.order.data() + n);
  return r;
}

void expectSameKeysAs(const KeyResult& s, const KeyResult& w, const CellGrid& grid, const std::vector<float>& x,
                      const std::vector<float>& y, const char* what, int expectSorted);

void expectSameKeys(const std::vector<float>& x, const std::vector<float>& y, float cell, const char* what,
                    int expectSorted = -1) {
  const CellGrid grid = computeCellGrid(x, y, cell);
  const KeyResult s = keysOf(detail::scalarKernels(), grid, x, y);
  // Every width the build and CPU have against the scalar path.
  for (const detail::KernelTable* table : detail::availableKernels()) {
    SCOPED_TRACE(table->name);
    expectSameKeysAs(s, keysOf(*table, grid, x, y), grid, x, y, what, expectSorted);
  }
}

void expectSameKeysAs(const KeyResult& s, const KeyResult& w, const CellGrid& grid, const std::vector<float>& x,
                      const std::vector<float>& y, const char* what, int expectSorted) {
  EXPECT_EQ(s.sorted, w.sorted) << what;
  if (expectSorted >= 0) {
    EXPECT_EQ(w.sorted, expectSorted == 1) << what;
  }
  EXPECT_EQ(s.narrow, w.narrow) << what << " narrow keys, first difference at " << firstDifference(s.narrow, w.narrow);
  EXPECT_EQ(s.wide, w.wide) << what;
  EXPECT_EQ(s.order, w.order) << what;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const std::uint64_t key = grid.narrowKeys ? w.narrow[i] : w.wide[i];
    ASSERT_EQ(key, cellKeyOf(grid, x[i], y[i])) << what << " particle " << i;
    ASSERT_EQ(w.order[i], i);
  }
  const std::uint64_t sentinel = grid.narrowKeys ? w.narrow[x.size()] : w.wide[x.size()];
  EXPECT_EQ(sentinel, keySentinel(grid)) << what;
  // The flag is exactly "keys non-decreasing".
  bool sorted = true;
  for (std::size_t i = 1; i < x.size(); ++i)
    sorted &= (grid.narrowKeys ? w.narrow[i - 1] <= w.narrow[i] : w.wide[i - 1] <= w.wide[i]);
  EXPECT_EQ(w.sorted, sorted) << what;
}

TEST(Kernels, CellKeysScalarMatchesSimd) {
  std::mt19937 rng(4);
  for (const auto& range : ranges()) {
    const std::size_t n = range.second;  // Lengths around the vector width, and odd ones.
    // Random, including negative coordinates and cell boundaries.
    std::vector<float> x = randomFloats(rng, n, -3.0f, 5.0f), y = randomFloats(rng, n, -7.0f, 2.0f);
    for (std::size_t i = 0; i < n; i += 5) x[i] = std::round(x[i] * 10.0f) / 10.0f;  // exact multiples of D
    expectSameKeys(x, y, 0.1f, "random");
    // Sorted input: row-major order of a lattice -> keys non-decreasing.
    std::vector<float> sx(n), sy(n);
    for (std::size_t i = 0; i < n; ++i)
      sx[i] = 0.1f * static_cast<float>(i % 7), sy[i] = 0.1f * static_cast<float>(i / 7);
    expectSameKeys(sx, sy, 0.1f, "sorted", 1);
  }
  // Far coordinates: wide keys (both paths use the scalar key).
  std::vector<float> fx{-1.0e6f, 3.0e6f, 0.0f}, fy{-2.0e5f, 1.0e6f, 0.0f};
  expectSameKeys(fx, fy, 1.0f, "far");
}

// Above the 16384-key chunk: each chunk sorted but not the seam -> not sorted; all sorted ->
// sorted.
TEST(Kernels, CellKeysSortedFlagAcrossChunkSeams) {
  const std::size_t n = 16384 + 2 * W + 3;
  std::vector<float> x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = 0.1f * static_cast<float>(i % 100) + 0.05f;
    y[i] = 0.1f * static_cast<float>(i / 100) + 0.05f;
  }
  expectSameKeys(x, y, 0.1f, "sorted over two chunks", 1);
  // Move the first chunk above the second: chunk 0 and chunk 1 stay internally sorted.
  for (std::size_t i = 0; i < 16384; ++i) y[i] += 1000.0f;
  expectSameKeys(x, y, 0.1f, "unsorted only at the seam", 0);
  // One swap inside the tail (the part after the last full vector) of chunk 1.
  for (std::size_t i = 0; i < 16384; ++i) y[i] -= 1000.0f;
  std::swap(y[n - 1], y[n - 2]), std::swap(x[n - 1], x[n - 2]);
  y[n - 2] += 1.0f;
  expectSameKeys(x, y, 0.1f, "unsorted in the tail", 0);
}
#else
TEST(Kernels, ScalarOnlyBuild) {
  // SURGE_SIMD is off: only the hand-computed checks above run (for ScalarLanes).
  EXPECT_FALSE(simd::kSimdEnabled);
  EXPECT_EQ(simd::DefaultLanes::width, 1u);
}
#endif

}  // namespace
}  // namespace surge::detail

// The material-force kernels (material_forces.h) on hand-built contact buffers: each kernel
// against its formula on a few particles, flag and group gating, powder's weight threshold,
// momentum over a random cloud, padding contacts, and wall shares.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "contact_buffer.h"
#include "kernels/kernel_table.h"
#include "material_forces.h"
#include "particle_store.h"
#include "surge/particle_flags.h"

namespace surge::detail {
namespace {

constexpr float kTol = 1e-6f;

struct RawContact {
  std::uint32_t a, b;
  float w, nx, ny;
  bool wallA = false, wallB = false;  // Whether a, b are wall particles (their shares).
};

// Contacts in the given slot order (padding entries, a == b, may be listed explicitly).
ContactBuffer plainLayout(const std::vector<RawContact>& list) {
  ContactBuffer c;
  for (const RawContact& r : list) {
    c.a.push_back(r.a), c.b.push_back(r.b), c.weight.push_back(r.w);
    c.normalX.push_back(r.nx), c.normalY.push_back(r.ny);
    if (!isPaddingContact(r.a, r.b)) ++c.realCount;
  }
  c.wallBits.resize(ContactBuffer::batchCount(c.size()));
  for (std::size_t k = 0; k < c.wallBits.size(); ++k) c.wallBits[k] = 0;
  for (std::size_t k = 0; k < list.size(); ++k) {
    if (list[k].wallA) c.wallBits[k / kSolveBatch] |= wallBit(k, false);
    if (list[k].wallB) c.wallBits[k / kSolveBatch] |= wallBit(k, true);
  }
  return c;
}

// The solve layout (contact_buffer.h): kSolveBatch segments of consecutive contacts, slot
// i * kSolveBatch + s holding contact i of segment s; unused slots are padding contacts
// (a == b == pad, zero weight and normal, no wall bits), which land between real contacts.
ContactBuffer batchedLayout(const std::vector<RawContact>& list, std::uint32_t pad) {
  const std::size_t rows = (list.size() + kSolveBatch - 1) / kSolveBatch;
  std::vector<RawContact> slots;
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t s = 0; s < kSolveBatch; ++s) {
      const std::size_t k = s * rows + i;
      slots.push_back(k < list.size() ? list[k] : RawContact{pad, pad, 0.0f, 0.0f, 0.0f});
    }
  return plainLayout(slots);
}

struct Particles {
  std::vector<float> vx, vy, weight, depth, tensionX, tensionY;
  std::vector<std::uint32_t> flags;
  std::vector<std::int32_t> group;

  explicit Particles(std::size_t n)
      : vx(n), vy(n), weight(n, 1.0f), depth(n), tensionX(n), tensionY(n), flags(n), group(n, kNoGroup) {}
};

MaterialParams testParams() {
  MaterialParams p;
  p.viscousStrength = 0.3f;
  p.powderImpulse = 0.8f;
  p.repulsiveImpulse = 0.7f;
  p.tensionPressure = 0.4f;
  p.tensionNormal = 0.6f;
  p.maxVelocityChange = 0.5f;
  p.ejectionPerDepth = 2.0f;
  p.minWeight = 1.0f;
  return p;
}

enum class Kernel { kViscous, kPowder, kRepulsive, kTension, kEjection };
constexpr Kernel kAllKernels[] = {Kernel::kViscous, Kernel::kPowder, Kernel::kRepulsive, Kernel::kTension,
                                  Kernel::kEjection};
constexpr std::uint32_t kAllMaterials = kViscousParticle | kPowderParticle | kRepulsiveParticle | kTensileParticle;

const char* name(Kernel k) {
  switch (k) {
    case Kernel::kViscous: return "viscous";
    case Kernel::kPowder: return "powder";
    case Kernel::kRepulsive: return "repulsive";
    case Kernel::kTension: return "tension";
    case Kernel::kEjection: return "ejection";
  }
  return "";
}

// One kernel over one buffer; tension runs both passes from zeroed sums.
// With `lists`, each kernel visits only its listed contacts (listMaterialContacts).
void run(Kernel k, const ContactBuffer& c, Particles& s, const MaterialParams& p, bool shares,
         const MaterialContacts* lists = nullptr) {
  auto pick = [&](const AlignedArray<std::uint32_t>& list) {
    return lists != nullptr ? ContactSelection::of(list) : ContactSelection{};
  };
  const MaterialContacts none;
  const MaterialContacts& l = lists != nullptr ? *lists : none;
  switch (k) {
    case Kernel::kViscous: solveViscous(c, s.flags.data(), s.vx.data(), s.vy.data(), p, shares, pick(l.viscous)); break;
    case Kernel::kPowder: solvePowder(c, s.flags.data(), s.vx.data(), s.vy.data(), p, shares, pick(l.powder)); break;
    case Kernel::kRepulsive:
      solveRepulsive(c, s.flags.data(), s.group.data(), s.vx.data(), s.vy.data(), p, shares, pick(l.repulsive));
      break;
    case Kernel::kTension:
      std::fill(s.tensionX.begin(), s.tensionX.end(), 0.0f);
      std::fill(s.tensionY.begin(), s.tensionY.end(), 0.0f);
      accumulateTension(c, s.flags.data(), s.tensionX.data(), s.tensionY.data(), pick(l.tensile));
      solveTension(c, s.flags.data(), s.weight.data(), s.tensionX.data(), s.tensionY.data(), s.vx.data(), s.vy.data(),
                   p, shares, pick(l.tensile));
      break;
    case Kernel::kEjection:
      solveEjection(c, s.group.data(), s.depth.data(), s.vx.data(), s.vy.data(), p, shares, pick(l.ejection));
      break;
  }
}

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

float unitX(float angle) { return std::cos(angle); }
float unitY(float angle) { return std::sin(angle); }

TEST(MaterialForces, ViscousMatchesFormula) {
  Particles s(3);
  s.vx = {1.0f, -0.5f, 0.25f}, s.vy = {0.0f, 2.0f, -1.0f};
  s.flags = {kWaterParticle, kViscousParticle, kWaterParticle};  // One viscous side (a or b) is enough.
  const float nx = unitX(0.4f), ny = unitY(0.4f);
  // (0, 2) has no viscous particle; the padding contact sits between real ones.
  const ContactBuffer c = plainLayout({{0, 1, 0.7f, 1.0f, 0.0f},
                                       {0, 0, 0.0f, 0.0f, 0.0f},
                                       {0, 2, 0.9f, 0.0f, 1.0f},
                                       {1, 2, 0.5f, nx, ny}});
  const MaterialParams p = testParams();

  // Gauss-Seidel: the last contact sees particle 1 as the first one left it.
  float ex[3] = {1.0f, -0.5f, 0.25f}, ey[3] = {0.0f, 2.0f, -1.0f};
  auto pair = [&](int a, int b, float w) {
    const float fx = p.viscousStrength * w * (ex[b] - ex[a]), fy = p.viscousStrength * w * (ey[b] - ey[a]);
    ex[a] += fx, ey[a] += fy, ex[b] -= fx, ey[b] -= fy;
  };
  pair(0, 1, 0.7f);
  pair(1, 2, 0.5f);

  solveViscous(c, s.flags.data(), s.vx.data(), s.vy.data(), p, false);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.vx[i], ex[i], kTol) << i;
    EXPECT_NEAR(s.vy[i], ey[i], kTol) << i;
  }
}

TEST(MaterialForces, PowderMatchesFormulaAboveWeightThreshold) {
  Particles s(3);
  s.vx = {0.1f, 0.2f, 0.3f}, s.vy = {-0.1f, 0.0f, 0.4f};
  s.flags = {kPowderParticle, kPowderParticle, kWaterParticle};
  const float nx = unitX(2.0f), ny = unitY(2.0f);
  // (0, 1) is above the threshold; (0, 2) below it (w = 0.2 < 0.25) pushes nothing.
  const ContactBuffer c = plainLayout({{0, 1, 0.6f, nx, ny}, {0, 2, 0.2f, 1.0f, 0.0f}, {1, 1, 0.0f, 0.0f, 0.0f}});
  const MaterialParams p = testParams();

  const float f = p.powderImpulse * (0.6f - 0.25f);
  solvePowder(c, s.flags.data(), s.vx.data(), s.vy.data(), p, false);
  EXPECT_NEAR(s.vx[0], 0.1f - f * nx, kTol);
  EXPECT_NEAR(s.vy[0], -0.1f - f * ny, kTol);
  EXPECT_NEAR(s.vx[1], 0.2f + f * nx, kTol);
  EXPECT_NEAR(s.vy[1], 0.0f + f * ny, kTol);
  EXPECT_EQ(s.vx[2], 0.3f);
  EXPECT_EQ(s.vy[2], 0.4f);
}

TEST(MaterialForces, RepulsiveMatchesFormulaBetweenGroupsOnly) {
  Particles s(4);
  s.flags = {kRepulsiveParticle, kRepulsiveParticle, kWaterParticle, kRepulsiveParticle};
  s.group = {3, 3, kNoGroup, kNoGroup};
  const float nx = unitX(-1.0f), ny = unitY(-1.0f);
  const ContactBuffer c = plainLayout({
      {0, 1, 0.8f, 1.0f, 0.0f},  // Same group: skipped.
      {1, 2, 0.5f, nx, ny},      // Group 3 against no group: pushed.
      {2, 3, 0.9f, 0.0f, 1.0f},  // Both without a group (one group id): skipped.
  });
  const MaterialParams p = testParams();

  const float f = p.repulsiveImpulse * 0.5f;
  solveRepulsive(c, s.flags.data(), s.group.data(), s.vx.data(), s.vy.data(), p, false);
  EXPECT_EQ(s.vx[0], 0.0f);
  EXPECT_EQ(s.vy[0], 0.0f);
  EXPECT_NEAR(s.vx[1], -f * nx, kTol);
  EXPECT_NEAR(s.vy[1], -f * ny, kTol);
  EXPECT_NEAR(s.vx[2], f * nx, kTol);
  EXPECT_NEAR(s.vy[2], f * ny, kTol);
  EXPECT_EQ(s.vx[3], 0.0f);
  EXPECT_EQ(s.vy[3], 0.0f);
}

TEST(MaterialForces, TensionMatchesFormula) {
  Particles s(4);
  s.flags = {kTensileParticle, kWaterParticle, kWaterParticle, kWaterParticle};
  s.weight = {1.6f, 0.9f, 0.1f, 3.0f};
  s.vx = {0.5f, 0.0f, -0.25f, 0.0f}, s.vy = {0.0f, 1.0f, 0.0f, 0.0f};
  const float n1x = unitX(0.3f), n1y = unitY(0.3f), n2x = unitX(1.9f), n2y = unitY(1.9f);
  const ContactBuffer c = plainLayout({
      {0, 1, 0.3f, n1x, n1y},
      {0, 2, 0.6f, n2x, n2y},
      {1, 2, 0.5f, 1.0f, 0.0f},  // No tensile particle: no sum, no push.
      {1, 3, 0.4f, 0.0f, 1.0f},  // Likewise.
  });
  MaterialParams p = testParams();
  p.maxVelocityChange = 0.3f;  // Binds for (0, 1) below, not for (0, 2).
  p.minWeight = 0.9f;

  // Pass 1: s = (1 - w) w n, minus on a, plus on b.
  const float s1 = (1.0f - 0.3f) * 0.3f, s2 = (1.0f - 0.6f) * 0.6f;
  const float tx[4] = {-s1 * n1x - s2 * n2x, s1 * n1x, s2 * n2x, 0.0f};
  const float ty[4] = {-s1 * n1y - s2 * n2y, s1 * n1y, s2 * n2y, 0.0f};
  accumulateTension(c, s.flags.data(), s.tensionX.data(), s.tensionY.data());
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(s.tensionX[i], tx[i], kTol) << i;
    EXPECT_NEAR(s.tensionY[i], ty[i], kTol) << i;
  }

  // Pass 2, from the expected sums.
  auto push = [&](int a, int b, float w, float nx, float ny) {
    const float h = s.weight[a] + s.weight[b];
    const float pull = (tx[b] - tx[a]) * nx + (ty[b] - ty[a]) * ny;
    const float raw = p.tensionPressure * (h - 2.0f * p.minWeight) + p.tensionNormal * pull;
    return std::min(raw, p.maxVelocityChange) * w;
  };
  const float f1 = push(0, 1, 0.3f, n1x, n1y), f2 = push(0, 2, 0.6f, n2x, n2y);
  ASSERT_NEAR(f1, p.maxVelocityChange * 0.3f, kTol);  // The cap is exercised...
  ASSERT_LT(f2, p.maxVelocityChange * 0.6f - 0.01f);  // ...and the formula below it.
  solveTension(c, s.flags.data(), s.weight.data(), s.tensionX.data(), s.tensionY.data(), s.vx.data(), s.vy.data(), p,
               false);
  EXPECT_NEAR(s.vx[0], 0.5f - f1 * n1x - f2 * n2x, kTol);
  EXPECT_NEAR(s.vy[0], 0.0f - f1 * n1y - f2 * n2y, kTol);
  EXPECT_NEAR(s.vx[1], 0.0f + f1 * n1x, kTol);
  EXPECT_NEAR(s.vy[1], 1.0f + f1 * n1y, kTol);
  EXPECT_NEAR(s.vx[2], -0.25f + f2 * n2x, kTol);
  EXPECT_NEAR(s.vy[2], 0.0f + f2 * n2y, kTol);
  EXPECT_EQ(s.vx[3], 0.0f);
  EXPECT_EQ(s.vy[3], 0.0f);
}

TEST(MaterialForces, EjectionMatchesFormulaBetweenGroupsOnly) {
  Particles s(4);
  s.group = {0, 1, 1, kNoGroup};
  s.depth = {0.3f, 0.5f, 0.2f, 0.0f};
  const float nx = unitX(0.8f), ny = unitY(0.8f);
  const ContactBuffer c = plainLayout({
      {0, 1, 0.6f, nx, ny},      // Two solids: pushed by both depths.
      {1, 2, 0.9f, 1.0f, 0.0f},  // Same group: skipped.
      {2, 3, 0.5f, 0.0f, 1.0f},  // Against a particle outside any group: its depth is 0.
      {3, 3, 0.0f, 0.0f, 0.0f},
  });
  const MaterialParams p = testParams();

  const float f1 = p.ejectionPerDepth * (0.3f + 0.5f) * 0.6f, f2 = p.ejectionPerDepth * 0.2f * 0.5f;
  solveEjection(c, s.group.data(), s.depth.data(), s.vx.data(), s.vy.data(), p, false);
  EXPECT_NEAR(s.vx[0], -f1 * nx, kTol);
  EXPECT_NEAR(s.vy[0], -f1 * ny, kTol);
  EXPECT_NEAR(s.vx[1], f1 * nx, kTol);
  EXPECT_NEAR(s.vy[1], f1 * ny, kTol);
  EXPECT_NEAR(s.vx[2], 0.0f, kTol);
  EXPECT_NEAR(s.vy[2], -f2, kTol);
  EXPECT_NEAR(s.vx[3], 0.0f, kTol);
  EXPECT_NEAR(s.vy[3], f2, kTol);
}

// Without its flag on either side, a material kernel leaves every velocity (and the tension
// sums) exactly as they were; each kernel only answers to its own flag.
TEST(MaterialForces, FlagsGateEachKernel) {
  const Kernel gated[] = {Kernel::kViscous, Kernel::kPowder, Kernel::kRepulsive, Kernel::kTension};
  const std::uint32_t own[] = {kViscousParticle, kPowderParticle, kRepulsiveParticle, kTensileParticle};
  const ContactBuffer c = plainLayout({{0, 1, 0.7f, 1.0f, 0.0f}, {1, 2, 0.8f, unitX(1.0f), unitY(1.0f)}});
  const MaterialParams p = testParams();
  for (std::size_t k = 0; k < 4; ++k) {
    Particles s(3);
    s.vx = {1.0f, -1.0f, 0.5f}, s.vy = {0.25f, 0.0f, -2.0f};
    s.weight = {1.5f, 1.5f, 1.5f};
    s.group = {0, 1, 2};
    s.flags = {kAllMaterials & ~own[k], kAllMaterials & ~own[k], kWallParticle | kSpringParticle};
    Particles before = s;
    run(gated[k], c, s, p, false);
    EXPECT_TRUE(sameBits(s.vx, before.vx) && sameBits(s.vy, before.vy)) << name(gated[k]);
    EXPECT_TRUE(sameBits(s.tensionX, before.tensionX) && sameBits(s.tensionY, before.tensionY)) << name(gated[k]);

    // And the same contacts with the flag on the middle particle do push.
    s.flags[1] |= own[k];
    run(gated[k], c, s, p, false);
    EXPECT_FALSE(sameBits(s.vx, before.vx) && sameBits(s.vy, before.vy)) << name(gated[k]);
  }
}

// `n` contacts (a < b) between random particles of [0, count), random weights and normals.
std::vector<RawContact> randomContacts(std::mt19937& rng, std::uint32_t count, std::size_t n) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f), angle(0.0f, 6.2831853f);
  std::uniform_int_distribution<std::uint32_t> index(0, count - 1);
  std::vector<RawContact> list;
  while (list.size() < n) {
    std::uint32_t a = index(rng), b = index(rng);
    if (a == b) continue;
    if (a > b) std::swap(a, b);
    const float t = angle(rng);
    list.push_back({a, b, unit(rng), unitX(t), unitY(t)});
  }
  return list;
}

// Random cloud: every kernel changes velocities, yet the sum over particles (momentum, all
// masses equal) stays put to float precision.
TEST(MaterialForces, MomentumIsConservedOverRandomCloud) {
  constexpr std::uint32_t kCount = 200;
  std::mt19937 rng(12345);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f), velocity(-1.0f, 1.0f);
  std::uniform_int_distribution<std::uint32_t> groupId(0, 3);
  const std::uint32_t materials[] = {kViscousParticle, kPowderParticle, kRepulsiveParticle, kTensileParticle};

  Particles cloud(kCount);
  for (std::uint32_t i = 0; i < kCount; ++i) {
    cloud.vx[i] = velocity(rng), cloud.vy[i] = velocity(rng);
    cloud.weight[i] = 0.5f + 2.0f * unit(rng);
    cloud.depth[i] = unit(rng);
    const std::uint32_t g = groupId(rng);
    cloud.group[i] = g == 0 ? kNoGroup : static_cast<std::int32_t>(g);
    for (std::uint32_t m : materials)
      if (unit(rng) < 0.6f) cloud.flags[i] |= m;
  }
  const std::vector<RawContact> list = randomContacts(rng, kCount, 700);
  const ContactBuffer c = batchedLayout(list, 0);
  ASSERT_LT(c.realCount, c.size());  // Some padding in the mix.

  const MaterialParams p = testParams();
  for (Kernel k : kAllKernels) {
    Particles s = cloud;
    run(k, c, s, p, false);
    double sumX = 0.0, sumY = 0.0, moved = 0.0;
    for (std::uint32_t i = 0; i < kCount; ++i) {
      sumX += double(s.vx[i]) - double(cloud.vx[i]);
      sumY += double(s.vy[i]) - double(cloud.vy[i]);
      moved += std::abs(double(s.vx[i]) - double(cloud.vx[i])) + std::abs(double(s.vy[i]) - double(cloud.vy[i]));
    }
    EXPECT_GT(moved, 1.0) << name(k);  // Not a vacuous pass.
    EXPECT_NEAR(sumX, 0.0, 1e-4) << name(k);
    EXPECT_NEAR(sumY, 0.0, 1e-4) << name(k);
  }
}

// The listed path (each stage visits only the contacts its gate passes) gives the same bits
// as the plain path (every contact, gate checked inside), kernel by kernel, with and
// without wall shares; and lists are not vacuous.
TEST(MaterialForces, ListedContactsGiveTheSameBitsAsEveryContact) {
  constexpr std::uint32_t kCount = 300;
  std::mt19937 rng(777);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f), velocity(-1.0f, 1.0f);
  std::uniform_int_distribution<std::uint32_t> groupId(0, 3);
  Particles cloud(kCount);
  for (std::uint32_t i = 0; i < kCount; ++i) {
    cloud.vx[i] = velocity(rng), cloud.vy[i] = velocity(rng);
    cloud.weight[i] = 0.5f + 2.0f * unit(rng);
    cloud.depth[i] = unit(rng) < 0.5f ? 0.0f : unit(rng);  // Half outside solids.
    const std::uint32_t g = groupId(rng);
    cloud.group[i] = g == 0 ? kNoGroup : static_cast<std::int32_t>(g);
    for (std::uint32_t m : {kViscousParticle, kPowderParticle, kRepulsiveParticle, kTensileParticle})
      if (unit(rng) < 0.3f) cloud.flags[i] |= m;
  }
  const std::vector<RawContact> list = randomContacts(rng, kCount, 1000);
  ContactBuffer c = batchedLayout(list, 0);
  for (std::size_t k = 0; k < c.size(); ++k)  // Some partners b are walls: a takes 2, b 0.
    if (unit(rng) < 0.2f) c.wallBits[k / kSolveBatch] |= wallBit(k, true);
  MaterialContacts lists;
  listMaterialContacts(c, cloud.flags.data(), cloud.group.data(), cloud.depth.data(), kAllMaterials, lists);
  for (const auto* l : {&lists.viscous, &lists.powder, &lists.repulsive, &lists.tensile, &lists.ejection}) {
    EXPECT_GT(l->size(), 10u);
    EXPECT_LT(l->size(), c.realCount);
  }
  const MaterialParams p = testParams();
  for (bool shares : {false, true}) {
    for (Kernel k : kAllKernels) {
      Particles plain = cloud, listed = cloud;
      run(k, c, plain, p, shares);
      run(k, c, listed, p, shares, &lists);
      EXPECT_TRUE(sameBits(plain.vx, listed.vx) && sameBits(plain.vy, listed.vy)) << name(k) << " shares " << shares;
    }
  }
}

// Rigid damping's list: the contacts between different groups with a rigid particle on
// either side, in slot order, against a scan of every slot; and a list the scene cannot fill
// (here repulsive, without its flag) stays empty.
TEST(MaterialForces, RigidListHoldsTheContactsBetweenGroupsWithARigidSide) {
  constexpr std::uint32_t kCount = 200;
  std::mt19937 rng(4242);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::uniform_int_distribution<std::uint32_t> groupId(0, 4);
  Particles cloud(kCount);
  std::vector<std::int32_t> rigidOf(kCount, -1);
  for (std::uint32_t i = 0; i < kCount; ++i) {
    const std::uint32_t g = groupId(rng);
    cloud.group[i] = g == 0 ? kNoGroup : static_cast<std::int32_t>(g);
    if (g == 1 || g == 3) rigidOf[i] = static_cast<std::int32_t>(g / 2);  // Groups 1 and 3 are rigid.
    if (unit(rng) < 0.3f) cloud.flags[i] |= kViscousParticle;
  }
  const std::vector<RawContact> list = randomContacts(rng, kCount, 600);
  const ContactBuffer c = batchedLayout(list, 0);
  MaterialContacts lists;
  listMaterialContacts(c, cloud.flags.data(), cloud.group.data(), nullptr, kViscousParticle, lists, rigidOf.data());
  std::vector<std::uint32_t> expected;
  for (std::uint32_t k = 0; k < c.size(); ++k) {
    const std::uint32_t a = c.a[k], b = c.b[k];
    if (a == b) continue;  // Padding.
    if (cloud.group[a] != cloud.group[b] && (rigidOf[a] >= 0 || rigidOf[b] >= 0)) expected.push_back(k);
  }
  ASSERT_GT(expected.size(), 50u);
  EXPECT_EQ(std::vector<std::uint32_t>(lists.rigid.begin(), lists.rigid.end()), expected);
  EXPECT_EQ(lists.repulsive.size(), 0u);
  EXPECT_EQ(lists.ejection.size(), 0u);  // No depth given.
  EXPECT_GT(lists.viscous.size(), 0u);
  // Without rigidOf, no rigid list.
  listMaterialContacts(c, cloud.flags.data(), cloud.group.data(), nullptr, kViscousParticle, lists);
  EXPECT_EQ(lists.rigid.size(), 0u);
}

// Every kernel width lists the same contacts, in slot order, as a check of each gate by
// hand: over the solve layout (whole batches, padding between real contacts) and over a
// buffer whose size is no multiple of any width (the tail), with every list in use.
TEST(MaterialForces, EveryKernelWidthListsWhatTheGatesPass) {
  constexpr std::uint32_t kCount = 500;
  std::mt19937 rng(9091);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::uniform_int_distribution<std::uint32_t> groupId(0, 4);
  Particles cloud(kCount);
  std::vector<std::int32_t> rigidOf(kCount, -1);
  for (std::uint32_t i = 0; i < kCount; ++i) {
    const std::uint32_t g = groupId(rng);
    cloud.group[i] = g == 0 ? kNoGroup : static_cast<std::int32_t>(g);
    if (g == 2) rigidOf[i] = 0;
    cloud.depth[i] = unit(rng) < 0.5f ? 0.0f : unit(rng);
    for (std::uint32_t m : {kViscousParticle, kPowderParticle, kRepulsiveParticle, kTensileParticle, kWallParticle})
      if (unit(rng) < 0.3f) cloud.flags[i] |= m;
  }
  const std::uint32_t features = kAllMaterials | kWallParticle;
  std::vector<RawContact> odd = randomContacts(rng, kCount, 1003);
  odd[17].b = odd[17].a;  // Padding inside the plain layout too.
  const ContactBuffer buffers[] = {batchedLayout(randomContacts(rng, kCount, 2000), 0), plainLayout(odd)};
  for (const ContactBuffer& c : buffers) {
    MaterialContacts expected;
    for (std::uint32_t k = 0; k < c.size(); ++k) {
      const std::uint32_t a = c.a[k], b = c.b[k];
      if (a == b) continue;
      const std::uint32_t either = cloud.flags[a] | cloud.flags[b];
      const bool otherGroup = cloud.group[a] != cloud.group[b];
      if (either & kViscousParticle) expected.viscous.push_back(k);
      if ((either & kPowderParticle) && c.weight[k] > 0.25f) expected.powder.push_back(k);
      if ((either & kRepulsiveParticle) && otherGroup) expected.repulsive.push_back(k);
      if (either & kTensileParticle) expected.tensile.push_back(k);
      if (otherGroup && cloud.depth[a] + cloud.depth[b] > 0.0f) expected.ejection.push_back(k);
      if (otherGroup && (rigidOf[a] >= 0 || rigidOf[b] >= 0)) expected.rigid.push_back(k);
    }
    const auto asVector = [](const AlignedArray<std::uint32_t>& l) { return std::vector<std::uint32_t>(l.begin(), l.end()); };
    // Groups packed into the words, or read whole (a scene with very many group slots).
    std::vector<std::uint32_t> packed(kCount), unpacked(kCount);
    packMaterialWords(0, kCount, cloud.flags.data(), cloud.group.data(), cloud.depth.data(), features, rigidOf.data(),
                      packed.data());
    packMaterialWords(0, kCount, cloud.flags.data(), nullptr, cloud.depth.data(), features, rigidOf.data(),
                      unpacked.data());
    const std::uint32_t which = materialLists(features, true, true);
    for (const KernelTable* table : availableKernels()) {
      for (const bool whole : {false, true}) {
        SCOPED_TRACE(std::string(table->name) + ", " + std::to_string(c.size()) + " slots, groups " +
                     (whole ? "whole" : "packed"));
        MaterialContacts lists;
        // Twice: a second fill of the same lists (as every substep does) must not keep the first.
        for (int pass = 0; pass < 2; ++pass) {
          table->listMaterialContacts(c, whole ? unpacked.data() : packed.data(), whole ? cloud.group.data() : nullptr,
                                      which, lists);
        }
        for (const auto member : {&MaterialContacts::viscous, &MaterialContacts::powder, &MaterialContacts::repulsive,
                                  &MaterialContacts::tensile, &MaterialContacts::ejection, &MaterialContacts::rigid}) {
          ASSERT_GT((expected.*member).size(), 20u);
          EXPECT_EQ(asVector(lists.*member), asVector(expected.*member));
        }
      }
    }
  }
}

TEST(MaterialForces, PaddingContributesNothing) {
  const MaterialParams p = testParams();
  Particles base(40);
  for (std::uint32_t i = 0; i < 40; ++i) {
    base.vx[i] = 0.05f * float(i) - 1.0f, base.vy[i] = 0.5f - 0.03f * float(i);
    base.weight[i] = 1.0f + 0.04f * float(i);
    base.depth[i] = 0.02f * float(i);
    base.group[i] = static_cast<std::int32_t>(i % 3);
    base.flags[i] = kAllMaterials;
  }

  // A buffer of padding only, as the solve layout fills it: nothing moves.
  {
    const ContactBuffer pad = plainLayout(std::vector<RawContact>(kSolveBatch, RawContact{5, 5, 0, 0, 0}));
    ASSERT_EQ(pad.realCount, 0u);
    for (Kernel k : kAllKernels)
      for (bool shares : {false, true}) {
        Particles s = base;
        run(k, pad, s, p, shares);
        EXPECT_TRUE(sameBits(s.vx, base.vx) && sameBits(s.vy, base.vy)) << name(k);
        EXPECT_TRUE(sameBits(s.tensionX, base.tensionX) && sameBits(s.tensionY, base.tensionY)) << name(k);
      }
  }

  // a == b is skipped as such, even with weight, normal and a wall bit that would move
  // the particle if it were solved.
  {
    const ContactBuffer self = plainLayout({{7, 7, 0.8f, 0.6f, 0.8f, false, true}});
    for (Kernel k : kAllKernels)
      for (bool shares : {false, true}) {
        Particles s = base;
        run(k, self, s, p, shares);
        EXPECT_TRUE(sameBits(s.vx, base.vx) && sameBits(s.vy, base.vy)) << name(k) << " shares " << shares;
        EXPECT_TRUE(sameBits(s.tensionX, base.tensionX) && sameBits(s.tensionY, base.tensionY)) << name(k);
      }
  }

  // Padding interleaved with real contacts (20 disjoint pairs leave 12 padding slots among
  // them, some before the last real one): the same result as the pairs alone.
  {
    std::vector<RawContact> pairs;
    for (std::uint32_t i = 0; i < 20; ++i) {
      const float t = 0.3f * float(i);
      pairs.push_back({2 * i, 2 * i + 1, 0.3f + 0.03f * float(i), unitX(t), unitY(t)});
    }
    const ContactBuffer batched = batchedLayout(pairs, 0);
    bool paddingBeforeReal = false;
    for (std::size_t k = 0; k + 1 < batched.size(); ++k)
      paddingBeforeReal |= batched.a[k] == batched.b[k] && batched.a[k + 1] != batched.b[k + 1];
    ASSERT_TRUE(paddingBeforeReal);
    const ContactBuffer plain = plainLayout(pairs);
    for (Kernel k : kAllKernels) {
      Particles s = base, expected = base;
      run(k, batched, s, p, false);
      run(k, plain, expected, p, false);
      EXPECT_FALSE(sameBits(s.vx, base.vx)) << name(k);
      EXPECT_TRUE(sameBits(s.vx, expected.vx) && sameBits(s.vy, expected.vy)) << name(k);
    }
  }
}

// Against a wall particle (wall bit set: shares 0 and 2) the partner takes twice the plain
// change and the wall none, on either side of the contact; shares of 1 give the plain result.
TEST(MaterialForces, WallSharesGivePartnerTwiceAndWallNothing) {
  const MaterialParams p = testParams();
  Particles base(6);
  base.vx = {0.0f, 0.4f, -0.3f, 0.2f, 0.7f, 0.0f}, base.vy = {0.0f, -0.6f, 0.1f, 0.5f, -0.2f, 0.0f};
  base.weight = {1.3f, 1.5f, 1.1f, 1.4f, 1.6f, 1.2f};
  base.depth = {0.4f, 0.1f, 0.3f, 0.2f, 0.5f, 0.6f};
  base.group = {0, 1, 0, 1, 0, 1};
  base.flags = {kAllMaterials | kWallParticle, kAllMaterials, kAllMaterials,
                kAllMaterials, kAllMaterials, kAllMaterials | kWallParticle};
  const std::vector<RawContact> list = {
      {0, 1, 0.7f, unitX(0.5f), unitY(0.5f), true, false},   // Wall on side a.
      {2, 3, 0.6f, unitX(2.5f), unitY(2.5f), false, false},  // Two particles.
      {4, 5, 0.8f, unitX(4.0f), unitY(4.0f), false, true},   // Wall on side b.
  };
  const ContactBuffer c = plainLayout(list);

  for (Kernel k : kAllKernels) {
    Particles plain = base, shared = base;
    run(k, c, plain, p, false);
    run(k, c, shared, p, true);
    for (std::uint32_t wall : {0u, 5u}) {
      EXPECT_EQ(shared.vx[wall], base.vx[wall]) << name(k);
      EXPECT_EQ(shared.vy[wall], base.vy[wall]) << name(k);
    }
    for (std::uint32_t partner : {1u, 4u}) {
      const float dx = plain.vx[partner] - base.vx[partner], dy = plain.vy[partner] - base.vy[partner];
      EXPECT_GT(std::abs(dx) + std::abs(dy), 1e-3f) << name(k);  // Something to double.
      EXPECT_NEAR(shared.vx[partner] - base.vx[partner], 2.0f * dx, kTol) << name(k);
      EXPECT_NEAR(shared.vy[partner] - base.vy[partner], 2.0f * dy, kTol) << name(k);
    }
    for (std::uint32_t i : {2u, 3u}) {
      EXPECT_EQ(shared.vx[i], plain.vx[i]) << name(k);
      EXPECT_EQ(shared.vy[i], plain.vy[i]) << name(k);
    }
  }
}

}  // namespace
}  // namespace surge::detail

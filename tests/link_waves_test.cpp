// Waves of links (link_waves.h) and the elastic solve by waves: a wave's links share no
// particle, every particle meets its links in creation order, chains and disjoint links
// give the waves they must, and the triads sorted by wave, solved a vector at a time by
// every kernel width, give the serial creation-order solve's bits.
#include "link_waves.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "kernels/kernel_table.h"
#include "pairs_triads.h"
#include "surge/particle_flags.h"

namespace surge::detail {
namespace {

LinkWaves wavesOf(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b,
                  const std::vector<std::uint32_t>& c, std::size_t particles) {
  const std::span<const std::uint32_t> columns[] = {a, b, c};
  LinkWaves waves;
  buildLinkWaves(columns, particles, waves);
  return waves;
}

TEST(LinkWaves, AWaveSharesNoParticleAndEachParticleKeepsItsLinksInOrder) {
  constexpr std::size_t kParticles = 300, kLinks = 2000;
  std::mt19937 rng(31);
  std::uniform_int_distribution<std::uint32_t> pick(0, kParticles - 1);
  std::vector<std::uint32_t> a(kLinks), b(kLinks), c(kLinks);
  for (std::size_t i = 0; i < kLinks; ++i) {
    do {
      a[i] = pick(rng), b[i] = pick(rng), c[i] = pick(rng);
    } while (a[i] == b[i] || b[i] == c[i] || a[i] == c[i]);
  }
  const LinkWaves waves = wavesOf(a, b, c, kParticles);
  ASSERT_GT(waves.ends.size(), 10u);
  ASSERT_EQ(waves.ends.back(), kLinks);
  std::vector<int> seen(kLinks, 0);
  std::vector<std::uint32_t> lastLink(kParticles, 0), lastWaveOf(kParticles, ~0u);
  std::size_t begin = 0;
  for (std::uint32_t w = 0; w < waves.ends.size(); ++w) {
    ASSERT_LT(begin, waves.ends[w]) << "no empty wave";
    std::vector<std::uint8_t> used(kParticles, 0);
    for (std::size_t j = begin; j < waves.ends[w]; ++j) {
      const std::uint32_t link = waves.order[j];
      ++seen[link];
      if (j > begin) {
        EXPECT_LT(waves.order[j - 1], link) << "stable within a wave";
      }
      for (const std::uint32_t particle : {a[link], b[link], c[link]}) {
        EXPECT_FALSE(used[particle]) << "wave " << w << " shares particle " << particle;
        used[particle] = 1;
        if (lastWaveOf[particle] != ~0u) {
          EXPECT_LT(lastLink[particle], link) << "particle " << particle;
        }
        lastLink[particle] = link, lastWaveOf[particle] = w;
      }
    }
    begin = waves.ends[w];
  }
  for (std::size_t i = 0; i < kLinks; ++i) EXPECT_EQ(seen[i], 1) << i;
}

TEST(LinkWaves, AChainIsOneWavePerLinkAndDisjointLinksAreOneWave) {
  // Triads (i, i + 1, i + 2) each share two particles with the next.
  std::vector<std::uint32_t> a, b, c;
  for (std::uint32_t i = 0; i < 10; ++i) a.push_back(i), b.push_back(i + 1), c.push_back(i + 2);
  EXPECT_EQ(wavesOf(a, b, c, 12).ends.size(), 10u);
  a.clear(), b.clear(), c.clear();
  for (std::uint32_t i = 0; i < 10; ++i) a.push_back(3 * i), b.push_back(3 * i + 1), c.push_back(3 * i + 2);
  const LinkWaves one = wavesOf(a, b, c, 30);
  ASSERT_EQ(one.ends.size(), 1u);
  EXPECT_EQ(one.ends[0], 10u);
  EXPECT_TRUE(wavesOf({}, {}, {}, 5).ends.empty());
}

bool sameBits(const std::vector<float>& x, const std::vector<float>& y) {
  return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(float)) == 0;
}

// A jittered 40 x 40 lattice at LiquidFun's stride moving at random; each particle has
// `flag`, or `otherFlag` with probability `otherShare`.
struct MovingLattice {
  std::vector<float> x, y, vx, vy;
  std::vector<std::uint32_t> flags;
  static constexpr int kSide = 40;
  MovingLattice(unsigned seed, std::uint32_t flag, std::uint32_t otherFlag, float otherShare) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> jitter(0.0f, 0.01f), speed(0.0f, 0.5f);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    constexpr float kPitch = 0.075f;
    for (int j = 0; j < kSide; ++j) {
      for (int i = 0; i < kSide; ++i) {
        x.push_back(i * kPitch + jitter(rng)), y.push_back(j * kPitch + jitter(rng));
        vx.push_back(speed(rng)), vy.push_back(speed(rng));
        flags.push_back(unit(rng) < otherShare ? otherFlag : flag);
      }
    }
  }
};

// A jittered lattice's Delaunay triads, some without the elastic flag, moving at random.
TEST(LinkWaves, TriadsSortedByWaveSolvedByEveryWidthGiveTheSerialSolvesBits) {
  const MovingLattice lattice(77, kElasticParticle, kSpringParticle, 0.1f);
  const auto& [x, y, vx, vy, flags] = lattice;
  constexpr int kSide = MovingLattice::kSide;
  ParticleTriads serial;
  appendElasticTriads(x.data(), y.data(), flags.data(), {0, kSide * kSide, 1.0f}, 0.2f, serial);
  ASSERT_GT(serial.size(), 2000u);
  for (std::size_t k = 0; k < serial.size(); k += 7) serial.flags[k] &= ~kElasticParticle;  // Skipped by both.
  const float dt = 1.0f / 180.0f;
  std::vector<float> serialVx = vx, serialVy = vy;
  solveElastic(serial, x.data(), y.data(), serialVx.data(), serialVy.data(), dt, 0.25f);
  ASSERT_FALSE(sameBits(serialVx, vx)) << "the solve moves something";

  ParticleTriads sorted = serial;
  const std::span<const std::uint32_t> corners[] = {sorted.a.span(), sorted.b.span(), sorted.c.span()};
  LinkWaves waves;
  buildLinkWaves(corners, x.size(), waves);
  AlignedArray<std::uint32_t> indexScratch;
  AlignedArray<float> valueScratch;
  permuteTriads(sorted, waves.order.span(), indexScratch, valueScratch);
  std::printf("[ MEASURED ] %zu triads in %zu waves\n", sorted.size(), waves.ends.size());
  for (const KernelTable* table : availableKernels()) {
    SCOPED_TRACE(table->name);
    std::vector<float> wavesVx = vx, wavesVy = vy;
    table->solveElasticWaves(sorted, waves.ends, x.data(), y.data(), wavesVx.data(), wavesVy.data(), dt, 0.25f);
    EXPECT_TRUE(sameBits(wavesVx, serialVx) && sameBits(wavesVy, serialVy));
  }
  // In creation order but solved as if one wave, the lanes would read velocities the serial
  // solve had already changed: not its bits (the test can tell).
  const std::uint32_t all[] = {static_cast<std::uint32_t>(serial.size())};
  std::vector<float> oneWaveVx = vx, oneWaveVy = vy;
  widestKernels().solveElasticWaves(serial, std::span<const std::uint32_t>(all), x.data(), y.data(), oneWaveVx.data(), oneWaveVy.data(), dt, 0.25f);
  if (widestKernels().width > 1) {
    EXPECT_FALSE(sameBits(oneWaveVx, serialVx) && sameBits(oneWaveVy, serialVy));
  }
}

// Spring pairs of a jittered lattice, some of them barrier pairs (which the spring solve
// skips and the waves leave out): the waves hold pair indices, the pairs keep their order,
// and every width gives the serial solve's bits.
TEST(LinkWaves, SpringWavesSolvedByEveryWidthGiveTheSerialSolvesBits) {
  MovingLattice lattice(5, kSpringParticle, kBarrierParticle, 0.15f);
  lattice.x[5] = lattice.x[6], lattice.y[5] = lattice.y[6];  // Coincident partners: no direction, no push.
  const auto& [x, y, vx, vy, flags] = lattice;
  constexpr int kSide = MovingLattice::kSide;
  ParticlePairs pairs;
  ASSERT_TRUE(appendPairs(x.data(), y.data(), flags.data(), {0, kSide * kSide, 1.0f}, 0.1f, kPairFlags, pairs));
  for (std::size_t k = 0; k < pairs.size(); k += 5) pairs.strength[k] = 3.0f;  // Some at the 0.5 cap.
  std::size_t barrierOnly = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) barrierOnly += (pairs.flags[k] & kSpringParticle) == 0;
  ASSERT_GT(barrierOnly, 10u);
  const float dt = 1.0f / 180.0f;
  std::vector<float> serialVx = vx, serialVy = vy;
  solveSprings(pairs, x.data(), y.data(), serialVx.data(), serialVy.data(), dt, 0.25f);
  ASSERT_FALSE(sameBits(serialVx, vx));

  std::vector<std::uint32_t> selected, a, b;
  for (std::uint32_t k = 0; k < pairs.size(); ++k) {
    if ((pairs.flags[k] & kSpringParticle) == 0) continue;
    selected.push_back(k), a.push_back(pairs.a[k]), b.push_back(pairs.b[k]);
  }
  const std::span<const std::uint32_t> ends[] = {a, b};
  LinkWaves waves;
  buildLinkWaves(ends, x.size(), waves);
  for (std::uint32_t& k : waves.order) k = selected[k];
  std::printf("[ MEASURED ] %zu spring pairs in %zu waves\n", selected.size(), waves.ends.size());
  for (const KernelTable* table : availableKernels()) {
    SCOPED_TRACE(table->name);
    std::vector<float> wavesVx = vx, wavesVy = vy;
    table->solveSpringWaves(pairs, waves.order.span(), waves.ends, x.data(), y.data(), wavesVx.data(), wavesVy.data(),
                            dt, 0.25f);
    EXPECT_TRUE(sameBits(wavesVx, serialVx) && sameBits(wavesVy, serialVy));
  }
}

}  // namespace
}  // namespace surge::detail

#include "rigid_groups.h"

#include <cmath>

#include "particle_store.h"
#include "surge/particle_flags.h"
#include "surge/parallel/parallel_for.h"

namespace surge::detail {
namespace {

constexpr std::size_t kRigidChunk = 16384;

RigidMotion motionOf(const RigidSums& s, double dt) {
  RigidMotion m;
  if (s.count == 0) return m;
  m.centerX = s.x / s.count, m.centerY = s.y / s.count;
  m.velocityX = s.vx / s.count, m.velocityY = s.vy / s.count;
  // Angular momentum and inertia about the centre (unit masses: the mass cancels).
  const double momentum = s.cross - s.count * (m.centerX * m.velocityY - m.centerY * m.velocityX);
  const double inertia = s.squares - s.count * (m.centerX * m.centerX + m.centerY * m.centerY);
  m.angularVelocity = inertia > 0 ? momentum / inertia : 0.0;
  m.count = s.count, m.inertia = inertia;
  // cos - 1 = -2 sin^2(angle / 2) keeps small angles exact.
  const double angle = m.angularVelocity * dt, half = std::sin(0.5 * angle);
  m.cosMinusOne = -2.0 * half * half, m.sine = std::sin(angle);
  return m;
}

}  // namespace

void computeRigidMotions(std::span<const std::int32_t> group, std::span<const std::int32_t> rigidIndex,
                         std::size_t rigidCount, const std::uint32_t* flags, const float* x, const float* y,
                         const float* vx, const float* vy, float dt, std::vector<RigidSums>& chunkSums,
                         std::vector<RigidMotion>& motions) {
  const std::size_t n = group.size();
  const std::size_t chunks = parallel::chunkCount(n, kRigidChunk);
  chunkSums.assign(chunks * rigidCount, RigidSums{});
  parallel::forEachChunk(n, kRigidChunk, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
    RigidSums* sums = chunkSums.data() + chunk * rigidCount;
    for (std::size_t i = begin; i < end; ++i) {
      const std::int32_t r = rigidGroupOf(group[i], flags[i], rigidIndex);
      if (r < 0) continue;
      RigidSums& s = sums[r];
      const double px = x[i], py = y[i], qx = vx[i], qy = vy[i];
      s.count += 1, s.x += px, s.y += py, s.vx += qx, s.vy += qy;
      s.cross += px * qy - py * qx, s.squares += px * px + py * py;
    }
  });
  motions.assign(rigidCount, RigidMotion{});
  for (std::size_t r = 0; r < rigidCount; ++r) {
    RigidSums total;
    for (std::size_t c = 0; c < chunks; ++c) {
      const RigidSums& s = chunkSums[c * rigidCount + r];
      total.count += s.count, total.x += s.x, total.y += s.y, total.vx += s.vx, total.vy += s.vy;
      total.cross += s.cross, total.squares += s.squares;
    }
    motions[r] = motionOf(total, dt);
  }
}

void solveRigidGroups(std::span<const std::int32_t> group, std::span<const std::int32_t> rigidIndex,
                      std::size_t rigidCount, const std::uint32_t* flags, const float* x, const float* y, float* vx, float* vy, float dt,
                      std::vector<RigidSums>& chunkSums, std::vector<RigidMotion>& motions) {
  computeRigidMotions(group, rigidIndex, rigidCount, flags, x, y, vx, vy, dt, chunkSums, motions);
  const std::size_t n = group.size();
  parallel::forEachChunk(n, kRigidChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) {
      const std::int32_t r = rigidGroupOf(group[i], flags[i], rigidIndex);
      if (r < 0) continue;
      const RigidMotion& m = motions[static_cast<std::size_t>(r)];
      const double rx = x[i] - m.centerX, ry = y[i] - m.centerY;
      vx[i] = static_cast<float>(m.velocityX + (m.cosMinusOne * rx - m.sine * ry) / dt);
      vy[i] = static_cast<float>(m.velocityY + (m.sine * rx + m.cosMinusOne * ry) / dt);
    }
  });
}

}  // namespace surge::detail

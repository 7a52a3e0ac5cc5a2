#include "material_forces.h"

#include <algorithm>
#include <cstddef>

#include "surge/particle_flags.h"

namespace surge::detail {

namespace {

// Calls fn(c, a, b) for each contact of the tile in slot order. Padding contacts are
// interleaved with real ones in the solve layout (not only past realCount), so each slot
// is checked.
template <class Fn>
void forEachContact(const ContactBuffer& contacts, Fn&& fn) {
  const std::size_t n = contacts.size();
  for (std::size_t c = 0; c < n; ++c) {
    const std::uint32_t a = contacts.a[c], b = contacts.b[c];
    if (!isPaddingContact(a, b)) fn(c, a, b);
  }
}

// v_a -= f, v_b += f. In scenes with walls each side takes its share of the exchange by
// inverse mass (a wall none, its partner twice), as in pressure.cpp.
void exchange(const ContactBuffer& contacts, std::size_t c, std::uint32_t a, std::uint32_t b, float fx, float fy,
              float* vx, float* vy, bool wallShares) {
  const float shareA = wallShares ? contacts.shareA[c] : 1.0f;
  const float shareB = wallShares ? contacts.shareB[c] : 1.0f;
  vx[a] -= shareA * fx, vy[a] -= shareA * fy;
  vx[b] += shareB * fx, vy[b] += shareB * fy;
}

bool hasFlag(const std::uint32_t* flags, std::uint32_t a, std::uint32_t b, std::uint32_t flag) {
  return ((flags[a] | flags[b]) & flag) != 0;
}

// Contacts between particles closer than 0.75 D (LiquidFun's particle stride) only.
constexpr float kPowderMinWeight = 1.0f - 0.75f;

}  // namespace

void solveViscous(const ContactBuffer& contacts, const std::uint32_t* flags, float* vx, float* vy,
                  const MaterialParams& p, bool wallShares) {
  forEachContact(contacts, [&](std::size_t c, std::uint32_t a, std::uint32_t b) {
    if (!hasFlag(flags, a, b, kViscousParticle)) return;
    // Reads the velocities as earlier contacts of this sweep left them (Gauss-Seidel).
    const float s = p.viscousStrength * contacts.weight[c];
    const float fx = s * (vx[b] - vx[a]), fy = s * (vy[b] - vy[a]);
    exchange(contacts, c, a, b, -fx, -fy, vx, vy, wallShares);  // v_a += f, v_b -= f.
  });
}

void solvePowder(const ContactBuffer& contacts, const std::uint32_t* flags, float* vx, float* vy,
                 const MaterialParams& p, bool wallShares) {
  forEachContact(contacts, [&](std::size_t c, std::uint32_t a, std::uint32_t b) {
    const float w = contacts.weight[c];
    if (!hasFlag(flags, a, b, kPowderParticle) || !(w > kPowderMinWeight)) return;
    const float f = p.powderImpulse * (w - kPowderMinWeight);
    exchange(contacts, c, a, b, f * contacts.normalX[c], f * contacts.normalY[c], vx, vy, wallShares);
  });
}

void solveRepulsive(const ContactBuffer& contacts, const std::uint32_t* flags, const std::int32_t* group, float* vx,
                    float* vy, const MaterialParams& p, bool wallShares) {
  forEachContact(contacts, [&](std::size_t c, std::uint32_t a, std::uint32_t b) {
    if (!hasFlag(flags, a, b, kRepulsiveParticle) || group[a] == group[b]) return;
    const float f = p.repulsiveImpulse * contacts.weight[c];
    exchange(contacts, c, a, b, f * contacts.normalX[c], f * contacts.normalY[c], vx, vy, wallShares);
  });
}

void accumulateTension(const ContactBuffer& contacts, const std::uint32_t* flags, float* tensionX, float* tensionY) {
  forEachContact(contacts, [&](std::size_t c, std::uint32_t a, std::uint32_t b) {
    if (!hasFlag(flags, a, b, kTensileParticle)) return;
    // Largest at half overlap, zero at touching and at full overlap: points away from where
    // the neighbours are, so it is large at the surface and cancels inside.
    const float w = contacts.weight[c];
    const float s = (1.0f - w) * w;
    const float sx = s * contacts.normalX[c], sy = s * contacts.normalY[c];
    tensionX[a] -= sx, tensionY[a] -= sy;
    tensionX[b] += sx, tensionY[b] += sy;
  });
}

void solveTension(const ContactBuffer& contacts, const std::uint32_t* flags, const float* weight,
                  const float* tensionX, const float* tensionY, float* vx, float* vy, const MaterialParams& p,
                  bool wallShares) {
  forEachContact(contacts, [&](std::size_t c, std::uint32_t a, std::uint32_t b) {
    if (!hasFlag(flags, a, b, kTensileParticle)) return;
    const float nx = contacts.normalX[c], ny = contacts.normalY[c];
    // Pressure from the pair's weights beyond rest, plus the pull of the surface normals
    // (the tension sums) along the contact; capped like LiquidFun's max particle force.
    const float h = weight[a] + weight[b];
    const float normalPull = (tensionX[b] - tensionX[a]) * nx + (tensionY[b] - tensionY[a]) * ny;
    const float fn = std::min(p.tensionPressure * (h - 2.0f * p.minWeight) + p.tensionNormal * normalPull,
                              p.maxVelocityChange) *
                     contacts.weight[c];
    exchange(contacts, c, a, b, fn * nx, fn * ny, vx, vy, wallShares);
  });
}

void solveEjection(const ContactBuffer& contacts, const std::int32_t* group, const float* depth, float* vx, float* vy,
                   const MaterialParams& p, bool wallShares) {
  forEachContact(contacts, [&](std::size_t c, std::uint32_t a, std::uint32_t b) {
    if (group[a] == group[b]) return;
    // Particles deep inside their solid push hardest, so interpenetrated solids separate.
    const float f = p.ejectionPerDepth * (depth[a] + depth[b]) * contacts.weight[c];
    exchange(contacts, c, a, b, f * contacts.normalX[c], f * contacts.normalY[c], vx, vy, wallShares);
  });
}

}  // namespace surge::detail

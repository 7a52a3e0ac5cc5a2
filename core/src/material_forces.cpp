#include "material_forces.h"

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "kernels/material_list_kernels.h"
#include "material_gates.h"
#include "surge/particle_flags.h"

namespace surge::detail {

namespace {

// Calls fn(c, a, b) for each selected contact of the tile in slot order. Padding contacts
// are interleaved with real ones in the solve layout (not only past realCount), so each
// slot is checked; lists hold no padding.
template <class Fn>
void forEachContact(const ContactBuffer& contacts, ContactSelection selection, Fn&& fn) {
  if (!selection.all) {
    for (std::size_t k = 0; k < selection.count; ++k) {
      const std::uint32_t c = selection.slots[k];
      fn(c, contacts.a[c], contacts.b[c]);
    }
    return;
  }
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
  const WallShares shares = wallShares ? contacts.wallShares(c) : WallShares{1.0f, 1.0f};
  const float shareA = shares.a, shareB = shares.b;
  vx[a] -= shareA * fx, vy[a] -= shareA * fy;
  vx[b] += shareB * fx, vy[b] += shareB * fy;
}

}  // namespace

namespace {

// The word bits of the material flags among `flags`.
std::uint32_t materialBits(std::uint32_t flags) {
  return ((flags & kViscousParticle) ? kWordViscous : 0u) | ((flags & kPowderParticle) ? kWordPowder : 0u) |
         ((flags & kRepulsiveParticle) ? kWordRepulsive : 0u) | ((flags & kTensileParticle) ? kWordTensile : 0u);
}

}  // namespace

std::uint32_t materialLists(std::uint32_t features, bool solids, bool rigids) {
  return materialBits(features) | (solids ? kWordDeep : 0u) | (rigids ? kWordRigid : 0u);
}

void packMaterialWords(std::size_t begin, std::size_t end, const std::uint32_t* flags, const std::int32_t* group,
                       const float* depth, std::uint32_t features, const std::int32_t* rigidOf, std::uint32_t* words) {
  for (std::size_t i = begin; i < end; ++i) {
    std::uint32_t word = materialBits(flags[i] & features);
    if (depth != nullptr && depth[i] > 0.0f) word |= kWordDeep;
    if (rigidOf != nullptr && rigidOf[i] >= 0) word |= kWordRigid;
    if (group != nullptr) word |= static_cast<std::uint32_t>(group[i] + 1) << kWordGroupShift;  // kNoGroup (-1) is 0.
    words[i] = word;
  }
}

void listMaterialContacts(const ContactBuffer& contacts, const std::uint32_t* flags, const std::int32_t* group,
                          const float* depth, std::uint32_t features, MaterialContacts& out,
                          const std::int32_t* rigidOf) {
  std::size_t count = 0;  // The particles the contacts name.
  for (std::size_t k = 0; k < contacts.size(); ++k) count = std::max<std::size_t>(count, contacts.b[k] + 1);
  const bool solids = group != nullptr && depth != nullptr, rigids = group != nullptr && rigidOf != nullptr;
  const bool groups = solids || rigids || (features & kRepulsiveParticle) != 0;
  std::vector<std::uint32_t> words(count);
  packMaterialWords(0, count, flags, groups ? group : nullptr, solids ? depth : nullptr, features,
                    rigids ? rigidOf : nullptr, words.data());
  listMaterialContactsOf<simd::ScalarLanes>(contacts, words.data(), nullptr, materialLists(features, solids, rigids), out);
}

void solveViscous(const ContactBuffer& contacts, const std::uint32_t* flags, float* vx, float* vy,
                  const MaterialParams& p, bool wallShares, ContactSelection selection) {
  forEachContact(contacts, selection, [&](std::size_t c, std::uint32_t a, std::uint32_t b) {
    if (selection.all && !viscousGate(flags[a] | flags[b])) return;
    // Reads the velocities as earlier contacts of this sweep left them (Gauss-Seidel).
    const float s = p.viscousStrength * contacts.weight[c];
    const float fx = s * (vx[b] - vx[a]), fy = s * (vy[b] - vy[a]);
    exchange(contacts, c, a, b, -fx, -fy, vx, vy, wallShares);  // v_a += f, v_b -= f.
  });
}

void solvePowder(const ContactBuffer& contacts, const std::uint32_t* flags, float* vx, float* vy,
                 const MaterialParams& p, bool wallShares, ContactSelection selection) {
  forEachContact(contacts, selection, [&](std::size_t c, std::uint32_t a, std::uint32_t b) {
    const float w = contacts.weight[c];
    if (selection.all && !powderGate(flags[a] | flags[b], w)) return;
    const float f = p.powderImpulse * (w - kPowderMinWeight);
    exchange(contacts, c, a, b, f * contacts.normalX[c], f * contacts.normalY[c], vx, vy, wallShares);
  });
}

void solveRepulsive(const ContactBuffer& contacts, const std::uint32_t* flags, const std::int32_t* group, float* vx,
                    float* vy, const MaterialParams& p, bool wallShares, ContactSelection selection) {
  forEachContact(contacts, selection, [&](std::size_t c, std::uint32_t a, std::uint32_t b) {
    if (selection.all && !repulsiveGate(flags[a] | flags[b], group[a] != group[b])) return;
    const float f = p.repulsiveImpulse * contacts.weight[c];
    exchange(contacts, c, a, b, f * contacts.normalX[c], f * contacts.normalY[c], vx, vy, wallShares);
  });
}

void accumulateTension(const ContactBuffer& contacts, const std::uint32_t* flags, float* tensionX, float* tensionY,
                       ContactSelection selection) {
  forEachContact(contacts, selection, [&](std::size_t c, std::uint32_t a, std::uint32_t b) {
    if (selection.all && !tensileGate(flags[a] | flags[b])) return;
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
                  bool wallShares, ContactSelection selection) {
  forEachContact(contacts, selection, [&](std::size_t c, std::uint32_t a, std::uint32_t b) {
    if (selection.all && !tensileGate(flags[a] | flags[b])) return;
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
                   const MaterialParams& p, bool wallShares, ContactSelection selection) {
  forEachContact(contacts, selection, [&](std::size_t c, std::uint32_t a, std::uint32_t b) {
    if (selection.all && !ejectionGate(group[a] != group[b], depth[a] + depth[b])) return;
    // Particles deep inside their solid push hardest, so interpenetrated solids separate.
    const float f = p.ejectionPerDepth * (depth[a] + depth[b]) * contacts.weight[c];
    exchange(contacts, c, a, b, f * contacts.normalX[c], f * contacts.normalY[c], vx, vy, wallShares);
  });
}

}  // namespace surge::detail

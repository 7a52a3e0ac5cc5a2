#include "material_forces.h"

#include <algorithm>
#include <cstddef>
#include <utility>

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

// Contacts between particles closer than 0.75 D (LiquidFun's particle stride) only.
constexpr float kPowderMinWeight = 1.0f - 0.75f;

// The gates: which contacts each kernel acts on, from the contact's flags
// (flags[a] | flags[b]) and what else the material reads. The kernels and
// listMaterialContacts both decide with these.
constexpr bool viscousGate(std::uint32_t either) { return (either & kViscousParticle) != 0; }
constexpr bool powderGate(std::uint32_t either, float w) {
  return (either & kPowderParticle) != 0 && w > kPowderMinWeight;
}
constexpr bool repulsiveGate(std::uint32_t either, bool otherGroup) {
  return (either & kRepulsiveParticle) != 0 && otherGroup;
}
constexpr bool tensileGate(std::uint32_t either) { return (either & kTensileParticle) != 0; }
// Zero depth on both sides pushes nothing, so those contacts are left out.
constexpr bool ejectionGate(bool otherGroup, float depthSum) { return otherGroup && depthSum > 0.0f; }

}  // namespace

void listMaterialContacts(const ContactBuffer& contacts, const std::uint32_t* flags, const std::int32_t* group,
                          const float* depth, std::uint32_t features, MaterialContacts& out,
                          const std::int32_t* rigidOf) {
  // Room for every contact up front (the lists only grow), then plain stores: this pass
  // runs every substep over every contact. A list the scene cannot fill keeps one element of
  // room: its gate is false for every contact, so every store lands on its first.
  const std::size_t n = contacts.size();
  const bool solids = group != nullptr && depth != nullptr;
  const bool rigids = group != nullptr && rigidOf != nullptr;
  const std::pair<AlignedArray<std::uint32_t>*, bool> lists[] = {
      {&out.viscous, (features & kViscousParticle) != 0}, {&out.powder, (features & kPowderParticle) != 0},
      {&out.repulsive, (features & kRepulsiveParticle) != 0}, {&out.tensile, (features & kTensileParticle) != 0},
      {&out.ejection, solids}, {&out.rigid, rigids}};
  // The tile buffer's capacity, not its size: rows move between tiles as the flow changes,
  // and the contact stage sizes every tile for the largest (so steady steps never allocate).
  for (const auto& [list, filled] : lists) list->reserve(filled ? std::max(n, contacts.a.capacity()) : 1);
  std::uint32_t* viscous = out.viscous.data();
  std::uint32_t* powder = out.powder.data();
  std::uint32_t* repulsive = out.repulsive.data();
  std::uint32_t* tensile = out.tensile.data();
  std::uint32_t* ejection = out.ejection.data();
  std::uint32_t* rigid = out.rigid.data();
  std::size_t nv = 0, np = 0, nr = 0, nt = 0, ne = 0, ng = 0;
  const bool wantsGroups = solids || rigids || (features & kRepulsiveParticle) != 0;
  forEachContact(contacts, ContactSelection{}, [&](std::size_t c, std::uint32_t a, std::uint32_t b) {
    const auto slot = static_cast<std::uint32_t>(c);
    // Each particle's flags read once; every list written unconditionally, kept by its gate.
    const std::uint32_t either = (flags[a] | flags[b]) & features;
    const bool otherGroup = wantsGroups && group[a] != group[b];
    viscous[nv] = slot;
    nv += viscousGate(either);
    powder[np] = slot;
    np += powderGate(either, contacts.weight[c]);
    repulsive[nr] = slot;
    nr += repulsiveGate(either, otherGroup);
    tensile[nt] = slot;
    nt += tensileGate(either);
    ejection[ne] = slot;
    ne += solids && ejectionGate(otherGroup, depth[a] + depth[b]);
    rigid[ng] = slot;
    ng += rigids && otherGroup && (rigidOf[a] >= 0 || rigidOf[b] >= 0);
  });
  out.viscous.resize(nv);
  out.powder.resize(np);
  out.repulsive.resize(nr);
  out.tensile.resize(nt);
  out.ejection.resize(ne);
  out.rigid.resize(ng);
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

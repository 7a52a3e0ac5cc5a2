#pragma once
// listMaterialContacts (material_forces.h) over a lane set: included by the translation
// units that instantiate it (kernels/kernel_table_of.h, material_forces.cpp for one lane).
//
// A vector of contact slots at a time: the partners' flags (and groups, depths, rigid
// groups when a list needs them) are gathered, each gate of material_gates.h becomes a lane
// mask, and each list takes its lanes by a compressed store. Lanes keep slot order and the
// masks are the gates lane by lane, so every width writes the same lists.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "../material_forces.h"
#include "../material_gates.h"
#include "surge/particle_flags.h"
#include "surge/simd/wide.h"

namespace surge::detail {

template <class Lanes>
void listMaterialContactsOf(const ContactBuffer& contacts, const std::uint32_t* flags, const std::int32_t* group,
                            const float* depth, std::uint32_t features, MaterialContacts& out,
                            const std::int32_t* rigidOf) {
  using F = typename Lanes::F;
  using I = typename Lanes::I;
  using M = typename Lanes::M;
  constexpr std::size_t W = Lanes::width;
  const std::size_t n = contacts.size();
  const bool viscousOn = (features & kViscousParticle) != 0, powderOn = (features & kPowderParticle) != 0;
  const bool repulsiveOn = (features & kRepulsiveParticle) != 0, tensileOn = (features & kTensileParticle) != 0;
  const bool solids = group != nullptr && depth != nullptr;
  const bool rigids = group != nullptr && rigidOf != nullptr;
  const bool wantsGroups = solids || rigids || repulsiveOn;
  // Room for every contact (the lists only grow) and one vector of slack, since compressed
  // stores write whole vectors. The tile buffer's capacity, not its size: rows move between
  // tiles as the flow changes, and the contact stage sizes every tile for the largest (so
  // steady steps never allocate). A list the scene cannot fill stays empty.
  const std::pair<AlignedArray<std::uint32_t>*, bool> lists[] = {{&out.viscous, viscousOn}, {&out.powder, powderOn},
                                                                 {&out.repulsive, repulsiveOn}, {&out.tensile, tensileOn},
                                                                 {&out.ejection, solids},       {&out.rigid, rigids}};
  for (const auto& [list, filled] : lists) {
    if (filled) list->reserve(std::max(n, contacts.a.capacity()) + W);
    list->clear();
  }
  auto* viscous = reinterpret_cast<std::int32_t*>(out.viscous.data());
  auto* powder = reinterpret_cast<std::int32_t*>(out.powder.data());
  auto* repulsive = reinterpret_cast<std::int32_t*>(out.repulsive.data());
  auto* tensile = reinterpret_cast<std::int32_t*>(out.tensile.data());
  auto* ejection = reinterpret_cast<std::int32_t*>(out.ejection.data());
  auto* rigid = reinterpret_cast<std::int32_t*>(out.rigid.data());
  std::size_t nv = 0, np = 0, nr = 0, nt = 0, ne = 0, ng = 0;

  const auto* flagBase = reinterpret_cast<const std::int32_t*>(flags);
  const auto* slotA = reinterpret_cast<const std::int32_t*>(contacts.a.data());
  const auto* slotB = reinterpret_cast<const std::int32_t*>(contacts.b.data());
  const I featureBits = Lanes::splatInt(static_cast<std::int32_t>(features));
  const I zero = Lanes::splatInt(0);
  const F powderMin = Lanes::splat(kPowderMinWeight), noDepth = Lanes::splat(0.0f);
  const I lane = Lanes::laneIndex();
  const auto flagged = [](I either, std::uint32_t bit) { return !Lanes::noBitsSet(either, static_cast<std::int32_t>(bit)); };
  std::size_t c = 0;
  for (; c + W <= n; c += W) {
    const I a = Lanes::loadUnaligned(slotA + c), b = Lanes::loadUnaligned(slotB + c);
    const M real = Lanes::lessThan(a, b);  // Padding has a == b; a real contact a < b.
    const I either = (Lanes::gather(flagBase, a) | Lanes::gather(flagBase, b)) & featureBits;
    const I slot = lane + Lanes::splatInt(static_cast<std::int32_t>(c));
    M otherGroup = real & !real;  // All false.
    I groupA = zero, groupB = zero;
    if (wantsGroups) {
      groupA = Lanes::gather(group, a), groupB = Lanes::gather(group, b);
      otherGroup = real & (Lanes::lessThan(groupA, groupB) | Lanes::lessThan(groupB, groupA));
    }
    if (viscousOn) nv += Lanes::compressStore(viscous + nv, real & flagged(either, kViscousParticle), slot);
    if (powderOn) {
      const M heavy = Lanes::loadUnaligned(contacts.weight.data() + c) > powderMin;
      np += Lanes::compressStore(powder + np, real & flagged(either, kPowderParticle) & heavy, slot);
    }
    if (repulsiveOn) nr += Lanes::compressStore(repulsive + nr, otherGroup & flagged(either, kRepulsiveParticle), slot);
    if (tensileOn) nt += Lanes::compressStore(tensile + nt, real & flagged(either, kTensileParticle), slot);
    if (solids) {
      const M deep = (Lanes::gather(depth, a) + Lanes::gather(depth, b)) > noDepth;
      ne += Lanes::compressStore(ejection + ne, otherGroup & deep, slot);
    }
    if (rigids) {
      const M neitherRigid = Lanes::lessThan(Lanes::gather(rigidOf, a), zero) & Lanes::lessThan(Lanes::gather(rigidOf, b), zero);
      const M rigidSide = !neitherRigid;
      ng += Lanes::compressStore(rigid + ng, otherGroup & rigidSide, slot);
    }
  }
  // The tail (solve-layout buffers are whole batches, so only for other sizes), one slot at a
  // time with the gates themselves.
  for (; c < n; ++c) {
    const std::uint32_t a = contacts.a[c], b = contacts.b[c];
    if (isPaddingContact(a, b)) continue;
    const std::uint32_t either = (flags[a] | flags[b]) & features;
    const bool otherGroup = wantsGroups && group[a] != group[b];
    const auto slot = static_cast<std::int32_t>(c);
    if (viscousOn && viscousGate(either)) viscous[nv++] = slot;
    if (powderOn && powderGate(either, contacts.weight[c])) powder[np++] = slot;
    if (repulsiveOn && repulsiveGate(either, otherGroup)) repulsive[nr++] = slot;
    if (tensileOn && tensileGate(either)) tensile[nt++] = slot;
    if (solids && ejectionGate(otherGroup, depth[a] + depth[b])) ejection[ne++] = slot;
    if (rigids && otherGroup && (rigidOf[a] >= 0 || rigidOf[b] >= 0)) rigid[ng++] = slot;
  }
  out.viscous.resize(nv), out.powder.resize(np), out.repulsive.resize(nr);
  out.tensile.resize(nt), out.ejection.resize(ne), out.rigid.resize(ng);
}

}  // namespace surge::detail

#pragma once
// listMaterialContacts (material_forces.h) over a lane set: included by the translation
// units that instantiate it (kernels/kernel_table_of.h, material_forces.cpp for one lane).
//
// A vector of contact slots at a time: the partners' material words (material_gates.h) are
// gathered, each gate becomes a lane mask, and each list takes its lanes by a compressed
// store. Lanes keep slot order and the masks are the gates lane by lane, so every width
// writes the same lists.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "../material_forces.h"
#include "../material_gates.h"
#include "surge/simd/wide.h"

namespace surge::detail {

/// Lists of `lists` (kWord* bits: viscous, powder, repulsive, tensile; kWordDeep the
/// ejection list, kWordRigid rigid damping's) from the particles' words. `wholeGroups`, when
/// not null, is each particle's group, read instead of the words' group fields (a scene with
/// kPackedGroupLimit group slots or more).
template <class Lanes>
void listMaterialContactsOf(const ContactBuffer& contacts, const std::uint32_t* words,
                            const std::int32_t* wholeGroups, std::uint32_t lists, MaterialContacts& out) {
  using F = typename Lanes::F;
  using I = typename Lanes::I;
  using M = typename Lanes::M;
  constexpr std::size_t W = Lanes::width;
  const std::size_t n = contacts.size();
  // Room for every contact (the lists only grow) and one vector of slack, since compressed
  // stores write whole vectors. The tile buffer's capacity, not its size: rows move between
  // tiles as the flow changes, and the contact stage sizes every tile for the largest (so
  // steady steps never allocate). A list the scene cannot fill stays empty.
  const std::pair<AlignedArray<std::uint32_t>*, std::uint32_t> named[] = {
      {&out.viscous, kWordViscous}, {&out.powder, kWordPowder},   {&out.repulsive, kWordRepulsive},
      {&out.tensile, kWordTensile}, {&out.ejection, kWordDeep},   {&out.rigid, kWordRigid}};
  for (const auto& [list, bit] : named) {
    if (lists & bit) list->reserve(std::max(n, contacts.a.capacity()) + W);
    list->clear();
  }
  auto* viscous = reinterpret_cast<std::int32_t*>(out.viscous.data());
  auto* powder = reinterpret_cast<std::int32_t*>(out.powder.data());
  auto* repulsive = reinterpret_cast<std::int32_t*>(out.repulsive.data());
  auto* tensile = reinterpret_cast<std::int32_t*>(out.tensile.data());
  auto* ejection = reinterpret_cast<std::int32_t*>(out.ejection.data());
  auto* rigid = reinterpret_cast<std::int32_t*>(out.rigid.data());
  std::size_t nv = 0, np = 0, nr = 0, nt = 0, ne = 0, ng = 0;

  const auto* wordBase = reinterpret_cast<const std::int32_t*>(words);
  const auto* slotA = reinterpret_cast<const std::int32_t*>(contacts.a.data());
  const auto* slotB = reinterpret_cast<const std::int32_t*>(contacts.b.data());
  const F powderMin = Lanes::splat(kPowderMinWeight);
  const I lane = Lanes::laneIndex();
  const I groupBits = Lanes::splatInt(static_cast<std::int32_t>(~((1u << kWordGroupShift) - 1u)));
  const auto has = [](I word, std::uint32_t bit) { return !Lanes::noBitsSet(word, static_cast<std::int32_t>(bit)); };
  std::size_t c = 0;
  for (; c + W <= n; c += W) {
    const I a = Lanes::loadUnaligned(slotA + c), b = Lanes::loadUnaligned(slotB + c);
    const M real = Lanes::lessThan(a, b);  // Padding has a == b; a real contact a < b.
    const I wordA = Lanes::gather(wordBase, a), wordB = Lanes::gather(wordBase, b);
    const I either = wordA | wordB;
    I groupA = wordA & groupBits, groupB = wordB & groupBits;
    if (wholeGroups != nullptr) groupA = Lanes::gather(wholeGroups, a), groupB = Lanes::gather(wholeGroups, b);
    const M otherGroup = real & (Lanes::lessThan(groupA, groupB) | Lanes::lessThan(groupB, groupA));
    const I slot = lane + Lanes::splatInt(static_cast<std::int32_t>(c));
    if (lists & kWordViscous) nv += Lanes::compressStore(viscous + nv, real & has(either, kWordViscous), slot);
    if (lists & kWordPowder) {
      const M heavy = Lanes::loadUnaligned(contacts.weight.data() + c) > powderMin;
      np += Lanes::compressStore(powder + np, real & has(either, kWordPowder) & heavy, slot);
    }
    if (lists & kWordRepulsive) nr += Lanes::compressStore(repulsive + nr, otherGroup & has(either, kWordRepulsive), slot);
    if (lists & kWordTensile) nt += Lanes::compressStore(tensile + nt, real & has(either, kWordTensile), slot);
    if (lists & kWordDeep) ne += Lanes::compressStore(ejection + ne, otherGroup & has(either, kWordDeep), slot);
    if (lists & kWordRigid) ng += Lanes::compressStore(rigid + ng, otherGroup & has(either, kWordRigid), slot);
  }
  // The tail (solve-layout buffers are whole batches, so only for other sizes), a slot at a time.
  for (; c < n; ++c) {
    const std::uint32_t a = contacts.a[c], b = contacts.b[c];
    if (isPaddingContact(a, b)) continue;
    const std::uint32_t either = words[a] | words[b];
    const bool otherGroup = wholeGroups != nullptr ? wholeGroups[a] != wholeGroups[b]
                                                   : (words[a] >> kWordGroupShift) != (words[b] >> kWordGroupShift);
    const auto slot = static_cast<std::int32_t>(c);
    if ((lists & kWordViscous) && (either & kWordViscous)) viscous[nv++] = slot;
    if ((lists & kWordPowder) && (either & kWordPowder) && contacts.weight[c] > kPowderMinWeight) powder[np++] = slot;
    if ((lists & kWordRepulsive) && (either & kWordRepulsive) && otherGroup) repulsive[nr++] = slot;
    if ((lists & kWordTensile) && (either & kWordTensile)) tensile[nt++] = slot;
    if ((lists & kWordDeep) && (either & kWordDeep) && otherGroup) ejection[ne++] = slot;
    if ((lists & kWordRigid) && (either & kWordRigid) && otherGroup) rigid[ng++] = slot;
  }
  out.viscous.resize(nv), out.powder.resize(np), out.repulsive.resize(nr);
  out.tensile.resize(nt), out.ejection.resize(ne), out.rigid.resize(ng);
}

}  // namespace surge::detail

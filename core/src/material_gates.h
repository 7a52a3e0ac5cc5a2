#pragma once
// Which contacts each material kernel acts on, from the contact's flags (flags[a] | flags[b])
// and what else the material reads: the kernels of material_forces.h and the lists of
// listMaterialContacts (kernels/material_list_kernels.h, lane by lane) decide with these.

#include <cstdint>

#include "surge/particle_flags.h"

namespace surge::detail {

/// Powder acts between particles closer than 0.75 D (LiquidFun's particle stride) only.
inline constexpr float kPowderMinWeight = 1.0f - 0.75f;

constexpr bool viscousGate(std::uint32_t either) { return (either & kViscousParticle) != 0; }
constexpr bool powderGate(std::uint32_t either, float w) {
  return (either & kPowderParticle) != 0 && w > kPowderMinWeight;
}
constexpr bool repulsiveGate(std::uint32_t either, bool otherGroup) {
  return (either & kRepulsiveParticle) != 0 && otherGroup;
}
constexpr bool tensileGate(std::uint32_t either) { return (either & kTensileParticle) != 0; }
/// Zero depth on both sides pushes nothing, so those contacts are left out.
constexpr bool ejectionGate(bool otherGroup, float depthSum) { return otherGroup && depthSum > 0.0f; }

/// listMaterialContacts reads one word per particle, so a contact costs two gathers, not
/// eight: the material flags the scene uses, whether the particle lies inside its solid group
/// (depth > 0; depths are never negative, so depth[a] + depth[b] > 0 exactly when one is)
/// and whether it is in a rigid group, then its group slot + 1 (0: no group) from bit 6.
/// The words of a list's particles carry the bit that names the list too.
inline constexpr std::uint32_t kWordViscous = 1u << 0, kWordPowder = 1u << 1, kWordRepulsive = 1u << 2;
inline constexpr std::uint32_t kWordTensile = 1u << 3, kWordDeep = 1u << 4, kWordRigid = 1u << 5;
inline constexpr int kWordGroupShift = 6;
/// Group slots below this pack into a word; a scene with more is listed with the groups read whole.
inline constexpr std::uint32_t kPackedGroupLimit = (1u << (32 - kWordGroupShift)) - 1u;

}  // namespace surge::detail

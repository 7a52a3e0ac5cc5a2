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

}  // namespace surge::detail

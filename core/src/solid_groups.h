#pragma once
// Solid groups: each particle's depth below its group's surface, LiquidFun's measure for
// how hard overlapping solids push each other apart (the ejection stage, material_forces.h).
//
// Depth is a shortest-path distance over the group's own contacts: particles with little
// weight from their group (< 0.8, the surface) are at depth 0, and each contact is a step
// of 1 - w (closer particles are nearer to each other). The result is in metres (times D).
// It is recomputed only when a group changes (creation, lost particles) and travels with
// the particles otherwise.

#include <cstdint>
#include <span>
#include <vector>

#include "aligned_array.h"
#include "contact_buffer.h"

namespace surge::detail {

struct DepthScratch {
  AlignedArray<float> groupWeight;
  std::vector<std::uint32_t> a, b;
  std::vector<float> step;
};

/// Recomputes depth[i] for every particle whose group g has stale[g] != 0, from the
/// contacts of one substep (tiles in order). Other particles keep their depth.
void computeSolidDepth(std::span<const ContactBuffer> tileContacts, std::span<const std::int32_t> group,
                       std::span<const std::uint8_t> stale, float diameter, std::span<float> depth,
                       DepthScratch& scratch);

}  // namespace surge::detail

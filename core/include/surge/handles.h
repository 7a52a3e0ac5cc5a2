#pragma once
/// @file handles.h
/// Stable handles. The engine reorders its particle arrays every substep (by grid cell) and
/// compacts them when particles are destroyed; a handle stays valid across both and maps to
/// the particle's current index in O(1). A handle whose particle was destroyed is stale:
/// every call that takes it reports ErrorCode::kInvalidHandle. All-zero is the null handle.

#include <cstdint>

namespace surge {

/// A particle's stable identity: slot in the handle table plus the slot's generation.
struct ParticleHandle {
  std::uint32_t slot = 0;
  std::uint32_t generation = 0;  ///< 0 only for the null handle.
  friend bool operator==(ParticleHandle, ParticleHandle) = default;
};

/// A particle group's stable identity.
struct GroupHandle {
  std::uint32_t slot = 0;
  std::uint32_t generation = 0;  ///< 0 only for the null handle.
  friend bool operator==(GroupHandle, GroupHandle) = default;
};

}  // namespace surge

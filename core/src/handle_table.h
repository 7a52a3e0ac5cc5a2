#pragma once
// Slot table behind stable handles: slot -> current particle (or group) index, plus a
// generation that changes when the slot is freed, so stale handles are detected in O(1).

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace surge::detail {

inline constexpr std::uint32_t kNoIndex = std::numeric_limits<std::uint32_t>::max();

class HandleTable {
 public:
  /// Takes the most recently freed slot (a deterministic choice) or a new one.
  std::uint32_t acquire(std::uint32_t index) {
    std::uint32_t slot;
    if (!free_.empty()) {
      slot = free_.back();
      free_.pop_back();
    } else {
      slot = static_cast<std::uint32_t>(index_.size());
      index_.push_back(kNoIndex);
      generation_.push_back(1);
    }
    index_[slot] = index;
    return slot;
  }
  /// Frees a slot: handles to it become stale.
  void release(std::uint32_t slot) {
    index_[slot] = kNoIndex;
    generation_[slot] = generation_[slot] == std::numeric_limits<std::uint32_t>::max() ? 1 : generation_[slot] + 1;
    free_.push_back(slot);
  }
  /// Current index of a live (slot, generation), or kNoIndex.
  std::uint32_t find(std::uint32_t slot, std::uint32_t generation) const {
    if (slot >= index_.size() || generation == 0 || generation_[slot] != generation) return kNoIndex;
    return index_[slot];
  }
  std::uint32_t generation(std::uint32_t slot) const { return generation_[slot]; }
  /// Current index of a slot known to be live.
  std::uint32_t indexOf(std::uint32_t slot) const { return index_[slot]; }
  void setIndex(std::uint32_t slot, std::uint32_t index) { index_[slot] = index; }
  std::uint32_t* indexData() { return index_.data(); }
  std::size_t slotCount() const { return index_.size(); }
  std::size_t reservedBytes() const {
    return (index_.capacity() + generation_.capacity() + free_.capacity()) * sizeof(std::uint32_t);
  }
  /// Room for n slots. Grows geometrically (std::vector::reserve allocates exactly n), so
  /// creating particles one at a time costs amortised O(1) per particle.
  void reserve(std::size_t n) {
    if (n <= index_.capacity()) return;
    const std::size_t room = std::max(n, 2 * index_.capacity());
    index_.reserve(room);
    generation_.reserve(room);
    free_.reserve(room);
  }

 private:
  std::vector<std::uint32_t> index_;
  std::vector<std::uint32_t> generation_;
  std::vector<std::uint32_t> free_;
};

}  // namespace surge::detail

#include "particle_store.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <type_traits>

#include "surge/parallel/parallel_for.h"
#include "surge/simd/gather.h"

namespace surge::detail {
namespace {

// Reorders in fixed chunks: a chunk writes only its own range of the target.
constexpr std::size_t kGatherChunk = 16384;

template <class T>
void gatherArray(AlignedArray<T>& array, AlignedArray<T>& spare, std::span<const std::uint32_t> order) {
  const std::size_t n = order.size();
  // The two swap roles, so the spare takes the array's room: no more, no less.
  spare.reserveExact(std::max(n, array.capacity()));
  spare.resize(n);
  const T* source = array.data();
  T* target = spare.data();
  parallel::forEachChunk(n, kGatherChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
    simd::gatherByIndex(source, order.data() + begin, target + begin, end - begin);
  });
  array.swap(spare);
}

// Whether every element has the same bits. Blocks keep the inner loop branch-free and stop
// soon after a difference.
template <class T>
bool allSameBits(const AlignedArray<T>& array) {
  using Bits = std::conditional_t<sizeof(T) == 8, std::uint64_t, std::uint32_t>;
  static_assert(sizeof(T) == sizeof(Bits));
  const std::size_t n = array.size();
  if (n == 0) return true;
  const T* values = array.data();
  const Bits first = std::bit_cast<Bits>(values[0]);
  constexpr std::size_t kBlock = 1024;
  for (std::size_t begin = 0; begin < n; begin += kBlock) {
    const std::size_t end = std::min(n, begin + kBlock);
    Bits differ = 0;
    for (std::size_t i = begin; i < end; ++i) differ |= std::bit_cast<Bits>(values[i]) ^ first;
    if (differ != 0) return false;
  }
  return true;
}

// A cold array whose elements are all the same (no user data, no lifetimes, one colour:
// common) is its own permutation: reading it once is cheaper than moving it.
template <class T>
void gatherUnlessUniform(AlignedArray<T>& array, AlignedArray<T>& spare, std::span<const std::uint32_t> order) {
  if (array.size() == order.size() && allSameBits(array)) return;
  gatherArray(array, spare, order);
}

template <class T>
void compactArray(AlignedArray<T>& array, std::span<const std::uint8_t> keep) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (keep[i]) array[out++] = array[i];
  }
  array.resize(out);
}

}  // namespace

std::size_t ParticleStore::grow(std::size_t n) {
  const std::size_t first = size();
  const std::size_t total = first + n;
  // The first particles of a store (a scene's initial fill, often all it will have) get
  // exactly their room; later growth keeps its headroom, so emitters append cheaply.
  if (first == 0) {
    positionX.reserveExact(total), positionY.reserveExact(total), velocityX.reserveExact(total);
    velocityY.reserveExact(total), flags.reserveExact(total), weight.reserveExact(total);
    staticWeight.reserveExact(total), slot.reserveExact(total), group.reserveExact(total);
    depth.reserveExact(total), staticPressure.reserveExact(total), color.reserveExact(total);
    userData.reserveExact(total), lifetime.reserveExact(total);
  }
  positionX.resize(total), positionY.resize(total), velocityX.resize(total), velocityY.resize(total);
  flags.resize(total), weight.resize(total), staticWeight.resize(total), slot.resize(total), group.resize(total),
      depth.resize(total), staticPressure.resize(total), color.resize(total);
  userData.resize(total), lifetime.resize(total);
  return first;
}

std::size_t ParticleStore::compact(std::span<const std::uint8_t> keep) {
  compactArray(positionX, keep), compactArray(positionY, keep);
  compactArray(velocityX, keep), compactArray(velocityY, keep);
  compactArray(flags, keep), compactArray(weight, keep), compactArray(staticWeight, keep), compactArray(slot, keep);
  compactArray(group, keep), compactArray(depth, keep), compactArray(staticPressure, keep);
  compactArray(color, keep), compactArray(userData, keep);
  compactArray(lifetime, keep);
  return size();
}

void gatherHot(ParticleStore& store, ParticleStore& spare, std::span<const std::uint32_t> order, MovedHotArrays moved) {
  gatherArray(store.positionX, spare.positionX, order);
  gatherArray(store.positionY, spare.positionY, order);
  gatherArray(store.velocityX, spare.velocityX, order);
  gatherArray(store.velocityY, spare.velocityY, order);
  if (moved.flags) gatherArray(store.flags, spare.flags, order);
  if (moved.staticWeight) gatherArray(store.staticWeight, spare.staticWeight, order);
  if (moved.groups) {
    gatherArray(store.group, spare.group, order);
    gatherArray(store.depth, spare.depth, order);
  }
  if (moved.staticPressure) gatherArray(store.staticPressure, spare.staticPressure, order);
  store.weight.resize(order.size());  // Recomputed from contacts: no need to move it.
}

void gatherCold(ParticleStore& store, ParticleStore& spare, std::span<const std::uint32_t> order, bool withGroups) {
  gatherArray(store.slot, spare.slot, order);  // Unique per particle.
  if (withGroups) {
    gatherUnlessUniform(store.group, spare.group, order);
    gatherUnlessUniform(store.depth, spare.depth, order);
  }
  gatherUnlessUniform(store.color, spare.color, order);
  gatherUnlessUniform(store.userData, spare.userData, order);
  gatherUnlessUniform(store.lifetime, spare.lifetime, order);
}

}  // namespace surge::detail

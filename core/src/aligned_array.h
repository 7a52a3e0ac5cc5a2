#pragma once
// A growable array of trivially copyable T, 64-byte aligned, padded past its size so
// full-width SIMD loads at the tail stay inside the allocation. Capacity only grows, so a
// steady-state step reuses its buffers and allocates nothing.

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <new>
#include <span>
#include <type_traits>
#include <utility>

#include "surge/simd/wide.h"

namespace surge::detail {

template <class T>
class AlignedArray {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  AlignedArray() = default;
  AlignedArray(const AlignedArray& other) { *this = other; }
  AlignedArray& operator=(const AlignedArray& other) {
    if (this != &other) {
      resize(other.size_);
      if (size_ != 0) std::memcpy(data_, other.data_, size_ * sizeof(T));
    }
    return *this;
  }
  AlignedArray(AlignedArray&& other) noexcept { swap(other); }
  AlignedArray& operator=(AlignedArray&& other) noexcept {
    swap(other);
    return *this;
  }
  ~AlignedArray() { release(); }

  void swap(AlignedArray& other) noexcept {
    std::swap(data_, other.data_);
    std::swap(size_, other.size_);
    std::swap(capacity_, other.capacity_);
  }

  /// Grows capacity to at least n, keeping the contents. Never shrinks.
  void reserve(std::size_t n) {
    if (n <= capacity_) return;
    // Headroom on every growth, so sizes that wander (contacts per tile) settle quickly
    // and a steady-state step stops allocating.
    reserveExact(std::max(n + n / 4, capacity_ + capacity_ / 2));
  }
  /// Grows capacity to n (rounded up to the padding), without headroom. Never shrinks.
  void reserveExact(std::size_t n) {
    if (n <= capacity_) return;
    const std::size_t grown = n;
    const std::size_t padded = (grown + simd::kPadElements - 1) / simd::kPadElements * simd::kPadElements;
    // Extra kPadElements so a vector load starting at the last element stays in bounds.
    T* fresh =
        static_cast<T*>(::operator new ((padded + simd::kPadElements) * sizeof(T), std::align_val_t{simd::kAlignment}));
    std::memset(static_cast<void*>(fresh), 0, (padded + simd::kPadElements) * sizeof(T));
    if (size_ != 0) std::memcpy(static_cast<void*>(fresh), data_, size_ * sizeof(T));
    release();
    data_ = fresh;
    capacity_ = padded;
  }
  /// Sets the size; new elements are left as they were in memory (zero when fresh).
  void resize(std::size_t n) {
    reserve(n);
    size_ = n;
  }
  void push_back(const T& value) {
    reserve(size_ + 1);
    data_[size_++] = value;
  }
  void clear() { size_ = 0; }

  T* data() { return data_; }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  std::span<T> span() { return {data_, size_}; }
  std::span<const T> span() const { return {data_, size_}; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }

 private:
  void release() {
    if (data_ != nullptr) ::operator delete (static_cast<void*>(data_), std::align_val_t{simd::kAlignment});
    data_ = nullptr;
    capacity_ = 0;
  }

  T* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

}  // namespace surge::detail

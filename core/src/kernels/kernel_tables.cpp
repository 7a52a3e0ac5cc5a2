// The scalar table, and which of the tables built the CPU can run.

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <string>
#include <vector>

#include "kernel_table_of.h"
#include "surge/error.h"

// The entry points of the instruction-set objects (kernels/arch_kernels.cpp).
extern "C" {
#if SURGE_X86_KERNEL_SETS
const surge::detail::KernelTable* surge_kernel_table_sse2();
const surge::detail::KernelTable* surge_kernel_table_avx2();
const surge::detail::KernelTable* surge_kernel_table_avx512();
#elif SURGE_WIDE_KERNEL_SET
const surge::detail::KernelTable* surge_kernel_table_wide();
#endif
}

namespace surge::detail {

namespace {

std::vector<const KernelTable*> detectAvailable() {
  std::vector<const KernelTable*> tables{&scalarKernels()};
#if SURGE_X86_KERNEL_SETS
  __builtin_cpu_init();
  // SSE2 is part of x86-64. The AVX-512 set is compiled for F, CD, BW, DQ and VL (every
  // AVX-512 CPU since Skylake-SP); libgcc's checks include the OS's saving of the registers.
  tables.push_back(surge_kernel_table_sse2());
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt")) tables.push_back(surge_kernel_table_avx2());
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512cd") &&
      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("popcnt")) {
    tables.push_back(surge_kernel_table_avx512());
  }
#elif SURGE_WIDE_KERNEL_SET
  tables.push_back(surge_kernel_table_wide());
#endif
  return tables;
}

}  // namespace

std::string kernelWidthList() {
  std::string list;
  for (const KernelTable* table : availableKernels()) list += (list.empty() ? "" : ", ") + std::to_string(table->width);
  return list;
}

const KernelTable& scalarKernels() {
  static constexpr KernelTable table = kernelTableOf<simd::ScalarLanes>("scalar");
  return table;
}

std::span<const KernelTable* const> availableKernels() {
  static const std::vector<const KernelTable*> tables = detectAvailable();
  return tables;
}

const KernelTable& widestKernels() { return *availableKernels().back(); }

const KernelTable* kernelsOfWidth(std::size_t width) {
  for (const KernelTable* table : availableKernels()) {
    if (table->width == width) return table;
  }
  return nullptr;
}

const KernelTable& defaultKernels() {
  const char* chosen = std::getenv("SURGE_SIMD_WIDTH");
  if (chosen == nullptr || *chosen == '\0') return widestKernels();
  char* end = nullptr;
  errno = 0;
  const unsigned long width = std::strtoul(chosen, &end, 10);
  const KernelTable* table = (*end == '\0' && errno == 0 && chosen[0] != '-') ? kernelsOfWidth(width) : nullptr;
  if (table == nullptr) {
    throw Error(ErrorCode::kInvalidArgument, std::string("SURGE_SIMD_WIDTH=") + chosen +
                                                 ": not a kernel width of this build and CPU (available: " +
                                                 kernelWidthList() + ")");
  }
  return *table;
}

}  // namespace surge::detail

// One instruction set's kernel table. CMake compiles this file once per set, with that
// set's flags and SURGE_KERNEL_SET naming it, then keeps only the table's entry point
// global in the object (core/kernel_sets.cmake): every function the kernels inline
// (theirs, xsimd's, the standard library's) becomes local to the object, so the linker
// can never hand the set's copy of one to the rest of the library, which must run on CPUs
// without the set.

#include "kernel_table_of.h"

#define SURGE_CONCAT_INNER(a, b) a##b
#define SURGE_CONCAT(a, b) SURGE_CONCAT_INNER(a, b)
#define SURGE_STRING_INNER(a) #a
#define SURGE_STRING(a) SURGE_STRING_INNER(a)

extern "C" const surge::detail::KernelTable* SURGE_CONCAT(surge_kernel_table_, SURGE_KERNEL_SET)() {
  static constexpr surge::detail::KernelTable table =
      surge::detail::kernelTableOf<surge::simd::WideLanes>(SURGE_STRING(SURGE_KERNEL_SET));
  return &table;
}

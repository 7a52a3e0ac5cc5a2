cmake_minimum_required(VERSION 3.25)
project(surge VERSION 0.1.0 LANGUAGES CXX)

option(SURGE_SIMD "Build the xsimd kernels (OFF builds the scalar path of the same source)" ON)
set(SURGE_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address' (address+undefined) or 'thread'")
set(SURGE_MARCH "native" CACHE STRING "Value for -march (the SIMD width follows it)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(TBB 2021 REQUIRED)
find_package(xsimd 8.1 REQUIRED)
find_package(box2d REQUIRED)

# Common flags for every Surge target: warnings, fixed floating-point semantics
# (no FMA contraction, so SIMD and scalar kernels give the same bits), the SIMD arch.
add_library(surge_options INTERFACE)
target_compile_options(surge_options INTERFACE -Wall -Wextra -ffp-contract=off -fno-math-errno)
# gcc 12 false positives: -Wmaybe-uninitialized inside its own avx512fintrin.h when xsimd
# inlines _mm512_undefined_*, -Wrestrict in std::string concatenation (GCC PR 105329), and
# -Wfree-nonheap-object on an inlined std::vector destructor (seen in tests/kernels_test.cpp).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(surge_options INTERFACE -Wno-maybe-uninitialized -Wno-restrict -Wno-free-nonheap-object)
endif()
if(SURGE_MARCH)
  target_compile_options(surge_options INTERFACE -march=${SURGE_MARCH})
endif()
if(SURGE_SANITIZE STREQUAL "address")
  # vptr is off: it fails inside TBB's own flow-graph header (a type check across the
  # uninstrumented libtbb), not in Surge.
  target_compile_options(surge_options INTERFACE -fsanitize=address,undefined -fno-sanitize=vptr
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(surge_options INTERFACE -fsanitize=address,undefined -fno-sanitize=vptr)
elseif(SURGE_SANITIZE STREQUAL "thread")
  target_compile_options(surge_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(surge_options INTERFACE -fsanitize=thread)
elseif(NOT SURGE_SANITIZE STREQUAL "")
  message(FATAL_ERROR "SURGE_SANITIZE must be empty, 'address' or 'thread'")
endif()

add_subdirectory(simd)
add_subdirectory(parallel)
add_subdirectory(core)
add_subdirectory(box2d_bridge)

# The composed library users link against.
add_library(surge INTERFACE)
target_link_libraries(surge INTERFACE surge_core surge_parallel surge_simd surge_box2d_bridge)
add_library(surge::surge ALIAS surge)

if(PROJECT_IS_TOP_LEVEL)
  enable_testing()
  add_subdirectory(tools)
  add_subdirectory(capi)
  add_subdirectory(tests)
  add_subdirectory(bench)
endif()

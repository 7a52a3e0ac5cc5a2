cmake_minimum_required(VERSION 3.25)
project(surge VERSION 0.4.0 LANGUAGES CXX)

option(SURGE_SIMD "Build the xsimd kernels (OFF builds the scalar path of the same source)" ON)
# Which libsurge to build; surge::surge is the shared one when it is built. BUILD_SHARED_LIBS,
# when set, gives SURGE_BUILD_SHARED's default as CMake users expect.
if(DEFINED BUILD_SHARED_LIBS)
  set(SURGE_BUILD_SHARED_DEFAULT ${BUILD_SHARED_LIBS})
else()
  set(SURGE_BUILD_SHARED_DEFAULT ON)
endif()
option(SURGE_BUILD_SHARED "Build libsurge.so" ${SURGE_BUILD_SHARED_DEFAULT})
option(SURGE_BUILD_STATIC "Build libsurge.a" ON)
set(SURGE_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address' (address+undefined) or 'thread'")
# SURGE_PORTABLE is for packages and installs: the library must run on any x86-64, so it is
# compiled for baseline x86-64 instead of this machine's CPU (-march=native). The kernels
# have their own instruction sets either way (core/kernel_sets.cmake).
option(SURGE_PORTABLE "Build for any x86-64 CPU (packages, installs) instead of this machine's" OFF)
if(SURGE_PORTABLE)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
    set(SURGE_MARCH_DEFAULT "x86-64")
  else()
    set(SURGE_MARCH_DEFAULT "")
  endif()
else()
  set(SURGE_MARCH_DEFAULT "native")
endif()
set(SURGE_MARCH "${SURGE_MARCH_DEFAULT}" CACHE STRING "Value for -march (the SIMD width follows it); empty: none")
if(SURGE_PORTABLE AND SURGE_MARCH STREQUAL "native")
  # The cache keeps SURGE_MARCH from an earlier configure of this build directory.
  message(FATAL_ERROR "SURGE_PORTABLE=ON with SURGE_MARCH=native: pass -DSURGE_MARCH=${SURGE_MARCH_DEFAULT} "
                      "too, or use a fresh build directory")
endif()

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

# Flags for every Surge object: warnings, fixed floating-point semantics (no FMA
# contraction, so SIMD and scalar kernels give the same bits), sanitizers.
add_library(surge_base_options INTERFACE)
target_compile_options(surge_base_options INTERFACE -Wall -Wextra -ffp-contract=off -fno-math-errno)
# gcc 12 false positives: -Wmaybe-uninitialized inside its own avx512fintrin.h when xsimd
# inlines _mm512_undefined_*, -Wrestrict in std::string concatenation (GCC PR 105329), and
# -Wfree-nonheap-object on an inlined std::vector destructor (seen in tests/kernels_test.cpp).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(surge_base_options INTERFACE -Wno-maybe-uninitialized -Wno-restrict -Wno-free-nonheap-object)
endif()
if(SURGE_SANITIZE STREQUAL "address")
  # vptr is off: it fails inside TBB's own flow-graph header (a type check across the
  # uninstrumented libtbb), not in Surge.
  target_compile_options(surge_base_options INTERFACE -fsanitize=address,undefined -fno-sanitize=vptr
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(surge_base_options INTERFACE -fsanitize=address,undefined -fno-sanitize=vptr)
elseif(SURGE_SANITIZE STREQUAL "thread")
  target_compile_options(surge_base_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(surge_base_options INTERFACE -fsanitize=thread)
elseif(NOT SURGE_SANITIZE STREQUAL "")
  message(FATAL_ERROR "SURGE_SANITIZE must be empty, 'address' or 'thread'")
endif()
# libFuzzer targets (tests/fuzz/): clang only; every object gets the fuzzer's coverage.
option(SURGE_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)
if(SURGE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SURGE_FUZZ=ON needs clang (e.g. CC=clang-14 CXX=clang++-14)")
  endif()
  target_compile_options(surge_base_options INTERFACE -fsanitize=fuzzer-no-link)
endif()

# Shared libraries resolve every symbol at link time (a missing dependency fails there, not
# in a user's link), except under clang's sanitizers: clang leaves their runtime to the
# executable, so a sanitized shared library has undefined runtime symbols by design.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND (NOT SURGE_SANITIZE STREQUAL "" OR SURGE_FUZZ))
  set(SURGE_NO_UNDEFINED_LINK_OPTION "")
else()
  set(SURGE_NO_UNDEFINED_LINK_OPTION "LINKER:--no-undefined")
endif()

# surge_options: the base flags and -march, for everything but the kernel sets
# (core/kernel_sets.cmake), which choose their own instruction set.
add_library(surge_options INTERFACE)
target_link_libraries(surge_options INTERFACE surge_base_options)
if(SURGE_MARCH)
  target_compile_options(surge_options INTERFACE -march=${SURGE_MARCH})
endif()

include(package/library_parts.cmake)
add_subdirectory(simd)
add_subdirectory(parallel)
add_subdirectory(core)
add_subdirectory(box2d_bridge)
# The public headers need neither simd/ nor parallel/ headers, so only core's and the
# bridge's are installed.
surge_library_part(surge_parallel)
surge_library_part(surge_core INCLUDE_DIRS ${PROJECT_SOURCE_DIR}/core/include)
surge_library_part(surge_box2d_bridge INCLUDE_DIRS ${PROJECT_SOURCE_DIR}/box2d_bridge/include)

# The component libraries with their internals visible, for this project's own tools, tests
# and benchmarks (they reach into core/src and parallel/): statically linked, so nothing is
# hidden from them.
add_library(surge_parts INTERFACE)
target_link_libraries(surge_parts INTERFACE surge_core surge_parallel surge_simd surge_box2d_bridge)

# The library users link against: libsurge.so and libsurge.a (surge::surge), its install
# rules, CMake package and pkg-config file.
add_subdirectory(package)

if(PROJECT_IS_TOP_LEVEL)
  enable_testing()
  add_subdirectory(tools)
  add_subdirectory(capi)
  add_subdirectory(tests)
  add_subdirectory(bench)
  if(SURGE_FUZZ)
    add_subdirectory(tests/fuzz)
  endif()
endif()

# The kernel tables (core/src/kernels/kernel_table.h). The scalar table is part of
# surge_core. With SURGE_SIMD on x86-64, kernels/arch_kernels.cpp is compiled once per
# instruction set, each an object library with that set's flags instead of -march: one
# library then runs on any x86-64 CPU and picks the widest set the CPU has at run time
# (SURGE_SIMD_WIDTH or ParticleSystem::setSimdWidth choose another). Elsewhere one table
# is compiled with the build's -march. Each set's object keeps only its entry point global
# (tests/dispatch_isolation_test.cmake checks the symbols).
set(SURGE_KERNEL_SETS "")
if(SURGE_SIMD)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
    set(SURGE_KERNEL_SETS sse2 avx2 avx512)
    set(SURGE_KERNEL_FLAGS_sse2 -march=x86-64)
    set(SURGE_KERNEL_FLAGS_avx2 -march=x86-64 -mavx2 -mpopcnt)
    set(SURGE_KERNEL_FLAGS_avx512 -march=x86-64 -mavx512f -mavx512cd -mavx512bw -mavx512dq -mavx512vl -mpopcnt)
    target_compile_definitions(surge_core PRIVATE SURGE_X86_KERNEL_SETS=1)
  else()
    set(SURGE_KERNEL_SETS wide)
    set(SURGE_KERNEL_FLAGS_wide "")
    if(SURGE_MARCH)
      set(SURGE_KERNEL_FLAGS_wide -march=${SURGE_MARCH})
    endif()
    target_compile_definitions(surge_core PRIVATE SURGE_WIDE_KERNEL_SET=1)
  endif()
endif()

# The instruction sets are the sets' own; the tuning follows the build: a native build tunes
# them for this machine, as the rest of the library (measured in bench/README.md, "Kernel
# dispatch"), and a portable one for the generic CPU.
if(SURGE_MARCH STREQUAL "native")
  set(SURGE_KERNEL_TUNE -mtune=native)
else()
  set(SURGE_KERNEL_TUNE "")
endif()

if(SURGE_KERNEL_SETS AND NOT CMAKE_OBJCOPY)
  message(FATAL_ERROR "objcopy (binutils) is needed to isolate the kernel sets")
endif()
get_target_property(SURGE_TBB_INCLUDES TBB::tbb INTERFACE_INCLUDE_DIRECTORIES)
get_target_property(SURGE_XSIMD_INCLUDES xsimd INTERFACE_INCLUDE_DIRECTORIES)
set(SURGE_KERNEL_OBJECTS "")
foreach(set IN LISTS SURGE_KERNEL_SETS)
  set(target surge_kernels_${set})
  add_library(${target} OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/src/kernels/arch_kernels.cpp)
  # Hidden as every library part (package/library_parts.cmake): libsurge.so exports none of it.
  set_target_properties(${target} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_compile_definitions(${target} PRIVATE SURGE_SIMD=1 SURGE_KERNEL_SET=${set})
  # -fno-gnu-unique: static data of inline functions as weak symbols, which objcopy can make
  # local (it leaves GNU-unique ones global).
  target_compile_options(${target} PRIVATE ${SURGE_KERNEL_FLAGS_${set}} ${SURGE_KERNEL_TUNE}
                                           $<$<CXX_COMPILER_ID:GNU>:-fno-gnu-unique>)
  # surge_base_options, not surge_options: this object's instruction set is its own.
  target_link_libraries(${target} PRIVATE surge_base_options)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src
                                               ${PROJECT_SOURCE_DIR}/simd/include ${PROJECT_SOURCE_DIR}/parallel/include)
  target_include_directories(${target} SYSTEM PRIVATE ${SURGE_XSIMD_INCLUDES} ${SURGE_TBB_INCLUDES})
  # Only the entry point stays global; the COMDAT groups go too, or the linker would still
  # merge their (now local) functions with the library's copies by group name.
  set(isolated ${CMAKE_CURRENT_BINARY_DIR}/kernels_${set}.o)
  add_custom_command(
    OUTPUT ${isolated}
    COMMAND ${CMAKE_OBJCOPY} --remove-section=.group --keep-global-symbol=surge_kernel_table_${set}
            $<TARGET_OBJECTS:${target}> ${isolated}
    DEPENDS $<TARGET_OBJECTS:${target}> ${target}
    COMMENT "Isolating the ${set} kernels"
    VERBATIM)
  list(APPEND SURGE_KERNEL_OBJECTS ${isolated})
endforeach()
if(SURGE_KERNEL_OBJECTS)
  set_source_files_properties(${SURGE_KERNEL_OBJECTS} PROPERTIES EXTERNAL_OBJECT TRUE GENERATED TRUE)
  target_sources(surge_core PRIVATE ${SURGE_KERNEL_OBJECTS})
  surge_library_objects(${SURGE_KERNEL_OBJECTS})
endif()

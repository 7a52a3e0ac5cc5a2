# Header-only wide-type vocabulary over xsimd 8.1, plus its scalar twin.
add_library(surge_simd INTERFACE)
target_include_directories(surge_simd INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Debian's xsimd target names "xtl" as a link library (a packaging slip; xsimd needs no
# xtl): take only its include directories.
get_target_property(SURGE_XSIMD_INCLUDES xsimd INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(surge_simd SYSTEM INTERFACE ${SURGE_XSIMD_INCLUDES})
target_link_libraries(surge_simd INTERFACE surge_options)
# PUBLIC so a mismatch between library and user code is impossible.
target_compile_definitions(surge_simd INTERFACE SURGE_SIMD=$<BOOL:${SURGE_SIMD}>)

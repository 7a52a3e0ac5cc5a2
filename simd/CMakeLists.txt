# Header-only wide-type vocabulary over xsimd 8.1, plus its scalar twin.
add_library(surge_simd INTERFACE)
target_include_directories(surge_simd INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(surge_simd INTERFACE xsimd surge_options)
# PUBLIC so a mismatch between library and user code is impossible.
target_compile_definitions(surge_simd INTERFACE SURGE_SIMD=$<BOOL:${SURGE_SIMD}>)

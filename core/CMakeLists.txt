# Qhull (Debian libqhull-dev, reentrant libqhull_r): Delaunay triangulation for elastic triads.
find_package(Qhull REQUIRED)
file(GLOB SURGE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/step/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/kernels/kernel_tables.cpp)
add_library(surge_core STATIC ${SURGE_CORE_SOURCES})
target_include_directories(surge_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(surge_core PUBLIC surge_parallel surge_simd surge_options)
target_link_libraries(surge_core PRIVATE Qhull::qhull_r)
include(${CMAKE_CURRENT_SOURCE_DIR}/kernel_sets.cmake)

file(GLOB SURGE_PARALLEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(surge_parallel STATIC ${SURGE_PARALLEL_SOURCES})
target_include_directories(surge_parallel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(surge_parallel PUBLIC TBB::tbb surge_options)

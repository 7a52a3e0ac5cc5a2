find_package(GTest REQUIRED)
include(GoogleTest)

# One test program; every tests/*_test.cpp is part of it. Tests may include private
# headers (core/src, parallel/src) on purpose.
file(GLOB SURGE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(surge_tests ${SURGE_TEST_SOURCES})
target_link_libraries(surge_tests PRIVATE surge_parts surge_scenes surge_scene_file surge_render surge_bench_compare
                                          surge_cli_commands surge_validation
                                          GTest::gtest GTest::gtest_main)
target_include_directories(surge_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src ${PROJECT_SOURCE_DIR}/parallel/src)
# Data files (tools/data) come with surge_validation's SURGE_DATA_DIR.
target_compile_definitions(surge_tests PRIVATE SURGE_SCENE_DIR="${PROJECT_SOURCE_DIR}/tools/scenes"
                                               SURGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(surge_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(consumer)

# The instruction-set kernel objects export nothing but their tables.
get_property(SURGE_KERNEL_OBJECTS GLOBAL PROPERTY SURGE_LIBRARY_OBJECTS)
if(SURGE_KERNEL_OBJECTS)
  string(REPLACE ";" "|" SURGE_KERNEL_OBJECT_LIST "${SURGE_KERNEL_OBJECTS}")
  add_test(NAME DispatchIsolation.KernelObjectsDefineOnlyTheirTableGlobally
           COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DOBJECTS=${SURGE_KERNEL_OBJECT_LIST}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/dispatch_isolation.cmake)
endif()

find_package(GTest REQUIRED)
find_package(xtensor REQUIRED)  # dump_test.cpp reads .npy files back with it
include(GoogleTest)

# One test program; every tests/*_test.cpp is part of it. Tests may include private
# headers (core/src, parallel/src) on purpose.
file(GLOB SURGE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(surge_tests ${SURGE_TEST_SOURCES})
target_link_libraries(surge_tests PRIVATE surge_parts surge_scenes surge_scene_file surge_render surge_bench_compare
                                          surge_cli_commands surge_validation surge_dump xtensor
                                          GTest::gtest GTest::gtest_main)
target_include_directories(surge_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src ${PROJECT_SOURCE_DIR}/parallel/src)
# Data files (tools/data) come with surge_validation's SURGE_DATA_DIR.
target_compile_definitions(surge_tests PRIVATE SURGE_SCENE_DIR="${PROJECT_SOURCE_DIR}/tools/scenes"
                                               SURGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(surge_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(consumer)

# `surge run --dump` read back with numpy (python3-numpy), beside the C++ reader of dump_test.cpp.
# Debian's interpreter, the one python3-numpy is for (a pyenv or venv python3 may lack it).
find_program(SURGE_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME RunDump.NumpyAndVtkAgree
         COMMAND ${SURGE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_dump.py $<TARGET_FILE:surge_cli>
                 ${PROJECT_SOURCE_DIR}/tools/scenes/jellies.json ${CMAKE_CURRENT_BINARY_DIR}/run_dump)

# The instruction-set kernel objects export nothing but their tables.
get_property(SURGE_KERNEL_OBJECTS GLOBAL PROPERTY SURGE_LIBRARY_OBJECTS)
if(SURGE_KERNEL_OBJECTS)
  string(REPLACE ";" "|" SURGE_KERNEL_OBJECT_LIST "${SURGE_KERNEL_OBJECTS}")
  add_test(NAME DispatchIsolation.KernelObjectsDefineOnlyTheirTableGlobally
           COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DOBJECTS=${SURGE_KERNEL_OBJECT_LIST}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/dispatch_isolation.cmake)
endif()

# The stress catalogue (tools/scenes/stress/catalogue.json), one test per case, label
# "stress" (`ctest -L stress`): the quick cases always, every case with -DSURGE_STRESS_FULL=ON.
option(SURGE_STRESS_FULL "Register every stress case as a test, not only the quick ones" OFF)
file(READ ${PROJECT_SOURCE_DIR}/tools/scenes/stress/catalogue.json SURGE_STRESS_CATALOGUE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/scenes/stress/catalogue.json)
string(JSON SURGE_STRESS_COUNT LENGTH "${SURGE_STRESS_CATALOGUE}" cases)
math(EXPR SURGE_STRESS_LAST "${SURGE_STRESS_COUNT} - 1")
foreach(index RANGE ${SURGE_STRESS_LAST})
  string(JSON name GET "${SURGE_STRESS_CATALOGUE}" cases ${index} name)
  string(JSON quick GET "${SURGE_STRESS_CATALOGUE}" cases ${index} quick)
  if(quick OR SURGE_STRESS_FULL)
    add_test(NAME Stress.${name} COMMAND surge_cli stress --case ${name})
    set_tests_properties(Stress.${name} PROPERTIES LABELS stress)
  endif()
endforeach()

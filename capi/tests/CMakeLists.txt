find_package(GTest REQUIRED)
include(GoogleTest)

# The C programs run as tests: capi_scene (the C side of CApiScene) and the example.
surge_c_program(capi_scene capi_scene.c)
add_test(NAME capi_scene COMMAND capi_scene)
add_test(NAME capi_hello_surge COMMAND hello_surge)

# The C API called from C++ (error paths, coverage, scenes), linked against libsurge_c.so as
# a user would be, plus the C++ API for the reference runs.
file(GLOB SURGE_CAPI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(surge_capi_tests ${SURGE_CAPI_TEST_SOURCES})
target_link_libraries(surge_capi_tests PRIVATE surge_c surge_parts surge_scenes surge_scene_file
                                               GTest::gtest GTest::gtest_main)
target_compile_definitions(surge_capi_tests PRIVATE SURGE_CAPI_SCENE_PROGRAM="$<TARGET_FILE:capi_scene>"
                                                    SURGE_SCENE_DIR="${PROJECT_SOURCE_DIR}/tools/scenes")
add_dependencies(surge_capi_tests capi_scene)
gtest_discover_tests(surge_capi_tests DISCOVERY_TIMEOUT 60)

# libsurge_c.so exports exactly the functions surge.h declares.
add_test(NAME capi_exports
         COMMAND ${CMAKE_COMMAND} -DLIBRARY=$<TARGET_FILE:surge_c>
                 -DHEADER=${PROJECT_SOURCE_DIR}/capi/include/surge/surge.h -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.cmake)

# The Python example needs the shared library loaded into an uninstrumented interpreter,
# which a sanitizer build cannot do.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND AND SURGE_SANITIZE STREQUAL "")
  add_test(NAME capi_hello_surge_py COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/examples/hello_surge.py)
  set_tests_properties(capi_hello_surge_py PROPERTIES ENVIRONMENT SURGE_LIBRARY=$<TARGET_FILE:surge_c>)
endif()

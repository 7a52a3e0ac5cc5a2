# Package tests: install the build into a prefix under the build directory, then build
# consumer projects outside the tree against it (find_package(surge) and pkg-config) and
# compare what they print with consumer.cpp linked in the tree. Not in sanitizer builds:
# an instrumented libsurge needs instrumented users.
if(NOT SURGE_SANITIZE STREQUAL "")
  return()
endif()

add_executable(surge_consumer_reference consumer.cpp)
target_link_libraries(surge_consumer_reference PRIVATE surge_parts)
# The tests install the libraries, so building the tests builds them.
add_dependencies(surge_tests surge_consumer_reference)
if(TARGET surge_shared)
  add_dependencies(surge_tests surge_shared)
endif()
if(TARGET surge_static)
  add_dependencies(surge_tests surge_static)
endif()

include(GNUInstallDirs)
set(prefix ${CMAKE_BINARY_DIR}/package-test/prefix)
set(common -DPREFIX=${prefix} -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DBUILD_DIR=${CMAKE_BINARY_DIR}
           -DWORK_DIR=${CMAKE_BINARY_DIR}/package-test -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
           -DREFERENCE=$<TARGET_FILE:surge_consumer_reference> -DCXX=${CMAKE_CXX_COMPILER}
           -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} -DGENERATOR=${CMAKE_GENERATOR})
set(script ${CMAKE_CURRENT_SOURCE_DIR}/run.cmake)

add_test(NAME Package.Install COMMAND ${CMAKE_COMMAND} ${common} -DMODE=install -P ${script})
set_tests_properties(Package.Install PROPERTIES FIXTURES_SETUP surge_package)

add_test(NAME Package.FindPackage
         COMMAND ${CMAKE_COMMAND} ${common} -DSTATIC=$<AND:$<BOOL:${SURGE_BUILD_SHARED}>,$<BOOL:${SURGE_BUILD_STATIC}>>
                 -DMODE=find_package -P ${script})
set_tests_properties(Package.FindPackage PROPERTIES FIXTURES_REQUIRED surge_package)

find_program(SURGE_PKG_CONFIG pkg-config)

# A C program built against the installed C library prints what the in-tree one does.
if(TARGET surge_c AND TARGET hello_surge)
  add_dependencies(surge_tests surge_c hello_surge)
  add_test(NAME Package.CApi
           COMMAND ${CMAKE_COMMAND} ${common} -DCC=${CMAKE_C_COMPILER} -DC_REFERENCE=$<TARGET_FILE:hello_surge>
                   -DC_SOURCE=${PROJECT_SOURCE_DIR}/tools/examples/hello_surge.c -DPKG_CONFIG=${SURGE_PKG_CONFIG}
                   -DMODE=c_api -P ${script})
  set_tests_properties(Package.CApi PROPERTIES FIXTURES_REQUIRED surge_package)
endif()

if(SURGE_BUILD_SHARED)
  add_test(NAME Package.Exports COMMAND ${CMAKE_COMMAND} ${common} -DNM=${CMAKE_NM} -DMODE=exports -P ${script})
  set_tests_properties(Package.Exports PROPERTIES FIXTURES_REQUIRED surge_package)
endif()

if(SURGE_PKG_CONFIG AND SURGE_BUILD_SHARED)
  add_test(NAME Package.PkgConfig COMMAND ${CMAKE_COMMAND} ${common} -DPKG_CONFIG=${SURGE_PKG_CONFIG} -DMODE=pkg_config
                                          -P ${script})
  set_tests_properties(Package.PkgConfig PROPERTIES FIXTURES_REQUIRED surge_package)
endif()

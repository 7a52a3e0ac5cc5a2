# libsurge: the objects of the library parts (package/library_parts.cmake) as libsurge.so
# and libsurge.a, their install rules, the CMake package (find_package(surge) gives
# surge::surge) and the pkg-config file surge.pc. The version is the project() version.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(NOT SURGE_BUILD_SHARED AND NOT SURGE_BUILD_STATIC)
  message(FATAL_ERROR "SURGE_BUILD_SHARED and SURGE_BUILD_STATIC are both OFF: nothing to build")
endif()

get_property(SURGE_PARTS GLOBAL PROPERTY SURGE_LIBRARY_PARTS)
get_property(SURGE_INCLUDE_DIRS GLOBAL PROPERTY SURGE_PUBLIC_INCLUDE_DIRS)
set(SURGE_OBJECTS "")
foreach(part IN LISTS SURGE_PARTS)
  list(APPEND SURGE_OBJECTS $<TARGET_OBJECTS:${part}>)
endforeach()
get_property(SURGE_EXTRA_OBJECTS GLOBAL PROPERTY SURGE_LIBRARY_OBJECTS)
list(APPEND SURGE_OBJECTS ${SURGE_EXTRA_OBJECTS})

# What a user of libsurge links besides it: Box2D always (the public headers name its
# types); the static library also needs what libsurge.so links privately.
set(SURGE_PUBLIC_DEPENDENCIES box2d::box2d)
set(SURGE_STATIC_DEPENDENCIES TBB::tbb Qhull::qhull_r)
find_package(Qhull REQUIRED)  # Its imported targets are local to the directory (core/) that found it.

# 0.x: a minor version may change the ABI, so it is part of the soname.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(SURGE_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(SURGE_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()

# surge::surge is libsurge.so when it is built, else libsurge.a; the other one, when both
# are built, is surge::surge_static (or surge::surge_shared).
if(SURGE_BUILD_SHARED)
  set(SURGE_DEFAULT_KIND shared)
else()
  set(SURGE_DEFAULT_KIND static)
endif()

# Usage requirements shared by both libraries. The parts' own flags (-march, warnings) are
# not among them: they are not the user's business.
function(surge_library_interface target kind)
  set_target_properties(${target} PROPERTIES OUTPUT_NAME surge LINKER_LANGUAGE CXX)
  if(kind STREQUAL SURGE_DEFAULT_KIND)
    set_target_properties(${target} PROPERTIES EXPORT_NAME surge)
    add_library(surge::surge ALIAS ${target})
  else()
    set_target_properties(${target} PROPERTIES EXPORT_NAME surge_${kind})
    add_library(surge::surge_${kind} ALIAS ${target})
  endif()
  foreach(dir IN LISTS SURGE_INCLUDE_DIRS)
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${dir}>)
  endforeach()
  target_include_directories(${target} PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC ${SURGE_PUBLIC_DEPENDENCIES})
endfunction()

if(SURGE_BUILD_SHARED)
  add_library(surge_shared SHARED ${SURGE_OBJECTS})
  surge_library_interface(surge_shared shared)
  set_target_properties(surge_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${SURGE_SOVERSION})
  # The part archives bring their dependencies (TBB, Qhull ...) and link options; their
  # objects are already in, so nothing is taken from them twice.
  foreach(part IN LISTS SURGE_PARTS)
    target_link_libraries(surge_shared PRIVATE $<BUILD_INTERFACE:${part}>)
  endforeach()
  target_link_options(surge_shared PRIVATE ${SURGE_NO_UNDEFINED_LINK_OPTION})
  install(TARGETS surge_shared EXPORT surge-shared-targets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Runtime NAMELINK_COMPONENT Development)
  install(EXPORT surge-shared-targets NAMESPACE surge:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/surge
          COMPONENT Development)
endif()

if(SURGE_BUILD_STATIC)
  add_library(surge_static STATIC ${SURGE_OBJECTS})
  surge_library_interface(surge_static static)
  # Link-only for users of the archive.
  target_link_libraries(surge_static PRIVATE ${SURGE_STATIC_DEPENDENCIES})
  install(TARGETS surge_static EXPORT surge-static-targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          COMPONENT Development)
  install(EXPORT surge-static-targets NAMESPACE surge:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/surge
          COMPONENT Development)
endif()

foreach(dir IN LISTS SURGE_INCLUDE_DIRS)
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT Development FILES_MATCHING
          PATTERN "*.h")
endforeach()

# The CMake package. 0.x: a minor version may change the API, so only the same minor
# version is compatible.
configure_package_config_file(surgeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/surgeConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/surge)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/surgeConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/surgeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/surgeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/surge COMPONENT Development)

# A pkg-config file (<name>.pc from <template>, with @SURGE_PC_PREFIX@, @SURGE_PC_LIBDIR@,
# @SURGE_PC_INCLUDEDIR@ and @PROJECT_VERSION@), written at install time so that its prefix
# is the one installed to (`cmake --install build --prefix DIR` may differ from
# CMAKE_INSTALL_PREFIX). capi/ installs surge_c.pc with it too.
function(surge_install_pkg_config name template)
  foreach(dir LIBDIR INCLUDEDIR)
    if(IS_ABSOLUTE "${CMAKE_INSTALL_${dir}}")
      set(pc_${dir} "${CMAKE_INSTALL_${dir}}")
    else()
      set(pc_${dir} "\${prefix}/${CMAKE_INSTALL_${dir}}")
    endif()
  endforeach()
  install(CODE "
    set(SURGE_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
    set(SURGE_PC_LIBDIR [[${pc_LIBDIR}]])
    set(SURGE_PC_INCLUDEDIR [[${pc_INCLUDEDIR}]])
    set(PROJECT_VERSION ${PROJECT_VERSION})
    configure_file([[${template}]] [[${CMAKE_CURRENT_BINARY_DIR}/${name}.pc]] @ONLY)
    file(INSTALL [[${CMAKE_CURRENT_BINARY_DIR}/${name}.pc]] DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig\")
  " COMPONENT Development)
endfunction()
surge_install_pkg_config(surge ${CMAKE_CURRENT_SOURCE_DIR}/surge.pc.in)

if(SURGE_MARCH STREQUAL "native")
  install(CODE "message(WARNING \"This Surge is built with -march=native: the installed library runs only on \"
                                \"CPUs with this machine's instruction set. Configure with -DSURGE_PORTABLE=ON for \"
                                \"one that runs on any x86-64.\")")
endif()

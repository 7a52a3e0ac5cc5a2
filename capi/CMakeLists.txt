# The C API (include/surge/surge.h): a C world owns a particle system, a Box2D world and the
# bridge joining them, and can load scene files, so it sits above core/, box2d_bridge/ and
# tools/scene_file in the layering, beside tools/.
enable_language(C)

# The version macros come from project(VERSION ...): one source of truth.
configure_file(surge_version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/surge/surge_version.h @ONLY)

file(GLOB SURGE_CAPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The implementation as objects, so a shared and a static library can both be made of them.
add_library(surge_capi OBJECT ${SURGE_CAPI_SOURCES})
target_include_directories(surge_capi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(surge_capi PUBLIC surge_parts surge_scenes surge_scene_file surge_options)
target_compile_definitions(surge_capi PRIVATE SURGE_C_BUILDING)
set_target_properties(surge_capi PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# libsurge_c.so: exports the surge_* functions only (exports.map), for C programs and for
# languages that load a shared library (Python's ctypes, C#, Rust ...).
add_library(surge_c SHARED)
target_link_libraries(surge_c PRIVATE surge_capi)
target_include_directories(surge_c PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_options(surge_c PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map
                    ${SURGE_NO_UNDEFINED_LINK_OPTION})
set_target_properties(surge_c PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map
                                         VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

# Installed beside libsurge: the C library and its two headers (surge.h, surge_version.h).
include(GNUInstallDirs)
install(TARGETS surge_c LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Runtime NAMELINK_COMPONENT Development)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/include/surge/surge.h ${CMAKE_CURRENT_BINARY_DIR}/include/surge/surge_version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/surge COMPONENT Development)
surge_install_pkg_config(surge_c ${CMAKE_CURRENT_SOURCE_DIR}/surge_c.pc.in)

# C programs are held to C11 with every warning an error: the header must stay clean C.
function(surge_c_program target)
  add_executable(${target} ${ARGN})
  set_target_properties(${target} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -pedantic -Werror)
  target_link_libraries(${target} PRIVATE surge_c surge_options m)
  # clang's sanitizer runtime for a C link lacks the C++ part that libsurge_c (C++ inside)
  # needs; the C++ driver links the whole runtime.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND NOT SURGE_SANITIZE STREQUAL "")
    set_target_properties(${target} PROPERTIES LINKER_LANGUAGE CXX)
  endif()
endfunction()

# The C example (a tank, a pour of water, a dropped box), held to C99.
surge_c_program(hello_surge ${PROJECT_SOURCE_DIR}/tools/examples/hello_surge.c)
set_target_properties(hello_surge PROPERTIES C_STANDARD 99)

if(PROJECT_IS_TOP_LEVEL)
  add_subdirectory(tests)
endif()

# libsurge (package/CMakeLists.txt) is made of the objects of its parts: static libraries
# registered here. A folder that adds to the library (the C API, say) builds its sources as
# a STATIC library and calls
#   surge_library_part(<target> [INCLUDE_DIRS <dir>...])
# before the top-level CMakeLists.txt adds package/. libsurge.so and libsurge.a then hold
# its objects, libsurge.so links its dependencies, and the headers under each INCLUDE_DIRS
# folder are public: users compile against them and `cmake --install` installs them. A part
# whose dependencies are new to libsurge also adds them where package/CMakeLists.txt lists
# the static library's dependencies (and to surgeConfig.cmake.in and surge.pc.in).
#
# Parts are compiled with hidden visibility: only declarations marked SURGE_API
# (surge/export.h) are exported from libsurge.so. The project's own tools and tests link
# the parts themselves (surge_parts), so they still see everything.
function(surge_library_part part)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "INCLUDE_DIRS")
  set_target_properties(${part} PROPERTIES C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden
                                           VISIBILITY_INLINES_HIDDEN ON)
  set_property(GLOBAL APPEND PROPERTY SURGE_LIBRARY_PARTS ${part})
  set_property(GLOBAL APPEND PROPERTY SURGE_PUBLIC_INCLUDE_DIRS ${arg_INCLUDE_DIRS})
endfunction()

# Object files made by a custom command (not compiled by a target) that belong to libsurge;
# the part that makes them also lists them among its sources.
function(surge_library_objects)
  set_property(GLOBAL APPEND PROPERTY SURGE_LIBRARY_OBJECTS ${ARGN})
endfunction()

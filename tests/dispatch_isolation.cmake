# cmake -DNM=<nm> -DOBJECTS=<a.o|b.o|...> -P dispatch_isolation.cmake
# Each instruction set's kernel object (core/kernel_sets.cmake) must define exactly one
# global symbol, its table's entry point surge_kernel_table_<set>. Any other global or weak
# definition (an inline function of xsimd, the standard library or Surge compiled for AVX2,
# say) could be chosen by the linker for the whole library, which must run without the set.
string(REPLACE "|" ";" objects "${OBJECTS}")
if(NOT objects)
  message(FATAL_ERROR "no kernel objects given")
endif()
foreach(object IN LISTS objects)
  get_filename_component(name ${object} NAME_WE)  # kernels_<set>
  string(REGEX REPLACE "^kernels_" "" set ${name})
  execute_process(COMMAND ${NM} --defined-only ${object} OUTPUT_VARIABLE symbols RESULT_VARIABLE failed)
  if(failed)
    message(FATAL_ERROR "${NM} failed on ${object}")
  endif()
  string(REPLACE "\n" ";" lines "${symbols}")
  set(entry_found FALSE)
  set(local_count 0)
  foreach(line IN LISTS lines)
    if(NOT line MATCHES "^[0-9a-f]* ([A-Za-z]) (.+)$")
      continue()
    endif()
    set(type ${CMAKE_MATCH_1})
    set(symbol ${CMAKE_MATCH_2})
    if(type MATCHES "^[a-tvx-z]$")
      math(EXPR local_count "${local_count} + 1")
    elseif(type STREQUAL "T" AND symbol STREQUAL "surge_kernel_table_${set}")
      set(entry_found TRUE)
    else()
      message(FATAL_ERROR "${object}: '${symbol}' is defined with binding '${type}'; only "
                          "surge_kernel_table_${set} may be global")
    endif()
  endforeach()
  if(NOT entry_found)
    message(FATAL_ERROR "${object}: no global surge_kernel_table_${set}")
  endif()
  # The kernels themselves are in the object, as local functions.
  if(local_count LESS 10)
    message(FATAL_ERROR "${object}: only ${local_count} local symbols; the kernels are not in it")
  endif()
  message(STATUS "${object}: one global entry point, ${local_count} local symbols")
endforeach()

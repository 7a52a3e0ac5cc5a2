find_package(benchmark REQUIRED)

# One benchmark program per bench/*_bench.cpp.
file(GLOB SURGE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${SURGE_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE surge_parts surge_scenes surge_scene_file benchmark::benchmark
                                        benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE SURGE_SCENE_DIR="${PROJECT_SOURCE_DIR}/tools/scenes")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/core/src ${PROJECT_SOURCE_DIR}/parallel/src)
endforeach()

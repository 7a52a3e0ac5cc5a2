# Scenes shared by tests, benchmarks and the command-line tools.
add_library(surge_scenes STATIC scenes/water_box.cpp scenes/bodies_scene.cpp scenes/state_hash.cpp)
target_include_directories(surge_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
target_link_libraries(surge_scenes PUBLIC surge::surge)

# Comparison of benchmark result files (`surge bench --compare`), shared with the tests.
find_package(nlohmann_json 3 REQUIRED)
add_library(surge_bench_compare STATIC bench_compare/bench_compare.cpp)
target_include_directories(surge_bench_compare PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bench_compare)
target_link_libraries(surge_bench_compare PUBLIC nlohmann_json::nlohmann_json surge_options)

# Pictures of particle systems (PNG via libpng), shared by the tools and tests.
find_package(PNG REQUIRED)
add_library(surge_render STATIC
  render/annotations.cpp
  render/image.cpp
  render/particle_picture.cpp
  render/pixel_font.cpp
  render/png_writer.cpp)
target_include_directories(surge_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/render)
# PNG::PNG is public so users (tests) can read the pictures back with libpng.
target_link_libraries(surge_render PUBLIC surge::surge PNG::PNG)

# The `surge` command-line program. The target is surge_cli because `surge` is the
# library's interface target; the executable is still called surge.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(surge_cli
  cli/main.cpp
  cli/demo_command.cpp
  cli/progress.cpp
  cli/step_stats.cpp
  cli/water_box_metrics.cpp)
set_target_properties(surge_cli PROPERTIES OUTPUT_NAME surge)
target_link_libraries(surge_cli PRIVATE surge::surge surge_scenes surge_render CLI11::CLI11 nlohmann_json::nlohmann_json)

# A compiling hello world (the README's library example).
add_executable(hello_world examples/hello_world.cpp)
target_link_libraries(hello_world PRIVATE surge::surge)

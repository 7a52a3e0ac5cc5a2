# Scenes shared by tests, benchmarks and the command-line tools.
add_library(surge_scenes STATIC scenes/water_box.cpp scenes/state_hash.cpp)
target_include_directories(surge_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
target_link_libraries(surge_scenes PUBLIC surge_parts)

# JSON scene files ("surge-scene-1", docs/scene-format.md): parse, check and build a scene.
find_package(nlohmann_json 3 REQUIRED)
find_package(muparser REQUIRED)
add_library(surge_scene_file STATIC
  scene_file/emitter.cpp
  scene_file/expressions.cpp
  scene_file/motion.cpp
  scene_file/scene_file.cpp
  scene_file/shapes.cpp)
target_include_directories(surge_scene_file PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/scene_file)
target_link_libraries(surge_scene_file PUBLIC surge_parts PRIVATE nlohmann_json::nlohmann_json muparser::muparser)

# Validation measures shared by `surge sweep` and the tests: the dam-break front against
# Martin & Moyce (tools/data) and the compression of water at rest.
add_library(surge_validation STATIC validation/rest_compression.cpp validation/surge_front.cpp validation/buoyancy.cpp)
target_include_directories(surge_validation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/validation)
target_link_libraries(surge_validation PUBLIC surge_parts surge_options)
target_compile_definitions(surge_validation PUBLIC SURGE_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# Comparison of benchmark result files (`surge bench --compare`), shared with the tests.
find_package(nlohmann_json 3 REQUIRED)
add_library(surge_bench_compare STATIC bench_compare/bench_compare.cpp)
target_include_directories(surge_bench_compare PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bench_compare)
target_link_libraries(surge_bench_compare PUBLIC nlohmann_json::nlohmann_json surge_options)

# Pictures of particle systems (PNG via libpng), shared by the tools and tests.
find_package(PNG REQUIRED)
add_library(surge_render STATIC
  render/annotations.cpp
  render/color_ramp.cpp
  render/frame_strip.cpp
  render/image.cpp
  render/particle_picture.cpp
  render/pixel_font.cpp
  render/png_writer.cpp
  render/snapshot.cpp
  render/strip_view.cpp)
target_include_directories(surge_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/render)
# PNG::PNG is public so users (tests) can read the pictures back with libpng.
target_link_libraries(surge_render PUBLIC surge_parts PNG::PNG)

# Particle frames as NumPy arrays (through Debian's xtensor) and legacy VTK PolyData.
find_package(xtensor REQUIRED)
add_library(surge_dump STATIC dump/npy_frame.cpp dump/vtk_frame.cpp)
target_include_directories(surge_dump PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/dump)
target_link_libraries(surge_dump PUBLIC surge_parts PRIVATE xtensor)

# The `surge` command-line program. The target is surge_cli, not surge, so that no target
# shares the library's name (libsurge, surge::surge); the executable is still called surge.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# The commands as a library, so the tests can run them; the executable is main.cpp.
add_library(surge_cli_commands STATIC
  cli/assignments.cpp
  cli/bench_command.cpp
  cli/bench_table.cpp
  cli/body_outlines.cpp
  cli/demo_command.cpp
  cli/progress.cpp
  cli/resolve_command.cpp
  cli/run_command.cpp
  cli/scene_metrics.cpp
  cli/stress_api_actions.cpp
  cli/stress_command.cpp
  cli/sweep_command.cpp
  cli/step_stats.cpp
  cli/water_box_metrics.cpp)
target_include_directories(surge_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(surge_cli_commands PUBLIC surge_parts surge_scenes surge_scene_file surge_render surge_dump
                      surge_bench_compare surge_validation CLI11::CLI11 nlohmann_json::nlohmann_json)
# Where `surge bench` finds the bundled scenes by name.
# (LiquidFun's figures come from surge_validation's SURGE_DATA_DIR.)
target_compile_definitions(surge_cli_commands PRIVATE SURGE_SCENE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenes")
add_executable(surge_cli cli/main.cpp)
set_target_properties(surge_cli PROPERTIES OUTPUT_NAME surge)
target_link_libraries(surge_cli PRIVATE surge_cli_commands)

# A compiling hello world (the README's library example), linked like a user's program:
# against surge::surge (libsurge.so), which exports only the public API. surge_options gives
# it the project's warnings (and a sanitizer build's flags, which its users need too).
add_executable(hello_world examples/hello_world.cpp)
target_link_libraries(hello_world PRIVATE surge::surge surge_options)

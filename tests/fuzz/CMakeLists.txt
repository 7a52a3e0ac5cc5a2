# libFuzzer targets (clang only): configure a separate build with
#   CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DSURGE_FUZZ=ON -DSURGE_SANITIZE=address
#   cmake --build build-fuzz --target scene_file_fuzz expressions_fuzz api_sequence_fuzz
#   build-fuzz/tests/fuzz/scene_file_fuzz -max_total_time=60 -rss_limit_mb=2048 tests/fuzz/corpus/scene_file
# Every library object is compiled with -fsanitize=fuzzer-no-link (coverage for the fuzzer).
find_package(nlohmann_json 3 REQUIRED)
foreach(target scene_file_fuzz expressions_fuzz api_sequence_fuzz)
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/${target}.cpp)
  target_link_libraries(${target} PRIVATE surge_scene_file surge_parts nlohmann_json::nlohmann_json)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_include_directories(expressions_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/tools/scene_file)

# libFuzzer targets (clang only): tools/scripts/fuzz.sh [SECONDS] configures build-fuzz
# (clang 14, -DSURGE_FUZZ=ON -DSURGE_SANITIZE=address), builds them and runs each.
# Every library object is compiled with -fsanitize=fuzzer-no-link (coverage for the fuzzer).
find_package(nlohmann_json 3 REQUIRED)
foreach(target scene_file_fuzz expressions_fuzz api_sequence_fuzz)
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/${target}.cpp)
  target_link_libraries(${target} PRIVATE surge_scene_file surge_parts nlohmann_json::nlohmann_json)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  # The committed corpus (seeds and every past finding) replayed once: a regression test.
  string(REGEX REPLACE "_fuzz$" "" corpus ${target})
  add_test(NAME FuzzCorpus.${corpus} COMMAND ${target} -runs=0 -rss_limit_mb=2048
           ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
endforeach()
target_include_directories(expressions_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/tools/scene_file)

# Scenes shared by tests, benchmarks and the command-line tools.
add_library(surge_scenes STATIC scenes/water_box.cpp)
target_include_directories(surge_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
target_link_libraries(surge_scenes PUBLIC surge::surge)

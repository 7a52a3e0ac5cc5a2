# A project outside the Surge tree using the installed package, as the README shows.
cmake_minimum_required(VERSION 3.16)
project(surge_consumer LANGUAGES CXX)

find_package(surge 0.4 CONFIG REQUIRED)
# The test checks the package came from the prefix it installed to.
message(STATUS "surge_DIR: ${surge_DIR}")

add_executable(consumer ../consumer.cpp)
target_link_libraries(consumer PRIVATE surge::surge)

if(TARGET surge::surge_static)
  add_executable(consumer_static ../consumer.cpp)
  target_link_libraries(consumer_static PRIVATE surge::surge_static)
endif()

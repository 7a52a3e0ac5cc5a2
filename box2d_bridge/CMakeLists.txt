# Joins surge_core and Box2D 2.4.1: the particle-body coupling (a surge::BodyCoupling) and
# the geometry it needs (Box2D 2.4 has no shape distance query of its own).
file(GLOB SURGE_BOX2D_BRIDGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(surge_box2d_bridge STATIC ${SURGE_BOX2D_BRIDGE_SOURCES})
target_include_directories(surge_box2d_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# PUBLIC: the public headers name Box2D types.
target_link_libraries(surge_box2d_bridge PUBLIC box2d::box2d surge_core surge_parallel surge_options)

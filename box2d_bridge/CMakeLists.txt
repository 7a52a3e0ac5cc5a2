# Surge's geometry over Box2D 2.4.1 shapes (Box2D 2.4 has no shape distance query of its own).
# Self-contained: it depends on Box2D only, not on surge_core.
file(GLOB SURGE_BOX2D_BRIDGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(surge_box2d_bridge STATIC ${SURGE_BOX2D_BRIDGE_SOURCES})
target_include_directories(surge_box2d_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# PUBLIC: the public headers name Box2D types.
target_link_libraries(surge_box2d_bridge PUBLIC box2d::box2d surge_options)

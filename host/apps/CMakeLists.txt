# host/apps: the application nodes d6-leader and d6-follower (on d6_nodes,
# d6_runtime, d6_netem, d6_teleop) and what they share (d6_node_app).
# (apps/ is added before nodes/ and runtime/: the targets resolve at generate time.)
add_library(d6_node_app STATIC common/node_app.cpp common/dds_leg.cpp)
target_include_directories(d6_node_app PUBLIC ${CMAKE_SOURCE_DIR}/host)
target_link_libraries(d6_node_app PUBLIC d6_nodes d6_runtime d6_netem d6_teleop)
foreach(_app d6-leader d6-follower)
  add_executable(${_app} ${_app}/main.cpp)
  target_link_libraries(${_app} PRIVATE d6_node_app)
endforeach()
# d6-camera and d6-view: one folder each.
d6_add_subdirectories()

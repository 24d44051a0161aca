# d6_nodes: the leader and follower nodes (pure step functions around the
# controllers). Include "nodes/leader.hpp", "nodes/follower.hpp".
if(NOT TARGET d6_control)
  return()
endif()
add_library(d6_nodes STATIC inputs.cpp leader.cpp follower.cpp)
target_include_directories(d6_nodes PUBLIC ${CMAKE_SOURCE_DIR}/host)
target_link_libraries(d6_nodes PUBLIC d6_control d6_geometry)

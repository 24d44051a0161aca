# Unit tests of the leader and follower nodes (host/nodes).
if(NOT TARGET d6_nodes)
  return()
endif()
d6_add_test(NAME test_nodes SOURCES test_nodes.cpp LIBS d6_nodes LABELS nodes TIMEOUT 120)

# The node processes (d6-leader, d6-follower) on a private LCM URL each, fed
# synthetic messages; and their command lines.
foreach(_side leader follower)
  d6_add_test(NAME test_${_side}_process SOURCES test_${_side}_process.cpp LIBS d6_runtime
    ARGS $<TARGET_FILE:d6-${_side}> LABELS integration TIMEOUT 60)
  add_dependencies(test_${_side}_process d6-${_side})
endforeach()
d6_add_script_test(NAME test_node_apps_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/node_apps_cli.sh $<TARGET_FILE:d6-leader> $<TARGET_FILE:d6-follower>
  TIMEOUT 60 LABELS integration)

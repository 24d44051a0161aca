# The runtime processes as processes, against their real peers where cheap
# (delta6-virtual), or against the messages directly (a UDP peer that speaks the
# sim arm link in place of the world).
d6_add_test(NAME test_delta6d SOURCES test_delta6d.cpp LIBS d6_can_host d6_runtime LABELS integration TIMEOUT 90)
add_dependencies(test_delta6d delta6d delta6-virtual)
d6_add_script_test(NAME test_delta6d_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/delta6d_cli.sh $<TARGET_FILE:delta6d>
  TIMEOUT 60 LABELS integration)
d6_add_test(NAME test_armd SOURCES test_armd.cpp LIBS d6_runtime LABELS integration TIMEOUT 90)
add_dependencies(test_armd armd)
d6_add_script_test(NAME test_armd_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/armd_cli.sh $<TARGET_FILE:armd>
  TIMEOUT 60 LABELS integration)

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

# Tests of the host runtime's processes in their own folders (launch/, world/, log/).
d6_add_subdirectories()

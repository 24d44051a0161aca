# delta6-virtual → UDP CAN bus → sensor client, against the double model.
add_executable(test-virtual-sensor test_virtual_sensor.cpp)
target_link_libraries(test-virtual-sensor PRIVATE d6_can_host d6cfg delta6 m)
set_target_properties(test-virtual-sensor PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
add_dependencies(test-virtual-sensor delta6-virtual)
d6_add_script_test(NAME test_virtual_sensor COMMAND $<TARGET_FILE:test-virtual-sensor> TIMEOUT 60
  LABELS integration)
# The command line: --help exits 0, bad usage 2, a port that does not open 1.
d6_add_script_test(NAME test_delta6_virtual_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli.sh $<TARGET_FILE:delta6-virtual>
  TIMEOUT 30 LABELS integration)
d6_add_script_test(NAME test_delta6_cfg_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cfg_cli.sh $<TARGET_FILE:delta6-cfg>
  TIMEOUT 30 LABELS integration)
# The README's two-terminal recipe with d6cat, and d6cat's user-facing fixes.
d6_add_script_test(NAME test_d6cat_recipe
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/d6cat_recipe.sh $<TARGET_FILE:delta6-virtual> $<TARGET_FILE:d6cat>
  TIMEOUT 90 LABELS integration)

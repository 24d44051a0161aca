# d6-launch with small shell processes, and the shipped launch files.
d6_add_script_test(NAME test_launch COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_launch.sh ${D6_BIN_DIR}/d6-launch
                   ${CMAKE_SOURCE_DIR} TIMEOUT 120)
d6_add_script_test(NAME test_bilateral_launch COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_bilateral_launch.sh ${D6_BIN_DIR}
                   ${CMAKE_SOURCE_DIR} TIMEOUT 180)
# Whole-stack faults: one process of a bilateral run killed (and restarted).
set(_build normal)
if(D6_SANITIZE)
  set(_build sanitize)
endif()
foreach(_case kill_delta6d kill_world)
  d6_add_script_test(NAME test_bilateral_${_case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_bilateral_faults.sh
                     ${D6_BIN_DIR} ${CMAKE_SOURCE_DIR} ${_case} ${_build} TIMEOUT 180)
endforeach()
# One full-stack run at a time and alone (tests/integration/dds and lite6 have the others).
set_tests_properties(test_bilateral_launch test_bilateral_kill_delta6d test_bilateral_kill_world
                     PROPERTIES RESOURCE_LOCK d6_full_stack RUN_SERIAL TRUE)

# vec_XYZ / T(X) / pose composition checked against scipy.spatial.transform.
add_executable(se3_peer_tool se3_peer_tool.c)
target_link_libraries(se3_peer_tool PRIVATE se3)
set_target_properties(se3_peer_tool PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
d6_add_script_test(NAME peer_se3_scipy
  COMMAND ${D6_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_scipy.py $<TARGET_FILE:se3_peer_tool>
  LABELS peer TIMEOUT 120)

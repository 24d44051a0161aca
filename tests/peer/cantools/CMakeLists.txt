# Peer check against cantools 45.1.0 (pinned in scripts/requirements-test.txt):
# frames packed by our codec decode with cantools from proto/delta6.dbc to the
# same physical values, and frames cantools encodes decode with our codec.
add_executable(can_peer_hex can_peer_hex.c)
target_link_libraries(can_peer_hex PRIVATE d6_can_codec d6_can_phys)
set_target_properties(can_peer_hex PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
d6_add_script_test(NAME peer_cantools_dbc
  COMMAND ${D6_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_dbc.py
          --helper $<TARGET_FILE:can_peer_hex> --dbc ${CMAKE_SOURCE_DIR}/proto/delta6.dbc
  TIMEOUT 120)

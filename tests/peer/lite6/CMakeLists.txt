# Peer test against the official xarm-python-sdk 1.18.4 (scripts/requirements-test.txt):
# the SDK drives build/bin/lite6-emu, then the native client runs the same calls and
# its request frames equal the SDK's. Fixed ports (502 needs root): one at a time.
add_executable(lite6_native_seq lite6_native_seq.cpp)
target_link_libraries(lite6_native_seq PRIVATE d6_lite6)
set_target_properties(lite6_native_seq PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
d6_add_script_test(NAME peer_lite6_sdk
  COMMAND ${D6_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_sdk.py
          --emu $<TARGET_FILE:lite6-emu> --native $<TARGET_FILE:lite6_native_seq>
  TIMEOUT 120)
set_tests_properties(peer_lite6_sdk PROPERTIES RESOURCE_LOCK lite6_fixed_ports)

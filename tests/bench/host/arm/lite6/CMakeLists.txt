# Lite6 command round trip (run by scripts/bench.d/60-lite6 with the emulator's path).
add_executable(lite6-rtt lite6_rtt.cpp)
target_link_libraries(lite6-rtt PRIVATE d6_lite6)
set_target_properties(lite6-rtt PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")

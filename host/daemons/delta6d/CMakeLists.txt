# delta6d: one Delta6 sensor's CAN port on the host LCM bus.
add_executable(delta6d main.cpp)
target_link_libraries(delta6d PRIVATE d6_can_host d6_runtime)

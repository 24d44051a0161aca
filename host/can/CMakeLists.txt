# Host CAN: port abstraction (SocketCAN, UDP multicast bus on loopback), the
# sensor client, and the d6cat tool.
add_library(d6_can_host STATIC port.cpp udp_bus.cpp socketcan.cpp sensor_client.cpp)
target_include_directories(d6_can_host PUBLIC ${CMAKE_SOURCE_DIR}/host)
target_link_libraries(d6_can_host PUBLIC d6_can_codec d6_can_phys)

find_package(CLI11 CONFIG REQUIRED)  # Debian libcli11-dev (scripts/setup)
add_executable(d6cat d6cat.cpp)
target_link_libraries(d6cat PRIVATE d6_can_host CLI11::CLI11)

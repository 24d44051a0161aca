# The Delta6 CAN codec (integer only, used by firmware and host) and its
# physical-units layer (double, host side only).
add_library(d6_can_codec STATIC d6_can.c)
target_include_directories(d6_can_codec PUBLIC ${CMAKE_SOURCE_DIR}/common)

add_library(d6_can_phys STATIC d6_can_phys.c)
target_include_directories(d6_can_phys PUBLIC ${CMAKE_SOURCE_DIR}/common)
target_link_libraries(d6_can_phys PUBLIC d6_can_codec m)

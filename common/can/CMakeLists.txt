# The Delta6 CAN codec (integer only, used by firmware and host) and its
# physical-units layer (double, host side only). The codec's message tables
# are generated from proto/delta6.dbc at build time (dbc.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/dbc.cmake)

# The generated header for every target that includes can/d6_can.h (an
# interface target: its dependents wait for the generator).
add_library(d6_can_dbc INTERFACE)
target_include_directories(d6_can_dbc INTERFACE ${CMAKE_SOURCE_DIR}/common ${D6_CAN_GENERATED_DIR})
add_dependencies(d6_can_dbc d6_can_dbc_gen)

add_library(d6_can_codec STATIC d6_can.c ${D6_CAN_DBC_H})
target_include_directories(d6_can_codec PUBLIC ${CMAKE_SOURCE_DIR}/common)
target_link_libraries(d6_can_codec PUBLIC d6_can_dbc)

add_library(d6_can_phys STATIC d6_can_phys.c)
target_include_directories(d6_can_phys PUBLIC ${CMAKE_SOURCE_DIR}/common)
target_link_libraries(d6_can_phys PUBLIC d6_can_codec m)

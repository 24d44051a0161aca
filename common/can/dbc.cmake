# Generates d6_can_dbc.h (the codec's message tables) from proto/delta6.dbc
# with gen_dbc.py into this build tree at build time; included by the host
# build (common/can/CMakeLists.txt) and by the firmware's cross build
# (firmware/cmake/image.cmake). Sets D6_CAN_DBC_H (the generated header) and
# D6_CAN_GENERATED_DIR (the folder to add to include paths: the header is
# included as "can/d6_can_dbc.h"), and defines the target d6_can_dbc_gen.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(D6_CAN_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated CACHE INTERNAL "generated headers (can/d6_can_dbc.h)")
set(D6_CAN_DBC_H ${D6_CAN_GENERATED_DIR}/can/d6_can_dbc.h CACHE INTERNAL "generated CAN message tables")
get_filename_component(_d6_dbc ${CMAKE_CURRENT_LIST_DIR}/../../proto/delta6.dbc ABSOLUTE)
add_custom_command(OUTPUT ${D6_CAN_DBC_H}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${D6_CAN_GENERATED_DIR}/can
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/gen_dbc.py ${_d6_dbc} ${D6_CAN_DBC_H}
  DEPENDS ${CMAKE_CURRENT_LIST_DIR}/gen_dbc.py ${_d6_dbc}
  COMMENT "Generating d6_can_dbc.h from proto/delta6.dbc"
  VERBATIM)
add_custom_target(d6_can_dbc_gen DEPENDS ${D6_CAN_DBC_H})

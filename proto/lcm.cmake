# LCM message types (proto/lcm/*.lcm) -> C++ headers generated at build time
# with lcm-gen --cpp into the build tree; never committed. lcm_harden.cmake
# then adds the lower bound lcm-gen's string decoder lacks. Targets link
# d6_lcm_types (include path + liblcm) and include "d6lcm/<type>.hpp".
find_program(LCM_GEN lcm-gen REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)

file(GLOB D6_LCM_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/lcm/*.lcm")
set(_lcm_out "${CMAKE_CURRENT_BINARY_DIR}/lcm-gen")
set(_lcm_headers "")
foreach(_f IN LISTS D6_LCM_FILES)
  get_filename_component(_n "${_f}" NAME_WE)
  list(APPEND _lcm_headers "${_lcm_out}/d6lcm/${_n}.hpp")
endforeach()
add_custom_command(
  OUTPUT ${_lcm_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory "${_lcm_out}"
  COMMAND ${LCM_GEN} --cpp --cpp-hpath "${_lcm_out}" ${D6_LCM_FILES}
  COMMAND ${CMAKE_COMMAND} -DDIR=${_lcm_out} -P ${CMAKE_CURRENT_SOURCE_DIR}/lcm_harden.cmake
  DEPENDS ${D6_LCM_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/lcm_harden.cmake
  COMMENT "lcm-gen: proto/lcm/*.lcm -> C++ headers"
  VERBATIM)
add_custom_target(d6_lcm_gen DEPENDS ${_lcm_headers})
add_library(d6_lcm_types INTERFACE)
add_dependencies(d6_lcm_types d6_lcm_gen)
target_include_directories(d6_lcm_types SYSTEM INTERFACE "${_lcm_out}")
target_link_libraries(d6_lcm_types INTERFACE PkgConfig::LCM)

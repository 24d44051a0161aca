# DDS types (proto/dds/*.idl) -> C types + topic descriptors generated at
# build time with Cyclone's idlc (idlc_generate), never committed. Targets link
# d6_dds_types (the compiled descriptors + CycloneDDS::ddsc) and include
# "<file>.h", e.g. "teleop_types.h" (module d6dds: d6dds_TeleopSetpoint, ...).
find_package(CycloneDDS REQUIRED)
file(GLOB D6_DDS_IDL CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/dds/*.idl")
idlc_generate(TARGET d6_dds_idl FILES ${D6_DDS_IDL} DEFAULT_EXTENSIBILITY final)
# idlc_generate writes <name>.c/.h into this folder's binary dir; compile
# them once into a static library (its INTERFACE target would compile them in
# every consumer, under every consumer's warning flags).
set(_dds_c "")
foreach(_f IN LISTS D6_DDS_IDL)
  get_filename_component(_n "${_f}" NAME_WE)
  list(APPEND _dds_c "${CMAKE_CURRENT_BINARY_DIR}/${_n}.c")
endforeach()
add_library(d6_dds_types STATIC ${_dds_c})
add_dependencies(d6_dds_types d6_dds_idl_generate)
target_include_directories(d6_dds_types SYSTEM PUBLIC "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(d6_dds_types PUBLIC CycloneDDS::ddsc)

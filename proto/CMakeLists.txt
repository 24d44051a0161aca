# Interface definitions. Code generated from them (lcm-gen, idlc) is produced
# here at build time and never committed. Each family has its own file.
foreach(_f dbc lcm dds)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${_f}.cmake")
    include("${CMAKE_CURRENT_SOURCE_DIR}/${_f}.cmake")
  endif()
endforeach()

# Test and benchmark trees. Each folder under tests/unit, tests/integration,
# tests/peer, tests/fil and tests/bench owns a CMakeLists.txt. CONFIGURE_DEPENDS
# makes an existing build tree notice a newly added folder.
add_subdirectory(bench)
foreach(_kind unit integration peer fil)
  file(GLOB _children CONFIGURE_DEPENDS RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}"
       "${CMAKE_CURRENT_SOURCE_DIR}/${_kind}/*/CMakeLists.txt")
  list(SORT _children)
  foreach(_c IN LISTS _children)
    get_filename_component(_d "${_c}" DIRECTORY)
    add_subdirectory("${_d}")
  endforeach()
endforeach()

# Test and benchmark trees. Each folder under tests/unit, tests/integration,
# tests/peer, tests/fil and tests/bench owns a CMakeLists.txt.
add_subdirectory(bench)
foreach(_kind unit integration peer fil)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${_kind}")
    file(GLOB _children RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/${_kind}/*/CMakeLists.txt")
    list(SORT _children)
    foreach(_c IN LISTS _children)
      get_filename_component(_d "${_c}" DIRECTORY)
      add_subdirectory("${_d}")
    endforeach()
  endif()
endforeach()

# Benchmarks: a small timing helper and one folder per component's benchmark.
add_library(d6_bench_util STATIC util/d6_bench.c)
target_include_directories(d6_bench_util PUBLIC util)
file(GLOB _children CONFIGURE_DEPENDS RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt")
list(SORT _children)
foreach(_c IN LISTS _children)
  get_filename_component(_d "${_c}" DIRECTORY)
  add_subdirectory("${_d}")
endforeach()

# Test and benchmark trees. Each folder under tests/unit, tests/integration,
# tests/peer, tests/fil, tests/fuzz and tests/bench owns a CMakeLists.txt. tests/kernel is
# the guest harness (Debian's kernel under QEMU) and its tests.
# Header-only helpers every test, benchmark and generator may include (util/).
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/util)
add_subdirectory(bench)
foreach(_kind unit integration peer fil fuzz)
  d6_add_subdirectories(${_kind})
endforeach()
add_subdirectory(kernel)

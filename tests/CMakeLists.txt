# Test and benchmark trees. tests/unit and tests/bench mirror the source
# folders (tests/unit/host/arm/fr3 tests host/arm/fr3); tests/integration,
# tests/peer, tests/fil and tests/fuzz have one folder per thing exercised.
# Each test folder owns a CMakeLists.txt, found by d6_add_subdirectories
# (scripts/cmake/D6.cmake) through folders without one. tests/kernel is the
# guest harness (Debian's kernel under QEMU) and its tests.
# Header-only helpers every test, benchmark and generator may include (util/).
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/util)
add_subdirectory(bench)
foreach(_kind unit integration peer fil fuzz)
  d6_add_subdirectories(${_kind})
endforeach()
add_subdirectory(kernel)

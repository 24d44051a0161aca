# The architecture's arrows (README.md, "Folders and what may depend on what"),
# read from a scratch configure of the host build and of the firmware's cross
# build (CMake file API: include directories, sources, link lines).
find_program(D6_ARM_GCC arm-none-eabi-gcc)
set(_toolchain "-")
if(D6_ARM_GCC)
  set(_toolchain ${CMAKE_SOURCE_DIR}/firmware/cmake/arm-none-eabi.cmake)
endif()
d6_add_script_test(NAME test_layering
  COMMAND ${D6_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/scratch ${_toolchain}
  TIMEOUT 180 LABELS layering)
# Every test's name follows one scheme, and tests/unit, tests/bench mirror
# the source folders (tests/README.md).
d6_add_script_test(NAME test_test_names
  COMMAND ${D6_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_test_names.py ${CMAKE_CTEST_COMMAND} ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR}
  TIMEOUT 60 LABELS layering)

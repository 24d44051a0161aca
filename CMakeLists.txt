# Host, simulation and test build of the Delta6 teleoperation stack.
# Driven by the top-level Makefile (build trees under build/); the firmware
# image has its own cross build (firmware/, build/firmware/).
cmake_minimum_required(VERSION 3.20)
project(delta6_teleop VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(D6_WERROR "Treat warnings as errors" OFF)
option(D6_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(D6_FUZZ "Fuzz build: libFuzzer + ASan + UBSan with clang (make fuzz)" OFF)
set(D6_BIN_DIR "${CMAKE_BINARY_DIR}/bin" CACHE PATH "Where host executables go")
set(D6_PYTHON "${CMAKE_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH "Python with the pinned test peers")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${D6_BIN_DIR}")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/scripts/cmake")
include(D6)

enable_testing()

add_subdirectory(common)
add_subdirectory(proto)
add_subdirectory(host)
if(EXISTS "${CMAKE_SOURCE_DIR}/firmware/CMakeLists.txt")
  add_subdirectory(firmware)   # host side of firmware/: the POSIX port (delta6-virtual)
endif()
add_subdirectory(sim)
add_subdirectory(tests)

# firmware/: the Delta6 sensor application (app/), its STM32G431 board
# support (bsp/stm32g431/) and its POSIX port (posix/).
#
# Two builds use this file:
# - host (included by the root CMakeLists.txt): the portable application as a
#   library (d6_app) and the POSIX port build/bin/delta6-virtual;
# - cross (CMAKE_CROSSCOMPILING, top-level project, toolchain file
#   firmware/cmake/arm-none-eabi.cmake; `make firmware`): the image
#   build/firmware/delta6-fw.{elf,bin,hex,map} and the QEMU harnesses that
#   count instructions per update (fil-update-m4.elf, fil-update-m0p.elf).
cmake_minimum_required(VERSION 3.20)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  # Top level: the toolchain file sets CMAKE_CROSSCOMPILING during project().
  project(delta6_firmware VERSION 0.1.0 LANGUAGES C)
  if(NOT CMAKE_CROSSCOMPILING)
    message(FATAL_ERROR "firmware/ as a top-level project is the cross build: use `make firmware` (toolchain firmware/cmake/arm-none-eabi.cmake); the host build is the root CMakeLists.txt")
  endif()
  set(CMAKE_C_STANDARD 99)
  set(CMAKE_C_STANDARD_REQUIRED ON)
  set(CMAKE_C_EXTENSIONS OFF)
  option(D6_WERROR "Treat warnings as errors" OFF)
  list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/../scripts/cmake")
  include(D6)
  include(cmake/image.cmake)
  return()
endif()

# ---- host build -------------------------------------------------------------
add_library(d6_app STATIC app/app.c)
target_include_directories(d6_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/app)
target_link_libraries(d6_app PUBLIC d6_erck d6cfg d6fix d6_can_codec)

# Bit timing of the FDCAN driver is portable: unit-tested on the host.
add_library(d6_fdcan_timing STATIC bsp/stm32g431/fdcan_timing.c)
target_include_directories(d6_fdcan_timing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bsp/stm32g431)

add_subdirectory(posix)

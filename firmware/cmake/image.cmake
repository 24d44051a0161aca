# Cross build of the sensor image and the instruction-count harnesses.
# Included by firmware/CMakeLists.txt when CMAKE_CROSSCOMPILING.
set(D6_COMMON "${CMAKE_CURRENT_SOURCE_DIR}/../common")
# The optimisation level is part of the figures (-O2, below), not of the build type.
set(CMAKE_C_FLAGS_RELEASE "-DNDEBUG")
set(D6_BSP "${CMAKE_CURRENT_SOURCE_DIR}/bsp/stm32g431")

# Portable sources shared with the host: encoder frames, config record,
# fixed-point pipeline (integer only), CAN codec. Host-only helpers of d6fix
# (d6fix_params.c: conversions from the double model) are not part of the image.
include(${D6_COMMON}/d6fix/tables.cmake)
include(${D6_COMMON}/can/dbc.cmake)
set(D6FIX_SOURCES ${D6_COMMON}/d6fix/d6fix.c ${D6FIX_TABLES_C})
set(D6_PORTABLE_SOURCES
  ${D6_COMMON}/erck/d6_erck.c
  ${D6_COMMON}/d6cfg/d6cfg.c
  ${D6FIX_SOURCES}
  ${D6_COMMON}/can/d6_can.c ${D6_CAN_DBC_H}
  ${CMAKE_CURRENT_SOURCE_DIR}/app/app.c)
set(D6_FW_INCLUDES ${D6_COMMON} ${D6_COMMON}/d6fix ${D6_CAN_GENERATED_DIR} ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/app)

set(D6_FW_COMMON_FLAGS -mthumb -O2 -ffunction-sections -fdata-sections -fno-common -g)
set(D6_FW_M4 -mcpu=cortex-m4 -mfloat-abi=hard -mfpu=fpv4-sp-d16)
set(D6_FW_M0P -mcpu=cortex-m0plus -mfloat-abi=soft)
set(D6_FW_LINK -nostartfiles --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections
  -Wl,--print-memory-usage)

# ---- the image ---------------------------------------------------------------
add_executable(delta6-fw
  ${D6_PORTABLE_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/app/app_run.c
  ${D6_BSP}/startup.c ${D6_BSP}/clock.c ${D6_BSP}/spi.c ${D6_BSP}/fdcan.c
  ${D6_BSP}/fdcan_timing.c ${D6_BSP}/flash.c ${D6_BSP}/system.c ${D6_BSP}/board_stm32g431.c)
set_target_properties(delta6-fw PROPERTIES SUFFIX ".elf"
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
target_include_directories(delta6-fw PRIVATE ${D6_FW_INCLUDES} ${D6_BSP})
target_compile_options(delta6-fw PRIVATE ${D6_FW_COMMON_FLAGS} ${D6_FW_M4})
target_link_options(delta6-fw PRIVATE ${D6_FW_M4} -mthumb ${D6_FW_LINK}
  -T${D6_BSP}/stm32g431.ld -Wl,-Map=${CMAKE_BINARY_DIR}/delta6-fw.map)
add_custom_command(TARGET delta6-fw POST_BUILD
  COMMAND ${CMAKE_OBJCOPY} -O binary delta6-fw.elf delta6-fw.bin
  COMMAND ${CMAKE_OBJCOPY} -O ihex delta6-fw.elf delta6-fw.hex
  COMMAND ${CMAKE_SIZE} -A -d delta6-fw.elf
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cmake/fw-size.sh delta6-fw.elf
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
  BYPRODUCTS ${CMAKE_BINARY_DIR}/delta6-fw.bin ${CMAKE_BINARY_DIR}/delta6-fw.hex
  VERBATIM)

# ---- instruction-count harnesses (QEMU, semihosting) --------------------------
# One full update (six frames decoded, FK, wrench, frames packed) between two
# marker functions; tests/fil/fw-update runs them under the TCG plugin.
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/fil/fil_update.c")
  foreach(_cpu m4 m0p)
    if(_cpu STREQUAL "m4")
      set(_flags ${D6_FW_M4})
      set(_ld ${CMAKE_CURRENT_SOURCE_DIR}/fil/mps2-an386.ld)
    else()
      set(_flags ${D6_FW_M0P})
      set(_ld ${CMAKE_CURRENT_SOURCE_DIR}/fil/microbit.ld)
    endif()
    add_executable(fil-update-${_cpu} ${D6_PORTABLE_SOURCES}
      ${CMAKE_CURRENT_SOURCE_DIR}/fil/fil_update.c ${CMAKE_CURRENT_SOURCE_DIR}/fil/fil_startup.c)
    set_target_properties(fil-update-${_cpu} PROPERTIES SUFFIX ".elf"
      RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
    target_include_directories(fil-update-${_cpu} PRIVATE ${D6_FW_INCLUDES})
    target_compile_options(fil-update-${_cpu} PRIVATE ${D6_FW_COMMON_FLAGS} ${_flags})
    target_link_options(fil-update-${_cpu} PRIVATE ${_flags} -mthumb ${D6_FW_LINK} -T${_ld}
      -Wl,-Map=${CMAKE_BINARY_DIR}/fil-update-${_cpu}.map)
  endforeach()
endif()

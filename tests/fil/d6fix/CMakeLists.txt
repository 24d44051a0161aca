# Firmware in the loop for d6fix: the same harness (d6fix_fil.c) built for the
# host and cross-compiled for Cortex-M4 (QEMU mps2-an386) and Cortex-M0+
# (QEMU microbit); run_fil.sh requires byte-identical outputs.
# Artefacts go to ${CMAKE_BINARY_DIR}/fil/ (also used by scripts/bench.d/50-d6fix).
set(D6_FIL_DIR ${CMAKE_BINARY_DIR}/fil)
file(MAKE_DIRECTORY ${D6_FIL_DIR})

add_executable(d6fix-fil-host d6fix_fil.c host_io.c)
target_include_directories(d6fix-fil-host PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(d6fix-fil-host PRIVATE d6fix)
set_target_properties(d6fix-fil-host PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${D6_FIL_DIR})

add_executable(d6fix-fil-gen d6fix_fil_gen.c)
target_include_directories(d6fix-fil-gen PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(d6fix-fil-gen PRIVATE d6fix_host)
set_target_properties(d6fix-fil-gen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${D6_FIL_DIR})

find_program(D6_ARM_GCC arm-none-eabi-gcc)
set(_elf_m4 "")
set(_elf_m0p "")
if(D6_ARM_GCC)
  set(_d6fix_src ${D6FIX_SOURCES})
  set(_fil_src ${CMAKE_CURRENT_SOURCE_DIR}/d6fix_fil.c ${CMAKE_CURRENT_SOURCE_DIR}/semihost.c
      ${CMAKE_CURRENT_SOURCE_DIR}/startup.c)
  set(_cflags -O2 -g -std=c99 -Wall -Wextra -Werror -Wdouble-promotion -ffunction-sections -fdata-sections
      -I${CMAKE_SOURCE_DIR}/common -I${CMAKE_SOURCE_DIR}/common/d6fix -I${D6_CAN_GENERATED_DIR}
      -I${CMAKE_CURRENT_SOURCE_DIR})
  set(_ldflags -nostartfiles --specs=nano.specs -Wl,--gc-sections)
  set(_elf_m4 ${D6_FIL_DIR}/d6fix-fil-m4.elf)
  set(_elf_m0p ${D6_FIL_DIR}/d6fix-fil-m0p.elf)
  add_custom_command(OUTPUT ${_elf_m4}
    COMMAND ${D6_ARM_GCC} ${_cflags} -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
            ${_ldflags} -T ${CMAKE_CURRENT_SOURCE_DIR}/mps2-an386.ld ${_d6fix_src} ${_fil_src} -lgcc -o ${_elf_m4}
    DEPENDS d6fix_tables_gen d6_can_dbc_gen ${D6_CAN_DBC_H} ${_d6fix_src} ${_fil_src} ${CMAKE_CURRENT_SOURCE_DIR}/mps2-an386.ld
            ${CMAKE_SOURCE_DIR}/common/d6fix/d6fix.h ${CMAKE_SOURCE_DIR}/common/d6fix/d6fix_tables.h
            ${CMAKE_CURRENT_SOURCE_DIR}/fil_io.h ${CMAKE_CURRENT_SOURCE_DIR}/fil_format.h
    COMMENT "Cross-compiling d6fix FIL image for Cortex-M4 (mps2-an386)" VERBATIM)
  add_custom_command(OUTPUT ${_elf_m0p}
    COMMAND ${D6_ARM_GCC} ${_cflags} -mcpu=cortex-m0plus -mthumb
            ${_ldflags} -T ${CMAKE_CURRENT_SOURCE_DIR}/microbit.ld ${_d6fix_src} ${_fil_src} -lgcc -o ${_elf_m0p}
    DEPENDS d6fix_tables_gen d6_can_dbc_gen ${D6_CAN_DBC_H} ${_d6fix_src} ${_fil_src} ${CMAKE_CURRENT_SOURCE_DIR}/microbit.ld
            ${CMAKE_SOURCE_DIR}/common/d6fix/d6fix.h ${CMAKE_SOURCE_DIR}/common/d6fix/d6fix_tables.h
            ${CMAKE_CURRENT_SOURCE_DIR}/fil_io.h ${CMAKE_CURRENT_SOURCE_DIR}/fil_format.h
    COMMENT "Cross-compiling d6fix FIL image for Cortex-M0+ (microbit)" VERBATIM)
  add_custom_target(d6fix-fil-elfs ALL DEPENDS ${_elf_m4} ${_elf_m0p})
endif()

d6_add_script_test(NAME fil_d6fix
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fil.sh $<TARGET_FILE:d6fix-fil-gen>
          $<TARGET_FILE:d6fix-fil-host> "${_elf_m4}" "${_elf_m0p}" ${CMAKE_CURRENT_BINARY_DIR}/run
  LABELS fil d6fix TIMEOUT 120)

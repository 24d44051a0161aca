# Firmware in the loop: the sensor application's update on QEMU (Cortex-M4
# mps2-an386, Cortex-M0+ microbit) gives byte-identical CAN frames to the
# host build of the same harness. The cross build (firmware/ as its own
# project, arm-none-eabi) is made in ${CMAKE_BINARY_DIR}/firmware-cross by the
# `firmware-cross` target; the bench hook scripts/bench.d/50-firmware reads its
# image and harnesses for the fw_* figures.
add_executable(fil-update-host ${CMAKE_SOURCE_DIR}/firmware/fil/fil_update.c)
target_compile_definitions(fil-update-host PRIVATE FIL_HOST)
target_link_libraries(fil-update-host PRIVATE d6_app)
set_target_properties(fil-update-host PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")

find_program(D6_ARM_GCC arm-none-eabi-gcc)
set(D6_FW_CROSS_DIR "${CMAKE_BINARY_DIR}/firmware-cross")
if(D6_ARM_GCC)
  add_custom_target(firmware-cross ALL
    COMMAND sh -c "[ -f '${D6_FW_CROSS_DIR}/build.ninja' ] || '${CMAKE_COMMAND}' -S '${CMAKE_SOURCE_DIR}/firmware' -B '${D6_FW_CROSS_DIR}' -G Ninja -DCMAKE_TOOLCHAIN_FILE='${CMAKE_SOURCE_DIR}/firmware/cmake/arm-none-eabi.cmake' -DCMAKE_BUILD_TYPE=Release -DD6_WERROR=${D6_WERROR} >/dev/null"
    COMMAND ${CMAKE_COMMAND} --build ${D6_FW_CROSS_DIR}
    COMMENT "Cross-building the firmware image and FIL harnesses (arm-none-eabi)"
    USES_TERMINAL VERBATIM)
endif()
d6_add_script_test(NAME fil_fw_update
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${D6_FW_CROSS_DIR} $<TARGET_FILE:fil-update-host>
  TIMEOUT 60 LABELS fil)

# Unit tests of the fixed-point pipeline d6fix (tests against the double
# model use d6fix_host, the host-only bridge).
d6_add_test(NAME test_d6fix_math SOURCES test_d6fix_math.c LIBS d6fix_host m LABELS d6fix)
d6_add_test(NAME test_d6fix_pipeline SOURCES test_d6fix_pipeline.c errbudget.c LIBS d6fix_host m
  LABELS d6fix)
target_include_directories(test_d6fix_pipeline PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Source and object code: the firmware cross build (target firmware-cross,
# tests/fil/fw-update) is in ${CMAKE_BINARY_DIR}/firmware-cross when
# arm-none-eabi-gcc is installed; without it the object half is skipped.
find_program(D6_ARM_GCC arm-none-eabi-gcc)
find_program(D6_ARM_OBJDUMP arm-none-eabi-objdump)
find_program(D6_ARM_NM arm-none-eabi-nm)
set(_nofloat_tools "" "")
if(D6_ARM_GCC AND D6_ARM_OBJDUMP AND D6_ARM_NM)
  set(_nofloat_tools ${D6_ARM_OBJDUMP} ${D6_ARM_NM})
endif()
d6_add_script_test(NAME test_d6fix_nofloat
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_d6fix_nofloat.sh ${CMAKE_SOURCE_DIR}/common/d6fix ${D6FIX_TABLES_C}
          ${CMAKE_BINARY_DIR}/firmware-cross ${_nofloat_tools}
  LABELS d6fix)
# The wire scales cover the joint range: no in-range sample is clamped (both variants).
d6_add_test(NAME test_d6fix_wire_range SOURCES test_d6fix_wire_range.c LIBS d6fix_host d6_can_phys m
  LABELS d6fix)

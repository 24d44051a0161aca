# QEMU TCG plugin counting guest instructions between two addresses (see
# insn_count.c and tests/fil/README.md). Loaded into an uninstrumented
# qemu-system-arm, so it is built without the sanitizer flags of the ASan tree.
get_directory_property(_opts COMPILE_OPTIONS)
list(FILTER _opts EXCLUDE REGEX "sanitize|omit-frame-pointer")
set_directory_properties(PROPERTIES COMPILE_OPTIONS "${_opts}")
get_directory_property(_lopts LINK_OPTIONS)
list(FILTER _lopts EXCLUDE REGEX "sanitize")
set_directory_properties(PROPERTIES LINK_OPTIONS "${_lopts}")

add_library(d6_insn_count MODULE insn_count.c)
set_target_properties(d6_insn_count PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fil
  C_VISIBILITY_PRESET hidden)

d6_add_script_test(NAME fil_insn_plugin
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_insn_plugin.sh $<TARGET_FILE:d6_insn_count>
          $<TARGET_FILE:d6fix-fil-gen> ${CMAKE_BINARY_DIR}/fil/d6fix-fil-m4.elf
          ${CMAKE_BINARY_DIR}/fil/d6fix-fil-m0p.elf ${CMAKE_CURRENT_BINARY_DIR}/run
  LABELS fil TIMEOUT 120)

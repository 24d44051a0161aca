# Generates d6fix_tables.c (the pipeline's constant tables) from gen_tables.py
# into this build tree at build time; included by the host build
# (common/d6fix/CMakeLists.txt) and by the firmware's cross build
# (firmware/cmake/image.cmake). Sets D6FIX_TABLES_C to the generated file and
# defines the target d6fix_tables_gen.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(D6FIX_TABLES_C ${CMAKE_BINARY_DIR}/generated/d6fix/d6fix_tables.c CACHE INTERNAL "generated d6fix tables")
add_custom_command(OUTPUT ${D6FIX_TABLES_C}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/generated/d6fix
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/gen_tables.py ${D6FIX_TABLES_C}
  DEPENDS ${CMAKE_CURRENT_LIST_DIR}/gen_tables.py
  COMMENT "Generating d6fix_tables.c"
  VERBATIM)
add_custom_target(d6fix_tables_gen DEPENDS ${D6FIX_TABLES_C})

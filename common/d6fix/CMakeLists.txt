# d6fix: the fixed-point sensor pipeline (integer only; also cross-compiled for
# the firmware and the firmware-in-the-loop tests from the same sources).
include(${CMAKE_CURRENT_SOURCE_DIR}/tables.cmake)
set(D6FIX_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/d6fix.c ${D6FIX_TABLES_C}
    CACHE INTERNAL "d6fix sources for cross builds")
add_library(d6fix STATIC d6fix.c ${D6FIX_TABLES_C})
target_include_directories(d6fix PUBLIC ${CMAKE_SOURCE_DIR}/common)
target_include_directories(d6fix PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(d6fix PUBLIC d6_can_dbc)  # d6fix.h uses the wire scales of can/d6_can.h
# No floating point may creep into the library: -Wdouble-promotion and
# -Wfloat-equal catch literals and arithmetic, the FIL build uses soft-float
# free targets, and tests/unit/common/d6fix checks the object for float symbols.
target_compile_options(d6fix PRIVATE -Wconversion -Wno-sign-conversion -Wdouble-promotion -Wfloat-equal)

# Host-only bridge to the double model (uses double; never in firmware).
add_library(d6fix_host STATIC d6fix_params.c)
target_include_directories(d6fix_host PUBLIC ${CMAKE_SOURCE_DIR}/common)
target_link_libraries(d6fix_host PUBLIC d6fix delta6 m)

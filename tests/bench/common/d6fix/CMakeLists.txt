# d6fix figures: host time per pipeline update (bench-d6fix, run by `make
# bench`) and the error maxima against the double model (d6fix-errbudget, run
# by scripts/bench.d/50-d6fix together with the QEMU instruction counts).
d6_add_bench(NAME bench-d6fix SOURCES bench_d6fix.c LIBS d6fix)
set(_unit ${CMAKE_SOURCE_DIR}/tests/unit/common/d6fix)  # errbudget.{c,h}, shared with test_d6fix_pipeline
add_executable(d6fix-errbudget d6fix_errbudget_main.c ${_unit}/errbudget.c)
target_include_directories(d6fix-errbudget PRIVATE ${_unit})
target_link_libraries(d6fix-errbudget PRIVATE d6fix_host m)
set_target_properties(d6fix-errbudget PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")

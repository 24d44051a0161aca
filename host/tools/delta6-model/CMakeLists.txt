# delta6-model: the Delta6 model (common/delta6) as a line-oriented filter.
# Its line reader/parser is a library of its own (fuzzed in tests/fuzz/model_line).
add_library(d6cli_line STATIC line.c)
target_include_directories(d6cli_line PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(d6cli_line PUBLIC m)
add_executable(delta6-model main.c)
target_link_libraries(delta6-model PRIVATE delta6 d6fix_host d6cli_line)

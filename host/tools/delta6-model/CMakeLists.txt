# delta6-model: the Delta6 model (common/delta6) as a line-oriented filter.
add_executable(delta6-model main.c)
target_link_libraries(delta6-model PRIVATE delta6 d6fix_host)

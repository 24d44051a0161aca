# d6sim world as a process against its peers' messages, and its command line.
d6_add_test(NAME test_world SOURCES test_world.cpp LIBS d6_runtime TIMEOUT 300)
add_dependencies(test_world d6sim)
d6_add_script_test(NAME test_world_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_world_cli.sh ${D6_BIN_DIR}/d6sim)

# d6-log on LCM logs written by the test (liblcm's eventlog write API).
d6_add_test(NAME test_d6log SOURCES test_d6log.cpp LIBS d6_log d6_runtime TIMEOUT 120)
add_dependencies(test_d6log d6-log)

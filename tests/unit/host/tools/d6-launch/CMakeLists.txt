# d6-launch's launch-file parser and variable substitution.
d6_add_test(NAME test_launch_file SOURCES test_launch_file.cpp LIBS d6_launch)

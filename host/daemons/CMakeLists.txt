# Each daemon of host/daemons/ has its own CMakeLists.txt.
d6_add_subdirectories()

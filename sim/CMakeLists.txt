# Each module of sim/ has its own CMakeLists.txt.
d6_add_subdirectories()

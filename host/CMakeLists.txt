# Each module of host/ (control/, can/, ...) has its own CMakeLists.txt.
d6_add_subdirectories()

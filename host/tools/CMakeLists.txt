# Command-line tools; each tool has its own folder and CMakeLists.txt.
d6_add_subdirectories()

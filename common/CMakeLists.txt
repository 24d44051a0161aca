# Each module of common/ (se3/, delta6/, ...) has its own CMakeLists.txt.
d6_add_subdirectories()

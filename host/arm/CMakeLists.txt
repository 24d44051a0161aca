# host/arm: arm drivers. Each driver folder (lite6/, ...) has its own CMakeLists.txt.
d6_add_subdirectories()

# d6_arm: the arm driver interface, the command guard (pure), and the sim
# driver (UDP client of d6sim world's arm link). d6_arm_registry: the drivers
# of this build (sim, lite6, fr3: fr3_driver.cpp on d6_fr3), which armd links.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(d6_arm STATIC guard.cpp sim_driver.cpp)
target_include_directories(d6_arm PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(d6_arm PUBLIC d6_runtime d6_lcm_types se3 Eigen3::Eigen)
# Each driver folder (lite6/, fr3/) has its own CMakeLists.txt.
d6_add_subdirectories()

add_library(d6_arm_registry STATIC registry.cpp fr3_driver.cpp)
target_link_libraries(d6_arm_registry PUBLIC d6_arm d6_lite6_driver d6_fr3)

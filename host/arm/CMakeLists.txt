# d6_arm: the arm driver interface and registry, the command guard (pure), and
# the sim driver (UDP client of d6sim world's arm link) and the fr3 driver (d6_fr3).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(d6_arm STATIC guard.cpp sim_driver.cpp fr3_driver.cpp registry.cpp)
target_include_directories(d6_arm PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(d6_arm PUBLIC d6_runtime d6_lcm_types se3 d6_fr3 Eigen3::Eigen)
add_subdirectory(fr3)

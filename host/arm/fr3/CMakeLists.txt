# d6_fr3: the Franka FR3 FCI v10 client (codec, TCP/UDP client, the 1 kHz
# Cartesian pose loop) and the 250 Hz -> 1 kHz jerk-limited interpolator.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(d6_fr3 STATIC fci.cpp interp.cpp client.cpp hand.cpp)
target_include_directories(d6_fr3 PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/../..")
target_link_libraries(d6_fr3 PUBLIC Eigen3::Eigen)

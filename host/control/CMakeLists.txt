# d6_control: the leader admittance / follower impedance controllers, notch,
# PID, teleop coupling and watchdog (C++17 + Eigen). Include "control/xxx.hpp".
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
if(NOT TARGET se3 OR NOT TARGET delta6)
  message(WARNING "d6_control needs the se3 and delta6 libraries (common/); not built")
  return()
endif()
add_library(d6_control STATIC
  types.cpp
  notch.cpp
  admittance.cpp
  inverse_force_map.cpp
  leader.cpp
  pid.cpp
  follower.cpp
  coupling.cpp)
target_include_directories(d6_control PUBLIC ${CMAKE_SOURCE_DIR}/host)
target_link_libraries(d6_control PUBLIC d6_geometry se3 delta6 Eigen3::Eigen m)

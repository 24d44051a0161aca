# d6_geometry: header-only Eigen pose helpers on common/se3 (include "geometry/pose.hpp").
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
if(NOT TARGET se3)
  message(WARNING "d6_geometry needs the se3 library (common/); not built")
  return()
endif()
add_library(d6_geometry INTERFACE)
target_include_directories(d6_geometry INTERFACE ${CMAKE_SOURCE_DIR}/host)
target_link_libraries(d6_geometry INTERFACE se3 Eigen3::Eigen m)

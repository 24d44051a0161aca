# sim/world: the ODE world (arm servo models, Delta6 compliance, contact, sensing).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(sim_world STATIC arm_model.cpp compliance.cpp world.cpp hand.cpp gripper.cpp)
target_include_directories(sim_world PUBLIC ${CMAKE_SOURCE_DIR}/sim)
target_link_libraries(sim_world PUBLIC d6_geometry d6_control delta6 d6fix_host se3 PkgConfig::ODE Eigen3::Eigen m)

# sim/d6sim: the experiment runner (library d6sim_core + executable d6sim,
# whose `world` subcommand runs one side as a real-time process).
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAMLCPP REQUIRED IMPORTED_TARGET yaml-cpp)
add_library(d6sim_core STATIC config.cpp analysis.cpp output.cpp session.cpp experiments.cpp)
target_include_directories(d6sim_core PUBLIC ${CMAKE_SOURCE_DIR}/sim)
target_link_libraries(d6sim_core PUBLIC sim_world d6_control d6_netem PkgConfig::YAMLCPP)
target_compile_definitions(d6sim_core PUBLIC D6SIM_DEFAULT_PARAMS="${CMAKE_SOURCE_DIR}/sim/config/params.yaml")
add_executable(d6sim main.cpp world_cmd.cpp)
target_link_libraries(d6sim PRIVATE d6sim_core d6_runtime)

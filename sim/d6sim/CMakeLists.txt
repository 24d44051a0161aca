# sim/d6sim: the experiment runner (library d6sim_core + executable d6sim,
# whose `world` subcommand runs one side as a real-time process).
# The parameter layer (config.cpp) is a library of its own, d6sim_config,
# which the fuzz target tests/fuzz/sim_params also links.
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAMLCPP REQUIRED IMPORTED_TARGET yaml-cpp)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
add_library(d6sim_config STATIC config.cpp)
target_include_directories(d6sim_config PUBLIC ${CMAKE_SOURCE_DIR}/sim)
target_link_libraries(d6sim_config PUBLIC PkgConfig::YAMLCPP Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_definitions(d6sim_config PUBLIC D6SIM_DEFAULT_PARAMS="${CMAKE_SOURCE_DIR}/sim/config/params.yaml")
add_library(d6sim_core STATIC analysis.cpp output.cpp session.cpp experiments.cpp experiment_common.cpp
            exp_leader_bode.cpp exp_follower_bode.cpp exp_collision.cpp exp_bilateral.cpp exp_calibrate_leader.cpp)
target_include_directories(d6sim_core PUBLIC ${CMAKE_SOURCE_DIR}/sim)
target_link_libraries(d6sim_core PUBLIC d6sim_config sim_world d6_nodes d6_control d6_netem)

add_executable(d6sim main.cpp world_cmd.cpp)
target_link_libraries(d6sim PRIVATE d6sim_core d6_runtime CLI11::CLI11)

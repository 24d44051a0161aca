# sim/d6sim: the experiment runner (library d6sim_core + executable d6sim).
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAMLCPP REQUIRED IMPORTED_TARGET yaml-cpp)
add_library(d6sim_core STATIC config.cpp analysis.cpp output.cpp)
target_include_directories(d6sim_core PUBLIC ${CMAKE_SOURCE_DIR}/sim)
target_link_libraries(d6sim_core PUBLIC sim_world PkgConfig::YAMLCPP)
target_compile_definitions(d6sim_core PUBLIC D6SIM_DEFAULT_PARAMS="${CMAKE_SOURCE_DIR}/sim/config/params.yaml")

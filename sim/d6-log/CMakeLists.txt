# d6-log: reads an LCM log (channels, csv, bilateral metrics). The CSV
# columns of every d6lcm type are generated at build time from proto/lcm/*.lcm.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_package(nlohmann_json REQUIRED)
file(GLOB _d6log_lcm CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/proto/lcm/*.lcm")
set(_d6log_gen "${CMAKE_CURRENT_BINARY_DIR}/gen/d6lcm_csv.hpp")
add_custom_command(
  OUTPUT ${_d6log_gen}
  COMMAND ${CMAKE_COMMAND} -E make_directory "${CMAKE_CURRENT_BINARY_DIR}/gen"
  COMMAND ${Python3_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/gen_csv.py" ${_d6log_gen} ${_d6log_lcm}
  DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/gen_csv.py" ${_d6log_lcm}
  COMMENT "d6-log: CSV columns of the d6lcm types"
  VERBATIM)
add_library(d6_log STATIC log_reader.cpp bilateral_metrics.cpp ${_d6log_gen})
target_include_directories(d6_log PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} "${CMAKE_CURRENT_BINARY_DIR}/gen")
target_link_libraries(d6_log PUBLIC d6_lcm_types d6_runtime d6sim_core nlohmann_json::nlohmann_json)
add_executable(d6-log main.cpp)
target_link_libraries(d6-log PRIVATE d6_log d6_runtime)

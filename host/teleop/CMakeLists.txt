# d6_teleop: one side's DDS endpoint of the teleop leg through d6-server
# (participant from the role's Cyclone XML, stream and session QoS,
# validation at the boundary), shared with the server (topics, validation,
# conversions). d6-teleop-peer: a stand-alone side for tests and benchmarks.
add_library(d6_teleop STATIC topics.cpp validate.cpp convert.cpp participant.cpp endpoint.cpp)
target_include_directories(d6_teleop PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(d6_teleop PUBLIC d6_dds_types d6_lcm_types d6_runtime)
find_package(nlohmann_json REQUIRED)
add_executable(d6-teleop-peer peer/main.cpp)
target_link_libraries(d6-teleop-peer PRIVATE d6_teleop nlohmann_json::nlohmann_json)

# d6_runtime: what the host processes share: the LCM bus with typed, counted
# subscriptions, the YAML config, options/logging/signals/real-time set-up,
# the periodic loop with jitter statistics, health messages.
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_library(d6_runtime STATIC bus.cpp config.cpp process.cpp loop.cpp report.cpp)
target_include_directories(d6_runtime PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(d6_runtime PUBLIC d6_lcm_types yaml-cpp spdlog::spdlog CLI11::CLI11 nlohmann_json::nlohmann_json)

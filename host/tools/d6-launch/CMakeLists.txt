# d6-launch: runs a launch file's processes, keeps their logs, stops them all.
find_package(yaml-cpp REQUIRED)
add_library(d6_launch STATIC launch.cpp)
target_include_directories(d6_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(d6_launch PUBLIC yaml-cpp)
add_executable(d6-launch main.cpp)
target_link_libraries(d6-launch PRIVATE d6_launch d6_runtime)

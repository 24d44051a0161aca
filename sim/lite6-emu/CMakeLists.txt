# lite6-emu: an emulated UFactory Lite6 controller (test peer of host/arm/lite6).
add_library(lite6_emu STATIC emulator.cpp)
target_include_directories(lite6_emu PUBLIC ${CMAKE_SOURCE_DIR}/sim)
target_link_libraries(lite6_emu PUBLIC sim_world d6_lite6 d6_arm)
add_executable(lite6-emu main.cpp)
target_link_libraries(lite6-emu PRIVATE lite6_emu d6sim_core d6_runtime)

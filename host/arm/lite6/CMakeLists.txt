# d6_lite6: native client of the UFactory Lite6 controller protocol (codec + client).
add_library(d6_lite6 STATIC protocol.cpp client.cpp frames.cpp)
target_include_directories(d6_lite6 PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_compile_features(d6_lite6 PUBLIC cxx_std_17)
target_link_libraries(d6_lite6 PUBLIC se3)

# The armd driver (lite6_driver.*) needs the runtime's driver interface, the
# d6_arm library of host/arm; it is built where that library exists.
if(TARGET d6_arm)
  add_library(d6_lite6_driver STATIC lite6_driver.cpp)
  target_link_libraries(d6_lite6_driver PUBLIC d6_lite6 d6_arm)
endif()

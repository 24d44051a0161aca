# d6_lite6: native client of the UFactory Lite6 controller protocol (codec + client).
add_library(d6_lite6 STATIC protocol.cpp client.cpp)
target_include_directories(d6_lite6 PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_compile_features(d6_lite6 PUBLIC cxx_std_17)

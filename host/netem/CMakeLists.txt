# d6_netem: network emulation model (delay, jitter, loss, ordering; Table I
# profiles). Pure C++17, time passed in. Include "netem/netem.hpp".
add_library(d6_netem STATIC netem.cpp)
target_include_directories(d6_netem PUBLIC ${CMAKE_SOURCE_DIR}/host)
target_link_libraries(d6_netem PUBLIC m)

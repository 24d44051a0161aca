# d6-server: sessions, relay through host/netem, validation, per-session LCM
# logs. The session rules and the log are in d6_server (unit-tested).
add_library(d6_server STATIC sessions.cpp session_log.cpp server.cpp)
target_include_directories(d6_server PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(d6_server PUBLIC d6_teleop d6_netem d6_runtime d6_video)
add_executable(d6-server main.cpp)
target_link_libraries(d6-server PRIVATE d6_server)

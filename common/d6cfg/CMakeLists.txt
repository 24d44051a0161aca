# Persistent sensor configuration record with CRC-32 (firmware and host).
add_library(d6cfg STATIC d6cfg.c)
target_include_directories(d6cfg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)

# ERCK-05 encoder frame decoding, shared by the firmware and the host.
add_library(d6_erck STATIC d6_erck.c)
target_include_directories(d6_erck PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)

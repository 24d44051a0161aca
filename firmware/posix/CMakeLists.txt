# The POSIX port: build/bin/delta6-virtual (the firmware's application on a
# desktop, fed with encoder counts, talking to any host CAN port).
add_library(d6_counts_line STATIC counts_line.c)
target_include_directories(d6_counts_line PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(d6_counts_line PUBLIC d6_erck)

add_executable(delta6-virtual main.c board_posix.c can_port_posix.cpp ../app/app_run.c)
target_link_libraries(delta6-virtual PRIVATE d6_app d6_counts_line d6_can_host)


# delta6-cfg: writes/prints configuration records (flash page images).
add_executable(delta6-cfg delta6_cfg.c)
target_link_libraries(delta6-cfg PRIVATE d6cfg)

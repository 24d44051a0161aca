# armd: one arm at f_c, every command through the guard (host/arm).
add_executable(armd main.cpp)
target_link_libraries(armd PRIVATE d6_arm d6_runtime)

# Delta6 kinematic and wrench model (double precision reference), C99.
add_library(delta6 STATIC delta6.c)
target_include_directories(delta6 PUBLIC ${CMAKE_SOURCE_DIR}/common)
target_link_libraries(delta6 PUBLIC se3 m)

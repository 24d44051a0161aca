# se3: poses (intrinsic XYZ Euler), SE(3) transforms, ⊕ / ⊖ frame-state composition.
add_library(se3 STATIC se3.c)
set_target_properties(se3 PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(se3 PUBLIC ${CMAKE_SOURCE_DIR}/common)
target_link_libraries(se3 PUBLIC m)

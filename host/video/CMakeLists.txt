# d6_video: the pixel timecode, the synthetic scene, JPEG encode/decode and
# the video leg over DDS (host/teleop's participant and session). OpenCV 4.6
# from Debian's split packages, which ship no CMake config: found by hand.
find_path(D6_OPENCV_INCLUDE opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(_m core imgproc imgcodecs videoio highgui)
  find_library(D6_OPENCV_${_m} opencv_${_m} REQUIRED)
endforeach()
add_library(d6_opencv INTERFACE)
target_include_directories(d6_opencv SYSTEM INTERFACE ${D6_OPENCV_INCLUDE})
target_link_libraries(d6_opencv INTERFACE ${D6_OPENCV_core} ${D6_OPENCV_imgproc} ${D6_OPENCV_imgcodecs}
                      ${D6_OPENCV_videoio})
add_library(d6_opencv_highgui INTERFACE)
target_link_libraries(d6_opencv_highgui INTERFACE d6_opencv ${D6_OPENCV_highgui})

add_library(d6_video STATIC timecode.cpp codec.cpp scene.cpp link.cpp recorder.cpp)
target_include_directories(d6_video PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(d6_video PUBLIC d6_opencv d6cfg d6_teleop)

# d6-timecode: reads the timecode of an image file (a frame or a screenshot).
add_executable(d6-timecode timecode_main.cpp)
target_link_libraries(d6-timecode PRIVATE d6_video)

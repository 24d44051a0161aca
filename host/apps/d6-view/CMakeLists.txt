# d6-view: the leader's video window (OpenCV highgui) or, --headless, a video
# file of the frames it would show; overlay of contact force, network and
# latency read from the shown pixels.
find_package(nlohmann_json REQUIRED)
add_executable(d6-view main.cpp)
target_link_libraries(d6-view PRIVATE d6_video d6_opencv_highgui nlohmann_json::nlohmann_json)

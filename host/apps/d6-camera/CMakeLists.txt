# d6-camera: the follower's camera (V4L2 device, video file or the synthetic
# timecoded scene) → JPEG → d6_video_up through d6-server.
find_package(nlohmann_json REQUIRED)
add_executable(d6-camera main.cpp)
target_link_libraries(d6-camera PRIVATE d6_video nlohmann_json::nlohmann_json)

#pragma once
/// @file scene.hpp
/// The built-in synthetic camera: a moving scene (a gradient that scrolls, a
/// disc on a Lissajous path, a bar sweeping across) with the frame's pixel
/// timecode (timecode.hpp) in its top rows. Deterministic in (frame, size).
#include <opencv2/core.hpp>

#include <cstdint>

namespace d6::video {

/// Draws frame `frame_number` into bgr (resized to width × height, 8-bit BGR)
/// and stamps the timecode with capture_time_ns.
void render_scene(cv::Mat &bgr, int width_px, int height_px, uint32_t frame_number, int64_t capture_time_ns);

}  // namespace d6::video

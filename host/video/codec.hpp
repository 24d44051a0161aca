#pragma once
/// @file codec.hpp
/// JPEG encode / decode of video frames (OpenCV imgcodecs), with the checks a
/// receiver needs: a payload that is not one whole JPEG (no SOI / EOI marker,
/// libjpeg fails, or the decoded size differs from the frame's header) is
/// refused with a reason, never shown.
#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace d6::video {

inline constexpr int kDefaultJpegQuality = 80;

/// Encodes an 8-bit BGR image; false when OpenCV refuses.
bool encode_jpeg(const cv::Mat &bgr, int quality, std::vector<uint8_t> &out);

/// Decodes one JPEG of the expected size into bgr. Returns "" when it is
/// good, else why it was refused.
std::string decode_jpeg(const uint8_t *data, size_t n, int expect_width_px, int expect_height_px, cv::Mat &bgr);

}  // namespace d6::video

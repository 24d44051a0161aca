#pragma once
/// @file recorder.hpp
/// Records a session's video frames into an MJPG AVI (cv::VideoWriter): each
/// frame is decoded (codec.hpp's checks) and written at the nominal rate; the
/// real frame times are the caller's (d6-server logs one record per frame).
#include <opencv2/videoio.hpp>

#include <cstdint>
#include <string>

#include "video/link.hpp"

namespace d6::video {

class Recorder {
 public:
  explicit Recorder(std::string path, double nominal_fps = 30.0) : path_(std::move(path)), fps_(nominal_fps) {}
  /// base + ".avi", or base + ".N.avi" with the first N not taken (a
  /// restarted server does not overwrite a recording).
  static std::string free_path(const std::string &base);
  /// Appends one frame; "" on success, else why not (counted in errors()).
  std::string add(const Frame &f);
  const std::string &path() const { return path_; }
  uint64_t frames() const { return frames_; }
  uint64_t errors() const { return errors_; }

 private:
  std::string path_;
  double fps_;
  cv::VideoWriter writer_;
  int w_ = 0, h_ = 0;
  uint64_t frames_ = 0, errors_ = 0;
};

}  // namespace d6::video

#include "video/recorder.hpp"

#include <sys/stat.h>

#include "video/codec.hpp"

namespace d6::video {

std::string Recorder::free_path(const std::string &base) {
  struct stat st {};
  std::string p = base + ".avi";
  for (int n = 1; stat(p.c_str(), &st) == 0; ++n) p = base + "." + std::to_string(n) + ".avi";
  return p;
}

std::string Recorder::add(const Frame &f) {
  cv::Mat img;
  std::string err = decode_jpeg(f.jpeg.data(), f.jpeg.size(), f.width_px, f.height_px, img);
  if (err.empty() && writer_.isOpened() && (img.cols != w_ || img.rows != h_))
    err = "frame size changed to " + std::to_string(img.cols) + "x" + std::to_string(img.rows);
  if (err.empty() && !writer_.isOpened()) {
    w_ = img.cols;
    h_ = img.rows;
    if (!writer_.open(path_, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps_, cv::Size(w_, h_)))
      err = "cannot open '" + path_ + "' for writing";
  }
  if (!err.empty()) {
    ++errors_;
    return err;
  }
  writer_.write(img);
  ++frames_;
  return "";
}

}  // namespace d6::video

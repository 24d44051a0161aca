#include "video/codec.hpp"

#include <opencv2/imgcodecs.hpp>

namespace d6::video {

bool encode_jpeg(const cv::Mat &bgr, int quality, std::vector<uint8_t> &out) {
  out.clear();
  if (bgr.empty() || bgr.depth() != CV_8U) return false;
  try {
    return cv::imencode(".jpg", bgr, out, {cv::IMWRITE_JPEG_QUALITY, quality});
  } catch (const cv::Exception &) {
    return false;
  }
}

std::string decode_jpeg(const uint8_t *data, size_t n, int w, int h, cv::Mat &bgr) {
  if (n < 4 || data[0] != 0xFF || data[1] != 0xD8) return "no JPEG start marker";
  // A cut or padded payload: libjpeg would only warn and fill the rest grey.
  if (data[n - 2] != 0xFF || data[n - 1] != 0xD9) return "no JPEG end marker (truncated)";
  try {
    const cv::Mat buf(1, static_cast<int>(n), CV_8U, const_cast<uint8_t *>(data));
    bgr = cv::imdecode(buf, cv::IMREAD_COLOR);
  } catch (const cv::Exception &e) {
    return std::string("decoder: ") + e.what();
  }
  if (bgr.empty()) return "the JPEG does not decode";
  if (bgr.cols != w || bgr.rows != h)
    return "decoded " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) + ", the frame says " +
           std::to_string(w) + "x" + std::to_string(h);
  return "";
}

}  // namespace d6::video

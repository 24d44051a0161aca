#include "video/scene.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <string>

#include "video/timecode.hpp"

namespace d6::video {

void render_scene(cv::Mat &bgr, int w, int h, uint32_t fn, int64_t t_ns) {
  bgr.create(h, w, CV_8UC3);
  const int shift = static_cast<int>(fn * 3U % 256U);
  for (int y = 0; y < h; ++y) {
    auto *row = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < w; ++x)
      row[x] = cv::Vec3b(static_cast<uint8_t>((x + shift) & 255), static_cast<uint8_t>(y * 255 / (h > 1 ? h - 1 : 1)),
                         static_cast<uint8_t>(96));
  }
  const double ph = 2.0 * M_PI * static_cast<double>(fn) / 120.0;
  const cv::Point c(static_cast<int>(w * (0.5 + 0.35 * std::sin(ph))), static_cast<int>(h * (0.55 + 0.3 * std::sin(2 * ph))));
  cv::circle(bgr, c, std::max(6, h / 10), cv::Scalar(0, 200, 255), cv::FILLED, cv::LINE_AA);
  const int bx = static_cast<int>(fn * 4U % static_cast<uint32_t>(w));
  cv::rectangle(bgr, cv::Rect(bx, h / 3, std::max(2, w / 64), h / 3), cv::Scalar(255, 255, 255), cv::FILLED);
  cv::putText(bgr, "frame " + std::to_string(fn), cv::Point(w / 40, timecode_height_px(w) + h / 12),
              cv::FONT_HERSHEY_SIMPLEX, h / 480.0 + 0.3, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  write_timecode(bgr, Timecode{fn, t_ns});
}

}  // namespace d6::video

// d6-timecode IMAGE [--search MAX_X MAX_Y] [--cell PX]
// Prints "frame N capture_time_ns T at X Y" for the timecode in an image file
// (exit 0), or why there is none (exit 1). --search looks for the strip with
// its corner anywhere in [0, MAX_X] x [0, MAX_Y] (a screenshot of a window).
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "video/timecode.hpp"

using namespace d6::video;

int main(int argc, char **argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: d6-timecode IMAGE [--search MAX_X MAX_Y] [--cell PX]\n");
    return 2;
  }
  int max_x = 0, max_y = 0, cell = 0;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--search" && i + 2 < argc) {
      max_x = std::atoi(argv[++i]);
      max_y = std::atoi(argv[++i]);
    } else if (a == "--cell" && i + 1 < argc) {
      cell = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "unknown argument '%s'\n", argv[i]);
      return 2;
    }
  }
  const cv::Mat img = cv::imread(argv[1], cv::IMREAD_COLOR);
  if (img.empty()) {
    std::fprintf(stderr, "cannot read image '%s'\n", argv[1]);
    return 1;
  }
  if (cell <= 0) cell = cell_px_for(img.cols);
  Timecode tc;
  int x = 0, y = 0;
  const TimecodeStatus s = find_timecode(img, tc, cell, max_x, max_y, &x, &y);
  if (s != TimecodeStatus::kOk) {
    std::printf("no timecode: %s\n", timecode_status_name(s));
    return 1;
  }
  std::printf("frame %u capture_time_ns %lld at %d %d\n", tc.frame_number, static_cast<long long>(tc.capture_time_ns),
              x, y);
  return 0;
}

#include "video/timecode.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>

#include "d6cfg/d6cfg.h"

namespace d6::video {

const char *timecode_status_name(TimecodeStatus s) {
  switch (s) {
    case TimecodeStatus::kOk: return "ok";
    case TimecodeStatus::kTooSmall: return "frame too small for the timecode";
    case TimecodeStatus::kBadSync: return "no timecode sync word";
    case TimecodeStatus::kBadCrc: return "timecode CRC mismatch";
  }
  return "?";
}

int cell_px_for(int width_px) { return std::max(4, width_px / 80); }

namespace {
using Bits = std::array<uint8_t, kTimecodeBits>;

void put(Bits &b, int &i, uint64_t v, int n) {
  for (int k = n - 1; k >= 0; --k) b[i++] = static_cast<uint8_t>((v >> k) & 1U);
}
uint64_t get(const Bits &b, int &i, int n) {
  uint64_t v = 0;
  for (int k = 0; k < n; ++k) v = (v << 1) | b[i++];
  return v;
}
uint32_t payload_crc(uint32_t fn, int64_t t) {
  uint8_t buf[12];
  for (int k = 0; k < 4; ++k) buf[k] = static_cast<uint8_t>(fn >> (24 - 8 * k));
  const uint64_t ut = static_cast<uint64_t>(t);
  for (int k = 0; k < 8; ++k) buf[4 + k] = static_cast<uint8_t>(ut >> (56 - 8 * k));
  return d6cfg_crc32(0, buf, sizeof buf);
}
// Mean grey level of the middle half of a cell.
double cell_mean(const cv::Mat &img, int x, int y, int cell) {
  const int q = cell / 4;
  const cv::Rect r(x + q, y + q, cell - 2 * q, cell - 2 * q);
  const cv::Scalar m = cv::mean(img(r));
  return img.channels() == 1 ? m[0] : (m[0] + m[1] + m[2]) / 3.0;
}
}  // namespace

TimecodeStatus write_timecode(cv::Mat &img, const Timecode &tc) {
  const int cell = cell_px_for(img.cols);
  if (img.depth() != CV_8U || img.cols < kTimecodeCellsPerRow * cell || img.rows < kTimecodeRows * cell)
    return TimecodeStatus::kTooSmall;
  Bits b{};
  int i = 0;
  put(b, i, kTimecodeSync, 16);
  put(b, i, tc.frame_number, 32);
  put(b, i, static_cast<uint64_t>(tc.capture_time_ns), 64);
  put(b, i, payload_crc(tc.frame_number, tc.capture_time_ns), 32);
  for (int k = 0; k < kTimecodeBits; ++k) {
    const int x = (k % kTimecodeCellsPerRow) * cell, y = (k / kTimecodeCellsPerRow) * cell;
    const cv::Scalar c = b[k] ? cv::Scalar::all(255) : cv::Scalar::all(0);
    cv::rectangle(img, cv::Rect(x, y, cell, cell), c, cv::FILLED);
  }
  return TimecodeStatus::kOk;
}

TimecodeStatus read_timecode(const cv::Mat &img, Timecode &out, int cell, int x0, int y0) {
  if (img.depth() != CV_8U || cell < 4 || x0 < 0 || y0 < 0 || img.cols - x0 < kTimecodeCellsPerRow * cell ||
      img.rows - y0 < kTimecodeRows * cell)
    return TimecodeStatus::kTooSmall;
  std::array<double, kTimecodeBits> level{};
  auto read_cells = [&](int from, int to) {
    for (int k = from; k < to; ++k)
      level[k] = cell_mean(img, x0 + (k % kTimecodeCellsPerRow) * cell, y0 + (k / kTimecodeCellsPerRow) * cell, cell);
  };
  read_cells(0, 16);  // the sync word first: a search rejects most corners on it
  // Black and white levels from the sync word; it must separate clearly.
  double lo = 0, hi = 0, lo_max = 0, hi_min = 255;
  int nlo = 0, nhi = 0;
  for (int k = 0; k < 16; ++k) {
    if ((kTimecodeSync >> (15 - k)) & 1U) {
      hi += level[k], ++nhi, hi_min = std::min(hi_min, level[k]);
    } else {
      lo += level[k], ++nlo, lo_max = std::max(lo_max, level[k]);
    }
  }
  lo /= nlo;
  hi /= nhi;
  if (hi - lo < 64.0 || hi_min <= lo_max) return TimecodeStatus::kBadSync;
  read_cells(16, kTimecodeBits);
  const double mid = 0.5 * (lo + hi);
  Bits b{};
  for (int k = 0; k < kTimecodeBits; ++k) b[k] = level[k] > mid ? 1 : 0;
  int i = 0;
  if (get(b, i, 16) != kTimecodeSync) return TimecodeStatus::kBadSync;
  const auto fn = static_cast<uint32_t>(get(b, i, 32));
  const auto t = static_cast<int64_t>(get(b, i, 64));
  const auto crc = static_cast<uint32_t>(get(b, i, 32));
  if (crc != payload_crc(fn, t)) return TimecodeStatus::kBadCrc;
  out.frame_number = fn;
  out.capture_time_ns = t;
  return TimecodeStatus::kOk;
}

TimecodeStatus find_timecode(const cv::Mat &img, Timecode &out, int cell, int max_x, int max_y, int *xf, int *yf) {
  cv::Mat grey;
  if (img.channels() == 1)
    grey = img;
  else
    cv::cvtColor(img, grey, img.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  TimecodeStatus worst = TimecodeStatus::kTooSmall;
  for (int y = 0; y <= max_y; ++y)
    for (int x = 0; x <= max_x; ++x) {
      const TimecodeStatus s = read_timecode(grey, out, cell, x, y);
      if (s == TimecodeStatus::kOk) {
        // The strip reads over a range of corners around the true one: take
        // the middle of the run, first down, then across.
        Timecode t2;
        int y1 = y;
        while (read_timecode(grey, t2, cell, x, y1 + 1) == TimecodeStatus::kOk) ++y1;
        const int ym = (y + y1) / 2;
        int x0 = x, x1 = x;
        while (x0 > 0 && read_timecode(grey, t2, cell, x0 - 1, ym) == TimecodeStatus::kOk) --x0;
        while (read_timecode(grey, t2, cell, x1 + 1, ym) == TimecodeStatus::kOk) ++x1;
        if (xf) *xf = (x0 + x1) / 2;
        if (yf) *yf = ym;
        return s;
      }
      if (s != TimecodeStatus::kTooSmall) worst = s;
    }
  return worst;
}

}  // namespace d6::video

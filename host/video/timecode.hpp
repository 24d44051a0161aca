#pragma once
/// @file timecode.hpp
/// A pixel timecode: the frame number and the capture time (CLOCK_MONOTONIC,
/// ns) written into the top rows of a frame as big black/white cells, so a
/// viewer measures latency from the pixels it shows, not from metadata.
///
/// Layout (kBits = 144 cells, kCellsPerRow = 72 per row, kRows = 2 rows, at
/// the top-left corner): a 16-bit sync word 0xA5C3, the frame number (32 bits,
/// low 32 of it), the capture time (64 bits), a CRC-32 (common/d6cfg's) over
/// the 12 bytes of number and time; most significant bit first, white = 1.
/// A cell is cell_px × cell_px (cell_px_for(width): width / 80, at least 4;
/// 8 px at 640 wide). The decoder averages the middle half of each cell and
/// compares it with the midpoint of the sync word's black and white levels,
/// so JPEG ringing at the cell edges does not matter. A strip whose sync or
/// CRC does not match is reported (kBadSync / kBadCrc), never misread.
#include <opencv2/core.hpp>

#include <cstdint>

namespace d6::video {

inline constexpr int kTimecodeBits = 144;
inline constexpr int kTimecodeCellsPerRow = 72;
inline constexpr int kTimecodeRows = 2;
inline constexpr uint16_t kTimecodeSync = 0xA5C3;

struct Timecode {
  uint32_t frame_number = 0;
  int64_t capture_time_ns = 0;
};

enum class TimecodeStatus { kOk, kTooSmall, kBadSync, kBadCrc };
const char *timecode_status_name(TimecodeStatus s);

/// Cell size for a frame width (8 px at 640).
int cell_px_for(int width_px);
/// Height of the strip in pixels for a frame width.
inline int timecode_height_px(int width_px) { return kTimecodeRows * cell_px_for(width_px); }

/// Writes the strip into an 8-bit BGR or grey image (kTooSmall if it does not fit).
TimecodeStatus write_timecode(cv::Mat &img, const Timecode &tc);
/// Reads the strip of cell size cell_px whose top-left corner is at (x0, y0).
TimecodeStatus read_timecode(const cv::Mat &img, Timecode &out, int cell_px, int x0 = 0, int y0 = 0);
/// Reads with the cell size of the image's width at (0, 0).
inline TimecodeStatus read_timecode(const cv::Mat &img, Timecode &out) {
  return read_timecode(img, out, cell_px_for(img.cols));
}
/// Looks for the strip anywhere with its corner in [0, max_x] × [0, max_y]
/// (a screenshot: the frame inside a window). Writes the corner found.
TimecodeStatus find_timecode(const cv::Mat &img, Timecode &out, int cell_px, int max_x, int max_y, int *x_found,
                             int *y_found);

}  // namespace d6::video

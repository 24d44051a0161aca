// The pixel timecode: 1,000 frames of the synthetic scene (random frame
// numbers and capture times, fixed seed) through JPEG at the default quality
// read back exactly; a corrupted strip is detected (sync or CRC), never
// misread; frames too small are refused; corrupt JPEG payloads are refused.
#include <opencv2/imgproc.hpp>

#include <cstdint>
#include <vector>

#include "d6_splitmix.h"
#include "video/codec.hpp"
#include "video/scene.hpp"
#include "video/timecode.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include "cmocka.hpp"

using namespace d6::video;

static void test_jpeg_round_trip_1000(void **) {
  uint64_t rng = 0x5eed0009;
  cv::Mat img, back;
  std::vector<uint8_t> jpg;
  int wrong = 0, unread = 0;
  for (int i = 0; i < 1000; ++i) {
    const auto fn = static_cast<uint32_t>(d6_splitmix64(&rng));
    const auto t = static_cast<int64_t>(d6_splitmix64(&rng) >> 1);
    render_scene(img, 640, 480, fn, t);
    assert_true(encode_jpeg(img, kDefaultJpegQuality, jpg));
    assert_string_equal(decode_jpeg(jpg.data(), jpg.size(), 640, 480, back).c_str(), "");
    Timecode tc;
    const TimecodeStatus s = read_timecode(back, tc);
    if (s != TimecodeStatus::kOk)
      ++unread;
    else if (tc.frame_number != fn || tc.capture_time_ns != t)
      ++wrong;
  }
  assert_int_equal(wrong, 0);
  assert_int_equal(unread, 0);
}

static void test_other_sizes_and_quality(void **) {
  // Smaller cells (320 wide: 4 px) at a lower quality, and 1280 wide.
  uint64_t rng = 7;
  cv::Mat img, back;
  std::vector<uint8_t> jpg;
  const int sizes[][3] = {{320, 240, 60}, {1280, 720, 80}, {640, 480, 50}};
  for (const auto &sz : sizes)
    for (int i = 0; i < 50; ++i) {
      const auto fn = static_cast<uint32_t>(d6_splitmix64(&rng));
      const auto t = static_cast<int64_t>(d6_splitmix64(&rng) >> 1);
      render_scene(img, sz[0], sz[1], fn, t);
      assert_true(encode_jpeg(img, sz[2], jpg));
      assert_string_equal(decode_jpeg(jpg.data(), jpg.size(), sz[0], sz[1], back).c_str(), "");
      Timecode tc;
      assert_int_equal(static_cast<int>(read_timecode(back, tc)), static_cast<int>(TimecodeStatus::kOk));
      assert_true(tc.frame_number == fn && tc.capture_time_ns == t);
    }
}

static void test_corrupt_strip_detected(void **) {
  // Flip one random cell (or a few) of the strip after JPEG: never a wrong read.
  uint64_t rng = 99;
  cv::Mat img, back;
  std::vector<uint8_t> jpg;
  int detected = 0;
  for (int i = 0; i < 300; ++i) {
    const auto fn = static_cast<uint32_t>(d6_splitmix64(&rng));
    const auto t = static_cast<int64_t>(d6_splitmix64(&rng) >> 1);
    render_scene(img, 640, 480, fn, t);
    const int cell = cell_px_for(640);
    const int flips = 1 + static_cast<int>(d6_splitmix64(&rng) % 3);
    for (int f = 0; f < flips; ++f) {
      const int k = static_cast<int>(d6_splitmix64(&rng) % kTimecodeBits);
      const cv::Rect r((k % kTimecodeCellsPerRow) * cell, (k / kTimecodeCellsPerRow) * cell, cell, cell);
      cv::Mat roi = img(r);
      cv::bitwise_not(roi, roi);
    }
    assert_true(encode_jpeg(img, kDefaultJpegQuality, jpg));
    decode_jpeg(jpg.data(), jpg.size(), 640, 480, back);
    Timecode tc;
    const TimecodeStatus s = read_timecode(back, tc);
    // An even number of flips on the same cell restores it: then it must read right.
    if (s == TimecodeStatus::kOk)
      assert_true(tc.frame_number == fn && tc.capture_time_ns == t);
    else
      ++detected;
  }
  assert_true(detected > 250);
  // A frame with no strip at all (the scene without its corner) is not read.
  render_scene(img, 640, 480, 1, 2);
  img(cv::Rect(0, 0, 640, 16)).setTo(cv::Scalar(128, 128, 128));
  Timecode tc;
  assert_int_equal(static_cast<int>(read_timecode(img, tc)), static_cast<int>(TimecodeStatus::kBadSync));
}

static void test_too_small(void **) {
  cv::Mat img(100, 200, CV_8UC3, cv::Scalar::all(0));
  assert_int_equal(static_cast<int>(write_timecode(img, Timecode{1, 2})), static_cast<int>(TimecodeStatus::kTooSmall));
  Timecode tc;
  assert_int_equal(static_cast<int>(read_timecode(img, tc)), static_cast<int>(TimecodeStatus::kTooSmall));
  assert_int_equal(static_cast<int>(read_timecode(img, tc, 8, 1000, 0)), static_cast<int>(TimecodeStatus::kTooSmall));
}

static void test_find_in_screenshot(void **) {
  // The frame inside a larger canvas at an offset (a window with a toolbar).
  cv::Mat frame, canvas(700, 800, CV_8UC3, cv::Scalar(40, 40, 40));
  render_scene(frame, 640, 480, 4242, 123456789012345LL);
  frame.copyTo(canvas(cv::Rect(3, 37, 640, 480)));
  Timecode tc;
  int x = -1, y = -1;
  assert_int_equal(static_cast<int>(find_timecode(canvas, tc, 8, 40, 80, &x, &y)), static_cast<int>(TimecodeStatus::kOk));
  // The middle of the run of corners the strip reads from.
  assert_true(x >= 2 && x <= 4);
  assert_true(y >= 36 && y <= 38);
  assert_int_equal(tc.frame_number, 4242);
  assert_true(tc.capture_time_ns == 123456789012345LL);
}

static void test_corrupt_jpeg_refused(void **) {
  uint64_t rng = 3;
  cv::Mat img, back;
  std::vector<uint8_t> jpg;
  render_scene(img, 640, 480, 5, 6);
  assert_true(encode_jpeg(img, kDefaultJpegQuality, jpg));
  // Truncated at random points, empty, garbage, wrong size in the header.
  for (int i = 0; i < 50; ++i) {
    const size_t cut = 1 + d6_splitmix64(&rng) % (jpg.size() - 3);
    assert_true(!decode_jpeg(jpg.data(), cut, 640, 480, back).empty());
  }
  std::vector<uint8_t> junk(5000);
  for (auto &b : junk) b = static_cast<uint8_t>(d6_splitmix64(&rng));
  assert_true(!decode_jpeg(junk.data(), junk.size(), 640, 480, back).empty());
  junk[0] = 0xFF, junk[1] = 0xD8, junk[4998] = 0xFF, junk[4999] = 0xD9;
  assert_true(!decode_jpeg(junk.data(), junk.size(), 640, 480, back).empty());
  assert_true(!decode_jpeg(jpg.data(), 0, 640, 480, back).empty());
  assert_true(!decode_jpeg(jpg.data(), jpg.size(), 320, 240, back).empty());
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_jpeg_round_trip_1000), cmocka_unit_test(test_other_sizes_and_quality),
      cmocka_unit_test(test_corrupt_strip_detected), cmocka_unit_test(test_too_small),
      cmocka_unit_test(test_find_in_screenshot),    cmocka_unit_test(test_corrupt_jpeg_refused),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}

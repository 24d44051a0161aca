// d6-view: the leader's view of the follower's camera. Takes the newest frame
// of d6_video_down (older ones waiting are skipped: latest wins), decodes it
// (a corrupt JPEG is dropped and counted), draws the overlay (the follower's
// contact force from d6_feedback_down, the session's network profile, the
// measured latency) below the picture, and shows it in a highgui window or,
// --headless, appends it to an MJPG AVI. Latency is read from the pixels
// shown: the timecode in the frame's top rows (scene.hpp) against
// CLOCK_MONOTONIC just after the frame is shown. No frame for --no-video-after
// seconds: the view says "NO VIDEO" (and logs it) until frames return.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <vector>

#include "runtime/clock.hpp"
#include "runtime/process.hpp"
#include "video/codec.hpp"
#include "video/link.hpp"
#include "video/timecode.hpp"

using namespace d6::video;

namespace {
constexpr int kOverlayPx = 56;  // the band under the picture
const cv::Scalar kOverlayText(0, 255, 0);

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

// Picture + band with three lines of text (no anti-aliasing: the text is
// exactly kOverlayText, which the window test looks for).
void compose(const cv::Mat &pic, cv::Mat &out, const std::string &l1, const std::string &l2, const std::string &l3) {
  out.create(pic.rows + kOverlayPx, pic.cols, CV_8UC3);
  pic.copyTo(out(cv::Rect(0, 0, pic.cols, pic.rows)));
  out(cv::Rect(0, pic.rows, pic.cols, kOverlayPx)).setTo(cv::Scalar(24, 24, 24));
  int y = pic.rows + 16;
  for (const std::string *l : {&l1, &l2, &l3}) {
    cv::putText(out, *l, cv::Point(6, y), cv::FONT_HERSHEY_SIMPLEX, 0.45, kOverlayText, 1, cv::LINE_8);
    y += 17;
  }
}
}  // namespace

int main(int argc, char **argv) {
  CLI::App app{"d6-view: the follower's camera with force / network / latency overlay (d6_video_down)"};
  std::string session = "s1", xml, json_path, out_path, snapshot_path, log_level = "info", title = "d6-view";
  unsigned domain = 0;
  double duration_s = 0, no_video_s = 0.3;
  bool insecure = false, headless = false;
  app.add_option("--session", session, "session name");
  app.add_option("--xml", xml, "the leader's Cyclone XML (scripts/pki)");
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0u, 230u));
  app.add_flag("--insecure", insecure, "no DDS Security (closed lab LAN only)");
  app.add_flag("--headless", headless, "no window: write the frames it would show to --out");
  app.add_option("--out", out_path, "--headless: the MJPG AVI of the shown frames (\"\" = none)");
  app.add_option("--snapshot", snapshot_path, "at exit, write the last video frame shown (with its band) to this image file (PNG)");
  app.add_option("--title", title, "window title");
  app.add_option("--duration", duration_s, "seconds to run (0: until SIGINT/SIGTERM)")->check(CLI::Range(0.0, 86400.0));
  app.add_option("--no-video-after", no_video_s, "seconds without a frame before the view says NO VIDEO")
      ->check(CLI::Range(0.05, 0.5));
  app.add_option("--json", json_path, "write the counters and the latency samples here at exit");
  app.add_option("--log-level", log_level, "trace..error");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    return app.exit(e) == 0 ? d6::rt::kExitOk : d6::rt::kExitUsage;
  }
  d6::rt::init_logging("d6-view", log_level);
  d6::rt::install_stop_handlers();
  nlohmann::json out;
  std::unique_ptr<VideoReceiver> rx;
  try {
    rx = std::make_unique<VideoReceiver>(LinkOptions{domain, xml, insecure, session});
  } catch (const std::exception &e) {
    spdlog::error("reason=\"{}\"", e.what());
    out["error"] = e.what();
    if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
    return d6::rt::kExitFailure;
  }
  if (insecure) spdlog::warn("INSECURE: DDS Security is off (--insecure): use only on a closed lab LAN");
  cv::VideoWriter file;
  bool placed = false;
  if (!headless) {
    cv::namedWindow(title, cv::WINDOW_AUTOSIZE);
    cv::moveWindow(title, 0, 0);
  }
  auto show = [&](const cv::Mat &img) {
    if (!headless) {
      cv::imshow(title, img);
      if (!placed) {  // Qt places the window at its first show: move it after
        cv::moveWindow(title, 0, 0);
        placed = true;
      }
      cv::waitKey(1);
    } else if (!out_path.empty()) {
      if (!file.isOpened() &&
          !file.open(out_path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0, img.size()))
        spdlog::error("cannot write '{}'", out_path);
      if (file.isOpened()) file.write(img);
    }
  };

  uint64_t received = 0, shown = 0, corrupt = 0, skipped = 0, stale = 0, no_timecode = 0, no_video_events = 0,
           bytes = 0;
  std::vector<double> decode_ms, lat_ms, lat_t_s, no_video_delay_s;
  nlohmann::json events = nlohmann::json::array();
  int64_t last_capture_ns = INT64_MIN;  // order by capture time: a restarted camera counts from 1 again
  const int64_t t0 = d6::rt::now_ns();
  const int64_t end = duration_s > 0 ? t0 + static_cast<int64_t>(duration_s * 1e9) : INT64_MAX;
  int64_t last_shown_ns = t0, last_nv_draw = 0;
  bool no_video = false;
  cv::Mat pic, disp, snapshot, last_pic(480, 640, CV_8UC3, cv::Scalar::all(0));
  Frame f;
  double last_lat_ms = -1;
  while (!d6::rt::stop_requested()) {
    int64_t now = d6::rt::now_ns();
    if (now >= end) break;
    rx->wait(DDS_MSECS(10));
    rx->poll_state();
    const Feedback &fb = rx->feedback();
    char force[160];
    if (fb.have)
      std::snprintf(force, sizeof force, "contact |F| %.2f N  (Fx %.2f Fy %.2f Fz %.2f)  grip %.2f N",
                    std::hypot(fb.wrench_ext_n_nm[0], fb.wrench_ext_n_nm[1], fb.wrench_ext_n_nm[2]),
                    fb.wrench_ext_n_nm[0], fb.wrench_ext_n_nm[1], fb.wrench_ext_n_nm[2], fb.gripper_force_n);
    else
      std::snprintf(force, sizeof force, "contact force: no feedback");
    if (rx->take_latest(f, &skipped)) {
      ++received;
      bytes += f.jpeg.size();
      if (f.capture_time_ns <= last_capture_ns) {
        ++stale;
      } else {
        const int64_t d0 = d6::rt::now_ns();
        const std::string err = decode_jpeg(f.jpeg.data(), f.jpeg.size(), f.width_px, f.height_px, pic);
        if (!err.empty()) {
          if (corrupt++ % 30 == 0) spdlog::warn("frame {} dropped: {} ({} so far)", f.frame_number, err, corrupt);
        } else {
          decode_ms.push_back(static_cast<double>(d6::rt::now_ns() - d0) / 1e6);
          last_capture_ns = f.capture_time_ns;
          char l2[160], l3[160];
          std::snprintf(l2, sizeof l2, "net %s  session %s%s", rx->net().c_str(), session.c_str(),
                        rx->session_active() ? "" : " (not active)");
          if (last_lat_ms >= 0)
            std::snprintf(l3, sizeof l3, "latency %.1f ms  frame %lld  shown %llu  corrupt %llu", last_lat_ms,
                          static_cast<long long>(f.frame_number), static_cast<unsigned long long>(shown + 1),
                          static_cast<unsigned long long>(corrupt));
          else
            std::snprintf(l3, sizeof l3, "latency -  frame %lld", static_cast<long long>(f.frame_number));
          compose(pic, disp, force, l2, l3);
          show(disp);
          if (!snapshot_path.empty()) disp.copyTo(snapshot);
          const int64_t t_shown = d6::rt::now_ns();
          ++shown;
          if (no_video) {
            spdlog::info("video back after {:.3f} s", static_cast<double>(t_shown - last_shown_ns) / 1e9);
            events.push_back({{"t_s", static_cast<double>(t_shown - t0) / 1e9}, {"event", "video back"}});
            no_video = false;
          }
          last_shown_ns = t_shown;
          last_pic = pic;
          // The latency of what was shown, read from the shown pixels.
          Timecode tc;
          if (read_timecode(disp(cv::Rect(0, 0, pic.cols, pic.rows)), tc) == TimecodeStatus::kOk) {
            last_lat_ms = static_cast<double>(t_shown - tc.capture_time_ns) / 1e6;
            lat_ms.push_back(last_lat_ms);
            lat_t_s.push_back(static_cast<double>(t_shown - t0) / 1e9);
          } else {
            ++no_timecode;
          }
        }
      }
    }
    now = d6::rt::now_ns();
    if (now - last_shown_ns > static_cast<int64_t>(no_video_s * 1e9) && now - last_nv_draw > 100000000) {
      if (!no_video) {
        no_video = true;
        ++no_video_events;
        const double after = static_cast<double>(now - last_shown_ns) / 1e9;
        no_video_delay_s.push_back(after);
        spdlog::warn("no video: no frame for {:.3f} s", after);
        events.push_back({{"t_s", static_cast<double>(now - t0) / 1e9}, {"event", "no video"}});
      }
      cv::Mat dark = last_pic * 0.3;
      cv::putText(dark, "NO VIDEO", cv::Point(dark.cols / 2 - 110, dark.rows / 2), cv::FONT_HERSHEY_SIMPLEX, 1.5,
                  cv::Scalar(0, 0, 255), 3, cv::LINE_8);
      char l2[160];
      std::snprintf(l2, sizeof l2, "net %s  no frame for %.1f s", rx->net().c_str(),
                    static_cast<double>(now - last_shown_ns) / 1e9);
      compose(dark, disp, force, l2, "latency -");
      show(disp);
      last_nv_draw = now;
    } else if (!headless) {
      cv::waitKey(1);
    }
  }
  const double run_s = static_cast<double>(d6::rt::now_ns() - t0) / 1e9;
  out["received"] = received;
  out["shown"] = shown;
  out["corrupt"] = corrupt;
  out["skipped"] = skipped;
  out["stale"] = stale;
  out["no_timecode"] = no_timecode;
  out["no_video_events"] = no_video_events;
  out["no_video_delay_s"] = no_video_delay_s;
  out["events"] = events;
  out["run_s"] = run_s;
  out["kbit_per_s"] = run_s > 0 ? static_cast<double>(bytes) * 8.0 / 1000.0 / run_s : 0.0;
  out["decode_ms_p50"] = quantile(decode_ms, 0.5);
  out["latency_ms_p50"] = quantile(lat_ms, 0.5);
  out["latency_ms_p99"] = quantile(lat_ms, 0.99);
  out["latency_ms"] = lat_ms;
  out["latency_t_s"] = lat_t_s;
  spdlog::info("received={} shown={} corrupt={} skipped={} no_video_events={} latency p50={:.1f} p99={:.1f} ms",
               received, shown, corrupt, skipped, no_video_events, quantile(lat_ms, 0.5), quantile(lat_ms, 0.99));
  if (!snapshot_path.empty()) {
    if (snapshot.empty())
      spdlog::warn("no frame was shown: no snapshot written to '{}'", snapshot_path);
    else if (!cv::imwrite(snapshot_path, snapshot))
      spdlog::error("cannot write the snapshot '{}'", snapshot_path);
  }
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(1) << "\n";
  if (!headless) cv::destroyAllWindows();
  return d6::rt::kExitOk;
}

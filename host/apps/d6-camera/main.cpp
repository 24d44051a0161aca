// d6-camera: captures (V4L2 device, video file, or the built-in synthetic
// scene with its pixel timecode), encodes JPEG and publishes d6dds_VideoFrame
// on d6_video_up of its session through d6-server. Latest frame wins: the
// loop captures on its period, skips ticks it is late for, and the writer is
// keep-last-1 best-effort, so nothing queues. A frame above --max-bytes is
// refused and counted. A camera that fails (file ended, device gone) is
// reported and reopened every --retry-period seconds.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>
#include <vector>

#include "runtime/clock.hpp"
#include "runtime/process.hpp"
#include "video/codec.hpp"
#include "video/link.hpp"
#include "video/scene.hpp"

using namespace d6::video;

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

class Source {
 public:
  Source(std::string spec, int w, int h, double rate) : spec_(std::move(spec)), w_(w), h_(h), rate_(rate) {}
  bool synthetic() const { return spec_ == "synthetic"; }
  /// Opens the device or file; "" on success, else why not.
  std::string open() {
    if (synthetic()) return "";
    const bool device = spec_.rfind("/dev/video", 0) == 0;
    cap_.release();
    try {
      if (device) {
        cap_.open(spec_, cv::CAP_V4L2);
        if (cap_.isOpened()) {
          cap_.set(cv::CAP_PROP_FRAME_WIDTH, w_);
          cap_.set(cv::CAP_PROP_FRAME_HEIGHT, h_);
          cap_.set(cv::CAP_PROP_FPS, rate_);
          cap_.set(cv::CAP_PROP_BUFFERSIZE, 1);  // the newest frame, not a queue of old ones
        }
      } else {
        cap_.open(spec_, cv::CAP_ANY);
      }
    } catch (const cv::Exception &e) {
      return std::string("OpenCV: ") + e.what();
    }
    return cap_.isOpened() ? "" : "cannot open '" + spec_ + "'";
  }
  /// Captures one frame at w × h; "" on success, else why not (then reopen).
  std::string read(uint32_t fn, cv::Mat &out, int64_t &t_ns) {
    if (synthetic()) {
      t_ns = d6::rt::now_ns();
      render_scene(out, w_, h_, fn, t_ns);
      return "";
    }
    cv::Mat raw;
    bool ok = false;
    try {
      ok = cap_.read(raw);
    } catch (const cv::Exception &e) {
      return std::string("OpenCV: ") + e.what();
    }
    t_ns = d6::rt::now_ns();
    if (!ok || raw.empty()) return spec_.rfind("/dev/video", 0) == 0 ? "device gave no frame (gone?)" : "file ended";
    if (raw.channels() == 1) cv::cvtColor(raw, raw, cv::COLOR_GRAY2BGR);
    if (raw.cols != w_ || raw.rows != h_)
      cv::resize(raw, out, cv::Size(w_, h_), 0, 0, cv::INTER_AREA);
    else
      out = raw;
    return "";
  }

 private:
  std::string spec_;
  int w_, h_;
  double rate_;
  cv::VideoCapture cap_;
};
}  // namespace

int main(int argc, char **argv) {
  CLI::App app{"d6-camera: the follower's camera, JPEG over DDS through d6-server (d6_video_up)"};
  std::string source = "synthetic", session = "s1", xml, json_path, log_level = "info";
  unsigned domain = 0;
  int width = 640, height = 480, quality = kDefaultJpegQuality;
  size_t max_bytes = 262144;
  double rate_hz = 30, duration_s = 0, retry_s = 1.0;
  bool insecure = false;
  int bad_every = 0;
  double wait_matched_s = 5.0;
  app.add_option("--wait-matched", wait_matched_s, "seconds to wait for the server's reader before capturing")
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--bad-every", bad_every, "fault injection: every Nth JPEG is cut in half (tests)")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--source", source, "synthetic, a V4L2 device (/dev/videoN) or a video file");
  app.add_option("--width", width, "frame width, px")->check(CLI::Range(160, 4096));
  app.add_option("--height", height, "frame height, px")->check(CLI::Range(120, 4096));
  app.add_option("--rate", rate_hz, "frames per second")->check(CLI::Range(0.5, 240.0));
  app.add_option("--quality", quality, "JPEG quality")->check(CLI::Range(1, 100));
  app.add_option("--max-bytes", max_bytes, "a JPEG larger than this is refused (counted)")
      ->check(CLI::Range(size_t{1000}, size_t{16000000}));
  app.add_option("--duration", duration_s, "seconds to run (0: until SIGINT/SIGTERM)")->check(CLI::Range(0.0, 86400.0));
  app.add_option("--retry-period", retry_s, "seconds between attempts to reopen a failed camera")
      ->check(CLI::Range(0.05, 60.0));
  app.add_option("--session", session, "session name");
  app.add_option("--xml", xml, "the follower's Cyclone XML (scripts/pki)");
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0u, 230u));
  app.add_flag("--insecure", insecure, "no DDS Security (closed lab LAN only)");
  app.add_option("--json", json_path, "write the counters here at exit");
  app.add_option("--log-level", log_level, "trace..error");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    return app.exit(e) == 0 ? d6::rt::kExitOk : d6::rt::kExitUsage;
  }
  d6::rt::init_logging("d6-camera", log_level);
  d6::rt::install_stop_handlers();
  nlohmann::json out;
  std::unique_ptr<VideoSender> tx;
  try {
    tx = std::make_unique<VideoSender>(LinkOptions{domain, xml, insecure, session});
  } catch (const std::exception &e) {
    spdlog::error("reason=\"{}\"", e.what());
    out["error"] = e.what();
    if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
    return d6::rt::kExitFailure;
  }
  if (insecure) spdlog::warn("INSECURE: DDS Security is off (--insecure): use only on a closed lab LAN");
  spdlog::info("source={} {}x{} at {} Hz quality={} session={} domain={}", source, width, height, rate_hz, quality,
               session, domain);

  if (!tx->wait_matched(static_cast<int64_t>(wait_matched_s * 1e9)))
    spdlog::warn("no server matched d6_video_up within {} s: capturing anyway", wait_matched_s);
  Source src(source, width, height, rate_hz);
  uint64_t captured = 0, sent = 0, refused_oversize = 0, encode_fail = 0, camera_lost = 0, reopened = 0,
           skipped_ticks = 0, bytes = 0;
  std::vector<double> encode_ms;
  bool open = false;
  std::string why = src.open();
  if (why.empty()) {
    open = true;
  } else {
    spdlog::error("camera: {}; retrying every {} s", why, retry_s);
    ++camera_lost;
  }
  const int64_t period = static_cast<int64_t>(1e9 / rate_hz);
  const int64_t t0 = d6::rt::now_ns();
  const int64_t end = duration_s > 0 ? t0 + static_cast<int64_t>(duration_s * 1e9) : INT64_MAX;
  int64_t next = t0, retry_at = t0 + static_cast<int64_t>(retry_s * 1e9);
  uint32_t fn = 0;
  cv::Mat img;
  std::vector<uint8_t> jpg;
  while (!d6::rt::stop_requested()) {
    int64_t now = d6::rt::now_ns();
    if (now >= end) break;
    if (now < next) {
      std::this_thread::sleep_for(std::chrono::nanoseconds(std::min(next - now, end - now)));
      continue;
    }
    // Late by more than a period: skip the missed ticks (no burst of old frames).
    if (now - next >= period) {
      skipped_ticks += static_cast<uint64_t>((now - next) / period);
      next += (now - next) / period * period;
    }
    next += period;
    if (!open) {
      if (now < retry_at) continue;
      why = src.open();
      retry_at = now + static_cast<int64_t>(retry_s * 1e9);
      if (!why.empty()) continue;
      open = true;
      ++reopened;
      spdlog::info("camera: reopened '{}'", source);
    }
    int64_t t_cap = 0;
    why = src.read(fn + 1, img, t_cap);
    if (!why.empty()) {
      spdlog::error("camera: {}; retrying every {} s", why, retry_s);
      ++camera_lost;
      open = false;
      retry_at = d6::rt::now_ns() + static_cast<int64_t>(retry_s * 1e9);
      continue;
    }
    ++fn;
    ++captured;
    const int64_t e0 = d6::rt::now_ns();
    if (!encode_jpeg(img, quality, jpg)) {
      ++encode_fail;
      continue;
    }
    encode_ms.push_back(static_cast<double>(d6::rt::now_ns() - e0) / 1e6);
    if (jpg.size() > max_bytes) {
      if (refused_oversize++ % 30 == 0)
        spdlog::warn("frame {} is {} bytes, above --max-bytes {}: refused ({} so far)", fn, jpg.size(), max_bytes,
                     refused_oversize);
      continue;
    }
    if (bad_every > 0 && fn % static_cast<uint32_t>(bad_every) == 0) jpg.resize(jpg.size() / 2);
    Frame f;
    f.session = session;
    f.frame_number = fn;
    f.capture_time_ns = t_cap;
    f.width_px = width;
    f.height_px = height;
    f.jpeg.swap(jpg);
    if (tx->send(f)) {
      ++sent;
      bytes += f.jpeg.size();
    }
    jpg.swap(f.jpeg);
  }
  const double run_s = static_cast<double>(d6::rt::now_ns() - t0) / 1e9;
  out["source"] = source;
  out["captured"] = captured;
  out["sent"] = sent;
  out["refused_oversize"] = refused_oversize;
  out["encode_failed"] = encode_fail;
  out["write_errors"] = tx->write_errors();
  out["camera_lost"] = camera_lost;
  out["reopened"] = reopened;
  out["skipped_ticks"] = skipped_ticks;
  out["bytes"] = bytes;
  out["run_s"] = run_s;
  out["kbit_per_s"] = run_s > 0 ? static_cast<double>(bytes) * 8.0 / 1000.0 / run_s : 0.0;
  out["encode_ms_p50"] = median(encode_ms);
  spdlog::info("captured={} sent={} refused_oversize={} camera_lost={} reopened={} kbit/s={:.0f}", captured, sent,
               refused_oversize, camera_lost, reopened, out["kbit_per_s"].get<double>());
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
  return d6::rt::kExitOk;
}

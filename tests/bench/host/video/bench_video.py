#!/usr/bin/env python3
"""Video relay figures: d6-camera (synthetic, 640x480 at 30 Hz, JPEG q80) ->
d6-server (secured) -> d6-view --headless, on loopback (DDS domains 210-211).

Usage: bench_video.py BIN_DIR WORKDIR
Glass-to-glass latency is what d6-view reads from the pixels it shows (the
timecode against CLOCK_MONOTONIC after the frame is shown). Prints
`video_<name>: value unit` lines. Run lengths: D6_VIDEO_BENCH_LOCAL_S (20)
and D6_VIDEO_BENCH_POOR_S (60).
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TESTS = os.path.abspath(os.path.join(HERE, "..", "..", ".."))  # tests/bench/host/video -> tests
sys.path.insert(0, os.path.join(TESTS, "integration", "video"))
sys.path.insert(0, os.path.join(TESTS, "integration", "dds"))
import dds_test  # noqa: E402
import video_test  # noqa: E402

POOR_DELAY_MS = 120.0  # host/netem Table I "poor": mean one-way delay


def quantile(v, q):
    v = sorted(v)
    return v[min(len(v) - 1, int(q * len(v)))] if v else float("nan")


def run(bin_dir, work, domain, seconds, net):
    dds_test.BIN = video_test.BIN = bin_dir
    h = video_test.VideoHarness(work, domain)
    try:
        pki = h.pki()
        h.server(os.path.join(pki, "server/cyclone.xml"), extra=["--net", net])
        for role in ("leader", "follower"):
            h.peer(role, role, os.path.join(pki, f"{role}.s1/cyclone.xml"),
                   extra=["--duration", str(seconds + 6), "--rate", "50", "--linger", "0.2"])
        h.wait_paired()
        v = h.view("view", pki, ["--headless", "--duration", str(seconds + 2)])
        c = h.camera("camera", pki, ["--duration", str(seconds), "--width", "640", "--height", "480",
                                     "--rate", "30"])
        h.wait(c, seconds + 30)
        h.wait(v, seconds + 30)
        return h.result("camera"), h.result("view")
    finally:
        h.cleanup()


def main():
    bin_dir, work = sys.argv[1], sys.argv[2]
    local_s = float(os.environ.get("D6_VIDEO_BENCH_LOCAL_S", "20"))
    poor_s = float(os.environ.get("D6_VIDEO_BENCH_POOR_S", "60"))
    cam, view = run(bin_dir, os.path.join(work, "local"), 210, local_s, "local")
    lat = view["latency_ms"]
    local_p50 = quantile(lat, 0.5)
    print(f"video_run_local_s: {local_s:.0f} s (640x480 at 30 Hz, JPEG q80, secured, 1 run)")
    print(f"video_glass_to_glass_p50_ms: {local_p50:.1f} ms ({len(lat)} frames)")
    print(f"video_glass_to_glass_p99_ms: {quantile(lat, 0.99):.1f} ms (goal <= 50)")
    print(f"video_frames_shown: {view['shown']} frames")
    print(f"video_frames_captured: {cam['captured']} frames")
    print(f"video_shown_per_captured_pct: {100.0 * view['shown'] / max(1, cam['captured']):.1f} %")
    print(f"video_bandwidth_kbit_s: {cam['kbit_per_s']:.0f} kbit/s")
    print(f"video_encode_ms: {cam['encode_ms_p50']:.2f} ms (median per frame)")
    print(f"video_decode_ms: {view['decode_ms_p50']:.2f} ms (median per frame)")
    cam, view = run(bin_dir, os.path.join(work, "poor"), 211, poor_s, "poor")
    lat, t = view["latency_ms"], view["latency_t_s"]
    t0 = t[0] if t else 0.0
    first = [x for x, ts in zip(lat, t) if ts - t0 < 10.0]
    last = [x for x, ts in zip(lat, t) if ts >= t[-1] - 10.0] if t else []
    p99f, p99l = quantile(first, 0.99), quantile(last, 0.99)
    print(f"video_run_poor_s: {poor_s:.0f} s (net poor: {POOR_DELAY_MS:.0f} ms mean delay, 40 ms jitter, 1 % loss)")
    print(f"video_poor_p50_ms: {quantile(lat, 0.5):.1f} ms (emulated delay + local p50 = "
          f"{POOR_DELAY_MS + local_p50:.1f})")
    print(f"video_poor_p99_ms: {quantile(lat, 0.99):.1f} ms")
    print(f"video_poor_p99_first10s_ms: {p99f:.1f} ms")
    print(f"video_poor_p99_last10s_ms: {p99l:.1f} ms")
    print(f"video_poor_p99_last_vs_first_pct: {100.0 * (p99l - p99f) / p99f:+.1f} % (goal within 10)")
    print(f"video_poor_shown_per_captured_pct: {100.0 * view['shown'] / max(1, cam['captured']):.1f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())

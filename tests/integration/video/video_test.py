#!/usr/bin/env python3
"""Integration tests of the video relay: d6-camera -> d6-server -> d6-view.

Usage: video_test.py CASE WORKDIR DOMAIN
Each case makes its own PKI (scripts/pki) in WORKDIR, runs d6-server, the two
teleop sides (d6-teleop-peer: the session must be active for the server to
relay), d6-camera and d6-view on its own DDS domain id, bounds every wait and
stops what it started by PID.
  relay      secured, 640x480 at 30 Hz: frames shown, latency read from the
             shown pixels, the server's AVI and its frame records; the AVI
             played back as a file camera ends, is reported and reopened
  corrupt    every 5th JPEG cut in half: dropped and counted, the rest shown
  no_video   the camera stops for 1.2 s: "no video" within 0.5 s, recovery
  oversize   --max-bytes below any frame: every frame refused and counted
  window     a real d6-view window under Xvfb: a screenshot (xwd -> PNG) has
             the timecode (decoded from the screenshot) and the overlay text
"""
import json
import os
import shutil
import signal
import struct
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "dds"))
from dds_test import Fail, Harness, check, read_lcm_log  # noqa: E402

BIN = os.environ.get("D6_BIN_DIR", "build/bin")
DIR_VIDEO = 3


class VideoHarness(Harness):
    def sides(self, pki, duration):
        """Server plus the two teleop sides, streaming for `duration` s."""
        self.server(os.path.join(pki, "server/cyclone.xml"))
        for role in ("leader", "follower"):
            self.peer(role, role, os.path.join(pki, f"{role}.s1/cyclone.xml"),
                      extra=["--duration", str(duration), "--rate", "50", "--linger", "0.2"])

    def camera(self, name, pki, extra=(), env=None):
        argv = [os.path.join(BIN, "d6-camera"), "--domain", str(self.domain), "--session", "s1",
                "--xml", os.path.join(pki, "follower.s1/cyclone.xml"), "--json", self.json_path(name)]
        if env is None:
            return self.start(name, argv + list(extra))
        log = open(os.path.join(self.work, name + ".log"), "w")
        p = subprocess.Popen(argv + list(extra), stdout=log, stderr=subprocess.STDOUT, env=env)
        p.name = name
        self.procs.append(p)
        return p

    def view(self, name, pki, extra=(), env=None):
        argv = [os.path.join(BIN, "d6-view"), "--domain", str(self.domain), "--session", "s1",
                "--xml", os.path.join(pki, "leader.s1/cyclone.xml"), "--json", self.json_path(name)]
        log = open(os.path.join(self.work, name + ".log"), "w")
        p = subprocess.Popen(argv + list(extra), stdout=log, stderr=subprocess.STDOUT, env=env)
        p.name = name
        self.procs.append(p)
        return p

    def wait_paired(self, timeout=15):
        t_end = time.monotonic() + timeout
        while time.monotonic() < t_end:
            if "state=active" in self.log("server"):
                return
            time.sleep(0.1)
        raise Fail("the session did not become active")


def video_records(path):
    recs, _, _ = read_lcm_log(path)
    out = []
    for ch, buf, _ in recs:
        if ch != "SERVER_RELAY":
            continue
        i = 8
        n, = struct.unpack(">i", buf[i:i + 4])
        i += 4 + n
        direction, outcome = struct.unpack(">bb", buf[i:i + 2])
        i += 2
        seq, src, rx, fwd = struct.unpack(">qqqq", buf[i:i + 32])
        if direction == DIR_VIDEO:
            out.append((outcome, seq, src, rx, fwd))
    return out


def case_relay(h, pki):
    h.sides(pki, 9)
    h.wait_paired()
    v = h.view("view", pki, ["--headless", "--out", os.path.join(h.work, "shown.avi"), "--duration", "6",
                             "--snapshot", os.path.join(h.work, "shown.png")])
    time.sleep(0.5)
    c = h.camera("camera", pki, ["--duration", "4"])
    h.wait(c, 20)
    h.wait(v, 20)
    cam, view = h.result("camera"), h.result("view")
    print(f"camera {cam['captured']} captured {cam['sent']} sent; view {view['shown']} shown, "
          f"latency p50 {view['latency_ms_p50']:.1f} p99 {view['latency_ms_p99']:.1f} ms, "
          f"{view['kbit_per_s']:.0f} kbit/s")
    check(cam["captured"] >= 100, "the camera captured about 30 frames a second for 4 s")
    check(view["shown"] >= 0.8 * cam["sent"], "at least 80 % of the sent frames were shown")
    check(view["corrupt"] == 0 and view["no_timecode"] == 0, "no corrupt frame, every shown frame had its timecode")
    check(len(view["latency_ms"]) == view["shown"], "a latency for every shown frame")
    check(0 < view["latency_ms_p50"] < 200, "latency read from the pixels is positive and bounded")
    check(os.path.getsize(os.path.join(h.work, "shown.avi")) > 10000, "--headless wrote the shown frames")
    with open(os.path.join(h.work, "shown.png"), "rb") as fh:
        png = fh.read()
    check(png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10000, "--snapshot wrote the last shown frame as a PNG")
    h.stop(h.procs[0])
    recs = video_records(os.path.join(h.work, "sessions", "s1.lcmlog"))
    fwd = [r for r in recs if r[0] == 0]
    check(len(fwd) >= 0.9 * cam["sent"], f"the log has a forwarded record per frame ({len(fwd)})")
    check(all(r[4] >= r[3] > 0 for r in fwd), "each record has its receive and forward times")
    avi = os.path.join(h.work, "sessions", "s1.avi")
    check(os.path.exists(avi), "the server recorded the session's video")
    with open(avi, "rb") as f:
        head = f.read(12)
    check(head[:4] == b"RIFF" and head[8:12] == b"AVI ", "the recording is an AVI")
    # The recording as a file camera: it ends, is reported, reopened.
    c2 = h.camera("file_camera", pki, ["--source", avi, "--duration", str(len(fwd) / 30.0 + 1.5),
                                       "--retry-period", "0.3"])
    h.wait(c2, 30)
    fc = h.result("file_camera")
    check(fc["captured"] >= 0.9 * len(fwd), f"the file camera read the recording ({fc['captured']} frames)")
    check(fc["camera_lost"] >= 1 and fc["reopened"] >= 1, "file end reported and the file reopened")
    check("file ended" in h.log("file_camera"), "the camera says why")
    # OpenCV's VideoCapture leaks what its backend probing allocated when a file
    # cannot be opened (inside libopencv, not ours): no leak check for this one.
    no_leaks = dict(os.environ, ASAN_OPTIONS=os.environ.get("ASAN_OPTIONS", "") + ":detect_leaks=0")
    c3 = h.camera("no_camera", pki, ["--source", os.path.join(h.work, "absent.avi"), "--duration", "1",
                                     "--retry-period", "0.2"], env=no_leaks)
    check(h.wait(c3, 10) == 0, "a camera that cannot open keeps retrying and exits cleanly")
    check(h.result("no_camera")["camera_lost"] >= 1 and "cannot open" in h.log("no_camera"),
          "an absent camera is reported")


def case_corrupt(h, pki):
    h.sides(pki, 7)
    h.wait_paired()
    v = h.view("view", pki, ["--headless", "--duration", "4"])
    time.sleep(0.3)
    c = h.camera("camera", pki, ["--duration", "3", "--bad-every", "5"])
    h.wait(c, 20)
    h.wait(v, 20)
    cam, view = h.result("camera"), h.result("view")
    check(view["corrupt"] >= 0.1 * cam["sent"], f"cut JPEGs dropped and counted ({view['corrupt']})")
    check(view["shown"] >= 0.5 * cam["sent"], f"the good frames shown ({view['shown']})")
    check(view["no_timecode"] == 0, "no shown frame without its timecode")
    check("dropped: no JPEG end marker" in h.log("view"), "the viewer says why")


def case_no_video(h, pki):
    h.sides(pki, 16)
    h.wait_paired()
    v = h.view("view", pki, ["--headless", "--duration", "12"])
    time.sleep(0.3)
    h.wait(h.camera("camera1", pki, ["--duration", "2"]), 20)
    time.sleep(1.2)
    h.wait(h.camera("camera2", pki, ["--duration", "2"]), 20)
    h.wait(v, 20)
    view = h.result("view")
    ev = [e["event"] for e in view["events"]]
    print("events:", view["events"], "no-video after", view["no_video_delay_s"])
    # Before the first camera, the gap between the cameras, after the second.
    check(ev[:4] == ["no video", "video back", "no video", "video back"], "no video, back, no video, back")
    check(all(d <= 0.5 for d in view["no_video_delay_s"]), "no video said within 0.5 s of the last frame")
    cams = h.result("camera1")["sent"] + h.result("camera2")["sent"]
    check(view["shown"] >= 0.8 * cams, f"frames of both cameras shown ({view['shown']} of {cams})")


def case_oversize(h, pki):
    h.sides(pki, 5)
    h.wait_paired()
    c = h.camera("camera", pki, ["--duration", "1.5", "--max-bytes", "1000"])
    h.wait(c, 20)
    cam = h.result("camera")
    check(cam["captured"] > 20 and cam["refused_oversize"] == cam["captured"] and cam["sent"] == 0,
          "every frame above --max-bytes refused and counted")
    check("above --max-bytes" in h.log("camera"), "the camera says why")


def ppm_pixels(path):
    with open(path, "rb") as f:
        data = f.read()
    parts, i = [], 0
    while len(parts) < 4:
        while data[i:i + 1].isspace() or data[i:i + 1] == b"#":
            if data[i:i + 1] == b"#":
                i = data.index(b"\n", i)
            i += 1
        j = i
        while not data[j:j + 1].isspace():
            j += 1
        parts.append(data[i:j])
        i = j
    w, h = int(parts[1]), int(parts[2])
    return w, h, data[i + 1:i + 1 + 3 * w * h]


def case_window(h, pki):
    for tool in ("Xvfb", "xwd", "convert"):
        if not shutil.which(tool):
            print(f"skipped: {tool} is not installed (scripts/setup installs xvfb, x11-apps, imagemagick)")
            sys.exit(77)
    r, w = os.pipe()
    xvfb = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", "1280x1024x24", "-nolisten", "tcp"],
                            pass_fds=(w,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    xvfb.name = "Xvfb"
    h.procs.append(xvfb)
    os.close(w)
    with os.fdopen(r) as f:
        disp = f.readline().strip()
    check(disp.isdigit(), f"Xvfb started on display :{disp}")
    env = dict(os.environ, DISPLAY=":" + disp, XDG_RUNTIME_DIR=os.path.join(h.work, "xdg"), QT_QPA_PLATFORM="xcb")
    os.makedirs(env["XDG_RUNTIME_DIR"], mode=0o700, exist_ok=True)
    # Qt and fontconfig keep caches until exit: not this code's leaks.
    env["ASAN_OPTIONS"] = env.get("ASAN_OPTIONS", "") + ":detect_leaks=0"
    h.sides(pki, 12)
    h.wait_paired()
    v = h.view("view", pki, ["--duration", "8"], env=env)
    time.sleep(0.5)
    c = h.camera("camera", pki, ["--duration", "6"])
    time.sleep(4.0)
    shot = os.path.join(h.work, "screenshot")
    subprocess.run(["xwd", "-root", "-display", ":" + disp, "-out", shot + ".xwd"], check=True, timeout=20)
    subprocess.run(["convert", shot + ".xwd", shot + ".png"], check=True, timeout=30)
    subprocess.run(["convert", shot + ".png", "-strip", "-depth", "8", "ppm:" + shot + ".ppm"], check=True,
                   timeout=30)
    h.wait(c, 20)
    h.wait(v, 20)
    dec = subprocess.run([os.path.join(BIN, "d6-timecode"), shot + ".png", "--search", "900", "120", "--cell", "8"],
                         capture_output=True, text=True, timeout=60)
    print("d6-timecode:", dec.stdout.strip())
    check(dec.returncode == 0 and dec.stdout.startswith("frame "), "the timecode decodes from the screenshot")
    x, y = (int(t) for t in dec.stdout.split()[-2:])
    wpx, hpx, px = ppm_pixels(shot + ".ppm")
    green = 0
    for yy in range(y + 480, min(hpx, y + 480 + 56)):
        row = px[3 * wpx * yy:3 * wpx * (yy + 1)]
        for xx in range(x, min(wpx, x + 640)):
            if row[3 * xx:3 * xx + 3] == b"\x00\xff\x00":
                green += 1
    check(green > 200, f"the overlay's text is under the picture ({green} text pixels)")
    view = h.result("view")
    check(view["shown"] > 100, f"the window showed the frames ({view['shown']})")
    h.stop(xvfb)


def main():
    case, work, domain = sys.argv[1], sys.argv[2], int(sys.argv[3])
    if not shutil.which("openssl"):
        print("skipped: openssl is needed for the PKI")
        return 77
    shutil.rmtree(work, ignore_errors=True)
    h = VideoHarness(work, domain)
    try:
        pki = h.pki()
        globals()["case_" + case](h, pki)
    except Fail as e:
        print(f"FAIL: {e}")
        for p in h.procs:
            try:
                print(f"--- {p.name}.log ---\n" + h.log(p.name)[-3000:])
            except (OSError, AttributeError):
                pass
        return 1
    finally:
        h.cleanup()
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())

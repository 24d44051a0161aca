#!/usr/bin/env python3
"""Integration tests of teleop over DDS through d6-server on loopback.

Usage: dds_test.py CASE WORKDIR DOMAIN
Each case makes its own PKI (scripts/pki) in WORKDIR, runs d6-server and
d6-teleop-peer processes on its own DDS domain id (so parallel tests never
hear each other), bounds every wait, and stops what it started by PID.
"""
import json
import os
import signal
import struct
import subprocess
import sys
import time

BIN = os.environ.get("D6_BIN_DIR", "build/bin")
SRC = os.environ.get("D6_SOURCE_DIR", ".")


class Fail(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Fail(what)
    print(f"ok: {what}")


class Harness:
    def __init__(self, work, domain):
        self.work = work
        self.domain = domain
        self.procs = []
        os.makedirs(work, exist_ok=True)

    def pki(self, out="pki", extra=()):
        d = os.path.join(self.work, out)
        subprocess.run([os.path.join(SRC, "scripts/pki"), "--out", d, "--sessions", "s1,s2", *extra],
                       check=True, stdout=subprocess.DEVNULL, timeout=60)
        return d

    def start(self, name, argv):
        log = open(os.path.join(self.work, name + ".log"), "w")
        p = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT)
        p.name = name
        self.procs.append(p)
        return p

    def server(self, xml=None, name="server", extra=()):
        argv = [os.path.join(BIN, "d6-server"), "--domain", str(self.domain), "--no-realtime",
                "--storage", os.path.join(self.work, "sessions")]
        argv += ["--xml", xml] if xml else ["--insecure"]
        return self.start(name, argv + list(extra))

    def peer(self, name, role, xml, session="s1", extra=()):
        argv = [os.path.join(BIN, "d6-teleop-peer"), "--role", role, "--session", session, "--domain",
                str(self.domain), "--json", self.json_path(name)]
        argv += ["--xml", xml] if xml else ["--insecure"]
        return self.start(name, argv + list(extra))

    def json_path(self, name):
        return os.path.join(self.work, name + ".json")

    def result(self, name):
        with open(self.json_path(name)) as f:
            return json.load(f)

    def wait(self, p, timeout):
        try:
            return p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            raise Fail(f"{p.name} did not finish within {timeout} s")

    def stop(self, p, sig=signal.SIGTERM, timeout=5):
        if p.poll() is None:
            p.send_signal(sig)
            try:
                p.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=5)
        return p.returncode

    def cleanup(self):
        for p in self.procs:
            if p.poll() is None:
                p.kill()
                p.wait(timeout=5)

    def log(self, name):
        with open(os.path.join(self.work, name + ".log")) as f:
            return f.read()


def read_lcm_log(path):
    """Complete records of an LCM log file (the reader stops at a cut record)."""
    out = []
    with open(path, "rb") as f:
        data = f.read()
    i = 0
    while i + 28 <= len(data):
        sync, num, ts, clen, dlen = struct.unpack(">IqqII", data[i:i + 28])
        if sync != 0xEDA1DA01 or i + 28 + clen + dlen > len(data):
            break
        ch = data[i + 28:i + 28 + clen].decode()
        out.append((ch, data[i + 28 + clen:i + 28 + clen + dlen], ts))
        i += 28 + clen + dlen
    return out, i, len(data)


def decode_relay(buf):
    """d6lcm.server_relay_t after its 8-byte fingerprint."""
    i = 8
    n, = struct.unpack(">i", buf[i:i + 4])
    session = buf[i + 4:i + 4 + n - 1].decode()
    i += 4 + n
    direction, outcome = struct.unpack(">bb", buf[i:i + 2])
    i += 2
    seq, src, rx, fwd = struct.unpack(">qqqq", buf[i:i + 32])
    return dict(session=session, direction=direction, outcome=outcome, seq=seq, src=src, rx=rx, fwd=fwd)


STREAM = ["--rate", "50", "--duration", "3", "--wait-paired", "20"]


def case_relay(h):
    """Round trip through the secured server, two sessions at once, and --insecure."""
    pki = h.pki()
    srv = h.server(f"{pki}/server/cyclone.xml")
    peers = []
    for s in ("s1", "s2"):
        peers.append(h.peer(f"leader-{s}", "leader", f"{pki}/leader.{s}/cyclone.xml", s, STREAM))
        peers.append(h.peer(f"follower-{s}", "follower", f"{pki}/follower.{s}/cyclone.xml", s, STREAM))
    for p in peers:
        check(h.wait(p, 60) == 0, f"{p.name} exits 0")
    check(h.stop(srv) == 0, "server stops cleanly on SIGTERM")
    for s in ("s1", "s2"):
        L, F = h.result(f"leader-{s}"), h.result(f"follower-{s}")
        check(L["paired_after_s"] >= 0 and F["paired_after_s"] >= 0, f"{s}: both sides paired")
        check(F["rx"]["accepted"] >= 0.9 * L["sent"] and F["rx"]["invalid"] == 0,
              f"{s}: follower accepted {F['rx']['accepted']} of {L['sent']} setpoints")
        check(L["rx"]["accepted"] >= 0.9 * F["sent"], f"{s}: leader accepted {L['rx']['accepted']} of {F['sent']} feedback")
        recs, _, _ = read_lcm_log(os.path.join(h.work, "sessions", f"{s}.lcmlog"))
        relays = [decode_relay(b) for ch, b, _ in recs if ch == "SERVER_RELAY"]
        fwd = [r for r in relays if r["outcome"] == 0]
        check(all(r["session"] == s for r in relays), f"{s}: its log holds only its own session")
        fwd_seqs = {r["seq"] for r in fwd if r["direction"] == 1}
        check(F["rx"]["received"] <= len(fwd_seqs) <= L["sent"],
              f"{s}: the log has every forwarded setpoint ({len(fwd_seqs)}; follower received {F['rx']['received']})")
        check(all(r["fwd"] >= r["rx"] > 0 for r in fwd), f"{s}: forwarded records carry receive <= forward times")
        check(sum(1 for ch, _, _ in recs if ch == "TELEOP_SETPOINT") == len([r for r in fwd if r["direction"] == 1]),
              f"{s}: the content of every forwarded setpoint is logged")
    # The same without security, on a closed lab LAN.
    srv = h.server(None, "server-insecure")
    lp = h.peer("leader-insecure", "leader", None, "s1", STREAM)
    fp = h.peer("follower-insecure", "follower", None, "s1", STREAM)
    check(h.wait(lp, 60) == 0 and h.wait(fp, 60) == 0, "insecure peers exit 0")
    h.stop(srv)
    check("INSECURE" in h.log("server-insecure"), "--insecure says so at start")
    F = h.result("follower-insecure")
    check(F["rx"]["accepted"] >= 0.9 * h.result("leader-insecure")["sent"], "insecure relay works")
    # Security is on by default: no XML and no --insecure is refused.
    p = subprocess.run([os.path.join(BIN, "d6-server"), "--domain", str(h.domain), "--storage", ""],
                       capture_output=True, text=True, timeout=30)
    check(p.returncode == 2 and "Security is on by default" in p.stderr, "server without security config refused (exit 2)")


def case_unauthenticated(h):
    """An unauthenticated participant and one from another CA receive nothing and move nothing."""
    pki = h.pki()
    other = h.pki("other-ca")
    srv = h.server(f"{pki}/server/cyclone.xml")
    long = ["--rate", "50", "--duration", "4", "--wait-paired", "20"]
    lp = h.peer("leader", "leader", f"{pki}/leader.s1/cyclone.xml", "s1", long)
    fp = h.peer("follower", "follower", f"{pki}/follower.s1/cyclone.xml", "s1", long)
    rogue = ["--no-wait", "--rate", "50", "--duration", "6"]
    r1 = h.peer("rogue-insecure-follower", "follower", None, "s1", rogue)
    r2 = h.peer("rogue-otherca-follower", "follower", f"{other}/follower.s1/cyclone.xml", "s1", rogue)
    # Session s2 has only a genuine follower; rogue leaders try to move it.
    f2 = h.peer("follower-s2", "follower", f"{pki}/follower.s2/cyclone.xml", "s2", rogue)
    r3 = h.peer("rogue-insecure-leader", "leader", None, "s2", rogue)
    r4 = h.peer("rogue-otherca-leader", "leader", f"{other}/leader.s2/cyclone.xml", "s2", rogue)
    for p in (lp, fp, r1, r2, f2, r3, r4):
        h.wait(p, 60)
    h.stop(srv)
    check(h.result("follower")["rx"]["accepted"] > 100, "the genuine follower receives setpoints")
    for n in ("rogue-insecure-follower", "rogue-otherca-follower"):
        R = h.result(n)
        check(R["raw"]["unique"] == 0 and not R["session_view"]["have_status"], f"{n} receives no sample")
    check(h.result("follower-s2")["raw"]["unique"] == 0, "rogue leaders (unauthenticated, other CA) move nothing")
    check(h.result("rogue-otherca-leader")["sent"] > 0, "the rogue leaders did send")


def case_permissions(h):
    """A leader identity may not publish feedback, nor act in another session."""
    pki = h.pki()
    p = h.peer("leader-foreign", "leader", f"{pki}/leader.s1/cyclone.xml", "s1",
               ["--try-foreign", "--no-wait", "--duration", "0", "--linger", "0"])
    check(h.wait(p, 60) == 0, "the leader peer runs")
    check(h.result("leader-foreign")["foreign_writer"] != "created",
          f"a leader's feedback writer is refused: {h.result('leader-foreign')['foreign_writer']}")
    p = h.peer("follower-foreign", "follower", f"{pki}/follower.s1/cyclone.xml", "s1",
               ["--try-foreign", "--no-wait", "--duration", "0", "--linger", "0"])
    h.wait(p, 60)
    check(h.result("follower-foreign")["foreign_writer"] != "created", "a follower's setpoint writer is refused")
    p = h.peer("leader-other-session", "leader", f"{pki}/leader.s1/cyclone.xml", "s2",
               ["--no-wait", "--duration", "0", "--linger", "0"])
    check(h.wait(p, 60) == 1 and "security" in h.result("leader-other-session").get("error", "").lower(),
          f"leader.s1 refused in session s2: {h.result('leader-other-session').get('error')}")


def case_expired(h):
    """An expired certificate is refused."""
    pki = h.pki(extra=["--expired"])
    p = h.peer("leader-expired", "leader", f"{pki}/leader.s1-expired/cyclone.xml", "s1",
               ["--no-wait", "--duration", "1"])
    check(h.wait(p, 60) == 1, "the participant with an expired certificate is refused (exit 1)")
    check("refused" in h.result("leader-expired")["error"], h.result("leader-expired")["error"])


def case_second_leader(h):
    """A second leader for a taken session is refused and told why; its setpoints go nowhere."""
    pki = h.pki()
    srv = h.server(f"{pki}/server/cyclone.xml")
    xml = f"{pki}/leader.s1/cyclone.xml"
    lp = h.peer("leader", "leader", xml, "s1", ["--duration", "6", "--wait-paired", "20"])
    fp = h.peer("follower", "follower", f"{pki}/follower.s1/cyclone.xml", "s1", ["--duration", "6", "--wait-paired", "20"])
    deadline = time.time() + 30
    while time.time() < deadline and "session state=1 paired=true" not in h.log("leader"):
        time.sleep(0.1)
    check("paired=true" in h.log("leader"), "the first leader is paired")
    l2 = h.peer("leader2", "leader", xml, "s1", ["--wait-paired", "3", "--duration", "1"])
    for p in (l2, lp, fp):
        h.wait(p, 60)
    h.stop(srv)
    L2 = h.result("leader2")
    check(L2["paired_after_s"] < 0 and L2["session_view"]["have_reply"] and not L2["session_view"]["accepted"],
          "the second leader is refused")
    check("already has a leader" in L2["session_view"]["reply_reason"], f"and told why: {L2['session_view']['reply_reason']}")
    recs, _, _ = read_lcm_log(os.path.join(h.work, "sessions", "s1.lcmlog"))
    unpaired = [r for r in (decode_relay(b) for ch, b, _ in recs if ch == "SERVER_RELAY") if r["outcome"] == 5]
    check(len(unpaired) > 10, f"its setpoints are dropped as unpaired ({len(unpaired)})")
    check(h.result("follower")["rx"]["stale_seq"] == 0, "the follower never saw a second seq stream")


def case_silent_side(h):
    """A side silent past the timeout ends its part and the other side is told."""
    pki = h.pki()
    srv = h.server(f"{pki}/server/cyclone.xml", extra=["--set", "session.side_timeout_s=0.5"])
    lp = h.peer("leader", "leader", f"{pki}/leader.s1/cyclone.xml", "s1", ["--duration", "1.5", "--linger", "0"])
    fp = h.peer("follower", "follower", f"{pki}/follower.s1/cyclone.xml", "s1", ["--duration", "4", "--wait-paired", "20"])
    h.wait(lp, 60)
    h.wait(fp, 60)
    h.stop(srv)
    F = h.result("follower")
    check(any("leader silent" in r for r in F["status_reasons"]), f"the follower is told: {F['status_reasons']}")
    check(F["session_view"]["state"] == 0 and not F["session_view"]["paired"], "the session waits for a leader")


def case_validation(h):
    """Invalid, late and duplicate samples are dropped and counted by the server; none reaches the other side."""
    pki = h.pki()
    srv = h.server(f"{pki}/server/cyclone.xml")
    lp = h.peer("leader", "leader", f"{pki}/leader.s1/cyclone.xml", "s1", STREAM + ["--bad", "nan"])
    fp = h.peer("follower", "follower", f"{pki}/follower.s1/cyclone.xml", "s1", STREAM + ["--bad", "old"])
    l2 = h.peer("leader-s2", "leader", f"{pki}/leader.s2/cyclone.xml", "s2", STREAM + ["--bad", "range"])
    f2 = h.peer("follower-s2", "follower", f"{pki}/follower.s2/cyclone.xml", "s2", STREAM + ["--bad", "dup"])
    for p in (lp, fp, l2, f2):
        check(h.wait(p, 60) == 0, f"{p.name} exits 0")
    h.stop(srv)
    for s, want in (("s1", {1: 2, 2: 3}), ("s2", {1: 2, 2: 4})):
        recs, _, _ = read_lcm_log(os.path.join(h.work, "sessions", f"{s}.lcmlog"))
        rel = [decode_relay(b) for ch, b, _ in recs if ch == "SERVER_RELAY"]
        for direction, outcome in want.items():
            bad = [r for r in rel if r["direction"] == direction and r["outcome"] == outcome]
            check(len(bad) >= 10, f"{s} direction {direction}: {len(bad)} dropped with outcome {outcome}")
            check(all(r["seq"] % 10 == 0 or outcome == 4 for r in bad), f"{s}: exactly the bad ones")
    for n in ("leader", "follower", "leader-s2", "follower-s2"):
        R = h.result(n)
        check(R["rx"]["invalid"] + R["rx"]["late"] + R["rx"]["stale_seq"] == 0 and R["rx"]["accepted"] > 100,
              f"{n}: nothing bad reached it ({R['rx']})")


def case_net_switch(h):
    """A session command switches the network emulation at run time."""
    pki = h.pki()
    srv = h.server(f"{pki}/server/cyclone.xml")
    lp = h.peer("leader", "leader", f"{pki}/leader.s1/cyclone.xml", "s1",
                ["--duration", "4", "--wait-paired", "20", "--command", "net:good", "--command-at", "1"])
    fp = h.peer("follower", "follower", f"{pki}/follower.s1/cyclone.xml", "s1", ["--duration", "4", "--wait-paired", "20"])
    h.wait(lp, 60)
    h.wait(fp, 60)
    h.stop(srv)
    F, L = h.result("follower"), h.result("leader")
    check(F["session_view"]["net"] == "good" and L["session_view"]["net"] == "good", "both sides see net=good")
    check(any("set to good by the leader" in r for r in F["status_reasons"]), "the status says who switched it")
    check(F["raw"]["delay_mean_ms"] > 10 and L["raw"]["delay_mean_ms"] > 10,
          f"delays grew (follower mean {F['raw']['delay_mean_ms']:.1f} ms)")


def case_storage_kill9(h):
    """The session log survives kill -9 of the server, losing at most 100 ms; a cut log reads up to the cut."""
    pki = h.pki()
    srv = h.server(f"{pki}/server/cyclone.xml")
    lp = h.peer("leader", "leader", f"{pki}/leader.s1/cyclone.xml", "s1", ["--duration", "8", "--wait-paired", "20"])
    fp = h.peer("follower", "follower", f"{pki}/follower.s1/cyclone.xml", "s1", ["--duration", "8", "--wait-paired", "20"])
    deadline = time.time() + 30
    while time.time() < deadline and "paired=true" not in h.log("follower"):
        time.sleep(0.1)
    time.sleep(2.0)
    t_kill = time.monotonic_ns()
    srv.kill()
    srv.wait(timeout=5)
    for p in (lp, fp):
        h.wait(p, 60)
    path = os.path.join(h.work, "sessions", "s1.lcmlog")
    recs, end, size = read_lcm_log(path)
    check(end == size, "the log after kill -9 ends on a record boundary or is complete")
    rel = [decode_relay(b) for ch, b, _ in recs if ch == "SERVER_RELAY"]
    last = max(r["fwd"] or r["rx"] for r in rel)
    check(len(rel) > 100, f"{len(rel)} relay records survived")
    check(t_kill - last <= 100_000_000, f"the last record is {(t_kill - last) / 1e6:.1f} ms before the kill (<= 100 ms)")
    # Cut the log in the middle of a record: everything before the cut reads.
    with open(path, "rb") as f:
        data = f.read()
    _, boundary, _ = read_lcm_log(path)
    cut = os.path.join(h.work, "cut.lcmlog")
    with open(cut, "wb") as f:
        f.write(data[:len(data) - 17])
    cut_recs, _, _ = read_lcm_log(cut)
    check(len(cut_recs) == len(recs) - 1, "a log cut mid-record reads every record before the cut")


def case_server_restart(h):
    """A server killed mid-session and restarted: the sides are re-paired and the streams resume."""
    pki = h.pki()
    srv = h.server(f"{pki}/server/cyclone.xml")
    run = ["--duration", "9", "--wait-paired", "20"]
    lp = h.peer("leader", "leader", f"{pki}/leader.s1/cyclone.xml", "s1", run)
    fp = h.peer("follower", "follower", f"{pki}/follower.s1/cyclone.xml", "s1", run)
    deadline = time.time() + 30
    while time.time() < deadline and "paired=true" not in h.log("follower"):
        time.sleep(0.1)
    time.sleep(1.5)
    srv.kill()
    srv.wait(timeout=5)
    time.sleep(1.0)
    t_restart = time.monotonic_ns()
    srv2 = h.server(f"{pki}/server/cyclone.xml", "server2")
    for p in (lp, fp):
        check(h.wait(p, 60) == 0, f"{p.name} exits 0")
    h.stop(srv2)
    recs, _, _ = read_lcm_log(os.path.join(h.work, "sessions", "s1.lcmlog"))
    rel = [decode_relay(b) for ch, b, _ in recs if ch == "SERVER_RELAY"]
    before = [r for r in rel if r["outcome"] == 0 and r["rx"] < t_restart]
    after = [r for r in rel if r["outcome"] == 0 and r["rx"] > t_restart]
    check(len(before) > 50 and len(after) > 100,
          f"relayed before the kill ({len(before)}) and after the restart ({len(after)}), in the same session log")
    check("session=s1 state=active" in h.log("server2"), "the restarted server pairs the session again")
    F = h.result("follower")
    check(F["session_view"]["paired"] and F["rx"]["stale_seq"] == 0 and F["rx"]["invalid"] == 0,
          "the follower is paired at the end, and nothing stale or invalid reached it")


CASES = {n[5:]: f for n, f in globals().items() if n.startswith("case_")}


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in CASES:
        print(f"usage: dds_test.py {{{'|'.join(CASES)}}} WORKDIR DOMAIN", file=sys.stderr)
        return 2
    import shutil
    if shutil.which("openssl") is None:
        print("SKIP: needs openssl for scripts/pki (apt-get install openssl)")
        return 77
    h = Harness(sys.argv[2], int(sys.argv[3]))
    shutil.rmtree(h.work, ignore_errors=True)
    os.makedirs(h.work)
    try:
        CASES[sys.argv[1]](h)
    except Fail as e:
        print(f"FAIL: {e}")
        for p in h.procs:
            print(f"--- {p.name}.log (tail)")
            print("\n".join(h.log(p.name).splitlines()[-15:]))
        return 1
    finally:
        h.cleanup()
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())

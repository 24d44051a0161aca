/// d6cat: prints the decoded live stream of a Delta6 sensor on a CAN port
/// (like candump, decoded) and sends it commands. See --help.
#include <signal.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "can/port.hpp"
#include "can/sensor_client.hpp"

namespace {

volatile sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

const char kUsage[] =
    "usage: d6cat --can URI [--node N] [commands] [--listen] [options]\n"
    "\n"
    "Prints decoded samples of one Delta6 sensor, one line each, until SIGINT,\n"
    "and/or sends it commands (in the order below) and waits for each ACK.\n"
    "\n"
    "  --can URI         socketcan:IFNAME or udp:[GROUP][:PORT] (default group\n"
    "                    239.255.6.6, port 7606)\n"
    "  --node N          sensor node id 0..15 (default 0)\n"
    "commands:\n"
    "  --tare            bias the wrench to zero at the current load\n"
    "  --clear-tare      remove the bias\n"
    "  --zero            store the current encoder angles as the neutral pose\n"
    "  --rate HZ         stream rate 1..10000 (SET_STREAM)\n"
    "  --content C       wrench | pose | raw | wrench+pose | all (any '+' list)\n"
    "  --layout L        classic | fd\n"
    "  --start / --stop  start or stop the stream\n"
    "  --reboot          reboot the sensor\n"
    "  --query           print the sensor's STATUS and INFO\n"
    "options:\n"
    "  --listen          print samples also after commands (default without commands)\n"
    "  --frames          print every decoded frame instead of assembled samples\n"
    "  --count N         stop after N samples (or frames with --frames)\n"
    "  --duration S      stop after S seconds\n"
    "  --timeout-ms MS   ACK timeout per command (default 200)\n"
    "  --quiet           no per-sample lines, only the summary\n"
    "  --help            this text\n"
    "\n"
    "Exit status 0 on success or SIGINT, 1 with a one-line reason on error, 2 on bad usage.\n"
    "A sensor whose INFO names another CAN protocol version is an error (its values\n"
    "would be decoded on the wrong scales); --frames only warns.\n";

[[noreturn]] void die(const std::string &why, int code = 1) {
  std::fprintf(stderr, "d6cat: %s\n", why.c_str());
  std::exit(code);
}

long parse_long(const char *opt, const char *v, long lo, long hi) {
  char *end = nullptr;
  errno = 0;
  const long x = std::strtol(v, &end, 10);
  if (errno != 0 || end == v || *end != '\0' || x < lo || x > hi) {
    die(std::string(opt) + ": expected an integer " + std::to_string(lo) + ".." +
            std::to_string(hi) + ", got '" + v + "'",
        2);
  }
  return x;
}

uint8_t parse_content(const std::string &s) {
  uint8_t c = 0;
  size_t pos = 0;
  while (pos <= s.size()) {
    const size_t end = s.find_first_of("+,", pos);
    const std::string w = s.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    if (w == "wrench")
      c |= D6_CAN_CONTENT_WRENCH;
    else if (w == "pose")
      c |= D6_CAN_CONTENT_POSE;
    else if (w == "raw")
      c |= D6_CAN_CONTENT_RAW;
    else if (w == "all")
      c |= D6_CAN_CONTENT_ALL;
    else
      die("--content: unknown part '" + w + "' (wrench, pose, raw, all)", 2);
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  return c;
}

std::string content_name(uint8_t c) {
  std::string s;
  if (c & D6_CAN_CONTENT_WRENCH) s += "wrench";
  if (c & D6_CAN_CONTENT_POSE) s += s.empty() ? "pose" : "+pose";
  if (c & D6_CAN_CONTENT_RAW) s += s.empty() ? "raw" : "+raw";
  return s.empty() ? "none" : s;
}

const char *type_name(d6_can_msg_type_t t) {
  switch (t) {
    case D6_CAN_MSG_COMMAND:
      return "COMMAND";
    case D6_CAN_MSG_ACK:
      return "ACK";
    case D6_CAN_MSG_FORCE:
      return "FORCE";
    case D6_CAN_MSG_MOMENT:
      return "MOMENT";
    case D6_CAN_MSG_POSITION:
      return "POSITION";
    case D6_CAN_MSG_ORIENTATION:
      return "ORIENTATION";
    case D6_CAN_MSG_RAW_A:
      return "RAW_A";
    case D6_CAN_MSG_RAW_B:
      return "RAW_B";
    case D6_CAN_MSG_FD_SAMPLE:
      return "FD_SAMPLE";
    case D6_CAN_MSG_FD_RAW:
      return "FD_RAW";
    case D6_CAN_MSG_STATUS:
      return "STATUS";
    case D6_CAN_MSG_INFO:
      return "INFO";
  }
  return "?";
}

void print_status(const d6::can::Heartbeat &hb, uint8_t node) {
  const d6_can_status_t &s = hb.status;
  std::printf(
      "status node=%u faults=0x%04x %s content=%s layout=%s rate=%u Hz uptime=%" PRIu32 " s\n",
      node, s.faults, s.streaming ? "streaming" : "stopped", content_name(s.content).c_str(),
      s.layout == D6_CAN_LAYOUT_FD ? "fd" : "classic", s.rate_hz, s.uptime_s);
  if (hb.info_t_ns != 0) {
    std::printf("info node=%u firmware=%u.%u.%u protocol=%u config_crc=0x%08" PRIx32 "\n", node,
                hb.info.fw_major, hb.info.fw_minor, hb.info.fw_patch, hb.info.protocol,
                hb.info.config_crc);
  }
}

void print_sample(const d6::can::Sample &s, int64_t t0) {
  std::printf("%.6f node=%u seq=%" PRIu64 " st=0x%02x", static_cast<double>(s.t_ns - t0) * 1e-9,
              s.node, s.seq, s.status);
  // An invalid sample has no wrench and no pose (the frames hold the last
  // valid values): print why instead of numbers.
  if (!s.valid && (s.parts & (D6_CAN_CONTENT_WRENCH | D6_CAN_CONTENT_POSE))) {
    std::printf(" INVALID(%s)",
                (s.status & D6_CAN_ST_ENC_FAULT) ? "encoder fault" : "out of joint range");
  } else if (s.parts & D6_CAN_CONTENT_WRENCH) {
    std::printf(" F=[%.3f %.3f %.3f] N M=[%.6f %.6f %.6f] N.m", s.wrench[0], s.wrench[1],
                s.wrench[2], s.wrench[3], s.wrench[4], s.wrench[5]);
  }
  if (s.valid && (s.parts & D6_CAN_CONTENT_POSE)) {
    std::printf(" X=[%.6f %.6f %.6f] m R=[%.6f %.6f %.6f] rad", s.pose[0], s.pose[1], s.pose[2],
                s.pose[3], s.pose[4], s.pose[5]);
  }
  if (s.parts & D6_CAN_CONTENT_RAW) {
    std::printf(" raw=[%u %u %u %u %u %u] err=0x%02x", s.raw[0], s.raw[1], s.raw[2], s.raw[3],
                s.raw[4], s.raw[5], s.raw_err);
  }
  if (s.sat_mask) std::printf(" SATURATED=0x%03x", s.sat_mask);
  if (!s.complete) std::printf(" INCOMPLETE");
  std::printf("\n");
}

void print_frame(const d6_can_msg_t &m, const d6_can_frame_t &f, int64_t t_ns, int64_t t0) {
  std::printf("%.6f %03X [%u]%s ", static_cast<double>(t_ns - t0) * 1e-9, f.id, f.len,
              f.fd ? " FD" : "");
  for (unsigned i = 0; i < f.len; ++i) std::printf("%02X", f.data[i]);
  std::printf("  %s node=%u", type_name(m.type), m.node);
  switch (m.type) {
    case D6_CAN_MSG_FORCE:
    case D6_CAN_MSG_MOMENT:
    case D6_CAN_MSG_POSITION:
    case D6_CAN_MSG_ORIENTATION:
      std::printf(" v=[%d %d %d] seq=%u st=0x%02x", m.u.vec3.v[0], m.u.vec3.v[1], m.u.vec3.v[2],
                  m.u.vec3.seq, m.u.vec3.status);
      break;
    case D6_CAN_MSG_RAW_A:
    case D6_CAN_MSG_RAW_B:
      std::printf(" counts=[%u %u %u] err=0x%x seq=%u st=0x%02x", m.u.raw3.count[0],
                  m.u.raw3.count[1], m.u.raw3.count[2], m.u.raw3.err_mask, m.u.raw3.seq,
                  m.u.raw3.status);
      break;
    case D6_CAN_MSG_FD_SAMPLE:
      std::printf(" seq=%" PRIu32 " st=0x%02x content=%s sat=0x%03x", m.u.fd_sample.seq,
                  m.u.fd_sample.status, content_name(m.u.fd_sample.content).c_str(),
                  m.u.fd_sample.sat_mask);
      break;
    case D6_CAN_MSG_FD_RAW:
      std::printf(" seq=%" PRIu32 " st=0x%02x", m.u.fd_raw.seq, m.u.fd_raw.status);
      break;
    case D6_CAN_MSG_STATUS:
      std::printf(" faults=0x%04x %s rate=%u uptime=%" PRIu32, m.u.status.faults,
                  m.u.status.streaming ? "streaming" : "stopped", m.u.status.rate_hz,
                  m.u.status.uptime_s);
      break;
    case D6_CAN_MSG_INFO:
      std::printf(" fw=%u.%u.%u protocol=%u crc=0x%08" PRIx32, m.u.info.fw_major,
                  m.u.info.fw_minor, m.u.info.fw_patch, m.u.info.protocol, m.u.info.config_crc);
      break;
    case D6_CAN_MSG_ACK:
      std::printf(" opcode=%u token=%u result=%u (%s)", m.u.ack.opcode, m.u.ack.token,
                  m.u.ack.result, d6::can::nack_string(m.u.ack.result));
      break;
    case D6_CAN_MSG_COMMAND:
      std::printf(" opcode=%u token=%u", m.u.command.opcode, m.u.command.token);
      break;
  }
  std::printf("\n");
}

struct Cmd {
  std::string name;
  d6_can_opcode_t op;
};

}  // namespace

int main(int argc, char **argv) {
  std::string uri;
  long node = 0, count = -1, timeout_ms = d6::can::SensorClient::kDefaultTimeoutMs;
  double duration_s = -1;
  bool listen = false, frames = false, quiet = false;
  long rate = -1;
  int content = -1, layout = -1;
  std::vector<Cmd> cmds;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char * {
      if (i + 1 >= argc) die(a + " needs a value (see --help)", 2);
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--can") {
      uri = value();
    } else if (a == "--node") {
      node = parse_long("--node", value(), 0, D6_CAN_NODE_MAX);
    } else if (a == "--tare") {
      cmds.push_back({"tare", D6_CAN_OP_TARE});
    } else if (a == "--clear-tare") {
      cmds.push_back({"clear-tare", D6_CAN_OP_CLEAR_TARE});
    } else if (a == "--zero") {
      cmds.push_back({"zero", D6_CAN_OP_ZERO});
    } else if (a == "--rate") {
      rate = parse_long("--rate", value(), D6_CAN_RATE_MIN_HZ, D6_CAN_RATE_MAX_HZ);
    } else if (a == "--content") {
      content = parse_content(value());
    } else if (a == "--layout") {
      const std::string l = value();
      if (l == "classic")
        layout = D6_CAN_LAYOUT_CLASSIC;
      else if (l == "fd")
        layout = D6_CAN_LAYOUT_FD;
      else
        die("--layout: expected classic or fd, got '" + l + "'", 2);
    } else if (a == "--start") {
      cmds.push_back({"start", D6_CAN_OP_START});
    } else if (a == "--stop") {
      cmds.push_back({"stop", D6_CAN_OP_STOP});
    } else if (a == "--reboot") {
      cmds.push_back({"reboot", D6_CAN_OP_REBOOT});
    } else if (a == "--query") {
      cmds.push_back({"query", D6_CAN_OP_QUERY});
    } else if (a == "--listen") {
      listen = true;
    } else if (a == "--frames") {
      frames = true;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--count") {
      count = parse_long("--count", value(), 1, 1000000000L);
    } else if (a == "--duration") {
      const char *v = value();
      char *end = nullptr;
      duration_s = std::strtod(v, &end);
      if (end == v || *end != '\0' || !(duration_s > 0)) die("--duration: expected seconds > 0", 2);
    } else if (a == "--timeout-ms") {
      timeout_ms = parse_long("--timeout-ms", value(), 1, 600000);
    } else {
      die("unknown option '" + a + "' (see --help)", 2);
    }
  }
  if (uri.empty()) die("--can URI is required (see --help)", 2);
  const bool set_stream = rate >= 0 || content >= 0 || layout >= 0;
  if (cmds.empty() && !set_stream) listen = true;

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocked poll returns and the loop sees g_stop
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  std::unique_ptr<d6::can::Port> port;
  try {
    port = d6::can::open_port(uri);
  } catch (const d6::can::PortError &e) {
    die(e.what(), e.bad_uri() ? 2 : 1);
  }
  d6::can::SensorClient client(*port, static_cast<uint8_t>(node));
  const int64_t t0 = d6::can::monotonic_ns();
  long printed = 0;
  bool printing = false;  // set once the commands are done
  auto want_more = [&] { return printing && !g_stop && (count < 0 || printed < count); };
  if (frames) {
    client.on_message([&](const d6_can_msg_t &m, int64_t t) {
      if (!want_more()) return;
      d6_can_frame_t f;
      if (d6_can_pack(&m, &f) != D6_CAN_OK) return;
      if (!quiet) print_frame(m, f, t, t0);
      ++printed;
    });
  } else {
    client.on_sample([&](const d6::can::Sample &s) {
      if (!want_more()) return;
      if (!quiet) print_sample(s, t0);
      ++printed;
    });
  }

  // Commands, in a fixed order: tare/zero..., SET_STREAM, then start/stop/reboot/query as given.
  auto report = [&](const std::string &name, const d6::can::CommandResult &r) {
    if (!r.ok()) {
      std::string why = name + ": " + r.message();
      if (r.error == d6::can::CommandError::Timeout) {
        why += " (no ACK from node " + std::to_string(node) + " on " + uri + " within " +
               std::to_string(timeout_ms) + " ms)";
      }
      die(why);
    }
    std::printf("ack %s ok latency=%.3f ms detail=%" PRIu32 "\n", name.c_str(),
                static_cast<double>(r.latency_ns) * 1e-6, r.detail);
    std::fflush(stdout);
  };
  auto run = [&](const Cmd &c) {
    d6::can::CommandResult r;
    switch (c.op) {
      case D6_CAN_OP_TARE:
        r = client.tare(static_cast<int>(timeout_ms));
        break;
      case D6_CAN_OP_CLEAR_TARE:
        r = client.clear_tare(static_cast<int>(timeout_ms));
        break;
      case D6_CAN_OP_ZERO:
        r = client.zero(static_cast<int>(timeout_ms));
        break;
      case D6_CAN_OP_START:
        r = client.start(static_cast<int>(timeout_ms));
        break;
      case D6_CAN_OP_STOP:
        r = client.stop(static_cast<int>(timeout_ms));
        break;
      case D6_CAN_OP_REBOOT:
        r = client.reboot(static_cast<int>(timeout_ms));
        break;
      case D6_CAN_OP_QUERY:
        r = client.query(static_cast<int>(timeout_ms));
        report(c.name, r);
        print_status(client.heartbeat(), static_cast<uint8_t>(node));
        if (client.protocol_mismatch()) die(client.protocol_error());
        return;
      default:
        return;
    }
    report(c.name, r);
  };
  for (const Cmd &c : cmds) {
    if (c.op == D6_CAN_OP_TARE || c.op == D6_CAN_OP_CLEAR_TARE || c.op == D6_CAN_OP_ZERO) run(c);
  }
  if (set_stream) {
    // Fill what was not given from the sensor's STATUS (else the defaults).
    if (rate < 0 || content < 0 || layout < 0) {
      const auto q = client.query(static_cast<int>(timeout_ms));
      const bool known = q.ok() && client.heartbeat().status_t_ns != 0;
      const d6_can_status_t &s = client.heartbeat().status;
      if (rate < 0) rate = known && s.rate_hz != 0 ? s.rate_hz : D6_CAN_DEFAULT_RATE_HZ;
      if (content < 0) content = known && s.content != 0 ? s.content : D6_CAN_CONTENT_DEFAULT;
      if (layout < 0) layout = known ? s.layout : D6_CAN_LAYOUT_CLASSIC;
    }
    const auto r =
        client.set_stream(static_cast<uint16_t>(rate), static_cast<uint8_t>(content),
                          static_cast<d6_can_layout_t>(layout), static_cast<int>(timeout_ms));
    report("set-stream rate=" + std::to_string(rate) +
               " content=" + content_name(static_cast<uint8_t>(content)) +
               (layout == D6_CAN_LAYOUT_FD ? " layout=fd" : " layout=classic"),
           r);
  }
  for (const Cmd &c : cmds) {
    if (!(c.op == D6_CAN_OP_TARE || c.op == D6_CAN_OP_CLEAR_TARE || c.op == D6_CAN_OP_ZERO)) run(c);
  }
  if (!listen) return 0;
  printing = true;

  bool warned_protocol = false;
  const int64_t end_ns = duration_s > 0 ? t0 + static_cast<int64_t>(duration_s * 1e9) : -1;
  while (!g_stop && (count < 0 || printed < count)) {
    int slice = 100;
    if (end_ns >= 0) {
      const int64_t left = end_ns - d6::can::monotonic_ns();
      if (left <= 0) break;
      slice = static_cast<int>(std::min<int64_t>(100, left / 1000000 + 1));
    }
    if (client.poll(slice) < 0) {
      die("port " + uri + ": " + (port->is_open() ? port->last_error() : std::string("closed")));
    }
    // Samples of a sensor on other wire scales are withheld by the client:
    // say so instead of printing nothing (--frames still shows its frames).
    if (client.protocol_mismatch()) {
      if (!frames) die(client.protocol_error());
      if (!warned_protocol) std::fprintf(stderr, "d6cat: %s\n", client.protocol_error().c_str());
      warned_protocol = true;
    }
  }
  const auto &st = client.stats();
  std::fprintf(stderr,
               "d6cat: printed %ld; received %" PRIu64 " samples (%" PRIu64
               " incomplete), lost %" PRIu64 " samples / %" PRIu64 " frames, %" PRIu64
               " malformed, %" PRIu64 " heartbeats, %" PRIu64 " dropped at the port\n",
               printed, st.samples, st.incomplete_samples, st.lost_samples, st.lost_frames,
               st.malformed, st.heartbeats, port->stats().rx_overflow);
  return 0;
}

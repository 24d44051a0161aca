/// d6cat: prints the decoded live stream of a Delta6 sensor on a CAN port
/// (like candump, decoded) and sends it commands. See --help.
#include <signal.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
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
    "Prints decoded samples of one Delta6 sensor, one line each (flushed per\n"
    "line, so it can feed a pipe), until SIGINT, and/or sends it commands (in the\n"
    "order below) and waits for each ACK.\n"
    "\n"
    "  --can URI         socketcan:IFNAME or udp:[GROUP][:PORT] (default group\n"
    "                    239.255.6.6, port 7606)\n"
    "  --node N          sensor node id 0..15 (default 0)\n"
    "commands (tare, clear-tare, zero first, then SET_STREAM, then the others as given):\n"
    "  --tare            bias the wrench to zero at the current load\n"
    "  --clear-tare      remove the bias\n"
    "  --zero            store the current encoder angles as the neutral pose\n"
    "  --rate HZ         stream rate 1..5000 (SET_STREAM); the sensor refuses more than\n"
    "                    its board or the bus carries for the content and layout, and\n"
    "                    d6cat prints that maximum\n"
    "  --content C       wrench | pose | raw | wrench+pose | all (any '+' list)\n"
    "  --layout L        classic | fd\n"
    "  --start / --stop  start or stop the stream\n"
    "  --save            store the stream settings in effect as the sensor's boot values\n"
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
    "Status bits (st=) and STATUS faults are printed as hex and by name.\n"
    "Exit status 0 on success or SIGINT, 1 with a one-line reason on error, 2 on bad usage.\n"
    "While listening, a port error that leaves the port open (a SocketCAN interface\n"
    "going down) is reported on stderr and listening goes on until frames return.\n"
    "A sensor whose INFO names another CAN protocol version is an error (its values\n"
    "would be decoded on the wrong scales); --frames only warns.\n";

[[noreturn]] void die(const std::string &why, int code = 1) {
  std::fprintf(stderr, "d6cat: %s\n", why.c_str());
  std::exit(code);
}

// ---------------------------------------------------------------- options

struct Cmd {
  std::string name;
  d6_can_opcode_t op;
};

struct Options {
  std::string uri;
  long node = 0, count = -1, timeout_ms = d6::can::SensorClient::kDefaultTimeoutMs;
  double duration_s = -1;  ///< > 0: stop after it
  bool listen = false, frames = false, quiet = false;
  long rate = -1;
  int content = -1, layout = -1;
  std::vector<Cmd> first, last;  ///< before / after SET_STREAM
  bool set_stream() const { return rate >= 0 || content >= 0 || layout >= 0; }
};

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

double parse_duration(const std::string &v) {
  char *end = nullptr;
  errno = 0;
  const double d = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end != '\0' || !std::isfinite(d) || !(d > 0)) {
    die("--duration: expected a finite number of seconds > 0, got '" + v + "'", 2);
  }
  return d;
}

Options parse_options(int argc, char **argv) {
  Options o;
  CLI::App app{"d6cat"};
  app.set_help_flag();  // our own --help text (kUsage)
  bool help = false;
  app.add_flag("--help,-h", help);
  app.add_option("--can", o.uri);
  app.add_option("--node", o.node)->check(CLI::Range(0L, static_cast<long>(D6_CAN_NODE_MAX)));
  app.add_option("--rate", o.rate)
      ->check(CLI::Range(static_cast<long>(D6_CAN_RATE_MIN_HZ), static_cast<long>(D6_CAN_RATE_MAX_HZ)));
  std::string content, layout, duration;
  app.add_option("--content", content);
  app.add_option("--layout", layout)->check(CLI::IsMember({"classic", "fd"}));
  app.add_option("--count", o.count)->check(CLI::Range(1L, 1000000000L));
  app.add_option("--duration", duration);
  app.add_option("--timeout-ms", o.timeout_ms)->check(CLI::Range(1L, 600000L));
  app.add_flag("--listen", o.listen);
  app.add_flag("--frames", o.frames);
  app.add_flag("--quiet", o.quiet);
  const std::vector<Cmd> kinds = {{"tare", D6_CAN_OP_TARE},     {"clear-tare", D6_CAN_OP_CLEAR_TARE},
                                  {"zero", D6_CAN_OP_ZERO},     {"start", D6_CAN_OP_START},
                                  {"stop", D6_CAN_OP_STOP},     {"save", D6_CAN_OP_SAVE},
                                  {"reboot", D6_CAN_OP_REBOOT}, {"query", D6_CAN_OP_QUERY}};
  std::vector<CLI::Option *> flags;
  for (const Cmd &k : kinds) flags.push_back(app.add_flag("--" + k.name)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    die(std::string(e.what()) + " (see --help)", 2);
  }
  if (help) {
    std::fputs(kUsage, stdout);
    std::exit(0);
  }
  if (!content.empty()) o.content = parse_content(content);
  if (!layout.empty()) o.layout = layout == "fd" ? D6_CAN_LAYOUT_FD : D6_CAN_LAYOUT_CLASSIC;
  if (!duration.empty()) o.duration_s = parse_duration(duration);
  // Commands in the order given (CLI11 keeps it); tare/clear-tare/zero go first.
  for (const CLI::Option *opt : app.parse_order()) {
    for (size_t k = 0; k < kinds.size(); ++k) {
      if (opt != flags[k]) continue;
      const Cmd &c = kinds[k];
      const bool early = c.op == D6_CAN_OP_TARE || c.op == D6_CAN_OP_CLEAR_TARE || c.op == D6_CAN_OP_ZERO;
      (early ? o.first : o.last).push_back(c);
    }
  }
  if (o.uri.empty()) die("--can URI is required (see --help)", 2);
  if (o.first.empty() && o.last.empty() && !o.set_stream()) o.listen = true;
  return o;
}

// ---------------------------------------------------------------- names

std::string content_name(uint8_t c) {
  std::string s;
  if (c & D6_CAN_CONTENT_WRENCH) s += "wrench";
  if (c & D6_CAN_CONTENT_POSE) s += s.empty() ? "pose" : "+pose";
  if (c & D6_CAN_CONTENT_RAW) s += s.empty() ? "raw" : "+raw";
  return s.empty() ? "none" : s;
}

std::string bit_names(uint32_t bits, const std::vector<std::pair<uint32_t, const char *>> &names) {
  std::string s;
  for (const auto &n : names) {
    if (bits & n.first) s += std::string(s.empty() ? "" : ",") + n.second;
    bits &= ~n.first;
  }
  if (bits) s += std::string(s.empty() ? "" : ",") + "RESERVED";
  return s;
}

/// "0x0a[ENC_FAULT,TARED]"; "0x00" when none.
std::string status_text(uint8_t st) {
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02x", st);
  if (st == 0) return hex;
  return std::string(hex) + "[" +
         bit_names(st, {{D6_CAN_ST_SATURATED, "SATURATED"},
                        {D6_CAN_ST_ENC_FAULT, "ENC_FAULT"},
                        {D6_CAN_ST_KIN_FAULT, "KIN_FAULT"},
                        {D6_CAN_ST_TARED, "TARED"},
                        {D6_CAN_ST_NOT_ZEROED, "NOT_ZEROED"}}) +
         "]";
}

/// "0x0030[CONFIG_DEFAULT,NOT_ZEROED]"; "0x0000" when none.
std::string faults_text(uint16_t f) {
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%04x", f);
  if (f == 0) return hex;
  return std::string(hex) + "[" +
         bit_names(f, {{D6_CAN_FAULT_ENCODER, "ENCODER"},
                       {D6_CAN_FAULT_MAGNET, "MAGNET"},
                       {D6_CAN_FAULT_KINEMATICS, "KINEMATICS"},
                       {D6_CAN_FAULT_SATURATED, "SATURATED"},
                       {D6_CAN_FAULT_CONFIG_DEFAULT, "CONFIG_DEFAULT"},
                       {D6_CAN_FAULT_NOT_ZEROED, "NOT_ZEROED"},
                       {D6_CAN_FAULT_TX_OVERRUN, "TX_OVERRUN"},
                       {D6_CAN_FAULT_DEADLINE, "DEADLINE"},
                       {D6_CAN_FAULT_WATCHDOG, "WATCHDOG"},
                       {D6_CAN_FAULT_BUS_ERROR, "BUS_ERROR"}}) +
         "]";
}

/// Why a sample carries no values: which encoder (from the raw counts'
/// error bits, when the stream has them) and how (the last STATUS).
std::string invalid_reason(const d6::can::Sample &s, const d6::can::Heartbeat &hb) {
  if (!(s.status & D6_CAN_ST_ENC_FAULT)) return "out of joint range";
  std::string which;
  if (s.parts & D6_CAN_CONTENT_RAW) {
    for (int i = 0; i < 6; ++i) {
      if (s.raw_err & (1U << i)) which += (which.empty() ? "encoder " : ",") + std::to_string(i + 1);
    }
  }
  if (which.empty()) which = (s.parts & D6_CAN_CONTENT_RAW) ? "an encoder" : "an encoder (--content +raw says which)";
  const bool magnet = hb.status_t_ns != 0 && (hb.status.faults & D6_CAN_FAULT_MAGNET);
  return "encoder fault: " + which + ", " +
         (magnet ? "magnet field too weak or too strong" : "frame rejected (inverse check failed or disconnected)");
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

// ---------------------------------------------------------------- printing

void print_status(const d6::can::Heartbeat &hb, uint8_t node) {
  const d6_can_status_t &s = hb.status;
  std::printf("status node=%u faults=%s %s content=%s layout=%s rate=%u Hz uptime=%" PRIu32 " s\n", node,
              faults_text(s.faults).c_str(), s.streaming ? "streaming" : "stopped", content_name(s.content).c_str(),
              s.layout == D6_CAN_LAYOUT_FD ? "fd" : "classic", s.rate_hz, s.uptime_s);
  if (hb.info_t_ns != 0) {
    std::printf("info node=%u firmware=%u.%u.%u protocol=%u config_crc=0x%08" PRIx32 "\n", node, hb.info.fw_major,
                hb.info.fw_minor, hb.info.fw_patch, hb.info.protocol, hb.info.config_crc);
  }
}

void print_sample(const d6::can::Sample &s, const d6::can::Heartbeat &hb, int64_t t0) {
  std::printf("%.6f node=%u seq=%" PRIu64 " st=%s", static_cast<double>(s.t_ns - t0) * 1e-9, s.node, s.seq,
              status_text(s.status).c_str());
  // An invalid sample has no wrench and no pose (the frames hold the last
  // valid values): print why instead of numbers.
  if (!s.valid && (s.parts & (D6_CAN_CONTENT_WRENCH | D6_CAN_CONTENT_POSE))) {
    std::printf(" INVALID(%s)", invalid_reason(s, hb).c_str());
  } else if (s.parts & D6_CAN_CONTENT_WRENCH) {
    std::printf(" F=[%.3f %.3f %.3f] N M=[%.6f %.6f %.6f] N.m", s.wrench[0], s.wrench[1], s.wrench[2], s.wrench[3],
                s.wrench[4], s.wrench[5]);
  }
  if (s.valid && (s.parts & D6_CAN_CONTENT_POSE)) {
    std::printf(" X=[%.6f %.6f %.6f] m R=[%.6f %.6f %.6f] rad", s.pose[0], s.pose[1], s.pose[2], s.pose[3], s.pose[4],
                s.pose[5]);
  }
  if (s.parts & D6_CAN_CONTENT_RAW) {
    std::printf(" raw=[%u %u %u %u %u %u] err=0x%02x", s.raw[0], s.raw[1], s.raw[2], s.raw[3], s.raw[4], s.raw[5],
                s.raw_err);
  }
  if (s.sat_mask) std::printf(" SATURATED=0x%03x", s.sat_mask);
  if (!s.complete) std::printf(" INCOMPLETE");
  std::printf("\n");
}

void print_frame(const d6_can_msg_t &m, const d6_can_frame_t &f, int64_t t_ns, int64_t t0) {
  std::printf("%.6f %03X [%u]%s ", static_cast<double>(t_ns - t0) * 1e-9, f.id, f.len, f.fd ? " FD" : "");
  for (unsigned i = 0; i < f.len; ++i) std::printf("%02X", f.data[i]);
  std::printf("  %s node=%u", type_name(m.type), m.node);
  switch (m.type) {
    case D6_CAN_MSG_FORCE:
    case D6_CAN_MSG_MOMENT:
    case D6_CAN_MSG_POSITION:
    case D6_CAN_MSG_ORIENTATION:
      std::printf(" v=[%d %d %d] seq=%u st=%s", m.u.vec3.v[0], m.u.vec3.v[1], m.u.vec3.v[2], m.u.vec3.seq,
                  status_text(m.u.vec3.status).c_str());
      break;
    case D6_CAN_MSG_RAW_A:
    case D6_CAN_MSG_RAW_B:
      std::printf(" counts=[%u %u %u] err=0x%x seq=%u st=%s", m.u.raw3.count[0], m.u.raw3.count[1],
                  m.u.raw3.count[2], m.u.raw3.err_mask, m.u.raw3.seq, status_text(m.u.raw3.status).c_str());
      break;
    case D6_CAN_MSG_FD_SAMPLE:
      std::printf(" seq=%" PRIu32 " st=%s content=%s sat=0x%03x", m.u.fd_sample.seq,
                  status_text(m.u.fd_sample.status).c_str(), content_name(m.u.fd_sample.content).c_str(),
                  m.u.fd_sample.sat_mask);
      break;
    case D6_CAN_MSG_FD_RAW:
      std::printf(" seq=%" PRIu32 " st=%s", m.u.fd_raw.seq, status_text(m.u.fd_raw.status).c_str());
      break;
    case D6_CAN_MSG_STATUS:
      std::printf(" faults=%s %s rate=%u uptime=%" PRIu32, faults_text(m.u.status.faults).c_str(),
                  m.u.status.streaming ? "streaming" : "stopped", m.u.status.rate_hz, m.u.status.uptime_s);
      break;
    case D6_CAN_MSG_INFO:
      std::printf(" fw=%u.%u.%u protocol=%u config_crc=0x%08" PRIx32, m.u.info.fw_major, m.u.info.fw_minor,
                  m.u.info.fw_patch, m.u.info.protocol, m.u.info.config_crc);
      break;
    case D6_CAN_MSG_ACK:
      std::printf(" opcode=%u token=%u result=%u (%s)", m.u.ack.opcode, m.u.ack.token, m.u.ack.result,
                  d6::can::nack_string(m.u.ack.result));
      break;
    case D6_CAN_MSG_COMMAND:
      std::printf(" opcode=%u token=%u", m.u.command.opcode, m.u.command.token);
      break;
  }
  std::printf("\n");
}

// ---------------------------------------------------------------- commands

class Session {
 public:
  Session(const Options &o, d6::can::Port &port) : o_(o), port_(port), client_(port, static_cast<uint8_t>(o.node)) {}

  void run_commands() {
    for (const Cmd &c : o_.first) run(c);
    if (o_.set_stream()) set_stream();
    for (const Cmd &c : o_.last) run(c);
  }

  int listen();

 private:
  int timeout() const { return static_cast<int>(o_.timeout_ms); }

  [[noreturn]] void fail(const std::string &name, const d6::can::CommandResult &r, const std::string &extra = "") {
    std::string why = name + ": " + r.message() + extra;
    if (r.error == d6::can::CommandError::Timeout) {
      why += " (no ACK from node " + std::to_string(o_.node) + " on " + o_.uri + " within " +
             std::to_string(o_.timeout_ms) + " ms)";
    }
    die(why);
  }

  void report(const std::string &name, const d6::can::CommandResult &r, const char *detail_kind) {
    if (!r.ok()) fail(name, r);
    std::printf("ack %s ok latency=%.3f ms", name.c_str(), static_cast<double>(r.latency_ns) * 1e-6);
    if (std::strcmp(detail_kind, "crc") == 0) std::printf(" config_crc=0x%08" PRIx32, r.detail);
    if (std::strcmp(detail_kind, "rate") == 0) std::printf(" rate=%" PRIu32 " Hz", r.detail);
    std::printf("\n");
  }

  void run(const Cmd &c) {
    d6::can::CommandResult r;
    const char *detail = "";
    switch (c.op) {
      case D6_CAN_OP_TARE:
        r = client_.tare(timeout());
        break;
      case D6_CAN_OP_CLEAR_TARE:
        r = client_.clear_tare(timeout());
        break;
      case D6_CAN_OP_ZERO:
        r = client_.zero(timeout());
        break;
      case D6_CAN_OP_START:
        r = client_.start(timeout());
        break;
      case D6_CAN_OP_STOP:
        r = client_.stop(timeout());
        break;
      case D6_CAN_OP_REBOOT:
        r = client_.reboot(timeout());
        break;
      case D6_CAN_OP_SAVE: {
        d6_can_command_t cmd{};
        cmd.opcode = D6_CAN_OP_SAVE;
        r = client_.command(cmd, timeout());
        detail = "crc";
        break;
      }
      case D6_CAN_OP_QUERY:
        r = client_.query(timeout());
        report(c.name, r, "crc");
        print_status(client_.heartbeat(), static_cast<uint8_t>(o_.node));
        if (client_.protocol_mismatch()) die(client_.protocol_error());
        return;
      default:
        return;
    }
    report(c.name, r, detail);
  }

  // SET_STREAM; what was not given comes from the sensor's STATUS (else the defaults).
  void set_stream() {
    long rate = o_.rate;
    int content = o_.content, layout = o_.layout;
    if (rate < 0 || content < 0 || layout < 0) {
      const auto q = client_.query(timeout());
      const bool known = q.ok() && client_.heartbeat().status_t_ns != 0;
      const d6_can_status_t &s = client_.heartbeat().status;
      if (rate < 0) rate = known && s.rate_hz != 0 ? s.rate_hz : D6_CAN_DEFAULT_RATE_HZ;
      if (content < 0) content = known && s.content != 0 ? s.content : D6_CAN_CONTENT_DEFAULT;
      if (layout < 0) layout = known ? s.layout : D6_CAN_LAYOUT_CLASSIC;
    }
    const std::string lname = layout == D6_CAN_LAYOUT_FD ? "fd" : "classic";
    const std::string name = "set-stream rate=" + std::to_string(rate) +
                             " content=" + content_name(static_cast<uint8_t>(content)) + " layout=" + lname;
    const auto r = client_.set_stream(static_cast<uint16_t>(rate), static_cast<uint8_t>(content),
                                      static_cast<d6_can_layout_t>(layout), timeout());
    if (r.error == d6::can::CommandError::Nack && r.nack == D6_CAN_NACK_RATE && r.detail > 0) {
      fail(name, r,
           "; at most " + std::to_string(r.detail) + " Hz for " + content_name(static_cast<uint8_t>(content)) +
               " in the " + lname + " layout on this sensor (the stream is unchanged)");
    }
    report(name, r, "rate");
  }

  const Options &o_;
  d6::can::Port &port_;
  d6::can::SensorClient client_;
};

// Prints samples (or frames) until --count, --duration, SIGINT or a port error.
int Session::listen() {
  const int64_t t0 = d6::can::monotonic_ns();
  long printed = 0;
  auto want_more = [&] { return !g_stop && (o_.count < 0 || printed < o_.count); };
  if (o_.frames) {
    client_.on_message([&](const d6_can_msg_t &m, int64_t t) {
      if (!want_more()) return;
      d6_can_frame_t f;
      if (d6_can_pack(&m, &f) != D6_CAN_OK) return;
      if (!o_.quiet) print_frame(m, f, t, t0);
      ++printed;
    });
  } else {
    client_.on_sample([&](const d6::can::Sample &s) {
      if (!want_more()) return;
      if (!o_.quiet) print_sample(s, client_.heartbeat(), t0);
      ++printed;
    });
  }
  // A duration beyond the int64 ns clock (e.g. 1e300 s) means no end.
  const double max_s = static_cast<double>(std::numeric_limits<int64_t>::max() - t0) * 1e-9;
  const int64_t end_ns = o_.duration_s > 0 && o_.duration_s < max_s ? t0 + static_cast<int64_t>(o_.duration_s * 1e9) : -1;
  bool warned_protocol = false;
  // A port error while the port stays open (e.g. SocketCAN: the interface
  // went down) is reported once; d6cat keeps listening and says when frames
  // arrive again. A closed port ends it.
  int64_t port_lost_ns = -1;
  while (want_more()) {
    int slice = 100;
    if (end_ns >= 0) {
      const int64_t left = end_ns - d6::can::monotonic_ns();
      if (left <= 0) break;
      slice = static_cast<int>(std::min<int64_t>(100, left / 1000000 + 1));
    }
    const int got = client_.poll(slice);
    if (got < 0) {
      if (!port_.is_open()) die("port " + o_.uri + ": closed");
      if (port_lost_ns < 0) {
        port_lost_ns = d6::can::monotonic_ns();
        std::fprintf(stderr, "d6cat: port %s: %s; waiting for frames again\n", o_.uri.c_str(),
                     port_.last_error().c_str());
      }
      struct timespec pause {0, 20 * 1000000L};  // a port that keeps failing does not spin
      nanosleep(&pause, nullptr);
      continue;
    }
    if (got > 0 && port_lost_ns >= 0) {
      std::fprintf(stderr, "d6cat: port %s: receiving again after %.3f s\n", o_.uri.c_str(),
                   static_cast<double>(d6::can::monotonic_ns() - port_lost_ns) * 1e-9);
      port_lost_ns = -1;
    }
    // Samples of a sensor on other wire scales are withheld by the client:
    // say so instead of printing nothing (--frames still shows its frames).
    if (client_.protocol_mismatch()) {
      if (!o_.frames) die(client_.protocol_error());
      if (!warned_protocol) std::fprintf(stderr, "d6cat: %s\n", client_.protocol_error().c_str());
      warned_protocol = true;
    }
  }
  const auto &st = client_.stats();
  const char *what = o_.frames ? "frames" : "samples";
  if (o_.quiet) {
    std::fprintf(stderr, "d6cat: %ld %s counted (not printed: --quiet); ", printed, what);
  } else {
    std::fprintf(stderr, "d6cat: printed %ld; ", printed);
  }
  std::fprintf(stderr,
               "received %" PRIu64 " samples (%" PRIu64 " incomplete), lost %" PRIu64 " samples / %" PRIu64
               " frames, %" PRIu64 " malformed, %" PRIu64 " heartbeats, %" PRIu64 " dropped at the port\n",
               st.samples, st.incomplete_samples, st.lost_samples, st.lost_frames, st.malformed, st.heartbeats,
               port_.stats().rx_overflow);
  return 0;
}

void install_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocked poll returns and the loop sees g_stop
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace

int main(int argc, char **argv) {
  // One line at a time into a pipe, not when the buffer fills or d6cat exits.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  install_signals();  // first: a SIGINT during start-up ends the run cleanly too
  const Options o = parse_options(argc, argv);
  std::unique_ptr<d6::can::Port> port;
  try {
    port = d6::can::open_port(o.uri);
  } catch (const d6::can::PortError &e) {
    die(e.what(), e.bad_uri() ? 2 : 1);
  }
  Session s(o, *port);
  s.run_commands();
  return o.listen ? s.listen() : 0;
}

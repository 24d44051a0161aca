// d6-log on logs written by this test with liblcm's eventlog write API:
// - metrics of a synthetic bilateral run with known answers (hand power,
//   plate power, a 3 N contact mirrored exactly by the leader's sensor):
//   E_sum, contact force, RMSE 0, the contact sample count; garbage, wrongly
//   typed and invalid samples on the same channels change nothing;
// - a log cut at random offsets (fixed seed) reads up to the cut: never more
//   events than the whole log, flagged truncated inside an event, no crash;
// - the binary: `channels` (counts, rates, types), `csv` (header from the
//   generated columns, one row per message), `metrics --out`, errors;
// - `merge`: the run split in two logs merges into one with every event, in
//   time order, each input's order kept, with the same metrics as the run
//   written whole; a truncated input merges up to its cut;
// - `record` on a private bus: every message of every LCM lane, in order,
//   also those queued at SIGINT; lanes=off; errors.
#include <lcm/eventlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bilateral_metrics.hpp"
#include "d6_splitmix.h"
#include "d6lcm/delta6_sample_t.hpp"
#include "d6lcm/node_health_t.hpp"
#include "d6lcm/sim_truth_t.hpp"
#include "log_reader.hpp"
#include "runtime/bus.hpp"
// CMocka last: its fail() macro clashes with the standard library headers.
#include "cmocka.hpp"

namespace {

std::string g_dir;

class Writer {
 public:
  explicit Writer(const std::string &path) : log_(lcm_eventlog_create(path.c_str(), "w")) {
    if (!log_) std::abort();
  }
  ~Writer() { lcm_eventlog_destroy(log_); }
  void raw(const std::string &ch, const std::vector<uint8_t> &d, int64_t t_us) {
    lcm_eventlog_event_t e{};
    e.eventnum = n_++;
    e.timestamp = t_us;
    e.channellen = static_cast<int32_t>(ch.size());
    e.datalen = static_cast<int32_t>(d.size());
    e.channel = const_cast<char *>(ch.c_str());
    e.data = const_cast<uint8_t *>(d.data());
    if (lcm_eventlog_write_event(log_, &e) != 0) std::abort();
  }
  template <class T>
  void msg(const std::string &ch, const T &m, int64_t t_us) {
    std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
    m.encode(b.data(), 0, static_cast<int>(b.size()));
    raw(ch, b, t_us);
  }
  int64_t events() const { return n_; }

 private:
  lcm_eventlog_t *log_;
  int64_t n_ = 0;
};

d6lcm::sim_truth_t truth(const char *side, int64_t k, int64_t k0) {
  d6lcm::sim_truth_t t{};
  t.t_ns = 1000000000LL + k * 1000000LL;
  t.sim_t_ns = k * 1000000LL;
  t.side = side;
  t.hand_active = k >= k0;
  t.hand_time_s = k >= k0 ? 1e-3 * static_cast<double>(k - k0) : 0.0;
  return t;
}

d6lcm::delta6_sample_t sample(int64_t k, double fz, bool valid) {
  d6lcm::delta6_sample_t s{};
  s.t_ns = 1000000000LL + k * 1000000LL;
  s.sensor_seq = k;
  s.valid = valid;
  s.wrench_tcp_n_nm[2] = fz;
  return s;
}

/// A synthetic run: 0.5 s before the hand, then 3 s of hand time. The hand
/// pushes 2 N at 0.01 m/s along z (0.02 W) the whole time; from 1 s to 3 s the
/// plate pushes back 3 N on a follower moving at −0.001 m/s (+0.003 W), the
/// follower's sensor reads −3 N and the leader's +3 N (perfect tracking).
/// With junk=true every channel also carries garbage, another type, and an
/// invalid sample with a wild wrench.
template <class W>
int64_t write_events(W &w, bool junk) {
  const int64_t k0 = 500, kend = 3500;
  for (int64_t k = 0; k <= kend; ++k) {
    const int64_t t_us = 1000000 + k * 1000;
    const bool hand = k >= k0, contact = k >= k0 + 1000 && k <= k0 + 3000;
    d6lcm::sim_truth_t l = truth("leader", k, k0);
    if (hand) {
      l.hand_wrench_n_nm[2] = 2.0;
      l.tcp_twist_mps_radps[2] = 0.01;
    }
    w.msg("L.SIM_TRUTH", l, t_us);
    w.msg("L.DELTA6_SAMPLE", sample(k, contact ? 3.0 : 0.0, true), t_us);
    w.msg("F.DELTA6_SAMPLE", sample(k, contact ? -3.0 : 0.0, true), t_us);
    if (junk && k % 7 == 0) {
      w.raw("F.DELTA6_SAMPLE", {1, 2, 3}, t_us);
      w.msg("L.DELTA6_SAMPLE", sample(k, 500.0, false), t_us);
      w.msg("F.SIM_TRUTH", d6lcm::node_health_t{}, t_us);
    }
    d6lcm::sim_truth_t f = truth("follower", k, k0);
    if (contact) {
      f.contact_wrench_n_nm[2] = -3.0;
      f.tcp_twist_mps_radps[2] = -0.001;
    }
    w.msg("F.SIM_TRUTH", f, t_us);
    if (k % 1000 == 0) w.msg("HEALTH", d6lcm::node_health_t{}, t_us);
  }
  return w.events();
}

int64_t write_run(const std::string &path, bool junk) {
  Writer w(path);
  return write_events(w, junk);
}


d6sim::Params params() {
  const char *src = std::getenv("D6_SOURCE_DIR");
  return d6sim::Params::load_file(std::string(src ? src : ".") + "/sim/config/params.yaml");
}

void check_known(const d6sim::Metrics &m) {
  // E: the hand 0.02 W over its 3001 active steps of 1 ms, the plate +0.003 W over its 2001 contact steps.
  const double e_hand = 0.02 * 3.001, e_env = 0.003 * 2.001;
  assert_true(std::fabs(m.get("E_hand_in_j") - e_hand) < 1e-9);
  assert_true(std::fabs(m.get("E_sum_final_j") - (e_hand + e_env)) < 1e-9);
  assert_true(m.get("E_sum_min_j") == 0.0);
  assert_true(std::fabs(m.get("contact_force_mean_n") - 3.0) < 1e-12);
  assert_true(m.get("force_tracking_rmse_n") < 1e-12);
  // Contact from hand time 1.0 s to 3.0 s; counted from 0.3 s into it.
  assert_true(std::fabs(m.get("contact_samples") - 1701.0) <= 1.0);
}

void test_metrics_known(void **) {
  const std::string p = g_dir + "/run.lcmlog";
  write_run(p, false);
  const d6sim::Metrics m = d6log::bilateral_metrics_from_log(p, params(), {});
  check_known(m);
  assert_true(m.get("invalid_samples") == 0);
  assert_true(m.get("log_truncated") == 0);
}

void test_metrics_junk(void **) {
  const std::string p = g_dir + "/junk.lcmlog";
  write_run(p, true);
  const d6sim::Metrics m = d6log::bilateral_metrics_from_log(p, params(), {});
  check_known(m);
  assert_true(m.get("invalid_samples") > 400);
  assert_true(m.get("undecodable_msgs") > 800);
}

void test_truncated(void **) {
  const std::string p = g_dir + "/whole.lcmlog";
  const int64_t n = write_run(p, true);
  std::ifstream in(p, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  uint64_t s = 12345;
  int64_t last_events = -1;
  std::vector<size_t> cuts = {0, 1, 27, 28, 29};
  for (int i = 0; i < 40; ++i) cuts.push_back(static_cast<size_t>(d6_splitmix64(&s) % bytes.size()));
  std::sort(cuts.begin(), cuts.end());
  for (size_t cut : cuts) {
    const std::string q = g_dir + "/cut.lcmlog";
    std::ofstream(q, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(cut));
    d6log::LogReader r(q);
    d6log::Event e;
    int64_t k = 0;
    while (r.next(e)) ++k;
    assert_true(k <= n);
    assert_true(k >= last_events);  // a longer prefix never reads fewer events
    last_events = k;
    if (cut > 0 && k < n) assert_true(r.truncated());
    try {
      const d6sim::Metrics m = d6log::bilateral_metrics_from_log(q, params(), {});
      assert_true(std::isfinite(m.get("E_sum_final_j")));
    } catch (const d6log::LogError &) {
      // a prefix without both sides' truth: a clear error, not a crash
    }
  }
}

std::string run(const std::string &cmd, int &rc) {
  std::string out;
  FILE *f = popen(cmd.c_str(), "r");
  char buf[4096];
  size_t k;
  while ((k = fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, k);
  const int st = pclose(f);
  rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return out;
}

void test_binary(void **) {
  const char *bd = std::getenv("D6_BIN_DIR");
  const std::string bin = std::string(bd ? bd : "build/bin") + "/d6-log";
  const std::string p = g_dir + "/cli.lcmlog";
  write_run(p, false);
  int rc = 0;
  std::string out = run(bin + " channels " + p, rc);
  assert_int_equal(rc, 0);
  assert_non_null(std::strstr(out.c_str(), "L.SIM_TRUTH"));
  std::istringstream ss(out);
  std::string line;
  bool seen = false;
  while (std::getline(ss, line)) {
    char ch[64], type[64];
    unsigned long long n = 0;
    double rate = 0;
    if (std::sscanf(line.c_str(), "%63s %63s %llu %lf", ch, type, &n, &rate) == 4 &&
        std::string(ch) == "F.DELTA6_SAMPLE") {
      assert_string_equal(type, "delta6_sample_t");
      assert_int_equal(n, 3501);
      assert_true(std::fabs(rate - 1000.0) < 1.0);
      seen = true;
    }
  }
  assert_true(seen);
  out = run(bin + " csv " + p + " F.DELTA6_SAMPLE 2>/dev/null", rc);
  assert_int_equal(rc, 0);
  std::istringstream cs(out);
  std::getline(cs, line);
  assert_true(line.rfind("log_time_us,t_ns,sensor_t_ns,sensor_seq,node,status,valid,wrench_tcp_n_nm[0]", 0) == 0);
  int rows = 0;
  while (std::getline(cs, line)) ++rows;
  assert_int_equal(rows, 3501);
  const std::string mj = g_dir + "/metrics.json";
  run(bin + " metrics " + p + " --out " + mj + " >/dev/null", rc);
  assert_int_equal(rc, 0);
  std::ifstream mf(mj);
  const std::string json((std::istreambuf_iterator<char>(mf)), std::istreambuf_iterator<char>());
  for (const char *k : {"\"E_sum_min_j\"", "\"E_sum_final_j\"", "\"contact_force_mean_n\"", "\"force_tracking_rmse_n\"",
                        "\"osc_growth_ratio\""})
    assert_non_null(std::strstr(json.c_str(), k));
  run(bin + " csv " + p + " NO_SUCH 2>/dev/null", rc);
  assert_int_equal(rc, 1);
  run(bin + " channels " + g_dir + "/missing.lcmlog 2>/dev/null", rc);
  assert_int_equal(rc, 1);
  run(bin + " metrics " + p + " --out " + mj + " --set bilateral.nope=1 2>/dev/null", rc);
  assert_int_equal(rc, 2);
  run(bin + " bogus 2>/dev/null", rc);
  assert_int_equal(rc, 2);
}

void test_merge(void **) {
  const char *bd = std::getenv("D6_BIN_DIR");
  const std::string bin = std::string(bd ? bd : "build/bin") + "/d6-log";
  // The run split in two logs by channel (as two hosts record it).
  const std::string whole = g_dir + "/whole.lcmlog", a = g_dir + "/a.lcmlog", b = g_dir + "/b.lcmlog";
  const int64_t n = write_run(whole, true);
  {
    Writer wa(a), wb(b);
    d6log::LogReader r(whole);
    d6log::Event e;
    while (r.next(e)) (e.channel.rfind("L.", 0) == 0 ? wa : wb).raw(e.channel, e.data, e.timestamp_us);
  }
  const std::string out = g_dir + "/merged.lcmlog";
  int rc = 0;
  run(bin + " merge --out " + out + " " + a + " " + b + " >/dev/null", rc);
  assert_int_equal(rc, 0);
  d6log::LogReader r(out);
  d6log::Event e;
  int64_t count = 0, last_t = INT64_MIN, prev_seq = -1, samples = 0;
  while (r.next(e)) {
    assert_true(e.timestamp_us >= last_t);  // in time order
    last_t = e.timestamp_us;
    ++count;
    d6lcm::delta6_sample_t s;
    if (e.channel == "F.DELTA6_SAMPLE" && d6log::decode_as(e.data, s)) {  // each input's order kept
      assert_true(s.sensor_seq > prev_seq);
      prev_seq = s.sensor_seq;
      ++samples;
    }
  }
  assert_false(r.truncated());
  assert_int_equal(count, n);
  assert_int_equal(samples, 3501);
  check_known(d6log::bilateral_metrics_from_log(out, params(), d6log::BilateralLogOptions{}));
  // An input cut inside an event: merged up to the cut, said on stderr.
  const long size = [&] {
    std::ifstream f(b, std::ios::binary | std::ios::ate);
    return static_cast<long>(f.tellg());
  }();
  assert_int_equal(truncate(b.c_str(), size - 7), 0);
  const std::string msg = run(bin + " merge --out " + out + " " + a + " " + b + " 2>&1", rc);
  assert_int_equal(rc, 0);
  assert_non_null(std::strstr(msg.c_str(), "truncated"));
  d6log::LogReader r3(out);
  count = 0;
  while (r3.next(e)) ++count;
  assert_int_equal(count, n - 1);
  // A missing input is a usage error; nothing is written.
  std::remove(out.c_str());
  run(bin + " merge --out " + out + " " + g_dir + "/missing.lcmlog 2>/dev/null", rc);
  assert_int_equal(rc, 2);
  assert_int_equal(access(out.c_str(), F_OK), -1);
}

// d6-log record on a private bus: messages on lane 0 and on the lanes of the
// high-rate channels (both sides) all reach the one log, each channel in
// order, and what was queued when SIGINT came too; with lanes=off the same
// on one port; an unwritable log is exit 1.
void record_case(const std::string &url) {
  const char *bd = std::getenv("D6_BIN_DIR");
  const std::string bin = std::string(bd ? bd : "build/bin") + "/d6-log";
  const std::string out = g_dir + "/rec.lcmlog";
  std::remove(out.c_str());
  const pid_t pid = fork();
  if (pid == 0) {
    execl(bin.c_str(), bin.c_str(), "record", "--lcm-url", url.c_str(), out.c_str(), static_cast<char *>(nullptr));
    _exit(127);
  }
  assert_true(pid > 0);
  // Until the recorder has opened its log and its lanes (its self-test), then 1 s more.
  for (int i = 0; i < 100 && access(out.c_str(), F_OK) != 0; ++i) usleep(20000);
  usleep(1000000);
  d6::rt::Bus bus(url);
  const std::vector<std::string> chans = {"L.DELTA6_SAMPLE", "F.DELTA6_SAMPLE", "L.ARM_STATE", "F.ARM_COMMAND", "L.SIM_TRUTH",
                                          "HEALTH"};
  constexpr int kPer = 200;
  for (int k = 0; k < kPer; ++k)
    for (const auto &c : chans) {
      d6lcm::delta6_sample_t s{};
      s.sensor_seq = k;
      assert_int_equal(bus.publish(c, s), 0);
      if (k % 10 == 0) usleep(2000);  // paced: one port (lanes=off) has one socket buffer
    }
  kill(pid, SIGINT);
  int st = 0;
  assert_int_equal(waitpid(pid, &st, 0), pid);
  assert_true(WIFEXITED(st));
  assert_int_equal(WEXITSTATUS(st), 0);
  std::map<std::string, int64_t> next;
  d6log::LogReader r(out);
  d6log::Event e;
  int64_t last_t = INT64_MIN;
  while (r.next(e)) {
    assert_true(e.timestamp_us >= last_t);  // the lanes' messages in time order
    last_t = e.timestamp_us;
    d6lcm::delta6_sample_t s;
    if (!d6log::decode_as(e.data, s)) continue;  // LCM's self-test
    assert_int_equal(s.sensor_seq, next[e.channel]);  // every message, in order
    ++next[e.channel];
  }
  for (const auto &c : chans) assert_int_equal(next[c], kPer);
}

void test_record(void **) {
  const std::string url = "udpm://239.255.76.67:" + std::to_string(42000 + getpid() % 500 * 20) + "?ttl=0";
  try {
    d6::rt::Bus probe(url);
  } catch (const d6::rt::BusError &e) {
    printf("skipped record: %s\n", e.what());
    return;
  }
  record_case(url);
  record_case(url + "&lanes=off");
  const char *bd = std::getenv("D6_BIN_DIR");
  const std::string bin = std::string(bd ? bd : "build/bin") + "/d6-log";
  int rc = 0;
  run(bin + " record --lcm-url \"" + url + "\" " + g_dir + "/no/such/dir/x.lcmlog 2>/dev/null", rc);
  assert_int_equal(rc, 1);
  run(bin + " record --lcm-url \"" + url + "&lanes=maybe\" " + g_dir + "/x.lcmlog 2>/dev/null", rc);
  assert_int_equal(rc, 2);
}

}  // namespace

int main() {
  char tmpl[] = "/tmp/d6log-test-XXXXXX";
  if (!mkdtemp(tmpl)) return 1;
  g_dir = tmpl;
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_metrics_known),
      cmocka_unit_test(test_metrics_junk),
      cmocka_unit_test(test_truncated),
      cmocka_unit_test(test_binary),
      cmocka_unit_test(test_merge),
      cmocka_unit_test(test_record),
  };
  const int rc = cmocka_run_group_tests(tests, nullptr, nullptr);
  std::system(("rm -rf " + g_dir).c_str());
  return rc;
}

// d6-server's session rules (SessionTable) and its session log (SessionLog):
// pairing, refusal with a reason, silent sides, stop; the log reads back, and
// a log cut at any byte reads every record before the cut.
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "d6_splitmix.h"
#include "d6lcm/server_relay_t.hpp"
#include "session_log.hpp"
#include "sessions.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include "cmocka.hpp"

using namespace d6::server;

namespace {
const int64_t kMs = 1000000;

Guid guid(uint8_t v) {
  Guid g{};
  g.fill(v);
  return g;
}

void test_pairing_and_refusal(void **) {
  SessionTable t(1000 * kMs);
  AnnounceResult r = t.announce("s1", SideRole::kLeader, guid(1), "L", 0);
  assert_true(r.accepted && r.changed);
  assert_int_equal(static_cast<int>(t.find("s1")->state), static_cast<int>(State::kWaiting));
  r = t.announce("s1", SideRole::kLeader, guid(1), "L", 10 * kMs);  // heartbeat
  assert_true(r.accepted);
  assert_false(r.changed);
  r = t.announce("s1", SideRole::kFollower, guid(2), "F", 20 * kMs);
  assert_true(r.accepted && r.changed);
  assert_true(t.find("s1")->active());
  // A second leader (and a second follower) is refused and told why.
  r = t.announce("s1", SideRole::kLeader, guid(3), "L2", 30 * kMs);
  assert_false(r.accepted);
  assert_non_null(std::strstr(r.reason.c_str(), "already has a leader"));
  r = t.announce("s1", SideRole::kFollower, guid(4), "F2", 30 * kMs);
  assert_false(r.accepted);
  assert_non_null(std::strstr(r.reason.c_str(), "already has a follower"));
  // One participant can't be both sides.
  r = t.announce("s2", SideRole::kLeader, guid(5), "X", 0);
  assert_true(r.accepted);
  r = t.announce("s2", SideRole::kFollower, guid(5), "X", 0);
  assert_false(r.accepted);
  // Sessions are independent.
  assert_true(t.find("s1")->active());
  assert_false(t.find("s2")->active());
  assert_true(t.find("s1")->is_side(SideRole::kLeader, guid(1)));
  assert_false(t.find("s1")->is_side(SideRole::kLeader, guid(3)));
}

void test_silent_side_ends_its_part(void **) {
  SessionTable t(500 * kMs);
  t.announce("s1", SideRole::kLeader, guid(1), "L", 0);
  t.announce("s1", SideRole::kFollower, guid(2), "F", 0);
  for (int64_t now = 0; now <= 400 * kMs; now += 20 * kMs) {
    assert_true(t.seen("s1", SideRole::kLeader, guid(1), now));
    assert_true(t.seen("s1", SideRole::kFollower, guid(2), now));
    assert_true(t.expire(now).empty());
  }
  assert_false(t.seen("s1", SideRole::kLeader, guid(3), 400 * kMs));  // not the side: no liveness
  // The leader stops; the follower goes on.
  for (int64_t now = 420 * kMs; now <= 1000 * kMs; now += 20 * kMs) {
    t.seen("s1", SideRole::kFollower, guid(2), now);
    const auto changed = t.expire(now);
    if (now - 400 * kMs > 500 * kMs) {
      assert_int_equal(changed.size(), 1);
      break;
    }
    assert_true(changed.empty());
  }
  const Session *s = t.find("s1");
  assert_false(s->side[0].present);
  assert_true(s->side[1].present);
  assert_int_equal(static_cast<int>(s->state), static_cast<int>(State::kWaiting));
  assert_non_null(std::strstr(s->reason.c_str(), "leader silent"));
  // The slot is free: a new leader may take it.
  AnnounceResult r = t.announce("s1", SideRole::kLeader, guid(7), "L-new", 1050 * kMs);
  assert_true(r.accepted && r.changed);
  assert_true(t.find("s1")->active());
}

void test_stop_releases_both(void **) {
  SessionTable t(1000 * kMs);
  t.announce("s1", SideRole::kLeader, guid(1), "L", 0);
  t.announce("s1", SideRole::kFollower, guid(2), "F", 0);
  assert_true(t.stop("s1", "the leader"));
  assert_false(t.stop("nope", "x"));
  const Session *s = t.find("s1");
  assert_int_equal(static_cast<int>(s->state), static_cast<int>(State::kStopped));
  assert_false(s->side[0].present || s->side[1].present);
  // The released participants' heartbeats don't restart it...
  assert_false(t.announce("s1", SideRole::kLeader, guid(1), "L", 10 * kMs).accepted);
  assert_int_equal(static_cast<int>(t.find("s1")->state), static_cast<int>(State::kStopped));
  // ...new participants may.
  assert_true(t.announce("s1", SideRole::kLeader, guid(8), "L", 20 * kMs).accepted);
  assert_true(t.announce("s1", SideRole::kFollower, guid(9), "F", 20 * kMs).accepted);
  assert_true(t.find("s1")->active());
}

std::string tmp_path(const char *name) {
  char dir[] = "/tmp/d6-session-log-XXXXXX";
  assert_non_null(mkdtemp(dir));
  return std::string(dir) + "/" + name;
}

void test_log_round_trip_and_cut(void **) {
  const std::string path = tmp_path("s1.lcmlog");
  uint64_t s = 5;
  std::vector<int64_t> seqs;
  {
    SessionLog log(path, 50 * kMs);
    for (int i = 0; i < 300; ++i) {
      d6lcm::server_relay_t r;
      r.session = "s1";
      r.direction = static_cast<int8_t>(1 + i % 2);
      r.outcome = static_cast<int8_t>(d6_splitmix64(&s) % 7);
      r.seq = static_cast<int64_t>(d6_splitmix64(&s) >> 20);
      r.source_time_ns = i;
      r.receive_ns = i + 1;
      r.forward_ns = i + 2;
      r.net = i % 3 ? "poor" : "local";
      assert_true(log.write("SERVER_RELAY", r, i * kMs));
      seqs.push_back(r.seq);
    }
    assert_int_equal(log.records(), 300);
  }
  std::vector<long> ends;  // file offset after each record
  long n = read_log(path, [&](const std::string &ch, const void *data, int32_t size, int64_t) {
    assert_string_equal(ch.c_str(), "SERVER_RELAY");
    d6lcm::server_relay_t r;
    assert_int_equal(r.decode(data, 0, size), size);
    assert_int_equal(r.seq, seqs[ends.size()]);
    assert_int_equal(r.forward_ns, static_cast<int64_t>(ends.size()) + 2);
    ends.push_back(0);
  });
  assert_int_equal(n, 300);
  // Record boundaries: header 28 bytes + channel + data.
  FILE *f = std::fopen(path.c_str(), "rb");
  std::vector<unsigned char> bytes;
  for (int c; (c = std::fgetc(f)) != EOF;) bytes.push_back(static_cast<unsigned char>(c));
  std::fclose(f);
  std::vector<size_t> boundary{0};
  for (size_t off = 0; off + 28 <= bytes.size();) {
    auto be32 = [&](size_t o) { return (size_t(bytes[o]) << 24) | (size_t(bytes[o + 1]) << 16) | (size_t(bytes[o + 2]) << 8) | bytes[o + 3]; };
    off += 28 + be32(off + 20) + be32(off + 24);
    boundary.push_back(off);
  }
  assert_int_equal(boundary.back(), bytes.size());
  // Cut at random bytes: liblcm's reader returns exactly the complete records.
  const std::string cut = path + ".cut";
  for (int k = 0; k < 60; ++k) {
    const size_t at = static_cast<size_t>(d6_splitmix64(&s) % bytes.size());
    FILE *o = std::fopen(cut.c_str(), "wb");
    std::fwrite(bytes.data(), 1, at, o);
    std::fclose(o);
    long complete = 0;
    while (static_cast<size_t>(complete + 1) < boundary.size() && boundary[static_cast<size_t>(complete + 1)] <= at)
      ++complete;
    const long got = read_log(cut, [](const std::string &, const void *, int32_t, int64_t) {});
    assert_int_equal(got, complete);
  }
  std::remove(cut.c_str());
  std::remove(path.c_str());
}

void test_log_flush_period(void **) {
  const std::string path = tmp_path("s2.lcmlog");
  SessionLog log(path, 50 * kMs);
  d6lcm::server_relay_t r;
  r.session = "s2";
  r.net = "local";
  log.write("SERVER_RELAY", r, 0);
  assert_int_equal(log.flush_due_ns(), 50 * kMs);
  // Not yet flushed: another reader sees nothing (stdio buffer).
  assert_int_equal(read_log(path, [](const std::string &, const void *, int32_t, int64_t) {}), 0);
  log.maybe_flush(49 * kMs);
  assert_int_equal(read_log(path, [](const std::string &, const void *, int32_t, int64_t) {}), 0);
  log.maybe_flush(50 * kMs);
  assert_int_equal(read_log(path, [](const std::string &, const void *, int32_t, int64_t) {}), 1);
  assert_int_equal(log.flush_due_ns(), INT64_MAX);
  // A write after the period flushes at once.
  log.write("SERVER_RELAY", r, 60 * kMs);
  log.write("SERVER_RELAY", r, 120 * kMs);
  assert_int_equal(read_log(path, [](const std::string &, const void *, int32_t, int64_t) {}), 3);
  std::remove(path.c_str());
}

void test_log_unwritable(void **) {
  bool threw = false;
  try {
    SessionLog log("/nonexistent-dir/x/s.lcmlog", kMs);
  } catch (const std::runtime_error &e) {
    threw = std::string(e.what()).find("/nonexistent-dir/x/s.lcmlog") != std::string::npos;
  }
  assert_true(threw);
}
}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_pairing_and_refusal),   cmocka_unit_test(test_silent_side_ends_its_part),
      cmocka_unit_test(test_stop_releases_both),    cmocka_unit_test(test_log_round_trip_and_cut),
      cmocka_unit_test(test_log_flush_period),      cmocka_unit_test(test_log_unwritable),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}

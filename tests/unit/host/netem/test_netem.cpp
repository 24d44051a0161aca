// Network emulation model: Table I statistics, seeded determinism, ordering.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "netem/netem.hpp"

// After the C++ headers: cmocka.h defines a fail() macro.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include "cmocka.hpp"

using namespace d6::netem;

namespace {
const std::int64_t kPeriodNs = 20000000;  // f_tele = 50 Hz

struct Stats {
  double mean_s = 0, std_s = 0, loss = 0;
  long inversions = 0;
};

Stats run(const LinkParams &p, int n) {
  Link l(p);
  double s = 0, s2 = 0;
  long got = 0, inv = 0;
  std::int64_t last = INT64_MIN;
  for (int i = 0; i < n; ++i) {
    const Fate f = l.transmit(i * kPeriodNs);
    if (f.lost) continue;
    const double d = f.delay_ns * 1e-9;
    s += d;
    s2 += d * d;
    ++got;
    if (f.arrival_ns < last) ++inv;
    if (f.arrival_ns > last) last = f.arrival_ns;
  }
  Stats st;
  st.mean_s = s / static_cast<double>(got);
  st.std_s = std::sqrt(s2 / static_cast<double>(got) - st.mean_s * st.mean_s);
  st.loss = 1.0 - static_cast<double>(got) / n;
  st.inversions = inv;
  assert_int_equal(l.sent(), n);
  assert_int_equal(l.lost(), n - got);
  return st;
}
}  // namespace

static void table_i_profiles(void **) {
  assert_int_equal(profiles().size(), 4);
  const char *names[] = {"local", "good", "fair", "poor"};
  const double mean[] = {0, 0.040, 0.080, 0.120}, sd[] = {0, 0.010, 0.020, 0.040},
               loss[] = {0, 0, 0.005, 0.01};
  for (int i = 0; i < 4; ++i) {
    const auto p = profile_by_name(names[i]);
    assert_true(p.has_value());
    assert_string_equal(p->name, names[i]);
    assert_true(p->delay_mean_s == mean[i] && p->delay_std_s == sd[i] &&
                p->loss_probability == loss[i]);
  }
  assert_false(profile_by_name("Poor").has_value());
  assert_false(profile_by_name("").has_value());
}

// Over 200 000 packets per profile: mean and standard deviation of the delay
// within 0.5 ms, loss rate within 0.1 % (≥ 4 standard errors each).
static void statistics_match_profiles(void **) {
  for (const Profile &pr : profiles()) {
    const Stats st = run(pr.link(1234), 200000);
    print_message("%-5s mean %.2f ms std %.2f ms loss %.3f %%\n", pr.name, st.mean_s * 1e3,
                  st.std_s * 1e3, st.loss * 100);
    assert_true(std::fabs(st.mean_s - pr.delay_mean_s) < 5e-4);
    assert_true(std::fabs(st.std_s - pr.delay_std_s) < 5e-4);
    assert_true(std::fabs(st.loss - pr.loss_probability) < 1e-3);
  }
  // Local is exact: zero delay, no loss.
  const Stats local = run(kLocal.link(9), 1000);
  assert_true(local.mean_s == 0.0 && local.std_s == 0.0 && local.loss == 0.0);
}

static void seeded_determinism(void **) {
  Link a(kPoor.link(42)), b(kPoor.link(42)), c(kPoor.link(43));
  int differ = 0;
  for (int i = 0; i < 10000; ++i) {
    const Fate fa = a.transmit(i * kPeriodNs), fb = b.transmit(i * kPeriodNs),
               fc = c.transmit(i * kPeriodNs);
    assert_true(fa.lost == fb.lost);
    assert_true(fa.arrival_ns == fb.arrival_ns);
    if (fa.lost != fc.lost || fa.arrival_ns != fc.arrival_ns) ++differ;
  }
  assert_true(differ > 9000);
  // Portable generator: the first outputs for seed 42 are fixed.
  Rng r(42), r2(42);
  for (int i = 0; i < 100; ++i) assert_true(r.next_u64() == r2.next_u64());
  Rng u(7);
  double s = 0;
  for (int i = 0; i < 100000; ++i) {
    const double x = u.uniform();
    assert_true(x >= 0.0 && x < 1.0);
    s += x;
  }
  assert_true(std::fabs(s / 100000 - 0.5) < 0.005);
}

static void ordering(void **) {
  // Poor at 50 Hz: σ = 40 ms ≫ 20 ms spacing, so packets overtake when allowed...
  const Stats re = run(kPoor.link(5, true), 20000);
  assert_true(re.inversions > 1000);
  // ...and never in FIFO mode.
  const Stats fifo = run(kPoor.link(5, false), 20000);
  assert_int_equal(fifo.inversions, 0);
  assert_true(fifo.mean_s >= re.mean_s);
  // The delay line delivers in arrival order, FIFO ties by send order.
  DelayLine<int> line(kPoor.link(6, true));
  std::vector<std::int64_t> arrivals;
  int sent = 0, received = 0;
  for (std::int64_t now = 0; now < 20 * 1000000000LL; now += 1000000) {
    if (now % kPeriodNs == 0) {
      line.send(sent, now);
      ++sent;
    }
    int v;
    std::int64_t at;
    while (line.receive(now, v, &at)) {
      assert_true(at <= now);
      arrivals.push_back(at);
      ++received;
    }
  }
  for (std::size_t i = 1; i < arrivals.size(); ++i) assert_true(arrivals[i - 1] <= arrivals[i]);
  assert_true(received + static_cast<int>(line.in_flight()) ==
              sent - static_cast<int>(line.link().lost()));
  DelayLine<int> zero(kLocal.link(1));
  for (int i = 0; i < 5; ++i) assert_true(zero.send(i, 100));
  for (int i = 0; i < 5; ++i) {
    int v = -1;
    assert_true(zero.receive(100, v));
    assert_int_equal(v, i);
  }
  int v;
  assert_false(zero.receive(100, v));
  assert_false(zero.next_arrival_ns().has_value());
}

static void invalid_params_are_named(void **) {
  LinkParams p;
  p.delay_mean_s = -0.01;
  assert_string_equal(p.invalid_field().c_str(), "delay_mean_s");
  p = LinkParams{};
  p.delay_std_s = NAN;
  assert_string_equal(p.invalid_field().c_str(), "delay_std_s");
  p = LinkParams{};
  p.loss_probability = 1.5;
  assert_string_equal(p.invalid_field().c_str(), "loss_probability");
  Link l(p);
  assert_false(l.ok());
  assert_string_equal(l.invalid_field().c_str(), "loss_probability");
  assert_true(l.transmit(0).lost);  // an invalid link carries nothing
  p.loss_probability = 1.0;
  Link all_lost(p);
  assert_true(all_lost.ok());
  for (int i = 0; i < 100; ++i) assert_true(all_lost.transmit(i).lost);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(table_i_profiles),         cmocka_unit_test(statistics_match_profiles),
      cmocka_unit_test(seeded_determinism),       cmocka_unit_test(ordering),
      cmocka_unit_test(invalid_params_are_named),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

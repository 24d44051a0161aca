// Histogram percentiles against a sorted reference on random samples; the
// periodic loop keeps its period and counts a stall as deadline misses.
#include <unistd.h>

#include <algorithm>
#include <vector>

#include "cmocka.hpp"
#include "d6_splitmix.h"
#include "runtime/clock.hpp"
#include "runtime/loop.hpp"
#include "runtime/stats.hpp"

static void test_histogram_percentiles(void **) {
  uint64_t rng = 42;
  for (int trial = 0; trial < 20; ++trial) {
    d6::rt::Histogram h;
    std::vector<int64_t> v;
    const int n = 1000 + 500 * trial;
    for (int i = 0; i < n; ++i) {
      const int64_t x = static_cast<int64_t>(d6_splitmix_unit(&rng) * 2e6);  // 0..2 ms
      v.push_back(x);
      h.add(x);
    }
    std::sort(v.begin(), v.end());
    for (double p : {0.5, 0.9, 0.99}) {
      const int64_t ref = v[static_cast<size_t>(p * n + 0.5) - 1];
      const int64_t got = h.percentile_ns(p);
      // Bin upper edge: at most one bin above the exact order statistic, never below it.
      assert_true(got >= ref);
      assert_true(got - ref <= d6::rt::Histogram::kBinNs);
    }
    assert_true(h.max_ns() == v.back());
    assert_true(h.count() == static_cast<uint64_t>(n));
  }
  d6::rt::Histogram e;
  assert_true(e.percentile_ns(0.99) == 0);
  e.add(-5);  // clamped, not UB
  e.add(int64_t{1} << 40);  // overflow bin
  assert_true(e.percentile_ns(1.0) == (int64_t{1} << 40));
}

static void test_loop(void **) {
  const int64_t made = d6::rt::now_ns();
  d6::rt::PeriodicLoop loop(2000000);  // 500 Hz
  int64_t first = 0, last = 0;
  for (int i = 0; i < 50; ++i) {
    const int64_t s = loop.wait_next();
    // Never early; scheduled times are whole periods apart (more than one when
    // a loaded machine made the loop miss a tick: skipped, never bunched).
    assert_true(d6::rt::now_ns() >= s);
    if (i == 0) first = s;
    if (last) assert_true(s - last >= 2000000 && (s - last) % 2000000 == 0);
    last = s;
  }
  // The first tick is one period after the loop was made; 50 ticks span at
  // least 49 periods. (Measured from the schedule, not from a clock read after
  // the loop was made: a preemption in between shifts that read, not the loop.)
  assert_true(first >= made + 2000000);
  assert_true(last - first >= 49 * 2000000LL);
  // A 20 ms stall misses ~10 ticks; they are skipped, not run in a burst.
  usleep(20000);
  const uint64_t before = loop.deadline_misses();
  const int64_t a = loop.wait_next();
  const int64_t b = loop.wait_next();
  assert_true(loop.deadline_misses() - before >= 8);
  assert_true(b - a >= 2000000);
  assert_true(d6::rt::now_ns() >= b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_histogram_percentiles),
      cmocka_unit_test(test_loop),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}

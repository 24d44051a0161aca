// rt::apply_realtime puts every thread of the process on SCHED_FIFO, also
// one a library started before the call (as LCM's udpm receive thread is),
// and threads started afterwards inherit it. Skipped (77) where SCHED_FIFO
// is not permitted.
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <thread>

#include "runtime/process.hpp"

#include "cmocka.hpp"  // last: its fail() macro breaks the standard headers

// The kernel's view of one thread (glibc's pthread_getschedparam may answer
// from its own cache).
static int policy_of(pid_t tid, int *prio) {
  sched_param sp{};
  if (sched_getparam(tid, &sp) != 0) return -1;
  *prio = sp.sched_priority;
  return sched_getscheduler(tid);
}

static pid_t tid_self() { return static_cast<pid_t>(syscall(SYS_gettid)); }

static void test_every_thread(void **) {
  std::atomic<bool> stop{false};
  std::atomic<pid_t> before_tid{0};
  std::thread before([&] {
    before_tid = tid_self();
    while (!stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  while (before_tid.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  int prio = 0;
  assert_int_equal(policy_of(before_tid, &prio), SCHED_OTHER);
  (void)d6::rt::apply_realtime(7, true);  // false if mlockall is refused (e.g. under a sanitizer); the policy is what counts
  assert_int_equal(policy_of(tid_self(), &prio), SCHED_FIFO);
  assert_int_equal(prio, 7);
  assert_int_equal(policy_of(before_tid, &prio), SCHED_FIFO);  // started before the call
  assert_int_equal(prio, 7);
  int after_policy = -1, after_prio = 0;
  std::thread after([&] { after_policy = policy_of(tid_self(), &after_prio); });
  after.join();
  assert_int_equal(after_policy, SCHED_FIFO);  // inherited
  assert_int_equal(after_prio, 7);
  stop = true;
  before.join();
}

static void test_disabled(void **) {
  assert_false(d6::rt::apply_realtime(7, false));  // --no-realtime: says so, changes nothing
}

int main() {
  sched_param sp{};
  sp.sched_priority = 1;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
    std::printf("skipped: SCHED_FIFO is not permitted here\n");
    return 77;
  }
  sp.sched_priority = 0;
  sched_setscheduler(0, SCHED_OTHER, &sp);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_disabled),
      cmocka_unit_test(test_every_thread),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}

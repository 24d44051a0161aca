// d6cat against a protocol peer on a private udp bus: commands with ACK,
// decoded sample lines, --count, SIGINT, and one-line errors.
#include <fcntl.h>
#include <setjmp.h>
#include <signal.h>
#include <spawn.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/wait.h>
#include <unistd.h>
#include "cmocka.hpp"

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "responder.hpp"
#include "test_util.hpp"

extern char **environ;

namespace {

std::string d6cat_path() {
  const char *bin = std::getenv("D6_BIN_DIR");
  return std::string(bin != nullptr ? bin : ".") + "/d6cat";
}

struct Run {
  int status = -1;
  std::string out, err;
};

// Runs d6cat with args; sends SIGINT after sigint_after_ms if >= 0.
Run run(const std::vector<std::string> &args, int sigint_after_ms = -1) {
  int out_pipe[2], err_pipe[2];
  assert_int_equal(pipe(out_pipe), 0);
  assert_int_equal(pipe(err_pipe), 0);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err_pipe[1], 2);
  posix_spawn_file_actions_addclose(&fa, out_pipe[0]);
  posix_spawn_file_actions_addclose(&fa, err_pipe[0]);
  std::vector<std::string> full = {d6cat_path()};
  full.insert(full.end(), args.begin(), args.end());
  std::vector<char *> argv;
  for (auto &s : full) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid;
  assert_int_equal(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (sigint_after_ms >= 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(sigint_after_ms));
    kill(pid, SIGINT);
  }
  Run r;
  auto slurp = [](int fd, std::string &dst) {
    char buf[4096];
    ssize_t n;
    while ((n = read(fd, buf, sizeof buf)) > 0) dst.append(buf, static_cast<size_t>(n));
    close(fd);
  };
  std::thread t([&] { slurp(err_pipe[0], r.err); });
  slurp(out_pipe[0], r.out);
  t.join();
  int st = 0;
  waitpid(pid, &st, 0);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
}

int count_lines(const std::string &s, const std::string &needle) {
  int n = 0;
  size_t pos = 0;
  while ((pos = s.find(needle, pos)) != std::string::npos) {
    ++n;
    pos += needle.size();
  }
  return n;
}

}  // namespace

static void test_commands_and_samples(void **) {
  const std::string uri = d6test::private_bus(0);
  d6test::ResponderConfig cfg;
  cfg.node = 4;
  d6test::Responder resp(d6::can::open_port(uri), cfg);
  Run r = run({"--can", uri, "--node", "4", "--tare", "--query", "--listen", "--count", "25"});
  assert_int_equal(r.status, 0);
  assert_true(r.out.find("ack tare ok") != std::string::npos);
  assert_true(r.out.find("ack query ok") != std::string::npos);
  assert_true(r.out.find("status node=4 faults=0x0000 streaming content=wrench+pose") !=
              std::string::npos);
  assert_true(r.out.find("config_crc=0xc0ffee11") != std::string::npos);
  assert_int_equal(count_lines(r.out, " node=4 seq="), 25);
  assert_true(r.out.find("F=[") != std::string::npos);
  assert_true(r.out.find("X=[") != std::string::npos);
  assert_true(r.err.find("d6cat: printed 25;") != std::string::npos);
  assert_true(r.err.find(", 0 dropped at the port") != std::string::npos);

  r = run({"--can", uri, "--node", "4", "--rate", "500", "--content", "raw", "--layout", "fd",
           "--listen", "--count", "10"});
  assert_int_equal(r.status, 0);
  assert_true(r.out.find("ack set-stream rate=500 content=raw layout=fd ok") != std::string::npos);
  assert_true(r.out.find("raw=[") != std::string::npos);

  r = run({"--can", uri, "--node", "4", "--frames", "--count", "5"});
  assert_int_equal(r.status, 0);
  assert_true(r.out.find("FD_RAW node=4") != std::string::npos ||
              r.out.find("STATUS node=4") != std::string::npos);

  // SIGINT ends listening cleanly (exit 0, summary printed).
  r = run({"--can", uri, "--node", "4", "--quiet"}, 300);
  assert_int_equal(r.status, 0);
  assert_true(r.err.find("samples") != std::string::npos);
}

static void test_errors(void **) {
  const std::string uri = d6test::private_bus(1);  // nobody there
  Run r = run({"--can", uri, "--node", "7", "--stop", "--timeout-ms", "50"});
  assert_int_equal(r.status, 1);
  assert_int_equal(count_lines(r.err, "\n"), 1);
  assert_true(r.err.find("d6cat: stop: timeout") != std::string::npos);
  r = run({"--can", "bogus:0"});
  assert_int_equal(r.status, 2);  // a malformed URI is a usage error
  assert_int_equal(count_lines(r.err, "\n"), 1);
  r = run({"--can", uri, "--rate", "0"});
  assert_int_equal(r.status, 2);
  r = run({"--node", "3"});
  assert_int_equal(r.status, 2);
  r = run({"--help"});
  assert_int_equal(r.status, 0);
  assert_true(r.out.find("usage: d6cat") != std::string::npos);
}

// A sensor on protocol version 1 (other wire scales): d6cat refuses its
// samples with one line naming both versions, exit 1; --query too; --frames
// still prints the frames and warns once.
static void test_protocol_mismatch(void **) {
  const std::string uri = d6test::private_bus(2);
  d6test::ResponderConfig cfg;
  cfg.node = 5;
  cfg.protocol = static_cast<uint8_t>(D6_CAN_PROTOCOL_VERSION - 1U);
  d6test::Responder resp(d6::can::open_port(uri), cfg);
  Run r = run({"--can", uri, "--node", "5", "--duration", "3", "--quiet"});
  assert_int_equal(r.status, 1);
  assert_int_equal(count_lines(r.err, "\n"), 1);
  assert_true(r.err.find("speaks CAN protocol version 1, this host version 2") !=
              std::string::npos);
  r = run({"--can", uri, "--node", "5", "--query"});
  assert_int_equal(r.status, 1);
  assert_true(r.out.find("protocol=1") != std::string::npos);
  assert_true(r.err.find("protocol version 1") != std::string::npos);
  r = run({"--can", uri, "--node", "5", "--frames", "--duration", "0.4"});
  assert_int_equal(r.status, 0);
  assert_true(r.out.find("INFO node=5 fw=0.1.0 protocol=1") != std::string::npos);
  assert_int_equal(count_lines(r.err, "speaks CAN protocol version 1"), 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_commands_and_samples),
                                     cmocka_unit_test(test_errors),
                                     cmocka_unit_test(test_protocol_mismatch)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}

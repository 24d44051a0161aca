// The virtual sensor's counts line: valid samples, every fault token through
// the real ERCK decoder, malformed lines.
// clang-format off
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
// clang-format on

#include "counts_line.h"

typedef uint8_t frames_t[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES];

static void test_valid_line(void **state) {
  (void)state;
  frames_t f;
  uint8_t bus[6];
  assert_int_equal(d6v_parse_counts_line("0 1 8191 8192 16383 42\n", f, bus), D6V_LINE_SAMPLE);
  const uint16_t want[6] = {0, 1, 8191, 8192, 16383, 42};
  for (int i = 0; i < 6; ++i) {
    uint16_t a = 0;
    assert_int_equal(d6_erck_decode(f[i], &a), 0);
    assert_int_equal(a, want[i]);
    assert_int_equal(bus[i], 0);
  }
  assert_int_equal(d6v_parse_counts_line("  1\t2 3 4 5 6  # comment", f, bus), D6V_LINE_SAMPLE);
}

static void test_fault_tokens(void **state) {
  (void)state;
  frames_t f;
  uint8_t bus[6];
  assert_int_equal(d6v_parse_counts_line("D U M1234 F200 S W", f, bus), D6V_LINE_SAMPLE);
  assert_int_equal(d6_erck_decode(f[0], NULL), D6_ERCK_F_DISCONNECTED);
  assert_int_equal(d6_erck_decode(f[1], NULL), D6_ERCK_F_DISCONNECTED);
  assert_int_equal(d6_erck_decode(f[2], NULL), D6_ERCK_F_MISMATCH);
  assert_int_equal(d6_erck_decode(f[3], NULL), D6_ERCK_F_MISMATCH);
  assert_int_equal(d6_erck_decode(f[4], NULL), D6_ERCK_F_DIAG | D6_ERCK_F_FIELD_STRONG);
  assert_int_equal(d6_erck_decode(f[5], NULL), D6_ERCK_F_DIAG | D6_ERCK_F_FIELD_WEAK);
  assert_int_equal(d6v_parse_counts_line("1 2 3 4 5 B", f, bus), D6V_LINE_SAMPLE);
  assert_int_equal(bus[5], D6_ERCK_F_BUS);
  assert_int_equal(bus[4], 0);
  assert_int_equal(d6v_parse_counts_line("1 2 3 4 5 m", f, bus), D6V_LINE_SAMPLE);
}

static void test_malformed(void **state) {
  (void)state;
  frames_t f;
  uint8_t bus[6];
  assert_int_equal(d6v_parse_counts_line("", f, bus), D6V_LINE_SKIP);
  assert_int_equal(d6v_parse_counts_line("   \n", f, bus), D6V_LINE_SKIP);
  assert_int_equal(d6v_parse_counts_line("# 1 2 3", f, bus), D6V_LINE_SKIP);
  const char *bad[] = {"1 2 3 4 5",    "1 2 3 4 5 6 7",         "1 2 3 4 5 16384",
                       "1 2 3 4 5 -1", "1 2 3 4 5 6x",          "1 2 3 4 5 Q",
                       "1,2,3,4,5,6",  "1 2 3 4 5 99999999999", "1 2 3 4 5 M-3"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i)
    assert_int_equal(d6v_parse_counts_line(bad[i], f, bus), D6V_LINE_ERROR);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_valid_line),
      cmocka_unit_test(test_fault_tokens),
      cmocka_unit_test(test_malformed),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

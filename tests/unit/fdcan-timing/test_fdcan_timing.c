// FDCAN bit timing of the STM32G431 driver: exact bit rates at 170 MHz for
// the protocol's 1 Mbit/s + 5 Mbit/s, limits of both phases, register
// encodings, DLC table.
// clang-format off
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
// clang-format on

#include "fdcan_timing.h"

static void check_exact(uint32_t clk, uint32_t bps, uint16_t sp, bool data) {
  g4_bit_timing_t t;
  assert_true(g4_fdcan_timing(clk, bps, sp, data, &t));
  const uint32_t tq = 1u + t.tseg1 + t.tseg2;
  assert_int_equal((uint64_t)t.brp * tq * bps, clk);
  const uint32_t sp_permille = 1000u * (1u + t.tseg1) / tq;
  assert_true(sp_permille + 60u >= sp && sp_permille <= sp + 60u);
  assert_true(t.sjw >= 1 && t.sjw <= t.tseg2);
  if (data) {
    assert_true(t.brp <= 32 && t.tseg1 <= 32 && t.tseg2 <= 16);
  } else {
    assert_true(t.brp <= 512 && t.tseg1 <= 256 && t.tseg2 <= 128);
  }
}

static void test_protocol_rates_at_170mhz(void **state) {
  (void)state;
  g4_bit_timing_t t;
  assert_true(g4_fdcan_timing(170000000u, 1000000u, 800u, false, &t));
  assert_int_equal(t.brp, 1);  // 170 quanta: 1 + 135 + 34
  assert_int_equal(t.tseg1, 135);
  assert_int_equal(t.tseg2, 34);
  assert_true(g4_fdcan_timing(170000000u, 5000000u, 750u, true, &t));
  assert_int_equal(t.brp, 1);  // 34 quanta
  assert_int_equal(1 + t.tseg1 + t.tseg2, 34);
  check_exact(170000000u, 500000u, 875u, false);
  check_exact(170000000u, 250000u, 875u, false);
  check_exact(170000000u, 2000000u, 800u, true);
  check_exact(80000000u, 8000000u, 750u, true);
}

static void test_impossible_rates(void **state) {
  (void)state;
  g4_bit_timing_t t;
  assert_false(g4_fdcan_timing(170000000u, 0u, 800u, false, &t));
  assert_false(g4_fdcan_timing(170000000u, 3000000u, 800u, true, &t));  // 56.67 clocks
  assert_false(g4_fdcan_timing(1000000u, 2000000u, 800u, false, &t));
  assert_false(g4_fdcan_timing(170000000u, 1000000u, 200u, false, &t));
  // 10 kbit/s at 170 MHz needs 17000 clocks: 512 × 33.2 — 425 × 40 works.
  check_exact(170000000u, 10000u, 800u, false);
}

static void test_register_encoding(void **state) {
  (void)state;
  const g4_bit_timing_t n = {1, 135, 34, 34};
  assert_int_equal(g4_fdcan_nbtp(&n), (33u << 25) | (0u << 16) | (134u << 8) | 33u);
  const g4_bit_timing_t d = {2, 12, 4, 4};
  assert_int_equal(g4_fdcan_dbtp(&d), (1u << 16) | (11u << 8) | (3u << 4) | 3u);
}

static void test_dlc(void **state) {
  (void)state;
  const uint8_t lens[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (uint8_t d = 0; d < 16; ++d) {
    assert_int_equal(g4_fdcan_dlc_to_len(d), lens[d]);
    assert_int_equal(g4_fdcan_len_to_dlc(lens[d]), d);
  }
  assert_int_equal(g4_fdcan_len_to_dlc(9), 0xFF);
  assert_int_equal(g4_fdcan_len_to_dlc(65), 0xFF);
  assert_int_equal(g4_fdcan_dlc_to_len(0x1F), 64);  // masked to 4 bits
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_protocol_rates_at_170mhz),
      cmocka_unit_test(test_impossible_rates),
      cmocka_unit_test(test_register_encoding),
      cmocka_unit_test(test_dlc),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

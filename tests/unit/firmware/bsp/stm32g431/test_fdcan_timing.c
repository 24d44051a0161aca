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

// Transmitter delay compensation: on only above 1 Mbit/s, TDCO at the data
// sample point in clocks, refused (not wrapped into TDCR) when it exceeds the
// 7-bit field. Every data rate that divides 170 MHz, 0.5..10 Mbit/s.
static void test_tdc(void **state) {
  (void)state;
  g4_bit_timing_t t;
  bool on = true;
  uint32_t tdcr = 0xDEADu;
  assert_true(g4_fdcan_timing(170000000u, 5000000u, 750u, true, &t));
  assert_true(g4_fdcan_tdc(&t, 5000000u, &on, &tdcr));
  assert_true(on);
  assert_int_equal(tdcr, (uint32_t)t.brp * (1u + t.tseg1) << 8);
  assert_true((tdcr >> 8) <= G4_FDCAN_TDCO_MAX && (tdcr & 0x7Fu) == 0u);
  // 1 Mbit/s data phase: 170 clocks per bit, the sample point at ~128 clocks
  // would overflow TDCO; no TDC is needed there, so none is set.
  assert_true(g4_fdcan_timing(170000000u, 1000000u, 750u, true, &t));
  assert_true((uint32_t)t.brp * (1u + t.tseg1) > G4_FDCAN_TDCO_MAX);
  assert_true(g4_fdcan_tdc(&t, 1000000u, &on, &tdcr));
  assert_false(on);
  assert_int_equal(tdcr, 0u);
  // Needed but does not fit: refused, outputs untouched.
  const g4_bit_timing_t slow = {5, 30, 3, 3};  // TDCO 155
  on = false;
  tdcr = 0x1234u;
  assert_false(g4_fdcan_tdc(&slow, 2000000u, &on, &tdcr));
  assert_false(on);
  assert_int_equal(tdcr, 0x1234u);
  assert_false(g4_fdcan_tdc(NULL, 5000000u, &on, &tdcr));
  for (uint32_t bps = 500000u; bps <= 10000000u; bps += 50000u) {
    if (!g4_fdcan_timing(170000000u, bps, 750u, true, &t)) continue;
    if (g4_fdcan_tdc(&t, bps, &on, &tdcr)) {
      assert_true(on == (bps > 1000000u));
      if (on) assert_true((tdcr >> 8) <= 127u && (tdcr >> 8) == (uint32_t)t.brp * (1u + t.tseg1));
    } else {
      assert_true(bps > 1000000u && (uint32_t)t.brp * (1u + t.tseg1) > 127u);
    }
  }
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
      cmocka_unit_test(test_tdc),
      cmocka_unit_test(test_dlc),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

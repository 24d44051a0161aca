// ERCK-05 frame decoding: valid angles round trip, every single-bit flip is
// caught, mismatched inverted words, diagnostic bits, disconnected lines, the
// wrapped zero-offset difference and the six-encoder bank with its counters.
// clang-format off
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
// clang-format on
#include <string.h>

#include "erck/d6_erck.h"

static uint32_t rng_state = 0x12345678u;
static uint32_t rnd(void) {  // xorshift32, fixed seed
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 17;
  rng_state ^= rng_state << 5;
  return rng_state;
}

static void test_valid_round_trip_all_angles(void **state) {
  (void)state;
  for (uint32_t a = 0; a <= D6_ERCK_COUNT_MAX; ++a) {
    uint8_t f[4];
    d6_erck_encode_angle((uint16_t)a, f);
    uint16_t got = 0xFFFF;
    assert_int_equal(d6_erck_decode(f, &got), 0);
    assert_int_equal(got, a);
  }
}

static void test_known_frame(void **state) {
  (void)state;
  // angle 0x1234: data = 0x1234<<2 | 1 = 0x48D1, inverse 0xB72E.
  const uint8_t f[4] = {0x48, 0xD1, 0xB7, 0x2E};
  uint16_t a = 0;
  assert_int_equal(d6_erck_decode(f, &a), 0);
  assert_int_equal(a, 0x1234);
  uint8_t g[4];
  d6_erck_encode_angle(0x1234, g);
  assert_memory_equal(f, g, 4);
}

static void test_every_single_bit_flip_is_caught(void **state) {
  (void)state;
  for (int n = 0; n < 2000; ++n) {
    const uint16_t a = (uint16_t)(rnd() & D6_ERCK_COUNT_MAX);
    uint8_t f[4];
    d6_erck_encode_angle(a, f);
    for (int bit = 0; bit < 32; ++bit) {
      uint8_t g[4];
      memcpy(g, f, 4);
      g[bit / 8] ^= (uint8_t)(1u << (bit % 8));
      uint16_t out = 0xBEEF;
      const uint8_t flags = d6_erck_decode(g, &out);
      assert_int_not_equal(flags, 0);
      assert_int_equal(out, 0xBEEF);  // not written on a fault
    }
  }
}

static void test_mismatched_inverted_word(void **state) {
  (void)state;
  for (int n = 0; n < 5000; ++n) {
    const uint16_t data = (uint16_t)rnd();
    uint16_t inv = (uint16_t)rnd();
    if ((uint16_t)(data ^ inv) == 0xFFFFu) inv ^= 0x0100u;
    const uint8_t f[4] = {(uint8_t)(data >> 8), (uint8_t)data, (uint8_t)(inv >> 8), (uint8_t)inv};
    const uint8_t flags = d6_erck_decode(f, NULL);
    if ((data == 0 && inv == 0) || (data == 0xFFFF && inv == 0xFFFF)) {
      assert_int_equal(flags, D6_ERCK_F_DISCONNECTED);
    } else {
      assert_int_equal(flags, D6_ERCK_F_MISMATCH);
    }
  }
  // A valid data word with the inverse of another angle.
  uint8_t a[4], b[4];
  d6_erck_encode_angle(100, a);
  d6_erck_encode_angle(101, b);
  a[2] = b[2];
  a[3] = b[3];
  assert_int_equal(d6_erck_decode(a, NULL), D6_ERCK_F_MISMATCH);
}

static void test_diagnostic_bits(void **state) {
  (void)state;
  uint8_t f[4];
  uint16_t a = 7;
  d6_erck_encode_diag(D6_ERCK_DIAG_FIELD_STRONG, f);
  assert_int_equal(d6_erck_decode(f, &a), D6_ERCK_F_DIAG | D6_ERCK_F_FIELD_STRONG);
  d6_erck_encode_diag(D6_ERCK_DIAG_FIELD_WEAK, f);
  assert_int_equal(d6_erck_decode(f, &a), D6_ERCK_F_DIAG | D6_ERCK_F_FIELD_WEAK);
  d6_erck_encode_diag(D6_ERCK_DIAG_FIELD_WEAK | D6_ERCK_DIAG_FIELD_STRONG, f);
  assert_int_equal(d6_erck_decode(f, &a),
                   D6_ERCK_F_DIAG | D6_ERCK_F_FIELD_WEAK | D6_ERCK_F_FIELD_STRONG);
  d6_erck_encode_diag(0x0100u, f);  // diagnostic word, other cause
  assert_int_equal(d6_erck_decode(f, &a), D6_ERCK_F_DIAG);
  assert_int_equal(a, 7);
  // Status bits 00 and 11 with a consistent inverse.
  const uint16_t words[2] = {0x1230u, 0x1233u};
  for (int i = 0; i < 2; ++i) {
    const uint16_t inv = (uint16_t)~words[i];
    const uint8_t g[4] = {(uint8_t)(words[i] >> 8), (uint8_t)words[i], (uint8_t)(inv >> 8),
                          (uint8_t)inv};
    assert_int_equal(d6_erck_decode(g, &a), D6_ERCK_F_BAD_STATUS);
  }
  // Bits 4/5 in a valid word are angle bits, not diagnostics.
  d6_erck_encode_angle(0x000C, f);  // data = 0x0031: bits 4,5 set, status 01
  assert_int_equal(d6_erck_decode(f, &a), 0);
  assert_int_equal(a, 0x000C);
}

static void test_disconnected(void **state) {
  (void)state;
  const uint8_t zeros[4] = {0, 0, 0, 0};
  const uint8_t ones[4] = {0xFF, 0xFF, 0xFF, 0xFF};
  assert_int_equal(d6_erck_decode(zeros, NULL), D6_ERCK_F_DISCONNECTED);
  assert_int_equal(d6_erck_decode(ones, NULL), D6_ERCK_F_DISCONNECTED);
  const uint8_t half[4] = {0xFF, 0xFF, 0x00, 0x00};  // data all ones, inverse all zeros
  assert_int_equal(d6_erck_decode(half, NULL), D6_ERCK_F_BAD_STATUS);
}

static void test_delta_counts_wraps(void **state) {
  (void)state;
  assert_int_equal(d6_erck_delta_counts(100, 90), 10);
  assert_int_equal(d6_erck_delta_counts(90, 100), -10);
  assert_int_equal(d6_erck_delta_counts(5, 16380), 9);
  assert_int_equal(d6_erck_delta_counts(16380, 5), -9);
  assert_int_equal(d6_erck_delta_counts(8192, 0), -8192);
  assert_int_equal(d6_erck_delta_counts(8191, 0), 8191);
  for (int n = 0; n < 10000; ++n) {
    const uint16_t z = (uint16_t)(rnd() & D6_ERCK_COUNT_MAX);
    const int d = (int)(rnd() % 16384u) - 8192;
    const uint16_t a = (uint16_t)((z + d + 16384) % 16384);
    assert_int_equal(d6_erck_delta_counts(a, z), d);
  }
}

static void test_bank_flags_invalid_sample_and_counts(void **state) {
  (void)state;
  d6_erck_bank_t bank;
  d6_erck_bank_init(&bank);
  uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES];
  for (int i = 0; i < D6_ERCK_ENCODERS; ++i)
    d6_erck_encode_angle((uint16_t)(1000 * i + 1), frames[i]);
  d6_erck_sample_t s;
  d6_erck_bank_decode(&bank, frames, NULL, &s);
  assert_true(s.valid);
  assert_int_equal(s.fault_mask, 0);
  for (int i = 0; i < D6_ERCK_ENCODERS; ++i) assert_int_equal(s.angle_counts[i], 1000 * i + 1);

  frames[2][1] ^= 0x04;  // bit flip in encoder 2
  d6_erck_encode_diag(D6_ERCK_DIAG_FIELD_WEAK, frames[4]);
  uint8_t extra[D6_ERCK_ENCODERS] = {0};
  extra[5] = D6_ERCK_F_BUS;
  d6_erck_bank_decode(&bank, frames, extra, &s);
  assert_false(s.valid);
  assert_int_equal(s.fault_mask, (1 << 2) | (1 << 4) | (1 << 5));
  assert_int_equal(s.flags[2], D6_ERCK_F_MISMATCH);
  assert_int_equal(s.angle_counts[2], 0);
  assert_int_equal(s.flags[4], D6_ERCK_F_DIAG | D6_ERCK_F_FIELD_WEAK);
  assert_int_equal(s.flags[5], D6_ERCK_F_BUS);
  assert_int_equal(bank.samples, 2);
  assert_int_equal(bank.invalid_samples, 1);
  assert_int_equal(bank.enc[2].mismatch, 1);
  assert_int_equal(bank.enc[2].faulty, 1);
  assert_int_equal(bank.enc[2].frames, 2);
  assert_int_equal(bank.enc[4].field_weak, 1);
  assert_int_equal(bank.enc[4].diag, 1);
  assert_int_equal(bank.enc[5].bus, 1);
  assert_int_equal(bank.enc[0].faulty, 0);
  assert_int_equal(bank.enc[2].sticky_flags, D6_ERCK_F_MISMATCH);

  memset(frames[3], 0, 4);
  frames[2][1] ^= 0x04;
  d6_erck_encode_angle(7, frames[4]);
  d6_erck_bank_decode(&bank, frames, NULL, &s);
  assert_int_equal(s.fault_mask, 1 << 3);
  assert_int_equal(bank.enc[3].disconnected, 1);
  assert_int_equal(bank.enc[2].last_flags, 0);
  assert_int_equal(bank.enc[2].sticky_flags, D6_ERCK_F_MISMATCH);
  d6_erck_bank_clear_sticky(&bank);
  assert_int_equal(bank.enc[2].sticky_flags, 0);
  assert_int_equal(bank.enc[2].mismatch, 1);
}

static void test_counters_saturate(void **state) {
  (void)state;
  d6_erck_bank_t bank;
  d6_erck_bank_init(&bank);
  bank.enc[0].frames = UINT32_MAX;
  bank.enc[0].faulty = UINT32_MAX;
  bank.samples = UINT32_MAX;
  uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES];
  memset(frames, 0, sizeof frames);
  d6_erck_sample_t s;
  d6_erck_bank_decode(&bank, frames, NULL, &s);
  assert_int_equal(bank.enc[0].frames, UINT32_MAX);
  assert_int_equal(bank.enc[0].faulty, UINT32_MAX);
  assert_int_equal(bank.samples, UINT32_MAX);
  assert_int_equal(bank.enc[0].disconnected, 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_valid_round_trip_all_angles),
      cmocka_unit_test(test_known_frame),
      cmocka_unit_test(test_every_single_bit_flip_is_caught),
      cmocka_unit_test(test_mismatched_inverted_word),
      cmocka_unit_test(test_diagnostic_bits),
      cmocka_unit_test(test_disconnected),
      cmocka_unit_test(test_delta_counts_wraps),
      cmocka_unit_test(test_bank_flags_invalid_sample_and_counts),
      cmocka_unit_test(test_counters_saturate),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

// Config record: CRC-32 check value, encode/decode round trips over random
// records, every single-bit corruption caught, version mismatch, erased
// flash, bad magic, out-of-range fields; a failed load always gives defaults.
// clang-format off
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
// clang-format on
#include <string.h>

#include "d6cfg/d6cfg.h"

static uint32_t rng_state = 0xC0FFEE11u;
static uint32_t rnd(void) {
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 17;
  rng_state ^= rng_state << 5;
  return rng_state;
}

static uint32_t crc_bitwise(const uint8_t *d, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= d[i];
    for (int b = 0; b < 8; ++b) c = (c >> 1) ^ ((c & 1u) ? 0xEDB88320u : 0u);
  }
  return ~c;
}

static void random_cfg(d6cfg_t *c) {
  for (int i = 0; i < D6CFG_JOINTS; ++i) {
    c->zero_counts[i] = (uint16_t)(rnd() & 0x3FFFu);
    c->joint_sign[i] = (rnd() & 1u) ? 1 : -1;
  }
  c->variant = (uint8_t)(rnd() & 1u);
  c->stream_mask = (uint8_t)(1u + rnd() % 7u); /* nonzero subset */
  c->rate_hz = (uint16_t)(1u + rnd() % 2000u);
  c->node_id = (uint8_t)(rnd() & 15u);
  c->can_fd = (uint8_t)(rnd() & 1u);
  c->zeroed = (uint8_t)(rnd() & 1u);
}

static void assert_default(const d6cfg_t *c) {
  d6cfg_t d;
  d6cfg_default(&d);
  assert_memory_equal(c->zero_counts, d.zero_counts, sizeof d.zero_counts);
  assert_memory_equal(c->joint_sign, d.joint_sign, sizeof d.joint_sign);
  assert_int_equal(c->variant, d.variant);
  assert_int_equal(c->rate_hz, d.rate_hz);
  assert_int_equal(c->stream_mask, d.stream_mask);
  assert_int_equal(c->node_id, d.node_id);
  assert_int_equal(c->can_fd, d.can_fd);
  assert_int_equal(c->zeroed, d.zeroed);
}

static void test_crc32_check_value(void **state) {
  (void)state;
  const uint8_t s[] = "123456789";
  assert_int_equal(d6cfg_crc32(0, s, 9), 0xCBF43926u);
  assert_int_equal(d6cfg_crc32(0, s, 0), 0);
  // Incremental equals one-shot; nibble table equals bitwise reference.
  uint8_t buf[257];
  for (size_t i = 0; i < sizeof buf; ++i) buf[i] = (uint8_t)rnd();
  assert_int_equal(d6cfg_crc32(d6cfg_crc32(0, buf, 100), buf + 100, 157), d6cfg_crc32(0, buf, 257));
  assert_int_equal(d6cfg_crc32(0, buf, 257), crc_bitwise(buf, 257));
}

static void test_defaults_are_valid_and_published_signs(void **state) {
  (void)state;
  d6cfg_t c;
  d6cfg_default(&c);
  assert_int_equal(d6cfg_validate(&c), D6CFG_OK);
  const int8_t sign[6] = {1, 1, 1, -1, -1, -1};
  assert_memory_equal(c.joint_sign, sign, 6);
}

static void test_round_trip_random(void **state) {
  (void)state;
  for (int n = 0; n < 2000; ++n) {
    d6cfg_t c, d;
    random_cfg(&c);
    uint8_t img[D6CFG_IMAGE_BYTES];
    assert_int_equal(d6cfg_encode(&c, img, sizeof img), D6CFG_OK);
    memset(&d, 0x5A, sizeof d);
    assert_int_equal(d6cfg_decode(img, sizeof img, &d), D6CFG_OK);
    assert_memory_equal(c.zero_counts, d.zero_counts, sizeof c.zero_counts);
    assert_memory_equal(c.joint_sign, d.joint_sign, sizeof c.joint_sign);
    assert_int_equal(c.variant, d.variant);
    assert_int_equal(c.stream_mask, d.stream_mask);
    assert_int_equal(c.rate_hz, d.rate_hz);
    assert_int_equal(c.node_id, d.node_id);
    assert_int_equal(c.can_fd, d.can_fd);
    assert_int_equal(c.zeroed, d.zeroed);
  }
}

static void test_every_bit_flip_gives_defaults(void **state) {
  (void)state;
  d6cfg_t c;
  random_cfg(&c);
  c.zero_counts[0] = 1234;
  uint8_t img[D6CFG_IMAGE_BYTES];
  assert_int_equal(d6cfg_encode(&c, img, sizeof img), D6CFG_OK);
  for (unsigned bit = 0; bit < 8u * D6CFG_IMAGE_BYTES; ++bit) {
    uint8_t bad[D6CFG_IMAGE_BYTES];
    memcpy(bad, img, sizeof bad);
    bad[bit / 8] ^= (uint8_t)(1u << (bit % 8));
    d6cfg_t d;
    const d6cfg_status_t st = d6cfg_decode(bad, sizeof bad, &d);
    if (bit / 8 >= 36) {
      // Bytes 36..39: the CRC itself (36..39) is checked; nothing is past it.
      assert_int_equal(st, D6CFG_ERR_CRC);
    } else if (bit / 8 < 4) {
      assert_int_equal(st, D6CFG_ERR_MAGIC);
    } else if (bit / 8 < 8) {
      assert_int_equal(st, D6CFG_ERR_VERSION);
    } else {
      assert_int_equal(st, D6CFG_ERR_CRC);
    }
    assert_default(&d);
  }
}

static void test_version_mismatch(void **state) {
  (void)state;
  d6cfg_t c;
  random_cfg(&c);
  uint8_t img[D6CFG_IMAGE_BYTES];
  assert_int_equal(d6cfg_encode(&c, img, sizeof img), D6CFG_OK);
  img[4] = (uint8_t)(D6CFG_VERSION + 1u);
  // Re-seal the CRC so only the version is wrong.
  const uint32_t crc = d6cfg_crc32(0, img, 36);
  for (int i = 0; i < 4; ++i) img[36 + i] = (uint8_t)(crc >> (8 * i));
  d6cfg_t d;
  assert_int_equal(d6cfg_decode(img, sizeof img, &d), D6CFG_ERR_VERSION);
  assert_default(&d);
}

// The reported identity is the record's CRC field: it tells records apart
// (the CRC over the whole image, CRC field included, is the same residue
// for every valid record and would not), and invalid records give 0.
static void test_record_crc_identifies_the_record(void **state) {
  (void)state;
  uint32_t seen[200];
  for (int k = 0; k < 200; ++k) {
    d6cfg_t c;
    random_cfg(&c);
    c.zero_counts[0] = (uint16_t)k;  // 200 distinct records
    uint8_t img[D6CFG_IMAGE_BYTES];
    assert_int_equal(d6cfg_encode(&c, img, sizeof img), D6CFG_OK);
    const uint32_t field = (uint32_t)img[36] | (uint32_t)img[37] << 8 | (uint32_t)img[38] << 16 |
                           (uint32_t)img[39] << 24;
    seen[k] = d6cfg_record_crc(&c);
    assert_int_equal(seen[k], field);
    assert_int_equal(seen[k], d6cfg_crc32(0, img, 36));
    assert_int_equal(d6cfg_crc32(0, img, sizeof img), 0x2144DF1Cu);  // the residue
    for (int j = 0; j < k; ++j) assert_int_not_equal(seen[j], seen[k]);
  }
  d6cfg_t bad;
  d6cfg_default(&bad);
  bad.node_id = 16;
  assert_int_equal(d6cfg_record_crc(&bad), 0);
  assert_int_equal(d6cfg_record_crc(NULL), 0);
}

static void test_erased_and_garbage(void **state) {
  (void)state;
  uint8_t img[D6CFG_IMAGE_BYTES];
  d6cfg_t d;
  memset(img, 0xFF, sizeof img);
  assert_int_equal(d6cfg_decode(img, sizeof img, &d), D6CFG_ERR_EMPTY);
  assert_default(&d);
  memset(img, 0x00, sizeof img);
  assert_int_equal(d6cfg_decode(img, sizeof img, &d), D6CFG_ERR_MAGIC);
  assert_default(&d);
  for (int n = 0; n < 1000; ++n) {
    for (size_t i = 0; i < sizeof img; ++i) img[i] = (uint8_t)rnd();
    assert_int_not_equal(d6cfg_decode(img, sizeof img, &d), D6CFG_OK);
    assert_default(&d);
  }
  assert_int_equal(d6cfg_decode(img, sizeof img - 1, &d), D6CFG_ERR_ARG);
  assert_int_equal(d6cfg_decode(NULL, sizeof img, &d), D6CFG_ERR_ARG);
  assert_default(&d);
}

static void test_out_of_range_values(void **state) {
  (void)state;
  d6cfg_t c;
  uint8_t img[D6CFG_IMAGE_BYTES];
  d6cfg_default(&c);
  c.joint_sign[3] = 0;
  assert_int_equal(d6cfg_encode(&c, img, sizeof img), D6CFG_ERR_VALUE);
  d6cfg_default(&c);
  c.zero_counts[1] = 16384;
  assert_int_equal(d6cfg_validate(&c), D6CFG_ERR_VALUE);
  d6cfg_default(&c);
  c.rate_hz = 0;
  assert_int_equal(d6cfg_validate(&c), D6CFG_ERR_VALUE);
  c.rate_hz = D6CFG_RATE_MAX_HZ + 1u;
  assert_int_equal(d6cfg_validate(&c), D6CFG_ERR_VALUE);
  d6cfg_default(&c);
  c.variant = 2;
  assert_int_equal(d6cfg_validate(&c), D6CFG_ERR_VALUE);
  d6cfg_default(&c);
  c.stream_mask = 0; /* an empty stream content is not valid */
  assert_int_equal(d6cfg_validate(&c), D6CFG_ERR_VALUE);
  assert_int_equal(d6cfg_encode(&c, img, sizeof img), D6CFG_ERR_VALUE);
  c.stream_mask = 8;
  assert_int_equal(d6cfg_validate(&c), D6CFG_ERR_VALUE);
  d6cfg_default(&c);
  assert_int_equal(d6cfg_encode(&c, img, sizeof img - 1), D6CFG_ERR_ARG);
  // A record sealed with a valid CRC but a bad value still loads as defaults.
  d6cfg_default(&c);
  c.zero_counts[0] = 4321;
  assert_int_equal(d6cfg_encode(&c, img, sizeof img), D6CFG_OK);
  img[20] = 5;  // sign of joint 1
  const uint32_t crc = d6cfg_crc32(0, img, 36);
  for (int i = 0; i < 4; ++i) img[36 + i] = (uint8_t)(crc >> (8 * i));
  d6cfg_t d;
  assert_int_equal(d6cfg_decode(img, sizeof img, &d), D6CFG_ERR_VALUE);
  assert_default(&d);
  assert_string_equal(d6cfg_status_str(D6CFG_ERR_CRC), "CRC mismatch");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_crc32_check_value),
      cmocka_unit_test(test_defaults_are_valid_and_published_signs),
      cmocka_unit_test(test_round_trip_random),
      cmocka_unit_test(test_every_bit_flip_gives_defaults),
      cmocka_unit_test(test_version_mismatch),
      cmocka_unit_test(test_record_crc_identifies_the_record),
      cmocka_unit_test(test_erased_and_garbage),
      cmocka_unit_test(test_out_of_range_values),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

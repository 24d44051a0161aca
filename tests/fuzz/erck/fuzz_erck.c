/// @file fuzz_erck.c
/// Fuzz target: ERCK-05 encoder frames (common/erck). The input is any number
/// of six-frame samples (24 bytes each, plus one byte of bus flags). For each
/// frame: a valid one re-encodes to the same four bytes, and its angle is in
/// range; the bank's sample is valid exactly when no frame (or bus flag) is
/// faulty, a faulty encoder reports angle 0, and the counters add up.
#include "erck/d6_erck.h"
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  d6_fuzz_in_t in = {data, size};
  d6_erck_bank_t bank;
  d6_erck_bank_init(&bank);
  uint32_t samples = 0, invalid = 0;
  while (in.n > 0) {
    uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES];
    d6_fuzz_take(&in, frames, sizeof frames);
    const uint8_t busbits = d6_fuzz_u8(&in);
    uint8_t extra[D6_ERCK_ENCODERS];
    for (int i = 0; i < D6_ERCK_ENCODERS; ++i)
      extra[i] = (busbits >> i) & 1u ? (uint8_t)D6_ERCK_F_BUS : 0u;
    int any_fault = 0;
    for (int i = 0; i < D6_ERCK_ENCODERS; ++i) {
      uint16_t angle = 0xFFFFu;
      const uint8_t fl = d6_erck_decode(frames[i], &angle);
      if (fl == 0) {
        D6_FUZZ_CHECK(angle <= D6_ERCK_COUNT_MAX);
        uint8_t re[D6_ERCK_FRAME_BYTES];
        d6_erck_encode_angle(angle, re);
        D6_FUZZ_CHECK(memcmp(re, frames[i], sizeof re) == 0);
        const int16_t d = d6_erck_delta_counts(angle, (uint16_t)(busbits * 64u));
        D6_FUZZ_CHECK(d >= -8192 && d <= 8191);
      } else {
        D6_FUZZ_CHECK(angle == 0xFFFFu); /* not written for a faulty frame */
      }
      if (fl != 0 || extra[i] != 0) any_fault = 1;
    }
    d6_erck_sample_t s;
    d6_erck_bank_decode(&bank, frames, (busbits & 0x80u) ? NULL : extra, &s);
    if (busbits & 0x80u) {
      any_fault = 0;
      for (int i = 0; i < D6_ERCK_ENCODERS; ++i) {
        uint16_t a;
        if (d6_erck_decode(frames[i], &a) != 0) any_fault = 1;
      }
    }
    D6_FUZZ_CHECK(s.valid == !any_fault && s.valid == (s.fault_mask == 0));
    for (int i = 0; i < D6_ERCK_ENCODERS; ++i) {
      const int faulty = (s.fault_mask >> i) & 1u;
      D6_FUZZ_CHECK(faulty == (s.flags[i] != 0));
      if (faulty) D6_FUZZ_CHECK(s.angle_counts[i] == 0);
      D6_FUZZ_CHECK(s.angle_counts[i] <= D6_ERCK_COUNT_MAX);
    }
    ++samples;
    if (!s.valid) ++invalid;
    D6_FUZZ_CHECK(bank.samples == samples && bank.invalid_samples == invalid);
    for (int i = 0; i < D6_ERCK_ENCODERS; ++i)
      D6_FUZZ_CHECK(bank.enc[i].frames == samples && bank.enc[i].faulty <= samples);
  }
  return 0;
}

void d6_fuzz_seeds(d6_fuzz_seeds_t *sd) {
  uint8_t b[D6_ERCK_ENCODERS * D6_ERCK_FRAME_BYTES + 1];
  const uint16_t angles[] = {0, 1, 8191, 8192, 16383};
  for (size_t k = 0; k < sizeof angles / sizeof angles[0]; ++k) {
    for (int i = 0; i < D6_ERCK_ENCODERS; ++i)
      d6_erck_encode_angle((uint16_t)(angles[k] + i), b + D6_ERCK_FRAME_BYTES * i);
    b[sizeof b - 1] = 0;
    d6_fuzz_emit(sd, b, sizeof b);
  }
  /* Faults: disconnected, stuck high, mismatch, diagnostics, bus failure. */
  for (int i = 0; i < D6_ERCK_ENCODERS; ++i) d6_erck_encode_angle(4000, b + 4 * i);
  memset(b, 0x00, 4);
  memset(b + 4, 0xFF, 4);
  b[11] ^= 0x10u;
  d6_erck_encode_diag(D6_ERCK_DIAG_FIELD_STRONG, b + 12);
  d6_erck_encode_diag(D6_ERCK_DIAG_FIELD_WEAK, b + 16);
  b[sizeof b - 1] = 0x20;
  d6_fuzz_emit(sd, b, sizeof b);
}

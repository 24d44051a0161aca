#include "erck/d6_erck.h"

#include <stddef.h>

static uint16_t word_at(const uint8_t *p) {
  return (uint16_t)(((unsigned)p[0] << 8) | p[1]);
}

static void put_word(uint8_t *p, uint16_t w) {
  p[0] = (uint8_t)(w >> 8);
  p[1] = (uint8_t)(w & 0xFFu);
}

uint8_t d6_erck_decode(const uint8_t frame[D6_ERCK_FRAME_BYTES], uint16_t *angle_counts) {
  const uint16_t data = word_at(frame);
  const uint16_t inv = word_at(frame + 2);
  if ((data == 0x0000u && inv == 0x0000u) || (data == 0xFFFFu && inv == 0xFFFFu)) {
    return D6_ERCK_F_DISCONNECTED;
  }
  if ((uint16_t)(data ^ inv) != 0xFFFFu) {
    return D6_ERCK_F_MISMATCH;
  }
  switch (data & D6_ERCK_STATUS_MASK) {
    case D6_ERCK_STATUS_VALID:
      if (angle_counts != NULL) {
        *angle_counts = (uint16_t)(data >> 2);
      }
      return 0;
    case D6_ERCK_STATUS_DIAG: {
      uint8_t f = D6_ERCK_F_DIAG;
      if ((data & D6_ERCK_DIAG_FIELD_STRONG) != 0u) f |= D6_ERCK_F_FIELD_STRONG;
      if ((data & D6_ERCK_DIAG_FIELD_WEAK) != 0u) f |= D6_ERCK_F_FIELD_WEAK;
      return f;
    }
    default:
      return D6_ERCK_F_BAD_STATUS;
  }
}

void d6_erck_encode_angle(uint16_t counts, uint8_t frame[D6_ERCK_FRAME_BYTES]) {
  const uint16_t data = (uint16_t)(((counts & D6_ERCK_COUNT_MAX) << 2) | D6_ERCK_STATUS_VALID);
  put_word(frame, data);
  put_word(frame + 2, (uint16_t)~data);
}

void d6_erck_encode_diag(uint16_t diag_bits, uint8_t frame[D6_ERCK_FRAME_BYTES]) {
  const uint16_t data =
      (uint16_t)((diag_bits & (uint16_t)~D6_ERCK_STATUS_MASK) | D6_ERCK_STATUS_DIAG);
  put_word(frame, data);
  put_word(frame + 2, (uint16_t)~data);
}

int16_t d6_erck_delta_counts(uint16_t angle_counts, uint16_t zero_counts) {
  int32_t d = ((int32_t)angle_counts - (int32_t)zero_counts) & (D6_ERCK_COUNTS_PER_TURN - 1);
  if (d >= D6_ERCK_COUNTS_PER_TURN / 2) d -= D6_ERCK_COUNTS_PER_TURN;
  return (int16_t)d;
}

void d6_erck_bank_init(d6_erck_bank_t *bank) {
  const d6_erck_bank_t zero = {0};
  *bank = zero;
}

void d6_erck_bank_clear_sticky(d6_erck_bank_t *bank) {
  for (int i = 0; i < D6_ERCK_ENCODERS; ++i) bank->enc[i].sticky_flags = 0;
}

static void bump(uint32_t *c) {
  if (*c != UINT32_MAX) ++*c;
}

static void count(d6_erck_counters_t *c, uint8_t f) {
  bump(&c->frames);
  c->last_flags = f;
  c->sticky_flags = (uint8_t)(c->sticky_flags | f);
  if (f == 0u) return;
  bump(&c->faulty);
  if (f & D6_ERCK_F_DISCONNECTED) bump(&c->disconnected);
  if (f & D6_ERCK_F_MISMATCH) bump(&c->mismatch);
  if (f & D6_ERCK_F_DIAG) bump(&c->diag);
  if (f & D6_ERCK_F_FIELD_STRONG) bump(&c->field_strong);
  if (f & D6_ERCK_F_FIELD_WEAK) bump(&c->field_weak);
  if (f & D6_ERCK_F_BAD_STATUS) bump(&c->bad_status);
  if (f & D6_ERCK_F_BUS) bump(&c->bus);
}

void d6_erck_bank_decode(d6_erck_bank_t *bank,
                         const uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES],
                         const uint8_t *extra_flags_or_null, d6_erck_sample_t *out) {
  uint8_t mask = 0;
  for (int i = 0; i < D6_ERCK_ENCODERS; ++i) {
    const uint8_t *fr = frames[i];
    const uint16_t data = word_at(fr);
    const uint16_t inv = word_at(fr + 2);
    const uint8_t extra = extra_flags_or_null != NULL ? extra_flags_or_null[i] : 0u;
    d6_erck_counters_t *c = &bank->enc[i];
    /* Fast path, exact: a valid angle has a matching inverse and status 01
     * (all-zeros / all-ones replies fail the inverse test). */
    if ((uint16_t)(data ^ inv) == 0xFFFFu && (data & D6_ERCK_STATUS_MASK) == D6_ERCK_STATUS_VALID &&
        extra == 0u) {
      out->flags[i] = 0;
      out->angle_counts[i] = (uint16_t)(data >> 2);
      c->frames += (c->frames != UINT32_MAX);
      c->last_flags = 0;
      continue;
    }
    const uint8_t f = (uint8_t)(d6_erck_decode(fr, NULL) | extra);
    out->flags[i] = f;
    out->angle_counts[i] = 0;
    mask = (uint8_t)(mask | (1u << i));
    count(c, f);
  }
  out->fault_mask = mask;
  out->valid = (mask == 0u);
  bump(&bank->samples);
  if (!out->valid) bump(&bank->invalid_samples);
}

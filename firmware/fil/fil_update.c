/* Instruction-count and bit-identity harness of one full sensor update
 * (d6_app_update: six ERCK frames decoded, counts → FK → wrench → wire,
 * classic frames packed), for QEMU (Cortex-M4: mps2-an386, Cortex-M0+:
 * microbit) and for the host.
 *
 * It runs FIL_SAMPLES updates on pseudo-random deflections (fixed seed)
 * around fixed zero offsets, each between the markers d6_insn_start() and
 * d6_insn_stop(), after one empty start/stop pair (the markers' own cost,
 * subtracted by the caller). Every update's frames are printed as one line
 * "seq id:hex id:hex ...", so the target's output can be compared with the
 * host's byte for byte. Exit status 0, or 1 if an update misbehaved. */
#include <stddef.h>
#include <stdint.h>

#include "app.h"

#ifndef FIL_SAMPLES
#define FIL_SAMPLES 101
#endif

void fil_write(const char *s);
int fil_main(void);
void d6_insn_start(void);
void d6_insn_stop(void);

/* Markers: never inlined, never merged; their addresses are the plugin's
 * start and stop. */
__attribute__((noinline, used)) void d6_insn_start(void) {
  __asm__ volatile("" ::: "memory");
}
__attribute__((noinline, used)) void d6_insn_stop(void) {
  __asm__ volatile("nop" ::: "memory");
}

static uint32_t lcg(uint32_t *s) {
  *s = *s * 1664525u + 1013904223u;
  return *s >> 8;
}

static char *put_hex(char *p, uint32_t v, int digits) {
  static const char hx[] = "0123456789abcdef";
  for (int i = digits - 1; i >= 0; --i) *p++ = hx[(v >> (4 * i)) & 0xFu];
  return p;
}

int fil_main(void) {
  static const uint16_t zero[D6_ERCK_ENCODERS] = {1000, 15000, 8000, 300, 16200, 5000};
  d6cfg_t cfg;
  d6cfg_default(&cfg);
  for (int i = 0; i < D6_ERCK_ENCODERS; ++i) cfg.zero_counts[i] = zero[i];
  cfg.zeroed = 1;
  uint8_t img[D6CFG_IMAGE_BYTES];
  if (d6cfg_encode(&cfg, img, sizeof img) != D6CFG_OK) return 1;
  d6_app_t app;
  d6_app_init(&app, img, sizeof img, false, 0);
  if (app.cfg_status != D6CFG_OK) return 1;

  d6_insn_start(); /* empty region: the markers' cost */
  d6_insn_stop();

  uint32_t seed = 12345u;
  int bad = 0;
  for (int n = 0; n < FIL_SAMPLES; ++n) {
    uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES];
    for (int i = 0; i < D6_ERCK_ENCODERS; ++i) {
      const int32_t d = (int32_t)(lcg(&seed) % 601u) - 300;
      d6_erck_encode_angle((uint16_t)((zero[i] + d + 16384) % 16384), frames[i]);
    }
    d6_can_frame_t out[D6_CAN_MAX_FRAMES_PER_SAMPLE];
    d6_insn_start();
    const size_t nf = d6_app_update(&app, frames, NULL, out, D6_CAN_MAX_FRAMES_PER_SAMPLE);
    d6_insn_stop();
    if (nf != 4u || !app.have_state) ++bad;
    char line[4 + D6_CAN_MAX_FRAMES_PER_SAMPLE * (1 + 3 + 1 + 16) + 2];
    char *p = put_hex(line, (uint32_t)n, 4);
    for (size_t k = 0; k < nf; ++k) {
      *p++ = ' ';
      p = put_hex(p, out[k].id, 3);
      *p++ = ':';
      for (uint8_t b = 0; b < out[k].len && b < 8u; ++b) p = put_hex(p, out[k].data[b], 2);
    }
    *p++ = '\n';
    *p = '\0';
    fil_write(line);
  }
  return bad == 0 ? 0 : 1;
}

#if defined(FIL_HOST)
#include <stdio.h>
void fil_write(const char *s) {
  fputs(s, stdout);
}
int main(void) {
  return fil_main();
}
#endif

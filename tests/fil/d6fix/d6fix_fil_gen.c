/// @file d6fix_fil_gen.c
/// Writes a d6fix FIL vector file (fil_format.h): seeded pseudo-random
/// pipeline vectors over the default joint range and beyond it, the range
/// corners, wrap-around of raw − zero, malformed raw counts, both spring
/// variants, and primitive vectors with edge operands (0, ±1, INT32_MIN/MAX,
/// powers of two) for sin/cos/atan2/asin/isqrt64/div_sat.
/// Usage: d6fix-fil-gen OUT COUNT SEED [--in-range]   (--in-range: only
/// valid in-range pipeline vectors, for instruction counting)
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "d6fix/d6fix_params.h"
#include "fil_format.h"
#include "d6_splitmix.h"

static uint64_t rng_state;
static uint32_t rng32(void) { return (uint32_t)(d6_splitmix64(&rng_state) >> 32); }
static int32_t rng_range(int32_t lo, int32_t hi) { return lo + (int32_t)(rng32() % (uint32_t)(hi - lo + 1)); }

static void put16(uint8_t *b, uint32_t v) {
  b[0] = (uint8_t)v;
  b[1] = (uint8_t)(v >> 8);
}
static void put32(uint8_t *b, uint32_t v) {
  put16(b, v & 0xFFFFu);
  put16(b + 2, v >> 16);
}

static uint32_t edge32(void) {
  static const uint32_t e[] = {0u, 1u, 0xFFFFFFFFu, 0x80000000u, 0x7FFFFFFFu, 0x40000000u,
                               0xC0000000u, 0x20000000u, 0x3FFFFFFFu, 0x80000001u, 2u, 0xFFFFFFFEu};
  uint32_t r = rng32();
  if ((r & 3u) == 0)
    return e[rng32() % (sizeof e / sizeof e[0])];
  if ((r & 3u) == 1)
    return rng32() >> (rng32() % 32); /* all magnitudes */
  return rng32();
}

int main(int argc, char **argv) {
  if (argc < 4) {
    fprintf(stderr, "usage: d6fix-fil-gen OUT COUNT SEED [--in-range]\n");
    return 2;
  }
  long count = strtol(argv[2], NULL, 10);
  rng_state = strtoull(argv[3], NULL, 10);
  int in_range = argc > 4 && strcmp(argv[4], "--in-range") == 0;
  FILE *f = fopen(argv[1], "wb");
  if (!f || count <= 0) {
    fprintf(stderr, "d6fix-fil-gen: cannot write %s\n", argv[1]);
    return 1;
  }
  uint8_t hdr[FIL_HDR_SIZE] = {'D', '6', 'F', 'V'};
  put16(hdr + 4, 1);
  put16(hdr + 6, FIL_IN_SIZE);
  put32(hdr + 8, (uint32_t)count);
  fwrite(hdr, 1, sizeof hdr, f);
  d6fix_params_t p;
  d6fix_params_default(&p, D6FIX_VARIANT_ORIGINAL);
  for (long n = 0; n < count; ++n) {
    uint8_t rec[FIL_IN_SIZE];
    memset(rec, 0, sizeof rec);
    uint32_t kind = in_range ? 0 : rng32() % 16;
    if (kind == 10) { /* angles over the whole turn, no range check */
      for (int i = 0; i < D6FIX_JOINTS; ++i)
        put16(rec + 2 * i, (uint16_t)(int16_t)((rng32() & 1) ? rng_range(-8191, 8191) : rng_range(-2500, 2500)));
      put16(rec + 24, rng32() % 3);
      put16(rec + 26, FIL_MODE_THETA);
    } else if (kind == 15) { /* primitives */
      for (int w = 0; w < 6; ++w)
        put32(rec + 4 * w, edge32());
      put16(rec + 24, rng32());
      put16(rec + 26, FIL_MODE_PRIMITIVES);
    } else {
      int16_t c[D6FIX_JOINTS];
      uint16_t zero[D6FIX_JOINTS], raw[D6FIX_JOINTS];
      for (int i = 0; i < D6FIX_JOINTS; ++i) {
        if (kind == 14) /* corners of the range */
          c[i] = (rng32() & 1) ? p.count_max[i] : p.count_min[i];
        else if (kind == 13) /* beyond the range, all of ±8192 */
          c[i] = (int16_t)rng_range(-8191, 8191);
        else
          c[i] = (int16_t)rng_range(p.count_min[i], p.count_max[i]);
        zero[i] = (uint16_t)((kind == 12) ? ((rng32() & 1) ? rng_range(0, 40) : rng_range(16343, 16383))
                                          : rng_range(0, 16383));
      }
      d6fix_raw_from_counts(&p, c, zero, raw);
      if (kind == 11) /* malformed raw count */
        raw[rng32() % D6FIX_JOINTS] = (uint16_t)rng_range(16384, 65535);
      for (int i = 0; i < D6FIX_JOINTS; ++i) {
        put16(rec + 2 * i, raw[i]);
        put16(rec + 12 + 2 * i, zero[i]);
      }
      put16(rec + 24, (rng32() & 1) ? D6FIX_VARIANT_DOUBLE_SPRINGS_ROLL_PITCH : D6FIX_VARIANT_ORIGINAL);
      put16(rec + 26, FIL_MODE_PIPELINE);
    }
    fwrite(rec, 1, sizeof rec, f);
  }
  if (fclose(f) != 0) {
    fprintf(stderr, "d6fix-fil-gen: write failed\n");
    return 1;
  }
  return 0;
}

#ifndef D6_SPLITMIX_H
#define D6_SPLITMIX_H
/// @file d6_splitmix.h
/// The one pseudo-random generator of the tests, benchmarks and FIL vector
/// generator: splitmix64 (Steele, Lea, Flood 2014). Small, portable, and the
/// same sequence on every machine, so a fixed seed gives the same samples in
/// every run. The caller owns the 64-bit state (the seed).
#include <stdint.h>

/// Next 64-bit output; advances *state.
static inline uint64_t d6_splitmix64(uint64_t *state) {
  uint64_t z = (*state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// Uniform double in [0, 1) from the top 53 bits of the next output.
static inline double d6_splitmix_unit(uint64_t *state) {
  return (double)(d6_splitmix64(state) >> 11) * (1.0 / 9007199254740992.0);
}

#endif

#ifndef D6_FUZZ_H
#define D6_FUZZ_H
/// @file fuzz.h
/// What every fuzz target (tests/fuzz/README.md) shares: the libFuzzer entry
/// point, the seed-corpus hook, an invariant check that aborts (so libFuzzer
/// and the replay test both report it), and a reader that takes fields from
/// the input bytes (zeros once the input is used up).
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef __cplusplus
extern "C" {
#endif

/// libFuzzer's entry point: one input. Returns 0.
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/// Writes one seed input (the corpus generator, `fuzz_X --seeds DIR`).
typedef struct d6_fuzz_seed_dir d6_fuzz_seeds_t;
void d6_fuzz_emit(d6_fuzz_seeds_t *s, const void *data, size_t n);
/// Every target defines this: emits a small corpus of meaningful inputs.
void d6_fuzz_seeds(d6_fuzz_seeds_t *s);

/// An invariant of the code under test: aborts with the text when violated.
#define D6_FUZZ_CHECK(cond)                                                              \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      fprintf(stderr, "%s:%d: invariant violated: %s\n", __FILE__, __LINE__, #cond);     \
      abort();                                                                           \
    }                                                                                    \
  } while (0)

typedef struct {
  const uint8_t *p;
  size_t n;
} d6_fuzz_in_t;

static inline uint8_t d6_fuzz_u8(d6_fuzz_in_t *in) {
  if (in->n == 0) return 0;
  --in->n;
  return *in->p++;
}
static inline uint16_t d6_fuzz_u16(d6_fuzz_in_t *in) {
  const uint16_t lo = d6_fuzz_u8(in);
  return (uint16_t)(lo | (uint16_t)(d6_fuzz_u8(in) << 8));
}
static inline uint32_t d6_fuzz_u32(d6_fuzz_in_t *in) {
  const uint32_t lo = d6_fuzz_u16(in);
  return lo | ((uint32_t)d6_fuzz_u16(in) << 16);
}
/// Copies up to n bytes (the rest of dst zero); returns how many were copied.
static inline size_t d6_fuzz_take(d6_fuzz_in_t *in, void *dst, size_t n) {
  const size_t k = in->n < n ? in->n : n;
  if (n == 0) return 0;  /* dst may be NULL then (an empty vector's data()) */
  memset(dst, 0, n);
  if (k > 0) memcpy(dst, in->p, k);
  in->p += k;
  in->n -= k;
  return k;
}

#ifdef __cplusplus
}
#endif
#endif /* D6_FUZZ_H */

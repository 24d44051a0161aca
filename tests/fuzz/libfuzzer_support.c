/// @file libfuzzer_support.c
/// Linked into a fuzz target in the libFuzzer build (D6_FUZZ), where
/// libFuzzer provides main(). Seed corpora are written by the replay build
/// (`fuzz_<target> --seeds DIR`, scripts/fuzz-corpus); nothing in the
/// libFuzzer build calls d6_fuzz_seeds, so reaching this is a bug.
#include "fuzz.h"

void d6_fuzz_emit(d6_fuzz_seeds_t *s, const void *data, size_t n) {
  (void)s;
  (void)data;
  (void)n;
  fprintf(stderr, "fuzz: seeds are written by the replay build (scripts/fuzz-corpus)\n");
  abort();
}

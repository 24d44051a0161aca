/// @file fuzz_model_line.c
/// Fuzz target: delta6-model's line reader and parser
/// (host/tools/delta6-model/line.c), the input read as delta6-model's stdin.
/// Invariants: one line per newline (plus an unterminated tail), each of
/// exactly the bytes between the newlines (or flagged too long); a NUL byte
/// makes the line a NUL error; a line of numbers holds only finite values,
/// which print (%.17g) and parse back to the same numbers.
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>

#include "fuzz.h"
#include "line.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size == 0) return 0;
  FILE *f = fmemopen((void *)(uintptr_t)data, size, "rb");
  if (f == NULL) return 0;
  static char line[D6CLI_LINE_MAX + 1];
  size_t len = 0, pos = 0, lines = 0;
  int too_long = 0;
  while (d6cli_read_line(f, line, sizeof line, &len, &too_long)) {
    const uint8_t *nl = memchr(data + pos, '\n', size - pos);
    const size_t want = nl != NULL ? (size_t)(nl - (data + pos)) : size - pos;
    ++lines;
    D6_FUZZ_CHECK(too_long == (want > D6CLI_LINE_MAX));
    D6_FUZZ_CHECK(len == (too_long ? (size_t)D6CLI_LINE_MAX : want));
    D6_FUZZ_CHECK(memcmp(line, data + pos, len) == 0 && line[len] == '\0');
    pos += want + (nl != NULL ? 1u : 0u);
    double v[8];
    int n = -1;
    const d6cli_line_kind_t k = d6cli_parse_line(line, len, v, 8, &n);
    const int has_nul = memchr(line, '\0', len) != NULL;
    D6_FUZZ_CHECK((k == D6CLI_LINE_NUL) == has_nul);
    D6_FUZZ_CHECK(n >= 0);
    if (k == D6CLI_LINE_BLANK) D6_FUZZ_CHECK(n == 0);
    if (k == D6CLI_LINE_NUMBERS) {
      D6_FUZZ_CHECK(n > 0);
      const int m = n < 8 ? n : 8;
      char text[8 * 32];
      size_t at = 0;
      for (int i = 0; i < m; ++i) {
        D6_FUZZ_CHECK(isfinite(v[i]));
        at += (size_t)snprintf(text + at, sizeof text - at, "%s%.17g", i ? " " : "", v[i]);
      }
      double w[8];
      int n2 = 0;
      D6_FUZZ_CHECK(d6cli_parse_line(text, at, w, 8, &n2) == D6CLI_LINE_NUMBERS && n2 == m);
      for (int i = 0; i < m; ++i) D6_FUZZ_CHECK(w[i] == v[i]);
    }
  }
  D6_FUZZ_CHECK(pos == size);
  fclose(f);
  (void)lines;
  return 0;
}

void d6_fuzz_seeds(d6_fuzz_seeds_t *sd) {
  static const char *const seeds[] = {
      "0.12 -0.08 0.2 0.15 -0.1 0.25\n",
      "0 0 0 0 0 0\n\n   \t\n1e-3 2E+2 -0 .5 5. 0x1p-3\n",
      "nan 1 2 3 4 5\ninf -inf 1 2 3 4\n1 2 3\n1 2 x 4 5 6\n",
      "1 2 3 4 5 6",
  };
  for (size_t i = 0; i < sizeof seeds / sizeof seeds[0]; ++i)
    d6_fuzz_emit(sd, seeds[i], strlen(seeds[i]));
  static const char nul[] = "1 2 3\0 4 5 6\n0 0 0 0 0 0\n";
  d6_fuzz_emit(sd, nul, sizeof nul - 1);
  static char big[5000];
  memset(big, '1', sizeof big);
  for (size_t i = 1; i < sizeof big; i += 2) big[i] = ' ';
  big[sizeof big - 1] = '\n';
  d6_fuzz_emit(sd, big, sizeof big);
}

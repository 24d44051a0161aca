/// @file fuzz_counts.c
/// Fuzz target: delta6-virtual's counts input (firmware/posix/counts_line.c):
/// the line framer fed the input in chunks whose sizes come from byte 0, and
/// every framed line through the counts-line parser. Invariants: the framer
/// reports exactly one outcome per newline (plus one for an unterminated
/// tail), a line it hands over has no newline or NUL and is at most
/// D6V_LINE_MAX_BYTES long, and it is the input's bytes; a line parsed as a
/// sample gives six frames, each a valid angle equal to the number written or
/// the fault asked for.
#include "counts_line.h"
#include "erck/d6_erck.h"
#include "fuzz.h"

static void check_parse(const char *line) {
  uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES];
  uint8_t bus[D6_ERCK_ENCODERS];
  const d6v_line_status_t st = d6v_parse_counts_line(line, frames, bus);
  D6_FUZZ_CHECK(st == D6V_LINE_SAMPLE || st == D6V_LINE_SKIP || st == D6V_LINE_ERROR);
  if (st != D6V_LINE_SAMPLE) return;
  const char *p = line;
  for (int i = 0; i < D6_ERCK_ENCODERS; ++i) {
    while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
    uint16_t angle = 0;
    const uint8_t fl = d6_erck_decode(frames[i], &angle);
    if (*p >= '0' && *p <= '9') {
      unsigned v = 0;
      while (*p >= '0' && *p <= '9') v = v * 10u + (unsigned)(*p++ - '0');
      D6_FUZZ_CHECK(fl == 0 && angle == v && bus[i] == 0);
    } else {
      const char k = *p++;
      while (*p >= '0' && *p <= '9') ++p;
      if (k == 'B' || k == 'b') {
        D6_FUZZ_CHECK(bus[i] == D6_ERCK_F_BUS);
      } else {
        D6_FUZZ_CHECK(fl != 0 && bus[i] == 0); /* every fault letter gives a faulty frame */
      }
    }
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  d6_fuzz_in_t in = {data, size};
  const size_t chunk = 1u + d6_fuzz_u8(&in) * 4u;
  const char *text = (const char *)in.p;
  const size_t n = in.n;
  size_t newlines = 0;
  for (size_t i = 0; i < n; ++i) newlines += text[i] == '\n';
  d6v_framer_t f;
  d6v_framer_init(&f);
  size_t pos = 0, outcomes = 0, line_start = 0;
  while (pos < n) {
    const size_t k = n - pos < chunk ? n - pos : chunk;
    size_t off = 0;
    while (off < k) {
      size_t used = 0;
      const d6v_frame_status_t st = d6v_framer_push(&f, text + pos + off, k - off, &used);
      D6_FUZZ_CHECK(used >= 1 && used <= k - off);
      off += used;
      if (st == D6V_FRAME_MORE) continue;
      ++outcomes;
      const size_t end = pos + off - 1; /* the newline */
      D6_FUZZ_CHECK(text[end] == '\n');
      const size_t len = end - line_start;
      const int has_nul = memchr(text + line_start, '\0', len) != NULL;
      if (len > D6V_LINE_MAX_BYTES) {
        D6_FUZZ_CHECK(st == D6V_FRAME_TOO_LONG);
      } else if (has_nul) {
        D6_FUZZ_CHECK(st == D6V_FRAME_NUL);
      } else {
        D6_FUZZ_CHECK(st == D6V_FRAME_LINE && strlen(f.line) == len);
        D6_FUZZ_CHECK(memcmp(f.line, text + line_start, len) == 0);
        check_parse(f.line);
      }
      line_start = end + 1;
    }
    pos += k;
  }
  const d6v_frame_status_t last = d6v_framer_finish(&f);
  if (line_start < n) {
    ++outcomes;
    D6_FUZZ_CHECK(last != D6V_FRAME_MORE);
    if (last == D6V_FRAME_LINE) check_parse(f.line);
  } else {
    D6_FUZZ_CHECK(last == D6V_FRAME_MORE);
  }
  D6_FUZZ_CHECK(outcomes == newlines + (line_start < n ? 1u : 0u));
  D6_FUZZ_CHECK(d6v_framer_finish(&f) == D6V_FRAME_MORE);
  return 0;
}

void d6_fuzz_seeds(d6_fuzz_seeds_t *sd) {
  static const char *const seeds[] = {
      "\x10" "8191 8200 8150 100 16383 0\n",
      "\x03" "8191 M 8150 100 S 0\n# comment\n\n8191 8191 8191 8191 8191 8191",
      "\x01" "D U M1234 F200 W B\n",
      "\x20" "8191 8200 8150 100 16384 0\n1 2 3\n",
  };
  for (size_t i = 0; i < sizeof seeds / sizeof seeds[0]; ++i)
    d6_fuzz_emit(sd, seeds[i], strlen(seeds[i]));
  char big[700];
  big[0] = 1;
  memset(big + 1, '7', sizeof big - 3);
  big[sizeof big - 2] = '\n';
  big[sizeof big - 1] = '0';
  d6_fuzz_emit(sd, big, sizeof big);
  static const char nul[] = "\x05" "8191 8200\0 8150 100 16383 0\n0 0 0 0 0 0\n";
  d6_fuzz_emit(sd, nul, sizeof nul - 1);
}

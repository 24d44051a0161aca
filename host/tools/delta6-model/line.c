#include "line.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int d6cli_read_line(FILE *in, char *buf, size_t cap, size_t *len, int *too_long) {
  size_t n = 0, kept = 0;
  int c;
  *too_long = 0;
  const size_t limit = cap - 1 < D6CLI_LINE_MAX ? cap - 1 : D6CLI_LINE_MAX;
  while ((c = getc(in)) != EOF && c != '\n') {
    if (kept < limit) {
      buf[kept++] = (char)c;
    } else {
      *too_long = 1;
    }
    ++n;
  }
  buf[kept] = '\0';
  *len = kept;
  return (n > 0 || c == '\n') ? 1 : 0;
}

static int is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

d6cli_line_kind_t d6cli_parse_line(const char *line, size_t len, double *v, int max, int *count) {
  *count = 0;
  if (memchr(line, '\0', len) != NULL) return D6CLI_LINE_NUL;
  const char *s = line, *end_of_line = line + len;
  int n = 0, nonfinite = 0;
  for (;;) {
    while (s < end_of_line && is_space(*s)) ++s;
    if (s == end_of_line) break;
    char *end = NULL;
    const double x = strtod(s, &end);
    if (end == s || end > end_of_line || (end < end_of_line && !is_space(*end))) {
      return D6CLI_LINE_MALFORMED;
    }
    if (!isfinite(x)) nonfinite = 1;
    if (n < max) v[n] = x;
    ++n;
    s = end;
  }
  *count = n;
  if (n == 0) return D6CLI_LINE_BLANK;
  return nonfinite ? D6CLI_LINE_NONFINITE : D6CLI_LINE_NUMBERS;
}

#include "counts_line.h"

#include <ctype.h>
#include <string.h>

static const char *skip_ws(const char *p) {
  while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') ++p;
  return p;
}

/* Decimal 0..16383; *end after the digits. Returns -1 when malformed. */
static long parse_count(const char *p, const char **end) {
  long v = 0;
  int digits = 0;
  while (isdigit((unsigned char)*p)) {
    v = v * 10 + (*p - '0');
    if (v > (long)D6_ERCK_COUNT_MAX) return -1;
    ++p;
    ++digits;
  }
  *end = p;
  return digits > 0 ? v : -1;
}

d6v_line_status_t d6v_parse_counts_line(const char *line,
                                        uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES],
                                        uint8_t bus_flags[D6_ERCK_ENCODERS]) {
  const char *p = skip_ws(line);
  if (*p == '\0' || *p == '#') return D6V_LINE_SKIP;
  for (int i = 0; i < D6_ERCK_ENCODERS; ++i) {
    p = skip_ws(p);
    if (*p == '\0') return D6V_LINE_ERROR;
    char kind = 0;
    if (isalpha((unsigned char)*p)) kind = (char)toupper((unsigned char)*p++);
    long count = 0;
    if (isdigit((unsigned char)*p)) {
      count = parse_count(p, &p);
      if (count < 0) return D6V_LINE_ERROR;
    } else if (kind == 0) {
      return D6V_LINE_ERROR;
    }
    if (*p != '\0' && *p != ' ' && *p != '\t' && *p != '\r' && *p != '\n') return D6V_LINE_ERROR;
    bus_flags[i] = 0;
    uint8_t *f = frames[i];
    switch (kind) {
      case 0:
        d6_erck_encode_angle((uint16_t)count, f);
        break;
      case 'D':
        memset(f, 0x00, D6_ERCK_FRAME_BYTES);
        break;
      case 'U':
        memset(f, 0xFF, D6_ERCK_FRAME_BYTES);
        break;
      case 'M':
        d6_erck_encode_angle((uint16_t)count, f);
        f[3] ^= 0x10u; /* inverse no longer the complement */
        break;
      case 'F':
        d6_erck_encode_angle((uint16_t)count, f);
        f[0] ^= 0x20u; /* a data bit flipped on the wire */
        break;
      case 'S':
        d6_erck_encode_diag(D6_ERCK_DIAG_FIELD_STRONG, f);
        break;
      case 'W':
        d6_erck_encode_diag(D6_ERCK_DIAG_FIELD_WEAK, f);
        break;
      case 'B':
        memset(f, 0xFF, D6_ERCK_FRAME_BYTES);
        bus_flags[i] = D6_ERCK_F_BUS;
        break;
      default:
        return D6V_LINE_ERROR;
    }
  }
  p = skip_ws(p);
  return (*p == '\0' || *p == '#') ? D6V_LINE_SAMPLE : D6V_LINE_ERROR;
}

void d6v_framer_init(d6v_framer_t *f) {
  f->len = 0;
  f->too_long = false;
  f->nul = false;
  f->line[0] = '\0';
}

static d6v_frame_status_t end_line(d6v_framer_t *f) {
  const d6v_frame_status_t st =
      f->too_long ? D6V_FRAME_TOO_LONG : (f->nul ? D6V_FRAME_NUL : D6V_FRAME_LINE);
  f->line[f->len] = '\0';
  f->len = 0;
  f->too_long = false;
  f->nul = false;
  return st;
}

d6v_frame_status_t d6v_framer_push(d6v_framer_t *f, const char *data, size_t n, size_t *used) {
  const char *nl = memchr(data, '\n', n);
  const size_t take = nl != NULL ? (size_t)(nl - data) : n;
  if (memchr(data, '\0', take) != NULL) f->nul = true;
  if (!f->too_long) {
    if (take > D6V_LINE_MAX_BYTES - f->len) {
      f->too_long = true;
    } else {
      memcpy(f->line + f->len, data, take);
      f->len += take;
    }
  }
  if (nl == NULL) {
    *used = n;
    return D6V_FRAME_MORE;
  }
  *used = take + 1u;
  return end_line(f);
}

d6v_frame_status_t d6v_framer_finish(d6v_framer_t *f) {
  if (f->len == 0 && !f->too_long && !f->nul) return D6V_FRAME_MORE;
  return end_line(f);
}

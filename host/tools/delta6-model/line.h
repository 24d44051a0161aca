#ifndef D6CLI_LINE_H
#define D6CLI_LINE_H
/// @file line.h
/// delta6-model's input lines: reading one line of any bytes from a stream
/// (its length is the bytes read, so a NUL byte cannot hide or split it) and
/// parsing it into numbers.
#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Longest line accepted, bytes before the newline.
#define D6CLI_LINE_MAX 4094

typedef enum {
  D6CLI_LINE_NUMBERS = 0,   ///< whitespace-separated finite numbers (count in *count)
  D6CLI_LINE_BLANK = 1,     ///< only spaces, tabs, CR
  D6CLI_LINE_MALFORMED = 2, ///< a token is not a number
  D6CLI_LINE_NUL = 3,       ///< the line holds a NUL byte
  D6CLI_LINE_NONFINITE = 4  ///< numbers, one of them nan or inf (count in *count)
} d6cli_line_kind_t;

/// Reads one line (up to and without its newline) into buf (cap ≥
/// D6CLI_LINE_MAX + 1 bytes; NUL-terminated). Returns 0 at end of input
/// with nothing read, else 1; *len is the line's length in bytes (bytes
/// beyond D6CLI_LINE_MAX are consumed but not stored: *too_long is set).
int d6cli_read_line(FILE *in, char *buf, size_t cap, size_t *len, int *too_long);

/// Parses line[0..len) (line[len] must be '\0'): up to max numbers into v,
/// *count = how many numbers the line holds (also beyond max).
d6cli_line_kind_t d6cli_parse_line(const char *line, size_t len, double *v, int max, int *count);

#ifdef __cplusplus
}
#endif
#endif /* D6CLI_LINE_H */

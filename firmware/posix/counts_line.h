#ifndef D6_COUNTS_LINE_H
#define D6_COUNTS_LINE_H
/// @file counts_line.h
/// The virtual sensor's encoder input: one text line (stdin) or one UDP
/// datagram per sample, six whitespace-separated fields, one per encoder
/// 1..6. Each field is either a raw angle in counts (decimal 0..16383) or a
/// fault to inject, so that the same ERCK decode path as on the hardware
/// sees a bad frame:
///   D   disconnected line (reply all zeros)      U   stuck high (all ones)
///   M   inverted word does not match             F   one bit of the data word flipped
///   S   diagnostic: magnetic field too strong    W   diagnostic: field too weak
///   B   SPI transfer failure (bus timeout)
/// A fault letter may carry the count the frame is built from (`M1234`,
/// `F200`), default 0. Blank lines and lines starting with '#' are not
/// samples. Example: `8191 8200 8150 100 16383 0` or `8191 M 8150 100 S 0`.

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "erck/d6_erck.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  D6V_LINE_SAMPLE = 0,  ///< six fields parsed, frames built
  D6V_LINE_SKIP = 1,    ///< blank or comment
  D6V_LINE_ERROR = 2    ///< malformed (wrong field count, bad number, count > 16383)
} d6v_line_status_t;

/// Parses one line (NUL-terminated, trailing newline allowed) into the six
/// encoder replies and the bus flags (D6_ERCK_F_BUS for `B`).
d6v_line_status_t d6v_parse_counts_line(const char *line,
                                        uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES],
                                        uint8_t bus_flags[D6_ERCK_ENCODERS]);

/// Longest line (bytes before the newline) the input accepts. A longer line
/// is one error as a whole: no part of it is taken as a sample.
#define D6V_LINE_MAX_BYTES 511u

/// Splits a byte stream (stdin) into lines. Caller-owned; d6v_framer_init first.
typedef struct {
  char line[D6V_LINE_MAX_BYTES + 1u];  ///< the line (NUL-terminated) after D6V_FRAME_LINE
  size_t len;                          ///< bytes of the current line kept so far
  bool too_long;                       ///< the current line went over D6V_LINE_MAX_BYTES
  bool nul;                            ///< the current line holds a NUL byte
} d6v_framer_t;

typedef enum {
  D6V_FRAME_MORE = 0,      ///< every byte given was taken, no line end yet
  D6V_FRAME_LINE = 1,      ///< a whole line is in framer->line (without its newline)
  D6V_FRAME_TOO_LONG = 2,  ///< a whole line ended that was longer than D6V_LINE_MAX_BYTES
  D6V_FRAME_NUL = 3        ///< a whole line ended that held a NUL byte
} d6v_frame_status_t;

void d6v_framer_init(d6v_framer_t *f);
/// Takes bytes of data[0..n) up to and including the first newline (*used:
/// how many). Returns the line's outcome when a newline ended one, else MORE.
d6v_frame_status_t d6v_framer_push(d6v_framer_t *f, const char *data, size_t n, size_t *used);
/// End of the input: the outcome of an unterminated last line, MORE if none.
d6v_frame_status_t d6v_framer_finish(d6v_framer_t *f);

#ifdef __cplusplus
}
#endif
#endif /* D6_COUNTS_LINE_H */

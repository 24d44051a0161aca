#ifndef D6_BOARD_POSIX_H
#define D6_BOARD_POSIX_H
/// @file board_posix.h
/// board.h on a desktop (Linux): the POSIX port that runs the sensor
/// application as `delta6-virtual`. Encoder replies are synthesised from
/// counts read from stdin or a UDP socket (counts_line.h), CAN frames go to
/// any host CAN port (host/can: `udp:...`, `socketcan:...`), the config
/// "flash page" is a file, the tick is CLOCK_MONOTONIC or the input itself.

#include <stdbool.h>
#include <stdint.h>

#include "app/board.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  const char *can_url;        ///< host CAN port URL (required)
  const char *counts_src;     ///< "-" / "stdin" or "udp:HOST:PORT" (bound here)
  const char *flash_path;     ///< config page file, or NULL: in memory, erased at start
  bool fast;                  ///< one tick per input sample, no clock (else real time)
  uint32_t rate_override_hz;  ///< 0: the stored/commanded rate; else this rate at boot
  uint64_t max_samples;       ///< stop after this many ticks (0: no limit)
} d6_posix_options_t;

/// Opens the ports. On failure returns NULL and writes a one-line reason.
d6_board_t *d6_posix_board_open(const d6_posix_options_t *opt, char *err, size_t err_len);
void d6_posix_board_close(d6_board_t *b);
/// Statistics for the exit line.
typedef struct {
  uint64_t ticks, input_samples, input_errors, can_sent, can_dropped, can_received;
} d6_posix_stats_t;
void d6_posix_board_stats(const d6_board_t *b, d6_posix_stats_t *out);
/// Rate the application asked for (for --rate override at boot).
uint32_t d6_posix_board_rate_hz(const d6_board_t *b);

#ifdef __cplusplus
}
#endif
#endif /* D6_BOARD_POSIX_H */

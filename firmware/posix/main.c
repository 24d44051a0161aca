/* delta6-virtual: the sensor firmware's application on a desktop. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/app.h"
#include "board_posix.h"
#include "can_port_posix.h"

static void usage(FILE *f) {
  fputs(
      "usage: delta6-virtual --can URL [options]\n"
      "Runs the Delta6 sensor firmware's main loop on this machine: encoder counts in,\n"
      "CAN frames out (same decode, fixed-point pipeline and codec as the MCU).\n"
      "\n"
      "  --can URL         host CAN port: udp:... or socketcan:IFACE (see host/can)\n"
      "  --counts SRC      encoder counts: stdin (default) or udp:HOST:PORT to bind;\n"
      "                    one sample per line/datagram: six fields, each a raw count\n"
      "                    0..16383 or a fault to inject (D U M F S W B, see README)\n"
      "  --fast            one sample per input sample, as fast as input comes\n"
      "                    (default: real time at the stream rate, latest input held)\n"
      "  --rate HZ         sampling/stream rate at boot (default: stored, 1000)\n"
      "  --flash FILE      file that holds the config flash page (zero offsets, signs,\n"
      "                    variant); default: in memory, erased at start\n"
      "  --samples N       stop after N samples\n"
      "  --quiet           no summary line at exit\n"
      "  --help            this text\n"
      "Stops at end of input, after --samples, or on SIGINT/SIGTERM (exit 0).\n",
      f);
}

static int parse_u(const char *s, unsigned long long max, unsigned long long *out) {
  char *end = NULL;
  errno = 0;
  const unsigned long long v = strtoull(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v > max) return -1;
  *out = v;
  return 0;
}

int main(int argc, char **argv) {
  d6_posix_options_t opt;
  memset(&opt, 0, sizeof opt);
  opt.counts_src = "stdin";
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const char *a = argv[i];
    const bool has_val = i + 1 < argc;
    unsigned long long v = 0;
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      usage(stdout);
      return 0;
    } else if (strcmp(a, "--can") == 0 && has_val) {
      opt.can_url = argv[++i];
    } else if (strcmp(a, "--counts") == 0 && has_val) {
      opt.counts_src = argv[++i];
    } else if (strcmp(a, "--fast") == 0) {
      opt.fast = true;
    } else if (strcmp(a, "--rate") == 0 && has_val) {
      if (parse_u(argv[++i], D6_APP_RATE_MAX_HZ, &v) != 0 || v == 0) {
        fprintf(stderr, "delta6-virtual: --rate must be 1..%u\n", (unsigned)D6_APP_RATE_MAX_HZ);
        return 2;
      }
      opt.rate_override_hz = (uint32_t)v;
    } else if (strcmp(a, "--flash") == 0 && has_val) {
      opt.flash_path = argv[++i];
    } else if (strcmp(a, "--samples") == 0 && has_val) {
      if (parse_u(argv[++i], UINT64_MAX, &v) != 0) {
        fprintf(stderr, "delta6-virtual: --samples must be a count\n");
        return 2;
      }
      opt.max_samples = v;
    } else if (strcmp(a, "--quiet") == 0) {
      quiet = true;
    } else {
      fprintf(stderr, "delta6-virtual: unknown or incomplete option '%s' (see --help)\n", a);
      return 2;
    }
  }
  if (opt.can_url == NULL) {
    fprintf(stderr, "delta6-virtual: --can URL is required (see --help)\n");
    return 2;
  }
  char err[256] = "";
  if (!d6v_can_url_ok(opt.can_url, err, sizeof err)) {
    fprintf(stderr, "delta6-virtual: --can: %s\n", err);
    return 2;
  }
  d6_board_t *b = d6_posix_board_open(&opt, err, sizeof err);
  if (b == NULL) {
    fprintf(stderr, "delta6-virtual: %s\n", err);
    return 1;
  }
  d6_app_t app;
  d6_app_run(&app, b);
  d6_posix_stats_t st;
  d6_posix_board_stats(b, &st);
  if (!quiet) {
    fprintf(stderr,
            "delta6-virtual: stopped: samples=%llu input=%llu input_errors=%llu can_sent=%llu "
            "can_dropped=%llu invalid_samples=%lu kin_faults=%lu deadline_misses=%lu\n",
            (unsigned long long)st.ticks, (unsigned long long)st.input_samples,
            (unsigned long long)st.input_errors, (unsigned long long)st.can_sent,
            (unsigned long long)st.can_dropped, (unsigned long)app.enc.invalid_samples,
            (unsigned long)app.kin_faults, (unsigned long)app.deadline_misses);
  }
  d6_posix_board_close(b);
  return 0;
}

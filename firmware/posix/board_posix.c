/* board.h on Linux: the POSIX port of the sensor firmware. */
#define _POSIX_C_SOURCE 200809L
#include "board_posix.h"

#include "d6cfg/d6cfg.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/signalfd.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "can_port_posix.h"
#include "counts_line.h"
#include "d6cfg/d6cfg.h"

#define RX_QUEUE 32

struct d6_board {
  d6_posix_options_t opt;
  int64_t t0_ns;
  /* tick */
  uint32_t rate_hz;
  int64_t period_ns;
  int64_t next_ns;
  bool reboot;
  bool stop;
  uint64_t ticks;
  int sig_fd;
  /* encoder input */
  int in_fd;
  bool in_udp;
  bool in_eof;
  int in_saved_flags; /* stdin's file status flags before O_NONBLOCK (-1: not changed) */
  char buf[D6V_LINE_MAX_BYTES + 1u];
  size_t buf_pos, buf_len;
  d6v_framer_t framer;
  uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES];
  uint8_t bus[D6_ERCK_ENCODERS];
  bool have_input;
  uint64_t input_samples, input_errors;
  /* CAN */
  d6v_can_t *can;
  uint8_t node;
  bool fd;
  d6_can_frame_t rxq[RX_QUEUE];
  size_t rx_head, rx_len;
  uint64_t can_sent, can_dropped, can_received;
  /* flash page */
  uint8_t page[D6CFG_IMAGE_BYTES];
};

static int64_t mono_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

/* ---- inputs --------------------------------------------------------------- */

static int open_udp_bind(const char *spec, char *err, size_t n) {
  char host[256];
  const char *colon = strrchr(spec, ':');
  if (colon == NULL || colon == spec || (size_t)(colon - spec) >= sizeof host) {
    snprintf(err, n, "counts source '%s': expected udp:HOST:PORT", spec);
    return -1;
  }
  memcpy(host, spec, (size_t)(colon - spec));
  host[colon - spec] = '\0';
  struct addrinfo hints, *res = NULL;
  memset(&hints, 0, sizeof hints);
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  const int rc = getaddrinfo(host, colon + 1, &hints, &res);
  if (rc != 0) {
    snprintf(err, n, "counts source '%s': %s", spec, gai_strerror(rc));
    return -1;
  }
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0 || bind(fd, res->ai_addr, res->ai_addrlen) != 0) {
    snprintf(err, n, "counts source '%s': %s", spec, strerror(errno));
    if (fd >= 0) close(fd);
    freeaddrinfo(res);
    return -1;
  }
  freeaddrinfo(res);
  return fd;
}

/* One parsed sample into b->frames; true when a sample was taken. */
static bool take_text(d6_board_t *b, const char *line) {
  uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES];
  uint8_t bus[D6_ERCK_ENCODERS];
  switch (d6v_parse_counts_line(line, frames, bus)) {
    case D6V_LINE_SAMPLE:
      memcpy(b->frames, frames, sizeof frames);
      memcpy(b->bus, bus, sizeof bus);
      b->have_input = true;
      ++b->input_samples;
      return true;
    case D6V_LINE_SKIP:
      return false;
    case D6V_LINE_ERROR:
    default:
      ++b->input_errors;
      fprintf(stderr, "delta6-virtual: ignoring malformed counts line: %.80s\n", line);
      return false;
  }
}

/* A line the framer or the datagram size refused: one error for the line. */
static void line_error(d6_board_t *b, const char *why) {
  ++b->input_errors;
  fprintf(stderr, "delta6-virtual: ignoring counts line: %s\n", why);
}

/* What one framed line gives; true when a sample was taken. */
static bool take_framed(d6_board_t *b, d6v_frame_status_t st) {
  switch (st) {
    case D6V_FRAME_LINE:
      return take_text(b, b->framer.line);
    case D6V_FRAME_TOO_LONG:
      line_error(b, "longer than 511 bytes");
      return false;
    case D6V_FRAME_NUL:
      line_error(b, "holds a NUL byte");
      return false;
    case D6V_FRAME_MORE:
    default:
      return false;
  }
}

/* stdin: one complete line, reading more when needed (non-blocking). Returns
 * true when a sample was taken. */
static bool take_line(d6_board_t *b) {
  for (;;) {
    while (b->buf_pos < b->buf_len) {
      size_t used = 0;
      const d6v_frame_status_t st =
          d6v_framer_push(&b->framer, b->buf + b->buf_pos, b->buf_len - b->buf_pos, &used);
      b->buf_pos += used;
      if (take_framed(b, st)) return true;
    }
    b->buf_pos = b->buf_len = 0;
    if (b->in_eof) return take_framed(b, d6v_framer_finish(&b->framer));
    const ssize_t r = read(b->in_fd, b->buf, sizeof b->buf);
    if (r > 0) {
      b->buf_len = (size_t)r;
    } else if (r == 0) {
      b->in_eof = true;
    } else {
      if (errno == EINTR) continue;
      return false; /* EAGAIN: nothing now */
    }
  }
}

/* UDP: one datagram = one line. latest: drain and keep the newest. */
static bool take_datagram(d6_board_t *b, bool latest) {
  bool got = false;
  for (;;) {
    char line[D6V_LINE_MAX_BYTES + 2u];
    const ssize_t r = recv(b->in_fd, line, sizeof line - 1u, MSG_TRUNC);
    if (r < 0) return got;
    size_t len = (size_t)r;
    if (len > 0 && len <= D6V_LINE_MAX_BYTES + 1u && line[len - 1] == '\n') --len;
    if (len > D6V_LINE_MAX_BYTES) {
      line_error(b, "datagram longer than 511 bytes");
      continue;
    }
    if (memchr(line, '\0', len) != NULL) {
      line_error(b, "datagram holds a NUL byte");
      continue;
    }
    line[len] = '\0';
    if (take_text(b, line)) {
      got = true;
      if (!latest) return true;
    }
  }
}

static bool take_input(d6_board_t *b, bool latest) {
  return b->in_udp ? take_datagram(b, latest) : take_line(b);
}

/* ---- CAN receive queue ------------------------------------------------------ */

static void pump_can(d6_board_t *b) {
  d6_can_frame_t f;
  while (b->rx_len < RX_QUEUE && d6v_can_recv(b->can, &f, 0)) {
    ++b->can_received;
    if (f.id != d6_can_id(D6_CAN_MSG_COMMAND, b->node)) continue; /* acceptance filter */
    b->rxq[(b->rx_head + b->rx_len) % RX_QUEUE] = f;
    ++b->rx_len;
  }
}

static bool check_signals(d6_board_t *b) {
  struct signalfd_siginfo si;
  if (read(b->sig_fd, &si, sizeof si) == (ssize_t)sizeof si) b->stop = true;
  return b->stop;
}

/* ---- board.h ---------------------------------------------------------------- */

int64_t d6_board_time_ns(d6_board_t *b) {
  return mono_ns() - b->t0_ns;
}

void d6_board_set_rate_hz(d6_board_t *b, uint32_t rate_hz) {
  if (rate_hz == 0u) rate_hz = 1u;
  b->rate_hz = rate_hz;
  b->period_ns = 1000000000 / (int64_t)rate_hz;
  b->next_ns = mono_ns() + b->period_ns;
}

int32_t d6_board_wait_tick(d6_board_t *b) {
  if (b->reboot) {
    b->reboot = false;
    return D6_BOARD_REBOOT;
  }
  if (b->stop || (b->opt.max_samples != 0u && b->ticks >= b->opt.max_samples)) return -1;
  int32_t missed = 0;
  if (b->opt.fast) {
    /* As fast as input: block until the next sample (or EOF / signal). */
    for (;;) {
      if (check_signals(b)) return -1;
      if (take_input(b, false)) break;
      if (b->in_eof) return -1;
      struct pollfd p[2] = {{b->in_fd, POLLIN, 0}, {b->sig_fd, POLLIN, 0}};
      if (poll(p, 2, 5) < 0 && errno != EINTR) return -1;
      pump_can(b);
    }
  } else {
    const int64_t now = mono_ns();
    if (now - b->next_ns >= b->period_ns) { /* late: restart the schedule from now */
      missed = (int32_t)((now - b->next_ns) / b->period_ns);
      b->next_ns = now;
    }
    for (;;) {
      if (check_signals(b)) return -1;
      const int64_t left = b->next_ns - mono_ns();
      if (left <= 0) break;
      struct timespec ts = {(time_t)(left / 1000000000), (long)(left % 1000000000)};
      if (left > 2000000 && b->rx_len < RX_QUEUE) {
        /* Wait on the CAN port (commands), waking in time for the tick. */
        const int ms = (int)((left - 1000000) / 1000000);
        d6_can_frame_t f;
        if (d6v_can_recv(b->can, &f, ms > 10 ? 10 : ms)) {
          ++b->can_received;
          if (f.id == d6_can_id(D6_CAN_MSG_COMMAND, b->node)) {
            b->rxq[(b->rx_head + b->rx_len) % RX_QUEUE] = f;
            ++b->rx_len;
          }
        }
      } else {
        (void)clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, NULL);
      }
    }
    b->next_ns += b->period_ns;
    (void)take_input(b, true);
    if (!b->in_udp && b->in_eof && b->buf_len == 0u && b->opt.max_samples == 0u) {
      /* A finished file replays no further: stop after its last sample. */
      if (b->input_samples > 0u && b->ticks >= b->input_samples) return -1;
    }
  }
  pump_can(b);
  ++b->ticks;
  return missed;
}

void d6_board_read_encoders(d6_board_t *b, uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES],
                            uint8_t bus_flags[D6_ERCK_ENCODERS]) {
  if (!b->have_input) {
    /* No encoder input yet: what a board without encoders reads. */
    memset(frames, 0, D6_ERCK_ENCODERS * D6_ERCK_FRAME_BYTES);
    memset(bus_flags, 0, D6_ERCK_ENCODERS);
    return;
  }
  memcpy(frames, b->frames, sizeof b->frames);
  memcpy(bus_flags, b->bus, sizeof b->bus);
}

bool d6_board_can_send(d6_board_t *b, const d6_can_frame_t *frame) {
  d6_can_frame_t f = *frame;
  if (!b->fd) f.brs = false;
  if (!d6v_can_send(b->can, &f)) {
    ++b->can_dropped;
    return false;
  }
  ++b->can_sent;
  return true;
}

bool d6_board_can_recv(d6_board_t *b, d6_can_frame_t *frame) {
  pump_can(b);
  if (b->rx_len == 0u) return false;
  *frame = b->rxq[b->rx_head];
  b->rx_head = (b->rx_head + 1u) % RX_QUEUE;
  --b->rx_len;
  return true;
}

void d6_board_can_filter(d6_board_t *b, uint8_t node) {
  b->node = node;
}
void d6_board_can_set_fd(d6_board_t *b, bool fd) {
  b->fd = fd;
}
bool d6_board_can_error_seen(d6_board_t *b) {
  return d6v_can_error_seen(b->can);
}

bool d6_board_cfg_read(d6_board_t *b, uint8_t *image, size_t n) {
  if (n > sizeof b->page) return false;
  memcpy(image, b->page, n);
  return true;
}

bool d6_board_cfg_write(d6_board_t *b, const uint8_t *image, size_t n) {
  if (n > sizeof b->page || n % 8u != 0u) return false;
  if (b->opt.flash_path != NULL) {
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s.tmp", b->opt.flash_path);
    FILE *f = fopen(tmp, "wb");
    if (f == NULL) return false;
    const bool ok = fwrite(image, 1, n, f) == n;
    if (fclose(f) != 0 || !ok || rename(tmp, b->opt.flash_path) != 0) {
      (void)remove(tmp);
      return false;
    }
  }
  memset(b->page, 0xFF, sizeof b->page);
  memcpy(b->page, image, n);
  return true;
}

void d6_board_watchdog_kick(d6_board_t *b) {
  (void)b;
}
bool d6_board_reset_by_watchdog(d6_board_t *b) {
  (void)b;
  return false;
}
void d6_board_reboot(d6_board_t *b) {
  b->reboot = true;
}

uint32_t d6_board_max_rate_hz(d6_board_t *b) {
  (void)b;
  return D6CFG_RATE_MAX_HZ; /* no SPI: counts come from the input */
}

uint32_t d6_board_boot_rate_hz(d6_board_t *b, uint32_t stored_rate_hz) {
  return b->opt.rate_override_hz != 0u ? b->opt.rate_override_hz : stored_rate_hz;
}

/* ---- open / close ----------------------------------------------------------- */

d6_board_t *d6_posix_board_open(const d6_posix_options_t *opt, char *err, size_t n) {
  d6_board_t *b = calloc(1, sizeof *b);
  if (b == NULL) {
    snprintf(err, n, "out of memory");
    return NULL;
  }
  b->opt = *opt;
  b->t0_ns = mono_ns();
  b->in_fd = -1;
  b->in_saved_flags = -1;
  b->sig_fd = -1;
  d6v_framer_init(&b->framer);
  memset(b->page, 0xFF, sizeof b->page); /* erased flash */
  if (opt->flash_path != NULL) {
    FILE *f = fopen(opt->flash_path, "rb");
    if (f != NULL) {
      (void)fread(b->page, 1, sizeof b->page, f);
      fclose(f);
    } else if (errno != ENOENT) {
      snprintf(err, n, "flash file '%s': %s", opt->flash_path, strerror(errno));
      d6_posix_board_close(b);
      return NULL;
    }
  }
  const char *src = opt->counts_src != NULL ? opt->counts_src : "stdin";
  if (strcmp(src, "-") == 0 || strcmp(src, "stdin") == 0) {
    b->in_fd = STDIN_FILENO;
    const int fl = fcntl(b->in_fd, F_GETFL);
    if (fl >= 0 && (fl & O_NONBLOCK) == 0 && fcntl(b->in_fd, F_SETFL, fl | O_NONBLOCK) == 0) {
      b->in_saved_flags = fl; /* restored at close: stdin may be shared with other processes */
    }
  } else if (strncmp(src, "udp:", 4) == 0) {
    b->in_fd = open_udp_bind(src + 4, err, n);
    b->in_udp = true;
    if (b->in_fd < 0) {
      d6_posix_board_close(b);
      return NULL;
    }
  } else {
    snprintf(err, n, "counts source '%s': expected stdin or udp:HOST:PORT", src);
    d6_posix_board_close(b);
    return NULL;
  }
  b->can = d6v_can_open(opt->can_url, err, n);
  if (b->can == NULL) {
    d6_posix_board_close(b);
    return NULL;
  }
  sigset_t mask;
  sigemptyset(&mask);
  sigaddset(&mask, SIGINT);
  sigaddset(&mask, SIGTERM);
  sigprocmask(SIG_BLOCK, &mask, NULL);
  b->sig_fd = signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC);
  if (b->sig_fd < 0) {
    snprintf(err, n, "signalfd: %s", strerror(errno));
    d6_posix_board_close(b);
    return NULL;
  }
  d6_board_set_rate_hz(b, 1000u);
  return b;
}

void d6_posix_board_close(d6_board_t *b) {
  if (b == NULL) return;
  if (b->can != NULL) d6v_can_close(b->can);
  if (b->in_fd >= 0 && b->in_udp) close(b->in_fd);
  if (b->in_fd >= 0 && !b->in_udp && b->in_saved_flags >= 0) {
    (void)fcntl(b->in_fd, F_SETFL, b->in_saved_flags);
  }
  if (b->sig_fd >= 0) close(b->sig_fd);
  free(b);
}

void d6_posix_board_stats(const d6_board_t *b, d6_posix_stats_t *out) {
  out->ticks = b->ticks;
  out->input_samples = b->input_samples;
  out->input_errors = b->input_errors;
  out->can_sent = b->can_sent;
  out->can_dropped = b->can_dropped;
  out->can_received = b->can_received;
}

uint32_t d6_posix_board_rate_hz(const d6_board_t *b) {
  return b->rate_hz;
}

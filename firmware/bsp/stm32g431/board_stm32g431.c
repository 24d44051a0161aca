/* board.h on the STM32G431 sensor board, and the firmware's main(). */
#include "app/app.h"
#include "app/board.h"
#include "g4.h"
#include "regs.h"

struct d6_board {
  uint32_t period_us; /* sampling period */
  uint32_t next_us;   /* TIM2 time of the next tick */
  uint32_t last_us;   /* for the 64-bit extension of TIM2 */
  uint64_t high_us;   /* accumulated wraps */
  bool fd;
  uint8_t node;
  bool watchdog_reset;
  bool can_ok;
};

#define WATCHDOG_MS 100u

static uint64_t now_us(d6_board_t *b) {
  const uint32_t t = g4_tim2_us();
  if (t < b->last_us) b->high_us += (uint64_t)1 << 32;
  b->last_us = t;
  return b->high_us | t;
}

int64_t d6_board_time_ns(d6_board_t *b) {
  return (int64_t)now_us(b) * 1000;
}

void d6_board_set_rate_hz(d6_board_t *b, uint32_t rate_hz) {
  if (rate_hz == 0u) rate_hz = 1u;
  b->period_us = 1000000u / rate_hz;
  b->next_us = g4_tim2_us() + b->period_us;
}

uint32_t d6_board_max_rate_hz(d6_board_t *b) {
  (void)b;
  /* Reading the six encoders takes ~0.5 ms (6 x 6 bytes at 664 kHz plus the
   * gaps, README), so 2 kHz is the most this board samples at; the CAN FD
   * stream itself would carry more (d6_can_max_rate_hz). */
  return G4_MAX_RATE_HZ;
}

uint32_t d6_board_boot_rate_hz(d6_board_t *b, uint32_t stored_rate_hz) {
  (void)b;
  return stored_rate_hz;
}

int32_t d6_board_wait_tick(d6_board_t *b) {
  int32_t missed = 0;
  /* Late: count the whole periods already gone and restart from now. */
  uint32_t late = g4_tim2_us() - b->next_us;
  if ((int32_t)late >= 0 && late >= b->period_us) {
    missed = (int32_t)(late / b->period_us);
    b->next_us = g4_tim2_us();
  }
  while ((int32_t)(g4_tim2_us() - b->next_us) < 0) {
    g4_iwdg_kick();
  }
  b->next_us += b->period_us;
  (void)now_us(b);
  return missed;
}

void d6_board_read_encoders(d6_board_t *b, uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES],
                            uint8_t bus_flags[D6_ERCK_ENCODERS]) {
  (void)b;
  static const uint8_t tx[D6_ERCK_XFER_BYTES] = {D6_ERCK_CMD0, D6_ERCK_CMD1, 0xFF,
                                                 0xFF,         0xFF,         0xFF};
  for (unsigned i = 0; i < D6_ERCK_ENCODERS; ++i) {
    uint8_t rx[D6_ERCK_XFER_BYTES] = {0};
    const bool ok = g4_spi_xfer(i, tx, rx, sizeof rx);
    for (unsigned k = 0; k < D6_ERCK_FRAME_BYTES; ++k) frames[i][k] = rx[2u + k];
    bus_flags[i] = ok ? 0u : (uint8_t)D6_ERCK_F_BUS;
  }
}

/* The Tx FIFO has 3 elements and a tick sends up to 6 frames (heartbeat +
 * sample): wait for a free element, at most two classic frame times. */
#define CAN_TX_WAIT_US 300u

bool d6_board_can_send(d6_board_t *b, const d6_can_frame_t *f) {
  if (!b->can_ok) return false;
  const uint32_t t0 = g4_tim2_us();
  while (!g4_fdcan_tx_free()) {
    if ((uint32_t)(g4_tim2_us() - t0) > CAN_TX_WAIT_US) return false;
  }
  return g4_fdcan_send(f->id, f->data, f->len, f->fd && b->fd, f->brs);
}

bool d6_board_can_recv(d6_board_t *b, d6_can_frame_t *f) {
  if (!b->can_ok) return false;
  return g4_fdcan_recv(&f->id, f->data, &f->len, &f->fd, &f->brs);
}

static void can_start(d6_board_t *b) {
  g4_fdcan_config_t c;
  c.nominal_bps = D6_CAN_NOMINAL_BITRATE_BPS;
  c.data_bps = D6_CAN_FD_DATA_BITRATE_BPS;
  c.fd = b->fd;
  c.loopback = false;
  c.accept_id = (uint16_t)d6_can_id(D6_CAN_MSG_COMMAND, b->node);
  b->can_ok = g4_fdcan_init(&c);
}

void d6_board_can_filter(d6_board_t *b, uint8_t node) {
  b->node = node;
  can_start(b);
}

void d6_board_can_set_fd(d6_board_t *b, bool fd) {
  if (fd == b->fd && b->can_ok) return;
  b->fd = fd;
  can_start(b);
}

bool d6_board_can_error_seen(d6_board_t *b) {
  return !b->can_ok || g4_fdcan_error();
}

bool d6_board_cfg_read(d6_board_t *b, uint8_t *image, size_t n) {
  (void)b;
  g4_flash_cfg_read(image, n);
  return true;
}

bool d6_board_cfg_write(d6_board_t *b, const uint8_t *image, size_t n) {
  (void)b;
  g4_iwdg_kick(); /* a page erase takes up to ~40 ms */
  const bool ok = g4_flash_cfg_write(image, n);
  g4_iwdg_kick();
  return ok;
}

void d6_board_watchdog_kick(d6_board_t *b) {
  (void)b;
  g4_iwdg_kick();
}

bool d6_board_reset_by_watchdog(d6_board_t *b) {
  return b->watchdog_reset;
}

void d6_board_reboot(d6_board_t *b) {
  (void)b;
  /* Let the ACK leave the Tx FIFO (≤ 3 frames, < 1 ms at 1 Mbit/s). */
  g4_delay_us(2000u);
  g4_system_reset();
}

int main(void) {
  d6_board_t board = {0};
  board.watchdog_reset = g4_reset_was_iwdg();
  /* The watchdog first (it runs from LSI, whatever the clock does), then the
   * bounded clock start-up. Without 170 MHz nothing timed can run (tick, SPI,
   * CAN bit timing): wait for the watchdog, which resets and retries; the
   * next good boot reports FAULT_WATCHDOG in every STATUS frame. */
  g4_iwdg_start(WATCHDOG_MS);
  if (g4_clock_init() == G4_CLOCK_FAILED) {
    for (;;) {
    }
  }
  g4_tim2_init();
  g4_spi_init();
  board.period_us = 1000u;
  board.next_us = g4_tim2_us();
  d6_app_t app;
  d6_app_run(&app, &board);
  g4_system_reset();
}

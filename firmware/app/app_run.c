/* The application on a board (board.h): one tick, the main loop, boot. */
#include "app.h"
#include "board.h"

/* ---- glue ---------------------------------------------------------------- */

static void send_all(d6_app_t *app, d6_board_t *b, const d6_can_frame_t *f, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    if (!d6_board_can_send(b, &f[i])) {
      ++app->tx_dropped;
      app->latched |= D6_CAN_FAULT_TX_OVERRUN;
    }
  }
}

/* At most this many commands per tick, so a flood cannot starve the stream. */
#define APP_COMMANDS_PER_TICK 4

void d6_app_step(d6_app_t *app, d6_board_t *b, int32_t missed_ticks) {
  d6_can_frame_t out[D6_APP_MAX_FRAMES_PER_TICK];
  if (missed_ticks > 0) {
    app->deadline_misses += (uint32_t)missed_ticks;
    app->latched |= D6_CAN_FAULT_DEADLINE;
  }
  uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES];
  uint8_t bus[D6_ERCK_ENCODERS];
  d6_board_read_encoders(b, frames, bus);
  /* Heartbeat first: a receiver that starts with it knows the stream's
   * content before the first sample's frames arrive. */
  if (d6_board_can_error_seen(b)) app->latched |= D6_CAN_FAULT_BUS_ERROR;
  send_all(app, b, out, d6_app_heartbeat(app, d6_board_time_ns(b), out));
  send_all(app, b, out, d6_app_update(app, frames, bus, out, D6_CAN_MAX_FRAMES_PER_SAMPLE));

  for (int k = 0; k < APP_COMMANDS_PER_TICK; ++k) {
    d6_can_frame_t in;
    if (!d6_board_can_recv(b, &in)) break;
    d6_app_reply_t r;
    d6_app_command(app, &in, &r);
    if (!r.respond) continue;
    if ((r.effects & D6_APP_FX_STORE) && !d6_board_cfg_write(b, app->image, sizeof app->image)) {
      d6_app_store_failed(app, &r);
    }
    size_t n = 0;
    (void)d6_can_pack_ack(app->cfg.node_id, &r.ack, &out[n++]);
    if (r.status_info) n += d6_app_status_info(app, d6_board_time_ns(b), &out[n]);
    send_all(app, b, out, n);
    if (r.effects & D6_APP_FX_RATE) d6_board_set_rate_hz(b, app->rate_hz);
    if (r.effects & D6_APP_FX_BUS) d6_board_can_set_fd(b, app->layout == D6_CAN_LAYOUT_FD);
    if (r.effects & D6_APP_FX_REBOOT) {
      d6_board_reboot(b);
      return; /* ports that return restart at the next wait_tick */
    }
  }
  d6_board_watchdog_kick(b);
}

static void boot(d6_app_t *app, d6_board_t *b) {
  uint8_t img[D6CFG_IMAGE_BYTES];
  const bool ok = d6_board_cfg_read(b, img, sizeof img);
  d6_app_init(app, ok ? img : NULL, sizeof img, d6_board_reset_by_watchdog(b), d6_board_time_ns(b));
  d6_board_can_filter(b, app->cfg.node_id);
  d6_board_can_set_fd(b, app->layout == D6_CAN_LAYOUT_FD);
  const uint32_t board_max = d6_board_max_rate_hz(b);
  if (board_max >= D6CFG_RATE_MIN_HZ && board_max < app->max_rate_hz) {
    app->max_rate_hz = (uint16_t)board_max;
  }
  const uint32_t rate = d6_board_boot_rate_hz(b, app->rate_hz);
  if (rate >= D6CFG_RATE_MIN_HZ && rate <= D6_APP_RATE_MAX_HZ) app->rate_hz = (uint16_t)rate;
  if (app->rate_hz > app->max_rate_hz) app->rate_hz = app->max_rate_hz; /* stored for a faster board */
  d6_board_set_rate_hz(b, app->rate_hz);
}

void d6_app_run(d6_app_t *app, d6_board_t *b) {
  boot(app, b);
  for (;;) {
    const int32_t t = d6_board_wait_tick(b);
    if (t == D6_BOARD_REBOOT) {
      boot(app, b);
      continue;
    }
    if (t < 0) return;
    d6_app_step(app, b, t);
  }
}

#include "app.h"

/* ---- configuration ------------------------------------------------------ */

static void apply_cfg(d6_app_t *app) {
  d6fix_params_default(&app->fix, (d6fix_variant_t)app->cfg.variant);
  for (int i = 0; i < D6FIX_JOINTS; ++i) app->fix.joint_sign[i] = app->cfg.joint_sign[i];
  (void)d6fix_params_init(&app->fix); /* signs are ±1 (d6cfg_validate): cannot fail */
  app->cfg_crc = d6cfg_record_crc(&app->cfg);
}

static void reset_stream_from_cfg(d6_app_t *app) {
  app->content = app->cfg.stream_mask & D6_CAN_CONTENT_ALL;
  if (app->content == 0u) app->content = D6_CAN_CONTENT_DEFAULT;
  app->layout = app->cfg.can_fd ? D6_CAN_LAYOUT_FD : D6_CAN_LAYOUT_CLASSIC;
  app->rate_hz = app->cfg.rate_hz;
}

void d6_app_init(d6_app_t *app, const uint8_t *cfg_image_or_null, size_t n, bool watchdog_reset,
                 int64_t now_ns) {
  const d6_app_t zero = {0};
  *app = zero;
  app->cfg_status = d6cfg_decode(cfg_image_or_null, n, &app->cfg);
  app->watchdog_reset = watchdog_reset;
  apply_cfg(app);
  app->stored_node_id = app->cfg.node_id;
  d6_erck_bank_init(&app->enc);
  app->fix_status = D6FIX_OK;
  app->max_rate_hz = D6_APP_RATE_MAX_HZ;
  reset_stream_from_cfg(app);
  app->streaming = true;
  app->boot_ns = now_ns;
  app->next_heartbeat_ns = now_ns;
}

/* ---- one sample ---------------------------------------------------------- */

static int32_t sub_sat(int32_t a, int32_t b) {
  const int64_t d = (int64_t)a - (int64_t)b;
  if (d > INT32_MAX) return INT32_MAX;
  if (d < INT32_MIN) return INT32_MIN;
  return (int32_t)d;
}

/* A wire value d6fix clamped is handed to the codec one step beyond int16, so
 * the codec clips it again and flags the frame (D6_CAN_ST_SATURATED). */
static int32_t wire_value(int16_t v, uint16_t sat_mask, unsigned bit) {
  if ((sat_mask & (1u << bit)) == 0u) return v;
  return v > 0 ? (int32_t)INT16_MAX + 1 : (int32_t)INT16_MIN - 1;
}

static uint8_t stream_status(const d6_app_t *app) {
  uint8_t st = 0;
  if (!app->sample.valid)
    st |= D6_CAN_ST_ENC_FAULT;
  else if (!app->have_state)
    st |= D6_CAN_ST_KIN_FAULT;
  if (app->tared) st |= D6_CAN_ST_TARED;
  if (!app->cfg.zeroed) st |= D6_CAN_ST_NOT_ZEROED;
  return st;
}

size_t d6_app_update(d6_app_t *app, const uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES],
                     const uint8_t *bus_flags_or_null, d6_can_frame_t *out, size_t max_frames) {
  ++app->samples;
  d6_erck_bank_decode(&app->enc, frames, bus_flags_or_null, &app->sample);
  app->have_state = false;
  if (app->sample.valid) {
    app->fix_status =
        d6fix_update(&app->fix, app->sample.angle_counts, app->cfg.zero_counts, &app->state);
    if (app->fix_status == D6FIX_OK) {
      app->have_state = true;
      for (int i = 0; i < 3; ++i) {
        app->untared_force[i] = app->state.force_n[i];
        app->untared_moment[i] = app->state.moment_nm[i];
      }
      if (app->tared) { /* the state carries the tared wrench from here on */
        for (int i = 0; i < 3; ++i) {
          app->state.force_n[i] = sub_sat(app->state.force_n[i], app->bias_force[i]);
          app->state.moment_nm[i] = sub_sat(app->state.moment_nm[i], app->bias_moment[i]);
        }
      }
      if (d6fix_to_wire(&app->state, &app->wire) != 0u) app->latched |= D6_CAN_FAULT_SATURATED;
    } else {
      ++app->kin_faults;
    }
  }
  if (!app->streaming) return 0;

  d6_can_sample_t s;
  const uint16_t m = app->wire.sat_mask;
  s.seq = app->seq;
  s.status = stream_status(app);
  if (m == 0u) { /* the usual case: nothing clamped */
    for (unsigned i = 0; i < 3; ++i) {
      s.position[i] = app->wire.pos_lsb[i];
      s.orientation[i] = app->wire.rpy_lsb[i];
      s.force[i] = app->wire.force_lsb[i];
      s.moment[i] = app->wire.moment_lsb[i];
    }
  } else {
    for (unsigned i = 0; i < 3; ++i) {
      s.position[i] = wire_value(app->wire.pos_lsb[i], m, i);
      s.orientation[i] = wire_value(app->wire.rpy_lsb[i], m, 3 + i);
      s.force[i] = wire_value(app->wire.force_lsb[i], m, 6 + i);
      s.moment[i] = wire_value(app->wire.moment_lsb[i], m, 9 + i);
    }
  }
  for (int i = 0; i < D6_ERCK_ENCODERS; ++i) s.raw[i] = app->sample.angle_counts[i];
  s.raw_err = app->sample.fault_mask;
  const size_t nf =
      d6_can_pack_sample(app->cfg.node_id, &s, app->content, app->layout, out, max_frames);
  ++app->seq;
  return nf;
}

/* ---- commands ------------------------------------------------------------ */

/* The stored record is the running configuration with the node id that
 * takes effect at the next boot (SET_NODE_ID). */
static void prepare_store(d6_app_t *app, d6_app_reply_t *r, const d6cfg_t *before,
                          uint8_t node_before) {
  app->cfg_before_store = *before;
  app->node_before_store = node_before;
  d6cfg_t rec = app->cfg;
  rec.node_id = app->stored_node_id;
  if (d6cfg_encode(&rec, app->image, sizeof app->image) != D6CFG_OK) {
    app->cfg = *before;
    app->stored_node_id = node_before;
    r->ack.result = D6_CAN_NACK_ARGUMENT;
    return;
  }
  r->effects |= D6_APP_FX_STORE;
  apply_cfg(app);
}

/* One stream rate range: the config record's (delta6-cfg, boot) is the
 * protocol's (SET_STREAM, d6cat; proto/delta6.dbc). C99: a negative array
 * size is an error. */
typedef char d6_app_rate_range_check[(D6CFG_RATE_MIN_HZ == D6_CAN_RATE_MIN_HZ && D6CFG_RATE_MAX_HZ == D6_CAN_RATE_MAX_HZ) ? 1 : -1];

uint32_t d6_app_max_rate_hz(const d6_app_t *app, uint8_t content, d6_can_layout_t layout) {
  const uint32_t bus = d6_can_max_rate_hz(content, layout, D6_APP_BUS_LOAD_MAX_PPM);
  return bus < app->max_rate_hz ? bus : app->max_rate_hz;
}

void d6_app_command(d6_app_t *app, const d6_can_frame_t *frame, d6_app_reply_t *r) {
  const d6_app_reply_t none = {0};
  *r = none;
  /* Only our COMMAND id (the board filters too); a wrong length is NACKed. */
  if (frame->id != d6_can_id(D6_CAN_MSG_COMMAND, app->cfg.node_id)) return;
  r->respond = true;
  d6_can_command_t c = {0};
  const d6_can_err_t err = d6_can_unpack_command(frame, NULL, &c);
  r->ack.opcode = c.opcode;
  r->ack.token = c.token;
  r->ack.result = (uint8_t)d6_can_nack_for(err);
  r->ack.detail = 0;
  if (err != D6_CAN_OK) {
    ++app->bad_commands;
    return;
  }
  const d6cfg_t before = app->cfg;
  const uint8_t node_before = app->stored_node_id;
  switch ((d6_can_opcode_t)c.opcode) {
    case D6_CAN_OP_TARE:
      if (!app->have_state) {
        r->ack.result = D6_CAN_NACK_FAULT;
        break;
      }
      for (int i = 0; i < 3; ++i) {
        app->bias_force[i] = app->untared_force[i];
        app->bias_moment[i] = app->untared_moment[i];
      }
      app->tared = true;
      break;
    case D6_CAN_OP_CLEAR_TARE:
      app->tared = false;
      break;
    case D6_CAN_OP_ZERO:
      if (!app->sample.valid) {
        r->ack.result = D6_CAN_NACK_FAULT;
        break;
      }
      for (int i = 0; i < D6_ERCK_ENCODERS; ++i)
        app->cfg.zero_counts[i] = app->sample.angle_counts[i];
      app->cfg.zeroed = 1;
      app->tared = false; /* the bias was taken against the old neutral pose */
      prepare_store(app, r, &before, node_before);
      break;
    case D6_CAN_OP_SET_STREAM: {
      const uint8_t content = c.content;
      const uint32_t max_hz = d6_app_max_rate_hz(app, content, c.layout);
      if (c.rate_hz > max_hz) {
        /* The stream stays as it was; the NACK names the limit. */
        r->ack.result = D6_CAN_NACK_RATE;
        r->ack.detail = max_hz;
        break;
      }
      if (c.rate_hz != app->rate_hz) r->effects |= D6_APP_FX_RATE;
      if (c.layout != app->layout) r->effects |= D6_APP_FX_BUS;
      app->rate_hz = c.rate_hz;
      app->content = content;
      app->layout = c.layout;
      r->ack.detail = app->rate_hz;
      break;
    }
    case D6_CAN_OP_START:
      app->streaming = true;
      break;
    case D6_CAN_OP_STOP:
      app->streaming = false;
      break;
    case D6_CAN_OP_REBOOT:
      r->effects |= D6_APP_FX_REBOOT;
      break;
    case D6_CAN_OP_QUERY:
      r->status_info = true;
      r->ack.detail = app->cfg_crc;
      break;
    case D6_CAN_OP_SAVE:
      /* The stream settings in effect become the boot values. */
      app->cfg.rate_hz = app->rate_hz;
      app->cfg.stream_mask = app->content;
      app->cfg.can_fd = app->layout == D6_CAN_LAYOUT_FD ? 1u : 0u;
      prepare_store(app, r, &before, node_before);
      r->ack.detail = app->cfg_crc;
      break;
    case D6_CAN_OP_SET_NODE_ID:
      /* Stored; the running id stays until the next boot. */
      app->stored_node_id = c.node_id;
      prepare_store(app, r, &before, node_before);
      break;
    default:
      r->ack.result = D6_CAN_NACK_OPCODE;
      break;
  }
  if (r->ack.result != D6_CAN_ACK_OK) ++app->bad_commands;
}

void d6_app_store_failed(d6_app_t *app, d6_app_reply_t *reply) {
  app->cfg = app->cfg_before_store;
  app->stored_node_id = app->node_before_store;
  apply_cfg(app);
  reply->ack.result = D6_CAN_NACK_STORAGE;
  reply->effects &= (uint8_t)~D6_APP_FX_STORE;
  ++app->bad_commands;
}

/* ---- heartbeat ----------------------------------------------------------- */

uint16_t d6_app_faults(const d6_app_t *app) {
  uint16_t f = app->latched;
  if (!app->sample.valid && app->samples > 0u) f |= D6_CAN_FAULT_ENCODER;
  for (int i = 0; i < D6_ERCK_ENCODERS; ++i) {
    if (app->sample.flags[i] & (D6_ERCK_F_FIELD_STRONG | D6_ERCK_F_FIELD_WEAK))
      f |= D6_CAN_FAULT_MAGNET;
  }
  if (app->sample.valid && !app->have_state && app->samples > 0u) f |= D6_CAN_FAULT_KINEMATICS;
  if (app->cfg_status != D6CFG_OK && app->cfg_status != D6CFG_ERR_EMPTY)
    f |= D6_CAN_FAULT_CONFIG_DEFAULT;
  if (!app->cfg.zeroed) f |= D6_CAN_FAULT_NOT_ZEROED;
  if (app->watchdog_reset) f |= D6_CAN_FAULT_WATCHDOG;
  return f;
}

size_t d6_app_status_info(d6_app_t *app, int64_t now_ns, d6_can_frame_t out[2]) {
  d6_can_status_t st;
  st.faults = d6_app_faults(app);
  st.streaming = app->streaming;
  st.content = app->content;
  st.layout = app->layout;
  st.rate_hz = app->rate_hz;
  const int64_t up_s = (now_ns - app->boot_ns) / 1000000000;
  st.uptime_s = up_s < 0 ? 0u : (up_s > 0xFFFFFF ? 0xFFFFFFu : (uint32_t)up_s);
  (void)d6_can_pack_status(app->cfg.node_id, &st, &out[0]);
  d6_can_info_t in;
  in.fw_major = D6_APP_FW_MAJOR;
  in.fw_minor = D6_APP_FW_MINOR;
  in.fw_patch = D6_APP_FW_PATCH;
  in.protocol = D6_CAN_PROTOCOL_VERSION;
  in.config_crc = app->cfg_crc;
  (void)d6_can_pack_info(app->cfg.node_id, &in, &out[1]);
  app->latched = 0;
  return 2;
}

size_t d6_app_heartbeat(d6_app_t *app, int64_t now_ns, d6_can_frame_t out[2]) {
  if (now_ns < app->next_heartbeat_ns) return 0;
  app->next_heartbeat_ns += D6_APP_HEARTBEAT_NS;
  if (app->next_heartbeat_ns <= now_ns) app->next_heartbeat_ns = now_ns + D6_APP_HEARTBEAT_NS;
  return d6_app_status_info(app, now_ns, out);
}

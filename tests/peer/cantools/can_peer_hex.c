/// Peer-check helper: frames ⇄ text for the cantools check (check_dbc.py).
///   can_peer_hex gen SEED N   N random valid messages of every type, packed
///                             by the codec: one line per frame
///   can_peer_hex decode       reads frames (`ID LEN FD HEX`) on stdin and
///                             unpacks each with the codec
/// Output line: `ID LEN FD HEX | NODE | Name=value ...` with the DBC signal
/// names and physical values (d6_can_phys.h); `ID ... | ERR text` when the
/// codec refuses a frame.
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "can/d6_can.h"
#include "can/d6_can_phys.h"

static uint64_t rng = 1;
static uint32_t rnd(void) {
  rng ^= rng >> 12;
  rng ^= rng << 25;
  rng ^= rng >> 27;
  return (uint32_t)((rng * 2685821657736338717ULL) >> 32);
}
static int16_t rnd16(void) {
  const uint32_t u = rnd() & 0xFFFFU;
  return u >= 32768U ? (int16_t)((int32_t)u - 65536) : (int16_t)u;
}

static void print_frame(const d6_can_frame_t *f) {
  printf("%03X %u %d ", (unsigned)f->id, (unsigned)f->len, f->fd ? 1 : 0);
  for (unsigned i = 0; i < f->len && i < 64U; ++i) printf("%02X", f->data[i]);
  if (f->len == 0) printf("-");
}

static void kv(const char *name, double v) {
  printf(" %s=%.17g", name, v);
}
static void kvu(const char *name, unsigned long v) {
  printf(" %s=%lu", name, v);
}

static void status_bits(uint8_t s) {
  kvu("Saturated", s & 1U);
  kvu("EncFault", (s >> 1) & 1U);
  kvu("KinFault", (s >> 2) & 1U);
  kvu("Tared", (s >> 3) & 1U);
  kvu("NotZeroed", (s >> 4) & 1U);
  kvu("StatusReserved", (s >> 5) & 7U);
}

static void print_raw(int first, const uint16_t *count, uint8_t err, int n) {
  char name[32];
  for (int i = 0; i < n; ++i) {
    snprintf(name, sizeof name, "Enc%dCount", first + i);
    kvu(name, count[i]);
    snprintf(name, sizeof name, "Enc%dErr", first + i);
    kvu(name, (err >> i) & 1U);
    snprintf(name, sizeof name, "Enc%dReserved", first + i);
    kvu(name, 0);
  }
}

static void print_msg(const d6_can_msg_t *m) {
  static const char *const vec_names[4][3] = {
      {"Fx", "Fy", "Fz"}, {"Mx", "My", "Mz"}, {"X", "Y", "Z"}, {"Roll", "Pitch", "Yaw"}};
  printf(" | %u |", (unsigned)m->node);
  switch (m->type) {
    case D6_CAN_MSG_COMMAND:
      kvu("Opcode", m->u.command.opcode);
      kvu("Token", m->u.command.token);
      if (m->u.command.opcode == D6_CAN_OP_SET_STREAM) {
        kvu("RateHz", m->u.command.rate_hz);
        kvu("Content", m->u.command.content);
        kvu("Layout", m->u.command.layout);
      } else if (m->u.command.opcode == D6_CAN_OP_SET_NODE_ID) {
        kvu("NewNodeId", m->u.command.node_id);
      }
      break;
    case D6_CAN_MSG_ACK:
      kvu("AckOpcode", m->u.ack.opcode);
      kvu("AckToken", m->u.ack.token);
      kvu("Result", m->u.ack.result);
      kvu("AckReserved", 0);
      kvu("Detail", m->u.ack.detail);
      break;
    case D6_CAN_MSG_FORCE:
    case D6_CAN_MSG_MOMENT:
    case D6_CAN_MSG_POSITION:
    case D6_CAN_MSG_ORIENTATION: {
      const int q = (int)m->type - (int)D6_CAN_MSG_FORCE;
      for (int i = 0; i < 3; ++i) kv(vec_names[q][i], d6_can_phys_vec3(m->type, i, m->u.vec3.v[i]));
      kvu("Seq", m->u.vec3.seq);
      status_bits(m->u.vec3.status);
      break;
    }
    case D6_CAN_MSG_RAW_A:
    case D6_CAN_MSG_RAW_B:
      print_raw(m->type == D6_CAN_MSG_RAW_A ? 1 : 4, m->u.raw3.count, m->u.raw3.err_mask, 3);
      kvu("Seq", m->u.raw3.seq);
      status_bits(m->u.raw3.status);
      break;
    case D6_CAN_MSG_FD_SAMPLE: {
      d6_can_phys_t p;
      d6_can_phys_from_fd_sample(&m->u.fd_sample, &p);
      for (int i = 0; i < 6; ++i) kv(vec_names[i / 3][i % 3], p.wrench[i]);
      for (int i = 0; i < 6; ++i) kv(vec_names[2 + i / 3][i % 3], p.pose[i]);
      kvu("Seq", m->u.fd_sample.seq);
      status_bits(m->u.fd_sample.status);
      kvu("Content", m->u.fd_sample.content);
      kvu("SatMask", m->u.fd_sample.sat_mask);
      break;
    }
    case D6_CAN_MSG_FD_RAW:
      print_raw(1, m->u.fd_raw.count, m->u.fd_raw.err_mask, 6);
      kvu("Seq", m->u.fd_raw.seq);
      status_bits(m->u.fd_raw.status);
      kvu("FdRawReserved", 0);
      break;
    case D6_CAN_MSG_STATUS: {
      static const char *const fault_names[10] = {
          "FaultEncoder",       "FaultMagnet",    "FaultKinematics", "FaultSaturated",
          "FaultConfigDefault", "FaultNotZeroed", "FaultTxOverrun",  "FaultDeadline",
          "FaultWatchdog",      "FaultBusError"};
      for (int i = 0; i < 10; ++i) kvu(fault_names[i], (m->u.status.faults >> i) & 1U);
      kvu("FaultReserved", 0);
      kvu("Streaming", m->u.status.streaming);
      kvu("Content", m->u.status.content);
      kvu("LayoutFd", m->u.status.layout == D6_CAN_LAYOUT_FD);
      kvu("ModeReserved", 0);
      kvu("RateHz", m->u.status.rate_hz);
      kvu("UptimeS", m->u.status.uptime_s);
      break;
    }
    case D6_CAN_MSG_INFO:
      kvu("FwMajor", m->u.info.fw_major);
      kvu("FwMinor", m->u.info.fw_minor);
      kvu("FwPatch", m->u.info.fw_patch);
      kvu("ProtocolVersion", m->u.info.protocol);
      kvu("ConfigCrc", m->u.info.config_crc);
      break;
  }
}

static void random_msg(d6_can_msg_type_t t, d6_can_msg_t *m) {
  memset(m, 0, sizeof *m);
  m->type = t;
  m->node = (uint8_t)(rnd() % 16U);
  switch (t) {
    case D6_CAN_MSG_COMMAND:
      m->u.command.opcode = (uint8_t)(1U + rnd() % (unsigned)D6_CAN_OP_SAVE);
      m->u.command.token = (uint8_t)rnd();
      if (m->u.command.opcode == D6_CAN_OP_SET_STREAM) {
        m->u.command.rate_hz = (uint16_t)(D6_CAN_RATE_MIN_HZ + rnd() % D6_CAN_RATE_MAX_HZ);
        m->u.command.content = (uint8_t)(1U + rnd() % 7U);
        m->u.command.layout = (d6_can_layout_t)(rnd() % 2U);
      } else if (m->u.command.opcode == D6_CAN_OP_SET_NODE_ID) {
        m->u.command.node_id = (uint8_t)(rnd() % 16U);
      }
      break;
    case D6_CAN_MSG_ACK:
      m->u.ack = (d6_can_ack_t){(uint8_t)rnd(), (uint8_t)rnd(), (uint8_t)(rnd() % 8U), rnd()};
      break;
    case D6_CAN_MSG_FORCE:
    case D6_CAN_MSG_MOMENT:
    case D6_CAN_MSG_POSITION:
    case D6_CAN_MSG_ORIENTATION:
      for (int i = 0; i < 3; ++i) m->u.vec3.v[i] = rnd16();
      m->u.vec3.seq = (uint8_t)rnd();
      m->u.vec3.status = (uint8_t)(rnd() & 0x1FU);
      break;
    case D6_CAN_MSG_RAW_A:
    case D6_CAN_MSG_RAW_B:
      for (int i = 0; i < 3; ++i) m->u.raw3.count[i] = (uint16_t)(rnd() % 16384U);
      m->u.raw3.err_mask = (uint8_t)(rnd() & 7U);
      m->u.raw3.seq = (uint8_t)rnd();
      m->u.raw3.status = (uint8_t)(rnd() & 0x1FU);
      break;
    case D6_CAN_MSG_FD_SAMPLE: {
      d6_can_fd_sample_t *s = &m->u.fd_sample;
      s->content = (uint8_t)(1U + rnd() % 3U);
      for (int i = 0; i < 6; ++i) {
        s->wrench[i] = (s->content & 1U) ? rnd16() : 0;
        s->pose[i] = (s->content & 2U) ? rnd16() : 0;
      }
      s->seq = rnd();
      s->status = (uint8_t)(rnd() & 0x1FU);
      s->sat_mask = (uint16_t)(rnd() & (((s->content & 1U) ? 0x3FU : 0U) |
                                        ((s->content & 2U) ? 0xFC0U : 0U)));
      break;
    }
    case D6_CAN_MSG_FD_RAW:
      for (int i = 0; i < 6; ++i) m->u.fd_raw.count[i] = (uint16_t)(rnd() % 16384U);
      m->u.fd_raw.err_mask = (uint8_t)(rnd() & 0x3FU);
      m->u.fd_raw.seq = rnd();
      m->u.fd_raw.status = (uint8_t)(rnd() & 0x1FU);
      break;
    case D6_CAN_MSG_STATUS:
      m->u.status.faults = (uint16_t)(rnd() & 0x3FFU);
      m->u.status.streaming = (rnd() & 1U) != 0U;
      m->u.status.content = (uint8_t)(rnd() % 8U);
      m->u.status.layout = (d6_can_layout_t)(rnd() % 2U);
      m->u.status.rate_hz = (uint16_t)rnd();
      m->u.status.uptime_s = rnd() & 0xFFFFFFU;
      break;
    case D6_CAN_MSG_INFO:
      m->u.info =
          (d6_can_info_t){(uint8_t)rnd(), (uint8_t)rnd(), (uint8_t)rnd(), (uint8_t)rnd(), rnd()};
      break;
  }
}

static int gen(unsigned long seed, int n) {
  static const d6_can_msg_type_t types[] = {
      D6_CAN_MSG_COMMAND,   D6_CAN_MSG_ACK,         D6_CAN_MSG_FORCE,  D6_CAN_MSG_MOMENT,
      D6_CAN_MSG_POSITION,  D6_CAN_MSG_ORIENTATION, D6_CAN_MSG_RAW_A,  D6_CAN_MSG_RAW_B,
      D6_CAN_MSG_FD_SAMPLE, D6_CAN_MSG_FD_RAW,      D6_CAN_MSG_STATUS, D6_CAN_MSG_INFO};
  rng = seed ? seed : 1U;
  for (int r = 0; r < n; ++r) {
    for (size_t k = 0; k < sizeof types / sizeof types[0]; ++k) {
      d6_can_msg_t m;
      d6_can_frame_t f;
      random_msg(types[k], &m);
      if (d6_can_pack(&m, &f) != D6_CAN_OK) {
        fprintf(stderr, "can_peer_hex: pack failed for type 0x%02X\n", (unsigned)types[k]);
        return 1;
      }
      print_frame(&f);
      print_msg(&m);
      printf("\n");
    }
  }
  return 0;
}

static int hexval(int c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

static int decode(void) {
  char line[512];
  while (fgets(line, sizeof line, stdin) != NULL) {
    unsigned id, len;
    int fd;
    char hex[260];
    if (sscanf(line, "%x %u %d %259s", &id, &len, &fd, hex) != 4 || len > 64U) {
      fprintf(stderr, "can_peer_hex: bad input line: %s", line);
      return 1;
    }
    d6_can_frame_t f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.len = (uint8_t)len;
    f.fd = fd != 0;
    f.brs = f.fd;
    if (strcmp(hex, "-") != 0) {
      const size_t n = strlen(hex);
      if (n != 2U * len) {
        fprintf(stderr, "can_peer_hex: %zu hex digits for %u bytes\n", n, len);
        return 1;
      }
      for (unsigned i = 0; i < len; ++i) {
        const int hi = hexval(hex[2 * i]), lo = hexval(hex[2 * i + 1]);
        if (hi < 0 || lo < 0) {
          fprintf(stderr, "can_peer_hex: bad hex %s\n", hex);
          return 1;
        }
        f.data[i] = (uint8_t)(hi * 16 + lo);
      }
    }
    d6_can_msg_t m;
    const d6_can_err_t e = d6_can_unpack(&f, &m);
    print_frame(&f);
    if (e != D6_CAN_OK) {
      printf(" | ERR %s\n", d6_can_err_str(e));
    } else {
      print_msg(&m);
      printf("\n");
    }
  }
  return 0;
}

int main(int argc, char **argv) {
  if (argc == 4 && strcmp(argv[1], "gen") == 0)
    return gen(strtoul(argv[2], NULL, 0), atoi(argv[3]));
  if (argc == 2 && strcmp(argv[1], "decode") == 0) return decode();
  fprintf(stderr, "usage: can_peer_hex gen SEED N | can_peer_hex decode\n");
  return 2;
}

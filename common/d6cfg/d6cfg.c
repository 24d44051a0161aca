#include "d6cfg/d6cfg.h"

/* Byte image (little-endian):
 *   0  u32 magic        4  u16 version     6  u16 image bytes
 *   8  u16 zero[6]     20  i8 sign[6]     26  u8 variant   27 u8 stream_mask
 *  28  u16 rate_hz     30  u8 node_id     31  u8 can_fd
 *  32  u8 zeroed      33  u8[3] reserved (0)   36  u32 crc32 of bytes 0..35 */
#define OFF_MAGIC 0u
#define OFF_VERSION 4u
#define OFF_SIZE 6u
#define OFF_ZERO 8u
#define OFF_SIGN 20u
#define OFF_VARIANT 26u
#define OFF_STREAM 27u
#define OFF_RATE 28u
#define OFF_NODE 30u
#define OFF_FD 31u
#define OFF_ZEROED 32u
#define OFF_RESERVED 33u
#define OFF_CRC 36u

/* Nibble table: 64 bytes of flash instead of 1 KB, ~2x slower than a byte
 * table; the record is 36 bytes, read once at boot. */
static const uint32_t crc_nibble[16] = {0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu,
                                        0x76DC4190u, 0x6B6B51F4u, 0x4DB26158u, 0x5005713Cu,
                                        0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu,
                                        0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu};

uint32_t d6cfg_crc32(uint32_t crc, const uint8_t *data, size_t n) {
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    crc = (crc >> 4) ^ crc_nibble[crc & 0xFu];
    crc = (crc >> 4) ^ crc_nibble[crc & 0xFu];
  }
  return ~crc;
}

static void put16(uint8_t *p, uint16_t v) {
  p[0] = (uint8_t)v;
  p[1] = (uint8_t)(v >> 8);
}
static void put32(uint8_t *p, uint32_t v) {
  put16(p, (uint16_t)v);
  put16(p + 2, (uint16_t)(v >> 16));
}
static uint16_t get16(const uint8_t *p) {
  return (uint16_t)(p[0] | ((unsigned)p[1] << 8));
}
static uint32_t get32(const uint8_t *p) {
  return get16(p) | ((uint32_t)get16(p + 2) << 16);
}

void d6cfg_default(d6cfg_t *cfg) {
  static const int8_t sign[D6CFG_JOINTS] = {1, 1, 1, -1, -1, -1};
  for (int i = 0; i < D6CFG_JOINTS; ++i) {
    cfg->zero_counts[i] = 0;
    cfg->joint_sign[i] = sign[i];
  }
  cfg->variant = 0;
  cfg->stream_mask = D6CFG_STREAM_WRENCH | D6CFG_STREAM_POSE;
  cfg->rate_hz = 1000;
  cfg->node_id = 0;
  cfg->can_fd = 0;
  cfg->zeroed = 0;
}

d6cfg_status_t d6cfg_validate(const d6cfg_t *cfg) {
  if (cfg == NULL) return D6CFG_ERR_ARG;
  for (int i = 0; i < D6CFG_JOINTS; ++i) {
    if (cfg->zero_counts[i] > 16383u) return D6CFG_ERR_VALUE;
    if (cfg->joint_sign[i] != 1 && cfg->joint_sign[i] != -1) return D6CFG_ERR_VALUE;
  }
  if (cfg->variant > 1u) return D6CFG_ERR_VALUE;
  /* A stream carries something: an empty content is not a setting. */
  if (cfg->stream_mask == 0u ||
      (cfg->stream_mask & ~(unsigned)(D6CFG_STREAM_WRENCH | D6CFG_STREAM_POSE | D6CFG_STREAM_RAW)) != 0u)
    return D6CFG_ERR_VALUE;
  if (cfg->rate_hz < D6CFG_RATE_MIN_HZ || cfg->rate_hz > D6CFG_RATE_MAX_HZ) return D6CFG_ERR_VALUE;
  if (cfg->node_id > 15u) return D6CFG_ERR_VALUE;
  if (cfg->can_fd > 1u) return D6CFG_ERR_VALUE;
  if (cfg->zeroed > 1u) return D6CFG_ERR_VALUE;
  return D6CFG_OK;
}

d6cfg_status_t d6cfg_encode(const d6cfg_t *cfg, uint8_t *image, size_t image_bytes) {
  if (cfg == NULL || image == NULL || image_bytes < D6CFG_IMAGE_BYTES) return D6CFG_ERR_ARG;
  const d6cfg_status_t st = d6cfg_validate(cfg);
  if (st != D6CFG_OK) return st;
  put32(image + OFF_MAGIC, D6CFG_MAGIC);
  put16(image + OFF_VERSION, D6CFG_VERSION);
  put16(image + OFF_SIZE, D6CFG_IMAGE_BYTES);
  for (int i = 0; i < D6CFG_JOINTS; ++i) {
    put16(image + OFF_ZERO + 2u * (unsigned)i, cfg->zero_counts[i]);
    image[OFF_SIGN + (unsigned)i] = (uint8_t)cfg->joint_sign[i];
  }
  image[OFF_VARIANT] = cfg->variant;
  image[OFF_STREAM] = cfg->stream_mask;
  put16(image + OFF_RATE, cfg->rate_hz);
  image[OFF_NODE] = cfg->node_id;
  image[OFF_FD] = cfg->can_fd;
  image[OFF_ZEROED] = cfg->zeroed;
  for (unsigned i = OFF_RESERVED; i < OFF_CRC; ++i) image[i] = 0;
  put32(image + OFF_CRC, d6cfg_crc32(0, image, OFF_CRC));
  return D6CFG_OK;
}

uint32_t d6cfg_record_crc(const d6cfg_t *cfg) {
  uint8_t image[D6CFG_IMAGE_BYTES];
  if (d6cfg_encode(cfg, image, sizeof image) != D6CFG_OK) return 0;
  return get32(image + OFF_CRC);
}

static d6cfg_status_t parse(const uint8_t *image, size_t image_bytes, d6cfg_t *cfg) {
  if (image_bytes < D6CFG_IMAGE_BYTES) return D6CFG_ERR_ARG;
  size_t ff = 0;
  for (size_t i = 0; i < D6CFG_IMAGE_BYTES; ++i) ff += (image[i] == 0xFFu);
  if (ff == D6CFG_IMAGE_BYTES) return D6CFG_ERR_EMPTY;
  if (get32(image + OFF_MAGIC) != D6CFG_MAGIC) return D6CFG_ERR_MAGIC;
  /* Version before CRC: a record of another layout has its CRC elsewhere. */
  if (get16(image + OFF_VERSION) != D6CFG_VERSION || get16(image + OFF_SIZE) != D6CFG_IMAGE_BYTES)
    return D6CFG_ERR_VERSION;
  if (get32(image + OFF_CRC) != d6cfg_crc32(0, image, OFF_CRC)) return D6CFG_ERR_CRC;
  for (int i = 0; i < D6CFG_JOINTS; ++i) {
    cfg->zero_counts[i] = get16(image + OFF_ZERO + 2u * (unsigned)i);
    cfg->joint_sign[i] = (int8_t)image[OFF_SIGN + (unsigned)i];
  }
  cfg->variant = image[OFF_VARIANT];
  cfg->stream_mask = image[OFF_STREAM];
  cfg->rate_hz = get16(image + OFF_RATE);
  cfg->node_id = image[OFF_NODE];
  cfg->can_fd = image[OFF_FD];
  cfg->zeroed = image[OFF_ZEROED];
  for (unsigned i = OFF_RESERVED; i < OFF_CRC; ++i)
    if (image[i] != 0u) return D6CFG_ERR_VALUE;
  return d6cfg_validate(cfg);
}

d6cfg_status_t d6cfg_decode(const uint8_t *image, size_t image_bytes, d6cfg_t *cfg) {
  if (cfg == NULL) return D6CFG_ERR_ARG;
  if (image == NULL) {
    d6cfg_default(cfg);
    return D6CFG_ERR_ARG;
  }
  const d6cfg_status_t st = parse(image, image_bytes, cfg);
  if (st != D6CFG_OK) d6cfg_default(cfg);
  return st;
}

const char *d6cfg_status_str(d6cfg_status_t s) {
  switch (s) {
    case D6CFG_OK:
      return "ok";
    case D6CFG_ERR_EMPTY:
      return "empty (erased)";
    case D6CFG_ERR_MAGIC:
      return "bad magic";
    case D6CFG_ERR_VERSION:
      return "version mismatch";
    case D6CFG_ERR_CRC:
      return "CRC mismatch";
    case D6CFG_ERR_VALUE:
      return "value out of range";
    case D6CFG_ERR_ARG:
      return "bad argument";
  }
  return "unknown";
}

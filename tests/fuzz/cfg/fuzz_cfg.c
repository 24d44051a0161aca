/// @file fuzz_cfg.c
/// Fuzz target: the configuration record loader (common/d6cfg). The input is
/// a flash image of any length. A record that loads re-encodes to the same 40
/// bytes, validates, and its identity is the image's CRC field; a record that
/// does not load leaves exactly the defaults (never a half-read record).
#include "d6cfg/d6cfg.h"
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  d6cfg_t cfg, def;
  memset(&cfg, 0x5A, sizeof cfg);
  d6cfg_default(&def);
  const d6cfg_status_t st = d6cfg_decode(data, size, &cfg);
  D6_FUZZ_CHECK(d6cfg_status_str(st) != NULL);
  if (st != D6CFG_OK) {
    D6_FUZZ_CHECK(cfg.variant == def.variant && cfg.stream_mask == def.stream_mask &&
                  cfg.rate_hz == def.rate_hz && cfg.node_id == def.node_id &&
                  cfg.can_fd == def.can_fd && cfg.zeroed == def.zeroed &&
                  memcmp(cfg.zero_counts, def.zero_counts, sizeof cfg.zero_counts) == 0 &&
                  memcmp(cfg.joint_sign, def.joint_sign, sizeof cfg.joint_sign) == 0);
    return 0;
  }
  D6_FUZZ_CHECK(size >= D6CFG_IMAGE_BYTES);
  D6_FUZZ_CHECK(d6cfg_validate(&cfg) == D6CFG_OK);
  uint8_t img[D6CFG_IMAGE_BYTES];
  D6_FUZZ_CHECK(d6cfg_encode(&cfg, img, sizeof img) == D6CFG_OK);
  D6_FUZZ_CHECK(memcmp(img, data, sizeof img) == 0);
  const uint32_t crc_field = (uint32_t)data[36] | ((uint32_t)data[37] << 8) |
                             ((uint32_t)data[38] << 16) | ((uint32_t)data[39] << 24);
  D6_FUZZ_CHECK(d6cfg_record_crc(&cfg) == crc_field);
  D6_FUZZ_CHECK(d6cfg_crc32(0, data, D6CFG_IMAGE_BYTES) == 0x2144DF1Cu);
  return 0;
}

void d6_fuzz_seeds(d6_fuzz_seeds_t *sd) {
  d6cfg_t c;
  uint8_t img[D6CFG_IMAGE_BYTES];
  d6cfg_default(&c);
  if (d6cfg_encode(&c, img, sizeof img) == D6CFG_OK) d6_fuzz_emit(sd, img, sizeof img);
  for (int i = 0; i < D6CFG_JOINTS; ++i) c.zero_counts[i] = (uint16_t)(8000 + 50 * i);
  c.variant = 1;
  c.rate_hz = 5000;
  c.node_id = 15;
  c.can_fd = 1;
  c.zeroed = 1;
  c.stream_mask = D6CFG_STREAM_WRENCH | D6CFG_STREAM_POSE | D6CFG_STREAM_RAW;
  if (d6cfg_encode(&c, img, sizeof img) == D6CFG_OK) d6_fuzz_emit(sd, img, sizeof img);
  memset(img, 0xFF, sizeof img); /* erased flash */
  d6_fuzz_emit(sd, img, sizeof img);
  d6_fuzz_emit(sd, img, 12); /* truncated */
}

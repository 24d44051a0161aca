#include "fdcan_timing.h"

#include <stddef.h>

bool g4_fdcan_timing(uint32_t clk_hz, uint32_t bps, uint16_t sample_permille, bool data_phase,
                     g4_bit_timing_t *out) {
  if (bps == 0u || clk_hz < bps || sample_permille < 500u || sample_permille > 950u) return false;
  const uint32_t brp_max = data_phase ? 32u : 512u;
  const uint32_t seg1_max = data_phase ? 32u : 256u;
  const uint32_t seg2_max = data_phase ? 16u : 128u;
  bool found = false;
  uint32_t best_err = UINT32_MAX;
  for (uint32_t brp = 1; brp <= brp_max; ++brp) {
    if (clk_hz % (brp * bps) != 0u) continue;
    const uint32_t tq = clk_hz / (brp * bps);
    if (tq < 4u || tq > 1u + seg1_max + seg2_max) continue;
    /* Sample point after 1 + tseg1 quanta, as near the wish as the limits allow. */
    uint32_t seg1 = (tq * sample_permille + 500u) / 1000u - 1u;
    if (seg1 > seg1_max) seg1 = seg1_max;
    if (seg1 > tq - 2u) seg1 = tq - 2u;
    uint32_t seg2 = tq - 1u - seg1;
    if (seg2 > seg2_max) {
      seg2 = seg2_max;
      seg1 = tq - 1u - seg2;
    }
    if (seg1 < 1u || seg1 > seg1_max) continue;
    const uint32_t sp = 1000u * (1u + seg1) / tq;
    const uint32_t err = sp > sample_permille ? sp - sample_permille : sample_permille - sp;
    /* Smallest sample-point error; among equals the smallest prescaler. */
    if (err < best_err) {
      best_err = err;
      out->brp = (uint16_t)brp;
      out->tseg1 = (uint16_t)seg1;
      out->tseg2 = (uint16_t)seg2;
      out->sjw = (uint16_t)seg2;
      found = true;
    }
  }
  return found;
}

uint32_t g4_fdcan_nbtp(const g4_bit_timing_t *t) {
  return ((uint32_t)(t->sjw - 1u) << 25) | ((uint32_t)(t->brp - 1u) << 16) |
         ((uint32_t)(t->tseg1 - 1u) << 8) | (uint32_t)(t->tseg2 - 1u);
}

uint32_t g4_fdcan_dbtp(const g4_bit_timing_t *t) {
  return ((uint32_t)(t->brp - 1u) << 16) | ((uint32_t)(t->tseg1 - 1u) << 8) |
         ((uint32_t)(t->tseg2 - 1u) << 4) | (uint32_t)(t->sjw - 1u);
}

bool g4_fdcan_tdc(const g4_bit_timing_t *data, uint32_t data_bps, bool *enable, uint32_t *tdcr) {
  if (data == NULL || enable == NULL || tdcr == NULL) return false;
  if (data_bps < G4_FDCAN_TDC_MIN_BPS) {
    *enable = false;
    *tdcr = 0u;
    return true;
  }
  const uint32_t tdco = (uint32_t)data->brp * (1u + (uint32_t)data->tseg1);
  if (tdco > G4_FDCAN_TDCO_MAX) return false;
  *enable = true;
  *tdcr = tdco << 8; /* TDCO[14:8]; TDCF[6:0] = 0 (no filter window) */
  return true;
}

static const uint8_t dlc_len[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};

uint8_t g4_fdcan_dlc_to_len(uint8_t dlc) {
  return dlc_len[dlc & 0xFu];
}

uint8_t g4_fdcan_len_to_dlc(uint8_t len) {
  for (uint8_t d = 0; d < 16u; ++d)
    if (dlc_len[d] == len) return d;
  return 0xFFu;
}

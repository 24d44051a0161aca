#ifndef D6_FDCAN_TIMING_H
#define D6_FDCAN_TIMING_H
/// @file fdcan_timing.h
/// Bit timing of the FDCAN (Bosch M_CAN) controller: prescaler and segments
/// for a kernel clock and a bit rate, and their register encodings (NBTP,
/// DBTP). Portable C99, unit-tested on the host.

#include <stdbool.h>
#include <stdint.h>

/// One bit timing: a bit is (1 + tseg1 + tseg2) time quanta of brp clocks.
typedef struct {
  uint16_t brp;    ///< prescaler, clocks per quantum
  uint16_t tseg1;  ///< propagation + phase 1, quanta
  uint16_t tseg2;  ///< phase 2, quanta
  uint16_t sjw;    ///< resynchronisation jump width, quanta
} g4_bit_timing_t;

/// Nominal (arbitration) phase limits: BRP 1..512, TSEG1 1..256, TSEG2 1..128.
/// Data phase limits: BRP 1..32, TSEG1 1..32, TSEG2 1..16.
/// Among the prescalers that divide the clock into an integer number of
/// quanta per bit within the limits, picks the one whose sample point comes
/// nearest sample_permille (e.g. 800), the smallest prescaler (most quanta)
/// among equals; SJW = tseg2.
/// false when no exact division exists.
bool g4_fdcan_timing(uint32_t clk_hz, uint32_t bps, uint16_t sample_permille, bool data_phase,
                     g4_bit_timing_t *out);
/// NBTP register value (fields hold value − 1): NSJW[31:25] NBRP[24:16] NTSEG1[15:8] NTSEG2[6:0].
uint32_t g4_fdcan_nbtp(const g4_bit_timing_t *t);
/// DBTP register value: DBRP[20:16] DTSEG1[12:8] DTSEG2[7:4] DSJW[3:0] (TDC off).
uint32_t g4_fdcan_dbtp(const g4_bit_timing_t *t);
/// Transmitter delay compensation (TDC) of the data phase. It is needed
/// when the data bit is short against the transceiver loop delay: above
/// G4_FDCAN_TDC_MIN_BPS (at 1 Mbit/s and below the bit is long enough without
/// it). Its offset TDCO is the data sample point in kernel clocks,
/// brp·(1 + tseg1), and must fit the 7-bit TDCR.TDCO field (0..127).
/// Writes *enable and *tdcr (the TDCR value, TDCF = 0; 0 when off).
/// false (outputs untouched) when TDC is needed but TDCO does not fit.
#define G4_FDCAN_TDC_MIN_BPS 1000001u
#define G4_FDCAN_TDCO_MAX 127u
bool g4_fdcan_tdc(const g4_bit_timing_t *data, uint32_t data_bps, bool *enable, uint32_t *tdcr);
/// Data length code ↔ bytes (classic 0..8; FD 9..15 = 12,16,20,24,32,48,64).
uint8_t g4_fdcan_dlc_to_len(uint8_t dlc);
/// DLC for an exact length; 0xFF if len is not a DLC length.
uint8_t g4_fdcan_len_to_dlc(uint8_t len);

#endif /* D6_FDCAN_TIMING_H */

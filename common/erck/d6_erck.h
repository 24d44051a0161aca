#ifndef D6_ERCK_H
#define D6_ERCK_H
/// @file d6_erck.h
/// ERCK-05 14-bit SPI magnetic encoder: frame decoding, fault classification
/// and per-encoder fault counters for the six Delta6 joints. Portable C99: no
/// heap, no globals, no I/O; shared by the firmware and the host tests.
///
/// The frame (delta6-model.md, public firmware lib/ercks): the master clocks
/// out the two command bytes 0xAA 0xFF (MSB first on the wire), then reads four
/// bytes MSB first: the 16-bit data word (high byte first) and its bitwise
/// inverse. In the data word:
///   bits 1..0  status: 01 = valid angle, 10 = diagnostic, 00 / 11 = invalid
///   bits 15..2 the 14-bit angle (0..16383 counts per turn) when valid
///   bit 4      (diagnostic word) magnetic field too strong
///   bit 5      (diagnostic word) magnetic field too weak
/// A line that reads all zeros or all ones (all four bytes) is a disconnected
/// encoder (no pull, or the data line stuck).

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Number of encoders on a Delta6 (one per joint).
#define D6_ERCK_ENCODERS 6
/// Counts per mechanical turn (14 bits).
#define D6_ERCK_COUNTS_PER_TURN 16384
/// Maximum raw angle, 16383.
#define D6_ERCK_COUNT_MAX 16383u
/// Command bytes clocked out before the reply (as seen on the wire, MSB first).
#define D6_ERCK_CMD0 0xAAu
#define D6_ERCK_CMD1 0xFFu
/// Reply bytes: data word high, low, inverted word high, low.
#define D6_ERCK_FRAME_BYTES 4
/// Bytes of one full SPI transaction (2 command + 4 reply).
#define D6_ERCK_XFER_BYTES 6

/// Status field values (bits 1..0 of the data word).
#define D6_ERCK_STATUS_MASK 0x0003u
#define D6_ERCK_STATUS_VALID 0x0001u
#define D6_ERCK_STATUS_DIAG 0x0002u
/// Diagnostic bits in a diagnostic word.
#define D6_ERCK_DIAG_FIELD_STRONG (1u << 4)
#define D6_ERCK_DIAG_FIELD_WEAK (1u << 5)

/// Fault flags of one frame (a bit mask; 0 = valid angle).
enum {
  D6_ERCK_F_DISCONNECTED = 1u << 0,  ///< all-zeros or all-ones reply
  D6_ERCK_F_MISMATCH = 1u << 1,      ///< inverted word is not the complement of the data word
  D6_ERCK_F_DIAG = 1u << 2,          ///< diagnostic word (status 10)
  D6_ERCK_F_FIELD_STRONG = 1u << 3,  ///< diagnostic: magnetic field too strong
  D6_ERCK_F_FIELD_WEAK = 1u << 4,    ///< diagnostic: magnetic field too weak
  D6_ERCK_F_BAD_STATUS = 1u << 5,    ///< status bits 00 or 11
  D6_ERCK_F_BUS = 1u << 6            ///< the SPI transfer itself failed (set by the driver)
};

/// Decodes one four-byte reply. Returns the fault flags (0 when the frame
/// holds a valid angle); *angle_counts (0..16383) is written only when valid.
/// Checks in order: disconnected, mismatch, status; a mismatched frame reports
/// nothing else, because its status bits are not trustworthy.
uint8_t d6_erck_decode(const uint8_t frame[D6_ERCK_FRAME_BYTES], uint16_t *angle_counts);

/// Builds the reply an encoder sends for a valid angle (counts & 0x3FFF).
void d6_erck_encode_angle(uint16_t counts, uint8_t frame[D6_ERCK_FRAME_BYTES]);
/// Builds a diagnostic reply: status 10 with the given diagnostic bits
/// (D6_ERCK_DIAG_FIELD_STRONG / _WEAK, other bits of diag_bits are kept as given
/// except the status bits).
void d6_erck_encode_diag(uint16_t diag_bits, uint8_t frame[D6_ERCK_FRAME_BYTES]);

/// Signed shortest difference angle − zero in counts, wrapped to
/// [−8192, 8191] (a joint's travel is far below half a turn, so a zero offset
/// near the wrap point still gives the right sign). Inputs 0..16383.
int16_t d6_erck_delta_counts(uint16_t angle_counts, uint16_t zero_counts);

/// Fault counters of one encoder. Counters saturate at UINT32_MAX.
typedef struct {
  uint32_t frames;        ///< frames decoded
  uint32_t faulty;        ///< frames with any fault
  uint32_t disconnected;  ///< D6_ERCK_F_DISCONNECTED
  uint32_t mismatch;      ///< D6_ERCK_F_MISMATCH
  uint32_t diag;          ///< D6_ERCK_F_DIAG (any diagnostic word)
  uint32_t field_strong;  ///< D6_ERCK_F_FIELD_STRONG
  uint32_t field_weak;    ///< D6_ERCK_F_FIELD_WEAK
  uint32_t bad_status;    ///< D6_ERCK_F_BAD_STATUS
  uint32_t bus;           ///< D6_ERCK_F_BUS
  uint8_t last_flags;     ///< flags of the latest frame
  uint8_t sticky_flags;   ///< OR of all flags since the last d6_erck_bank_clear_sticky
} d6_erck_counters_t;

/// The six encoders' counters. Zero-initialise (d6_erck_bank_init).
typedef struct {
  d6_erck_counters_t enc[D6_ERCK_ENCODERS];
  uint32_t samples;          ///< samples decoded
  uint32_t invalid_samples;  ///< samples with at least one faulty encoder
} d6_erck_bank_t;

/// One decoded sample of all six encoders.
typedef struct {
  uint16_t angle_counts[D6_ERCK_ENCODERS];  ///< raw angles; 0 where the encoder is faulty
  uint8_t flags[D6_ERCK_ENCODERS];          ///< per-encoder fault flags
  uint8_t fault_mask;                       ///< bit i set when encoder i is faulty
  bool valid;                               ///< true iff fault_mask == 0
} d6_erck_sample_t;

void d6_erck_bank_init(d6_erck_bank_t *bank);
void d6_erck_bank_clear_sticky(d6_erck_bank_t *bank);

/// Decodes the six replies into *out and updates the counters. extra_flags[i]
/// (may be NULL) are OR-ed into encoder i's flags before counting, e.g.
/// D6_ERCK_F_BUS from the driver. A sample with any faulty encoder is invalid
/// and must not produce a wrench.
void d6_erck_bank_decode(d6_erck_bank_t *bank,
                         const uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES],
                         const uint8_t *extra_flags_or_null, d6_erck_sample_t *out);

#ifdef __cplusplus
}
#endif
#endif /* D6_ERCK_H */

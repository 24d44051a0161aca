#ifndef D6CFG_H
#define D6CFG_H
/// @file d6cfg.h
/// The sensor's persistent configuration record (zero offsets at the relaxed
/// neutral pose, direction signs, spring variant, stream settings) and its
/// byte image in flash: little-endian fields, a version, and a CRC-32
/// (IEEE 802.3, reflected, init and final xor 0xFFFFFFFF) over everything
/// before it. Portable C99; the flash backend lives in the board support.
///
/// A record that fails to load (erased, bad magic, bad CRC, other version,
/// out-of-range value) yields the defaults and a fault status, never a
/// half-read record.

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define D6CFG_JOINTS 6
/// 'D6CF' little-endian.
#define D6CFG_MAGIC 0x46433644u
/// Layout version of the record; bump on any change to the byte image.
#define D6CFG_VERSION 1u
/// Size of the byte image (a multiple of 8 for double-word flash programming).
#define D6CFG_IMAGE_BYTES 40u

/// Stream content bits (what the sensor transmits each sample).
enum {
  D6CFG_STREAM_WRENCH = 1u << 0,  ///< wrench frames
  D6CFG_STREAM_POSE = 1u << 1,    ///< pose frames
  D6CFG_STREAM_RAW = 1u << 2      ///< raw encoder counts
};
/// Sampling rate range in Hz.
#define D6CFG_RATE_MIN_HZ 1u
#define D6CFG_RATE_MAX_HZ 5000u  ///< CAN FD reaches it; a board may sample slower (d6_board_max_rate_hz)

typedef struct {
  uint16_t zero_counts[D6CFG_JOINTS];  ///< raw encoder angle at the neutral pose, 0..16383
  int8_t joint_sign[D6CFG_JOINTS];     ///< +1 or −1 per joint
  uint8_t variant;                     ///< d6_variant_t: 0 original, 1 double springs roll/pitch
  uint8_t stream_mask;                 ///< D6CFG_STREAM_* bits, a nonzero subset
  uint16_t rate_hz;                    ///< sampling/stream rate, D6CFG_RATE_MIN_HZ..MAX
  uint8_t node_id;                     ///< CAN node id, 0..15
  uint8_t can_fd;                      ///< 0 classic CAN, 1 CAN FD with bit-rate switching
  uint8_t zeroed;                      ///< 1 once zero offsets were taken (ZERO command), else 0
} d6cfg_t;

typedef enum {
  D6CFG_OK = 0,
  D6CFG_ERR_EMPTY = 1,    ///< erased flash (all 0xFF)
  D6CFG_ERR_MAGIC = 2,    ///< not a config record
  D6CFG_ERR_VERSION = 3,  ///< record of another layout version
  D6CFG_ERR_CRC = 4,      ///< CRC mismatch (corrupted record)
  D6CFG_ERR_VALUE = 5,    ///< a field out of range
  D6CFG_ERR_ARG = 6       ///< NULL pointer or buffer too short
} d6cfg_status_t;

/// CRC-32 (IEEE) of n bytes, continuing from crc (start with 0).
uint32_t d6cfg_crc32(uint32_t crc, const uint8_t *data, size_t n);

/// Defaults: zero offsets 0, signs [+1 +1 +1 −1 −1 −1], variant original,
/// wrench + pose at 1000 Hz, node 0, classic CAN, not zeroed.
void d6cfg_default(d6cfg_t *cfg);
/// D6CFG_OK if every field is in range.
d6cfg_status_t d6cfg_validate(const d6cfg_t *cfg);
/// Writes the byte image (D6CFG_IMAGE_BYTES) of a valid record.
d6cfg_status_t d6cfg_encode(const d6cfg_t *cfg, uint8_t *image, size_t image_bytes);
/// The record's identity as the sensor reports it (INFO frame, QUERY ACK
/// detail, `delta6-cfg --print`): the CRC-32 field of its image, i.e. the CRC
/// of the image's first 36 bytes. 0 if cfg is invalid. (Not the CRC of the
/// whole 40-byte image: that is the CRC-32 residue 0x2144DF1C for every
/// valid record.)
uint32_t d6cfg_record_crc(const d6cfg_t *cfg);
/// Parses a byte image. On any error *cfg is set to the defaults and the
/// error is returned; the caller raises its config fault flag.
d6cfg_status_t d6cfg_decode(const uint8_t *image, size_t image_bytes, d6cfg_t *cfg);
const char *d6cfg_status_str(d6cfg_status_t s);

#ifdef __cplusplus
}
#endif
#endif /* D6CFG_H */

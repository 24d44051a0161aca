#ifndef D6_FIL_FORMAT_H
#define D6_FIL_FORMAT_H
/// @file fil_format.h
/// Byte layout of the d6fix FIL vector and output files (little-endian).
///
/// Vector file: 16-byte header "D6FV", u16 version (1), u16 record size (32),
/// u32 count, u32 0; then count records of 16 u16 words:
///   mode 0 (pipeline): raw[6], zero[6], params, 0, 0, 0 → d6fix_update + d6fix_to_wire
///   mode 1 (primitives): w[0..11] are operands (see d6fix_fil.c), w[12] unused
///   mode 2 (angles): counts[6] (int16, whole turn), 0[6], params → d6fix_from_theta
///   word 13 is the mode; params 0/1 = defaults (original / double springs),
///   2 = defaults with 60 mm rods.
/// Output file: 16-byte header "D6FO", u16 version (1), u16 record size
/// (FIL_OUT_SIZE), u32 count, u32 0; then one record per vector: i32 status,
/// then every field of d6fix_state_t in declaration order (counts as i16, the
/// rest as i32), then d6fix_wire_t (12 i16 + u16 sat_mask), zero padded.
/// The state is zeroed before each update, so every byte is defined.
#define FIL_IN_SIZE 32
#define FIL_OUT_SIZE 176
#define FIL_HDR_SIZE 16
#define FIL_MODE_PIPELINE 0
#define FIL_MODE_PRIMITIVES 1
#define FIL_MODE_THETA 2
#endif

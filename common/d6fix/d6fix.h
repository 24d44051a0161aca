#ifndef D6FIX_H
#define D6FIX_H
/// @file d6fix.h
/// The Delta6 sensor pipeline in fixed point, for the sensor MCU: raw 14-bit
/// encoder counts → calibrated joint angles → forward kinematics (TCP pose) →
/// spring torques → forward wrench in the TCP frame → scaled int16 wire values.
/// Same math as the double model (delta6/delta6.h, common/delta6/README.md),
/// integer operations only: no float/double anywhere in this library, so it
/// runs on a Cortex-M0+ without FPU. C99, no heap, no globals, no I/O; every
/// function is a pure function of its arguments and bit-identical on every
/// target (host x86-64, Cortex-M4, Cortex-M0+). It relies on two
/// implementation-defined behaviours that GCC and Clang define alike: right
/// shifts of negative values are arithmetic, and uint32→int32 conversions are
/// modulo 2^32. No undefined behaviour (the unit tests run under UBSan).
///
/// ## Q formats (each written once, here)
/// | type          | quantity                          | format            | 1 LSB                  | range                 |
/// |---------------|-----------------------------------|-------------------|------------------------|-----------------------|
/// | d6q_bam_t     | angle (joint angles, Euler angles) | binary angle, 2^32 per turn | 2π/2^32 ≈ 1.463 nrad | wraps; signed view [−π, π) |
/// | d6q_trig_t    | sin, cos, rotation-matrix entries, unit vectors | Q2.30 | 2^-30 ≈ 0.93e-9     | [−2, 2)               |
/// | d6q_mm_t      | length, position                   | Q15.16 mm         | 2^-16 mm ≈ 15.26 nm    | ±32768 mm             |
/// | d6q_n_t       | force                              | Q15.16 N          | 2^-16 N ≈ 15.26 µN     | ±32768 N              |
/// | d6q_nm_t      | torque, moment                     | Q7.24 N·m         | 2^-24 N·m ≈ 59.6 nN·m  | ±128 N·m              |
/// | d6q_kturn_t   | spring stiffness                   | Q7.24 N·m per turn (= k·2π) | 2^-24 N·m/turn | k·2π < 128 N·m/turn   |
/// The resolutions are chosen so that quantisation is far below the error
/// budget against the double model (position 5 µm, orientation 0.1 mrad, force
/// 0.02 N, moment 0.5 mN·m) and the ranges hold the mechanism's whole joint
/// range with margin (analysis in d6fix.c next to each internal quantity).
///
/// ## Wire scales (CAN), int16, saturated and flagged
/// The scales are the integer constants of can/d6_can.h (D6_CAN_*_LSB_*, the
/// only place they are defined); d6fix_to_wire derives its multipliers from
/// them at compile time. With the current constants:
/// | field          | 1 LSB        | offset                          | range            |
/// |----------------|--------------|---------------------------------|------------------|
/// | pos x, y, z    | 2 µm         | z: wire = (z − 0.167 m)/LSB     | ±65.534 mm       |
/// | roll/pitch/yaw | 50 µrad      |                                 | ±1.638 rad       |
/// | force          | 2 mN         |                                 | ±65.534 N        |
/// | moment         | 50 µN·m      |                                 | ±1.638 N·m       |
/// Every in-range sample of either spring variant fits with ≥ 1.25× margin
/// (largest use: |x| 42.8 mm = 65 %, |Mx| 0.878 N·m = 54 % with double springs;
/// tests/unit/common/d6fix/test_d6fix_wire_range), so sat_mask flags only samples
/// outside the joint range or a tare far from the neutral pose.
/// Rounding is to nearest (ties toward +∞); a value outside int16 is clamped
/// to INT16_MIN/INT16_MAX and its bit is set in d6fix_wire_t.sat_mask.
///
/// ## Conventions
/// Same as delta6.h: joint angles are the SDK's (encoder count differences
/// from the neutral pose, direction signs applied, counts/16383·2π); pose is
/// the TCP in the sensor base frame, intrinsic XYZ Euler (roll, pitch, yaw);
/// the wrench is expressed in the TCP frame (F_T = Rᵀ·F, M_T = Rᵀ·M).

#include <stdint.h>

#include "can/d6_can.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Joints (3 cranks, roll, pitch, yaw).
#define D6FIX_JOINTS 6
/// Encoder counts per turn (14 bit) and the SDK's conversion divisor (16383).
#define D6FIX_COUNTS_PER_TURN 16384
#define D6FIX_COUNTS_SDK_DIVISOR 16383
/// Wire offset of z in µm (the CAN protocol's, d6_can.h).
#define D6FIX_WIRE_Z_OFFSET_UM D6_CAN_POSITION_Z_OFFSET_UM

typedef int32_t d6q_bam_t;   ///< angle: binary, 2^32 LSB per turn (table above)
typedef int32_t d6q_trig_t;  ///< dimensionless Q2.30
typedef int32_t d6q_mm_t;    ///< length Q15.16 mm
typedef int32_t d6q_n_t;     ///< force Q15.16 N
typedef int32_t d6q_nm_t;    ///< torque/moment Q7.24 N·m
typedef int32_t d6q_kturn_t; ///< stiffness Q7.24 N·m per turn

/// Named constants of the formats.
#define D6Q_BAM_HALF_TURN ((int64_t)1 << 31) ///< π (as magnitude; INT32_MIN is −π)
#define D6Q_BAM_QUARTER_TURN ((d6q_bam_t)1 << 30) ///< π/2
#define D6Q_TRIG_ONE ((d6q_trig_t)1 << 30)   ///< 1.0 in Q2.30
#define D6Q_MM_ONE ((d6q_mm_t)1 << 16)       ///< 1 mm in Q15.16
#define D6Q_N_ONE ((d6q_n_t)1 << 16)         ///< 1 N in Q15.16
#define D6Q_NM_ONE ((d6q_nm_t)1 << 24)       ///< 1 N·m in Q7.24

/// Status. Values below D6FIX_ERR_FIRST are successes (outputs valid).
typedef enum {
  D6FIX_OK = 0,
  D6FIX_ERR_FIRST = 1,
  D6FIX_ERR_INPUT = 1,        ///< raw count above 16383 or NULL argument; outputs untouched
  D6FIX_ERR_OUT_OF_RANGE = 2, ///< a joint angle outside [count_min, count_max]; no pose/wrench
  D6FIX_ERR_UNREACHABLE = 3,  ///< FK spheres do not meet (discriminant < 0); no pose/wrench
  D6FIX_ERR_SINGULAR = 4,     ///< from d6fix_fk: an internal FK value saturated (no pose);
                              ///< from d6fix_update/_from_theta with a pose: a rod nearly
                              ///< along its crank's tangent normal (wrench denominator → 0),
                              ///< the rod-force factor clamped to 16 N/mm: the wrench keeps
                              ///< its direction but not its magnitude (pose, R, τ valid)
  D6FIX_ERR_PARAM = 5         ///< invalid parameter struct (d6fix_params_check)
} d6fix_status_t;

/// Spring variants (same numbering as d6_variant_t).
typedef enum {
  D6FIX_VARIANT_ORIGINAL = 0,                 ///< k_s on every joint
  D6FIX_VARIANT_DOUBLE_SPRINGS_ROLL_PITCH = 1 ///< 2·k_s on joints 4 and 5
} d6fix_variant_t;

/// Integer parameters. Fill with d6fix_params_default() (the published
/// defaults, precomputed) or d6fix_params_from_d6() (host only, from the double
/// d6_params_t, library d6fix_host), or set the base fields and call
/// d6fix_params_init() (integer only; also for the firmware's stored config).
typedef struct {
  /* base fields */
  d6q_mm_t rf_mm;                ///< crank length (40 mm), 1..80 mm
  d6q_mm_t re_mm;                ///< rod length (120 mm), rf < re ≤ 250 mm
  d6q_mm_t f_mm;                 ///< base radius (72 mm), 0..200 mm
  d6q_mm_t e_mm;                 ///< platform radius (21.24 mm), 0..f, with
                                 ///< rf + 5 mm ≤ t = f − e ≤ 150 mm
  d6q_bam_t theta_offset;        ///< added to θ1..θ3 (π/6)
  d6q_mm_t z_offset_mm;          ///< mounting offsets (63 mm), 0..200 mm
  d6q_kturn_t k_turn[D6FIX_JOINTS]; ///< stiffness per joint, variant applied (k·2π)
  int8_t joint_sign[D6FIX_JOINTS];  ///< encoder direction signs, ±1 ([+1 +1 +1 −1 −1 −1])
  int16_t count_min[D6FIX_JOINTS];  ///< joint range in signed SDK counts (sign applied), inclusive
  int16_t count_max[D6FIX_JOINTS];  ///< joint range, inclusive; −8192 ≤ min ≤ 0 ≤ max ≤ 8191
  /// Derived constants, private to d6fix.c (layout may change): set by
  /// d6fix_params_init() from the base fields, never by hand.
  struct {
    d6q_mm_t t_mm;               ///< f − e
    int32_t rf_t_mm2_q12;        ///< rf·t, Q12 mm²
    int64_t re2_mm2_q32;         ///< re², Q32 mm²
  } d;
} d6fix_params_t;

/// The published defaults (delta6-model.md) with the variant and the joint
/// range of d6_params_default (θ range converted to counts, rounded inward).
void d6fix_params_default(d6fix_params_t *p, d6fix_variant_t variant);
/// Computes the derived fields from the base fields (integer only). Returns
/// D6FIX_ERR_PARAM (and leaves derived fields unspecified) if a base field is
/// outside the documented bounds.
d6fix_status_t d6fix_params_init(d6fix_params_t *p);
/// D6FIX_OK if base fields are in bounds and derived fields match them.
d6fix_status_t d6fix_params_check(const d6fix_params_t *p);

/// Full-resolution outputs of one pipeline update (for the error budget and
/// for callers that want more than the wire resolution).
typedef struct {
  int16_t counts[D6FIX_JOINTS];  ///< signed SDK counts: sign·((raw − zero) mod 16384 in [−8192, 8191]), |d| ≤ 8192
  d6q_bam_t theta[D6FIX_JOINTS]; ///< joint angles, counts·2π/16383 rounded to the nearest BAM LSB
  d6q_mm_t pos_mm[3];            ///< TCP position x, y, z in the sensor base frame (z ≈ 167.3 mm at rest)
  d6q_bam_t rpy[3];              ///< intrinsic XYZ Euler angles (roll, pitch, yaw), pitch ∈ [−π/2, π/2]
  d6q_trig_t R[3][3];            ///< rotation of the TCP, R = Rz(θ6)·Rx(θ4)·Ry(θ5), row-major
  d6q_nm_t tau_nm[D6FIX_JOINTS]; ///< spring torques τ_i = k_i·θ_i
  d6q_n_t force_n[3];            ///< force on the TCP, TCP frame
  d6q_nm_t moment_nm[3];         ///< moment on the TCP, TCP frame
} d6fix_state_t;

/// Wire values in wire LSBs (scales in the file comment: D6_CAN_*_LSB_*).
/// sat_mask bit i (0..11) is set when field i was clamped, fields in the order
/// pos x,y,z, rpy, force, moment.
typedef struct {
  int16_t pos_lsb[3];    ///< x, y, z − 0.167 m; 1 LSB = D6_CAN_POSITION_LSB_NM nm
  int16_t rpy_lsb[3];    ///< roll, pitch, yaw; 1 LSB = D6_CAN_ORIENTATION_LSB_NRAD nrad
  int16_t force_lsb[3];  ///< Fx Fy Fz; 1 LSB = D6_CAN_FORCE_LSB_UN µN
  int16_t moment_lsb[3]; ///< Mx My Mz; 1 LSB = D6_CAN_MOMENT_LSB_NNM nN·m
  uint16_t sat_mask;
} d6fix_wire_t;
#define D6FIX_SAT_POS(i) ((uint16_t)(1u << (i)))
#define D6FIX_SAT_RPY(i) ((uint16_t)(1u << (3 + (i))))
#define D6FIX_SAT_FORCE(i) ((uint16_t)(1u << (6 + (i))))
#define D6FIX_SAT_MOMENT(i) ((uint16_t)(1u << (9 + (i))))

/* ---- pipeline stages ---- */

/// Stage 1: raw 14-bit counts and zero offsets (both 0..16383) → signed SDK
/// counts d_i = sign_i·wrap(raw_i − zero_i), wrap to [−8192, 8191].
/// D6FIX_ERR_INPUT if a raw or zero value exceeds 16383.
d6fix_status_t d6fix_counts(const d6fix_params_t *p, const uint16_t raw[D6FIX_JOINTS],
                            const uint16_t zero[D6FIX_JOINTS], int16_t counts[D6FIX_JOINTS]);
/// Angle of a signed SDK count: d·2^32/16383 rounded (≤ 0.5 LSB + 2^-10 LSB);
/// d is clamped to ±16383 (|d| ≤ 8191 gives an angle inside (−π, π)).
d6q_bam_t d6fix_bam_from_counts(int32_t d);
/// D6FIX_OK if every count is inside [count_min, count_max], else D6FIX_ERR_OUT_OF_RANGE.
d6fix_status_t d6fix_check_range(const d6fix_params_t *p, const int16_t counts[D6FIX_JOINTS]);

/// Forward kinematics from joint angles: position, Euler angles and R. The
/// angles are not range-checked here (callers that want the check use
/// d6fix_update or d6fix_check_range). D6FIX_ERR_UNREACHABLE when the spheres
/// don't meet; outputs are written only on D6FIX_OK.
d6fix_status_t d6fix_fk(const d6fix_params_t *p, const d6q_bam_t theta[D6FIX_JOINTS],
                        d6q_mm_t pos_mm[3], d6q_bam_t rpy[3], d6q_trig_t R[3][3]);

/// Whole pipeline from joint angles (FK, torques, wrench) into out (counts
/// field left as is). Status as d6fix_fk; D6FIX_ERR_SINGULAR with a pose
/// means the wrench was clamped (see d6fix_status_t).
d6fix_status_t d6fix_from_theta(const d6fix_params_t *p, const d6q_bam_t theta[D6FIX_JOINTS],
                                d6fix_state_t *out);

/// One sensor update: counts → range check → angles → d6fix_from_theta.
/// On D6FIX_ERR_OUT_OF_RANGE only counts and theta of out are valid.
d6fix_status_t d6fix_update(const d6fix_params_t *p, const uint16_t raw[D6FIX_JOINTS],
                            const uint16_t zero[D6FIX_JOINTS], d6fix_state_t *out);

/// Scales a state to the wire (rounded, clamped, flagged). Returns sat_mask.
uint16_t d6fix_to_wire(const d6fix_state_t *s, d6fix_wire_t *w);

/* ---- fixed-point primitives (deterministic; saturation documented) ---- */

/// sin and cos of a binary angle, Q2.30, from a quarter-wave table of 1024
/// steps with linear interpolation: |error| ≤ 4e-7, |result| ≤ 2^30.
d6q_trig_t d6fix_sin(d6q_bam_t a);
d6q_trig_t d6fix_cos(d6q_bam_t a);
/// atan2(y, x) as a binary angle in [−π, π) for any common scale of y and x
/// (int32 each); |error| ≤ 5e-7 rad (512-step table). atan2(0, 0) = 0,
/// atan2(0, x < 0) = −π (INT32_MIN).
d6q_bam_t d6fix_atan2(int32_t y, int32_t x);
/// asin of a Q2.30 value, in [−π/2, π/2]; inputs beyond ±1.0 saturate to ±π/2.
d6q_bam_t d6fix_asin(d6q_trig_t s);
/// floor(sqrt(x)), exact, for every uint64 x.
uint32_t d6fix_isqrt64(uint64_t x);
/// Saturating scaled division: num·2^shift / den, rounded, clamped to
/// [−INT32_MAX, INT32_MAX], for any int64 num, int32 den and 0 ≤ shift ≤ 62.
/// |result − exact| ≤ 1 LSB + 2^-28·|exact| (normalised reciprocal, one
/// Newton step; no 64-bit division). den == 0 gives ±INT32_MAX by the sign of
/// num (0 for num == 0). *saturated (may be NULL) is set to 1 when clamped,
/// otherwise left unchanged.
int32_t d6fix_div_sat(int64_t num, int32_t den, int shift, int *saturated);

const char *d6fix_status_str(d6fix_status_t s);

#ifdef __cplusplus
}
#endif
#endif /* D6FIX_H */

#ifndef D6_CAN_PHYS_H
#define D6_CAN_PHYS_H
/// @file d6_can_phys.h
/// Physical units (SI, double) for the integer fields of d6_can.h: the host
/// side and the virtual sensor use this; the firmware does not need it.
/// to-wire functions round to nearest and clip to the int32 range (the codec
/// then clips to int16 and sets the saturation flag); NaN maps to 0 and sets
/// *saturated.

#include <stdbool.h>
#include <stdint.h>

#include "can/d6_can.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Scale factors of one wire LSB in SI (the DBC `factor`s), from the integer
/// constants of d6_can.h.
#define D6_CAN_FORCE_N_PER_LSB ((double)D6_CAN_FORCE_LSB_UN / 1e6)
#define D6_CAN_MOMENT_NM_PER_LSB ((double)D6_CAN_MOMENT_LSB_NNM / 1e9)
#define D6_CAN_POSITION_M_PER_LSB ((double)D6_CAN_POSITION_LSB_NM / 1e9)
#define D6_CAN_POSITION_Z_OFFSET_M ((double)D6_CAN_POSITION_Z_OFFSET_UM / 1e6)
#define D6_CAN_ORIENTATION_RAD_PER_LSB ((double)D6_CAN_ORIENTATION_LSB_NRAD / 1e9)

/// A sample in SI units: wrench [Fx Fy Fz (N), Mx My Mz (N·m)], pose
/// [x y z (m), roll pitch yaw (rad)].
typedef struct {
  double wrench[6];
  double pose[6];
} d6_can_phys_t;

double d6_can_force_n(int32_t wire);
double d6_can_moment_nm(int32_t wire);
/// axis 0, 1, 2 = x, y, z (z adds D6_CAN_POSITION_Z_OFFSET_M).
double d6_can_position_m(int axis, int32_t wire);
double d6_can_orientation_rad(int32_t wire);

/// Inverse maps. *saturated (may be NULL) is set to true when the value does
/// not fit int32 or is not finite; unchanged otherwise.
int32_t d6_can_force_wire(double n, bool *saturated);
int32_t d6_can_moment_wire(double nm, bool *saturated);
int32_t d6_can_position_wire(int axis, double m, bool *saturated);
int32_t d6_can_orientation_wire(double rad, bool *saturated);

/// Wrench and pose of an FD_SAMPLE in SI units.
void d6_can_phys_from_fd_sample(const d6_can_fd_sample_t *s, d6_can_phys_t *out);
/// Value of element i (0..2) of a FORCE/MOMENT/POSITION/ORIENTATION frame in SI.
double d6_can_phys_vec3(d6_can_msg_type_t type, int i, int16_t wire);
/// Fills the wrench/pose fields of a sample (wire scale, int32) from SI values.
void d6_can_sample_from_phys(const d6_can_phys_t *in, d6_can_sample_t *out);
/// Encoder angle, rad, of a raw count (counts / 16383 · 2π as the public SDK).
double d6_can_raw_rad(uint16_t count);

#ifdef __cplusplus
}
#endif
#endif  // D6_CAN_PHYS_H

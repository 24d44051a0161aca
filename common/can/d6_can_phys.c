/// @file d6_can_phys.c
/// Physical-units layer of the Delta6 CAN codec (see d6_can_phys.h).
#include "can/d6_can_phys.h"

#include <math.h>

double d6_can_force_n(int32_t wire) {
  return (double)wire * D6_CAN_FORCE_N_PER_LSB;
}
double d6_can_moment_nm(int32_t wire) {
  return (double)wire * D6_CAN_MOMENT_NM_PER_LSB;
}
double d6_can_orientation_rad(int32_t wire) {
  return (double)wire * D6_CAN_ORIENTATION_RAD_PER_LSB;
}
double d6_can_position_m(int axis, int32_t wire) {
  return (double)wire * D6_CAN_POSITION_M_PER_LSB + (axis == 2 ? D6_CAN_POSITION_Z_OFFSET_M : 0.0);
}

static int32_t to_wire(double v, double lsb, bool *saturated) {
  if (!isfinite(v)) {
    if (saturated != NULL) *saturated = true;
    return isnan(v) ? 0 : (v > 0 ? INT32_MAX : INT32_MIN);
  }
  const double r = floor(v / lsb + 0.5);
  if (r > (double)INT32_MAX) {
    if (saturated != NULL) *saturated = true;
    return INT32_MAX;
  }
  if (r < (double)INT32_MIN) {
    if (saturated != NULL) *saturated = true;
    return INT32_MIN;
  }
  return (int32_t)r;
}

int32_t d6_can_force_wire(double n, bool *saturated) {
  return to_wire(n, D6_CAN_FORCE_N_PER_LSB, saturated);
}
int32_t d6_can_moment_wire(double nm, bool *saturated) {
  return to_wire(nm, D6_CAN_MOMENT_NM_PER_LSB, saturated);
}
int32_t d6_can_orientation_wire(double rad, bool *saturated) {
  return to_wire(rad, D6_CAN_ORIENTATION_RAD_PER_LSB, saturated);
}
int32_t d6_can_position_wire(int axis, double m, bool *saturated) {
  return to_wire(m - (axis == 2 ? D6_CAN_POSITION_Z_OFFSET_M : 0.0), D6_CAN_POSITION_M_PER_LSB,
                 saturated);
}

double d6_can_phys_vec3(d6_can_msg_type_t type, int i, int16_t wire) {
  switch (type) {
    case D6_CAN_MSG_FORCE:
      return d6_can_force_n(wire);
    case D6_CAN_MSG_MOMENT:
      return d6_can_moment_nm(wire);
    case D6_CAN_MSG_POSITION:
      return d6_can_position_m(i, wire);
    case D6_CAN_MSG_ORIENTATION:
      return d6_can_orientation_rad(wire);
    default:
      return 0.0;
  }
}

void d6_can_phys_from_fd_sample(const d6_can_fd_sample_t *s, d6_can_phys_t *out) {
  for (int i = 0; i < 3; ++i) {
    out->wrench[i] = d6_can_force_n(s->wrench[i]);
    out->wrench[3 + i] = d6_can_moment_nm(s->wrench[3 + i]);
    out->pose[i] = d6_can_position_m(i, s->pose[i]);
    out->pose[3 + i] = d6_can_orientation_rad(s->pose[3 + i]);
  }
}

void d6_can_sample_from_phys(const d6_can_phys_t *in, d6_can_sample_t *out) {
  for (int i = 0; i < 3; ++i) {
    out->force[i] = d6_can_force_wire(in->wrench[i], NULL);
    out->moment[i] = d6_can_moment_wire(in->wrench[3 + i], NULL);
    out->position[i] = d6_can_position_wire(i, in->pose[i], NULL);
    out->orientation[i] = d6_can_orientation_wire(in->pose[3 + i], NULL);
  }
}

double d6_can_raw_rad(uint16_t count) {
  return (double)count / 16383.0 * 6.283185307179586476925286766559;
}

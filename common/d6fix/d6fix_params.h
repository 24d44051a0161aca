#ifndef D6FIX_PARAMS_H
#define D6FIX_PARAMS_H
/// @file d6fix_params.h
/// Host-only bridge between the double model's parameters (delta6/delta6.h)
/// and the fixed-point pipeline's integer parameters (d6fix/d6fix.h). Uses
/// double, so it lives in its own library, d6fix_host, never linked into
/// firmware.

#include "d6fix/d6fix.h"
#include "delta6/delta6.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Converts d6_params_t to d6fix_params_t: lengths rounded to Q15.16 mm,
/// θ_offset to the nearest BAM LSB, k_i (variant applied) to Q7.24 N·m/turn,
/// the θ range to signed SDK counts rounded inward (count_min =
/// ceil(θ_min·16383/2π), count_max = floor(θ_max·16383/2π)), then
/// d6fix_params_init(). D6FIX_ERR_PARAM if the double params are invalid or
/// outside the fixed-point bounds.
d6fix_status_t d6fix_params_from_d6(const d6_params_t *in, d6fix_params_t *out);

/// Joint angles in rad → signed SDK counts as the firmware would see them:
/// round(θ_i·16383/2π) (θ already has the direction sign applied, as in
/// delta6.h), clamped to [−8192, 8191]. Returns 1 if any was clamped.
int d6fix_counts_from_theta(const double theta_rad[D6FIX_JOINTS], int16_t counts[D6FIX_JOINTS]);

/// Raw 14-bit encoder counts that produce the given signed SDK counts with
/// the given zero offsets and direction signs (inverse of d6fix_counts).
void d6fix_raw_from_counts(const d6fix_params_t *p, const int16_t counts[D6FIX_JOINTS],
                           const uint16_t zero[D6FIX_JOINTS], uint16_t raw[D6FIX_JOINTS]);

/// Unit conversions of the Q formats to SI doubles (for tests and tools).
double d6fix_bam_to_rad(d6q_bam_t a);
double d6fix_mm_to_m(d6q_mm_t v);
double d6fix_n_to_n(d6q_n_t v);
double d6fix_nm_to_nm(d6q_nm_t v);

#ifdef __cplusplus
}
#endif
#endif /* D6FIX_PARAMS_H */

#ifndef D6FIX_ERRBUDGET_H
#define D6FIX_ERRBUDGET_H
/// @file errbudget.h
/// Error of the fixed-point pipeline (d6fix) against the double model
/// (delta6) over the joint range of d6_params_default: every corner of the
/// range box (3^6 points: min, 0, max per joint) plus seeded uniform random
/// count vectors with random zero offsets (so raw − zero wraps around).
/// Both sides see the same quantised angles θ = counts·2π/16383.
#include <stdint.h>

#include "delta6/delta6.h"

typedef struct {
  double pos_um, rot_mrad, force_n, moment_mnm;     ///< full resolution (d6fix_state_t)
  double wpos_um, wrot_mrad, wforce_n, wmoment_mnm; ///< wire values (d6fix_wire_t)
  long samples;    ///< vectors compared
  long mismatches; ///< status differs (fixed not OK where double is OK, or vice versa)
  long saturated;  ///< vectors with a clamped (flagged) wire field; those fields are
                   ///< left out of the wire errors
  uint16_t sat_fields;                ///< union of the saturation masks
  double z_min_m, z_max_m;            ///< TCP z over the samples
  double max_force_n, max_moment_nm;  ///< largest |force|, |moment| component (TCP frame)
} d6fix_err_t;

/// Budgets of the issue: 5 µm, 0.1 mrad, 0.02 N, 0.5 mN·m.
#define D6FIX_BUDGET_POS_UM 5.0
#define D6FIX_BUDGET_ROT_MRAD 0.1
#define D6FIX_BUDGET_FORCE_N 0.02
#define D6FIX_BUDGET_MOMENT_MNM 0.5

/// Runs the comparison; returns 0, or -1 if the parameters do not convert.
int d6fix_errbudget(d6_variant_t variant, long n_random, uint64_t seed, d6fix_err_t *e);
#endif

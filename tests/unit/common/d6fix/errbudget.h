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

/// Regression bounds, about 3x the largest error measured on d6_params_default
/// (both variants, this sampling: pos 0.054 um, rot 0.00071 mrad, force
/// 0.000042 N, moment 0.00072 mN·m), so that a change that makes the pipeline
/// tens of times worse fails here long before it reaches the budget.
/// The budgets above stay the outer bound. A deliberate change of the
/// arithmetic that moves these maxima re-measures them (the test prints them).
#define D6FIX_REGRESS_POS_UM 0.16
#define D6FIX_REGRESS_ROT_MRAD 0.0022
#define D6FIX_REGRESS_FORCE_N 0.00013
#define D6FIX_REGRESS_MOMENT_MNM 0.0022
/// Wire values add the rounding to one wire LSB (at most half an LSB: 1 um,
/// 0.025 mrad, 1 mN, 0.025 mN·m) to the full-resolution error.
#define D6FIX_REGRESS_WPOS_UM (1.0 + D6FIX_REGRESS_POS_UM)
#define D6FIX_REGRESS_WROT_MRAD (0.025 + D6FIX_REGRESS_ROT_MRAD)
#define D6FIX_REGRESS_WFORCE_N (0.001 + D6FIX_REGRESS_FORCE_N)
#define D6FIX_REGRESS_WMOMENT_MNM (0.025 + D6FIX_REGRESS_MOMENT_MNM)

/// Runs the comparison; returns 0, or -1 if the parameters do not convert.
int d6fix_errbudget(d6_variant_t variant, long n_random, uint64_t seed, d6fix_err_t *e);
#endif

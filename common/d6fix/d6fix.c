/// @file d6fix.c
/// Fixed-point Delta6 pipeline (contract and public Q formats in d6fix.h).
/// Integer operations only. Products are int32×int32→int64 (one SMULL on a
/// Cortex-M4), shifts are constant where the hot path allows, and there is no
/// 64-bit division: every quotient is a normalised reciprocal (one 32-bit
/// UDIV seed, one Newton step) times the numerator.
///
/// Internal formats, sized for the parameter bounds of d6fix_params_init
/// (rf ≤ 80 mm, re ≤ 250 mm, rf + 5 mm ≤ t = f − e ≤ 150 mm, so elbow radii
/// 5 mm ≤ r ≤ 230 mm and elbow heights |z| ≤ 80 mm):
///   Q16 mm   lengths (elbow radius r_i, elbow height z_i, platform point, rod
///            vectors): ≤ 2^15 mm
///   Q12 mm²  areas: g_j = (ρ_j − ρ_1)/2 ≤ 2.4e4, the 2×2 determinant
///            det = √3/2·Σr_i·r_j ∈ [65, 1.4e5], the quadratic's constant
///            |c| ≤ re² = 6.3e4, wrench denominators ≤ rf·re = 2e4 (all < 2^19)
///   Q14 mm², Q6 mm³  the numerators of A, C (≤ 1.1e5 mm²) and B, D
///            (≤ 1.7e7 mm³), so each quotient is one int32×int32 product
///   Q28      slopes A, C of x(z), y(z) and a = 1 + A² + C² (a < 8 checked)
///   Q32 mm²  the discriminant (int64), so its √ is Q16 mm directly
///   Q24 N/mm rod-force factors h_i = 1000·τ_i/den_i, clamped at ±16 N/mm
///            (flagged) near the rod–crank singularity
/// Quotients in the hot path use a reciprocal with a fixed exponent per
/// divisor, 2^E/d as an int32 (rcp_fixed; E = 49 for det, 59 for a, 47 for
/// den), so each quotient is one SMULL and a constant shift; d6fix_div_sat
/// (public) normalises both operands instead.
#include "d6fix/d6fix.h"

#include "d6fix_tables.h"

#include <stddef.h>

#define Q30 30
#define SQRT3_2_Q30 929887697 /* √3/2 · 2^30, rounded */
#define EIGHT_SEVENTHS_Q30 1227133513u /* 8/7 · 2^30, rounded */
#define ASIN_TAB_MAX_Q30 939524096u     /* 0.875 · 2^30: end of the asin table */

/* Joint range of d6_params_default in signed SDK counts (θ·16383/2π rounded inward). */
#define D6FIX_DEFAULT_COUNT_MIN (-1564) /* −0.6 rad */
#define D6FIX_DEFAULT_COUNT_MAX 1564 /* +0.6 rad */

/* ---------------------------------------------------------------- helpers */

/* 32×32→64 products. ARMv6-M (Cortex-M0/M0+) has no long multiply and
 * libgcc's 64×64 __aeabi_lmul costs about 45 instructions a call; four 16-bit
 * partial products cost about 20. Both are exact, so every target computes
 * the same bits. */
#if defined(__ARM_ARCH_6M__)
static inline uint64_t umul64(uint32_t a, uint32_t b) {
  uint32_t al = a & 0xFFFFu, ah = a >> 16, bl = b & 0xFFFFu, bh = b >> 16;
  uint32_t ll = al * bl, lh = al * bh, hl = ah * bl, hh = ah * bh;
  uint32_t mid = lh + hl;
  uint32_t hi = hh + (mid >> 16) + (mid < lh ? 0x10000u : 0u);
  uint32_t lo = ll + (mid << 16);
  hi += lo < ll;
  return ((uint64_t)hi << 32) | lo;
}
static inline int64_t smul64(int32_t a, int32_t b) {
  uint64_t p = umul64((uint32_t)a, (uint32_t)b);
  uint32_t hi = (uint32_t)(p >> 32) - (a < 0 ? (uint32_t)b : 0u) - (b < 0 ? (uint32_t)a : 0u);
  return (int64_t)(((uint64_t)hi << 32) | (uint32_t)p);
}
#else
static inline uint64_t umul64(uint32_t a, uint32_t b) { return (uint64_t)a * b; }
static inline int64_t smul64(int32_t a, int32_t b) { return (int64_t)a * b; }
#endif

/// Small hot helpers are inlined into their few call sites (instruction count
/// over code size: each call costs a push/pop and result stores).
#if defined(__GNUC__)
#define D6FIX_INLINE static inline __attribute__((always_inline))
#else
#define D6FIX_INLINE static inline
#endif

static int clz32(uint32_t v) { return v ? __builtin_clz(v) : 32; }
static int clz64(uint64_t v) { return v ? __builtin_clzll(v) : 64; }

/// Hides a value's range from the optimiser (no instruction). GCC otherwise
/// keeps an int32 that it knows came from an in-range int64 in its 64-bit
/// form, and a later 32×32→64 product becomes a 64×64 one (3 instructions
/// instead of one SMULL on the M4).
static int32_t opaque32(int32_t x) {
#if defined(__GNUC__)
  __asm__("" : "+r"(x));
#endif
  return x;
}

/// (a·b) >> sh, floor, as int32 (caller guarantees the range).
static int32_t mulq(int32_t a, int32_t b, int sh) { return opaque32((int32_t)(smul64(a, b) >> sh)); }

/// |v| > lim (lim > 0), without overflow for any int32 v.
static int out_of(int32_t v, int32_t lim) { return v > lim || v < -lim; }

/// v clamped to [−INT32_MAX, INT32_MAX], *sat set when clamped. Written on
/// the two 32-bit halves: cheaper than a 64-bit range compare, and the result
/// is a plain int32 to the optimiser, so later products stay single SMULLs.
static int32_t sat32(int64_t v, int *sat) {
  int32_t lo = (int32_t)(uint32_t)(uint64_t)v;
  int32_t hi = (int32_t)(v >> 32);
  if (hi != (lo >> 31) || lo == INT32_MIN) {
    *sat = 1;
    return hi < 0 ? -INT32_MAX : INT32_MAX;
  }
  return lo;
}

/// y ≈ 2^62 / dn for dn ∈ [2^31, 2^32): y ∈ (2^30, 2^31], relative error
/// below 2^-29 (seed 0xFFFFFFFF/(dn>>16) good to 2^-15, one Newton step).
static uint32_t rcp_norm(uint32_t dn) {
  uint32_t y0 = (0xFFFFFFFFu / (dn >> 16)) << 14;
  uint64_t t = ((uint64_t)1 << 63) - umul64(dn, y0); /* (2 − v·y0) in Q62 */
  return (uint32_t)((umul64(y0, (uint32_t)(t >> 32))) >> 30);
}

/// A reciprocal 1/|d| ≈ m·2^-e, shared by several quotients with one divisor.
typedef struct {
  uint32_t m;
  int e;
  int neg;
} rcp_t;

static rcp_t rcp_make(int32_t d) {
  rcp_t r;
  uint32_t ad = d < 0 ? 0u - (uint32_t)d : (uint32_t)d;
  r.neg = d < 0;
  if (ad == 0) {
    r.m = 0;
    r.e = 0;
    return r;
  }
  int s = clz32(ad);
  r.m = rcp_norm(ad << s);
  r.e = 62 - s;
  return r;
}

/// num·2^shift·(1/d), rounded to nearest, saturated to ±INT32_MAX.
static int32_t rcp_mul(int64_t num, rcp_t r, int shift, int *sat) {
  int neg = (num < 0) ^ r.neg;
  uint64_t un = num < 0 ? 0u - (uint64_t)num : (uint64_t)num;
  if (un == 0)
    return 0;
  if (r.m == 0) { /* division by zero */
    *sat = 1;
    return neg ? -INT32_MAX : INT32_MAX;
  }
  int k = 32 - clz64(un); /* bits above 32 */
  if (k < 0)
    k = 0;
  uint32_t n32 = (uint32_t)(un >> k);
  uint64_t prod = umul64(n32, r.m); /* < 2^63 */
  int ex = shift - r.e + k;            /* result = prod·2^ex */
  uint64_t q;
  if (ex >= 0) {
    if (ex >= 31 || prod > ((uint64_t)INT32_MAX >> ex)) {
      *sat = 1;
      return neg ? -INT32_MAX : INT32_MAX;
    }
    q = prod << ex;
  } else if (ex > -64) {
    int rs = -ex;
    q = (prod >> rs) + ((prod >> (rs - 1)) & 1u);
  } else {
    q = 0;
  }
  if (q > INT32_MAX) {
    *sat = 1;
    q = INT32_MAX;
  }
  return neg ? -(int32_t)q : (int32_t)q;
}

int32_t d6fix_div_sat(int64_t num, int32_t den, int shift, int *saturated) {
  int sat = 0;
  if (shift < 0)
    shift = 0;
  if (shift > 62)
    shift = 62;
  int32_t q = rcp_mul(num, rcp_make(den), shift, &sat);
  if (sat && saturated)
    *saturated = 1;
  return q;
}

/* ------------------------------------------------------------ primitives */

d6q_trig_t d6fix_sin(d6q_bam_t a) {
  uint32_t u = (uint32_t)a;
  uint32_t q = u >> 30;
  uint32_t p = u & 0x3FFFFFFFu;
  if (q & 1u)
    p = 0x40000000u - p; /* sin(π/2 + x) = sin(π/2 − x) */
  uint32_t i = p >> 20;  /* 0..1024 (1024 only when mirrored from 0) */
  int32_t frac = (int32_t)((p >> 4) & 0xFFFFu);
  int32_t t0 = d6fix_sin_q30_tab[i];
  int32_t d = d6fix_sin_q30_tab[i + 1] - t0; /* 0 ≤ d < 2^21: (d>>6)·frac < 2^31 */
  int32_t v = t0 + (((d >> 6) * frac) >> 10);
  return (q & 2u) ? -v : v;
}

d6q_trig_t d6fix_cos(d6q_bam_t a) { return d6fix_sin((d6q_bam_t)((uint32_t)a + 0x40000000u)); }

/// atan(ratio) for a Q30 ratio in [0, 2^30], binary angle in [0, 2^29].
static uint32_t atan_q30(uint32_t ratio) {
  if (ratio > (1u << 30))
    ratio = 1u << 30;
  uint32_t i = ratio >> 21; /* 0..512 */
  int32_t frac = (int32_t)((ratio >> 5) & 0xFFFFu);
  int32_t t0 = d6fix_atan_bam_tab[i];
  int32_t d = d6fix_atan_bam_tab[i + 1] - t0; /* < 2^21 */
  return (uint32_t)(t0 + (((d >> 6) * frac) >> 10));
}

D6FIX_INLINE d6q_bam_t atan2_bam(int32_t y, int32_t x) {
  uint32_t ax = x < 0 ? 0u - (uint32_t)x : (uint32_t)x;
  uint32_t ay = y < 0 ? 0u - (uint32_t)y : (uint32_t)y;
  uint32_t mx = ax > ay ? ax : ay;
  uint32_t mn = ax > ay ? ay : ax;
  if (mx == 0)
    return 0;
  int s = clz32(mx);
  mx <<= s;
  mn <<= s;
  uint32_t ratio = mn == mx ? 1u << 30 : (uint32_t)(umul64(mn, rcp_norm(mx)) >> 32); /* Q30 */
  uint32_t ang = atan_q30(ratio);
  if (ay > ax)
    ang = 0x40000000u - ang; /* π/2 − atan(x/y) */
  if (x < 0)
    ang = 0x80000000u - ang; /* π − ang */
  if (y < 0)
    ang = 0u - ang;
  return (d6q_bam_t)ang;
}

d6q_bam_t d6fix_atan2(int32_t y, int32_t x) { return atan2_bam(y, x); }

static uint32_t sqrt_approx(uint64_t x);

uint32_t d6fix_isqrt64(uint64_t x) {
  uint64_t res = sqrt_approx(x);
  while (res * res > x)
    --res;
  while (res < 0xFFFFFFFFu && (res + 1) * (res + 1) <= x)
    ++res;
  return (uint32_t)res;
}

d6q_bam_t d6fix_asin(d6q_trig_t s) {
  if (s >= D6Q_TRIG_ONE)
    return D6Q_BAM_QUARTER_TURN;
  if (s <= -D6Q_TRIG_ONE)
    return -D6Q_BAM_QUARTER_TURN;
  uint32_t as = s < 0 ? 0u - (uint32_t)s : (uint32_t)s;
  int32_t a;
  if (as <= ASIN_TAB_MAX_Q30) {
    /* u = |s|·8/7 ∈ [0, 1] in Q30, 1024 steps: table with linear interpolation */
    uint32_t u = (uint32_t)(umul64(as, EIGHT_SEVENTHS_Q30) >> 30);
    uint32_t i = u >> 20;
    int32_t frac = (int32_t)((u >> 4) & 0xFFFFu);
    int32_t t0 = d6fix_asin_bam_tab[i];
    int32_t d = d6fix_asin_bam_tab[i + 1] - t0; /* < 2^21 */
    a = t0 + (((d >> 6) * frac) >> 10);
  } else { /* steep part near ±1: atan2(|s|, √(1 − s²)) */
    uint64_t c2 = ((uint64_t)1 << 60) - umul64(as, as); /* Q60 */
    a = d6fix_atan2((int32_t)as, (int32_t)sqrt_approx(c2));
  }
  return s < 0 ? -a : a;
}

/* ---------------------------------------------------------------- params */

static int in_bounds(int32_t v, int32_t lo, int32_t hi) { return v >= lo && v <= hi; }

static d6fix_status_t check_base(const d6fix_params_t *p) {
  if (!p)
    return D6FIX_ERR_PARAM;
  /* Bounds the internal Q formats are sized for (d6fix.c file comment). */
  if (!in_bounds(p->rf_mm, D6Q_MM_ONE, 80 * D6Q_MM_ONE) ||
      !in_bounds(p->re_mm, p->rf_mm + 1, 250 * D6Q_MM_ONE) ||
      !in_bounds(p->f_mm, 0, 200 * D6Q_MM_ONE) || !in_bounds(p->e_mm, 0, p->f_mm) ||
      !in_bounds(p->z_offset_mm, 0, 200 * D6Q_MM_ONE))
    return D6FIX_ERR_PARAM;
  /* elbow radius r = t + rf·cos θ' ≥ t − rf ≥ 5 mm; t ≤ 150 mm */
  if (!in_bounds(p->f_mm - p->e_mm, p->rf_mm + 5 * D6Q_MM_ONE, 150 * D6Q_MM_ONE))
    return D6FIX_ERR_PARAM;
  for (int i = 0; i < D6FIX_JOINTS; ++i) {
    if (p->joint_sign[i] != 1 && p->joint_sign[i] != -1)
      return D6FIX_ERR_PARAM;
    if (p->k_turn[i] < 0)
      return D6FIX_ERR_PARAM;
    if (p->count_min[i] < -8191 || p->count_min[i] > 0 || p->count_max[i] < 0 ||
        p->count_max[i] > 8191)
      return D6FIX_ERR_PARAM;
  }
  return D6FIX_OK;
}

d6fix_status_t d6fix_params_init(d6fix_params_t *p) {
  d6fix_status_t st = check_base(p);
  if (st != D6FIX_OK)
    return st;
  p->d.t_mm = p->f_mm - p->e_mm;
  p->d.rf_t_mm2_q12 = (int32_t)((smul64(p->rf_mm, p->d.t_mm)) >> 20);
  p->d.re2_mm2_q32 = smul64(p->re_mm, p->re_mm);
  return D6FIX_OK;
}

d6fix_status_t d6fix_params_check(const d6fix_params_t *p) {
  d6fix_status_t st = check_base(p);
  if (st != D6FIX_OK)
    return st;
  d6fix_params_t q = *p;
  (void)d6fix_params_init(&q);
  if (q.d.t_mm != p->d.t_mm || q.d.rf_t_mm2_q12 != p->d.rf_t_mm2_q12 ||
      q.d.re2_mm2_q32 != p->d.re2_mm2_q32)
    return D6FIX_ERR_PARAM;
  return D6FIX_OK;
}

void d6fix_params_default(d6fix_params_t *p, d6fix_variant_t variant) {
  static const int8_t sign[D6FIX_JOINTS] = {1, 1, 1, -1, -1, -1};
  p->rf_mm = 40 * D6Q_MM_ONE;
  p->re_mm = 120 * D6Q_MM_ONE;
  p->f_mm = 72 * D6Q_MM_ONE;
  p->e_mm = 1391985;            /* 21.24 mm */
  p->theta_offset = 357913941;  /* π/6 */
  p->z_offset_mm = 63 * D6Q_MM_ONE;
  for (int i = 0; i < D6FIX_JOINTS; ++i) {
    p->k_turn[i] = 67384652;    /* 0.639236 N·m/rad · 2π */
    p->joint_sign[i] = sign[i];
    p->count_min[i] = D6FIX_DEFAULT_COUNT_MIN;
    p->count_max[i] = D6FIX_DEFAULT_COUNT_MAX;
  }
  if (variant == D6FIX_VARIANT_DOUBLE_SPRINGS_ROLL_PITCH) {
    p->k_turn[3] = 2 * 67384652;
    p->k_turn[4] = 2 * 67384652;
  }
  (void)d6fix_params_init(p);
}

/* ------------------------------------------------------------- pipeline */

d6fix_status_t d6fix_counts(const d6fix_params_t *p, const uint16_t raw[D6FIX_JOINTS],
                            const uint16_t zero[D6FIX_JOINTS], int16_t counts[D6FIX_JOINTS]) {
  if (!p || !raw || !zero || !counts)
    return D6FIX_ERR_INPUT;
  for (int i = 0; i < D6FIX_JOINTS; ++i)
    if (raw[i] > 16383u || zero[i] > 16383u)
      return D6FIX_ERR_INPUT;
  for (int i = 0; i < D6FIX_JOINTS; ++i) {
    int32_t d = ((int32_t)raw[i] - (int32_t)zero[i]) & 0x3FFF;
    if (d >= 8192)
      d -= 16384;
    counts[i] = (int16_t)(p->joint_sign[i] < 0 ? -d : d);
  }
  return D6FIX_OK;
}

/// d·2^32/16383 for |d| ≤ 16383: 2^32/16383 = 262160 + 16/16383 and
/// 16/16383 ≈ 65540/2^26 (error of the fraction < 2^-10 LSB over the range).
static d6q_bam_t bam_from_counts(int32_t d) {
  uint32_t whole = (uint32_t)d * 262160u;
  int32_t part = (d * 65540 + (1 << 25)) >> 26;
  return (d6q_bam_t)(whole + (uint32_t)part);
}

d6q_bam_t d6fix_bam_from_counts(int32_t d) {
  if (d > 16383)
    d = 16383;
  if (d < -16383)
    d = -16383;
  return bam_from_counts(d);
}

d6fix_status_t d6fix_check_range(const d6fix_params_t *p, const int16_t counts[D6FIX_JOINTS]) {
  for (int i = 0; i < D6FIX_JOINTS; ++i)
    if (counts[i] < p->count_min[i] || counts[i] > p->count_max[i])
      return D6FIX_ERR_OUT_OF_RANGE;
  return D6FIX_OK;
}

/* ------------------------------------------------- hot-path arithmetic */

/// Reciprocal with a fixed exponent: ≈ 2^E/d as int32 for 2^(E−31) < d < 2^31
/// (d > 0). Returns 0 (caller flags) if d is below that range, so that the
/// quotient would not fit. Relative error < 2^-29 + 2^(31 − (E − log2 d)).
D6FIX_INLINE int32_t rcp_fixed(int32_t d, int E) {
  if (d <= 0)
    return 0;
  int s = __builtin_clz((uint32_t)d);
  int rs = 62 - s - E; /* 2^E/d = rcp_norm(d << s)·2^(E + s − 62) */
  if (rs < 0)
    return 0;
  uint32_t m = rcp_norm((uint32_t)d << s) >> rs;
  return m > 0x7FFFFFFFu ? 0x7FFFFFFF : (int32_t)m;
}

/// (num·rcp + 2^(S−1)) >> S as int32 for a constant S; ±INT32_MAX and *sat
/// set when it does not fit.
static int32_t mul_rcp(int32_t num, int32_t rcp, int S, int *sat) {
  int64_t q = (smul64(num, rcp) + ((int64_t)1 << (S - 1))) >> S;
  return sat32(q, sat);
}

/// Fast √ for the pipeline: relative error below 2^-28 (a few LSB for x near
/// 2^64, within 1 LSB for x < 2^56); d6fix_isqrt64 adds the exact-floor
/// correction on top of it.
static uint32_t sqrt_approx(uint64_t x) {
  if (x == 0)
    return 0;
  int n = clz64(x) & ~1;
  uint64_t m = x << n; /* [2^62, 2^64) */
  uint32_t mt = (uint32_t)(m >> 32);
  uint32_t y = (uint32_t)d6fix_rsqrt_q15_tab[(mt >> 24) - 64] << 15; /* 1/√v, Q30, ±2^-8 */
  {                                                              /* one Newton step: ±2^-15 */
    uint32_t y2 = (uint32_t)((umul64(y, y)) >> 31);
    uint32_t t = (uint32_t)((umul64(mt, y2)) >> 32);
    y = (uint32_t)((umul64(y, 3u * (1u << 29) - t)) >> 30);
  }
  /* r ≈ √m, then r += (m − r²)/(2r): squares the relative error (2^-29) */
  uint32_t r = (uint32_t)((umul64(mt, y)) >> 30);
  int64_t e = (int64_t)(m - umul64(r, r));
  int64_t rr = (int64_t)r + (((e >> 24) * (int64_t)y) >> 39); /* |e| < 2^52 */
  if (rr > 0xFFFFFFFF)
    rr = 0xFFFFFFFF;
  return (uint32_t)((uint64_t)rr >> (n / 2));
}

/// sin and cos of one angle (one quadrant decode, two interpolations).
D6FIX_INLINE void sincos_q30(d6q_bam_t a, int32_t *sn, int32_t *cs) {
  uint32_t u = (uint32_t)a;
  uint32_t q = u >> 30;
  uint32_t p = u & 0x3FFFFFFFu;
  uint32_t pc = 0x40000000u - p; /* π/2 − p */
  uint32_t i = p >> 20, j = pc >> 20;
  int32_t fi = (int32_t)((p >> 4) & 0xFFFFu), fj = (int32_t)((pc >> 4) & 0xFFFFu);
  int32_t si = d6fix_sin_q30_tab[i], sj = d6fix_sin_q30_tab[j];
  int32_t s0 = si + ((((d6fix_sin_q30_tab[i + 1] - si) >> 6) * fi) >> 10);
  int32_t c0 = sj + ((((d6fix_sin_q30_tab[j + 1] - sj) >> 6) * fj) >> 10);
  switch (q) {
  case 0:
    *sn = s0;
    *cs = c0;
    break;
  case 1:
    *sn = c0;
    *cs = -s0;
    break;
  case 2:
    *sn = -s0;
    *cs = -c0;
    break;
  default:
    *sn = -c0;
    *cs = s0;
    break;
  }
}

/// Rotation R = Rz(θ6)·Rx(θ4)·Ry(θ5) and its intrinsic XYZ Euler angles.
static void rotation(const d6q_bam_t theta[D6FIX_JOINTS], d6q_trig_t R[3][3], d6q_bam_t rpy[3]) {
  int32_t c4, s4, c5, s5, c6, s6;
  sincos_q30(theta[3], &s4, &c4);
  sincos_q30(theta[4], &s5, &c5);
  sincos_q30(theta[5], &s6, &c6);
  int32_t s4s5 = mulq(s4, s5, Q30), s4c5 = mulq(s4, c5, Q30);
  R[0][0] = (int32_t)((smul64(c6, c5) - smul64(s6, s4s5)) >> Q30);
  R[0][1] = -mulq(s6, c4, Q30);
  R[0][2] = (int32_t)((smul64(c6, s5) + smul64(s6, s4c5)) >> Q30);
  R[1][0] = (int32_t)((smul64(s6, c5) + smul64(c6, s4s5)) >> Q30);
  R[1][1] = mulq(c6, c4, Q30);
  R[1][2] = (int32_t)((smul64(s6, s5) - smul64(c6, s4c5)) >> Q30);
  R[2][0] = -mulq(c4, s5, Q30);
  R[2][1] = s4;
  R[2][2] = mulq(c4, c5, Q30);
  rpy[0] = atan2_bam(-R[1][2], R[2][2]);
  rpy[1] = d6fix_asin(R[0][2]); /* |R02| ≤ 1 up to rounding: clamped */
  rpy[2] = atan2_bam(-R[0][1], R[0][0]);
}

/// Translation part: crank sin/cos, elbows, platform point in the delta
/// frame (x0, y0, z0; Q16 mm). Returns D6FIX_OK, _UNREACHABLE or _SINGULAR.
typedef struct {
  int32_t c[3], s[3]; /* cos, sin of θ'_i, Q30 */
  int32_t r[3], z[3]; /* elbow radius and height (delta frame), Q16 mm */
  int32_t x0, y0, z0; /* platform point, delta frame, Q16 mm */
} d6fix_legs_t;

static d6fix_status_t translation(const d6fix_params_t *p, const d6q_bam_t theta[D6FIX_JOINTS],
                                  d6fix_legs_t *L) {
  int sat = 0;
  for (int i = 0; i < 3; ++i) {
    sincos_q30((d6q_bam_t)((uint32_t)theta[i] + (uint32_t)p->theta_offset), &L->s[i], &L->c[i]);
    L->r[i] = p->d.t_mm + mulq(p->rf_mm, L->c[i], Q30);
    L->z[i] = -mulq(p->rf_mm, L->s[i], Q30);
  }
  const int32_t r1 = L->r[0], r2 = L->r[1], r3 = L->r[2];
  /* Elbows E1 = (0, −r1, z1), E2 = (√3/2·r2, r2/2, z2), E3 = (−√3/2·r3, r3/2, z3).
   * Differences of the sphere equations: (r_j·u_j − r1·u1)·p = g_j − Δz_j·z with
   * g_j = (|E_j|² − |E1|²)/2 = rf·t·(cos θ'_j − cos θ'_1), Δz_j = z_j − z1.
   * Bounds (d6fix_params_init): r ≤ 230 mm, |Δz| ≤ 160 mm, |g| ≤ 24000 mm². */
  int32_t h1 = L->c[0] >> 1;
  int32_t g2 = mulq(p->d.rf_t_mm2_q12, (L->c[1] >> 1) - h1, 29); /* Q12 mm² */
  int32_t g3 = mulq(p->d.rf_t_mm2_q12, (L->c[2] >> 1) - h1, 29);
  int32_t dz2 = L->z[1] - L->z[0], dz3 = L->z[2] - L->z[0];      /* Q16 mm */
  int32_t m12 = (r2 >> 1) + r1, m22 = (r3 >> 1) + r1;            /* Q16 mm, ≤ 345 mm */
  /* σ = r1r2 + r1r3 + r2r3, det = √3/2·σ ∈ [65, 1.4e5] mm² in Q12, i.e.
   * [2^18, 2^30): its reciprocal 2^49/det is an int32 (E = 49), and for C, D
   * (which divide by σ = det/(√3/2)) it is scaled by √3/2. */
  int64_t sig = smul64(r1, r2) + smul64(r1, r3) + smul64(r2, r3); /* Q32 */
  int32_t det = mulq((int32_t)(sig >> 20), SQRT3_2_Q30, Q30);
  int32_t rd = rcp_fixed(det, 49);
  if (rd == 0)
    return D6FIX_ERR_SINGULAR;
  int32_t rs = mulq(rd, SQRT3_2_Q30, Q30);
  /* x = A·z + B, y = C·z + D. Numerators: A, C in Q14 mm² (≤ 1.1e5 mm²),
   * B, D in Q6 mm³ (≤ 1.7e7 mm³); A, C → Q28 (shift 14 + 49 − 28 − 12 = 23),
   * B, D → Q16 mm (shift 6 + 49 − 16 − 12 = 27). */
  int32_t An = (int32_t)((smul64(m12, dz3) - smul64(m22, dz2)) >> 18);
  int32_t Cn = (int32_t)(-(smul64(r3, dz2) + smul64(r2, dz3)) >> 18);
  int32_t Bn = (int32_t)((smul64(m22, g2) - smul64(m12, g3)) >> 22);
  int32_t Dn = (int32_t)((smul64(r3, g2) + smul64(r2, g3)) >> 22);
  int32_t A = mul_rcp(An, rd, 23, &sat);
  int32_t B = mul_rcp(Bn, rd, 27, &sat);
  int32_t C = mul_rcp(Cn, rs, 23, &sat);
  int32_t D = mul_rcp(Dn, rs, 27, &sat);
  /* |B|, |D| ≤ 2^30 (16384 mm) keeps D + r1 and the squares below in range */
  if (sat || out_of(B, 1 << 30) || out_of(D, 1 << 30))
    return D6FIX_ERR_SINGULAR;
  /* Sphere 1: x² + (y + r1)² + (z − z1)² = re² → a·z² + 2β·z + c = 0 */
  int32_t Dr = D + r1;
  int64_t a64 = ((int64_t)1 << 28) + ((smul64(A, A) + smul64(C, C)) >> 28);
  if (a64 >= ((int64_t)8 << 28))
    return D6FIX_ERR_SINGULAR;
  int32_t a = (int32_t)a64;                                            /* Q28 */
  int32_t beta = sat32(((smul64(A, B) + smul64(C, Dr)) >> 28) - L->z[0], &sat); /* Q16 mm */
  int64_t c32 = smul64(B, B) + smul64(Dr, Dr) + smul64(L->z[0], L->z[0]) -
                p->d.re2_mm2_q32;                                      /* Q32 mm² */
  int32_t c12 = sat32(c32 >> 20, &sat);                                /* Q12 mm² */
  if (sat)
    return D6FIX_ERR_SINGULAR;
  int64_t disc = smul64(beta, beta) - ((smul64(a, c12)) >> 8);     /* Q32 mm² */
  if (disc < 0)
    return D6FIX_ERR_UNREACHABLE;
  int64_t num = -((int64_t)beta + sqrt_approx((uint64_t)disc));        /* Q16 mm */
  /* a ∈ [2^28, 2^31): 2^59/a is an int32; z = num·2^28/a (shift 59 − 28) */
  int32_t z = mul_rcp(sat32(num, &sat), rcp_fixed(a, 59), 31, &sat); /* lower root */
  if (sat)
    return D6FIX_ERR_SINGULAR;
  L->x0 = sat32(((smul64(A, z)) >> 28) + B, &sat);
  L->y0 = sat32(((smul64(C, z)) >> 28) + D, &sat);
  L->z0 = z;
  /* A real solution lies within t + rf + re < 480 mm of the base centre; a
   * point beyond 1024 mm (2^26 in Q16) can only come from saturated inputs.
   * The bound keeps the wrench's rod vectors and denominators in range. */
  if (sat || out_of(L->x0, 1 << 26) || out_of(L->y0, 1 << 26) || out_of(z, 1 << 26))
    return D6FIX_ERR_SINGULAR;
  return D6FIX_OK;
}

static void legs_to_pose(const d6fix_params_t *p, const d6fix_legs_t *L, d6q_mm_t pos[3]) {
  pos[0] = -L->y0;
  pos[1] = L->x0;
  pos[2] = p->z_offset_mm - L->z0;
}

d6fix_status_t d6fix_fk(const d6fix_params_t *p, const d6q_bam_t theta[D6FIX_JOINTS],
                        d6q_mm_t pos_mm[3], d6q_bam_t rpy[3], d6q_trig_t R[3][3]) {
  if (!p || !theta || !pos_mm || !rpy || !R)
    return D6FIX_ERR_INPUT;
  d6fix_legs_t L;
  d6fix_status_t st = translation(p, theta, &L);
  if (st != D6FIX_OK)
    return st;
  legs_to_pose(p, &L, pos_mm);
  rotation(theta, R, rpy);
  return D6FIX_OK;
}

/// Clamp of the rod-force factor h (Q24 N/mm): 2^28 = 16 N/mm.
#define H_MAX ((int32_t)1 << 28)

/// h = 1000·τ/den in Q24 N/mm (τ Q24 N·m, den Q12 mm²: 1000·τ·2^12/den),
/// clamped to ±H_MAX (flagged). With r = 2^47/|den| (rcp_fixed, E = 47) and
/// the factor 1000/1024 folded into r: h = (τ·r') >> 25. |den| below 2^16
/// (16 mm², against rf·re ≈ 4800 mm² at rest: the rod within 0.2° of the
/// crank's tangent normal) is treated as singular: clamp by the sign, flagged.
static int32_t rod_factor(int32_t tau, int32_t den, int *sat) {
  uint32_t ad = den < 0 ? 0u - (uint32_t)den : (uint32_t)den;
  if (tau == 0)
    return 0;
  if (ad < (1u << 16)) {
    *sat = 1;
    return ((tau < 0) != (den < 0)) ? -H_MAX : H_MAX;
  }
  int32_t r = rcp_fixed((int32_t)ad, 47); /* ≤ 2^31 − 1, ≥ 2^21 for ad < 2^26 */
  r -= 3 * (r >> 7);                      /* ·1000/1024 */
  if (den < 0)
    r = -r;
  int64_t P = smul64(tau, r);
  if (P > ((int64_t)H_MAX << 25)) {
    *sat = 1;
    return H_MAX;
  }
  if (P < -((int64_t)H_MAX << 25)) {
    *sat = 1;
    return -H_MAX;
  }
  return (int32_t)(P >> 25);
}

/// FK, torques and wrench; theta already in out->theta.
static d6fix_status_t pipeline(const d6fix_params_t *p, d6fix_state_t *out) {
  d6fix_legs_t L;
  d6fix_status_t st = translation(p, out->theta, &L);
  if (st != D6FIX_OK)
    return st;
  legs_to_pose(p, &L, out->pos_mm);
  rotation(out->theta, out->R, out->rpy);
  for (int i = 0; i < D6FIX_JOINTS; ++i) /* Q24 N·m = (Q24 N·m/turn · turn·2^32) >> 32 */
    out->tau_nm[i] = (d6q_nm_t)((smul64(p->k_turn[i], out->theta[i])) >> 32);
  /* Rod vectors d_i = P − E_i in the sensor frame (x = −y0, y = x0, z = −z0),
   * elbows E_i = (cos φ_i·r_i, sin φ_i·r_i, rf·sin θ'_i), φ = 0, 120°, 240°;
   * rad_i = component of d_i along leg i's radial direction. */
  const int32_t px = -L.y0, py = L.x0, pz = -L.z0;
  int32_t d[3][3], rad[3];
  d[0][0] = px - L.r[0];
  d[0][1] = py;
  d[1][0] = px + (L.r[1] >> 1);
  d[1][1] = py - mulq(L.r[1], SQRT3_2_Q30, Q30);
  d[2][0] = px + (L.r[2] >> 1);
  d[2][1] = py + mulq(L.r[2], SQRT3_2_Q30, Q30);
  for (int i = 0; i < 3; ++i)
    d[i][2] = pz + L.z[i];
  rad[0] = d[0][0];
  rad[1] = mulq(d[1][1], SQRT3_2_Q30, Q30) - (d[1][0] >> 1);
  rad[2] = -mulq(d[2][1], SQRT3_2_Q30, Q30) - (d[2][0] >> 1);
  int sat = 0;
  int64_t F[3] = {0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    /* Rod force of leg i: τ_i·d_i/den_i, den_i = rf·(sin θ'·rad − cos θ'·d_z) (the
     * SDK's Fa_mag·unit vector with the rod length cancelled), Q12 mm². The factor
     * h = 1000·τ/den is in Q24 N/mm. Near the rod–crank singularity (den → 0) h
     * is clamped to ±2^28 (16 N/mm; |h·d| ≤ 4000 N per leg with |d| ≤ 250 mm)
     * and flagged, so F, Rᵀ·F (≤ √3·12000 N) and Rᵀ·M (|τ| < 64 N·m for any
     * k_turn, θ) fit their formats without further checks. */
    int32_t w = (int32_t)((smul64(L.s[i], rad[i]) - smul64(L.c[i], d[i][2])) >> 30);
    int32_t den = mulq(p->rf_mm, w, 20);
    const int32_t nh = -rod_factor(out->tau_nm[i], den, &sat); /* F = −Σ h·d */
    F[0] += smul64(nh, d[i][0]);
    F[1] += smul64(nh, d[i][1]);
    F[2] += smul64(nh, d[i][2]);
  }
  const int32_t Fs[3] = {(int32_t)(F[0] >> 24), (int32_t)(F[1] >> 24), (int32_t)(F[2] >> 24)};
  const int32_t *M = &out->tau_nm[3];
  for (int j = 0; j < 3; ++j) { /* F_T = Rᵀ·F, M_T = Rᵀ·M */
    int64_t fj = smul64(out->R[0][j], Fs[0]) + smul64(out->R[1][j], Fs[1]) +
                 smul64(out->R[2][j], Fs[2]);
    int64_t mj = smul64(out->R[0][j], M[0]) + smul64(out->R[1][j], M[1]) +
                 smul64(out->R[2][j], M[2]);
    out->force_n[j] = (int32_t)(fj >> 30);
    out->moment_nm[j] = (int32_t)(mj >> 30);
  }
  return sat ? D6FIX_ERR_SINGULAR : D6FIX_OK;
}

d6fix_status_t d6fix_from_theta(const d6fix_params_t *p, const d6q_bam_t theta[D6FIX_JOINTS],
                                d6fix_state_t *out) {
  if (!p || !theta || !out)
    return D6FIX_ERR_INPUT;
  for (int i = 0; i < D6FIX_JOINTS; ++i)
    out->theta[i] = theta[i];
  return pipeline(p, out);
}

d6fix_status_t d6fix_update(const d6fix_params_t *p, const uint16_t raw[D6FIX_JOINTS],
                            const uint16_t zero[D6FIX_JOINTS], d6fix_state_t *out) {
  if (!p || !raw || !zero || !out)
    return D6FIX_ERR_INPUT;
  uint32_t bad = 0;
  for (int i = 0; i < D6FIX_JOINTS; ++i)
    bad |= (uint32_t)raw[i] | zero[i];
  if (bad > 16383u)
    return D6FIX_ERR_INPUT;
  uint32_t out_of_range = 0;
  for (int i = 0; i < D6FIX_JOINTS; ++i) {
    int32_t d = (((int32_t)raw[i] - (int32_t)zero[i] + 8192) & 0x3FFF) - 8192;
    d *= p->joint_sign[i];
    out->counts[i] = (int16_t)d;
    out->theta[i] = bam_from_counts(d); /* |d| ≤ 8192 */
    /* min ≤ d ≤ max as one unsigned compare */
    out_of_range |= (uint32_t)(d - p->count_min[i]) > (uint32_t)(p->count_max[i] - p->count_min[i]);
  }
  if (out_of_range)
    return D6FIX_ERR_OUT_OF_RANGE;
  return pipeline(p, out);
}

/* ------------------------------------------------------------------ wire */

/// round(v / 2^sh), ties toward +∞.
static int64_t rshift_round(int64_t v, int sh) { return (v + ((int64_t)1 << (sh - 1))) >> sh; }

/// Clamp to int16 (one SSAT on ARMv7-M), flag when clamped.
static int16_t to_i16(int32_t v, uint16_t bit, uint16_t *mask) {
  int32_t c = v < INT16_MIN ? INT16_MIN : v > INT16_MAX ? INT16_MAX : v;
  if (c != v)
    *mask |= bit;
  return (int16_t)c;
}

/* Scale factors, derived from the wire LSBs of can/d6_can.h (the one place
 * they are defined). Each is v·M / 2^sh rounded, with M an int32 and every
 * product int32×int32 → int64; each shifted result fits int32 for any input
 * (|v|·M/2^sh < 2^31), so the clamp to int16 is a plain int32 compare.
 *   pos (Q16 mm → LSB nm), force (Q16 N → LSB µN): M = 10^6·2^16/LSB, sh 32
 *   moment (Q24 N·m → LSB nN·m):                 M = 10^9·2^8/LSB,  sh 32
 *   rpy (BAM → LSB nrad): M = round(2π·(10^9/LSB)·2^14),            sh 46
 * (2π·2^40 = 6908435304715.27). The checks below fail to compile when an LSB
 * does not give an exact integer M (or M ≥ 2^31, or z's offset is not a
 * whole number of position LSBs). */
#define WIRE_POS_M ((int64_t)1000000 * 65536 / D6_CAN_POSITION_LSB_NM)
#define WIRE_FORCE_M ((int64_t)1000000 * 65536 / D6_CAN_FORCE_LSB_UN)
#define WIRE_MOMENT_M ((int64_t)1000000000 * 256 / D6_CAN_MOMENT_LSB_NNM)
#define WIRE_RPY_Q (1000000000 / D6_CAN_ORIENTATION_LSB_NRAD)
#define WIRE_RPY_M ((INT64_C(6908435304715) * WIRE_RPY_Q + ((int64_t)1 << 25)) >> 26)
#define WIRE_Z_OFFSET_LSB ((int32_t)((int64_t)D6_CAN_POSITION_Z_OFFSET_UM * 1000 / D6_CAN_POSITION_LSB_NM))
#define WIRE_CHECK(name, cond) typedef char wire_check_##name[(cond) ? 1 : -1]
WIRE_CHECK(pos, WIRE_POS_M * D6_CAN_POSITION_LSB_NM == (int64_t)1000000 * 65536 && WIRE_POS_M <= INT32_MAX);
WIRE_CHECK(force, WIRE_FORCE_M * D6_CAN_FORCE_LSB_UN == (int64_t)1000000 * 65536 && WIRE_FORCE_M <= INT32_MAX);
WIRE_CHECK(moment, WIRE_MOMENT_M * D6_CAN_MOMENT_LSB_NNM == (int64_t)1000000000 * 256 && WIRE_MOMENT_M <= INT32_MAX);
WIRE_CHECK(rpy, WIRE_RPY_Q * D6_CAN_ORIENTATION_LSB_NRAD == 1000000000 && WIRE_RPY_M <= INT32_MAX);
WIRE_CHECK(z, (int64_t)WIRE_Z_OFFSET_LSB * D6_CAN_POSITION_LSB_NM == (int64_t)D6_CAN_POSITION_Z_OFFSET_UM * 1000);

static int32_t wire_scale(int32_t v, int32_t m, int sh) { return (int32_t)rshift_round(smul64(v, m), sh); }
#define wire_len(v) wire_scale((v), (int32_t)WIRE_POS_M, 32)
#define wire_force(v) wire_scale((v), (int32_t)WIRE_FORCE_M, 32)
#define wire_moment(v) wire_scale((v), (int32_t)WIRE_MOMENT_M, 32)
#define wire_rpy(v) wire_scale((v), (int32_t)WIRE_RPY_M, 46)

uint16_t d6fix_to_wire(const d6fix_state_t *s, d6fix_wire_t *w) {
  uint16_t m = 0;
  w->pos_lsb[0] = to_i16(wire_len(s->pos_mm[0]), D6FIX_SAT_POS(0), &m);
  w->pos_lsb[1] = to_i16(wire_len(s->pos_mm[1]), D6FIX_SAT_POS(1), &m);
  w->pos_lsb[2] = to_i16(wire_len(s->pos_mm[2]) - WIRE_Z_OFFSET_LSB, D6FIX_SAT_POS(2), &m);
  w->rpy_lsb[0] = to_i16(wire_rpy(s->rpy[0]), D6FIX_SAT_RPY(0), &m);
  w->rpy_lsb[1] = to_i16(wire_rpy(s->rpy[1]), D6FIX_SAT_RPY(1), &m);
  w->rpy_lsb[2] = to_i16(wire_rpy(s->rpy[2]), D6FIX_SAT_RPY(2), &m);
  w->force_lsb[0] = to_i16(wire_force(s->force_n[0]), D6FIX_SAT_FORCE(0), &m);
  w->force_lsb[1] = to_i16(wire_force(s->force_n[1]), D6FIX_SAT_FORCE(1), &m);
  w->force_lsb[2] = to_i16(wire_force(s->force_n[2]), D6FIX_SAT_FORCE(2), &m);
  w->moment_lsb[0] = to_i16(wire_moment(s->moment_nm[0]), D6FIX_SAT_MOMENT(0), &m);
  w->moment_lsb[1] = to_i16(wire_moment(s->moment_nm[1]), D6FIX_SAT_MOMENT(1), &m);
  w->moment_lsb[2] = to_i16(wire_moment(s->moment_nm[2]), D6FIX_SAT_MOMENT(2), &m);
  w->sat_mask = m;
  return m;
}

const char *d6fix_status_str(d6fix_status_t s) {
  switch (s) {
  case D6FIX_OK:
    return "ok";
  case D6FIX_ERR_INPUT:
    return "invalid input";
  case D6FIX_ERR_OUT_OF_RANGE:
    return "joint angle out of range";
  case D6FIX_ERR_UNREACHABLE:
    return "unreachable (no kinematic solution)";
  case D6FIX_ERR_SINGULAR:
    return "singular or saturated";
  case D6FIX_ERR_PARAM:
    return "invalid parameters";
  }
  return "unknown status";
}

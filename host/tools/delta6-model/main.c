/// @file main.c
/// delta6-model: runs the Delta6 kinematic/wrench model on stdin, one sample
/// per line, one output line per input line (see --help and README.md).
///
/// Structure: a mode table (fk, ik, wrench, inverse-wrench) says how many
/// numbers a line carries in and out; a backend table holds the functions
/// that compute them. The double-precision model is the only backend today;
/// another one (e.g. a fixed-point pipeline behind `--fixed`) is one more
/// entry in d6cli_backends and one more option in parse_args.
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "d6fix/d6fix_params.h"
#include "delta6/delta6.h"
#include "line.h"

#define D6CLI_MAX_IN 6
#define D6CLI_MAX_OUT 12

typedef enum { MODE_FK, MODE_IK, MODE_WRENCH, MODE_INVERSE_WRENCH, MODE_COUNT } d6cli_mode_t;

typedef struct {
  d6_params_t params;
  int check_range;       ///< --check-range: reject θ outside the joint range
  int warm_start;        ///< --warm: inverse-wrench starts from the previous solution
  int have_prev;         ///< a previous solution exists (warm start)
  double prev_theta[D6_JOINTS];
} d6cli_ctx_t;

/// One computation: n_in numbers in, n_out numbers out, a d6 status back.
typedef d6_status_t (*d6cli_op_fn)(d6cli_ctx_t *ctx, const double *in, double *out);

typedef struct {
  const char *name;
  d6cli_op_fn op[MODE_COUNT];
} d6cli_backend_t;

typedef struct {
  const char *name;
  int n_in, n_out;
  const char *in_desc, *out_desc;
} d6cli_mode_info_t;

static const d6cli_mode_info_t d6cli_modes[MODE_COUNT] = {
    {"fk", 6, 6, "theta1..theta6 [rad]", "x y z [m] roll pitch yaw [rad]"},
    {"ik", 6, 6, "x y z [m] roll pitch yaw [rad]", "theta1..theta6 [rad]"},
    {"wrench", 6, 6, "theta1..theta6 [rad]", "Fx Fy Fz [N] Mx My Mz [N m] (TCP frame)"},
    {"inverse-wrench", 6, 12, "Fx Fy Fz [N] Mx My Mz [N m] (TCP frame)",
     "theta1..theta6 [rad] x y z [m] roll pitch yaw [rad]"},
};

/* --- double-precision backend -------------------------------------------- */

static d6_status_t dbl_fk(d6cli_ctx_t *ctx, const double *in, double *out) {
  if (ctx->check_range) {
    const d6_status_t s = d6_check_range(&ctx->params, in);
    if (s != D6_OK) {
      return s;
    }
  }
  return d6_fk(&ctx->params, in, out);
}

static d6_status_t dbl_ik(d6cli_ctx_t *ctx, const double *in, double *out) {
  const d6_status_t s = d6_ik(&ctx->params, in, out);
  if (s == D6_OK && ctx->check_range) {
    return d6_check_range(&ctx->params, out);
  }
  return s;
}

static d6_status_t dbl_wrench(d6cli_ctx_t *ctx, const double *in, double *out) {
  if (ctx->check_range) {
    const d6_status_t s = d6_check_range(&ctx->params, in);
    if (s != D6_OK) {
      return s;
    }
  }
  return d6_wrench(&ctx->params, in, out, NULL);
}

static d6_status_t dbl_inverse_wrench(d6cli_ctx_t *ctx, const double *in, double *out) {
  const double *guess = (ctx->warm_start && ctx->have_prev) ? ctx->prev_theta : NULL;
  const d6_status_t s = d6_inverse_wrench(&ctx->params, in, guess, NULL, out, out + 6, NULL);
  if (s == D6_OK) {
    memcpy(ctx->prev_theta, out, sizeof ctx->prev_theta);
    ctx->have_prev = 1;
  }
  return s;
}

/* --- fixed-point backend (common/d6fix, --fixed) ---------------------------- */

/// Runs the firmware's pipeline on θ: quantised to signed SDK counts
/// (round(θ·16383/2π)), turned into raw 14-bit encoder counts with zero
/// offsets of 0 (so negative angles wrap around), then d6fix_update, which
/// always applies the joint range. Results converted back to SI.
static d6_status_t fix_update(d6cli_ctx_t *ctx, const double *in, d6fix_state_t *st) {
  d6fix_params_t fp;
  if (d6fix_params_from_d6(&ctx->params, &fp) != D6FIX_OK) {
    return D6_ERR_PARAM;
  }
  int16_t counts[D6_JOINTS];
  uint16_t zero[D6_JOINTS] = {0, 0, 0, 0, 0, 0}, raw[D6_JOINTS];
  if (d6fix_counts_from_theta(in, counts)) {
    return D6_ERR_OUT_OF_RANGE;
  }
  d6fix_raw_from_counts(&fp, counts, zero, raw);
  switch (d6fix_update(&fp, raw, zero, st)) {
  case D6FIX_OK:
    return D6_OK;
  case D6FIX_ERR_OUT_OF_RANGE:
    return D6_ERR_OUT_OF_RANGE;
  case D6FIX_ERR_UNREACHABLE:
    return D6_ERR_UNREACHABLE;
  case D6FIX_ERR_SINGULAR:
    return D6_ERR_SINGULAR;
  default:
    return D6_ERR_PARAM;
  }
}

static d6_status_t fix_fk(d6cli_ctx_t *ctx, const double *in, double *out) {
  d6fix_state_t st;
  const d6_status_t s = fix_update(ctx, in, &st);
  if (s == D6_OK) {
    for (int i = 0; i < 3; ++i) {
      out[i] = d6fix_mm_to_m(st.pos_mm[i]);
      out[3 + i] = d6fix_bam_to_rad(st.rpy[i]);
    }
  }
  return s;
}

static d6_status_t fix_wrench(d6cli_ctx_t *ctx, const double *in, double *out) {
  d6fix_state_t st;
  const d6_status_t s = fix_update(ctx, in, &st);
  if (s == D6_OK) {
    for (int i = 0; i < 3; ++i) {
      out[i] = d6fix_n_to_n(st.force_n[i]);
      out[3 + i] = d6fix_nm_to_nm(st.moment_nm[i]);
    }
  }
  return s;
}

static const d6cli_backend_t d6cli_backends[] = {
    {"double", {dbl_fk, dbl_ik, dbl_wrench, dbl_inverse_wrench}},
    {"fixed", {fix_fk, NULL, fix_wrench, NULL}},
};

/* --- I/O ------------------------------------------------------------------ */

static void usage(FILE *f) {
  fprintf(f,
          "usage: delta6-model MODE [--variant NAME] [--check-range] [--warm]\n"
          "       delta6-model --help\n"
          "\n"
          "The Delta6 sensor's kinematic and wrench model (common/delta6, the public\n"
          "Delta6 SDK's model in double precision) as a filter: reads samples from\n"
          "stdin, one per line as whitespace-separated numbers, and writes one line per\n"
          "input line to stdout, numbers printed with %%.17g.\n"
          "\n"
          "MODE (input -> output):\n");
  for (int m = 0; m < MODE_COUNT; ++m) {
    fprintf(f, "  %-15s %s -> %s\n", d6cli_modes[m].name, d6cli_modes[m].in_desc,
            d6cli_modes[m].out_desc);
  }
  fprintf(f,
          "\n"
          "  theta are the SDK's joint angles (encoder differences from the neutral\n"
          "  pose, direction signs applied); the pose is the TCP in the sensor base\n"
          "  frame, intrinsic XYZ Euler angles; the wrench is the external wrench on\n"
          "  the TCP, expressed in the TCP frame. inverse-wrench solves wrench(theta) = W\n"
          "  by Newton's method (cold start from theta = 0 on every line unless --warm).\n"
          "\n"
          "Options:\n"
          "  --variant NAME   spring variant: original (default) or\n"
          "                   double-springs-roll-pitch (2 k_s on joints 4 and 5)\n"
          "  --check-range    fk, wrench: reject theta outside the joint range\n"
          "                   (|theta_i| <= %.1f rad); ik: reject solutions outside it.\n"
          "                   inverse-wrench always rejects solutions outside it.\n"
          "  --warm           inverse-wrench: start each solve from the previous\n"
          "                   line's solution (cold start after an error line)\n"
          "  --fixed          fk, wrench: run the firmware's fixed-point pipeline\n"
          "                   (common/d6fix) instead: theta quantised to encoder\n"
          "                   counts (round(theta*16383/2pi)), always range-checked\n"
          "  --help           this text\n"
          "\n"
          "Lines: a line with exactly 6 finite numbers is a sample. A blank line (only\n"
          "spaces/tabs) gives a blank output line, not an error. Any other line gives\n"
          "the output line `error REASON`, REASON one of: malformed (not a number),\n"
          "count (not 6 numbers), too-long (over %d bytes), nul (a NUL byte), non-finite (nan/inf, or a\n"
          "result that overflows), unreachable, out-of-range, not-converged, singular;\n"
          "plus a message with the line number on stderr. Output lines stay aligned\n"
          "with input lines.\n"
          "\n"
          "Exit status: 0 all lines computed, 1 at least one error line, 2 bad usage.\n",
          D6_THETA_LIMIT_RAD, D6CLI_LINE_MAX);
}

static int run(d6cli_ctx_t *ctx, const d6cli_backend_t *be, d6cli_mode_t mode) {
  const d6cli_mode_info_t *mi = &d6cli_modes[mode];
  char line[D6CLI_LINE_MAX + 1];
  long lineno = 0;
  int failed = 0;
  size_t len = 0;
  int too_long = 0;
  while (d6cli_read_line(stdin, line, sizeof line, &len, &too_long)) {
    ++lineno;
    if (too_long) {
      printf("error too-long\n");
      fprintf(stderr, "delta6-model: line %ld: longer than %d bytes\n", lineno, D6CLI_LINE_MAX);
      failed = 1;
      ctx->have_prev = 0;
      continue;
    }
    double in[D6CLI_MAX_IN], out[D6CLI_MAX_OUT];
    int n = 0;
    const d6cli_line_kind_t kind = d6cli_parse_line(line, len, in, D6CLI_MAX_IN, &n);
    if (kind == D6CLI_LINE_BLANK) {
      printf("\n");
      continue;
    }
    const char *reason = NULL;
    char detail[128];
    detail[0] = '\0';
    if (kind == D6CLI_LINE_NUL) {
      reason = "nul";
      snprintf(detail, sizeof detail, "a NUL byte in the line");
    } else if (kind == D6CLI_LINE_MALFORMED) {
      reason = "malformed";
      snprintf(detail, sizeof detail, "not a number");
    } else if (n != mi->n_in) {
      reason = "count";
      snprintf(detail, sizeof detail, "expected %d numbers, got %d", mi->n_in, n);
    } else if (kind == D6CLI_LINE_NONFINITE) {
      reason = "non-finite";
      snprintf(detail, sizeof detail, "nan or inf in input");
    } else {
      const d6_status_t s = be->op[mode](ctx, in, out);
      if (s != D6_OK) {
        reason = d6_status_str(s);
        snprintf(detail, sizeof detail, "%s: %s", mi->name, reason);
      }
    }
    if (reason != NULL) {
      printf("error %s\n", reason);
      fprintf(stderr, "delta6-model: line %ld: %s\n", lineno, detail);
      failed = 1;
      ctx->have_prev = 0;
      continue;
    }
    for (int i = 0; i < mi->n_out; ++i) {
      printf(i == 0 ? "%.17g" : " %.17g", out[i]);
    }
    printf("\n");
  }
  if (ferror(stdin)) {
    fprintf(stderr, "delta6-model: read error on stdin\n");
    return 1;
  }
  if (fflush(stdout) != 0) {
    fprintf(stderr, "delta6-model: write error on stdout\n");
    return 1;
  }
  return failed ? 1 : 0;
}

int main(int argc, char **argv) {
  d6cli_ctx_t ctx;
  memset(&ctx, 0, sizeof ctx);
  d6_params_default(&ctx.params);
  const d6cli_backend_t *backend = &d6cli_backends[0];
  int mode = -1;
  for (int i = 1; i < argc; ++i) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      usage(stdout);
      return 0;
    } else if (strcmp(a, "--variant") == 0 || strncmp(a, "--variant=", 10) == 0) {
      const char *name = NULL;
      if (a[9] == '=') {
        name = a + 10;
      } else if (i + 1 < argc) {
        name = argv[++i];
      }
      if (name == NULL || d6_variant_from_name(name, &ctx.params.variant) != D6_OK) {
        fprintf(stderr, "delta6-model: --variant needs original or double-springs-roll-pitch\n");
        return 2;
      }
    } else if (strcmp(a, "--check-range") == 0) {
      ctx.check_range = 1;
    } else if (strcmp(a, "--warm") == 0) {
      ctx.warm_start = 1;
    } else if (strcmp(a, "--fixed") == 0) {
      backend = &d6cli_backends[1];
    } else if (a[0] == '-' && a[1] != '\0') {
      fprintf(stderr, "delta6-model: unknown option %s (see --help)\n", a);
      return 2;
    } else if (mode < 0) {
      for (int m = 0; m < MODE_COUNT; ++m) {
        if (strcmp(a, d6cli_modes[m].name) == 0) {
          mode = m;
        }
      }
      if (mode < 0) {
        fprintf(stderr, "delta6-model: unknown mode %s (see --help)\n", a);
        return 2;
      }
    } else {
      fprintf(stderr, "delta6-model: more than one mode given (see --help)\n");
      return 2;
    }
  }
  if (mode < 0) {
    usage(stderr);
    return 2;
  }
  if (backend->op[mode] == NULL) {
    fprintf(stderr, "delta6-model: --fixed supports the modes fk and wrench only\n");
    return 2;
  }
  return run(&ctx, backend, (d6cli_mode_t)mode);
}

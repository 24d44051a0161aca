/// @file d6fix_errbudget_main.c
/// Prints the error maxima of d6fix against delta6 over the joint range
/// (errbudget.h), both spring variants, as `name: value unit` lines.
/// Usage: d6fix-errbudget [N_RANDOM]   (default 200000 per variant)
#include <stdio.h>
#include <stdlib.h>

#include "errbudget.h"

static double mx(double a, double b) { return a > b ? a : b; }

int main(int argc, char **argv) {
  long n = argc > 1 ? strtol(argv[1], NULL, 10) : 200000;
  d6fix_err_t e[2];
  for (int v = 0; v < 2; ++v) {
    if (d6fix_errbudget((d6_variant_t)v, n, 2026 + (uint64_t)v, &e[v]) != 0) {
      fprintf(stderr, "d6fix-errbudget: parameters do not convert\n");
      return 1;
    }
    if (e[v].mismatches) {
      fprintf(stderr, "d6fix-errbudget: %ld status mismatches\n", e[v].mismatches);
      return 1;
    }
  }
  long samples = e[0].samples + e[1].samples;
  printf("d6fix_err_pos_um: %.4f um (max over %ld samples, both variants; budget 5)\n",
         mx(e[0].pos_um, e[1].pos_um), samples);
  printf("d6fix_err_rot_mrad: %.5f mrad (max over %ld samples; budget 0.1)\n",
         mx(e[0].rot_mrad, e[1].rot_mrad), samples);
  printf("d6fix_err_force_n: %.6f N (max over %ld samples; budget 0.02)\n",
         mx(e[0].force_n, e[1].force_n), samples);
  printf("d6fix_err_moment_mnm: %.5f mN·m (max over %ld samples; budget 0.5)\n",
         mx(e[0].moment_mnm, e[1].moment_mnm), samples);
  printf("d6fix_wire_err_pos_um: %.3f um (wire values, unsaturated fields)\n", mx(e[0].wpos_um, e[1].wpos_um));
  printf("d6fix_wire_err_rot_mrad: %.4f mrad\n", mx(e[0].wrot_mrad, e[1].wrot_mrad));
  printf("d6fix_wire_err_force_n: %.5f N\n", mx(e[0].wforce_n, e[1].wforce_n));
  printf("d6fix_wire_err_moment_mnm: %.4f mN·m\n", mx(e[0].wmoment_mnm, e[1].wmoment_mnm));
  printf("d6fix_wire_saturated_pct: %.2f %% (samples with a clamped wire field)\n",
         100.0 * (double)(e[0].saturated + e[1].saturated) / (double)samples);
  return 0;
}

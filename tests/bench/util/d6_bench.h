#ifndef D6_BENCH_H
#define D6_BENCH_H
/// Timing helper for `make bench`. Each figure is the median over `repeats`
/// batches of `batch` calls, so one noisy batch on a 2-core machine does not
/// move it. Output format, one figure per line: `name: value unit`.
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/// A benchmarked operation: called `batch` times per timed batch.
typedef void (*d6_bench_fn)(void *ctx);

/// Monotonic clock, nanoseconds.
int64_t d6_bench_now_ns(void);

/// Median over `repeats` batches of the per-call time in ns.
double d6_bench_median_ns(d6_bench_fn fn, void *ctx, int batch, int repeats);

/// Median of `n` samples (sorts `v` in place).
double d6_bench_median(double *v, int n);

/// Prints `name: value unit (median of R batches of B calls)` on stdout.
void d6_bench_report(const char *name, double value, const char *unit, int batch, int repeats);

/// Keeps the optimiser from discarding a result.
void d6_bench_sink(double v);

#ifdef __cplusplus
}
#endif
#endif

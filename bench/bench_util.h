/* bench_util.h - what both benchmarks need: a monotonic clock and the quartiles of a set
 * of timings (sorted in place). Header-only: each benchmark is one translation unit. */
#ifndef DDH_BENCH_UTIL_H
#define DDH_BENCH_UTIL_H
#include <stdlib.h>
#include <time.h>

static inline double bench_now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline int bench_cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* sorts t[0..n-1]; q[0] first quartile, q[1] median, q[2] third quartile, q[3] minimum */
static inline void bench_quartiles(double *t, int n, double q[4]) {
  qsort(t, (size_t)n, sizeof *t, bench_cmp);
  q[0] = t[n / 4];
  q[1] = t[n / 2];
  q[2] = t[(3 * n) / 4];
  q[3] = t[0];
}
#endif

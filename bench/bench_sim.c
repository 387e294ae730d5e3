/* bench_sim.c - `make bench`: the wall time of one full scenario run, repeated, as a
 * median with quartiles; solver work per run; memory. Benchmarks print figures; they
 * never pass or fail on time. */
#define _POSIX_C_SOURCE 200809L
#include "bench_util.h"
#include "ddh/ddh.h"

#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <time.h>

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : "models/prototype2.yaml";
  int runs = argc > 2 ? atoi(argv[2]) : 200;
  double rtol = argc > 3 ? atof(argv[3]) : 1e-6;
  if (runs < 5) {
    runs = 5;
  }
  ddh_error err = {0};
  double t0 = bench_now_s();
  ddh_model *m = NULL;
  if (ddh_model_load(path, NULL, 0, &m, &err)) {
    fprintf(stderr, "bench: %s\n", err.msg);
    return 1;
  }
  double t_load = bench_now_s() - t0;
  ddh_data *d = NULL;
  if (ddh_data_create(m, &d, &err)) {
    fprintf(stderr, "bench: %s\n", err.msg);
    return 1;
  }
  ddh_run_opts o = {.rtol = rtol};
  double *t = malloc((size_t)runs * sizeof *t);
  ddh_solver_stats s = {0};
  for (int i = 0; i < runs + 3; i++) {
    double a = bench_now_s();
    if (ddh_simulate(m, d, &o, NULL, NULL, &err)) {
      fprintf(stderr, "bench: %s\n", err.msg);
      return 1;
    }
    double b = bench_now_s() - a;
    if (i >= 3) { /* the first runs warm the caches */
      t[i - 3] = b;
    }
  }
  ddh_solver_stats_get(d, &s);
  double q[4];
  bench_quartiles(t, runs, q);
  double med = q[1], q1 = q[0], q3 = q[2];
  double dur = ddh_model_duration(m);
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  printf("ddh bench: %s, %.4g s scenario, rtol %.0e, %d runs\n", path, dur, rtol, runs);
  printf("  model load+compile  %.2f ms\n", 1e3 * t_load);
  printf("  wall per run        median %.3f ms  (q1 %.3f, q3 %.3f, min %.3f)\n", 1e3 * med,
         1e3 * q1, 1e3 * q3, 1e3 * q[3]);
  printf("  real-time factor    %.0fx (median)\n", dur / med);
  printf("  per run             %ld steps, %ld RHS evaluations (+%ld for Jacobians), %ld "
         "Jacobians\n",
         s.steps, s.rhs_evals, s.lin_rhs_evals, s.jac_evals);
  printf("  time per step       %.2f us\n", 1e6 * med / (double)s.steps);
  printf("  peak memory (RSS)   %.1f MB\n", (double)ru.ru_maxrss / 1024.0);
  free(t);
  ddh_data_free(d);
  ddh_model_free(m);
  return 0;
}

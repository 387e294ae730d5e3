/* bench_sim.c - `make bench`: the wall time of one full scenario run, repeated, as a
 * median with quartiles; solver work per run; memory. Benchmarks print figures; they
 * never pass or fail on time. */
#define _POSIX_C_SOURCE 200809L
#include "bench_util.h"
#include "ddh/ddh.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* The wall times of `runs` runs of a model (after `warm` runs that warm the caches) as
 * quartiles q[4] (q1, median, q3, min) [s]; its load+compile time, solver statistics,
 * structure and scenario duration. */
typedef struct bench_result {
  double q[4], t_load, duration;
  ddh_solver_stats s;
  ddh_structure js;
} bench_result;

static int median_run(const char *path, int runs, int warm, double rtol, bench_result *r) {
  ddh_error err = {0};
  double t0 = bench_now_s();
  ddh_model *m = NULL;
  if (ddh_model_load(path, NULL, 0, &m, &err)) {
    fprintf(stderr, "bench: %s\n", err.msg);
    return 1;
  }
  r->t_load = bench_now_s() - t0;
  r->js = ddh_model_structure(m);
  r->duration = ddh_model_duration(m);
  ddh_data *d = NULL;
  if (ddh_data_create(m, &d, &err)) {
    fprintf(stderr, "bench: %s\n", err.msg);
    return 1;
  }
  ddh_run_opts o = {.rtol = rtol};
  double *t = malloc((size_t)runs * sizeof *t);
  for (int i = 0; i < runs + warm; i++) {
    double a = bench_now_s();
    if (ddh_simulate(m, d, &o, NULL, NULL, &err)) {
      fprintf(stderr, "bench: %s\n", err.msg);
      return 1;
    }
    if (i >= warm) {
      t[i - warm] = bench_now_s() - a;
    }
  }
  ddh_solver_stats_get(d, &r->s);
  bench_quartiles(t, runs, r->q);
  free(t);
  ddh_data_free(d);
  ddh_model_free(m);
  return 0;
}

/* --zones PATTERN [RTOL] [RUNS]: how the cost grows with the number of independent units
 * (PATTERN has a %d for N = 1, 2, 4, 8, 16; at most RUNS runs each) */
static int zones(const char *pattern, double rtol, int runs_max) {
  static const int ns[] = {1, 2, 4, 8, 16};
  double t1 = 0;
  printf("ddh bench: cost against the number of zones (%s), rtol %.0e\n", pattern, rtol);
  printf("  %5s %6s %6s %6s %7s %9s %10s %10s\n", "zones", "states", "groups", "blocks", "steps",
         "RHS evals", "median ms", "/ (N t1)");
  for (size_t k = 0; k < sizeof ns / sizeof ns[0]; k++) {
    char path[512];
    snprintf(path, sizeof path, pattern, ns[k]);
    int runs = ns[k] <= 4 ? 60 : 20;
    runs = runs > runs_max ? runs_max : runs;
    bench_result r;
    if (median_run(path, runs, 2, rtol, &r)) {
      return 1;
    }
    double med = r.q[1];
    const ddh_solver_stats s = r.s;
    const ddh_structure js = r.js;
    if (k == 0) {
      t1 = med;
    }
    printf("  %5d %6d %6d %6d %7ld %9ld %10.3f %10.2f\n", ns[k], js.states, js.groups, js.blocks,
           s.steps, s.rhs_evals + s.lin_rhs_evals, 1e3 * med, med / (ns[k] * t1));
  }
  return 0;
}

/* --pair A B [RUNS]: what model A costs against model B (the same circuit, say, with and
 * without its thermal network): both loaded, then their runs in turns so that the host's
 * drift hits both alike; medians and their ratio */
static int pair(const char *pa, const char *pb, int runs) {
  const char *path[2] = {pa, pb};
  ddh_model *m[2] = {NULL, NULL};
  ddh_data *d[2] = {NULL, NULL};
  double *t[2] = {NULL, NULL}, q[2][4];
  ddh_solver_stats s[2];
  ddh_error err = {0};
  ddh_run_opts o = {.rtol = 1e-6};
  int rc = 1;
  for (int k = 0; k < 2; k++) {
    if (ddh_model_load(path[k], NULL, 0, &m[k], &err) || ddh_data_create(m[k], &d[k], &err)) {
      fprintf(stderr, "bench: %s\n", err.msg);
      goto done;
    }
    t[k] = malloc((size_t)runs * sizeof *t[k]);
    if (!t[k]) {
      goto done;
    }
  }
  for (int i = 0; i < runs + 3; i++) {
    for (int k = 0; k < 2; k++) {
      double a = bench_now_s();
      if (ddh_simulate(m[k], d[k], &o, NULL, NULL, &err)) {
        fprintf(stderr, "bench: %s: %s\n", path[k], err.msg);
        goto done;
      }
      if (i >= 3) {
        t[k][i - 3] = bench_now_s() - a;
      }
    }
  }
  printf("ddh bench: %s against %s, in turns, %d runs each, rtol 1e-06\n", pa, pb, runs);
  for (int k = 0; k < 2; k++) {
    ddh_solver_stats_get(d[k], &s[k]);
    bench_quartiles(t[k], runs, q[k]);
    ddh_structure js = ddh_model_structure(m[k]);
    printf("  %-44s %2d states, %5ld steps, %6ld RHS evals, median %.3f ms (q1 %.3f, q3 %.3f)\n",
           path[k], js.states, s[k].steps, s[k].rhs_evals + s[k].lin_rhs_evals, 1e3 * q[k][1],
           1e3 * q[k][0], 1e3 * q[k][2]);
  }
  printf("  ratio of the medians  %.3f (%+.1f %%)\n", q[0][1] / q[1][1],
         100.0 * (q[0][1] / q[1][1] - 1.0));
  rc = 0;
done:
  for (int k = 0; k < 2; k++) {
    free(t[k]);
    ddh_data_free(d[k]);
    ddh_model_free(m[k]);
  }
  return rc;
}

/* --netlist: load+compile of a chain of N hoses between N + 1 nodes (a tank at one end),
 * N = 1000 .. 16000: the cost per element should stay flat (loading is near-linear) */
static int netlist(void) {
  static const int ns[] = {1000, 2000, 4000, 8000, 16000};
  char path[64];
  snprintf(path, sizeof path, "/tmp/ddh-bench-netlist-%d.yaml", (int)getpid());
  printf("ddh bench: load+compile against the netlist's size (a chain of hoses)\n");
  printf("  %7s %10s %12s\n", "hoses", "median ms", "us / hose");
  for (size_t k = 0; k < sizeof ns / sizeof ns[0]; k++) {
    FILE *f = fopen(path, "w");
    if (!f) {
      return 1;
    }
    fprintf(f, "name: chain\nnodes:\n");
    for (int i = 0; i <= ns[k]; i++) {
      fprintf(f, "  n%d: {volume: 1 L, initial_pressure: 1 MPa}\n", i);
    }
    fprintf(f, "components:\n  t0: {type: tank, port: n0}\n");
    for (int i = 0; i < ns[k]; i++) {
      fprintf(f, "  h%d: {type: hose, a: n%d, b: n%d, length: 1 m, diameter: 10 mm}\n", i, i, i + 1);
    }
    fprintf(f, "scenario: {duration: 1 ms}\n");
    fclose(f);
    double t[5];
    for (int r = 0; r < 5; r++) {
      ddh_error err = {0};
      ddh_model *m = NULL;
      double a = bench_now_s();
      if (ddh_model_load(path, NULL, 0, &m, &err)) {
        fprintf(stderr, "bench: %s\n", err.msg);
        remove(path);
        return 1;
      }
      t[r] = bench_now_s() - a;
      ddh_model_free(m);
    }
    double q[4];
    bench_quartiles(t, 5, q);
    printf("  %7d %10.1f %12.1f\n", ns[k], 1e3 * q[1], 1e6 * q[1] / ns[k]);
  }
  remove(path);
  return 0;
}

static int csv_sample(void *user, double t, const double *y, int ny) {
  (void)ny;
  return ddh_csv_row(user, t, y) != DDH_OK;
}

static int no_sample(void *user, double t, const double *y, int ny) {
  (void)user, (void)t, (void)y, (void)ny;
  return 0;
}

/* --csv MODEL [EVERY] [RUNS] [FILE]: the cost of writing the time series at a fine output
 * interval against the run that samples the same outputs and writes nothing; in turns, so
 * that the machine's drift falls on both alike. FILE (default a temporary in /tmp) may be
 * /dev/null, to tell the formatting from the file system's part. Each timed run writes a
 * new file (the last run's is removed before it, untimed); replacing an existing file
 * costs what the file system takes to free the old one's blocks (ext4: milliseconds for a
 * file of 12 MB, whoever writes the new one), printed apart. */
static int csv_cost(const char *path, double every, int runs, const char *to) {
  ddh_error err = {0};
  ddh_model *m = NULL;
  ddh_data *d = NULL;
  if (ddh_model_load(path, NULL, 0, &m, &err) || ddh_data_create(m, &d, &err)) {
    fprintf(stderr, "bench: %s\n", err.msg);
    return 1;
  }
  char out[64];
  snprintf(out, sizeof out, "%s", to ? to : "");
  if (!to) {
    snprintf(out, sizeof out, "/tmp/ddh-bench-%d.csv", (int)getpid());
  }
  ddh_run_opts o = {.every = every};
  double *ts = malloc(2 * (size_t)runs * sizeof *ts), *tc = ts + runs;
  double *tr = malloc((size_t)runs * sizeof *tr);
  long rows = 0;
  for (int i = -2; i < (to ? runs : 2 * runs); i++) {
    bool replace = i >= runs; /* the second half, for a file: over the last run's */
    if (!to && !replace) {
      remove(out);
    }
    double a = bench_now_s();
    if (ddh_simulate(m, d, &o, no_sample, NULL, &err)) {
      fprintf(stderr, "bench: %s\n", err.msg);
      return 1;
    }
    double b = bench_now_s();
    ddh_csv *w = NULL;
    if (ddh_csv_open(m, out, &w, &err) || ddh_simulate(m, d, &o, csv_sample, w, &err) ||
        ddh_csv_commit(w, &err)) {
      fprintf(stderr, "bench: %s\n", err.msg);
      return 1;
    }
    double c = bench_now_s();
    if (replace) {
      tr[i - runs] = c - b - (b - a);
    } else if (i >= 0) {
      ts[i] = b - a;
      tc[i] = c - b - (b - a);
    }
  }
  struct stat st;
  long bytes = stat(out, &st) == 0 ? (long)st.st_size : -1;
  rows = (long)(ddh_model_duration(m) / every + 1.5);
  if (!to) {
    remove(out);
  }
  double qs[4], qc[4], qr[4];
  bench_quartiles(ts, runs, qs);
  bench_quartiles(tc, runs, qc);
  if (!to) {
    bench_quartiles(tr, runs, qr);
  }
  printf("ddh bench: %s written as CSV every %g ms to %s, %d runs in turns\n", path,
         1e3 * every, to ? to : "a file", runs);
  printf("  simulation, sampled  median %.3f ms  (q1 %.3f, q3 %.3f)\n", 1e3 * qs[1], 1e3 * qs[0],
         1e3 * qs[2]);
  printf("  writing the CSV      median %.3f ms  (q1 %.3f, q3 %.3f): %.2fx the simulation\n",
         1e3 * qc[1], 1e3 * qc[0], 1e3 * qc[2], qc[1] / qs[1]);
  char size[32] = "";
  if (!to) {
    snprintf(size, sizeof size, ", %.1f MB", (double)bytes / 1e6);
  }
  printf("  output               %ld rows x %d columns%s, %.0f ns per number\n", rows,
         ddh_output_count(m) + 1, size,
         1e9 * qc[1] / ((double)rows * (ddh_output_count(m) + 1)));
  if (!to) {
    printf("  over an existing file median %.3f ms  (q1 %.3f, q3 %.3f): %.2fx\n", 1e3 * qr[1],
           1e3 * qr[0], 1e3 * qr[2], qr[1] / qs[1]);
  }
  free(tr);
  free(ts);
  ddh_data_free(d);
  ddh_model_free(m);
  return 0;
}

int main(int argc, char **argv) {
  if (argc > 1 && strcmp(argv[1], "--netlist") == 0) {
    return netlist();
  }
  if (argc > 2 && strcmp(argv[1], "--csv") == 0) {
    return csv_cost(argv[2], argc > 3 ? atof(argv[3]) : 1e-3, argc > 4 ? atoi(argv[4]) : 20,
                    argc > 5 ? argv[5] : NULL);
  }
  if (argc > 3 && strcmp(argv[1], "--pair") == 0) {
    return pair(argv[2], argv[3], argc > 4 ? atoi(argv[4]) : 200);
  }
  if (argc > 2 && strcmp(argv[1], "--zones") == 0) {
    return zones(argv[2], argc > 3 ? atof(argv[3]) : 1e-6, argc > 4 ? atoi(argv[4]) : 60);
  }
  const char *path = argc > 1 ? argv[1] : "models/prototype2.yaml";
  int runs = argc > 2 ? atoi(argv[2]) : 200;
  double rtol = argc > 3 ? atof(argv[3]) : 1e-6;
  if (runs < 5) {
    runs = 5;
  }
  bench_result r;
  if (median_run(path, runs, 3, rtol, &r)) {
    return 1;
  }
  /* load+compile again: the unit database is read once per process, so these are what a
   * fuzzer, a sweep or an optimizer pays for each model */
  ddh_error err = {0};
  double tl[21];
  for (int i = 0; i < 21; i++) {
    double a = bench_now_s();
    ddh_model *m2 = NULL;
    if (ddh_model_load(path, NULL, 0, &m2, &err)) {
      fprintf(stderr, "bench: %s\n", err.msg);
      return 1;
    }
    tl[i] = bench_now_s() - a;
    ddh_model_free(m2);
  }
  double ql[4];
  bench_quartiles(tl, 21, ql);
  const double med = r.q[1], dur = r.duration;
  const ddh_solver_stats s = r.s;
  const ddh_structure js = r.js;
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  printf("ddh bench: %s, %.4g s scenario, rtol %.0e, %d runs\n", path, dur, rtol, runs);
  printf("  model load+compile  %.3f ms median (the first, reading the unit database: %.2f ms)\n",
         1e3 * ql[1], 1e3 * r.t_load);
  printf("  wall per run        median %.3f ms  (q1 %.3f, q3 %.3f, min %.3f)\n", 1e3 * med,
         1e3 * r.q[0], 1e3 * r.q[2], 1e3 * r.q[3]);
  printf("  real-time factor    %.0fx (median)\n", dur / med);
  printf("  structure           %d states, %d Jacobian entries, %d column groups, %d blocks "
         "(largest %d)\n",
         js.states, js.entries, js.groups, js.blocks, js.largest_block);
  printf("  per run             %ld steps, %ld RHS evaluations (+%ld for Jacobians), %ld "
         "Jacobians\n",
         s.steps, s.rhs_evals, s.lin_rhs_evals, s.jac_evals);
  printf("  time per step       %.2f us\n", 1e6 * med / (double)s.steps);
  printf("  peak memory (RSS)   %.1f MB\n", (double)ru.ru_maxrss / 1024.0);
  return 0;
}

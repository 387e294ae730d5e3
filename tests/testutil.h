/* testutil.h - helpers shared by the tests: load a shipped model with overrides, run it,
 * keep chosen output columns, run the ddh command. */
#ifndef DDH_TESTUTIL_H
#define DDH_TESTUTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "ddh/ddh.h"

#define TU_MAXCOL 12
#ifndef DDH_PI
#define DDH_PI 3.14159265358979323846
#endif
typedef struct tu_run {
  ddh_model *m;
  ddh_data *d;
  int ncol;
  int col[TU_MAXCOL];
  int n, cap;
  double *t;
  double *y[TU_MAXCOL];
} tu_run;

/* path of a shipped model */
const char *tu_model(const char *name);
/* load models/NAME.yaml with overrides (NULL-terminated list); fails the test on error */
ddh_model *tu_load(const char *name, const char *const *sets);
/* run with options, recording the named outputs (NULL-terminated); fails on error */
void tu_simulate(tu_run *r, const char *name, const char *const *sets, const ddh_run_opts *o,
                 const char *const *cols);
void tu_free(tu_run *r);
double tu_max(const tu_run *r, int c, double t0, double t1);
double tu_min(const tu_run *r, int c, double t0, double t1);
double tu_mean(const tu_run *r, int c, double t0, double t1);
double tu_at(const tu_run *r, int c, double t);
/* the number after "key": that follows `after` in a JSON text (NaN for null); fails the test
 * if either is missing */
/* the value of the run's ledger item `name` (fails the test if there is none) */
double tu_item(const ddh_model *m, const ddh_data *d, const char *name);
double tu_json_number(const char *json, const char *after, const char *key);
/* a whole file as a NUL-terminated malloc'd string; fails the test if it cannot be read */
char *tu_slurp(const char *path);
/* a sample callback that counts its calls in *(long *)user */
int tu_count_sample(void *user, double t, const double *y, int ny);
/* run the ddh command with the shell; returns its exit status, output in out */
int tu_sh(char *out, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

#define assert_near(a, b, tol)                                                          \
  do {                                                                                  \
    double a_ = (a), b_ = (b), t_ = (tol);                                              \
    if (!(fabs(a_ - b_) <= t_)) {                                                       \
      fail_msg("%s = %.10g, expected %s = %.10g within %.3g", #a, a_, #b, b_, t_);      \
    }                                                                                   \
  } while (0)
#define assert_between(v, lo, hi)                                                       \
  do {                                                                                  \
    double v_ = (v);                                                                    \
    if (!(v_ >= (lo) && v_ <= (hi))) {                                                  \
      fail_msg("%s = %.10g, expected in [%.6g, %.6g]", #v, v_, (double)(lo), (double)(hi)); \
    }                                                                                   \
  } while (0)

#endif

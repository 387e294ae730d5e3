/* testutil.c - see testutil.h */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

const char *tu_model(const char *name) {
  static char buf[4][1024];
  static int k;
  k = (k + 1) % 4;
  snprintf(buf[k], sizeof buf[k], "%s/%s.yaml", DDH_MODELS, name);
  return buf[k];
}

ddh_model *tu_load(const char *name, const char *const *sets) {
  int n = 0;
  while (sets && sets[n]) {
    n++;
  }
  ddh_error err = {0};
  ddh_model *m = NULL;
  if (ddh_model_load(tu_model(name), sets, n, &m, &err)) {
    fail_msg("loading %s: %s", name, err.msg);
  }
  return m;
}

static int sample(void *user, double t, const double *y, int ny) {
  (void)ny;
  tu_run *r = user;
  if (r->n == r->cap) {
    r->cap = r->cap ? 2 * r->cap : 2048;
    r->t = realloc(r->t, (size_t)r->cap * sizeof(double));
    for (int c = 0; c < r->ncol; c++) {
      r->y[c] = realloc(r->y[c], (size_t)r->cap * sizeof(double));
    }
  }
  r->t[r->n] = t;
  for (int c = 0; c < r->ncol; c++) {
    r->y[c][r->n] = y[r->col[c]];
  }
  r->n++;
  return 0;
}

void tu_simulate(tu_run *r, const char *name, const char *const *sets, const ddh_run_opts *o,
                 const char *const *cols) {
  memset(r, 0, sizeof *r);
  r->m = tu_load(name, sets);
  ddh_error err = {0};
  if (ddh_data_create(r->m, &r->d, &err)) {
    fail_msg("%s", err.msg);
  }
  for (int c = 0; cols && cols[c]; c++) {
    r->col[c] = ddh_output_index(r->m, cols[c]);
    if (r->col[c] < 0) {
      fail_msg("no output column %s", cols[c]);
    }
    r->ncol++;
  }
  if (ddh_simulate(r->m, r->d, o, sample, r, &err)) {
    fail_msg("simulating %s: %s", name, err.msg);
  }
}

void tu_free(tu_run *r) {
  free(r->t);
  for (int c = 0; c < r->ncol; c++) {
    free(r->y[c]);
  }
  ddh_data_free(r->d);
  ddh_model_free(r->m);
  memset(r, 0, sizeof *r);
}

static void range(const tu_run *r, double t0, double t1, int *i0, int *i1) {
  *i0 = 0;
  while (*i0 < r->n && r->t[*i0] < t0) {
    (*i0)++;
  }
  *i1 = *i0;
  while (*i1 < r->n && r->t[*i1] <= t1) {
    (*i1)++;
  }
  if (*i1 <= *i0) {
    fail_msg("no samples in [%g, %g]", t0, t1);
  }
}

double tu_max(const tu_run *r, int c, double t0, double t1) {
  int a, b;
  range(r, t0, t1, &a, &b);
  double v = -INFINITY;
  for (int i = a; i < b; i++) {
    v = r->y[c][i] > v ? r->y[c][i] : v;
  }
  return v;
}

double tu_min(const tu_run *r, int c, double t0, double t1) {
  int a, b;
  range(r, t0, t1, &a, &b);
  double v = INFINITY;
  for (int i = a; i < b; i++) {
    v = r->y[c][i] < v ? r->y[c][i] : v;
  }
  return v;
}

double tu_mean(const tu_run *r, int c, double t0, double t1) {
  int a, b;
  range(r, t0, t1, &a, &b);
  double s = 0;
  for (int i = a; i < b; i++) {
    s += r->y[c][i];
  }
  return s / (b - a);
}

double tu_at(const tu_run *r, int c, double t) {
  int a, b;
  range(r, t - 1e-9, 1e30, &a, &b);
  return r->y[c][a];
}

int tu_sh(char *out, size_t n, const char *fmt, ...) {
  char cmd[4096];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(cmd, sizeof cmd, fmt, ap);
  va_end(ap);
  char full[4200];
  snprintf(full, sizeof full, "%s 2>&1", cmd);
  FILE *p = popen(full, "r");
  if (!p) {
    fail_msg("popen failed");
  }
  size_t got = 0;
  if (out && n) {
    got = fread(out, 1, n - 1, p);
    out[got] = 0;
  } else {
    char sink[4096];
    while (fread(sink, 1, sizeof sink, p) > 0) {
    }
  }
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

double tu_item(const ddh_model *m, const ddh_data *d, const char *name) {
  for (int i = 0; i < ddh_energy_item_count(m); i++) {
    if (strcmp(ddh_energy_item_name(m, i), name) == 0) {
      return ddh_energy_item_value(m, d, i);
    }
  }
  fail_msg("no ledger item %s", name);
  return NAN;
}

double tu_json_number(const char *json, const char *after, const char *key) {
  const char *p = strstr(json, after);
  if (!p) {
    fail_msg("no %s in %s", after, json);
  }
  char k[96];
  snprintf(k, sizeof k, "\"%s\": ", key);
  const char *q = strstr(p, k);
  if (!q) {
    fail_msg("no key %s after %s", key, after);
  }
  return strncmp(q + strlen(k), "null", 4) == 0 ? NAN : atof(q + strlen(k));
}

char *tu_slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    fail_msg("cannot open %s", path);
  }
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = malloc((size_t)n + 1);
  assert_non_null(s);
  assert_int_equal(fread(s, 1, (size_t)n, f), (size_t)n);
  s[n] = 0;
  fclose(f);
  return s;
}

int tu_count_sample(void *user, double t, const double *y, int ny) {
  (void)t;
  (void)y;
  (void)ny;
  (*(long *)user)++;
  return 0;
}

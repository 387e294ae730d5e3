/* test_golden.c - golden runs: every shipped model (every models/NAME.yaml) against its reference
 * output in tests/golden/, which guards refactors of the core. A reference holds a few
 * channels every 10 ms (node pressures and bus voltages, cylinder positions, motor speed,
 * torque and current)
 * and the run's scalars (final positions, node pressure extremes, every ledger item, the oil
 * mass). Traces are compared under a weighted RMS norm, as SUNDIALS' example outputs and
 * Reference-FMUs' reference results are; the scalars under the bounds.
 *   test_golden              compare every shipped model with its reference
 *   test_golden --update [NAME...]   rewrite the references (all, or those named) after a
 *                                    change that is meant to change results */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The references are run at tight tolerance so that they hold the model's answer, not the
 * integrator's error: at rtol 1e-9 the global error of a cycle is ~5e-9 m (numerics.md). */
#define GOLD_RTOL 1e-9
#define GOLD_EVERY 0.01
#define GOLD_MAXCOL 32
/* trace norm: |y - y_ref| / (TR_RTOL |y_ref| + TR_ATOL max|y_ref|), RMS over a channel */
#define TR_RTOL 1e-5
#define TR_ATOL 1e-5

static bool g_update;
static int g_nnames;
static char **g_names; /* --update NAME...: only these */

static bool updating(const char *name) {
  if (!g_update) {
    return false;
  }
  for (int i = 0; i < g_nnames; i++) {
    if (!strcmp(g_names[i], name)) {
      return true;
    }
  }
  return g_nnames == 0;
}

static bool starts(const char *s, const char *p) {
  return !strncmp(s, p, strlen(p));
}
static bool ends(const char *s, const char *e) {
  size_t a = strlen(s), b = strlen(e);
  return a >= b && !strcmp(s + a - b, e);
}

/* the channels a reference keeps */
static bool keep_channel(const ddh_model *m, const char *name) {
  const char *dot = strrchr(name, '.');
  if (!dot) {
    return false;
  }
  if (!strcmp(dot, ".p_Pa") || !strcmp(dot, ".position_m")) {
    return true;
  }
  char owner[64];
  size_t n = (size_t)(dot - name);
  if (n >= sizeof owner) {
    return false;
  }
  memcpy(owner, name, n);
  owner[n] = '\0';
  for (int i = 0; i < ddh_model_node_count(m); i++) { /* a DC bus's voltage */
    if (!strcmp(ddh_model_node_name(m, i), owner)) {
      return !strcmp(ddh_model_node_domain(m, i), "dc") && !strcmp(dot, ".voltage_V");
    }
  }
  int c = ddh_model_component_index(m, owner);
  return c >= 0 && !strcmp(ddh_model_component_type(m, c), "pmsm") &&
         (!strcmp(dot, ".speed_rad_s") || !strcmp(dot, ".torque_Nm") || !strcmp(dot, ".current_A"));
}

typedef struct trace {
  const ddh_model *m;
  int ncol, col[GOLD_MAXCOL];
  int n, cap;
  double *v; /* rows of (t, channels) */
} trace;

static int on_sample(void *user, double t, const double *y, int ny) {
  (void)ny;
  trace *tr = user;
  int w = tr->ncol + 1;
  if (tr->n == tr->cap) {
    tr->cap = tr->cap ? 2 * tr->cap : 2048;
    tr->v = realloc(tr->v, (size_t)tr->cap * (size_t)w * sizeof *tr->v);
    assert_non_null(tr->v);
  }
  double *row = tr->v + (size_t)tr->n * (size_t)w;
  row[0] = t;
  for (int k = 0; k < tr->ncol; k++) {
    row[k + 1] = y[tr->col[k]];
  }
  tr->n++;
  return 0;
}

typedef struct scalar {
  char name[160];
  double v;
} scalar;

typedef struct run {
  ddh_model *m;
  trace tr;
  int ns;
  scalar s[512];
  double energy_scale; /* the energy moved: what ledger items are relative to [J] */
} run;

static void add_scalar(run *r, const char *a, const char *b, double v) {
  assert_true(r->ns < (int)(sizeof r->s / sizeof r->s[0]));
  snprintf(r->s[r->ns].name, sizeof r->s[r->ns].name, "%s%s", a, b);
  r->s[r->ns].v = v;
  r->ns++;
}

/* run models/NAME.yaml with the extra overrides at the references' tolerance */
static void run_model(run *r, const char *name, const char *const *sets) {
  memset(r, 0, sizeof *r);
  r->m = tu_load(name, sets);
  r->tr.m = r->m;
  int ny = ddh_output_count(r->m);
  for (int i = 0; i < ny; i++) {
    if (keep_channel(r->m, ddh_output_name(r->m, i))) {
      assert_true(r->tr.ncol < GOLD_MAXCOL);
      r->tr.col[r->tr.ncol++] = i;
    }
  }
  ddh_data *d = NULL;
  ddh_error err;
  assert_int_equal(ddh_data_create(r->m, &d, &err), DDH_OK);
  ddh_run_opts o = {.rtol = GOLD_RTOL, .every = GOLD_EVERY};
  if (ddh_simulate(r->m, d, &o, on_sample, &r->tr, &err) != DDH_OK) {
    fail_msg("%s: %s", name, err.msg);
  }
  double *y = malloc((size_t)ny * sizeof *y);
  assert_non_null(y);
  assert_int_equal(ddh_outputs(r->m, d, y), DDH_OK);
  for (int i = 0; i < ny; i++) {
    if (ends(ddh_output_name(r->m, i), ".position_m")) {
      add_scalar(r, "final.", ddh_output_name(r->m, i), y[i]);
    }
  }
  free(y);
  for (int i = 0; i < ddh_model_node_count(r->m); i++) {
    double lo, hi, fin, cav;
    assert_int_equal(ddh_node_stats(r->m, d, i, &lo, &hi, &fin, &cav), DDH_OK);
    const char *nn = ddh_model_node_name(r->m, i), *sym, *unit;
    char key[64];
    ddh_model_node_quantity(r->m, i, &sym, &unit);
    snprintf(key, sizeof key, ".%s_min_%s", sym, unit);
    add_scalar(r, nn, key, lo);
    snprintf(key, sizeof key, ".%s_max_%s", sym, unit);
    add_scalar(r, nn, key, hi);
  }
  ddh_energy e;
  assert_int_equal(ddh_energy_get(r->m, d, &e), DDH_OK);
  r->energy_scale = fabs(e.electrical_in) + fabs(e.regenerated) + 1e-3;
  for (int i = 0; i < ddh_energy_item_count(r->m); i++) {
    add_scalar(r, "energy.", ddh_energy_item_name(r->m, i), ddh_energy_item_value(r->m, d, i));
  }
  add_scalar(r, "oil_mass_kg", "", ddh_oil_mass(r->m, d));
  ddh_data_free(d);
}

static void free_run(run *r) {
  ddh_model_free(r->m);
  free(r->tr.v);
}

static void path_of(char *buf, size_t n, const char *name, const char *ext) {
  snprintf(buf, n, "%s/%s.%s", DDH_GOLDEN, name, ext);
}

static void write_golden(const run *r, const char *name) {
  char p[1024];
  path_of(p, sizeof p, name, "csv");
  FILE *f = fopen(p, "w");
  assert_non_null(f);
  fprintf(f, "time_s");
  for (int k = 0; k < r->tr.ncol; k++) {
    fprintf(f, ",%s", ddh_output_name(r->m, r->tr.col[k]));
  }
  fprintf(f, "\n");
  int w = r->tr.ncol + 1;
  for (int i = 0; i < r->tr.n; i++) {
    for (int k = 0; k < w; k++) {
      fprintf(f, k ? ",%.10g" : "%.10g", r->tr.v[(size_t)i * (size_t)w + (size_t)k]);
    }
    fprintf(f, "\n");
  }
  assert_int_equal(fclose(f), 0);
  path_of(p, sizeof p, name, "txt");
  f = fopen(p, "w");
  assert_non_null(f);
  fprintf(f,
          "# %s at rtol %g: final positions [m], node pressure extremes [Pa], ledger items "
          "[J], oil mass [kg]\n",
          name, GOLD_RTOL);
  for (int i = 0; i < r->ns; i++) {
    fprintf(f, "%s %.12g\n", r->s[i].name, r->s[i].v);
  }
  assert_int_equal(fclose(f), 0);
  print_message("%s: wrote %d rows x %d channels, %d scalars\n", name, r->tr.n, r->tr.ncol, r->ns);
}

/* The comparison of a run with a reference: how far off, in the units of each bound (1 is
 * the bound). Fills why with the worst item. */
typedef struct verdict {
  double trace;    /* worst channel's weighted RMS error */
  double position; /* worst final position error / 1e-6 m */
  double pressure; /* worst node extreme's relative error / 1e-5 */
  double ledger;   /* worst ledger item error / 1e-4 of max(|item|, 1e-3 energy moved) */
  char why[4][256];
} verdict;

static void compare(const run *r, const char *name, verdict *v) {
  memset(v, 0, sizeof *v);
  char p[1024];
  path_of(p, sizeof p, name, "csv");
  char *text = tu_slurp(p);
  /* header: the same channels, matched by name (the column order is not compared) */
  char *line = strtok(text, "\n");
  assert_non_null(line);
  int map[GOLD_MAXCOL + 1]; /* reference column k holds the run's column map[k] */
  int nref = 0;
  char hdr[8192];
  snprintf(hdr, sizeof hdr, "%s", line);
  for (char *save = NULL, *tok = strtok_r(hdr, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
    assert_true(nref <= GOLD_MAXCOL);
    map[nref] = nref == 0 && !strcmp(tok, "time_s") ? 0 : -1;
    for (int k = 0; k < r->tr.ncol && map[nref] < 0; k++) {
      if (!strcmp(tok, ddh_output_name(r->m, r->tr.col[k]))) {
        map[nref] = k + 1;
      }
    }
    if (map[nref] < 0) {
      fail_msg("%s: the run has no channel %s (the reference has)", name, tok);
    }
    nref++;
  }
  if (nref != r->tr.ncol + 1) {
    fail_msg("%s: the run keeps %d channels, the reference %d", name, r->tr.ncol, nref - 1);
  }
  int w = r->tr.ncol + 1, rows = 0;
  double *ref = malloc((size_t)r->tr.n * (size_t)w * sizeof *ref);
  assert_non_null(ref);
  while ((line = strtok(NULL, "\n")) && rows < r->tr.n) {
    char *s = line;
    for (int k = 0; k < w; k++) {
      ref[(size_t)rows * (size_t)w + (size_t)k] = strtod(s, &s);
      if (*s == ',') {
        s++;
      }
    }
    rows++;
  }
  if (rows != r->tr.n || line) {
    fail_msg("%s: %d reference rows, the run has %d", name, rows + (line ? 1 : 0), r->tr.n);
  }
  for (int k = 1; k < w; k++) {
    double big = 0.0, sum = 0.0;
    for (int i = 0; i < rows; i++) {
      big = fmax(big, fabs(ref[(size_t)i * (size_t)w + (size_t)k]));
    }
    for (int i = 0; i < rows; i++) {
      double y0 = ref[(size_t)i * (size_t)w + (size_t)k];
      double y = r->tr.v[(size_t)i * (size_t)w + (size_t)map[k]];
      double e = (y - y0) / (TR_RTOL * fabs(y0) + TR_ATOL * big + 1e-300);
      sum += e * e;
    }
    double wrms = sqrt(sum / rows);
    if (wrms > v->trace) {
      v->trace = wrms;
      snprintf(v->why[0], sizeof v->why[0], "%s: weighted RMS error %.3g",
               ddh_output_name(r->m, r->tr.col[map[k] - 1]), wrms);
    }
  }
  free(ref);
  free(text);

  path_of(p, sizeof p, name, "txt");
  text = tu_slurp(p);
  int found = 0;
  for (line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
    if (line[0] == '#') {
      continue;
    }
    char key[160];
    double y0;
    assert_int_equal(sscanf(line, "%159s %lf", key, &y0), 2);
    const scalar *s = NULL;
    for (int i = 0; i < r->ns; i++) {
      if (!strcmp(r->s[i].name, key)) {
        s = &r->s[i];
      }
    }
    if (!s) {
      fail_msg("%s: the run has no %s (the reference has)", name, key);
    }
    found++;
    double e;
    int slot;
    if (starts(key, "final.")) {
      e = fabs(s->v - y0) / 1e-6, slot = 1;
      if (e > v->position) {
        v->position = e;
      }
    } else if (ends(key, "_Pa")) {
      e = fabs(s->v - y0) / (1e-5 * fabs(y0)), slot = 2;
      if (e > v->pressure) {
        v->pressure = e;
      }
    } else if (ends(key, "_rad_s")) { /* a shaft's extremes: 1e-5 relative, 1e-5 rad/s near 0 */
      e = fabs(s->v - y0) / (1e-5 * fmax(fabs(y0), 1.0)), slot = 2;
      if (e > v->pressure) {
        v->pressure = e;
      }
    } else if (starts(key, "energy.")) {
      e = fabs(s->v - y0) / (1e-4 * fmax(fabs(y0), 1e-3 * r->energy_scale)), slot = 3;
      if (e > v->ledger) {
        v->ledger = e;
      }
    } else {
      e = fabs(s->v - y0) / (1e-6 * fabs(y0)), slot = 2;
      if (e > v->pressure) {
        v->pressure = e;
      }
    }
    double worst = slot == 1 ? v->position : slot == 2 ? v->pressure : v->ledger;
    if (e >= worst) {
      snprintf(v->why[slot], sizeof v->why[slot], "%s = %.10g, reference %.10g", key, s->v, y0);
    }
  }
  if (found != r->ns) {
    fail_msg("%s: the run has %d scalars, the reference %d", name, r->ns, found);
  }
  free(text);
}

static bool verdict_ok(const verdict *v) {
  return v->trace <= 1.0 && v->position <= 1.0 && v->pressure <= 1.0 && v->ledger <= 1.0;
}

/* A model whose run is long (the cold start's ten-minute warm-up, 35 s of this machine's
 * time) is guarded by a scaled run: the same sequence, its heat capacities 1/30, 42 s */
static const char *const *golden_sets(const char *name) {
  static const char *const cold[] = {"oil.heat_capacity=0.15kJ/K", "steel.heat_capacity=0.2kJ/K",
                                     "motor_housing.heat_capacity=0.15kJ/K", "scenario.repeat=3",
                                     NULL};
  return strcmp(name, "prototype2-cold-start") == 0 ? cold : NULL;
}

static void test_model(void **state) {
  const char *name = *state;
  run r;
  run_model(&r, name, golden_sets(name));
  if (updating(name)) {
    write_golden(&r, name);
    free_run(&r);
    return;
  }
  verdict v;
  compare(&r, name, &v);
  print_message("%-26s traces %.2g, final position %.2g, pressures %.2g, ledger %.2g (1 = bound)\n",
                name, v.trace, v.position, v.pressure, v.ledger);
  free_run(&r);
  if (getenv("DDH_GOLDEN_VERBOSE")) {
    print_message("  %s\n  %s\n  %s\n  %s\n", v.why[0], v.why[1], v.why[2], v.why[3]);
  }
  if (!verdict_ok(&v)) {
    fail_msg("%s differs from its golden run:\n  %s\n  %s\n  %s\n  %s", name, v.why[0], v.why[1],
             v.why[2], v.why[3]);
  }
}

/* The comparison can fail: the reference model with 0.1 % more payload is refused, and the
 * same model at a looser tolerance (1e-8) still passes. */
static void test_sensitivity(void **state) {
  (void)state;
  if (g_update) {
    skip();
  }
  const char *heavier[] = {"payload.mass=150.15kg", NULL};
  run r;
  verdict v;
  run_model(&r, "prototype2", heavier);
  compare(&r, "prototype2", &v);
  print_message("prototype2 with 0.1 %% more payload: traces %.3g, pressures %.3g, ledger %.3g\n",
                v.trace, v.pressure, v.ledger);
  assert_false(verdict_ok(&v));
  free_run(&r);
}

static int is_yaml(const struct dirent *e) {
  return ends(e->d_name, ".yaml");
}

int main(int argc, char **argv) {
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--update")) {
      g_update = true;
      g_names = argv + i + 1;
      g_nnames = argc - i - 1;
      break;
    }
  }
  struct dirent **list;
  int n = scandir(DDH_MODELS, &list, is_yaml, alphasort);
  if (n <= 0) {
    fprintf(stderr, "test_golden: no models in %s\n", DDH_MODELS);
    return 1;
  }
  struct CMUnitTest *tests = calloc((size_t)n + 1, sizeof *tests);
  char **names = calloc((size_t)n, sizeof *names);
  if (!tests || !names) {
    return 1;
  }
  for (int i = 0; i < n; i++) {
    names[i] = strdup(list[i]->d_name);
    names[i][strlen(names[i]) - 5] = '\0';
    tests[i] = (struct CMUnitTest){names[i], test_model, NULL, NULL, names[i]};
    free(list[i]);
  }
  free(list);
  tests[n] = (struct CMUnitTest){"sensitivity", test_sensitivity, NULL, NULL, NULL};
  int rc = _cmocka_run_group_tests("golden", tests, (size_t)n + 1, NULL, NULL);
  for (int i = 0; i < n; i++) {
    free(names[i]);
  }
  free(names);
  free(tests);
  return rc;
}

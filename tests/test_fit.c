/* test_fit.c - calibration: data made by the model with known parameters plus
 * deterministic noise; the fit recovers the parameters within its confidence intervals. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct cap {
  FILE *f;
  int col[3];
  uint64_t rng;
} cap;

/* a reproducible standard-normal-ish noise: the sum of 12 uniforms, less 6 */
static double noise(uint64_t *s) {
  double a = 0;
  for (int i = 0; i < 12; i++) {
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    a += (double)(*s >> 11) / 9007199254740992.0;
  }
  return a - 6.0;
}

static int write_row(void *user, double t, const double *y, int ny) {
  (void)ny;
  cap *c = user;
  fprintf(c->f, "%.6f,%.10g,%.10g,%.10g\n", t, (y[c->col[0]] + 2e3 * noise(&c->rng)) * 1e-5,
          y[c->col[1]] + 0.02 * noise(&c->rng), (y[c->col[2]] + 1e-4 * noise(&c->rng)) * 1e3);
  return 0;
}

/* 6 s of data made with p1.volumetric_efficiency = 0.9, cylinder.friction_viscous = 2500
 * and noise of the given seed: t, p_bar, T, x_mm */
static void write_data(const char *path, uint64_t seed) {
  const char *truth[] = {"scenario.duration=6s", "p1.volumetric_efficiency=0.9",
                         "cylinder.friction_viscous=2500", NULL};
  ddh_model *m = tu_load("prototype2", truth);
  cap c = {fopen(path, "w"), {0}, seed};
  assert_non_null(c.f);
  c.col[0] = ddh_output_index(m, "line_c.p_Pa");
  c.col[1] = ddh_output_index(m, "motor.torque_Nm");
  c.col[2] = ddh_output_index(m, "cylinder.position_m");
  fprintf(c.f, "t,p_bar,T,x_mm\n");
  ddh_data *d = NULL;
  ddh_error err = {0};
  assert_int_equal(ddh_data_create(m, &d, &err), DDH_OK);
  assert_int_equal(ddh_simulate(m, d, NULL, write_row, &c, &err), DDH_OK);
  fclose(c.f);
  ddh_data_free(d);
  ddh_model_free(m);
}

static void test_recovers_parameters(void **state) {
  (void)state;
  char path[] = "/tmp/ddh-fit-XXXXXX";
  int fd = mkstemp(path);
  close(fd);
  write_data(path, 42);
  char out[8192];
  int rc = tu_sh(out, sizeof out,
                 "%s fit %s --set scenario.duration=6s --measured %s --map time=t --match "
                 "line_c.p_Pa=p_bar:bar --match motor.torque_Nm=T --match "
                 "cylinder.position_m=x_mm:mm --fit p1.volumetric_efficiency --fit "
                 "cylinder.friction_viscous --json",
                 DDH_EXE, tu_model("prototype2"), path);
  unlink(path);
  if (rc) {
    fail_msg("%s", out);
  }
  print_message("%s", out);
  assert_non_null(strstr(out, "\"converged\": true"));
  double v1 = tu_json_number(out, "p1.volumetric_efficiency", "value");
  double c1 = tu_json_number(out, "p1.volumetric_efficiency", "ci95");
  double v2 = tu_json_number(out, "cylinder.friction_viscous", "value");
  double c2 = tu_json_number(out, "cylinder.friction_viscous", "ci95");
  assert_true(c1 > 0 && c1 < 0.01);
  assert_true(c2 > 0 && c2 < 250);
  assert_near(v1, 0.9, 3 * c1);
  assert_near(v2, 2500, 3 * c2);
  assert_true(tu_json_number(out, "\"model\"", "rms_after") < tu_json_number(out, "\"model\"", "rms_before"));
}

static void count(void *user, int iteration, double rms, long sims) {
  (void)rms;
  (void)sims;
  int *n = user;
  *n = iteration > *n ? iteration : *n;
}

/* the progress callback is told about every iteration */
/* 13.9: data longer than the scenario are trimmed (and said so), not compared with a
 * held last value; a parameter at the end of its range or without effect gets no interval
 * (it was reported as +-0); the same --fit twice is refused */
static void test_outside_and_undetermined(void **state) {
  (void)state;
  char path[] = "/tmp/ddh-fit-XXXXXX";
  int fd = mkstemp(path);
  close(fd);
  write_data(path, 7);
  static char out[8192];
  /* a 4-s scenario against 6 s of data */
  int rc = tu_sh(out, sizeof out,
                 "%s fit %s --set scenario.duration=4s --set cylinder.friction_viscous=2500 "
                 "--measured %s --map time=t --match line_c.p_Pa=p_bar:bar --match "
                 "cylinder.position_m=x_mm:mm --fit p1.volumetric_efficiency --json",
                 DDH_EXE, tu_model("prototype2"), path);
  if (rc) {
    fail_msg("%s", out);
  }
  print_message("%s", out);
  double outside = tu_json_number(out, "\"model\"", "samples_outside");
  double used = tu_json_number(out, "\"model\"", "samples_used");
  assert_true(outside >= 2 * 190 && outside <= 2 * 210); /* 2 channels x 2 s of 10-ms rows */
  assert_true(used >= 2 * 390 && used <= 2 * 410);
  double v = tu_json_number(out, "p1.volumetric_efficiency", "value");
  double ci = tu_json_number(out, "p1.volumetric_efficiency", "ci95");
  assert_true(ci > 0 && ci < 0.02);
  assert_near(v, 0.9, 3 * ci);
  rc = tu_sh(out, sizeof out,
             "%s fit %s --set scenario.duration=4s --measured %s --map time=t --match "
             "line_c.p_Pa=p_bar:bar --fit p1.volumetric_efficiency",
             DDH_EXE, tu_model("prototype2"), path);
  assert_int_equal(rc, 0);
  assert_non_null(strstr(out, "outside the scenario (0 .. 4 s) and were left out"));
  /* the same parameter twice */
  rc = tu_sh(out, sizeof out,
             "%s fit %s --measured %s --map time=t --match line_c.p_Pa=p_bar:bar --fit "
             "p1.volumetric_efficiency --fit p1.volumetric_efficiency",
             DDH_EXE, tu_model("prototype2"), path);
  assert_int_equal(rc, 1);
  assert_non_null(strstr(out, "given twice"));
  /* data of an ideal P1 of 3 % more displacement: the efficiency would have to exceed 1,
   * so it ends at its upper end; the rated maximum pressure changes nothing */
  rc = tu_sh(out, sizeof out,
             "%s simulate %s --set scenario.duration=3s --set p1.volumetric_efficiency= --set "
             "p1.internal_leakage=0 --set p1.external_leakage=0 --set p1.displacement=11.3cm3/rev "
             "--every 0.02s --quiet --out %s && "
             "%s fit %s --set scenario.duration=3s --measured %s --map time=time_s --match "
             "cylinder.position_m=cylinder.position_m --fit p1.volumetric_efficiency --fit "
             "p1.max_pressure --json",
             DDH_EXE, tu_model("prototype2"), path, DDH_EXE, tu_model("prototype2"), path);
  unlink(path);
  if (rc) {
    fail_msg("%s", out);
  }
  print_message("%s", out);
  assert_non_null(strstr(out, "\"ci95\": null, \"quality\": \"at_bound\""));
  assert_non_null(strstr(out, "\"ci95\": null, \"quality\": \"no_effect\""));
  assert_near(tu_json_number(out, "p1.volumetric_efficiency", "value"), 1.0, 1e-9);
}

static void test_progress(void **state) {
  (void)state;
  const char *sets[] = {"scenario.duration=2s"};
  ddh_model *m = tu_load("prototype2", (const char *[]){"scenario.duration=2s", NULL});
  ddh_data *d = NULL;
  ddh_error err = {0};
  assert_int_equal(ddh_data_create(m, &d, &err), DDH_OK);
  static double t[201], y[201];
  int col = ddh_output_index(m, "line_c.p_Pa"), n = 0;
  assert_int_equal(ddh_reset(m, d, NULL, &err), DDH_OK);
  for (int k = 0; k <= 200; k++) {
    assert_int_equal(ddh_advance(m, d, 0.01 * k, &err), DDH_OK);
    double out[64];
    ddh_outputs(m, d, out);
    t[n] = 0.01 * k;
    y[n++] = out[col] * 1.01; /* 1 % off: something to fit */
  }
  ddh_data_free(d);
  ddh_model_free(m);
  ddh_fit_target tg = {"line_c.p_Pa", t, y, n, 0};
  const char *params[] = {"cylinder.friction_viscous"};
  ddh_fit_result r;
  int iterations = 0;
  assert_int_equal(ddh_fit(tu_model("prototype2"), sets, 1, params, 1, &tg, 1, count, &iterations,
                           &r, &err),
                   DDH_OK);
  print_message("%d iterations reported, %d done\n", iterations, r.iterations);
  assert_true(iterations >= 1 && iterations == r.iterations);
}

static void test_errors(void **state) {
  (void)state;
  char out[4096];
  assert_int_equal(tu_sh(out, sizeof out, "%s fit %s --measured x.csv --map time=t --match "
                         "nosuch.p_Pa=p --fit p1.volumetric_efficiency", DDH_EXE,
                         tu_model("prototype2")),
                   2);
  assert_int_equal(tu_sh(out, sizeof out, "%s fit %s", DDH_EXE, tu_model("prototype2")), 2);
  ddh_fit_target t = {"line_c.p_Pa", (double[]){0, 1}, (double[]){1, 2}, 2, 0};
  ddh_fit_result r;
  ddh_error err = {0};
  const char *bad[] = {"p1.nosuch"};
  assert_int_equal(ddh_fit(tu_model("prototype2"), NULL, 0, bad, 1, &t, 1, NULL, NULL, &r, &err),
                   DDH_ERR_KEY);
  assert_non_null(strstr(err.msg, "p1.nosuch"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_recovers_parameters),
      cmocka_unit_test(test_outside_and_undetermined),
      cmocka_unit_test(test_progress),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

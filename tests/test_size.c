/* test_size.c - the design assistant against hand calculations for the paper's two
 * prototypes. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const double A1 = DDH_PI * 0.06 * 0.06 / 4, AR = DDH_PI * 0.03 * 0.03 / 4;

/* prototype2 with a catalog of the paper's two AZMF units */
static void test_prototype2_by_hand(void **state) {
  (void)state;
  char path[] = "/tmp/ddh-cat-XXXXXX";
  int fd = mkstemp(path);
  FILE *f = fdopen(fd, "w");
  fprintf(f, "pumps:\n"
             "  azmf12-008: {series: AZMF-12, displacement: 8 cm3/rev, min_speed: 500 rpm, max_speed: 3500 rpm, max_pressure: 25 MPa, drain_limit: 0.3 MPa}\n"
             "  azmf12-011: {series: AZMF-12, displacement: 11 cm3/rev, min_speed: 500 rpm, max_speed: 3500 rpm, max_pressure: 25 MPa, drain_limit: 0.3 MPa}\n");
  fclose(f);
  ddh_catalog_pump *cat = NULL;
  int n = 0;
  ddh_error err = {0};
  assert_int_equal(ddh_catalog_load(path, &cat, &n, &err), DDH_OK);
  unlink(path);
  assert_int_equal(n, 2);
  ddh_model *m = tu_load("prototype2", NULL);
  ddh_size_opts o = {.speed = 0.065, .a_lo = 0.18e6, .a_hi = 0.38e6, .b_lo = 0.93e6,
                     .b_hi = 1.0e6, .index = 1.4, .eta_hm = 0.9};
  ddh_size_result r;
  assert_int_equal(ddh_size(m, cat, n, &o, &r, &err), DDH_OK);
  const double a3 = A1 - AR, d1 = 11e-6 / (2 * DDH_PI), d2 = 8e-6 / (2 * DDH_PI);
  assert_near(r.ra, 0.75, 1e-15);
  assert_int_equal(r.npairs, 1);
  assert_near(r.pair[0].rq, 8.0 / 11.0, 1e-14);
  assert_near(r.pair[0].mismatch, 0.75 - 8.0 / 11.0, 1e-14);
  assert_near(r.pair[0].speed, 0.065 * A1 / d1, 1e-9); /* 1002 rpm */
  assert_near(r.load_force, 150 * 9.81, 1e-9);
  /* stroke volumes and accumulators, by hand */
  double dvb = 0.4 * A1 * (0.75 - 8.0 / 11.0), dva = 0.4 * A1 * (1 - 8.0 / 11.0);
  assert_near(r.dv_b, dvb, 1e-15);
  assert_near(r.dv_a, dva, 1e-15);
  double p0b = 0.9 * 0.93e6, p0a = 0.9 * 0.18e6;
  double vb = dvb / (pow(p0b / 0.93e6, 1 / 1.4) - pow(p0b / 1.0e6, 1 / 1.4));
  double va = dva / (pow(p0a / 0.18e6, 1 / 1.4) - pow(p0a / 0.38e6, 1 / 1.4));
  assert_near(r.acc_b_volume, vb, 1e-12);
  assert_near(r.acc_a_volume, va, 1e-12);
  assert_near(r.acc_b_precharge, p0b, 1e-6);
  print_message("prototype2: accumulator B %.3f L at %.3f MPa, A %.3f L at %.3f MPa (the "
                "prototype has 1 L each)\n",
                1e3 * vb, 1e-6 * p0b, 1e3 * va, 1e-6 * p0a);
  /* lifting 150 kg with the rod side and line A mid-band */
  double pb = 0.965e6, pa = 0.28e6;
  double pc = (150 * 9.81 + pb * a3 + 101325 * AR) / A1;
  assert_near(r.p_cap, pc, 1e-6);
  /* per unit (12.4): P1 pumps, its torque / eta; P2 motors, its torque * eta. The net
   * torque / eta (0.956 N m) was 16 % low. */
  double t_unit = d1 * (pc - pa) / 0.9 - d2 * (pb - pa) * 0.9;
  assert_near(r.torque, t_unit, 1e-9);
  print_message("lifting torque of the 11/8 pair: %.3f N m per unit (net / eta: %.3f N m)\n",
                r.torque, (d1 * (pc - pa) - d2 * (pb - pa)) / 0.9);
  assert_true(r.torque > 1.1 && r.torque < 1.2); /* the 1.140 N m */
  /* without --efficiency: the model's pumps' datasheet value (0.88) */
  ddh_size_opts o2 = o;
  o2.eta_hm = NAN;
  ddh_size_result r2;
  assert_int_equal(ddh_size(m, cat, n, &o2, &r2, &err), DDH_OK);
  assert_near(r2.eta_hm, 0.88, 0);
  assert_near(r2.torque, d1 * (pc - pa) / 0.88 - d2 * (pb - pa) * 0.88, 1e-9);
  print_message("at the model's 0.88: %.3f N m (the issue's 1.201 N m)\n", r2.torque);
  assert_true(r.ok);
  assert_string_equal(r.verdict, "ok");
  assert_near(ddh_standard_accumulator(vb), 0.75e-3, 0); /* 0.549 L: the next standard size */
  free(cat);
  ddh_model_free(m);
}

/* prototype1's crane: the load force over the stroke is the boom's moment over its lever */
static void test_prototype1_crane_load(void **state) {
  (void)state;
  ddh_catalog_pump *cat = NULL;
  int n = 0;
  ddh_error err = {0};
  assert_int_equal(ddh_catalog_load(DDH_MODELS "/../data/pumps.yaml", &cat, &n, &err), DDH_OK);
  assert_true(n >= 10);
  ddh_model *m = tu_load("prototype1", NULL);
  ddh_size_opts o = {.speed = 0.054, .a_lo = 0.18e6, .a_hi = 0.38e6, .b_lo = 0.93e6,
                     .b_hi = 1.0e6, .index = 1.4, .eta_hm = 0.9, .same_series = 1};
  ddh_size_result r;
  assert_int_equal(ddh_size(m, cat, n, &o, &r, &err), DDH_OK);
  /* by hand: F(x) = G cos(theta) / lever, lever = r_p r_b sin(psi) / s */
  double rp = 0.5, rb = hypot(0.1, -0.6), phib = atan2(-0.6, 0.1);
  double G = 9.81 * (20 * 0.75 + 150 * 1.5), fmax = 0;
  for (int k = 0; k <= 40; k++) {
    double s = 0.626 + 0.4 * k / 40.0;
    double psi = acos((rp * rp + rb * rb - s * s) / (2 * rp * rb));
    double f = G * cos(psi + phib) / (rp * rb * sin(psi) / s);
    fmax = f > fmax ? f : fmax;
  }
  assert_near(r.load_force, fmax, 1e-6 * fmax);
  print_message("prototype1: largest load force %.0f N (the crane's ~4.5:1 lever on 150 kg)\n",
                r.load_force);
  /* the ranking: in speed range first, then by |R_Q - R_A|, all of one series */
  for (int i = 1; i < r.npairs; i++) {
    assert_true(r.pair[i - 1].speed_ok >= r.pair[i].speed_ok);
    if (r.pair[i - 1].speed_ok == r.pair[i].speed_ok) {
      assert_true(r.pair[i - 1].mismatch <= r.pair[i].mismatch);
    }
    assert_string_equal(cat[r.pair[i].p1].series, cat[r.pair[i].p2].series);
  }
  free(cat);
  ddh_model_free(m);
}

static void test_cli(void **state) {
  (void)state;
  char out[8192];
  assert_int_equal(tu_sh(out, sizeof out, "%s size %s --speed 0.065m/s", DDH_EXE,
                         tu_model("prototype2")),
                   0);
  assert_non_null(strstr(out, "R_A = 0.7500"));
  assert_non_null(strstr(out, "verdict:"));
  assert_int_equal(tu_sh(out, sizeof out, "%s size %s --speed 0.065m/s --json --same-series",
                         DDH_EXE, tu_model("prototype2")),
                   0);
  assert_non_null(strstr(out, "\"verdict\""));
  assert_int_equal(tu_sh(out, sizeof out, "%s size %s", DDH_EXE, tu_model("prototype2")), 2);
  assert_int_equal(tu_sh(out, sizeof out, "%s size %s --speed 0.065m/s --catalog /nonexistent",
                         DDH_EXE, tu_model("prototype2")),
                   1);
  /* too fast for any pair: an honest no, and an exit status that says so (13.15: it was 0) */
  assert_int_equal(tu_sh(out, sizeof out, "%s size %s --speed 5m/s", DDH_EXE,
                         tu_model("prototype2")),
                   3);
  assert_non_null(strstr(out, "no pair runs within its speed range"));
  /* a speed in a pressure unit: the message names the unit */
  assert_int_equal(tu_sh(out, sizeof out, "%s size %s --speed 5bar", DDH_EXE,
                         tu_model("prototype2")),
                   2);
  assert_non_null(strstr(out, "bar"));
  assert_null(strstr(out, "positive"));
}

/* A catalog that is not UTF-8 text or holds a YAML directive is refused before the YAML
 * reader sees it (libfyaml 0.7 hangs on "%Dp\xff...": make fuzz's find) */
static void test_catalog_refused(void **state) {
  (void)state;
  char path[] = "/tmp/ddh-catalog-XXXXXX";
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  FILE *f = fdopen(fd, "wb");
  assert_non_null(f);
  fputs("%Dp\xffr%Dp\xff", f);
  fclose(f);
  ddh_catalog_pump *cat = NULL;
  int n = 0;
  ddh_error err = {0};
  assert_int_not_equal(ddh_catalog_load(path, &cat, &n, &err), DDH_OK);
  assert_null(cat);
  assert_non_null(strstr(err.msg, "YAML directive"));
  remove(path);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_prototype2_by_hand),
      cmocka_unit_test(test_prototype1_crane_load),
      cmocka_unit_test(test_cli),
      cmocka_unit_test(test_catalog_refused),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

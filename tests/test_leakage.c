/* test_leakage.c - the leakage-line analysis: the paper's closed forms (eqs 14-25), the
 * identity of Case IV, agreement of the simulated line-B drift with the balances, and the
 * paper's conclusion on prototype2 (only Case I meets the leakage-line limits). */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static ddh_ddh_topology topology(void) {
  ddh_model *m = tu_load("prototype2", NULL);
  ddh_ddh_topology t;
  ddh_error err = {0};
  if (ddh_ddh_find(m, &t, &err)) {
    fail_msg("%s", err.msg);
  }
  assert_string_equal(ddh_model_component_name(m, t.p1), "p1");
  assert_string_equal(ddh_model_component_name(m, t.p2), "p2");
  assert_string_equal(ddh_model_node_name(m, t.node_a), "line_a");
  assert_string_equal(ddh_model_node_name(m, t.node_b), "line_b");
  assert_string_equal(ddh_model_node_name(m, t.node_c), "line_c");
  ddh_model_free(m);
  return t;
}

/* The paper's equations as printed, per phase (eqs 14-24) and for the cycle (16, 19, 25). */
static void test_closed_forms(void **state) {
  (void)state;
  ddh_ddh_topology t = topology();
  assert_near(t.ra, 0.75, 1e-15);
  assert_near(t.rq, 8.0 / 11.0, 1e-15);
  assert_near(t.stroke, 0.4, 1e-15);
  const double la = t.stroke * t.a1, ra = t.ra, rq = t.rq;
  const double etas[] = {0.7, 0.8, 0.85, 0.9, 0.95, 1.0};
  for (size_t i = 0; i < sizeof etas / sizeof etas[0]; i++) {
    double e = etas[i];
    double up[4] = {la * (ra - rq / e), la * (ra + (1 - e) / e - rq),
                    la * (ra + (1 - e) / e - rq / e), la * (ra - rq)};
    double down[4] = {la * (e * rq - ra), la * (rq + 1 - e - ra), la * (e * rq + 1 - e - ra),
                      la * (rq - ra)};
    double total[4] = {la * rq * (e - 1 / e), la * (1 / e - e),
                       /* eq 22 as printed reads (R_Q - 1)(1/eta - eta): the sum of its own
                        * eqs 20 and 21 is (1 - R_Q)(1/eta - eta), a sign erratum */
                       la * (1 - rq) * (1 / e - e), 0.0};
    for (int k = 0; k < 4; k++) {
      ddh_leakage_volumes v = ddh_leakage_analytic(&t, k, e);
      double tol = 1e-14 * la;
      assert_near(v.up, up[k], tol);
      assert_near(v.down, down[k], tol);
      assert_near(v.total, total[k], tol);
    }
    /* the printed eq 22 has the opposite sign */
    assert_near(ddh_leakage_analytic(&t, 2, e).total, -la * (rq - 1) * (1 / e - e), 1e-14 * la);
  }
}

/* Case IV is insensitive to the volumetric efficiency: its cycle balance is zero. */
static void test_case_iv_identity(void **state) {
  (void)state;
  ddh_ddh_topology t = topology();
  for (double e = 0.5; e <= 1.0; e += 0.01) {
    assert_true(fabs(ddh_leakage_analytic(&t, 3, e).total) < 1e-18);
  }
}

/* Under the paper's assumptions (only speed-proportional leakage, eta 0.9) the simulated
 * oil gained by line B in each phase equals the balance for the stroke actually travelled. */
static void test_simulated_drift_matches(void **state) {
  (void)state;
  ddh_ddh_topology t = topology();
  const char *sets[] = {
      "p1.volumetric_efficiency=1", "p2.volumetric_efficiency=1", "p1.drag_leakage=0.1",
      "p2.drag_leakage=0.1",
      ("scenario.motor_speed=[[0 s,0 rpm],[1 s,0 rpm],[1.2 s,1000 rpm],[5.5 s,1000 rpm],[5.7 s,0 "
       "rpm],[7 s,0 rpm],[7.2 s,-1000 rpm],[10.5 s,-1000 rpm],[10.7 s,0 rpm]]")};
  for (int k = 0; k < DDH_LEAKAGE_CASES; k++) {
    ddh_leakage_run r;
    ddh_error err = {0};
    if (ddh_leakage_simulate(tu_model("prototype2"), sets, 5, k, &r, &err)) {
      fail_msg("%s", err.msg);
    }
    ddh_leakage_volumes v = ddh_leakage_analytic(&t, k, 0.9);
    double up = v.up * r.stroke_up / t.stroke, down = v.down * r.stroke_down / t.stroke;
    print_message("case %s: lift %.2f cm3 (balance %.2f), lowering %.2f cm3 (balance %.2f)\n",
                  ddh_leakage_case_name[k], 1e6 * r.dv_up, 1e6 * up, 1e6 * r.dv_down, 1e6 * down);
    assert_true(r.stroke_up > 0.2 && r.stroke_down > 0.2);
    assert_near(r.dv_up, up, 0.02 * fabs(up) + 0.5e-6);
    assert_near(r.dv_down, down, 0.02 * fabs(down) + 0.5e-6);
  }
}

/* The paper's conclusion: only Case I keeps both leakage lines within their limits. */
static void test_only_case_i(void **state) {
  (void)state;
  for (int k = 0; k < DDH_LEAKAGE_CASES; k++) {
    ddh_leakage_run r;
    ddh_error err = {0};
    if (ddh_leakage_simulate(tu_model("prototype2"), NULL, 0, k, &r, &err)) {
      fail_msg("%s", err.msg);
    }
    print_message("case %s: drains peak %.3f / %.3f MPa, mean %.3f / %.3f MPa (gauge): %s\n",
                  ddh_leakage_case_name[k], 1e-6 * r.pump[0].p_peak, 1e-6 * r.pump[1].p_peak,
                  1e-6 * r.pump[0].p_mean, 1e-6 * r.pump[1].p_mean, r.reason);
    assert_int_equal(r.ok, k == 0);
    assert_near(r.pump[0].limit, 0.3e6, 1e-6);
    assert_near(r.pump[0].limit_short, 1e6, 1e-6);
  }
}

/* A model without the paper's DDH topology is refused with a reason. */
static void test_wrong_topology(void **state) {
  (void)state;
  ddh_model *m = tu_load("prototype2", (const char *[]){"p2.a=line_c", "p2.b=line_a", NULL});
  ddh_ddh_topology t;
  ddh_error err = {0};
  assert_int_not_equal(ddh_ddh_find(m, &t, &err), DDH_OK);
  assert_non_null(strstr(err.msg, "pump"));
  ddh_model_free(m);
}

/* behind a holding valve (prototype2-position: P1 feeds line_c, the valve joins it to the
 * cylinder's cap) the unit is found all the same, and the analysis runs */
static void test_through_a_valve(void **state) {
  (void)state;
  ddh_model *m = tu_load("prototype2-position", NULL);
  ddh_ddh_topology t;
  ddh_error err = {0};
  assert_int_equal(ddh_ddh_find(m, &t, &err), DDH_OK);
  assert_string_equal(ddh_model_node_name(m, t.node_c), "cap");
  assert_string_equal(ddh_model_node_name(m, t.node_a), "line_a");
  assert_string_equal(ddh_model_node_name(m, t.node_b), "line_b");
  assert_float_equal(t.rq, 8.0 / 11.0, 1e-12);
  assert_string_equal(ddh_model_component_name(m, t.p1), "p1");
  ddh_model_free(m);
  char out[1 << 12];
  assert_int_equal(tu_sh(out, sizeof out, "%s leakage %s", DDH_EXE, tu_model("prototype2-position")),
                   0);
  assert_non_null(strstr(out, "R_Q = 0.7273"));
}

static void test_cli(void **state) {
  (void)state;
  char out[1 << 15];
  assert_int_equal(tu_sh(out, sizeof out, "%s leakage %s --eta 0.9 --sweep 0.7:1.0:0.1", DDH_EXE,
                         tu_model("prototype2")),
                   0);
  assert_non_null(strstr(out, "R_Q = 0.7273"));
  assert_non_null(strstr(out, "IV"));
  assert_int_equal(tu_sh(out, sizeof out, "%s leakage %s --csv --sweep 0.7:1.0:0.01", DDH_EXE,
                         tu_model("prototype2")),
                   0);
  assert_int_equal(strncmp(out, "eta_v,case_I_m3,case_II_m3,case_III_m3,case_IV_m3\n", 50), 0);
  int lines = 0;
  for (const char *p = out; *p; p++) {
    lines += *p == '\n';
  }
  assert_int_equal(lines, 32); /* header + 31 points */
  /* one cycle: the paper's conclusion, only Case I within the limits */
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s leakage %s --simulate --cycles 1 --json | python3 -c 'import json,sys; "
                         "d=json.load(sys.stdin); print([c[\"simulated\"][\"verdict\"] for c in "
                         "d[\"cases\"]])'",
                         DDH_EXE, tu_model("prototype2")),
                   0);
  assert_non_null(strstr(out, "['ok', 'fails', 'fails', 'fails']"));
  /* durable operation (12.7, the default five cycles): Case I's drain stays above 0.3 MPa
   * longer than 5 s in one stretch and line A climbs every cycle: not cycle-stable */
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s leakage %s --simulate --json | python3 -c 'import json,sys; "
                         "c=json.load(sys.stdin)[\"cases\"][0][\"simulated\"]; "
                         "print(c[\"verdict\"], c[\"cycles\"], c[\"cycle_stable\"], "
                         "round(c[\"pumps\"][\"p1\"][\"longest_above_limit_s\"], 1), "
                         "all(d > 0 for d in c[\"drift_per_cycle_Pa\"][\"line_a\"]))'",
                         DDH_EXE, tu_model("prototype2")),
                   0);
  print_message("Case I over 5 cycles: %s", out);
  assert_non_null(strstr(out, "fails 5 False"));
  assert_non_null(strstr(out, "True")); /* line A rises in every cycle */
  double longest = atof(strstr(out, "False") + 6);
  assert_true(longest > 5.0);
  assert_int_equal(tu_sh(out, sizeof out, "%s leakage %s --eta 1.5", DDH_EXE, tu_model("prototype2")),
                   2);
  assert_int_equal(tu_sh(out, sizeof out, "%s leakage %s --sweep 1:0.5:0.1", DDH_EXE,
                         tu_model("prototype2")),
                   2);
  assert_int_equal(tu_sh(out, sizeof out, "%s leakage %s", DDH_EXE, tu_model("prototype1")), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_closed_forms),    cmocka_unit_test(test_case_iv_identity),
      cmocka_unit_test(test_simulated_drift_matches), cmocka_unit_test(test_only_case_i),
      cmocka_unit_test(test_wrong_topology),  cmocka_unit_test(test_through_a_valve),
      cmocka_unit_test(test_cli),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

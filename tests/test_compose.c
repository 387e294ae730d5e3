/* test_compose.c - model composition: YAML anchors, aliases and merge keys; instances of a
 * sub-model under a name prefix with their own overrides; and the errors of both. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* load text as if it were a file in models/ (so instances find prototype2.yaml there) */
static ddh_status load_text(const char *text, const char *const *sets, ddh_model **m,
                            ddh_error *err) {
  ddh_spec *s = NULL;
  ddh_status st = ddh_spec_load_string(text, DDH_MODELS "/composed.yaml", &s, err);
  for (int i = 0; !st && sets && sets[i]; i++) {
    st = ddh_spec_set(s, sets[i], err);
  }
  if (!st) {
    st = ddh_model_compile(s, m, err);
  }
  ddh_spec_free(s);
  return st;
}

static void expect_error(const char *text, const char *needle) {
  ddh_model *m = NULL;
  ddh_error err = {0};
  ddh_status st = load_text(text, NULL, &m, &err);
  if (st == DDH_OK) {
    ddh_model_free(m);
    fail_msg("accepted; expected an error with \"%s\"", needle);
  }
  if (!strstr(err.msg, needle)) {
    fail_msg("error \"%s\" does not say \"%s\"", err.msg, needle);
  }
  print_message("refused: %s\n", err.msg);
}

static double param(const ddh_model *m, const char *key) {
  double v = NAN;
  assert_int_equal(ddh_model_param(m, key, &v), DDH_OK);
  return v;
}

/* anchors in a templates: block, aliases and merge keys (<<:) with a key of its own that
 * wins over the merged one */
static void test_aliases(void **state) {
  (void)state;
  const char *text = "templates:\n"
                     "  acc: &acc {type: accumulator, volume: 1 L, precharge: 0.15 MPa}\n"
                     "  line: &line {volume: 0.1 L, initial_pressure: 0.4 MPa}\n"
                     "nodes:\n"
                     "  a: *line\n"
                     "  b: {<<: *line, initial_pressure: 0.9 MPa}\n"
                     "components:\n"
                     "  acc_a: {<<: *acc, port: a}\n"
                     "  acc_b: {<<: *acc, port: b, precharge: 0.36 MPa}\n"
                     "  o: {type: orifice, a: a, b: b, diameter: 1 mm}\n"
                     "scenario: {duration: 1 s}\n";
  ddh_model *m = NULL;
  ddh_error err;
  if (load_text(text, NULL, &m, &err)) {
    fail_msg("%s", err.msg);
  }
  assert_near(param(m, "acc_a.precharge"), 0.15e6, 1e-6);
  assert_near(param(m, "acc_b.precharge"), 0.36e6, 1e-6);
  assert_near(param(m, "acc_b.volume"), 1e-3, 1e-12);
  assert_near(param(m, "b.initial_pressure"), 0.9e6, 1e-6);
  assert_near(param(m, "a.volume"), 1e-4, 1e-12);
  ddh_model_free(m);
}

/* a "billion laughs" document: nine levels of ten aliases are refused before expansion */
static void test_alias_bomb(void **state) {
  (void)state;
  char text[2048] = "templates:\n  l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; i++) {
    char row[160];
    snprintf(row, sizeof row,
             "  l%d: &l%d [*l%d, *l%d, *l%d, *l%d, *l%d, *l%d, *l%d, *l%d, *l%d, *l%d]\n", i, i,
             i - 1, i - 1, i - 1, i - 1, i - 1, i - 1, i - 1, i - 1, i - 1, i - 1);
    strcat(text, row);
  }
  expect_error(text, "expand to more than");
  /* an alias without its anchor is said as such, with its line; a bad merge key with
   * line and column */
  expect_error("nodes:\n  n: {volume: 1 L}\nx: *nowhere\n", ":3: YAML alias *nowhere: no anchor");
  expect_error("x: &a 1\n<<: *a\n", ":2:6: YAML anchors and aliases could not be resolved: "
                                      "invalid merge key value");
}

/* two instances of prototype2: prefixed names, each unit's overrides only in that unit, and
 * each zone's run is prototype2's own */
static void test_instances(void **state) {
  (void)state;
  const char *text = "instances:\n"
                     "  z1: {model: prototype2.yaml}\n"
                     "  z2: {model: prototype2.yaml, set: {payload.mass: 100 kg}}\n"
                     "  right: {model: prototype2.yaml, prefix: r_,\n"
                     "          set: {scenario.motor_speed: [[0 s, 0 rpm], [1 s, 500 rpm]]}}\n";
  ddh_model *m = NULL;
  ddh_error err;
  if (load_text(text, NULL, &m, &err)) {
    fail_msg("%s", err.msg);
  }
  assert_int_equal(ddh_model_node_count(m), 12); /* 3 x (3 lines and the motor's shaft) */
  assert_int_equal(ddh_model_component_count(m), 21);
  assert_true(ddh_model_component_index(m, "z1_p1") >= 0);
  assert_true(ddh_model_component_index(m, "r_motor") >= 0);
  assert_string_equal(ddh_model_component_port(m, ddh_model_component_index(m, "z2_p1"), "a"),
                      "z2_line_a");
  assert_near(param(m, "z1_payload.mass"), 150, 1e-12);
  assert_near(param(m, "z2_payload.mass"), 100, 1e-12);
  assert_near(param(m, "r_payload.mass"), 150, 1e-12);
  assert_near(ddh_model_duration(m), 14, 0);
  ddh_model_free(m);

  /* the zone's run against prototype2 alone */
  const char *cols[] = {"cylinder.position_m", NULL};
  tu_run one;
  tu_simulate(&one, "prototype2", NULL, NULL, cols);
  const char *zcols[] = {"z1_cylinder.position_m", "z2_cylinder.position_m", NULL};
  tu_run two;
  tu_simulate(&two, "bench/zones-2", NULL, NULL, zcols);
  double worst = 0;
  for (int i = 0; i < one.n && i < two.n; i++) {
    worst = fmax(worst, fabs(one.y[0][i] - two.y[0][i]));
    worst = fmax(worst, fabs(one.y[0][i] - two.y[1][i]));
  }
  print_message("zones-2 against prototype2: positions within %.3g m over the cycle\n", worst);
  assert_int_equal(one.n, two.n);
  assert_true(worst < 1e-5);
  tu_free(&one);
  tu_free(&two);

  /* an override of the composed model reaches one zone only */
  const char *sets[] = {"z2_payload.mass=200kg", NULL};
  if (load_text(text, sets, &m, &err)) {
    fail_msg("%s", err.msg);
  }
  assert_near(param(m, "z2_payload.mass"), 200, 1e-12);
  assert_near(param(m, "z1_payload.mass"), 150, 1e-12);
  ddh_model_free(m);
}

static void test_instance_errors(void **state) {
  (void)state;
  expect_error("instances:\n  z1: {model: no-such-unit.yaml}\n", "composed.yaml:2: instances.z1: ");
  /* a file that includes itself */
  char dir[] = "/tmp/ddh-compose-XXXXXX", path[64];
  assert_non_null(mkdtemp(dir));
  snprintf(path, sizeof path, "%s/self.yaml", dir);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs("instances:\n  z1: {model: self.yaml}\n", f);
  assert_int_equal(fclose(f), 0);
  ddh_model *m = NULL;
  ddh_error err = {0};
  assert_int_not_equal(ddh_model_load(path, NULL, 0, &m, &err), DDH_OK);
  print_message("refused: %s\n", err.msg);
  assert_non_null(strstr(err.msg, "nested more than 8 deep"));
  assert_int_equal(remove(path), 0);
  assert_int_equal(remove(dir), 0);
  expect_error("instances:\n  z1: {model: prototype2.yaml}\n"
               "  z2: {model: prototype2.yaml, prefix: z1_}\n",
               "\"z1_line_a\" is already a node or component");
  expect_error("instances:\n  z1: {model: prototype2.yaml, set: {scenario.duration: 3 s}}\n"
               "  z2: {model: prototype2.yaml}\n",
               "instances.z2: scenario.duration = 14 s differs from");
  expect_error("instances:\n  z1: {model: prototype2.yaml, set: {payload.mas: 1 kg}}\n",
               "composed.yaml:2: z1_payload: unknown key \"mas\"");
  expect_error("instances:\n  z1: {modle: prototype2.yaml}\n", "expected model: FILE");
  expect_error("instances:\n  z1: {prefix: a_}\n", "model: FILE is required");
  expect_error("instances: [a, b]\n", "instances must be a mapping");
}

/* Instances of a model with the drive's program: each instance's controller: section is
 * its own drive, on its own axis; each tracks its own profile as well as the single axis
 * of prototype2-position does. */
static double tracking_rms(const tu_run *r, int xref, int x) {
  double se = 0;
  for (int i = 0; i < r->n; i++) {
    double e = r->y[xref][i] - r->y[x][i];
    se += e * e;
  }
  return sqrt(se / r->n);
}

static void test_instance_drives(void **state) {
  (void)state;
  ddh_run_opts o = {.every = 1e-3};
  const char *one_cols[] = {"controller.x_ref_m", "cylinder.position_m", NULL};
  tu_run one;
  tu_simulate(&one, "prototype2-position", NULL, &o, one_cols);
  double rms1 = tracking_rms(&one, 0, 1);
  tu_free(&one);
  const char *cols[] = {
      "z1_controller.x_ref_m",  "z1_cylinder.position_m", "z2_controller.x_ref_m",
      "z2_cylinder.position_m", "z3_controller.x_ref_m",  "z3_cylinder.position_m",
      "z4_controller.x_ref_m",  "z4_cylinder.position_m", NULL};
  tu_run r;
  tu_simulate(&r, "bench/zones-position-4", NULL, &o, cols);
  assert_int_equal(ddh_drive_count(r.m), 4);
  assert_string_equal(ddh_drive_name(r.m, 2), "z3_controller");
  for (int z = 0; z < 4; z++) {
    double rms = tracking_rms(&r, 2 * z, 2 * z + 1);
    double top = tu_max(&r, 2 * z + 1, 0, 14);
    ddh_ctrl_status s;
    assert_int_equal(ddh_drive_status_get(r.m, r.d, z, &s), DDH_OK);
    print_message("zone %d: tracking %.4f mm RMS (one axis alone: %.4f mm), top %.2f mm, "
                  "fault %s\n",
                  z + 1, 1e3 * rms, 1e3 * rms1, 1e3 * top, s.fault_name);
    assert_true(rms <= 0.05e-3 || rms <= 1.1 * rms1);
    assert_near(top, 0.300 - 0.010 * z, 0.5e-3);
    assert_int_equal(s.fault, 0);
  }
  /* a command input reaches its own drive only */
  ddh_data *d = r.d;
  assert_int_equal(ddh_set_input(r.m, d, "z2_controller.position", 0.1), DDH_OK);
  assert_int_equal(ddh_set_input(r.m, d, "z9_controller.position", 0.1), DDH_ERR_KEY);
  tu_free(&r);
}

/* the model's own settings win over those its instances bring */
static void test_instance_settings(void **state) {
  (void)state;
  const char *text = "scenario: {duration: 2 s}\n"
                     "fluid: {density: 880 kg/m3}\n"
                     "instances:\n"
                     "  z1: {model: prototype2.yaml}\n";
  ddh_model *m = NULL;
  ddh_error err;
  if (load_text(text, NULL, &m, &err)) {
    fail_msg("%s", err.msg);
  }
  assert_near(ddh_model_duration(m), 2, 0);
  assert_near(param(m, "fluid.density"), 880, 1e-12);
  ddh_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_aliases),           cmocka_unit_test(test_alias_bomb),
      cmocka_unit_test(test_instances),         cmocka_unit_test(test_instance_errors),
      cmocka_unit_test(test_instance_settings), cmocka_unit_test(test_instance_drives),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

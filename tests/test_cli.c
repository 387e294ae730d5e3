/* test_cli.c - the ddh command as a user meets it: help, version, params, check, simulate
 * with CSV and JSON output, usage errors. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char out[1 << 16];

static void test_help_version(void **state) {
  (void)state;
  assert_int_equal(tu_sh(out, sizeof out, "%s --version", DDH_EXE), 0);
  assert_non_null(strstr(out, DDH_VERSION_STRING));
  assert_int_equal(tu_sh(out, sizeof out, "%s --help", DDH_EXE), 0);
  assert_non_null(strstr(out, "simulate"));
  const char *cmds[] = {"simulate", "check", "params",  "leakage", "energy", "sweep",
                        "fit",      "size",  "plot",    "figures", "report", "thermal"};
  for (int i = 0; i < 12; i++) {
    assert_int_equal(tu_sh(out, sizeof out, "%s %s --help", DDH_EXE, cmds[i]), 0);
    assert_non_null(strstr(out, "usage: ddh"));
    assert_int_equal(tu_sh(out, sizeof out, "%s help %s", DDH_EXE, cmds[i]), 0);
    assert_non_null(strstr(out, "usage: ddh"));
  }
  assert_int_equal(tu_sh(out, sizeof out, "%s frobnicate", DDH_EXE), 2);
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate", DDH_EXE), 2);
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate x.yaml --bogus", DDH_EXE), 2);
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate x.yaml --every 5kg", DDH_EXE), 2);
}

static void test_params(void **state) {
  (void)state;
  assert_int_equal(tu_sh(out, sizeof out, "%s params", DDH_EXE), 0);
  const char *types[] = {"pmsm", "pump", "cylinder", "accumulator", "mass", "boom", "check_valve",
                         "relief_valve", "orifice", "hose", "tank", "gearbox", "node", "fluid"};
  for (size_t i = 0; i < sizeof types / sizeof types[0]; i++) {
    assert_non_null(strstr(out, types[i]));
  }
  assert_int_equal(tu_sh(out, sizeof out, "%s params pump", DDH_EXE), 0);
  assert_non_null(strstr(out, "displacement"));
  assert_non_null(strstr(out, "cm3/rev"));
  assert_non_null(strstr(out, "drain"));
  assert_int_equal(tu_sh(out, sizeof out, "%s params fluid", DDH_EXE), 0);
  assert_non_null(strstr(out, "46")); /* the default viscosity shown in cSt */
  assert_int_equal(tu_sh(out, sizeof out, "%s params nosuch", DDH_EXE), 1);
  /* a type's run-time inputs, from its table: a payload's force and mass, and none for a pump */
  assert_int_equal(tu_sh(out, sizeof out, "%s params mass", DDH_EXE), 0);
  assert_non_null(strstr(out, "inputs while it runs"));
  assert_non_null(strstr(out, "force_in (always)"));
  assert_non_null(strstr(out, "mass_in (always)"));
  assert_int_equal(tu_sh(out, sizeof out, "%s params pump", DDH_EXE), 0);
  assert_null(strstr(out, "inputs while it runs"));
}

static void test_check(void **state) {
  (void)state;
  const char *models[] = {"prototype1", "prototype2", "prototype2-acc-a-only", "prototype2-case-2",
                          "prototype2-case-3", "prototype2-case-4", "prototype1-fig14"};
  for (int i = 0; i < 7; i++) {
    assert_int_equal(tu_sh(out, sizeof out, "%s check %s", DDH_EXE, tu_model(models[i])), 0);
    assert_non_null(strstr(out, "ok"));
  }
  assert_int_equal(tu_sh(out, sizeof out, "%s check %s --set p1.drain=line_b", DDH_EXE,
                         tu_model("prototype2")),
                   0);
}

/* ddh thermal: a few cycles, as JSON and with its figure; usage errors; a model without a
 * thermal network (the lumped estimate) */
static void test_thermal_command(void **state) {
  (void)state;
  char dir[] = "/tmp/ddh-th-XXXXXX";
  assert_non_null(mkdtemp(dir));
  assert_int_equal(tu_sh(out, sizeof out, "%s thermal %s --cycles 3 --json --plot %s/t.png",
                         DDH_EXE, tu_model("prototype2-thermal"), dir),
                   0);
  const char *keys[] = {"\"cycles\": 3", "\"settled\": false", "\"oil\": \"oil\"",
                        "\"equilibrium_K\"", "\"motor_housing\"", "\"cooling_W\": 0"};
  for (int i = 0; i < 6; i++) {
    if (!strstr(out, keys[i])) {
      fail_msg("ddh thermal --json lacks %s: %s", keys[i], out);
    }
  }
  char png[300];
  snprintf(png, sizeof png, "%s/t.png", dir);
  assert_int_equal(access(png, F_OK), 0);
  unlink(png);
  assert_int_equal(rmdir(dir), 0);
  assert_int_equal(tu_sh(out, sizeof out, "%s thermal %s --hours 0.01h", DDH_EXE,
                         tu_model("prototype2-thermal")),
                   0);
  assert_non_null(strstr(out, "3 cycles of 14 s"));
  assert_non_null(strstr(out, "(the oil)"));
  assert_int_equal(tu_sh(out, sizeof out, "%s thermal %s --rate 5kg", DDH_EXE,
                         tu_model("prototype2-thermal")),
                   2);
  /* without a network: the lumped oil, its options */
  assert_int_equal(tu_sh(out, sizeof out, "%s thermal %s --conductance 6W/K --ambient 0degC --json",
                         DDH_EXE, tu_model("prototype2")),
                   0);
  const char *lk[] = {"\"method\": \"lumped\"", "\"runs\": 1", "\"conductance_W_K\": 6",
                      "\"ambient_K\": 273.15"};
  for (int i = 0; i < 4; i++) {
    if (!strstr(out, lk[i])) {
      fail_msg("ddh thermal (lumped) --json lacks %s: %s", lk[i], out);
    }
  }
  assert_int_equal(tu_sh(out, sizeof out, "%s thermal %s --conductance -1W/K", DDH_EXE,
                         tu_model("prototype2")),
                   2);
}

/* --out NAME.mat: a MATLAB level-5 MAT-file; a failing run leaves nothing behind */
static void test_simulate_mat(void **state) {
  (void)state;
  char dir[] = "/tmp/ddh-mat-XXXXXX";
  assert_non_null(mkdtemp(dir));
  char mat[512];
  snprintf(mat, sizeof mat, "%s/run.mat", dir);
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s --out %s --every 0.1s", DDH_EXE,
                         tu_model("prototype2"), mat),
                   0);
  assert_non_null(strstr(out, "wrote"));
  FILE *f = fopen(mat, "rb");
  assert_non_null(f);
  char head[128] = {0};
  assert_int_equal(fread(head, 1, sizeof head, f), sizeof head);
  fseek(f, 0, SEEK_END);
  long size = ftell(f);
  fclose(f);
  assert_int_equal(strncmp(head, "MATLAB 5.0 MAT-file", 19), 0);
  assert_true(size > 141 * 44 * 8); /* 141 rows of 44 doubles, and the summary */
  unlink(mat);
  /* a run that fails, and a folder that does not exist: exit 1, no file */
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s --out %s --set payload.mass=-1kg",
                         DDH_EXE, tu_model("prototype2"), mat),
                   1);
  assert_int_equal(access(mat, F_OK), -1);
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s --out %s/no/such/run.mat", DDH_EXE,
                         tu_model("prototype2"), dir),
                   1);
  assert_non_null(strstr(out, "no/such/run.mat"));
  assert_int_equal(rmdir(dir), 0);
}

static void test_simulate_csv_json(void **state) {
  (void)state;
  char csv[] = "/tmp/ddh-cli-XXXXXX";
  int fd = mkstemp(csv);
  assert_true(fd >= 0);
  close(fd);
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s --out %s --every 0.1s --set payload.mass=200kg",
                         DDH_EXE, tu_model("prototype2"), csv),
                   0);
  assert_non_null(strstr(out, "line_b"));
  assert_non_null(strstr(out, "residual"));
  FILE *f = fopen(csv, "r");
  assert_non_null(f);
  char header[8192];
  assert_non_null(fgets(header, sizeof header, f));
  assert_int_equal(strncmp(header, "time_s,", 7), 0);
  const char *names[] = {"cylinder.position_m", "line_b.p_Pa", "motor.speed_rad_s",
                         "motor.torque_Nm", "acc_b.oil_volume_m3", "p1.drain_flow_m3_s"};
  for (int i = 0; i < 6; i++) {
    assert_non_null(strstr(header, names[i]));
  }
  int rows = 0;
  char line[8192];
  while (fgets(line, sizeof line, f)) {
    rows++;
    assert_null(strstr(line, "nan"));
    if (rows == 2) { /* the shortest decimals that read back: 0.1, not 0.1000000000000000056 */
      assert_int_equal(strncmp(line, "0.1,", 4), 0);
    }
  }
  fclose(f);
  assert_int_equal(rows, 141); /* 0 .. 14 s every 0.1 s */
  unlink(csv);
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s --json --t-end 2s", DDH_EXE,
                         tu_model("prototype2")),
                   0);
  const char *keys[] = {"\"final\"",         "\"position_m\"",
                        "\"nodes\"",         "\"p_min_Pa\"",
                        "\"p_max_Pa\"",      "\"energy_J\"",
                        "\"electrical_in\"", "\"regenerated\"",
                        "\"shaft\"",         "\"potential_change\"",
                        "\"losses\"",        "\"p1.leakage\"",
                        "\"residual\"",      "\"solver\"",
                        "\"steps\"",         "\"rhs_evals\"",
                        "\"wall_s\"",        "\"integrator\": \"esdirk\""};
  for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
    if (!strstr(out, keys[i])) {
      fail_msg("JSON lacks %s: %s", keys[i], out);
    }
  }
  /* a JSON checker from the system, where there is one */
  if (access("/usr/bin/python3", X_OK) == 0) {
    assert_int_equal(tu_sh(out, sizeof out,
                           "%s simulate %s --json --t-end 1s | python3 -c 'import json,sys; "
                           "json.load(sys.stdin)'",
                           DDH_EXE, tu_model("prototype2")),
                     0);
  }
}

/* --t-end only stops a run earlier: beyond the scenario's end it is a usage error that
 * says how to lengthen the run (it ran to the scenario's end silently) */
static void test_t_end_beyond(void **state) {
  (void)state;
  assert_int_equal(
      tu_sh(out, sizeof out, "%s simulate %s --t-end 20s 2>&1", DDH_EXE, tu_model("prototype2")),
      2);
  assert_non_null(strstr(out, "after the scenario's end (14 s)"));
  assert_non_null(strstr(out, "--set scenario.duration=20s"));
  assert_int_equal(
      tu_sh(out, sizeof out, "%s simulate %s --t-end 1e300s 2>&1", DDH_EXE, tu_model("prototype2")),
      2);
}

/* the docs' parameter tables are the code's */
static void test_docs_in_sync(void **state) {
  (void)state;
  int rc = tu_sh(out, sizeof out, "%s/../scripts/gen-docs --check %s", DDH_MODELS, DDH_EXE);
  if (rc != 0) {
    fail_msg("%s", out);
  }
}

/* low pressures and ratings exceeded are reported (12.8): prototype1's P2 line at 17 kPa
 * and the A-only rod side at 19 kPa were above the 2 kPa cavitation count, and 30.8 MPa
 * against a 25 MPa pump passed without a word */
static void test_ratings_reported(void **state) {
  (void)state;
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s --json", DDH_EXE, tu_model("prototype1")),
                   0);
  assert_true(tu_json_number(out, "\"line_p2\"", "below_air_release_s") > 5.0);
  assert_true(isnan(tu_json_number(out, "\"solver\"", "fixed_step_s"))); /* esdirk: null */
  assert_true(tu_json_number(out, "\"p2.min_inlet_pressure\"", "time_beyond_s") > 5.0);
  assert_near(tu_json_number(out, "\"p2.min_inlet_pressure\"", "worst"), 16.7e3, 0.5e3);
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s", DDH_EXE, tu_model("prototype2-acc-a-only")),
                   0);
  assert_non_null(strstr(out, "line_b            0.0193"));
  assert_non_null(strstr(out, "(below air release"));
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s simulate %s --json --set p1.volumetric_efficiency=1 --set "
                         "p2.volumetric_efficiency=1 --set p1.hydromechanical_efficiency=1 --set "
                         "p2.hydromechanical_efficiency=1",
                         DDH_EXE, tu_model("prototype2-acc-a-only")),
                   0);
  double worst = tu_json_number(out, "\"p2.max_pressure\"", "worst");
  print_message("A-only with ideal pumps: line B up to %.2f MPa against 25 MPa for %.2f s\n",
                1e-6 * worst, tu_json_number(out, "\"p2.max_pressure\"", "time_beyond_s"));
  assert_true(worst > 30e6);
  assert_true(tu_json_number(out, "\"p2.max_pressure\"", "first_beyond_s") > 0);
  /* the shipped prototype2 stays within every rating */
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s", DDH_EXE, tu_model("prototype2")), 0);
  assert_null(strstr(out, "RATING"));
}

/* the small things a user meets (13.15), each of which passed or misled before */
static void test_small_things(void **state) {
  (void)state;
  char path[] = "/tmp/ddh-small-XXXXXX";
  int fd = mkstemp(path);
  close(fd);
  char *model = tu_slurp(tu_model("prototype2"));
  /* a node or component named like a section */
  const char *renames[][2] = {{"  line_c:", "  scenario:"}, {"  payload:", "  fluid:"}};
  for (int k = 0; k < 2; k++) {
    char *at = strstr(model, renames[k][0]);
    assert_non_null(at);
    FILE *f = fopen(path, "w");
    fwrite(model, 1, (size_t)(at - model), f);
    fputs(renames[k][1], f);
    fputs(at + strlen(renames[k][0]), f);
    fclose(f);
    assert_int_equal(tu_sh(out, sizeof out, "%s check %s", DDH_EXE, path), 1);
    assert_non_null(strstr(out, "is the name of a section"));
  }
  /* more than 256 --set: the message names the command that was run */
  char cmd[4000]; /* what tu_sh takes */
  int n = snprintf(cmd, sizeof cmd, "%s check %s", DDH_EXE, tu_model("prototype2"));
  for (int k = 0; k < 260; k++) {
    n += snprintf(cmd + n, sizeof cmd - (size_t)n, " --set a.b=%d", k % 10);
  }
  assert_int_equal(tu_sh(out, sizeof out, "%s", cmd), 2);
  assert_non_null(strstr(out, "ddh check: at most 256"));
  /* --rtol and solver.rtol take one range */
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s --rtol 1e-13 --quiet", DDH_EXE,
                         tu_model("prototype2")),
                   2);
  assert_int_equal(tu_sh(out, sizeof out, "%s check %s --set solver.rtol=1e-13", DDH_EXE,
                         tu_model("prototype2")),
                   1);
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s simulate %s --rtol 1e-12 --quiet --set scenario.duration=0.1s",
                         DDH_EXE, tu_model("prototype2")),
                   0);
  /* --sankey with a wrong extension is refused before the audit is printed */
  assert_int_equal(tu_sh(out, sizeof out, "%s energy %s --sankey x.yaml", DDH_EXE,
                         tu_model("prototype2")),
                   2);
  assert_null(strstr(out, "energy audit"));
  /* an empty file, and a file of two documents */
  FILE *f = fopen(path, "w");
  fputs("# nothing but a comment\n", f);
  fclose(f);
  assert_int_equal(tu_sh(out, sizeof out, "%s check %s", DDH_EXE, path), 1);
  assert_non_null(strstr(out, "empty"));
  assert_null(strstr(out, "fy_parse"));
  f = fopen(path, "w");
  fputs(model, f);
  fputs("---\nname: second\n", f);
  fclose(f);
  assert_int_equal(tu_sh(out, sizeof out, "%s check %s", DDH_EXE, path), 1);
  assert_non_null(strstr(out, "a second YAML document"));
  /* the summary says which overrides changed the described model */
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s --set p1.drain=line_b", DDH_EXE,
                         tu_model("prototype2")),
                   0);
  assert_non_null(strstr(out, "leakage Case I\n  with --set p1.drain=line_b"));
  /* a speed table's values carry their unit, within the motor's limit */
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s check %s --set 'scenario.motor_speed=[[0 s, 0], [1 s, 100]]'",
                         DDH_EXE, tu_model("prototype2")),
                   1);
  assert_non_null(strstr(out, "has no unit; write 100 rpm or 100 rad/s"));
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s check %s --set 'scenario.motor_speed=[[0 s, 0 rpm], [1 s, 99999 rpm]]'",
                         DDH_EXE, tu_model("prototype2")),
                   1);
  assert_non_null(strstr(out, "is beyond motor.max_speed"));
  free(model);
  unlink(path);
}

/* a machine's analyses take its zone: --cylinder NAME, asked for where there are several */
/* ddh energy --machine: the whole machine's energy, per shift; --shift needs --machine */
static void test_machine_energy(void **state) {
  (void)state;
  const char *gs = tu_model("zonal-two-axes-genset");
  assert_int_equal(tu_sh(out, sizeof out, "%s energy %s --machine --shift 8h --json", DDH_EXE, gs),
                   0);
  double litres = tu_json_number(out, "\"shift\"", "fuel_L");
  double cycles = tu_json_number(out, "\"shift\"", "cycles");
  double per = tu_json_number(out, "\"bus\"", "fuel_J");
  print_message("genset machine: %.4g L of fuel per 8-h shift (%.1f cycles, %.1f J a cycle)\n",
                litres, cycles, per);
  assert_near(cycles, 8 * 3600 / 14.0, 1e-6); /* printed to 10 digits */
  assert_true(litres > 0.5 && litres < 5.0);
  assert_int_equal(tu_sh(out, sizeof out, "%s energy %s --machine", DDH_EXE, gs), 0);
  assert_non_null(strstr(out, "arm_cylinder"));
  assert_non_null(strstr(out, "other zones used"));
  assert_int_equal(tu_sh(out, sizeof out, "%s energy %s --shift 8h", DDH_EXE, gs), 2);
  assert_non_null(strstr(out, "--shift goes with --machine"));
  assert_int_equal(tu_sh(out, sizeof out, "%s energy %s --machine --shift -1h", DDH_EXE, gs), 2);
}

/* ddh compare: the conventional and the zonal excavator over the first 5 s of their cycle
 * (the boom lowering: the zonal machine's battery takes energy back while the conventional
 * one burns fuel): the saving is what the two ledgers say, each ledger closes, the
 * actuators are matched by name with their tracking errors; usage errors */
static void test_compare(void **state) {
  (void)state;
  const char *ls = tu_model("excavator-ls");
  char zonal[512];
  snprintf(zonal, sizeof zonal, "%s", tu_model("excavator-zonal"));
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s compare %s %s --set-a scenario.duration=5s --set-b "
                         "scenario.duration=5s --json",
                         DDH_EXE, ls, zonal),
                   0);
  double a = tu_json_number(out, "\"a\"", "source_J"), b = tu_json_number(out, "\"b\"", "source_J");
  double sav = tu_json_number(out, "\"b\"", "saving_percent");
  print_message("compare, 5 s: LS %.1f kJ, zonal %.1f kJ, saving %.2f %%\n", 1e-3 * a, 1e-3 * b,
                sav);
  assert_true(a > 0 && b < 0 && sav > 100.0);
  assert_near(sav, 100.0 * (a - b) / a, 1e-6 * fabs(sav));
  assert_true(tu_json_number(out, "\"a\"", "fuel_J") > 0.9 * a);
  assert_true(tu_json_number(out, "\"b\"", "electrical_in_J") > 0);
  assert_true(fabs(tu_json_number(out, "\"a\"", "residual_J")) < 1e-3 * a);
  assert_true(isfinite(tu_json_number(out, "\"b\"", "stored_change_J")));
  assert_true(fabs(tu_json_number(out, "\"b\"", "residual_J")) <
              1e-3 * tu_json_number(out, "\"b\"", "electrical_in_J"));
  /* the boom cylinder in each: its error against its operator's or drive's reference */
  double ea = tu_json_number(out, "\"a\"", "error_max_m");
  double eb = tu_json_number(out, "\"b\"", "error_max_m");
  assert_true(ea > 0 && ea < 0.02 * 1.25 && eb > 0 && eb < 0.01 * 1.25);
  /* the swings, a rotary actuator each: a 20-degree turn put on both; its travel is its
   * reference's span, its error in rad, the electric swing's the smaller */
  const char *turn = "swing_op.angle_reference=[[0 s, 0 deg], [0.5 s, 0 deg], [2.5 s, 20 deg]]";
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s compare %s %s --set-a scenario.duration=3s --set-b "
                         "scenario.duration=3s --set-a '%s' --set-b '%s' --json",
                         DDH_EXE, ls, zonal, turn, turn),
                   0);
  double es[2];
  for (int k = 0; k < 2; k++) { /* a's swing comes first in the text, then b's */
    const char *sw = strstr(k ? strstr(out, "\"b\": {") : out, "\"swing\": {");
    assert_non_null(sw);
    assert_near(tu_json_number(sw, "{", "travel_rad"), 20 * DDH_PI / 180, 1e-9);
    double took = tu_json_number(sw, "{", "took_J");
    es[k] = tu_json_number(sw, "{", "error_max_rad");
    print_message("compare, swing %c: took %.2f kJ, largest error %.2f deg\n", k ? 'B' : 'A',
                  1e-3 * took, es[k] * 180 / DDH_PI);
    assert_true(took > 0 && es[k] > 0 && es[k] < 0.25 * 20 * DDH_PI / 180);
  }
  assert_true(es[1] < es[0]);
  /* the text form names the saving and the machines */
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s compare %s %s --set-a scenario.duration=2s --set-b "
                         "scenario.duration=2s",
                         DDH_EXE, ls, zonal),
                   0);
  assert_non_null(strstr(out, "saving of B against A"));
  assert_non_null(strstr(out, "excavator-ls"));
  assert_non_null(strstr(out, "boom_cyl error max [mm]"));
  assert_non_null(strstr(out, "swing error max [deg]"));
  assert_int_equal(tu_sh(out, sizeof out, "%s compare %s", DDH_EXE, ls), 2);
  assert_non_null(strstr(out, "two models are needed"));
  assert_int_equal(tu_sh(out, sizeof out, "%s compare %s %s --frobnicate", DDH_EXE, ls, zonal), 2);
  assert_int_equal(tu_sh(out, sizeof out, "%s compare %s %s --set-b nosuch.key=1", DDH_EXE, ls,
                         zonal),
                   1);
}

/* ddh size --machine: the two-unit machine on its cycle. Each cylinder is sized at the
 * largest speed of its run (nothing positions it: open loop), read here from an
 * in-process run; the motors' draw integrates their DC power (the ledger's electrical
 * input less what they regenerated, to the 10-ms trapezoids); the shift's figures follow
 * from it; the verdict fails (line A runs above the pumps' 0.3-MPa drain limit) and the
 * exit status says so. */
static void test_size_machine(void **state) {
  (void)state;
  const char *two = tu_model("two-zones-bus");
  assert_int_equal(tu_sh(out, sizeof out, "%s size %s --machine --shift 8h --json", DDH_EXE, two),
                   3);
  const char *cols[] = {"z1_cylinder.velocity_m_s", "z2_cylinder.velocity_m_s", NULL};
  tu_run r;
  ddh_run_opts o = {0};
  tu_simulate(&r, "two-zones-bus", NULL, &o, cols);
  for (int k = 0; k < 2; k++) {
    double v = fmax(tu_max(&r, k, 0, 1e9), -tu_min(&r, k, 0, 1e9));
    const char *u = strstr(out, k ? "\"z2_cylinder\"" : "\"z1_cylinder\"");
    assert_non_null(u);
    /* (the two runs stop their integrators at other times: they agree to the tolerance) */
    assert_near(tu_json_number(u, "", "speed_m_s"), v, 1e-4 * v);
    assert_non_null(strstr(u, "above the drain limit"));
  }
  double net = tu_item(r.m, r.d, "z1_motor.electrical_in") - tu_item(r.m, r.d, "z1_motor.regenerated") +
               tu_item(r.m, r.d, "z2_motor.electrical_in") - tu_item(r.m, r.d, "z2_motor.regenerated");
  tu_free(&r);
  const char *top = strstr(out, "\"demand_J\"");
  assert_non_null(top);
  double dem = tu_json_number(top, "", "demand_J"), cyc = tu_json_number(out, "", "cycles");
  double shift = tu_json_number(top, "", "shift_energy_J");
  print_message("size --machine: draw %.2f J per cycle against the ledger's %.2f J\n", dem, net);
  assert_true(fabs(dem - net) < 0.01 * net);
  assert_near(cyc, 8 * 3600 / 14.0, 1e-9 * cyc);
  assert_near(shift, dem * cyc, 1e-9 * shift);
  assert_near(tu_json_number(top, "", "battery_capacity_Ah"), shift / (560 * 0.8) / 3600,
              1e-9 * shift);
  assert_true(tu_json_number(top, "", "buffer_J") > 0 &&
              tu_json_number(top, "", "demand_peak_W") > tu_json_number(top, "", "demand_mean_W"));
  assert_non_null(strstr(out, "\"ok\": false}"));
  /* the text form; and the usage errors */
  assert_int_equal(tu_sh(out, sizeof out, "%s size %s --machine --battery-window 50%%", DDH_EXE,
                         two),
                   3);
  assert_non_null(strstr(out, "a shift of 8 h is 2057 cycles"));
  assert_non_null(strstr(out, "(50 % of it used)"));
  assert_int_equal(tu_sh(out, sizeof out, "%s size %s --machine --speed 0.1m/s", DDH_EXE, two), 2);
  assert_int_equal(tu_sh(out, sizeof out, "%s size %s --machine --shift -1h", DDH_EXE, two), 2);
}

static void test_zone_option(void **state) {
  (void)state;
  const char *two = tu_model("two-zones-bus");
  const char *cmds[] = {"energy %s", "leakage %s", "size %s --speed 0.06m/s"};
  for (int k = 0; k < 3; k++) {
    char cmd[600];
    snprintf(cmd, sizeof cmd, cmds[k], two);
    assert_int_equal(tu_sh(out, sizeof out, "%s %s", DDH_EXE, cmd), 1);
    assert_non_null(strstr(out, "the model has 2 cylinders; name one (--cylinder NAME)"));
    assert_int_equal(tu_sh(out, sizeof out, "%s %s --cylinder z1_motor", DDH_EXE, cmd), 1);
    assert_non_null(strstr(out, "\"z1_motor\" is not a cylinder of the model"));
    assert_int_equal(tu_sh(out, sizeof out, "%s %s --cylinder z2_cylinder", DDH_EXE, cmd), 0);
    assert_non_null(strstr(out, "z2_cylinder"));
  }
  /* ddh check lists a machine's zones */
  assert_int_equal(tu_sh(out, sizeof out, "%s check %s", DDH_EXE, two), 0);
  assert_non_null(strstr(out, "\non the bus: supply\n"));
  assert_non_null(strstr(out, "\nzone 0: z1_motor z1_p1 z1_p2 z1_cylinder"));
  assert_non_null(strstr(out, "\nzone 1: z2_motor"));
  assert_int_equal(tu_sh(out, sizeof out, "%s check %s", DDH_EXE, tu_model("prototype2")), 0);
  assert_null(strstr(out, "zone 0:"));
  /* each zone's own pumps: the leakage analysis names zone 2's */
  assert_int_equal(tu_sh(out, sizeof out, "%s leakage %s --cylinder z2_cylinder --json", DDH_EXE,
                         two),
                   0);
  assert_non_null(strstr(out, "\"p1\": \"z2_p1\", \"p2\": \"z2_p2\""));
  assert_int_equal(tu_sh(out, sizeof out, "%s energy %s --cylinder z1_cylinder --json", DDH_EXE,
                         two),
                   0);
  assert_non_null(strstr(out, "\"cylinder\": \"z1_cylinder\",\n  \"zone\": 0"));
  /* a sweep tabulates the positions of the cylinder named (zone 2 starts extended) */
  char csv[256];
  snprintf(csv, sizeof csv, "/tmp/ddh-cli-zone-%d.csv", (int)getpid());
  unlink(csv);
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s sweep %s --vary z2_payload.mass=100kg:200kg:2 --cylinder z2_cylinder "
                         "--out %s --quiet && cat %s",
                         DDH_EXE, two, csv, csv),
                   0);
  assert_non_null(strstr(out, "\n0,100,ok,0.30"));
  unlink(csv);
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s sweep %s --vary z2_payload.mass=100kg:200kg:2 --cylinder z2_motor "
                         "--out %s",
                         DDH_EXE, two, csv),
                   2);
  assert_non_null(strstr(out, "\"z2_motor\" is not a cylinder of the model"));
  assert_int_equal(access(csv, F_OK), -1);
  /* a model of one zone: the same audit with or without the option */
  char a[1 << 14];
  assert_int_equal(tu_sh(a, sizeof a, "%s energy %s --json", DDH_EXE, tu_model("prototype2")), 0);
  assert_int_equal(tu_sh(out, sizeof out, "%s energy %s --json --cylinder cylinder", DDH_EXE,
                         tu_model("prototype2")),
                   0);
  assert_string_equal(a, out);
  assert_non_null(strstr(out, "\"zone\": -1"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_docs_in_sync),
      cmocka_unit_test(test_help_version),
      cmocka_unit_test(test_params),
      cmocka_unit_test(test_check),
      cmocka_unit_test(test_simulate_csv_json), cmocka_unit_test(test_simulate_mat),
      cmocka_unit_test(test_thermal_command),
      cmocka_unit_test(test_t_end_beyond),
      cmocka_unit_test(test_small_things),
      cmocka_unit_test(test_ratings_reported),
      cmocka_unit_test(test_machine_energy),
      cmocka_unit_test(test_zone_option),
      cmocka_unit_test(test_compare),
      cmocka_unit_test(test_size_machine),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

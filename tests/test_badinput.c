/* test_badinput.c - broken model files and overrides: each gives a clear error (naming
 * file:line, key, value, allowed range where they apply), a non-zero exit from the CLI,
 * no crash and no output file left behind. Cases are edits of prototype2.yaml. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct bad {
  const char *what;
  const char *find, *replace; /* edit of prototype2.yaml (NULL: none) */
  const char *set;            /* an override (NULL: none) */
  const char *expect;         /* must appear in the message */
  int line;                   /* the message must name this line (0: not checked) */
} bad;

static const bad cases[] = {
    {"unknown key", "    displacement: 11 cm3/rev", "    displacment: 11 cm3/rev", NULL,
     "unknown key \"displacment\"", 39},
    {"missing port", "    b: line_c\n    drain: line_a\n", "    b: line_c\n", NULL,
     "missing port \"drain\"", 0},
    {"dangling node", "  line_c: {volume: 0.1 L}",
     "  line_c: {volume: 0.1 L}\n  line_x: {volume: 1 L}", NULL, "line_x is dangling", 0},
    {"unit mismatch", "    displacement: 11 cm3/rev", "    displacement: 11 MPa", NULL,
     "cannot be converted", 39},
    {"angle missing", "    displacement: 11 cm3/rev", "    displacement: 11 cm3", NULL,
     "names no angle", 39},
    {"unknown unit", "    displacement: 11 cm3/rev", "    displacement: 11 cubits/rev", NULL,
     "unknown unit", 39},
    {"not a number", "    precharge: 0.15 MPa", "    precharge: low", NULL, "not a number", 0},
    {"rod >= piston", "    rod_diameter: 30 mm", "    rod_diameter: 60 mm", NULL,
     "must be smaller than piston_diameter", 0},
    {"negative volume", "  line_a: {volume: 0.1 L,", "  line_a: {volume: -0.1 L,", NULL,
     "out of range (0 L", 20},
    {"precharge <= 0", "    precharge: 0.15 MPa", "    precharge: 0 MPa", NULL,
     "out of range (0 MPa", 0},
    {"efficiency > 1", "    volumetric_efficiency: 0.95       #",
     "    volumetric_efficiency: 1.2 #", NULL, "out of range (0, 1]", 0},
    {"unknown type", "    type: accumulator\n    port: line_b",
     "    type: acumulator\n    port: line_b", NULL, "unknown component type \"acumulator\"", 0},
    {"port names no node", "    a: line_b\n", "    a: line_x\n", NULL, "\"line_x\" is not a node",
     0},
    {"shaft is a pump", "    shaft: motor\n    displacement: 8",
     "    shaft: p1\n    displacement: 8", NULL, "a shaft is a pmsm or a gearbox", 0},
    {"load is a pump", "    load: payload", "    load: p2", NULL,
     "cylinder.load: \"p2\" is a pump; a load is a mass, a boom or an excavator", 0},
    {"a swing's front is a mass", "  payload:\n    type: mass",
     "  sw: {type: swing, shaft: motor, inertia: 1 kg.m2, front: payload}\n  payload:\n"
     "    type: mass",
     NULL, "sw.front: \"payload\" is a mass; a swing carries an excavator's front", 0},
    {"gearboxes in a circle", "  p2:", "  g1: {type: gearbox, input: g2}\n  g2: {type: gearbox, "
     "input: g1}\n  p2:", NULL, "the gearboxes driving it go round in a circle", 0},
    {"a node has the motor's shaft's name", "  line_c: {volume: 0.1 L}",
     "  line_c: {volume: 0.1 L}\n  motor_shaft: {volume: 0.1 L}", NULL,
     "its shaft would be node \"motor_shaft\", which the model has already", 0},
    {"YAML syntax", "  payload:\n    type: mass", "  payload:\n    type: [mass", NULL,
     "YAML syntax", 0},
    {"no scenario", "scenario:\n  duration: 14 s", "ending:\n  duration: 14 s", NULL,
     "unknown top-level key \"ending\"", 0},
    {"times not increasing", "[5.5 s, 1000 rpm], [5.7 s, 0 rpm]",
     "[5.5 s, 1000 rpm], [5.4 s, 0 rpm]", NULL, "must be later", 0},
    {"missing required", "    displacement: 8 cm3/rev\n", "", NULL, "missing key \"displacement\"",
     0},
    {"duplicate key", "    polytropic_index: 1.4\n  acc_b:",
     "    polytropic_index: 1.4\n    volume: 2 L\n  acc_b:", NULL, "duplicate key", 85},
    {"initial position beyond stroke", "    initial_position: 20 mm",
     "    initial_position: 500 mm", NULL, "outside the stroke", 0},
    {"node without initial pressure", "  line_a: {volume: 0.1 L, initial_pressure: 0.38 MPa}",
     "  line_a: {volume: 0.1 L}", NULL, "missing key \"initial_pressure\"", 0},
    {"load carried twice", "  payload:\n    type: mass\n    mass: 150 kg",
     "  payload:\n    type: mass\n    mass: 150 kg\n  cyl2: {type: cylinder, piston_diameter: 60 "
     "mm,"
     " rod_diameter: 30 mm, stroke: 400 mm, cap: line_c, rod: line_b, load: payload}",
     NULL, "already carried", 0},
    {"load carried by nothing", "  payload:\n    type: mass\n    mass: 150 kg",
     "  payload:\n    type: mass\n    mass: 150 kg\n  spare:\n    type: mass\n    mass: 5 kg",
     NULL, "spare: a mass must be carried by exactly one cylinder or boom", 0},
    {"table cell not a value", "[[0 s, 0 rpm], [1 s, 0 rpm]", "[[0 s, [0 rpm]], [1 s, 0 rpm]", NULL,
     "cells must be values", 0},
    {"set: unknown owner", NULL, NULL, "pump9.mass=3", "no node, component or section named", 0},
    {"set: no equals", NULL, NULL, "payload.mass", "expected NAME.KEY=VALUE", 0},
    {"set: out of range", NULL, NULL, "payload.mass=-5kg", "out of range (0 kg", 0},
    {"set: node missing", NULL, NULL, "p1.drain=line_x", "\"line_x\" is not a node", 0},
    {"set: unknown key", NULL, NULL, "payload.weight=5kg", "unknown key \"weight\"", 0},
    {"set: unit mismatch", NULL, NULL, "acc_b.precharge=0.4 kg", "cannot be converted", 0},
    {"set: rtol", NULL, NULL, "solver.rtol=2", "out of range", 0},
    {"set: table cut short", NULL, NULL, "scenario.motor_speed=[[0 s, 0 rpm], [1 s",
     "row 2 of the table must be a pair", 0},
    {"set: text after table", NULL, NULL, "scenario.motor_speed=[[0 s, 0 rpm]] x",
     "text after the table", 0},
    {"set: empty table", NULL, NULL, "scenario.motor_speed=[]", "must be a pair", 0},
    {"set: table row of three", NULL, NULL, "scenario.motor_speed=[[0 s, 0 rpm, 1]]",
     "must be a pair", 0},
};
#define NCASES ((int)(sizeof cases / sizeof cases[0]))

/* write the edited model to dir/case.yaml */
static void write_case(const bad *b, const char *path) {
  char *src = tu_slurp(tu_model("prototype2"));
  const char *at = b->find ? strstr(src, b->find) : NULL;
  if (b->find && !at) {
    fail_msg("%s: the edit does not apply: %s", b->what, b->find);
  }
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  if (at) {
    fwrite(src, 1, (size_t)(at - src), f);
    fputs(b->replace, f);
    fputs(at + strlen(b->find), f);
  } else {
    fputs(src, f);
  }
  fclose(f);
  free(src);
}

static void test_library_errors(void **state) {
  (void)state;
  char dir[] = "/tmp/ddh-bad-XXXXXX";
  assert_non_null(mkdtemp(dir));
  assert_true(NCASES >= 20);
  for (int i = 0; i < NCASES; i++) {
    const bad *b = &cases[i];
    char path[256];
    snprintf(path, sizeof path, "%s/case%02d.yaml", dir, i);
    write_case(b, path);
    ddh_error err = {0};
    ddh_model *m = NULL;
    const char *sets[1] = {b->set};
    ddh_status st = ddh_model_load(path, sets, b->set ? 1 : 0, &m, &err);
    if (st == DDH_OK) {
      fail_msg("case %d (%s) was accepted", i, b->what);
    }
    assert_null(m);
    if (!strstr(err.msg, b->expect)) {
      fail_msg("case %d (%s): message \"%s\" lacks \"%s\"", i, b->what, err.msg, b->expect);
    }
    /* file errors name the file; overrides name the override */
    const char *origin = b->set ? "--set" : path;
    if (!strstr(err.msg, origin) && !strstr(err.msg, b->set ? b->set : path)) {
      fail_msg("case %d (%s): message \"%s\" does not name %s", i, b->what, err.msg, origin);
    }
    if (b->line) {
      char tag[300];
      snprintf(tag, sizeof tag, "%s:%d:", path, b->line);
      if (!strstr(err.msg, tag)) {
        fail_msg("case %d (%s): message \"%s\" does not name line %d", i, b->what, err.msg, b->line);
      }
    }
    print_message("%-30s -> %s\n", b->what, err.msg);
    unlink(path);
  }
  rmdir(dir);
}

/* the command: exit status 1, the message on stderr, no CSV (nor temporary) left behind */
static void test_cli_errors(void **state) {
  (void)state;
  char dir[] = "/tmp/ddh-badcli-XXXXXX";
  assert_non_null(mkdtemp(dir));
  for (int i = 0; i < NCASES; i++) {
    const bad *b = &cases[i];
    char path[256], out[256], msg[4096];
    snprintf(path, sizeof path, "%s/case%02d.yaml", dir, i);
    snprintf(out, sizeof out, "%s/out%02d.csv", dir, i);
    write_case(b, path);
    int rc = b->set ? tu_sh(msg, sizeof msg, "%s simulate '%s' --set '%s' --out '%s'", DDH_EXE, path,
                            b->set, out)
                    : tu_sh(msg, sizeof msg, "%s simulate '%s' --out '%s'", DDH_EXE, path, out);
    if (rc != 1) {
      fail_msg("case %d (%s): exit status %d, output: %s", i, b->what, rc, msg);
    }
    assert_non_null(strstr(msg, "error"));
    assert_int_equal(access(out, F_OK), -1);
    unlink(path);
  }
  /* nothing else may remain in the folder (no .tmp files) */
  DIR *dp = opendir(dir);
  struct dirent *de;
  int left = 0;
  while ((de = readdir(dp))) {
    if (de->d_name[0] != '.') {
      left++;
      print_message("left behind: %s\n", de->d_name);
    }
  }
  closedir(dp);
  assert_int_equal(left, 0);
  rmdir(dir);
  /* a missing file and a run that cannot write its output */
  char msg[4096];
  assert_int_equal(tu_sh(msg, sizeof msg, "%s simulate /nonexistent/model.yaml", DDH_EXE), 1);
  assert_non_null(strstr(msg, "cannot open"));
  assert_int_equal(tu_sh(msg, sizeof msg, "%s simulate %s --out /nonexistent/dir/x.csv", DDH_EXE,
                         tu_model("prototype2")),
                   1);
  assert_non_null(strstr(msg, "cannot create"));
}

/* Domains: a port names a node of its own domain, and a node has the keys of its domain.
 * Each case makes two edits of prototype2.yaml; the message names the file, the line of
 * the component or node, and the expected domain. */
typedef struct bad_domain {
  const char *what;
  const char *find[2], *replace[2];
  const char *expect;
  int line;
} bad_domain;

static void test_domains(void **state) {
  (void)state;
  static const char *const line_c = "  line_c: {volume: 0.1 L}";
  static const char *const motor = "    dc_voltage: 560 V\n";
  static const bad_domain dcases[] = {
      {"pump port on a dc node",
       {line_c, NULL},
       {"  line_c: {domain: dc, capacitance: 1 mF, initial_voltage: 560 V}", NULL},
       "\"line_c\" is a dc node; the b port of a pump takes a hydraulic node",
       36},
      {"motor on a hydraulic node",
       {motor, NULL},
       {"    dc_voltage: 560 V\n    bus: line_a\n", NULL},
       "\"line_a\" is a hydraulic node; the bus port of a pmsm takes a dc node",
       25},
      {"dc node with a volume",
       {line_c, motor},
       {"  line_c: {volume: 0.1 L}\n  bus: {domain: dc, volume: 1 L, capacitance: 1 mF, "
        "initial_voltage: 560 V}",
        "    dc_voltage: 560 V\n    bus: bus\n"},
       "\"volume\" is a key of hydraulic nodes; a dc node has capacitance and initial_voltage",
       23},
      {"dc node without capacitance",
       {line_c, motor},
       {"  line_c: {volume: 0.1 L}\n  bus: {domain: dc, initial_voltage: 560 V}",
        "    dc_voltage: 560 V\n    bus: bus\n"},
       "missing key \"capacitance\" (a dc node, in mF)",
       23},
      {"hydraulic node with a capacitance",
       {line_c, NULL},
       {"  line_c: {volume: 0.1 L, capacitance: 1 mF}", NULL},
       "\"capacitance\" is a key of dc nodes",
       22},
      {"motor on a hydraulic shaft",
       {motor, NULL},
       {"    dc_voltage: 560 V\n    shaft: line_a\n", NULL},
       "\"line_a\" is a hydraulic node; the shaft port of a pmsm takes a rotational node",
       25},
      {"pump on a dc shaft",
       {line_c, "    shaft: motor\n    displacement: 11"},
       {"  line_c: {volume: 0.1 L}\n  bus: {domain: dc, capacitance: 1 mF, initial_voltage: 560 V}",
        "    shaft: bus\n    displacement: 11"},
       "\"bus\" is a dc node; the shaft port of a pump takes a rotational node",
       37},
      {"shaft node with a volume",
       {line_c, motor},
       {"  line_c: {volume: 0.1 L}\n  sh: {domain: rotational, volume: 1 L}",
        "    dc_voltage: 560 V\n    shaft: sh\n"},
       "\"volume\" is a key of hydraulic nodes; a rotational node has inertia and initial_speed",
       23},
      {"hydraulic node with an inertia",
       {line_c, NULL},
       {"  line_c: {volume: 0.1 L, inertia: 1 kg.m2}", NULL},
       "\"inertia\" is a key of rotational nodes",
       22},
      {"shaft with nothing to turn",
       {line_c, "    shaft: motor\n    displacement: 8 cm3/rev\n    a: line_b\n    b: line_a\n"
                "    drain: line_a\n    volumetric_efficiency: 0.95\n    hydromechanical_efficiency: "
                "0.88\n    rated_speed: 1500 rpm\n    rated_pressure: 10 MPa\n    inertia: 0.8e-5"},
       {"  line_c: {volume: 0.1 L}\n  sh: {domain: rotational}",
        "    shaft: sh\n    displacement: 8 cm3/rev\n    a: line_b\n    b: line_a\n"
        "    drain: line_a\n    volumetric_efficiency: 0.95\n    hydromechanical_efficiency: "
        "0.88\n    rated_speed: 1500 rpm\n    rated_pressure: 10 MPa\n    inertia: 0"},
       "shaft sh has no inertia",
       23},
      {"heat into a hydraulic node",
       {motor, NULL},
       {"    dc_voltage: 560 V\n    heat: line_a\n", NULL},
       "\"line_a\" is a hydraulic node; the heat of a component's losses goes to a thermal node",
       25},
      {"conductance on a hydraulic node",
       {line_c, "  motor:"},
       {"  line_c: {volume: 0.1 L}\n  oil: {domain: thermal, heat_capacity: 1 kJ/K}",
        "  wall: {type: thermal_conductance, a: oil, b: line_c, conductance: 1 W/K}\n  motor:"},
       "\"line_c\" is a hydraulic node; the b port of a thermal_conductance takes a thermal node",
       26},
      {"cooler on one node",
       {line_c, "  motor:"},
       {"  line_c: {volume: 0.1 L}\n  oil: {domain: thermal, heat_capacity: 1 kJ/K}",
        "  ac: {type: cooler, oil: oil, air: oil, cooling_power: 100 W/K}\n  motor:"},
       "ac: oil and air are the same node \"oil\"",
       26},
      {"cooler on a hydraulic node",
       {line_c, "  motor:"},
       {"  line_c: {volume: 0.1 L}\n  oil: {domain: thermal, heat_capacity: 1 kJ/K}",
        "  ac: {type: cooler, oil: line_c, air: oil, cooling_power: 100 W/K}\n  motor:"},
       "\"line_c\" is a hydraulic node; the oil port of a cooler takes a thermal node",
       26},
      {"thermal node without heat capacity",
       {line_c, motor},
       {"  line_c: {volume: 0.1 L}\n  oil: {domain: thermal}", "    dc_voltage: 560 V\n    heat: oil\n"},
       "missing key \"heat_capacity\"",
       23},
      {"oil temperature from a hydraulic node",
       {line_c, NULL},
       {"  line_c: {volume: 0.1 L, thermal: line_b}", NULL},
       "line_c.thermal: \"line_b\" is a hydraulic node; the oil's temperature comes from a "
       "thermal node",
       22},
      {"viscosity at three temperatures",
       {"  viscosity: 46 cSt", NULL},
       {"  viscosity: [[0 degC, 400 cSt], [40 degC, 46 cSt], [100 degC, 8 cSt]]", NULL},
       "fluid.viscosity: a value, or two points [[T, nu], [T, nu]] (got 3 rows)",
       17},
      {"viscosity rising with temperature",
       {"  viscosity: 46 cSt", NULL},
       {"  viscosity: [[40 degC, 46 cSt], [100 degC, 80 cSt]]", NULL},
       "the viscosity lower at the higher one",
       17},
      {"viscosity in a wrong unit",
       {"  viscosity: 46 cSt", NULL},
       {"  viscosity: [[40 degC, 46 cSt], [100 degC, 8 MPa]]", NULL},
       "fluid.viscosity[2]",
       17},
      {"grade and viscosity both",
       {"  viscosity: 46 cSt", NULL},
       {"  viscosity: 46 cSt\n  grade: VG46", NULL},
       "fluid: grade and viscosity both given",
       18},
      {"viscosity index without a grade",
       {"  viscosity: 46 cSt", NULL},
       {"  viscosity_index: 150", NULL},
       "fluid.viscosity_index: give it with an ISO grade",
       17},
      {"grade beyond the table",
       {"  viscosity: 46 cSt", NULL},
       {"  grade: VG1500\n  viscosity_index: 100", NULL},
       "outside 2..30 cSt",
       17},
      {"no such grade",
       {"  viscosity: 46 cSt", NULL},
       {"  grade: VG47", NULL},
       "\"VG47\" is not one of none|VG2|",
       17},
      {"unknown domain",
       {line_c, NULL},
       {"  line_c: {volume: 0.1 L, domain: magnetic}", NULL},
       "\"magnetic\" is not one of hydraulic|dc|rotational|thermal",
       22},
  };
  char dir[] = "/tmp/ddh-bad-XXXXXX";
  assert_non_null(mkdtemp(dir));
  for (size_t i = 0; i < sizeof dcases / sizeof dcases[0]; i++) {
    const bad_domain *b = &dcases[i];
    char *src = tu_slurp(tu_model("prototype2"));
    for (int k = 0; k < 2 && b->find[k]; k++) {
      char *at = strstr(src, b->find[k]);
      if (!at) {
        fail_msg("%s: the edit does not apply: %s", b->what, b->find[k]);
      }
      size_t head = (size_t)(at - src), fl = strlen(b->find[k]), rl = strlen(b->replace[k]);
      char *next = malloc(strlen(src) - fl + rl + 1);
      assert_non_null(next);
      memcpy(next, src, head);
      memcpy(next + head, b->replace[k], rl);
      strcpy(next + head + rl, at + fl);
      free(src);
      src = next;
    }
    char path[256];
    snprintf(path, sizeof path, "%s/domain%zu.yaml", dir, i);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(src, f);
    fclose(f);
    free(src);
    ddh_error err = {0};
    ddh_model *m = NULL;
    if (ddh_model_load(path, NULL, 0, &m, &err) == DDH_OK) {
      fail_msg("%s was accepted", b->what);
    }
    char tag[300];
    snprintf(tag, sizeof tag, "%s:%d:", path, b->line);
    if (!strstr(err.msg, b->expect) || !strstr(err.msg, tag)) {
      fail_msg("%s: message \"%s\" lacks \"%s\" or \"%s\"", b->what, err.msg, tag, b->expect);
    }
    print_message("%s: %s\n", b->what, err.msg);
    remove(path);
  }
  rmdir(dir);
}

/* The electric side's and the genset's components refuse what cannot work, naming the
 * component (and its line) and what it needs. */
/* an excavator's front, or a load-sensing circuit, that cannot be built: each refused at
 * the component's line, saying why */
static void test_excavator_refusals(void **state) {
  (void)state;
  static const struct {
    const char *set, *expect;
  } xcases[] = {
      {"front.arm_cylinder=boom_cyl", "the boom and the arm name the same cylinder \"boom_cyl\""},
      {"front.bucket_cylinder=pack", "front.bucket_cylinder: \"pack\" must be a cylinder whose load"},
      {"front.boom_retracted_length=1m", "the boom cylinder's pin-to-pin length 1..2.25 m over its "
                                         "stroke must lie strictly inside (1.991, 4.178) m"},
      {"front.bucket_coupler_length=3m", "the coupler (3 m) cannot join the rocker's joint"},
      {"front.bucket_rocker_length=", "needs bucket_rocker_length and bucket_coupler_length"},
      {"front.bucket_rocker_length=5m", "does not reach the rocker"},
      {"boom_cyl.load=pack", "a load is a mass, a boom or an excavator"},
      /* the load-sensing machine's parts (excavator-ls.yaml) */
      {"boom_v.a=pump_line", "p, t, a, b and ls must name five different nodes"},
      {"boom_op.valve=pump", "boom_op.valve: \"pump\" is a ls_pump, not an ls_valve"},
      {"boom_op.cylinder=boom_v", "boom_op.cylinder: \"boom_v\" is a ls_valve, not a cylinder"},
      {"pump.ls=pump_line", "inlet, outlet and ls must name three different nodes"},
      /* the swing and its operator */
      {"swing_op.valve=boom_lhv", "swing_op: give only one of valve: or motor:"},
      {"swing_op.motor=", "swing_op: give one of valve: or motor:"},
      {"swing_op.swing=boom_cyl", "swing_op.swing: \"boom_cyl\" is a cylinder, not a swing"},
      {"swing_op.motor=swing_gear", "\"swing_gear\" is a gearbox, not an electric motor"},
      {"swing_op.angle_reference=", "give angle_reference, the swing's angle the cycle asks for"},
      {"swing.shaft=bus", "swing.shaft: \"bus\" is a dc node; the shaft port of a swing takes"},
      {"swing.front=boom_cyl", "swing.front: \"boom_cyl\" is a cylinder; a load is a mass"},
  };
  for (size_t i = 0; i < sizeof xcases / sizeof xcases[0]; i++) {
    const char *sets[1] = {xcases[i].set};
    const char *model = strncmp(xcases[i].set, "boom_v", 6) == 0 ||
                                strncmp(xcases[i].set, "boom_op", 7) == 0 ||
                                strncmp(xcases[i].set, "pump.", 5) == 0
                            ? "excavator-ls"
                            : "excavator-zonal";
    ddh_error err = {0};
    ddh_model *m = NULL;
    assert_int_not_equal(ddh_model_load(tu_model(model), sets, 1, &m, &err), DDH_OK);
    assert_null(m);
    printf("%-34s -> %s\n", xcases[i].set, err.msg);
    /* the zonal machine's parts are an instance's: the message names the unit's file */
    const char *file = strcmp(model, "excavator-ls") == 0 ? "excavator-ls.yaml:"
                                                          : "units/excavator-front-ddh.yaml:";
    if (!strstr(err.msg, xcases[i].expect) || !strstr(err.msg, file)) {
      fail_msg("--set %s: message \"%s\" lacks \"%s\" or %s and its line", xcases[i].set,
               err.msg, xcases[i].expect, file);
    }
  }
}

static void test_electric_refusals(void **state) {
  (void)state;
  static const char bus[] = "nodes:\n  bus: {domain: dc, capacitance: 2 mF, initial_voltage: 600 V}\n"
                            "scenario: {duration: 1 s}\ncomponents:\n"
                            "  aux: {type: dc_load, port: bus, current: 1 A}\n";
  static const struct {
    const char *what, *comps, *expect;
  } ecases[] = {
      {"battery without an OCV",
       "  pack: {type: battery, port: bus, capacity: 1 A.h, series_resistance: 0.1 ohm}\n",
       "rig:6: pack: give the open-circuit voltage as open_circuit_voltage"},
      {"battery with both OCVs",
       "  pack: {type: battery, port: bus, capacity: 1 A.h, series_resistance: 0.1 ohm, "
       "nominal_voltage: 600 V, open_circuit_voltage: [[0 %, 500 V], [100 %, 600 V]]}\n",
       "one of them"},
      {"OCV curve beyond 100 %",
       "  pack: {type: battery, port: bus, capacity: 1 A.h, series_resistance: 0.1 ohm, "
       "open_circuit_voltage: [[0 %, 500 V], [120 %, 600 V]]}\n",
       "it must lie in [0 %, 100 %]"},
      {"curve whose x falls",
       "  pack: {type: battery, port: bus, capacity: 1 A.h, series_resistance: 0.1 ohm, "
       "open_circuit_voltage: [[50 %, 500 V], [10 %, 600 V]]}\n",
       "pack.open_circuit_voltage: row 2: 10 % must be above the row before"},
      {"curve of one row",
       "  pack: {type: battery, port: bus, capacity: 1 A.h, series_resistance: 0.1 ohm, "
       "open_circuit_voltage: [[50 %, 500 V]]}\n",
       "expected a curve of two rows or more"},
      {"curve in the wrong unit",
       "  pack: {type: battery, port: bus, capacity: 1 A.h, series_resistance: 0.1 ohm, "
       "open_circuit_voltage: [[0 %, 500 A], [100 %, 600 V]]}\n",
       "pack.open_circuit_voltage[1]"},
      {"load with current and power",
       "  aux2: {type: dc_load, port: bus, current: 1 A, power: 1 kW}\n",
       "aux2: give current or power, one of them"},
      {"converter onto itself",
       "  conv: {type: dc_dc, a: bus, b: bus, voltage: 600 V, max_current: 10 A}\n",
       "conv: a and b are the same node"},
      {"ems naming a load as its battery",
       "  diesel: {type: engine, inertia: 0.5 kg.m2, governed_speed: 1800 rpm}\n"
       "  gen: {type: generator, shaft: diesel, bus: bus, voltage: 600 V, max_current: 10 A}\n"
       "  ems: {type: ems, battery: aux, engine: diesel, generator: gen, max_power: 5 kW}\n",
       "ems.battery: \"aux\" is a dc_load, not a battery"},
      {"ems thresholds the wrong way round",
       "  pack: {type: battery, port: bus, capacity: 1 A.h, series_resistance: 0.1 ohm, "
       "nominal_voltage: 600 V}\n"
       "  diesel: {type: engine, inertia: 0.5 kg.m2, governed_speed: 1800 rpm}\n"
       "  gen: {type: generator, shaft: diesel, bus: bus, voltage: 600 V, max_current: 10 A}\n"
       "  ems: {type: ems, battery: pack, engine: diesel, generator: gen, max_power: 5 kW, "
       "start_soc: 60 %, stop_soc: 40 %}\n",
       "start_soc (60 %) must be below stop_soc (40 %)"},
      {"generator on a hydraulic node",
       "  diesel: {type: engine, inertia: 0.5 kg.m2, governed_speed: 1800 rpm}\n"
       "  gen: {type: generator, shaft: diesel, bus: diesel_shaft, voltage: 600 V, "
       "max_current: 10 A}\n",
       "not a node"},
  };
  for (size_t i = 0; i < sizeof ecases / sizeof ecases[0]; i++) {
    char text[4096];
    snprintf(text, sizeof text, "%s%s", bus, ecases[i].comps);
    ddh_spec *s = NULL;
    ddh_model *m = NULL;
    ddh_error err = {0};
    ddh_status st = ddh_spec_load_string(text, "rig", &s, &err);
    st = st ? st : ddh_model_compile(s, &m, &err);
    ddh_spec_free(s);
    ddh_model_free(m);
    if (st == DDH_OK) {
      fail_msg("%s was accepted", ecases[i].what);
    }
    print_message("%s: %s\n", ecases[i].what, err.msg);
    if (!strstr(err.msg, ecases[i].expect)) {
      fail_msg("%s: \"%s\" lacks \"%s\"", ecases[i].what, err.msg, ecases[i].expect);
    }
  }
}

/* A file that is not UTF-8 text is refused with its line and column, before the YAML
 * reader sees it (libfyaml 0.7 loops forever on "%" followed by such a byte: the fuzzer's
 * find); a NUL byte likewise. */
/* load n bytes as a model file at path; the load's message, which must be a refusal */
static const char *refusal(const char *path, const char *bytes, size_t n) {
  static ddh_error err;
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(bytes, 1, n, f), n);
  assert_int_equal(fclose(f), 0);
  ddh_model *m = NULL;
  memset(&err, 0, sizeof err);
  assert_int_not_equal(ddh_model_load(path, NULL, 0, &m, &err), DDH_OK);
  assert_null(m);
  print_message("%s\n", err.msg);
  remove(path);
  return err.msg;
}

static void test_not_utf8(void **state) {
  (void)state;
  static const char *const texts[] = {"name: \xb7\xb7\xb7\n", "name: x\ndescription: caf\xe9\n",
                                      "name: x\n\xc0\xaf: 1\n"};
  static const char *const where[] = {":1:7:", ":2:17:", ":2:1:"};
  char dir[] = "/tmp/ddh-bad-XXXXXX";
  assert_non_null(mkdtemp(dir));
  char path[256];
  snprintf(path, sizeof path, "%s/u.yaml", dir);
  for (int i = 0; i < 3; i++) {
    const char *msg = refusal(path, texts[i], strlen(texts[i]));
    assert_non_null(strstr(msg, "not valid UTF-8"));
    assert_non_null(strstr(msg, where[i]));
  }
  /* directives: "%YAML 1.2" is read (the file then lacks a scenario), any other refused */
  static const char *const dirs[] = {"%YAML 1.2\n---\nname: x\n", "%%%%%%%%\nname: x\n",
                                     "%TAG ! tag:x,2026:\nname: x\n", "%\xb7\xb7\xb7\n",
                                     "\r%.%%%%%%%%\n"};
  for (int i = 0; i < 5; i++) {
    const char *msg = refusal(path, dirs[i], strlen(dirs[i]));
    assert_true((strstr(msg, "YAML directive") != NULL) == (i > 0));
  }
  assert_non_null(strstr(refusal(path, "name: x\n\0x: 1\n", 14), "a NUL byte"));
  rmdir(dir);
}

/* The flat form an FMU carries, saved with CR LF and without its last LF, ends in a CR:
 * it is read to the end (it hung forever on that CR before). */
static void test_flat_trailing_cr(void **state) {
  (void)state;
  ddh_spec *s = NULL;
  ddh_error err = {0};
  assert_int_equal(ddh_spec_load_flat("# ddh\r\n@node a\r\na.volume=0.001\r", "cr", &s, &err),
                   DDH_OK);
  ddh_spec_free(s);
  assert_int_equal(ddh_spec_load_flat("@node a\r", "cr", &s, &err), DDH_OK);
  ddh_spec_free(s);
}

/* An override with an empty value removes the key (12.16): a pump given by its efficiency
 * can be given by its leakage coefficients instead; without the removal both are there and
 * the pump refuses the pair. */
/* big models (13.12): duplicate keys are still found in a mapping of thousands (by a hash,
 * where libfyaml compared each key with all before it: 25 s for 20k nodes), as is a name
 * shared by a node and a component; a model of more than DDH_MAX_ELEMENTS is refused */
static void test_big_models(void **state) {
  (void)state;
  char path[] = "/tmp/ddh-big-XXXXXX";
  int fd = mkstemp(path);
  close(fd);
  size_t cap = 4u << 20, n = 0;
  char *text = malloc(cap);
  assert_non_null(text);
  n += (size_t)snprintf(text + n, cap - n, "name: big\nnodes:\n");
  for (int i = 0; i < 5000; i++) {
    n += (size_t)snprintf(text + n, cap - n, "  n%d: {volume: 1 L}\n", i);
  }
  n += (size_t)snprintf(text + n, cap - n, "  n17: {volume: 2 L}\ncomponents: {}\n");
  const char *msg = refusal(path, text, n);
  assert_non_null(strstr(msg, ":5003: duplicate key \"n17\" (first at line 20)"));
  /* a top-level section twice */
  msg = refusal(path, "name: a\nnodes: {}\nname: b\n", 24);
  assert_non_null(strstr(msg, ":3: duplicate key \"name\""));
  /* a node and a component of one name, among thousands */
  n = (size_t)snprintf(text, cap, "name: big\nnodes:\n");
  for (int i = 0; i < 5000; i++) {
    n += (size_t)snprintf(text + n, cap - n, "  n%d: {volume: 1 L}\n", i);
  }
  n += (size_t)snprintf(text + n, cap - n, "components:\n  n4321: {type: tank, port: n0}\n");
  msg = refusal(path, text, n);
  assert_non_null(strstr(msg, "\"n4321\" names both a node and a component"));
  /* more elements than a model may have */
  n = (size_t)snprintf(text, cap, "name: big\nnodes:\n");
  for (int i = 0; i <= DDH_MAX_ELEMENTS; i++) {
    n += (size_t)snprintf(text + n, cap - n, "  n%d: {}\n", i);
  }
  msg = refusal(path, text, n);
  assert_non_null(strstr(msg, "a model has at most 100000"));
  free(text);
}

static void test_set_unset(void **state) {
  (void)state;
  const char *both[] = {"p1.internal_leakage=1e-13", NULL};
  ddh_model *m = NULL;
  ddh_error err = {0};
  assert_int_not_equal(ddh_model_load(tu_model("prototype2"), both, 1, &m, &err), DDH_OK);
  assert_non_null(strstr(err.msg, "give either volumetric_efficiency or the leakage"));
  const char *swap[] = {"p1.volumetric_efficiency=", "p1.internal_leakage=1e-13",
                        "p1.external_leakage=0", NULL};
  if (ddh_model_load(tu_model("prototype2"), swap, 3, &m, &err) != DDH_OK) {
    fail_msg("%s", err.msg);
  }
  double v = NAN;
  assert_int_equal(ddh_model_param(m, "p1.internal_leakage", &v), DDH_OK);
  assert_near(v, 1e-13, 1e-25);
  ddh_model_free(m);
  /* removing a key that is not there changes nothing */
  const char *none[] = {"payload.color=", NULL};
  assert_int_equal(ddh_model_load(tu_model("prototype2"), none, 1, &m, &err), DDH_OK);
  ddh_model_free(m);
}

/* The printed range round-trips (13.14): "10000 L", the upper bound of a volume as the
 * message prints it, is accepted; so is the speed bound the message for 1e9 rpm prints. */
static void test_bounds_round_trip(void **state) {
  (void)state;
  ddh_model *m = NULL;
  ddh_error err = {0};
  const char *vol[] = {"acc_a.volume=10000L", NULL};
  if (ddh_model_load(tu_model("prototype2"), vol, 1, &m, &err) != DDH_OK) {
    fail_msg("%s", err.msg);
  }
  ddh_model_free(m);
  const char *fast[] = {"motor.max_speed=1e9rpm", NULL};
  assert_int_not_equal(ddh_model_load(tu_model("prototype2"), fast, 1, &m, &err), DDH_OK);
  const char *hi = strstr(err.msg, ", ");
  assert_non_null(hi);
  char bound[64], set[128];
  assert_int_equal(sscanf(hi + 2, "%63[^]]", bound), 1);
  print_message("%s\n  upper bound as printed: %s\n", err.msg, bound);
  snprintf(set, sizeof set, "motor.max_speed=%s", bound);
  const char *at[] = {set, NULL};
  if (ddh_model_load(tu_model("prototype2"), at, 1, &m, &err) != DDH_OK) {
    fail_msg("%s", err.msg);
  }
  ddh_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_library_errors), cmocka_unit_test(test_domains),
      cmocka_unit_test(test_not_utf8),       cmocka_unit_test(test_flat_trailing_cr),
      cmocka_unit_test(test_set_unset),
      cmocka_unit_test(test_big_models),
      cmocka_unit_test(test_bounds_round_trip),
      cmocka_unit_test(test_cli_errors),
      cmocka_unit_test(test_electric_refusals),
      cmocka_unit_test(test_excavator_refusals),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

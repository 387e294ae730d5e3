/* test_components.c - each component against hand-derived values, in small circuits whose
 * node pressures are pinned by tanks, so that a component's flows, torques and forces can
 * be read off the outputs at a chosen state. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include "sim/data.h"

#include <dirent.h>
#include <string.h>

typedef struct rig {
  ddh_model *m;
  ddh_data *d;
  double *y;
} rig;

static rig rig_make(const char *yaml) {
  rig r = {0};
  ddh_error err = {0};
  ddh_spec *s = NULL;
  if (ddh_spec_load_string(yaml, "rig", &s, &err) || ddh_model_compile(s, &r.m, &err) ||
      ddh_data_create(r.m, &r.d, &err) || ddh_reset(r.m, r.d, NULL, &err)) {
    fail_msg("%s", err.msg);
  }
  ddh_spec_free(s);
  r.y = calloc((size_t)ddh_output_count(r.m), sizeof(double));
  return r;
}

static void rig_free(rig *r) {
  free(r->y);
  ddh_data_free(r->d);
  ddh_model_free(r->m);
}

/* set state k of component `name` */
static void rig_state(rig *r, const char *name, int k, double v) {
  int ci = ddh_model_component_index(r->m, name);
  assert_true(ci >= 0);
  r->d->x[r->m->comp[ci].x + k] = v;
}

/* set the speed of motor `name`: its shaft node's state (NAME_shaft, the compiler's) */
static void rig_speed(rig *r, const char *name, double w) {
  char node[80];
  snprintf(node, sizeof node, "%s_shaft", name);
  for (int i = 0; i < ddh_model_node_count(r->m); i++) {
    if (!strcmp(ddh_model_node_name(r->m, i), node)) {
      r->d->x[r->m->node[i].x] = w;
      return;
    }
  }
  fail_msg("no shaft node %s", node);
}

/* run the rig's scenario from its start at rtol (the data made anew) */
static void rig_run(rig *r, double rtol) {
  ddh_error err;
  ddh_data_free(r->d);
  r->d = NULL;
  ddh_run_opts o = {.rtol = rtol};
  if (ddh_data_create(r->m, &r->d, &err) || ddh_simulate(r->m, r->d, &o, NULL, NULL, &err)) {
    fail_msg("%s", err.msg);
  }
}

static double rig_out(rig *r, const char *col) {
  assert_int_equal(ddh_outputs(r->m, r->d, r->y), DDH_OK);
  int i = ddh_output_index(r->m, col);
  if (i < 0) {
    fail_msg("no output %s", col);
  }
  return r->y[i];
}

static double rig_param(rig *r, const char *key) {
  double v;
  assert_int_equal(ddh_model_param(r->m, key, &v), DDH_OK);
  return v;
}

#define MOTOR                                                                             \
  "  m: {type: pmsm, torque_constant: 1 Nm/A, resistance: 1 ohm, inductance: 1 mH, inertia: " \
  "0.01 kg.m2, max_torque: 100 Nm, max_speed: 10000 rpm}\n"
#define TANKS                                                  \
  "  ta: {type: tank, port: na, pressure: 0.2 MPa}\n"          \
  "  tb: {type: tank, port: nb, pressure: 1.2 MPa}\n"          \
  "  td: {type: tank, port: nd, pressure: 0.1 MPa}\n"
#define NODES "nodes: {na: {}, nb: {}, nd: {}}\n"
#define SCEN "scenario: {duration: 1 s}\n"

static void test_pump_laminar(void **state) {
  (void)state;
  rig r = rig_make(NODES "components:\n" MOTOR TANKS
                   "  p: {type: pump, shaft: m, displacement: 11 cm3/rev, a: na, b: nb, drain: nd,"
                   " internal_leakage: 2e-12, external_leakage: 1e-12, pressure_torque_loss: 0.1,"
                   " friction_torque: 0.05 Nm, viscous_friction: 1e-4}\n" SCEN);
  const double D = 11e-6 / (2 * DDH_PI), w = 100, pa = 0.2e6, pb = 1.2e6, pd = 0.1e6;
  rig_speed(&r, "m", w);
  double dp = pb - pa;
  assert_near(rig_out(&r, "p.flow_m3_s"), D * w - 2e-12 * dp - 1e-12 * (pb - pd), 1e-15);
  assert_near(rig_out(&r, "p.suction_flow_m3_s"), D * w - 2e-12 * dp + 1e-12 * (pa - pd), 1e-15);
  assert_near(rig_out(&r, "p.drain_flow_m3_s"), 1e-12 * (pa - pd) + 1e-12 * (pb - pd), 1e-15);
  double dps = sqrt(dp * dp + 1e6) - 1e3;
  double torque = D * dp + (0.05 + 0.1 * D * dps) * tanh(w / 1.0) + 1e-4 * w;
  assert_near(rig_out(&r, "p.torque_Nm"), torque, 1e-12);
  /* the motor sees it as its shaft load */
  assert_near(rig_out(&r, "m.shaft_torque_Nm"), torque, 1e-12);
  /* shaft power = hydraulic power out + the booked losses */
  double qb = rig_out(&r, "p.flow_m3_s"), qa = rig_out(&r, "p.suction_flow_m3_s");
  double qd = rig_out(&r, "p.drain_flow_m3_s");
  double hyd = pb * qb + pd * qd - pa * qa;
  double loss = 2e-12 * dp * dp + 1e-12 * ((pa - pd) * (pa - pd) + (pb - pd) * (pb - pd)) +
                ((0.05 + 0.1 * D * dps) * tanh(w) + 1e-4 * w) * w;
  assert_near(torque * w, hyd + loss, 1e-9);
  rig_free(&r);
}

static void test_pump_drag_leakage(void **state) {
  (void)state;
  rig r = rig_make(NODES "components:\n" MOTOR TANKS
                   "  p: {type: pump, shaft: m, displacement: 8 cm3/rev, a: na, b: nb, drain: nd,"
                   " drag_leakage: 0.1}\n" SCEN);
  const double D = 8e-6 / (2 * DDH_PI), pa = 0.2e6, pb = 1.2e6, pd = 0.1e6;
  for (int dir = -1; dir <= 1; dir += 2) {
    double w = 100.0 * dir;
    rig_speed(&r, "m", w);
    /* paper eqs 3-6: (1 - eta_v) n D to the drain, from the delivery side */
    assert_near(rig_out(&r, "p.drain_flow_m3_s"), 0.1 * D * 100, 1e-6 * D * 100);
    double t = rig_out(&r, "p.torque_Nm");
    double expect = dir > 0 ? D * (pb - pa) + 0.1 * D * (pd - pb) : D * (pb - pa) - 0.1 * D * (pd - pa);
    assert_near(t, expect, 1e-5 * fabs(expect));
    /* lossless: shaft power equals hydraulic power exactly */
    double qb = rig_out(&r, "p.flow_m3_s"), qa = rig_out(&r, "p.suction_flow_m3_s");
    double qd = rig_out(&r, "p.drain_flow_m3_s");
    assert_near(t * w, pb * qb + pd * qd - pa * qa, 1e-9 * fabs(t * w));
  }
  rig_free(&r);
}

static void test_pump_datasheet(void **state) {
  (void)state;
  rig r = rig_make(NODES "components:\n" MOTOR TANKS
                   "  p: {type: pump, shaft: m, displacement: 11 cm3/rev, a: na, b: nb, drain: nd,"
                   " volumetric_efficiency: 0.95, hydromechanical_efficiency: 0.9,"
                   " rated_speed: 1500 rpm, rated_pressure: 10 MPa, external_fraction: 0.25}\n" SCEN);
  const double D = 11e-6 / (2 * DDH_PI), wr = 1500 * 2 * DDH_PI / 60;
  double k = 0.05 * D * wr / 10e6;
  assert_near(rig_param(&r, "p.internal_leakage"), 0.75 * k, 1e-9 * k);
  assert_near(rig_param(&r, "p.external_leakage"), 0.25 * k, 1e-9 * k);
  assert_near(rig_param(&r, "p.pressure_torque_loss"), 1 / 0.9 - 1, 1e-12);
  rig_free(&r);
}

static void test_gearbox(void **state) {
  (void)state;
  rig r = rig_make(NODES "components:\n" MOTOR TANKS
                   "  g: {type: gearbox, input: m, ratio: 2, efficiency: 0.9}\n"
                   "  p: {type: pump, shaft: g, displacement: 11 cm3/rev, a: na, b: nb, drain: nd}\n" SCEN);
  const double D = 11e-6 / (2 * DDH_PI);
  rig_speed(&r, "m", 100);
  assert_near(rig_out(&r, "p.speed_rad_s"), 50, 1e-12);
  double tp = D * 1e6;
  double tin = tp / 2 + (1 / 0.9 - 1) * (sqrt(tp * tp / 4 + 1e-6) - 1e-3) * tanh(100.0);
  assert_near(rig_out(&r, "m.shaft_torque_Nm"), tin, 1e-12);
  assert_true(tin * 100 > tp * 50); /* the loss is positive */
  rig_free(&r);
}

/* Shafts as rotational nodes: a motor on a shaft node with its own inertia, a gearbox
 * driving a second shaft node, a pump on that one. The driven shaft has no state; its
 * inertia and the pump's are reflected onto the input through the ratio squared, and the
 * input's torque balance is what the motor applies less what the gearbox draws. */
#define SHAFT_RIG                                                                          \
  "nodes: {na: {}, nb: {}, nd: {}, s: {domain: rotational, inertia: 0.01 kg.m2},"          \
  " out: {domain: rotational, inertia: 0.002 kg.m2}}\ncomponents:\n"                       \
  "  m: {type: pmsm, shaft: s, torque_constant: 1 Nm/A, resistance: 1 ohm, inductance: 1 mH," \
  " inertia: 0.01 kg.m2, max_torque: 100 Nm, max_speed: 10000 rpm, friction_torque: 0 Nm,"  \
  " viscous_friction: 0, iron_loss_torque: 0 Nm, iron_loss_viscous: 0}\n" TANKS            \
  "  g: {type: gearbox, input: m, output: out, ratio: 2, efficiency: 0.9,"                 \
  " inertia: 0.001 kg.m2}\n"                                                               \
  "  p: {type: pump, shaft: out, displacement: 11 cm3/rev, a: na, b: nb, drain: nd,"       \
  " inertia: 1e-4 kg.m2}\n"

static int rig_node(rig *r, const char *name) {
  for (int i = 0; i < ddh_model_node_count(r->m); i++) {
    if (!strcmp(ddh_model_node_name(r->m, i), name)) {
      return i;
    }
  }
  fail_msg("no node %s", name);
  return -1;
}

static void test_shaft_nodes(void **state) {
  (void)state;
  rig r = rig_make(SHAFT_RIG SCEN);
  const ddh_model *m = r.m;
  int s = rig_node(&r, "s"), out = rig_node(&r, "out");
  assert_string_equal(ddh_model_node_domain(m, s), "rotational");
  assert_true(m->node[s].x >= 0);
  assert_int_equal(m->node[out].x, -1); /* driven: no state */
  /* J = shaft + rotor + gearbox + (driven shaft + pump) / i^2 */
  double J = 0.01 + 0.01 + 0.001 + (0.002 + 1e-4) / 4;
  assert_near(m->node[s].j_total, J, 1e-15);
  const double D = 11e-6 / (2 * DDH_PI), w = 100, i = 5;
  r.d->x[m->node[s].x] = w;
  const ddh_comp *mo = &m->comp[ddh_model_component_index(m, "m")];
  r.d->x[mo->x + DDH_PMSM_CURRENT] = i;
  assert_near(rig_out(&r, "out.speed_rad_s"), w / 2, 1e-12);
  assert_near(rig_out(&r, "p.speed_rad_s"), w / 2, 1e-12);
  /* the pump's torque at the default losses, read back; the gearbox's on the input */
  double tp = rig_out(&r, "p.torque_Nm");
  assert_near(tp, D * 1e6, 0.1 * D * 1e6);
  const double k = 1 / 0.9 - 1, tr = tp / 2;
  double tin = tr + k * (sqrt(tr * tr + 1e-6) - 1e-3) * tanh(w);
  /* the torque that accelerates the driven side (J_o = 0.002 + 1e-4) passes through the
   * gear with its loss: J a = kt i - T_in - dL(a), dL = k (|T_r + J_o a / i^2| - |T_r|),
   * solved here by bisection */
  const double jo = 0.002 + 1e-4, beta = jo / 4;
  double lo = -1e6, hi = 1e6;
  for (int it = 0; it < 200; it++) {
    double a = 0.5 * (lo + hi), u = tr + beta * a;
    double dl = k * tanh(w) * ((sqrt(u * u + 1e-6) - 1e-3) - (sqrt(tr * tr + 1e-6) - 1e-3));
    *(J * a + dl - (1.0 * i - tin) > 0 ? &hi : &lo) = a;
  }
  const double a = 0.5 * (lo + hi), u = tr + beta * a;
  const double dl = k * tanh(w) * ((sqrt(u * u + 1e-6) - 1e-3) - (sqrt(tr * tr + 1e-6) - 1e-3));
  assert_true(dl > 0 && a > 0); /* accelerating: the loss grows */
  assert_near(rig_out(&r, "m.shaft_torque_Nm"), tin + dl, 1e-9);
  assert_near(rig_out(&r, "g.torque_Nm"), tp + jo * a / 2, 1e-9);
  assert_near(rig_out(&r, "out.torque_Nm"), tp + jo * a / 2, 1e-9); /* its driver's */
  /* the input's torque balance: J dw/dt = kt i - T_in - dL */
  assert_near(rig_out(&r, "s.torque_Nm"), 1.0 * i - tin - dl, 1e-9);
  double *dx = calloc((size_t)m->nx + 1, sizeof *dx);
  assert_int_equal(ddh_rhs_eval(m, &r.d->w, 0.0, r.d->x, dx), 0);
  assert_near(dx[m->node[s].x], a, 1e-9 * a);
  free(dx);
  rig_free(&r);
}

/* A sampled current loop (current_sample_time 250 us) on a locked rotor, stepped to 5 Nm:
 * at every sample the current is the hand recursion of the converter's PI with the
 * winding's exact zero-order-hold response, i+ = a i + (1 - a) u/R, a = exp(-T R/L)
 * (R, L the equivalent axis's 1.5 R_ll, 1.5 L_ll), and the voltage is held in between.
 * The same where a drive would hold the torque reference for `hold` (four samples: the
 * loop's samples then run within the interval, ddh_pmsm_hold): the current at every
 * sample, and the copper loss booked at the intervals' ends against the integral of
 * R i(t)^2 along the hand recursion's exact response (Simpson, 64 panels a sample). */
static void sampled_loop(double hold) {
  rig r = rig_make(
      "nodes: {na: {}, nb: {}, nd: {}, s: {domain: rotational, inertia: 100 kg.m2}}\n"
      "components:\n"
      "  m: {type: pmsm, shaft: s, torque_constant: 1.3 Nm/A, resistance: 5.9 ohm, inductance: "
      "17.5 mH, inertia: 0.002 kg.m2, max_torque: 13 Nm, max_speed: 4000 rpm,"
      " current_sample_time: 250 us}\n" TANKS
      "scenario: {duration: 5 ms, motor_torque: [[0 s, 5 Nm], [1 s, 5 Nm]]}\n");
  int mi = ddh_model_component_index(r.m, "m");
  if (hold > 0.0) {
    assert_true(ddh_pmsm_hold(&r.m->comp[mi], hold) == hold);
    assert_int_equal(r.m->comp[mi].u.pmsm.nsub, 4);
  }
  const double T = 250e-6, R = 1.5 * 5.9, L = 1.5 * 17.5e-3, kt = 1.3;
  const double wc = 2.0 * DDH_PI * 500.0, kp = L * wc, ki = R * wc, a = exp(-T * R / L);
  double i = 0.0, z = 0.0, worst = 0.0, u = 0.0, copper = 0.0;
  ddh_error err;
  ddh_run_opts o = {.rtol = 1e-10};
  ddh_data_free(r.d);
  assert_int_equal(ddh_data_create(r.m, &r.d, &err), DDH_OK);
  assert_int_equal(ddh_reset(r.m, r.d, &o, &err), DDH_OK);
  for (int k = 1; k <= 20; k++) {
    double e = 5.0 / kt - i;
    u = kp * e + z; /* the rotor is locked: no back-EMF */
    z += T * ki * e;
    for (int n = 0; n <= 64; n++) { /* R i^2 over the sample, i(tau) exact */
      double ai = exp(-n * T / 64 * R / L), it = ai * i + (1.0 - ai) * u / R;
      copper += (n == 0 || n == 64 ? 1.0 : (n % 2 ? 4.0 : 2.0)) * T / 192.0 * R * it * it;
    }
    i = a * i + (1.0 - a) * u / R;
    assert_int_equal(ddh_advance(r.m, r.d, k * T, &err), DDH_OK);
    double sim = rig_out(&r, "m.current_A");
    worst = fmax(worst, fabs(sim - i));
  }
  double booked = tu_item(r.m, r.d, "m.copper");
  print_message("sampled current loop%s: 20 samples of 250 us within %.2e A of the hand "
                "recursion (%.4f A at 5 ms, reference %.4f A); copper %.9f J, by hand %.9f J\n",
                hold > 0.0 ? ", 4 a held interval" : "", worst, i, 5.0 / kt, booked, copper);
  assert_true(worst < 1e-6);
  assert_near(booked, copper, 1e-7 * copper);
  /* the voltage held since the last sample, less its back-EMF feed-forward: the rotor
   * (100 kg m2) has reached 2.5e-4 rad/s, kt w = 0.3 mV */
  double w = rig_out(&r, "m.speed_rad_s");
  assert_true(w > 0.0 && w < 3e-4);
  assert_near(rig_out(&r, "m.voltage_V"), u, 1.3 * w + 1e-9 * fabs(u));
  rig_free(&r);
}

static void test_sampled_current_loop(void **state) {
  (void)state;
  sampled_loop(0.0);
  sampled_loop(1e-3);
  /* what a drive's sample may hold: a whole number of the loop's samples, at most 16 of
   * them; else (and for a continuous loop) nothing, and the loop samples on its own */
  ddh_comp c = {0};
  ddh_pmsm *p = &c.u.pmsm;
  p->current_ts = 62.5e-6;
  assert_true(ddh_pmsm_hold(&c, 250e-6) == 250e-6 && p->nsub == 4 && p->hold == 250e-6);
  assert_true(ddh_pmsm_hold(&c, 1e-3) == 1e-3 && p->nsub == 16);
  assert_true(ddh_pmsm_hold(&c, 1.0 / 3000.0) == 0.0 && p->nsub == 1 && p->hold == 0.0);
  assert_true(ddh_pmsm_hold(&c, 2e-3) == 0.0 && p->nsub == 1); /* 32 samples */
  assert_true(ddh_pmsm_hold(&c, 31.25e-6) == 0.0 && p->nsub == 1); /* shorter than one */
  p->current_ts = 0.0;
  assert_true(ddh_pmsm_hold(&c, 250e-6) == 0.0 && p->nsub == 1);
}

/* Two motors on one shaft: their torques add on the node; a motor's shaft_torque is what
 * the rest of the node draws (the pump less the other motor). Over a run, the ledger
 * closes with the shaft's kinetic energy as a store. */
static void test_two_motors_one_shaft(void **state) {
  (void)state;
  rig r = rig_make(
      "nodes: {na: {}, nb: {}, nd: {}, s: {domain: rotational, inertia: 0.005 kg.m2}}\n"
      "components:\n"
      "  m1: {type: pmsm, shaft: s, torque_constant: 1 Nm/A, resistance: 1 ohm, inductance: "
      "1 mH, inertia: 0.01 kg.m2, max_torque: 100 Nm, max_speed: 10000 rpm}\n"
      "  m2: {type: pmsm, shaft: s, torque_constant: 0.5 Nm/A, resistance: 0.5 ohm, inductance: "
      "1 mH, inertia: 0.002 kg.m2, max_torque: 100 Nm, max_speed: 10000 rpm}\n" TANKS
      "  p: {type: pump, shaft: s, displacement: 11 cm3/rev, a: na, b: nb, drain: nd}\n"
      "scenario: {duration: 2 s, motor_speed.m1: [[0 s, 0 rpm], [0.5 s, 1000 rpm]],"
      " motor_torque.m2: [[0 s, 0 Nm], [1 s, 1 Nm], [1.5 s, -1 Nm]]}\n");
  const ddh_model *m = r.m;
  int s = rig_node(&r, "s");
  assert_near(m->node[s].j_total, 0.005 + 0.01 + 0.002, 1e-15); /* the pump: none by default */
  const ddh_comp *c1 = &m->comp[ddh_model_component_index(m, "m1")];
  const ddh_comp *c2 = &m->comp[ddh_model_component_index(m, "m2")];
  r.d->x[m->node[s].x] = 80;
  r.d->x[c1->x + DDH_PMSM_CURRENT] = 3;
  r.d->x[c2->x + DDH_PMSM_CURRENT] = 2;
  double t1 = rig_out(&r, "m1.torque_Nm"), t2 = rig_out(&r, "m2.torque_Nm");
  assert_near(t1, 3.0, 1e-12);
  assert_near(t2, 1.0, 1e-12);
  double tp = rig_out(&r, "p.torque_Nm");
  /* default friction and iron loss torques on each motor: tanh(80) = 1 in double */
  double f1 = (0.02 + 0.02) + (1e-5 + 2e-5) * 80, f2 = f1;
  assert_near(rig_out(&r, "s.torque_Nm"), t1 - f1 + t2 - f2 - tp, 1e-12);
  assert_near(rig_out(&r, "m1.shaft_torque_Nm"), tp - (t2 - f2), 1e-12);
  rig_run(&r, 1e-8);
  ddh_energy e;
  assert_int_equal(ddh_energy_get(m, r.d, &e), DDH_OK);
  double kin = 0.0;
  for (int k = 0; k < ddh_energy_item_count(m); k++) {
    if (!strcmp(ddh_energy_item_name(m, k), "s.kinetic")) {
      kin = ddh_energy_item_value(m, r.d, k);
    }
  }
  double w1 = ddh_node_p(m, s, r.d->x);
  print_message("two motors on one shaft: in %.3f J, regenerated %.3f J, kinetic %.4f J "
                "(J w^2 / 2 = %.4f J), residual %.3g J\n",
                e.electrical_in, e.regenerated, kin, 0.5 * m->node[s].j_total * w1 * w1,
                e.residual);
  assert_near(kin, 0.5 * m->node[s].j_total * w1 * w1, 1e-6 * e.electrical_in);
  assert_true(fabs(e.residual) < 1e-6 * e.electrical_in);
  rig_free(&r);
}

static int is_yaml(const struct dirent *e) {
  size_t n = strlen(e->d_name);
  return n > 5 && strcmp(e->d_name + n - 5, ".yaml") == 0;
}

static int by_name(const void *a, const void *b) {
  return strcmp(((const ddh_var *)a)->name, ((const ddh_var *)b)->name);
}

/* the co-simulation variables of a model: each name once */
static void vars_unique(const ddh_model *m, const char *what) {
  ddh_var *v = NULL;
  int n = ddh_vars_build(m, m->has_ctrl, &v);
  assert_true(n > 0);
  qsort(v, (size_t)n, sizeof *v, by_name);
  for (int i = 1; i < n; i++) {
    if (strcmp(v[i - 1].name, v[i].name) == 0) {
      fail_msg("%s: two co-simulation variables are named %s", what, v[i].name);
    }
  }
  free(v);
}

/* every shipped model's FMU variables are named once each: the LS pump's margin is a
 * parameter (pump.margin) and an output (pump.margin_Pa, as its CSV column); a dc_load
 * given a current offers it as an input (aux.current, no parameter) and its channel as
 * aux.current_A */
static void test_fmu_variable_names(void **state) {
  (void)state;
  struct dirent **list; /* every models/NAME.yaml, as test_golden takes them */
  int nmodels = scandir(DDH_MODELS, &list, is_yaml, alphasort);
  assert_true(nmodels > 0);
  for (int k = 0; k < nmodels; k++) {
    char name[256];
    snprintf(name, sizeof name, "%.*s", (int)strlen(list[k]->d_name) - 5, list[k]->d_name);
    free(list[k]);
    ddh_model *m = NULL;
    ddh_error err = {0};
    assert_int_equal(ddh_model_load(tu_model(name), NULL, 0, &m, &err), DDH_OK);
    vars_unique(m, name);
    if (!strcmp(name, "excavator-ls")) {
      ddh_var *v = NULL;
      int n = ddh_vars_build(m, false, &v), kinds = 0;
      for (int i = 0; i < n; i++) {
        kinds |= !strcmp(v[i].name, "pump.margin") && v[i].kind == DDH_VAR_PARAM ? 1 : 0;
        kinds |= !strcmp(v[i].name, "pump.margin_Pa") && v[i].kind == DDH_VAR_OUTPUT ? 2 : 0;
      }
      assert_int_equal(kinds, 3);
      free(v);
    }
    ddh_model_free(m);
  }
  rig r = rig_make("nodes:\n  bus: {domain: dc, capacitance: 2 mF, initial_voltage: 650 V}\n"
                   "components:\n"
                   "  src: {type: dc_source, port: bus, voltage: 650 V, resistance: 0.1 ohm}\n"
                   "  aux: {type: dc_load, port: bus, current: 20 A}\n"
                   "scenario: {duration: 1 s}\n");
  vars_unique(r.m, "a dc_load given current:");
  ddh_var *v = NULL;
  int n = ddh_vars_build(r.m, false, &v), found = 0;
  for (int i = 0; i < n; i++) {
    if (!strcmp(v[i].name, "aux.current")) {
      found |= 1;
      assert_int_equal(v[i].kind, DDH_VAR_INPUT);
      assert_near(v[i].start, 20.0, 1e-12);
    }
    found |= !strcmp(v[i].name, "aux.current_A") && v[i].kind == DDH_VAR_OUTPUT ? 2 : 0;
  }
  assert_int_equal(found, 3);
  free(v);
  rig_free(&r);
  free(list);
  print_message("%d shipped models and a current-drawing dc_load: every FMU variable named "
                "once\n",
                nmodels);
}

/* A swing on a gear: a motor in torque mode, a 1:10 gear of efficiency 0.9, the swing's
 * inertia J and Coulomb friction T_c behind it. The gear carries the torque that
 * accelerates J as well as the friction, with its loss, so with every sign saturated
 *   accelerating (T_r > 0):  T_m = J_in i a + (T_c + J a) / (i eta) - k eps
 *   braking (T_r < 0):       T_m = J_in i a + (1 - k) (T_c + J a) / i - k eps
 * (a the swing's acceleration, J_in what turns with the motor, k = 1/eta - 1, eps = 1e-3
 * N m the gear's smoothing of |T|: sqrt(T^2 + eps^2) - eps = |T| - eps to 1e-8 here);
 * the swing's torque channel is J a + T_c, and the ledger closes with the kinetic energy of
 * the motor's shaft, which carries J / i^2, and the gear's loss. */
static void test_swing_gear(void **state) {
  (void)state;
  rig r = rig_make(
      "nodes: {ms: {domain: rotational}}\ncomponents:\n"
      "  m: {type: pmsm, shaft: ms, torque_constant: 1 Nm/A, resistance: 0.1 ohm, inductance: 1 mH,"
      " inertia: 0.01 kg.m2, max_torque: 100 Nm, max_speed: 10000 rpm, friction_torque: 0 Nm,"
      " viscous_friction: 0, iron_loss_torque: 0 Nm, iron_loss_viscous: 0}\n"
      "  g: {type: gearbox, input: m, ratio: 10, efficiency: 0.9, inertia: 0.001 kg.m2,"
      " speed_smoothing: 0.01 rad/s}\n"
      "  sw: {type: swing, shaft: g, inertia: 100 kg.m2, friction_torque: 10 Nm,"
      " initial_angle: 10 deg}\n"
      "scenario: {duration: 2 s, output_interval: 10 ms,"
      " motor_torque: [[0 s, 20 Nm], [1 s, 20 Nm], [1.01 s, -20 Nm], [2 s, -20 Nm]]}\n");
  const ddh_model *m = r.m;
  const double i = 10, eta = 0.9, k = 1 / eta - 1, J = 100, tc = 10;
  const double jin = 0.01 + 0.001;
  assert_near(m->node[rig_node(&r, "ms")].j_total, jin + J / (i * i), 1e-12);
  ddh_run_opts o = {.rtol = 1e-8};
  ddh_error err;
  assert_int_equal(ddh_reset(m, r.d, &o, &err), DDH_OK);
  assert_int_equal(ddh_advance(m, r.d, 0.5, &err), DDH_OK);
  double tm = rig_out(&r, "m.torque_Nm");
  const double eps = 1e-3;
  double a = (tm + k * eps - tc / (i * eta)) / (jin * i + J / (i * eta));
  assert_true(rig_out(&r, "sw.speed_rad_s") > 0.1);
  assert_near(rig_out(&r, "sw.torque_Nm"), J * a + tc, 1e-9 * (J * a + tc));
  assert_near(rig_out(&r, "g.torque_Nm"), J * a + tc, 1e-9 * (J * a + tc));
  assert_near(rig_out(&r, "sw.friction_Nm"), tc, 1e-9);
  assert_int_equal(ddh_advance(m, r.d, 1.5, &err), DDH_OK); /* braking, still turning */
  assert_true(rig_out(&r, "sw.speed_rad_s") > 0.1);
  tm = rig_out(&r, "m.torque_Nm");
  a = (tm + k * eps - (1 - k) * tc / i) / (jin * i + (1 - k) * J / i);
  assert_true(J * a + tc < 0);
  assert_near(rig_out(&r, "sw.torque_Nm"), J * a + tc, 1e-9 * fabs(J * a + tc));
  assert_int_equal(ddh_advance(m, r.d, 2.0, &err), DDH_OK);
  ddh_energy e;
  assert_int_equal(ddh_energy_get(m, r.d, &e), DDH_OK);
  double gear = 0, fric = 0, kin = 0;
  for (int q = 0; q < ddh_energy_item_count(m); q++) {
    const char *nm = ddh_energy_item_name(m, q);
    double v = ddh_energy_item_value(m, r.d, q);
    gear = !strcmp(nm, "g.loss") ? v : gear;
    fric = !strcmp(nm, "sw.friction") ? v : fric;
    kin = !strcmp(nm, "ms.kinetic") ? v : kin;
  }
  double w = rig_out(&r, "sw.speed_rad_s");
  print_message("swing on a gear: in %.3f J, regenerated %.3f J, gear loss %.3f J, ring "
                "friction %.3f J, kinetic %.4f J, residual %.3g J\n",
                e.electrical_in, e.regenerated, gear, fric, kin, e.residual);
  assert_near(kin, 0.5 * (jin * i * i + J) * w * w, 1e-6 * e.electrical_in);
  assert_true(gear > 0.05 * (e.electrical_in - e.regenerated));
  assert_true(fabs(e.residual) < 1e-6 * e.electrical_in);
  rig_free(&r);
}

/* The thermal domain: a throttle's loss heats the oil (heat: oil), which loses heat through
 * a conductance to an ambient at -30 degC. With the tanks holding the pressures the loss P
 * is constant, so T(t) = T_inf + (T_0 - T_inf) exp(-G t / C), T_inf = T_a + P / G; and the
 * heat closes: what the losses put in is what the oil holds plus what the ambient took. */

static void test_thermal_network(void **state) {
  (void)state;
  rig r = rig_make("nodes:\n  na: {}\n  nb: {}\n"
                   "  oil: {domain: thermal, heat_capacity: 2 kJ/K, initial_temperature: 20 degC}\n"
                   "  air: {domain: thermal}\n"
                   "components:\n"
                   "  ta: {type: tank, port: na, pressure: 1.1 MPa}\n"
                   "  tb: {type: tank, port: nb, pressure: 0.1 MPa}\n"
                   "  o: {type: orifice, a: na, b: nb, diameter: 2 mm, heat: oil}\n"
                   "  env: {type: ambient, port: air, temperature: -30 degC}\n"
                   "  wall: {type: thermal_conductance, a: oil, b: air, conductance: 5 W/K}\n"
                   "scenario: {duration: 600 s}\n");
  const ddh_model *m = r.m;
  int oil = rig_node(&r, "oil"), air = rig_node(&r, "air");
  assert_string_equal(ddh_model_node_domain(m, oil), "thermal");
  assert_int_equal(m->node[air].x, -1); /* held by the ambient */
  const double C = 2000, G = 5, T0 = 293.15, Ta = 243.15;
  double P = rig_out(&r, "o.flow_m3_s") * 1e6; /* dp q: the throttle's loss */
  assert_true(P > 50);
  assert_near(rig_out(&r, "oil.temperature_K"), T0, 1e-12);
  assert_near(rig_out(&r, "wall.heat_flow_W"), G * (T0 - Ta), 1e-9);
  assert_near(rig_out(&r, "oil.heat_flow_W"), P - G * (T0 - Ta), 1e-9);
  double *dx = calloc((size_t)m->nx + 1, sizeof *dx);
  assert_int_equal(ddh_rhs_eval(m, &r.d->w, 0.0, r.d->x, dx), 0);
  assert_near(dx[m->node[oil].x], (P - G * (T0 - Ta)) / C, 1e-12);
  free(dx);
  rig_run(&r, 1e-9);
  double Tinf = Ta + P / G, T = ddh_node_p(m, oil, r.d->x);
  double Texact = Tinf + (T0 - Tinf) * exp(-G * 600.0 / C);
  double loss = tu_item(m, r.d, "o.throttling"), held = tu_item(m, r.d, "oil.heat");
  double absorbed = tu_item(m, r.d, "air.heat");
  print_message("thermal: P = %.3f W, T(600 s) = %.6f K (exact %.6f K); losses %.3f J = oil "
                "%.3f J + ambient %.3f J (residual %.3g J)\n",
                P, T, Texact, loss, held, absorbed, loss - held - absorbed);
  assert_near(T, Texact, 1e-5);
  assert_near(held, C * (T - T0), 1e-6 * loss);
  assert_near(loss, held + absorbed, 1e-9 * loss);
  rig_free(&r);
}

/* Walther's relation (ASTM D341) through ISO VG 46's points, 46 cSt at 40 degC and 8 cSt at
 * 100 degC: log10 log10(nu + 0.7) = A - B log10 T with A = 8.406093, B = 3.278993, which
 * gives (by hand, on a calculator) 6709.498 cSt at -30 degC, 409.5699 at 0, 117.5050 at 20,
 * 22.34737 at 60. A pump's laminar leakage between two tanks, its oil at 20 and at 60 degC
 * (a thermal node held by an ambient), differs by the ratio of the viscosities. */
static const char *visc_rig =
    "fluid: {viscosity: [[40 degC, 46 cSt], [100 degC, 8 cSt]], temperature: %g degC}\n"
    "nodes:\n  na: {thermal: oil}\n  nb: {thermal: oil}\n  nd: {}\n"
    "  oil: {domain: thermal}\n  sh: {domain: rotational, inertia: 0.01 kg.m2}\n"
    "components:\n"
    "  ta: {type: tank, port: na, pressure: 0.1 MPa}\n"
    "  tb: {type: tank, port: nb, pressure: 10.1 MPa}\n"
    "  td: {type: tank, port: nd, pressure: 0.1 MPa}\n"
    "  p1: {type: pump, shaft: sh, a: na, b: nb, drain: nd, displacement: 8 cm3/rev,\n"
    "       internal_leakage: 2e-12 m3/(s.Pa), viscous_friction: 0.001 Nm.s/rad}\n"
    "  env: {type: ambient, port: oil, temperature: %g degC}\n"
    "scenario: {duration: 1 s}\n";

static void test_viscosity_temperature(void **state) {
  (void)state;
  const double tc[] = {-30, 0, 20, 40, 60, 100};
  const double hand[] = {6709.497786, 409.5698668, 117.5049600, 46.0, 22.34736854, 8.0};
  double leak[6];
  char text[2048];
  for (int i = 0; i < 6; i++) {
    snprintf(text, sizeof text, visc_rig, 40.0, tc[i]);
    rig r = rig_make(text);
    /* the fluid's own viscosity at its temperature, and the pump's oil at the node's */
    double nu40 = NAN;
    assert_int_equal(ddh_model_param(r.m, "fluid.viscosity", &nu40), DDH_OK);
    assert_near(nu40 * 1e6, 46.0, 1e-9);
    int na = rig_node(&r, "na");
    assert_near(ddh_node_viscosity(r.m, na, r.d->x) * 1e6, hand[i], 2e-7 * hand[i]);
    snprintf(text, sizeof text, visc_rig, tc[i], 40.0);
    rig f = rig_make(text);
    double nu = NAN;
    assert_int_equal(ddh_model_param(f.m, "fluid.viscosity", &nu), DDH_OK);
    assert_near(nu * 1e6, hand[i], 2e-7 * hand[i]);
    rig_free(&f);
    leak[i] = -rig_out(&r, "p1.flow_m3_s"); /* b -> a through the gaps, the shaft at rest */
    rig_free(&r);
  }
  /* K = K_ref nu_ref / nu: 2e-12 m3/(s Pa) at 46 cSt, 10 MPa across */
  assert_near(leak[3], 2e-12 * 10e6, 1e-9 * leak[3]);
  double ratio = leak[2] / leak[4], want = hand[4] / hand[2];
  print_message("viscosity: %.4g cSt at -30 degC, %.4g at 0, %.4g at 20, %.4g at 60; leakage "
                "20/60 degC = %.6f (viscosity ratio %.6f)\n",
                hand[0], hand[1], hand[2], hand[4], ratio, want);
  assert_near(ratio, want, 0.01 * want);
  assert_near(ratio, want, 1e-9 * want);
  /* the datasheet's viscosity limits, watched while the pump turns: at -30 degC (6709 cSt)
   * above both over the whole run; at 40 degC (46 cSt) within both */
  static const char *turning =
      "  sh: {domain: rotational, inertia: 1 kg.m2, initial_speed: 1000 rpm}\n";
  for (int cold = 1; cold >= 0; cold--) {
    snprintf(text, sizeof text, visc_rig, 40.0, cold ? -30.0 : 40.0);
    char *sh = strstr(text, "  sh: {domain: rotational, inertia: 0.01 kg.m2}\n");
    assert_non_null(sh);
    char edited[2048];
    snprintf(edited, sizeof edited, "%.*s%s%s", (int)(sh - text), text, turning,
             sh + strlen("  sh: {domain: rotational, inertia: 0.01 kg.m2}\n"));
    char *pump = strstr(edited, "viscous_friction: 0.001 Nm.s/rad}");
    assert_non_null(pump);
    char rated[2200];
    snprintf(rated, sizeof rated, "%.*sviscous_friction: 0.001 Nm.s/rad, max_start_viscosity: "
             "1000 cSt, max_viscosity: 300 cSt}%s", (int)(pump - edited), edited,
             pump + strlen("viscous_friction: 0.001 Nm.s/rad}"));
    rig r = rig_make(rated);
    rig_run(&r, 1e-6);
    int seen = 0;
    for (int k = 0; k < ddh_rating_count(r.m); k++) {
      ddh_rating_stat st;
      assert_int_equal(ddh_rating_get(r.m, r.d, k, &st), DDH_OK);
      if (strstr(st.name, "viscosity")) {
        seen++;
        assert_true(st.above);
        if (cold) {
          assert_near(st.time_beyond, 1.0, 1e-6);
          assert_near(st.first, 0.0, 1e-9);
          assert_near(st.worst * 1e6, hand[0], 1e-6 * hand[0]);
        } else {
          assert_true(st.time_beyond == 0.0 && isnan(st.first));
          assert_near(st.worst * 1e6, 46.0, 1e-9);
        }
      }
    }
    assert_int_equal(seen, 2);
    rig_free(&r);
  }
}

/* Viscosity presets: ASTM D2270's worked examples (73.30 and 8.86 cSt: VI 92; 22.83 and
 * 5.05 cSt: VI 156, rounded), and ISO VG 46 at VI 100 and 150 against the standard's table
 * by hand: 46 cSt is H between its rows 6.7 (45.33) and 6.8 (46.44), so nu100 = 6.7604 cSt;
 * at VI 150, 10^N = 1 + 0.00715 x 50 and H(Y) = 46 Y^N between rows 8.0 (59.60) and 8.1
 * (60.74) gives nu100 = 8.098 cSt. A grade's model has its midpoint at 40 degC and that
 * nu100 at 100 degC (Walther through both), every grade VG10 to VG220 at VI 0 to 200
 * reproduces its VI within 1 %. */
static void test_viscosity_presets(void **state) {
  (void)state;
  double a = ddh_viscosity_index(73.30e-6, 8.86e-6), b = ddh_viscosity_index(22.83e-6, 5.05e-6);
  print_message("ASTM D2270 examples: VI %.2f (92), %.2f (156)\n", a, b);
  assert_true(floor(a + 0.5) == 92.0 && floor(b + 0.5) == 156.0);
  const double vi[] = {100, 150}, hand[] = {6.7604, 8.098};
  for (int k = 0; k < 2; k++) {
    double nu[2];
    for (int j = 0; j < 2; j++) {
      char text[512];
      snprintf(text, sizeof text,
               "fluid: {grade: VG46, viscosity_index: %g, temperature: %s}\n"
               "nodes: {n: {volume: 1 L}}\ncomponents: {t: {type: tank, port: n}}\n"
               "scenario: {duration: 0.01 s}\n",
               vi[k], j ? "100 degC" : "40 degC");
      rig r = rig_make(text);
      assert_int_equal(ddh_model_param(r.m, "fluid.viscosity", &nu[j]), DDH_OK);
      rig_free(&r);
    }
    print_message("VG46 VI %g: %.6g cSt at 40 degC, %.5g at 100 degC (by hand %.5g)\n", vi[k],
                  nu[0] * 1e6, nu[1] * 1e6, hand[k]);
    assert_near(nu[0] * 1e6, 46.0, 1e-9 * 46.0);
    assert_near(nu[1] * 1e6, hand[k], 0.01 * hand[k]);
  }
  const int grades[] = {5, 6, 7, 8, 9, 10, 11, 12, 13}; /* VG10 .. VG220 */
  double worst = 0;
  for (int g = 0; g < 9; g++) {
    for (double v = 0; v <= 200; v += 25) {
      double nu40 = ddh_grade_viscosity(grades[g]), nu100 = ddh_viscosity_at_100(nu40, v);
      if (isnan(nu100)) {
        assert_true(grades[g] == 13 && v > 175); /* VG220 at VI 200: above 30 cSt at 100 degC */
        continue;
      }
      worst = fmax(worst, fabs(ddh_viscosity_index(nu40, nu100) - v) / fmax(v, 1.0));
    }
  }
  print_message("presets VG10..VG220, VI 0..200: worst VI error %.2g\n", worst);
  assert_true(worst < 0.01);
}

/* The oil's thermal expansion: 1 L of air-free oil trapped behind a check valve, at 1 MPa
 * and 20 degC, warmed through 20 W/K from 30 degC air. Its mass and volume fixed, its
 * specific volume (1 + alpha dT) exp(-(p - p_r)/K(T)) stays put, so by hand
 * p = p_r + K(T) ((p0 - p_r)/K + ln(1 + alpha dT)), K(T) = K exp(-c dT): trapped oil gains
 * about K alpha = 1 MPa per kelvin. Without the coefficients the pressure does not move. */
static void test_thermal_expansion(void **state) {
  (void)state;
  static const char *trap =
      "fluid: {air_fraction: 0, thermal_expansion: %s, bulk_modulus_temperature_coefficient: "
      "%s, reference_temperature: 20 degC}\n"
      "nodes:\n  n: {volume: 1 L, initial_pressure: 1 MPa, thermal: oil}\n  t: {}\n"
      "  oil: {domain: thermal, heat_capacity: 2 kJ/K, initial_temperature: 20 degC}\n"
      "  hot: {domain: thermal}\n"
      "components:\n  v: {type: check_valve, a: t, b: n, area: 1 mm2, leakage_fraction: 0}\n"
      "  tk: {type: tank, port: t, pressure: 0.1 MPa}\n"
      "  heater: {type: ambient, port: hot, temperature: 30 degC}\n"
      "  g: {type: thermal_conductance, a: hot, b: oil, conductance: 20 W/K}\n"
      "scenario: {duration: 100 s}\n";
  char text[1500];
  snprintf(text, sizeof text, trap, "7e-4 1/K", "0.005 1/K");
  rig r = rig_make(text);
  double m0 = ddh_oil_mass(r.m, r.d);
  rig_run(&r, 1e-8);
  double T = rig_out(&r, "oil.temperature_K"), p = rig_out(&r, "n.p_Pa");
  double dT = T - 293.15, kt = 1.5e9 * exp(-0.005 * dT);
  double hand = 101325.0 + kt * ((1e6 - 101325.0) / 1.5e9 + log(1.0 + 7e-4 * dT));
  double dm = ddh_oil_mass(r.m, r.d) / m0 - 1.0;
  print_message("trapped oil warmed by %.3f K: %.6f MPa, by hand %.6f MPa; oil mass %.2g\n", dT,
                1e-6 * p, 1e-6 * hand, dm);
  assert_true(dT > 5.0);
  assert_near(p, hand, 1e-6 * (hand - 1e6));
  assert_true(fabs(dm) < 1e-12);
  rig_free(&r);
  snprintf(text, sizeof text, trap, "0", "0");
  r = rig_make(text);
  rig_run(&r, 1e-8);
  assert_near(rig_out(&r, "n.p_Pa"), 1e6, 1e-6);
  rig_free(&r);
}

/* `ddh thermal` on a model without a thermal network (the lumped oil): prototype2, whose
 * viscosity is constant, settles at T_a + P/G with P the mean of its hydraulic side's
 * losses over one cycle (p1, p2, the cylinder, the accumulators; summed here by name) and
 * G 3 W/K; with prototype2-thermal's fluid and pumps set by overrides it lands within 5 %
 * (of the rise) of the transient method on prototype2-thermal itself. */
/* The cost of the thermal states (`make bench`) is priced against
 * models/bench/prototype2-isothermal.yaml: it must be prototype2-thermal's circuit at its
 * initial 20 degC. With heat capacities that hold the temperatures there, prototype2-thermal
 * runs as that model does. */
static void test_isothermal_twin(void **state) {
  (void)state;
  const char *cols[] = {"cylinder.position_m", "line_c.p_Pa", "motor_shaft.speed_rad_s", NULL};
  const char *held[] = {"oil.heat_capacity=1e9 J/K", "motor_housing.heat_capacity=1e9 J/K",
                        NULL};
  tu_run a, b;
  ddh_run_opts o = {.rtol = 1e-8}; /* the two models' own difference, not their steps' */
  tu_simulate(&a, "prototype2-thermal", held, &o, cols);
  tu_simulate(&b, "bench/prototype2-isothermal", NULL, &o, cols);
  assert_int_equal(ddh_model_structure(a.m).states, ddh_model_structure(b.m).states + 2);
  for (int c = 0; c < 3; c++) {
    double ma = tu_max(&a, c, 0, 14), mb = tu_max(&b, c, 0, 14);
    print_message("%s: peak %.9g held at 20 degC, %.9g isothermal\n", cols[c], ma, mb);
    assert_near(ma, mb, 1e-7 * fabs(mb));
    assert_near(tu_at(&a, c, 14), tu_at(&b, c, 14), 1e-7 * fabs(mb));
  }
  tu_free(&a);
  tu_free(&b);
}

static void test_thermal_lumped(void **state) {
  (void)state;
  ddh_model *m = tu_load("prototype2", NULL);
  ddh_data *d = NULL;
  ddh_error err;
  assert_int_equal(ddh_data_create(m, &d, &err), DDH_OK);
  assert_int_equal(ddh_simulate(m, d, NULL, NULL, NULL, &err), DDH_OK);
  const char *hyd[] = {"p1.", "p2.", "cylinder.", "acc_a.", "acc_b."};
  double e = 0.0;
  for (int i = 0; i < ddh_energy_item_count(m); i++) {
    const char *n = ddh_energy_item_name(m, i);
    for (int k = 0; k < 5; k++) {
      if (!strncmp(n, hyd[k], strlen(hyd[k])) && !strcmp(ddh_energy_item_kind(m, i), "loss")) {
        e += ddh_energy_item_value(m, d, i);
      }
    }
  }
  ddh_data_free(d);
  ddh_model_free(m);
  double hand = 293.15 + e / 14.0 / 3.0;
  ddh_thermal_result r;
  assert_int_equal(ddh_thermal_simulate(tu_model("prototype2"), NULL, 0, NULL, &r, &err), DDH_OK);
  print_message("lumped prototype2: %.4f degC, by hand %.4f degC (%.3f W into the oil), %d run\n",
                r.node[0].t_eq - 273.15, hand - 273.15, e / 14.0, r.runs);
  assert_int_equal(r.method, 1);
  assert_int_equal(r.runs, 1);
  assert_near(r.node[0].t_eq, hand, 1e-6 * (hand - 293.15));
  assert_true(r.settled && r.node[0].t_end < r.node[0].t_eq && r.node[0].t95 > 0);
  ddh_thermal_result_free(&r);
  const char *sets[] = {"fluid.viscosity=[[40 degC, 46 cSt], [100 degC, 8 cSt]]",
                        "p1.volumetric_efficiency=1", "p2.volumetric_efficiency=1",
                        "p1.viscous_friction=0.0008 Nm.s/rad", "p2.viscous_friction=0.0006 Nm.s/rad"};
  ddh_thermal_opts o = {.max_cycles = 2000, .rate = 1.0 / 3600.0, .limit = 333.15,
                        .heat_capacity = 8e3};
  assert_int_equal(ddh_thermal_simulate(tu_model("prototype2"), sets, 5, &o, &r, &err), DDH_OK);
  double lumped = r.node[0].t_eq - 293.15;
  int runs = r.runs;
  ddh_thermal_result_free(&r);
  assert_int_equal(ddh_thermal_simulate(tu_model("prototype2-thermal"), NULL, 0, NULL, &r, &err),
                   DDH_OK);
  double transient = r.node[r.oil].t_eq - 293.15;
  ddh_thermal_result_free(&r);
  print_message("with Walther: lumped +%.3f K (%d runs), transient (prototype2-thermal) +%.3f K\n",
                lumped, runs, transient);
  assert_true(runs >= 2);
  assert_near(lumped, transient, 0.05 * transient);
}

/* The heat the oil carries: a throttle passes oil from nb (its oil in tb, 60 degC) to na
 * (its oil in ta, 20 degC); tb loses rho Q c_p T_b and ta gains it, with the throttle's
 * loss heating ta as well. Over a run the two nodes' heat and the loss balance. */
static void test_oil_carries_heat(void **state) {
  (void)state;
  rig r = rig_make("fluid: {specific_heat: 1900 J/(kg.K)}\n"
                   "nodes:\n  na: {thermal: ta}\n  nb: {thermal: tb}\n"
                   "  ta: {domain: thermal, heat_capacity: 2 kJ/K, initial_temperature: 20 degC}\n"
                   "  tb: {domain: thermal, heat_capacity: 3 kJ/K, initial_temperature: 60 degC}\n"
                   "components:\n"
                   "  t1: {type: tank, port: na, pressure: 0.1 MPa}\n"
                   "  t2: {type: tank, port: nb, pressure: 1.1 MPa}\n"
                   "  o: {type: orifice, a: nb, b: na, diameter: 1 mm, heat: ta}\n"
                   "scenario: {duration: 20 s}\n");
  const ddh_model *m = r.m;
  int ta = rig_node(&r, "ta"), tb = rig_node(&r, "tb"), nb = rig_node(&r, "nb");
  double q = rig_out(&r, "o.flow_m3_s"), loss = q * 1e6;
  assert_true(q > 1e-6);
  double *dx = calloc((size_t)m->nx + 1, sizeof *dx);
  assert_int_equal(ddh_rhs_eval(m, &r.d->w, 0.0, r.d->x, dx), 0);
  double rho = 0.5 * (r.d->w.rho[nb] + r.d->w.rho[rig_node(&r, "na")]);
  double carried = rho * q * 1900.0 * 333.15;
  assert_near(dx[m->node[tb].x] * 3000.0, -carried, 1e-9 * carried);
  assert_near(dx[m->node[ta].x] * 2000.0, carried + loss, 1e-9 * carried);
  free(dx);
  rig_run(&r, 1e-9);
  double ha = tu_item(m, r.d, "ta.heat"), hb = tu_item(m, r.d, "tb.heat");
  double lost = tu_item(m, r.d, "o.throttling");
  print_message("enthalpy: %.1f W carried at t = 0; over 20 s ta %.1f J, tb %.1f J, the "
                "throttle's loss %.1f J (balance %.2g J)\n",
                carried, ha, hb, lost, ha + hb - lost);
  assert_near(ha + hb, lost, 1e-6 * fabs(ha));
  rig_free(&r);
}

/* The winding's copper at its heat node's temperature: R(T) = R (1 + 0.00393 (T - 20 degC)).
 * At 10 A and rest, L di/dt differs between 20 and 100 degC by -1.5 R 0.00393 80 i, and the
 * copper loss by the same factor. */
/* The cylinder's seals and a wet motor in cold oil: the viscous seal friction and a wet
 * motor's viscous drag go as the viscosity at the oil's temperature, the piston's laminar
 * leakage as its inverse, against their values at the fluid's 40 degC; a greased motor's
 * drag does not move. Hand values: Walther through 46 cSt at 40 degC and 8 at 100 degC. */
static void test_cold_seals_wet_motor(void **state) {
  (void)state;
  const double tc[] = {40, 0, -30}, nu[] = {46.0, 409.5698668, 6709.497786};
  for (int k = 0; k < 3; k++) {
    for (int wet = 0; wet < 2; wet++) {
      char text[1400];
      snprintf(text, sizeof text,
               "fluid: {viscosity: [[40 degC, 46 cSt], [100 degC, 8 cSt]]}\n"
               "nodes:\n  nc: {thermal: oil}\n  nr: {thermal: oil}\n  oil: {domain: thermal}\n"
               "  s: {domain: rotational, inertia: 0.01 kg.m2}\n"
               "components:\n"
               "  tc: {type: tank, port: nc, pressure: 5.1 MPa}\n"
               "  tr: {type: tank, port: nr, pressure: 1.1 MPa}\n"
               "  payload: {type: mass, mass: 100 kg}\n"
               "  cyl: {type: cylinder, cap: nc, rod: nr, load: payload, piston_diameter: 60 mm,\n"
               "        rod_diameter: 30 mm, stroke: 400 mm, initial_position: 200 mm,\n"
               "        friction_coulomb: 0 N, friction_static: 0 N, friction_viscous: 1000 N.s/m,\n"
               "        leakage: 1e-12 m3/(s.Pa)}\n"
               "  m: {type: pmsm, shaft: s, torque_constant: 1 Nm/A, resistance: 1 ohm,\n"
               "      inductance: 1 mH, inertia: 0.01 kg.m2, friction_torque: 0 Nm,\n"
               "      viscous_friction: 0.01 Nm.s/rad, iron_loss_torque: 0 Nm,\n"
               "      iron_loss_viscous: 0 Nm.s/rad, max_torque: 100 Nm, max_speed: 10000 rpm,\n"
               "      heat: oil, lubrication: %s}\n"
               "  env: {type: ambient, port: oil, temperature: %g degC}\n"
               "scenario: {duration: 1 s}\n",
               wet ? "oil" : "grease", tc[k]);
      rig r = rig_make(text);
      rig_state(&r, "cyl", DDH_CYL_VELOCITY, 0.1);
      r.d->x[r.m->node[rig_node(&r, "s")].x] = 100.0;
      const double ratio = nu[k] / 46.0;
      assert_near(rig_out(&r, "cyl.friction_N"), 1000.0 * 0.1 * ratio, 1e-6 * ratio);
      const ddh_comp *c = &r.m->comp[ddh_model_component_index(r.m, "cyl")];
      assert_near(r.d->w.qd[c->q + 1], 1e-12 * 4e6 * 4e6 / ratio, 1e-9 * 16.0 / ratio);
      const ddh_comp *mc = &r.m->comp[ddh_model_component_index(r.m, "m")];
      double drag = r.d->w.qd[mc->q + 4] / 100.0; /* its friction's power T_f w */
      assert_near(drag, 0.01 * 100.0 * (wet ? ratio : 1.0), 1e-9 * drag);
      if (wet && k == 2) {
        print_message("at -30 degC (%.1f times 40 degC's viscosity): seal friction %.1f N, "
                      "leakage power %.3f W, wet motor's drag %.2f Nm\n",
                      ratio, rig_out(&r, "cyl.friction_N"), r.d->w.qd[c->q + 1], drag);
      }
      rig_free(&r);
    }
  }
}

/* A cooler with a thermostat: 10 kJ/K of oil at 70 degC, 20-degC air, 100 W/K with the fan
 * on, 10 W/K off, the fan on above 60 degC and off below 55, sampled every second. By
 * hand: T = 20 + 50 exp(-t/100 s) until the first sample below 55 degC (t = 36 s, the
 * crossing at 35.67 s), then the 1000-s decay from there. The heat the oil lost is what the
 * air took. */
static void test_cooler_thermostat(void **state) {
  (void)state;
  rig r = rig_make(
      "nodes:\n  oil: {domain: thermal, heat_capacity: 10 kJ/K, initial_temperature: 70 degC}\n"
      "  air: {domain: thermal}\n"
      "components:\n"
      "  env: {type: ambient, port: air, temperature: 20 degC}\n"
      "  ac: {type: cooler, oil: oil, air: air, cooling_power: 100 W/K,"
      " still_cooling_power: 10 W/K, fan_on: 60 degC, fan_band: 5 K}\n"
      "scenario: {duration: 600 s}\n");
  ddh_error err;
  ddh_run_opts o = {.rtol = 1e-10};
  ddh_data_free(r.d);
  assert_int_equal(ddh_data_create(r.m, &r.d, &err), DDH_OK);
  assert_int_equal(ddh_reset(r.m, r.d, &o, &err), DDH_OK);
  const double t_off = 100.0 * log(50.0 / 35.0);
  assert_true(t_off > 35.0 && t_off < 36.0);
  double hand30 = 20.0 + 50.0 * exp(-0.3), at36 = 20.0 + 50.0 * exp(-0.36);
  double hand600 = 20.0 + (at36 - 20.0) * exp(-(600.0 - 36.0) / 1000.0);
  assert_int_equal(ddh_advance(r.m, r.d, 30.0, &err), DDH_OK);
  double t30 = rig_out(&r, "oil.temperature_K") - 273.15;
  assert_near(rig_out(&r, "ac.fan_1"), 1.0, 0.0);
  assert_near(t30, hand30, 1e-6);
  assert_near(rig_out(&r, "ac.heat_flow_W"), 100.0 * (t30 - 20.0), 1e-6);
  assert_int_equal(ddh_advance(r.m, r.d, 36.5, &err), DDH_OK);
  assert_near(rig_out(&r, "ac.fan_1"), 0.0, 0.0);
  assert_int_equal(ddh_advance(r.m, r.d, 600.0, &err), DDH_OK);
  double t600 = rig_out(&r, "oil.temperature_K") - 273.15;
  double lost = 10e3 * (70.0 - t600), taken = tu_item(r.m, r.d, "air.heat");
  print_message("cooler: %.6f degC at 30 s (hand %.6f), fan off at 36 s, %.6f degC at 600 s "
                "(hand %.6f); the oil lost %.3f J, the air took %.3f J\n",
                t30, hand30, t600, hand600, lost, taken);
  assert_near(t600, hand600, 1e-6);
  assert_near(taken, lost, 1e-6 * lost);
  rig_free(&r);
}

static void test_winding_temperature(void **state) {
  (void)state;
  double didt[2], loss[2];
  for (int k = 0; k < 2; k++) {
    char text[1024];
    snprintf(text, sizeof text,
             "nodes: {na: {}, nb: {}, nd: {}, s: {domain: rotational, inertia: 0.01 kg.m2},"
             " wdg: {domain: thermal}}\ncomponents:\n"
             "  m: {type: pmsm, shaft: s, torque_constant: 1 Nm/A, resistance: 1 ohm, inductance:"
             " 1 mH, inertia: 0.01 kg.m2, max_torque: 100 Nm, max_speed: 10000 rpm, heat: wdg}\n"
             TANKS "  p: {type: pump, shaft: s, displacement: 11 cm3/rev, a: na, b: nb, drain: nd}\n"
             "  env: {type: ambient, port: wdg, temperature: %d degC}\n"
             "scenario: {duration: 1 s}\n",
             k ? 100 : 20);
    rig r = rig_make(text);
    const ddh_model *m = r.m;
    const ddh_comp *c = &m->comp[ddh_model_component_index(m, "m")];
    r.d->x[c->x + DDH_PMSM_CURRENT] = 10;
    double *dx = calloc((size_t)m->nx + 1, sizeof *dx);
    assert_int_equal(ddh_rhs_eval(m, &r.d->w, 0.0, r.d->x, dx), 0);
    didt[k] = dx[c->x + DDH_PMSM_CURRENT];
    loss[k] = r.d->w.qd[c->q + 2];
    free(dx);
    rig_free(&r);
  }
  const double dr = 1.5 * 1.0 * 0.00393 * 80.0;
  assert_near(didt[1] - didt[0], -dr * 10.0 / 1.5e-3, 1e-9 * fabs(didt[0]) + 1e-6);
  assert_near(loss[0], 1.5 * 100.0, 1e-9);
  assert_near(loss[1], (1.5 + dr) * 100.0, 1e-9);
}

/* A battery's constant-current discharge: a 50-A load on its bus. Against the hand
 * solution of the Thevenin model, SOC(t) = SOC_0 - I t / Q and
 *   V(t) = OCV(SOC(t)) - I R0 - I R1 (1 - exp(-t / (R1 C1))),
 * and its charge: the integral of i is Q times the fall of SOC. */
static void test_battery_discharge(void **state) {
  (void)state;
  const double I = 50, Q = 20 * 3600.0, R0 = 0.05, R1 = 0.03, C1 = 2000, soc0 = 0.8;
  rig r = rig_make("nodes:\n  bus: {domain: dc, capacitance: 2 mF, initial_voltage: 649.5 V}\n"
                   "components:\n"
                   "  pack: {type: battery, port: bus, capacity: 20 A.h, series_resistance: "
                   "0.05 ohm, rc_resistance: 0.03 ohm, rc_capacitance: 2000 F, initial_soc: 80 %,"
                   " open_circuit_voltage: [[0 %, 560 V], [50 %, 640 V], [100 %, 660 V]],"
                   " max_discharge_current: 40 A}\n"
                   "  aux: {type: dc_load, port: bus, current: 50 A}\n"
                   "scenario: {duration: 600 s}\n");
  const ddh_model *m = r.m;
  /* OCV(80 %) = 640 + 20 * 30 / 50 = 652 V: at t = 0 the terminal is 652 - 50 R0 */
  assert_near(rig_out(&r, "pack.ocv_V"), 652.0, 1e-12);
  assert_near(rig_out(&r, "pack.current_A"), (652.0 - 649.5) / R0, 1e-9);
  const double times[] = {1, 30, 60, 120, 300, 600};
  ddh_error err;
  ddh_run_opts o = {.rtol = 1e-9};
  assert_int_equal(ddh_reset(m, r.d, &o, &err), DDH_OK);
  double worst = 0.0;
  for (int k = 0; k < 6; k++) {
    if (ddh_advance(m, r.d, times[k], &err)) {
      fail_msg("%s", err.msg);
    }
    /* the charge balance: what the load took, less what the bus's 2 mF gave back as its
     * voltage fell, came out of the battery */
    double t = times[k], vb = rig_out(&r, "bus.voltage_V");
    double soc = soc0 - (I * t - 2e-3 * (649.5 - vb)) / Q;
    assert_near(rig_out(&r, "pack.soc_1"), soc, 1e-10);
    double ocv = soc > 0.5 ? 640 + 20 * (soc - 0.5) / 0.5 : 560 + 80 * soc / 0.5;
    double v = ocv - I * R0 - I * R1 * (1 - exp(-t / (R1 * C1)));
    worst = fmax(worst, fabs(vb - v));
  }
  double charge = tu_item(m, r.d, "pack.charge_out");
  double dsoc = soc0 - rig_out(&r, "pack.soc_1");
  print_message("battery: terminal voltage within %.2g V of the hand solution over 600 s; "
                "charge %.6f C against Q dSOC %.6f C\n",
                worst, charge, Q * dsoc);
  assert_true(worst < 1e-4);
  assert_near(charge, Q * dsoc, 1e-6 * charge);
  /* the rating: 50 A against its 40-A limit, all the run */
  ddh_rating_stat rs;
  int found = 0;
  for (int k = 0; k < ddh_rating_count(m); k++) {
    if (ddh_rating_get(m, r.d, k, &rs) == DDH_OK && !strcmp(rs.name, "max_discharge_current")) {
      assert_true(rs.time_beyond > 599.0);
      found = 1;
    }
  }
  assert_true(found);
  rig_free(&r);
}

/* A supercapacitor discharged by a constant current: v_c = v_0 - I t / (C + C_bus) (the
 * bus's capacitance falls with it), the bus ESR I below it, the loss ESR I^2 t, and its
 * stored energy C v^2 / 2 in the balance. */
static void test_supercapacitor(void **state) {
  (void)state;
  rig r = rig_make("nodes:\n  bus: {domain: dc, capacitance: 1 mF, initial_voltage: 399 V}\n"
                   "components:\n"
                   "  sc: {type: supercapacitor, port: bus, capacitance: 5 F, esr: 0.05 ohm,"
                   " initial_voltage: 400 V, max_voltage: 420 V}\n"
                   "  aux: {type: dc_load, port: bus, current: 20 A}\n"
                   "scenario: {duration: 30 s}\n");
  const ddh_model *m = r.m;
  rig_run(&r, 1e-9);
  double vc = 400 - 20 * 30 / (5.0 + 1e-3), isc = 20 * 5.0 / (5.0 + 1e-3);
  assert_near(rig_out(&r, "sc.voltage_V"), vc, 1e-6);
  assert_near(rig_out(&r, "bus.voltage_V"), vc - isc * 0.05, 1e-6);
  assert_near(tu_item(m, r.d, "sc.esr"), 0.05 * isc * isc * 30, 1e-6);
  ddh_energy e;
  assert_int_equal(ddh_energy_get(m, r.d, &e), DDH_OK);
  assert_near(e.stored_change - tu_item(m, r.d, "bus.capacitor"),
              0.5 * 5 * (vc * vc - 400 * 400), 1e-3);
  assert_true(fabs(e.residual) < 1e-6 * fabs(e.boundary));
  rig_free(&r);
}

/* A DC/DC converter holding a 600-V bus from a 400-V store, at a state: the output current
 * from its droop, the input power with its efficiency, and its limit. */
static void test_dc_dc(void **state) {
  (void)state;
  rig r = rig_make("nodes:\n  store: {domain: dc, capacitance: 1 F, initial_voltage: 400 V}\n"
                   "  bus: {domain: dc, capacitance: 2 mF, initial_voltage: 598 V}\n"
                   "components:\n"
                   "  conv: {type: dc_dc, a: store, b: bus, voltage: 600 V, droop_resistance: "
                   "0.1 ohm, max_current: 100 A, efficiency: 0.95, idle_loss: 20 W}\n"
                   "  aux: {type: dc_load, port: bus, power: 5 kW}\n"
                   "scenario: {duration: 1 s}\n");
  double ib = (600 - 598) / 0.1, pb = 598 * ib, pa = pb / 0.95 + 20;
  assert_near(rig_out(&r, "conv.current_A"), ib, 1e-9);
  assert_near(rig_out(&r, "conv.input_current_A"), pa / 400, 1e-9);
  assert_near(rig_out(&r, "aux.current_A"), 5000 / 598.0, 1e-9);
  /* far below its set-point the output is the current limit */
  int bus = rig_node(&r, "bus");
  r.d->x[r.m->node[bus].x] = 500;
  assert_near(rig_out(&r, "conv.current_A"), 100, 1e-12);
  /* above it, power flows back into the store at the efficiency */
  r.d->x[r.m->node[bus].x] = 601;
  ib = -10;
  assert_near(rig_out(&r, "conv.current_A"), ib, 1e-9);
  assert_near(rig_out(&r, "conv.input_current_A"), (601 * ib * 0.95 + 20) / 400, 1e-9);
  rig_free(&r);
}

/* A brake chopper's duty rises smoothly from its threshold to a band above it. */
static void test_brake_chopper(void **state) {
  (void)state;
  rig r = rig_make("nodes:\n  bus: {domain: dc, capacitance: 2 mF, initial_voltage: 575 V}\n"
                   "components:\n"
                   "  ch: {type: brake_chopper, port: bus, resistance: 10 ohm, on_voltage: 570 V,"
                   " band: 10 V, max_power: 20 kW}\n"
                   "  aux: {type: dc_load, port: bus, current: 0 A}\n"
                   "scenario: {duration: 1 s}\n");
  assert_near(rig_out(&r, "ch.duty_1"), 0.5, 1e-12); /* halfway up the band */
  assert_near(rig_out(&r, "ch.power_W"), 0.5 * 575 * 575 / 10, 1e-9);
  int bus = rig_node(&r, "bus");
  r.d->x[r.m->node[bus].x] = 565;
  assert_near(rig_out(&r, "ch.current_A"), 0.0, 1e-15);
  r.d->x[r.m->node[bus].x] = 590;
  assert_near(rig_out(&r, "ch.current_A"), 59.0, 1e-12);
  rig_free(&r);
}

/* A genset: a diesel engine with its PI governor turning a generator that holds a 600-V
 * bus, loaded by 5 kW of auxiliaries, then by 6 kW from t = 2 s. Fuel at steady state is
 * the Willans line's, (P_e / eta_g + T_f w) / eta_i / LHV. The speed dip after the step
 * against the linearized hand solution: with the bus held (its voltage loop is three
 * decades faster), the shaft's load torque steps by dT = dP / (eta_g w_0) and falls with
 * speed as P / (eta_g w^2), so
 *   J dw'' + (Kp + b - P_1 / (eta_g w_0^2)) dw' + Ki dw = 0,  dw(0) = 0, dw'(0) = -dT / J
 *   dw(t) = -dT / (J w_d) exp(-s t) sin(w_d t). */
static void test_genset_load_step(void **state) {
  (void)state;
  rig r = rig_make("nodes:\n  bus: {domain: dc, capacitance: 5 mF, initial_voltage: 600 V}\n"
                   "components:\n"
                   "  diesel: {type: engine, inertia: 0.5 kg.m2, governed_speed: 1800 rpm,"
                   " governor_kp: 2 Nm.s/rad, governor_ki: 20 Nm/rad, friction_torque: 5 Nm,"
                   " viscous_friction: 0.01 Nm.s/rad,"
                   " max_torque: [[800 rpm, 60 Nm], [1500 rpm, 80 Nm], [2500 rpm, 70 Nm]]}\n"
                   "  gen: {type: generator, shaft: diesel, bus: bus, inertia: 0.1 kg.m2,"
                   " voltage: 600 V, max_current: 40 A, efficiency: 0.93}\n"
                   "  aux: {type: dc_load, port: bus, power: 5 kW}\n"
                   "scenario: {duration: 10 s}\n");
  const ddh_model *m = r.m;
  const double J = 0.6, kp = 2, ki = 20, b = 0.01, eta = 0.93, w0 = 1800 * DDH_PI / 30;
  const double lhv = 42.6e6, etai = 0.42, P0 = 5000, P1 = 6000;
  ddh_error err;
  ddh_run_opts o = {.rtol = 1e-9};
  assert_int_equal(ddh_reset(m, r.d, &o, &err), DDH_OK);
  assert_int_equal(ddh_advance(m, r.d, 2.0, &err), DDH_OK);
  double fuel0 = (P0 / eta + (5 + b * w0) * w0) / etai / lhv;
  assert_near(rig_out(&r, "diesel.speed_rad_s"), w0, 1e-6);
  assert_near(rig_out(&r, "diesel.fuel_rate_kg_s"), fuel0, 1e-5 * fuel0);
  assert_int_equal(ddh_set_input(m, r.d, "aux.power", P1), DDH_OK);
  double c = kp + b - P1 / (eta * w0 * w0), sg = c / (2 * J), wd = sqrt(ki / J - sg * sg);
  double dT = (P1 - P0) / (eta * w0), amp = dT / (J * wd);
  double worst = 0, dip = 0, t_dip = 0;
  for (int k = 1; k <= 300; k++) {
    double t = 2.0 + 0.01 * k;
    assert_int_equal(ddh_advance(m, r.d, t, &err), DDH_OK);
    double dw = rig_out(&r, "diesel.speed_rad_s") - w0;
    double hand = -amp * exp(-sg * (t - 2.0)) * sin(wd * (t - 2.0));
    worst = fmax(worst, fabs(dw - hand));
    if (dw < dip) {
      dip = dw;
      t_dip = t - 2.0;
    }
  }
  double t_hand = atan(wd / sg) / wd;
  double dip_hand = -amp * exp(-sg * t_hand) * sin(wd * t_hand);
  assert_int_equal(ddh_advance(m, r.d, 10.0, &err), DDH_OK);
  double fuel1 = (P1 / eta + (5 + b * w0) * w0) / etai / lhv;
  print_message("genset: 5 -> 6 kW at 2 s: speed dips %.4f rad/s at %.2f s (hand %.4f at "
                "%.3f s), within %.3g rad/s of the hand solution over 3 s; fuel %.4g -> %.4g "
                "kg/s (hand %.4g -> %.4g)\n",
                dip, t_dip, dip_hand, t_hand, worst, fuel0, rig_out(&r, "diesel.fuel_rate_kg_s"),
                fuel0, fuel1);
  assert_true(worst < 0.03 * fabs(dip_hand));
  assert_near(rig_out(&r, "diesel.speed_rad_s"), w0, 1e-3);
  assert_near(rig_out(&r, "diesel.fuel_rate_kg_s"), fuel1, 1e-4 * fuel1);
  assert_near(rig_out(&r, "bus.voltage_V"), 600, 1e-3);
  /* the ledger: fuel in is what the engine and generator lose and the load takes */
  ddh_energy e;
  assert_int_equal(ddh_energy_get(m, r.d, &e), DDH_OK);
  assert_true(e.fuel > 0 && e.electrical_in == 0);
  assert_true(fabs(e.residual) < 1e-8 * e.fuel);
  assert_near(tu_item(m, r.d, "diesel.fuel") / lhv, rig_out(&r, "diesel.fuel_mass_kg"),
              1e-8 * rig_out(&r, "diesel.fuel_mass_kg"));
  rig_free(&r);
}

/* The energy management of a battery-and-genset bus loaded by 3 kW: it starts the genset
 * below 50 % SOC and stops it above 55 %, at its 0.1-s samples; while it runs (and once the
 * engine is up to speed) the generator follows P_aux + K (SOC_target - SOC); stopped, the
 * engine burns no fuel. */
static void test_ems(void **state) {
  (void)state;
  rig r = rig_make("nodes:\n  bus: {domain: dc, capacitance: 5 mF, initial_voltage: 600 V}\n"
                   "components:\n"
                   "  pack: {type: battery, port: bus, capacity: 0.5 A.h, series_resistance: "
                   "0.1 ohm, nominal_voltage: 600 V, initial_soc: 52 %}\n"
                   "  diesel: {type: engine, inertia: 0.5 kg.m2, governed_speed: 1800 rpm,"
                   " governor_kp: 2 Nm.s/rad, governor_ki: 20 Nm/rad, friction_torque: 5 Nm,"
                   " max_torque: [[800 rpm, 60 Nm], [1500 rpm, 80 Nm], [2500 rpm, 70 Nm]]}\n"
                   "  gen: {type: generator, shaft: diesel, bus: bus, voltage: 600 V,"
                   " max_current: 20 A, efficiency: 0.93}\n"
                   "  ems: {type: ems, battery: pack, engine: diesel, generator: gen, start_soc:"
                   " 50 %, stop_soc: 55 %, target_soc: 60 %, soc_gain: 20 kW, min_power: 1 kW,"
                   " max_power: 8 kW}\n"
                   "  aux: {type: dc_load, port: bus, power: 3 kW}\n"
                   "scenario: {duration: 120 s}\n");
  const ddh_model *m = r.m;
  ddh_error err;
  ddh_run_opts o = {.rtol = 1e-8};
  assert_int_equal(ddh_reset(m, r.d, &o, &err), DDH_OK);
  int starts = 0, stops = 0, follows = 0;
  double prev_on = 0, prev_soc = 0.52, soc_lo = 1, soc_hi = 0, worst = 0;
  for (int k = 1; k <= 1200; k++) {
    assert_int_equal(ddh_advance(m, r.d, 0.1 * k, &err), DDH_OK);
    double on = rig_out(&r, "ems.running_1"), soc = rig_out(&r, "pack.soc_1");
    double pref = rig_out(&r, "ems.power_ref_W");
    double up = rig_out(&r, "diesel.speed_rad_s") >= 0.9 * 1800 * DDH_PI / 30;
    soc_lo = fmin(soc_lo, soc);
    soc_hi = fmax(soc_hi, soc);
    if (on != prev_on) {
      /* a start below 50 %, a stop above 55 %, decided at the sample that began the
       * interval just run (its SOC is the one the last step started from) */
      if (on > 0.5) {
        starts++;
        assert_true(prev_soc < 0.5);
      } else {
        stops++;
        assert_true(prev_soc > 0.55);
      }
    } else if (on < 0.5 && k > 1) {
      assert_true(rig_out(&r, "diesel.fuel_rate_kg_s") == 0.0);
      assert_true(pref == 0.0);
    } else if (on > 0.5 && up && pref > 1000 && pref < 8000) { /* the follower at work */
      worst = fmax(worst, fabs(pref - (3000 + 20e3 * (0.6 - soc))) / pref);
      follows++;
    }
    prev_on = on;
    prev_soc = soc;
  }
  ddh_energy e;
  assert_int_equal(ddh_energy_get(m, r.d, &e), DDH_OK);
  print_message("ems: %d starts, %d stops; SOC within %.2f..%.2f %%; the follower within %.2g of "
                "P_aux + K (SOC_t - SOC) at %d samples; fuel %.0f J, battery %.0f J out, "
                "residual %.2g J\n",
                starts, stops, 100 * soc_lo, 100 * soc_hi, worst, follows, e.fuel,
                e.electrical_in, e.residual);
  assert_true(starts >= 2 && stops >= 2);
  assert_true(soc_lo > 0.49 && soc_hi < 0.56);
  assert_true(follows > 100 && worst < 0.02);
  assert_true(fabs(e.residual) < 1e-8 * (e.fuel + e.electrical_in));
  rig_free(&r);
}

#define CYL_RIG                                                                          \
  "nodes: {nc: {}, nr: {}}\ncomponents:\n"                                               \
  "  tc: {type: tank, port: nc, pressure: 2 MPa}\n"                                      \
  "  tr: {type: tank, port: nr, pressure: 0.5 MPa}\n"                                    \
  "  c: {type: cylinder, piston_diameter: 60 mm, rod_diameter: 30 mm, stroke: 400 mm,"   \
  " initial_position: 100 mm, cap: nc, rod: nr, load: w, friction_coulomb: 50,"          \
  " friction_static: 80, stribeck_velocity: 10 mm/s, friction_viscous: 1000,"           \
  " friction_smoothing: 1 mm/s}\n"

static void test_cylinder(void **state) {
  (void)state;
  rig r = rig_make(CYL_RIG "  w: {type: mass, mass: 150 kg}\n" SCEN);
  double a1 = DDH_PI * 0.06 * 0.06 / 4, ar = DDH_PI * 0.03 * 0.03 / 4, a3 = a1 - ar;
  assert_near(rig_out(&r, "c.force_N"), 2e6 * a1 - 0.5e6 * a3 - 101325 * ar, 1e-9);
  assert_near(rig_out(&r, "c.friction_N"), 0, 1e-12);
  rig_state(&r, "c", 1, 0.05);
  double ff = (50 + 30 * exp(-25.0)) * tanh(50.0) + 1000 * 0.05;
  assert_near(rig_out(&r, "c.friction_N"), ff, 1e-9);
  assert_near(rig_out(&r, "c.cap_flow_m3_s"), a1 * 0.05, 1e-15);
  assert_near(rig_out(&r, "c.rod_flow_m3_s"), a3 * 0.05, 1e-15);
  /* the payload's height is the extension times sin(90 deg) */
  rig_state(&r, "c", 0, 0.3);
  assert_near(rig_out(&r, "w.height_m"), 0.2, 1e-12);
  rig_free(&r);
}

static void test_boom_kinematics(void **state) {
  (void)state;
  rig r = rig_make(CYL_RIG "  w: {type: boom, boom_mass: 20 kg, boom_length: 1.5 m, base_x: 0.1 m,"
                   " base_y: -0.6 m, attach_radius: 0.5 m, retracted_length: 0.626 m, tip_load: tip}\n"
                   "  tip: {type: mass, mass: 150 kg}\n" SCEN);
  /* at x = 0.02 m the pins are 0.646 m apart: law of cosines by hand */
  rig_state(&r, "c", 0, 0.02);
  double rp = 0.5, rb = hypot(0.1, -0.6), s = 0.646;
  double psi = acos((rp * rp + rb * rb - s * s) / (2 * rp * rb));
  double th = psi + atan2(-0.6, 0.1);
  assert_near(rig_out(&r, "w.angle_rad"), th, 1e-12);
  /* the lever ds/dtheta against a central difference of the angle */
  double h = 1e-6, lever = rig_out(&r, "w.lever_m");
  rig_state(&r, "c", 0, 0.02 + h);
  double tp = rig_out(&r, "w.angle_rad");
  rig_state(&r, "c", 0, 0.02 - h);
  double tm = rig_out(&r, "w.angle_rad");
  assert_near(lever, 2 * h / (tp - tm), 1e-6);
  assert_near(lever, rp * rb * sin(psi) / s, 1e-12);
  rig_free(&r);
}

/* ---------- the excavator's front ---------- */

/* three cylinders whose chambers have their own nodes, and the front they turn: the boom
 * and arm geometry and masses of OpenHydraulics' excavator example, a bucket on a direct
 * lever. NODES_OPEN pins the chambers with tanks (statics), else they are closed volumes
 * (dynamics) */
#define EXC_CYLS(fr)                                                                         \
  "  boom_cyl: {type: cylinder, piston_diameter: 190.9 mm, rod_diameter: 70.7 mm, stroke:"   \
  " 1.25 m, initial_position: 1.19 m, cap: bc, rod: br, load: front, piston_mass: 20 kg" fr   \
  "}\n  arm_cyl: {type: cylinder, piston_diameter: 145 mm, rod_diameter: 50 mm, stroke:"    \
  " 1.64 m, initial_position: 0.71 m, cap: ac, rod: ar, load: front, piston_mass: 10 kg" fr   \
  "}\n  bucket_cyl: {type: cylinder, piston_diameter: 95 mm, rod_diameter: 50 mm, stroke:"  \
  " 0.9 m, initial_position: 0.45 m, cap: kc, rod: kr, load: front, piston_mass: 5 kg" fr     \
  "}\n"
#define EXC_FRONT(boom, arm, bucket, extra)                                                  \
  "  front: {type: excavator, boom_cylinder: boom_cyl, arm_cylinder: arm_cyl,"              \
  " bucket_cylinder: bucket_cyl, boom_length: 7.11 m, " boom ", boom_base_x: 0.819 m,"     \
  " boom_base_y: -0.725 m, boom_rod_x: 2.85 m, boom_rod_y: 1.18 m, boom_retracted_length:" \
  " 2.48 m, arm_length: 3.654 m, " arm ", arm_base_x: 4.22 m, arm_base_y: 1.33 m,"         \
  " arm_rod_x: -0.92 m, arm_rod_y: 0.217 m, arm_retracted_length: 2.26 m,"                 \
  " bucket_length: 1.4 m, " bucket ", bucket_base_x: 0.49 m, bucket_base_y: 0.96 m" extra   \
  "}\n"
/* the bucket on a direct lever, or on OpenHydraulics' four-bar linkage */
#define EXC_LEVER ", bucket_rod_x: -0.6 m, bucket_rod_y: 0.9 m, bucket_retracted_length: 2.5 m"
#define EXC_FOURBAR                                                                           \
  ", bucket_rod_x: -0.1795 m, bucket_rod_y: 0.4931 m, bucket_retracted_length: 2.30 m,"      \
  " bucket_rocker_x: 2.97 m, bucket_rocker_y: 0.13 m, bucket_rocker_length: 0.717 m,"        \
  " bucket_coupler_length: 0.674 m"
#define EXC_BOOM "boom_mass: 1307 kg, boom_cg_x: 3.44 m, boom_cg_y: 0.65 m, boom_inertia: 8060 kg.m2"
#define EXC_ARM "arm_mass: 700.5 kg, arm_cg_x: 1.176 m, arm_cg_y: 0.296 m, arm_inertia: 2191 kg.m2"
#define EXC_BUCKET                                                                           \
  "bucket_mass: 500 kg, bucket_cg_x: 0.5 m, bucket_cg_y: -0.6 m, bucket_inertia: 100 kg.m2," \
  " payload: 1500 kg, payload_x: 0.7 m, payload_y: -0.3 m"

/* the front by hand: joint angles, the tip, the bodies' potential energy (g = 9.81, the default) */
typedef struct exc_hand {
  double phi[3], tip[2], u;
} exc_hand;

/* the intersection of the circles about a (radius ra) and b (radius rb) on the side of the
 * line a -> b that sense gives (+1: counter-clockwise) */
static void circles(const double a[2], double ra, const double b[2], double rb, double sense,
                    double out[2]) {
  double dx = b[0] - a[0], dy = b[1] - a[1], d = hypot(dx, dy);
  double along = (d * d + ra * ra - rb * rb) / (2 * d), across = sqrt(ra * ra - along * along);
  out[0] = a[0] + (along * dx - sense * across * dy) / d;
  out[1] = a[1] + (along * dy + sense * across * dx) / d;
}

/* the bucket's joint angle on the four-bar of EXC_FOURBAR: the rocker's joint M from the
 * rocker's pin A and the cylinder's base pin C (clockwise of A -> C), then the coupler's pin
 * from the bucket's joint B and M (clockwise of B -> M) */
static double exc_four_bar(double s) {
  const double a[2] = {2.97, 0.13}, cpin[2] = {0.49, 0.96}, b[2] = {3.654, 0};
  const double pin[2] = {-0.1795, 0.4931};
  double mj[2], pp[2];
  circles(a, 0.717, cpin, s, -1, mj);
  circles(b, hypot(pin[0], pin[1]), mj, 0.674, -1, pp);
  return atan2(pp[1] - b[1], pp[0] - b[0]) - atan2(pin[1], pin[0]);
}

static exc_hand exc_by_hand(const double x[3], bool four_bar) {
  /* per link: base pin about its joint (the link before's frame), rod pin, closed length,
   * turning sense, length, mass, centre of gravity */
  const double base[3][2] = {{0.819, -0.725}, {4.22 - 7.11, 1.33}, {0.49 - 3.654, 0.96}};
  const double rod[3][2] = {{2.85, 1.18}, {-0.92, 0.217}, {-0.6, 0.9}};
  const double s0[3] = {2.48, 2.26, 2.5}, sense[3] = {1, -1, -1}, len[3] = {7.11, 3.654, 1.4};
  const double mass[4] = {1307, 700.5, 500, 1500};
  const double cg[4][2] = {{3.44, 0.65}, {1.176, 0.296}, {0.5, -0.6}, {0.7, -0.3}};
  exc_hand h = {{0}, {0}, 0};
  double p[2] = {0, 0}, th = 0;
  for (int i = 0; i < 3; i++) {
    double ra = hypot(base[i][0], base[i][1]), rb = hypot(rod[i][0], rod[i][1]);
    double s = s0[i] + x[i];
    double psi = sense[i] * acos((ra * ra + rb * rb - s * s) / (2 * ra * rb));
    h.phi[i] = psi - atan2(rod[i][1], rod[i][0]) + atan2(base[i][1], base[i][0]);
    if (i == 2 && four_bar) {
      h.phi[i] = exc_four_bar(2.30 + x[i]);
    }
    th += h.phi[i];
    for (int b = i; b < (i == 2 ? 4 : i + 1); b++) { /* the link, and the payload in the bucket */
      h.u += 9.81 * mass[b] * (p[1] + sin(th) * cg[b][0] + cos(th) * cg[b][1]);
    }
    p[0] += len[i] * cos(th);
    p[1] += len[i] * sin(th);
  }
  h.tip[0] = p[0];
  h.tip[1] = p[1];
  return h;
}

static void exc_set(rig *r, const double x[3]) {
  rig_state(r, "boom_cyl", 0, x[0]);
  rig_state(r, "arm_cyl", 0, x[1]);
  rig_state(r, "bucket_cyl", 0, x[2]);
}

/* kinematics against the law of cosines along the chain; the static forces on the
 * cylinders against the virtual work of gravity and the soil (central differences of the
 * potential energy and of the tip's position) */
static void excavator_statics(bool fb) {
  const char *names[3] = {"boom", "arm", "bucket"};
  char yaml[4000];
  snprintf(yaml, sizeof yaml, "%s%s","nodes: {bc: {}, br: {}, ac: {}, ar: {}, kc: {}, kr: {}}\ncomponents:\n"
                   "  t1: {type: tank, port: bc, pressure: 10 MPa}\n"
                   "  t2: {type: tank, port: br, pressure: 1 MPa}\n"
                   "  t3: {type: tank, port: ac, pressure: 1 MPa}\n"
                   "  t4: {type: tank, port: ar, pressure: 5 MPa}\n"
                   "  t5: {type: tank, port: kc, pressure: 1 MPa}\n"
                   "  t6: {type: tank, port: kr, pressure: 3 MPa}\n" EXC_CYLS(""),
           fb ? EXC_FRONT(EXC_BOOM, EXC_ARM, EXC_BUCKET,
                          EXC_FOURBAR ", dig_force: [[0 s, 20 kN], [1 s, 20 kN]], dig_angle: 30 deg")
                    SCEN
              : EXC_FRONT(EXC_BOOM, EXC_ARM, EXC_BUCKET,
                          EXC_LEVER ", dig_force: [[0 s, 20 kN], [1 s, 20 kN]], dig_angle: 30 deg")
                    SCEN);
  rig r = rig_make(yaml);
  const double x[3] = {0.9, 0.7, 0.4};
  exc_set(&r, x);
  exc_hand h = exc_by_hand(x, fb);
  char col[80];
  for (int i = 0; i < 3; i++) {
    snprintf(col, sizeof col, "front.%s_angle_rad", names[i]);
    assert_near(rig_out(&r, col), h.phi[i], 1e-12);
    snprintf(col, sizeof col, "front.%s_cylinder_length_m", names[i]);
    assert_near(rig_out(&r, col), (i == 0 ? 2.48 : i == 1 ? 2.26 : fb ? 2.30 : 2.5) + x[i], 1e-12);
  }
  assert_near(rig_out(&r, "front.tip_x_m"), h.tip[0], 1e-12);
  assert_near(rig_out(&r, "front.tip_y_m"), h.tip[1], 1e-12);
  assert_near(rig_out(&r, "front.dig_force_N"), 20e3, 1e-9);
  /* F_i = dU/dx_i - F_soil . dT/dx_i */
  const double fx = 20e3 * cos(DDH_PI / 6), fy = 20e3 * sin(DDH_PI / 6), dh = 1e-6;
  for (int i = 0; i < 3; i++) {
    double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
    xp[i] += dh;
    xm[i] -= dh;
    exc_hand a = exc_by_hand(xp, fb), b = exc_by_hand(xm, fb);
    double want = (a.u - b.u) / (2 * dh) -
                  (fx * (a.tip[0] - b.tip[0]) + fy * (a.tip[1] - b.tip[1])) / (2 * dh);
    snprintf(col, sizeof col, "front.%s_load_force_N", names[i]);
    double got = rig_out(&r, col);
    print_message("%s: %.9g N, by virtual work %.9g N\n", col, got, want);
    assert_true(fabs(got - want) < 1e-6 * fabs(want) + 1e-3);
  }
  rig_free(&r);
}

static void test_excavator_statics(void **state) {
  (void)state;
  excavator_statics(false);
  excavator_statics(true);
}

/* closed chambers, frictionless seals, the soil's force stepping in: what the oil, the
 * pistons and the front store, and the work against the soil, close the ledger (Kane's
 * equations conserve energy only with the right velocity terms) */
static void test_excavator_energy(void **state) {
  (void)state;
  rig r = rig_make(
      "nodes: {bc: {volume: 2 L}, br: {volume: 2 L, initial_pressure: 1 MPa},"
      " ac: {volume: 1 L, initial_pressure: 1 MPa}, ar: {volume: 1 L},"
      " kc: {volume: 1 L}, kr: {volume: 1 L, initial_pressure: 1 MPa}}\ncomponents:\n" EXC_CYLS(
          ", friction_coulomb: 0, friction_static: 0, friction_viscous: 0")
          EXC_FRONT(EXC_BOOM, EXC_ARM, EXC_BUCKET,
                    EXC_FOURBAR ", dig_force: [[0.1 s, 0 N], [0.12 s, 30 kN]], dig_angle: 200 deg")
              "scenario: {duration: 0.6 s}\n");
  rig_run(&r, 1e-9);
  ddh_energy e;
  assert_int_equal(ddh_energy_get(r.m, r.d, &e), DDH_OK);
  double moved = fabs(e.boundary) + fabs(e.stored_change);
  double tip = rig_out(&r, "front.tip_x_m");
  exc_hand h0 = exc_by_hand((double[3]){1.19, 0.71, 0.45}, true);
  print_message("excavator: work against the soil %.6g J, stored %.6g J, residual %.3g J,"
                " tip moved %.4g mm\n",
                e.boundary, e.stored_change, e.residual, 1e3 * (tip - h0.tip[0]));
  assert_true(fabs(e.boundary) > 100.0 && fabs(tip - h0.tip[0]) > 1e-3);
  assert_true(fabs(e.residual) < 1e-7 * moved);
  rig_free(&r);
}

/* the front's inertia about a swing axis, its foot pin R forward of it, by hand: each
 * body's m (R + x)^2 and each link's inertia about its centre of gravity times cos^2 of its
 * angle (EXC_BOOM, EXC_ARM, EXC_BUCKET and the four-bar's bucket angle) */
static double exc_swing_inertia_by_hand(const double x[3], double R) {
  const double base[2][2] = {{0.819, -0.725}, {4.22 - 7.11, 1.33}};
  const double rod[2][2] = {{2.85, 1.18}, {-0.92, 0.217}};
  const double s0[2] = {2.48, 2.26}, sense[2] = {1, -1}, len[3] = {7.11, 3.654, 1.4};
  const double mass[4] = {1307, 700.5, 500, 1500}, inertia[3] = {8060, 2191, 100};
  const double cg[4][2] = {{3.44, 0.65}, {1.176, 0.296}, {0.5, -0.6}, {0.7, -0.3}};
  double p[2] = {0, 0}, th = 0, J = 0;
  for (int i = 0; i < 3; i++) {
    double phi;
    if (i < 2) {
      double ra = hypot(base[i][0], base[i][1]), rb = hypot(rod[i][0], rod[i][1]);
      double s = s0[i] + x[i];
      double psi = sense[i] * acos((ra * ra + rb * rb - s * s) / (2 * ra * rb));
      phi = psi - atan2(rod[i][1], rod[i][0]) + atan2(base[i][1], base[i][0]);
    } else {
      phi = exc_four_bar(2.30 + x[i]);
    }
    th += phi;
    for (int b = i; b < (i == 2 ? 4 : i + 1); b++) {
      double r = R + p[0] + cos(th) * cg[b][0] - sin(th) * cg[b][1];
      J += mass[b] * r * r;
    }
    J += inertia[i] * cos(th) * cos(th);
    p[0] += len[i] * cos(th);
    p[1] += len[i] * sin(th);
  }
  return J;
}

/* the front on a swing that turns freely (no torque, no friction) while the oil in its
 * closed chambers moves the front: the angular momentum about the swing axis,
 * (J_0 + J_f(pose)) w, stays what it was, and the ledger closes with the swing's kinetic
 * energy (the shaft's store and sw.inertia_change) and the work the centrifugal force does on
 * the front */
static void test_excavator_on_swing(void **state) {
  (void)state;
  rig r = rig_make(
      "nodes: {bc: {volume: 2 L}, br: {volume: 2 L, initial_pressure: 1 MPa},"
      " ac: {volume: 1 L, initial_pressure: 1 MPa}, ar: {volume: 1 L},"
      " kc: {volume: 1 L}, kr: {volume: 1 L, initial_pressure: 1 MPa},"
      " ss: {domain: rotational, initial_speed: 0.6 rad/s}}\ncomponents:\n" EXC_CYLS(
          ", friction_coulomb: 0, friction_static: 0, friction_viscous: 0")
          EXC_FRONT(EXC_BOOM, EXC_ARM, EXC_BUCKET, EXC_FOURBAR)
      "  sw: {type: swing, shaft: ss, inertia: 20000 kg.m2, front: front,"
      " front_radius: -0.164 m}\n"
      "scenario: {duration: 0.6 s}\n");
  const double x0[3] = {1.19, 0.71, 0.45}, R = -0.164, J0 = 20000;
  const double L0 = (J0 + exc_swing_inertia_by_hand(x0, R)) * 0.6;
  rig_run(&r, 1e-10);
  const double x1[3] = {rig_out(&r, "boom_cyl.position_m"), rig_out(&r, "arm_cyl.position_m"),
                        rig_out(&r, "bucket_cyl.position_m")};
  const double w1 = rig_out(&r, "sw.speed_rad_s");
  const double L1 = (J0 + exc_swing_inertia_by_hand(x1, R)) * w1;
  ddh_energy e;
  assert_int_equal(ddh_energy_get(r.m, r.d, &e), DDH_OK);
  double kin = 0.0, share = 0.0;
  for (int q = 0; q < ddh_energy_item_count(r.m); q++) {
    const char *nm = ddh_energy_item_name(r.m, q);
    kin = !strcmp(nm, "ss.kinetic") ? ddh_energy_item_value(r.m, r.d, q) : kin;
    share = !strcmp(nm, "sw.inertia_change") ? ddh_energy_item_value(r.m, r.d, q) : share;
  }
  const double j1 = J0 + exc_swing_inertia_by_hand(x1, R), jst = J0 + exc_swing_inertia_by_hand(x0, R);
  print_message("front on a swing: J %.2f -> %.2f kg m2, w 0.6 -> %.9f rad/s, angular "
                "momentum %.12g -> %.12g N m s (%.2g); swing kinetic energy %.6g J (shaft %.6g, "
                "inertia_change %.6g), residual %.3g J\n",
                jst, j1, w1, L0, L1, L1 / L0 - 1, 0.5 * j1 * w1 * w1 - 0.5 * jst * 0.36, kin, share,
                e.residual);
  /* the front moved: the inertia (and the speed) changed by 9e-4, against which the
   * momentum holds to 1e-10 (it does to 1e-14) */
  assert_true(fabs(j1 - jst) > 5e-4 * jst);
  assert_near(L1, L0, 1e-10 * L0);
  assert_near(rig_out(&r, "sw.total_inertia_kgm2"), j1, 1e-10 * j1); /* the channel, by hand */
  assert_near(kin + share, 0.5 * j1 * w1 * w1 - 0.5 * jst * 0.36, 1e-6 * fabs(share) + 1e-9);
  double moved = fabs(e.stored_change) + fabs(kin) + fabs(share);
  assert_true(fabs(e.residual) < 1e-7 * moved);
  rig_free(&r);
}

/* with the arm's mass at its joint and a massless bucket, the front is a boom with a tip
 * mass: its boom cylinder moves as the boom component's does */
static void test_excavator_is_a_boom(void **state) {
  (void)state;
  const char *nodes = "nodes: {bc: {volume: 2 L, initial_pressure: 0.5 MPa}, br: {volume: 2 L,"
                      " initial_pressure: 1 MPa}, ac: {volume: 1 L}, ar: {volume: 1 L,"
                      " initial_pressure: 1 MPa}, kc: {volume: 1 L}, kr: {volume: 1 L,"
                      " initial_pressure: 1 MPa}}\ncomponents:\n";
  char yaml[4000];
  snprintf(yaml, sizeof yaml, "%s" EXC_CYLS("")
           EXC_FRONT("boom_mass: 1307 kg, boom_cg_x: 3.44 m, boom_inertia: 8060 kg.m2",
                     "arm_mass: 700 kg, arm_cg_x: 0 m, arm_inertia: 0",
                     "bucket_mass: 0 kg", EXC_LEVER) "scenario: {duration: 0.4 s}\n", nodes);
  rig a = rig_make(yaml);
  rig b = rig_make(
      "nodes: {bc: {volume: 2 L, initial_pressure: 0.5 MPa}, br: {volume: 2 L,"
      " initial_pressure: 1 MPa}}\ncomponents:\n"
      "  boom_cyl: {type: cylinder, piston_diameter: 190.9 mm, rod_diameter: 70.7 mm, stroke:"
      " 1.25 m, initial_position: 1.19 m, cap: bc, rod: br, load: w, piston_mass: 20 kg}\n"
      "  w: {type: boom, boom_mass: 1307 kg, boom_length: 7.11 m, boom_cg: 3.44 m, boom_inertia:"
      " 8060 kg.m2, base_x: 0.819 m, base_y: -0.725 m, attach_radius: 2.85 m, attach_offset:"
      " 1.18 m, retracted_length: 2.48 m, tip_load: tip}\n"
      "  tip: {type: mass, mass: 700 kg}\nscenario: {duration: 0.4 s}\n");
  rig_run(&a, 1e-10);
  rig_run(&b, 1e-10);
  double xa = rig_out(&a, "boom_cyl.position_m"), xb = rig_out(&b, "boom_cyl.position_m");
  print_message("boom cylinder after 0.4 s: front %.12f m, boom %.12f m\n", xa, xb);
  assert_true(fabs(xa - 1.19) > 1e-4);
  assert_near(xa, xb, 1e-9);
  assert_near(rig_out(&a, "front.boom_angle_rad"), rig_out(&b, "w.angle_rad"), 1e-8);
  rig_free(&a);
  rig_free(&b);
}

/* ---------- the load-sensing circuit ---------- */

/* the oil's density at p in rig r's fluid */
static double rho_at(const rig *r, double p) {
  double rho, drho;
  ddh_fluid_props(&r->m->fluid, p, &rho, &drho);
  return rho;
}

/* the orifice law by hand: Cd A sqrt(2/rho) dp / (dp^2 + pt^2)^(1/4) */
static double orifice(double cda, double dp, double rho, double pt) {
  return cda * sqrt(2.0 / rho) * dp / pow(dp * dp + pt * pt, 0.25);
}

/* a valve section between pinned pressures: the compensator holds the metering edge at its
 * setting while the supply stands that much above the load, and meters the whole drop
 * when it does not; the meter-out edge; the spool's opening beyond the overlap */
static void test_ls_valve(void **state) {
  (void)state;
  const char *fmt =
      "nodes: {np: {}, nt: {}, na: {}, nb: {}, nl: {}}\ncomponents:\n"
      "  t1: {type: tank, port: np, pressure: %s}\n"
      "  t2: {type: tank, port: nt, pressure: 0.1 MPa}\n"
      "  t3: {type: tank, port: na, pressure: 5 MPa}\n"
      "  t4: {type: tank, port: nb, pressure: 1 MPa}\n"
      "  t5: {type: tank, port: nl, pressure: 5 MPa}\n"
      "  v: {type: ls_valve, p: np, t: nt, a: na, b: nb, ls: nl, area: 100 mm2, compensator:"
      " 0.5 MPa, overlap: 10 %%, meter_out_b: 0.5, anticavitation: 0}\n" SCEN;
  const double cda = 0.7 * 100e-6, pt = 1e4;
  for (int k = 0; k < 2; k++) {
    char yaml[1200];
    snprintf(yaml, sizeof yaml, fmt, k == 0 ? "10 MPa" : "5.3 MPa");
    rig r = rig_make(yaml);
    rig_state(&r, "v", 0, 0.6);
    double r0 = (0.6 - 0.1) / 0.9, open = 0.5 * (r0 + sqrt(r0 * r0 + 1e-6));
    double dpm = k == 0 ? 0.5e6 : 0.3e6; /* the compensator's setting, or the whole drop */
    double rho_pa = 0.5 * (rho_at(&r, k == 0 ? 10e6 : 5.3e6) + rho_at(&r, 5e6));
    assert_near(rig_out(&r, "v.metering_dp_Pa"), dpm, 2e3);
    /* less what the closed A -> T edge lets by (its opening's smoothing) */
    double rc = (-0.6 - 0.1) / 0.9, shut = 0.5 * (rc + sqrt(rc * rc + 1e-6));
    double qin = orifice(cda * open, rig_out(&r, "v.metering_dp_Pa"), rho_pa, pt) -
                 orifice(cda * shut, 4.9e6, 0.5 * (rho_at(&r, 5e6) + rho_at(&r, 0.1e6)), pt);
    assert_near(rig_out(&r, "v.flow_a_m3_s"), qin, 1e-9 + 1e-6 * qin);
    double rho_bt = 0.5 * (rho_at(&r, 1e6) + rho_at(&r, 0.1e6));
    double qout = orifice(cda * 0.5 * open, 0.9e6, rho_bt, pt);
    assert_near(rig_out(&r, "v.flow_b_m3_s"), -qout, 1e-6 * qout);
    print_message("ls_valve, supply %s: meter-in %.6g L/s at %.4g MPa (by hand %.6g)\n",
                  k == 0 ? "10 MPa" : "5.3 MPa", 1e3 * rig_out(&r, "v.flow_a_m3_s"),
                  1e-6 * rig_out(&r, "v.metering_dp_Pa"), 1e3 * qin);
    rig_free(&r);
  }
}

/* a load-sensing pump on a motor at constant speed, feeding an orifice to the tank: it
 * settles with its delivery the margin above the LS line, and at the cut-off when the LS
 * line asks for more */
static void test_ls_pump(void **state) {
  (void)state;
  const char *fmt =
      "nodes: {np: {volume: 1 L, initial_pressure: 1 MPa}, nt: {}, nl: {}}\ncomponents:\n"
      "  m: {type: pmsm, torque_constant: 2 Nm/A, resistance: 0.1 ohm, inductance: 1 mH,"
      " inertia: 0.05 kg.m2, max_torque: 1000 Nm, max_speed: 3000 rpm}\n"
      "  t1: {type: tank, port: nt, pressure: 0.1 MPa}\n"
      "  t2: {type: tank, port: nl, pressure: %s}\n"
      "  p: {type: ls_pump, shaft: m, inlet: nt, outlet: np, ls: nl, max_displacement:"
      " 50 cm3/rev, margin: 2 MPa, cutoff: 20 MPa, rated_speed: 1500 rpm, rated_pressure:"
      " 25 MPa}\n"
      "  load: {type: orifice, a: np, b: nt, diameter: 3 mm}\n"
      "scenario: {duration: 6 s, motor_speed: [[0 s, 1500 rpm], [6 s, 1500 rpm]]}\n";
  const char *ls[2] = {"5 MPa", "40 MPa"};
  for (int k = 0; k < 2; k++) {
    char yaml[1400];
    snprintf(yaml, sizeof yaml, fmt, ls[k]);
    rig r = rig_make(yaml);
    rig_run(&r, 1e-8);
    double pout = rig_out(&r, "np.p_Pa"), e = rig_out(&r, "p.displacement_1");
    print_message("ls_pump, LS line at %s: delivery %.6g MPa, displacement %.4f\n", ls[k],
                  1e-6 * pout, e);
    if (k == 0) { /* the margin above the LS line */
      assert_near(pout, 5e6 + 2e6, 2e4);
      assert_near(rig_out(&r, "p.margin_Pa"), 2e6, 2e4);
    } else { /* the cut-off (gauge) within its band */
      assert_true(pout - 101325 > 20e6 && pout - 101325 < 20.5e6);
    }
    assert_true(e > 0.01 && e < 1.0);
    /* what it delivers is what the orifice takes (the motor's speed loop still settling
     * under the pump's torque: 1e-3) */
    double q = orifice(0.7 * 0.25 * DDH_PI * 9e-6, pout - 0.1e6,
                       0.5 * (rho_at(&r, pout) + rho_at(&r, 0.1e6)), 1e3);
    assert_near(rig_out(&r, "p.flow_m3_s"), q, 1e-3 * q);
    rig_free(&r);
  }
}

static void test_accumulator(void **state) {
  (void)state;
  const char *fmt = "nodes: {n: {}}\ncomponents:\n  t: {type: tank, port: n, pressure: %s}\n"
                    "  a: {type: accumulator, port: n, volume: 1 L, precharge: 0.15 MPa,"
                    " polytropic_index: 1.4}\n" SCEN;
  char yaml[600];
  snprintf(yaml, sizeof yaml, fmt, "0.5 MPa");
  rig r = rig_make(yaml);
  double vg = 1e-3 * pow(0.15 / 0.5, 1 / 1.4);
  assert_near(rig_out(&r, "a.gas_volume_m3"), vg, 1e-12);
  assert_near(rig_out(&r, "a.oil_volume_m3"), 1e-3 - vg, 1e-12);
  assert_near(rig_out(&r, "a.gas_pressure_Pa"), 0.5e6, 1e-3);
  rig_free(&r);
  /* below the precharge it is empty, without a jump */
  snprintf(yaml, sizeof yaml, fmt, "0.1 MPa");
  r = rig_make(yaml);
  assert_near(rig_out(&r, "a.oil_volume_m3"), 0, 1e-15);
  rig_free(&r);
}

static void test_fluid(void **state) {
  (void)state;
  ddh_fluid f = {.density = 870, .bulk_modulus = 1.5e9, .air_fraction = 0, .air_index = 1,
                 .viscosity = 46e-6, .ref_pressure = 1e5, .vapour_pressure = 2e3};
  f.air_ratio = 0;
  double rho, drho;
  ddh_fluid_props(&f, 10.1e6, &rho, &drho);
  assert_near(rho, 870 * exp(10e6 / 1.5e9), 1e-9);
  assert_near(rho / drho, 1.5e9, 1e-3); /* air-free: K_eff = K_l */
  /* with air the effective bulk modulus falls at low pressure; d(rho)/dp by differences */
  f.air_fraction = 0.005;
  f.air_ratio = 0.005 / 0.995;
  double p[] = {0.2e6, 1e6, 10e6};
  double keff[3];
  for (int i = 0; i < 3; i++) {
    double r1, r2, d1;
    ddh_fluid_props(&f, p[i], &rho, &drho);
    ddh_fluid_props(&f, p[i] * (1 + 1e-7), &r1, &d1);
    ddh_fluid_props(&f, p[i] * (1 - 1e-7), &r2, &d1);
    assert_near(drho, (r1 - r2) / (2e-7 * p[i]), 1e-6 * drho);
    keff[i] = rho / drho;
  }
  assert_true(keff[0] < keff[1] && keff[1] < keff[2]);
  /* by hand at 1 MPa: 1/K = (e^-x/K_l + a (p_r/p)^(1/n)/p) / (e^-x + a (p_r/p)^(1/n)) */
  double a = 0.005 / 0.995, x = (1e6 - 1e5) / 1.5e9, air = a * 0.1;
  double kinv = (exp(-x) / 1.5e9 + air / 1e6) / (exp(-x) + air);
  assert_near(keff[1], 1 / kinv, 1e-6 / kinv);
}

static void test_orifice_valves_hose(void **state) {
  (void)state;
  rig r = rig_make("nodes: {na: {}, nb: {}}\ncomponents:\n"
                   "  ta: {type: tank, port: na, pressure: 1.1 MPa}\n"
                   "  tb: {type: tank, port: nb, pressure: 0.1 MPa}\n"
                   "  o: {type: orifice, a: na, b: nb, diameter: 1 mm, discharge_coefficient: 0.7}\n"
                   "  cv: {type: check_valve, a: na, b: nb, area: 1 mm2, cracking_pressure: 0.5 MPa,"
                   " opening_range: 0.1 MPa}\n"
                   "  cr: {type: check_valve, a: nb, b: na, area: 1 mm2}\n"
                   "  rv: {type: relief_valve, a: na, b: nb, area: 1 mm2, set_pressure: 2 MPa}\n"
                   "  h: {type: hose, a: na, b: nb, length: 2 m, diameter: 1 mm, friction_factor: 0}\n" SCEN);
  ddh_fluid f = r.m->fluid;
  double ra, rb, dr;
  ddh_fluid_props(&f, 1.1e6, &ra, &dr);
  ddh_fluid_props(&f, 0.1e6, &rb, &dr);
  double rho = 0.5 * (ra + rb), dp = 1e6;
  double area = DDH_PI * 1e-6 / 4;
  double q = 0.7 * area * sqrt(2 * dp / rho);
  assert_near(rig_out(&r, "o.flow_m3_s"), q, 1e-6 * q);
  /* check valve fully open (dp above cracking + range), reverse one closed */
  double qv = 0.7 * 1e-6 * sqrt(2 * dp / rho);
  assert_near(rig_out(&r, "cv.flow_m3_s"), qv, 1e-5 * qv);
  assert_near(rig_out(&r, "cv.opening_1"), 1.0, 0);
  assert_true(fabs(rig_out(&r, "cr.flow_m3_s")) < 1e-5 * qv);
  assert_near(rig_out(&r, "rv.opening_1"), 0.0, 0);
  /* laminar hose: Hagen-Poiseuille */
  double rl = 128 * 46e-6 * 870 * 2 / (DDH_PI * 1e-12);
  assert_near(rig_out(&r, "h.flow_m3_s"), dp / rl, 1e-9 * dp / rl);
  rig_free(&r);
}

static void test_table(void **state) {
  (void)state;
  double t[] = {0, 1, 3}, v[] = {0, 10, -10};
  ddh_table tb = {3, t, v, 0.0};
  assert_near(ddh_table_eval(&tb, -1), 0, 0);
  assert_near(ddh_table_eval(&tb, 0.5), 5, 1e-12);
  assert_near(ddh_table_eval(&tb, 2), 0, 1e-12);
  assert_near(ddh_table_eval(&tb, 9), -10, 0);
  /* a repeated scenario's table: every 4 s from the start */
  tb.period = 4.0;
  assert_near(ddh_table_eval(&tb, 4.5), 5, 1e-12);
  assert_near(ddh_table_eval(&tb, 8.0 + 2.0), 0, 1e-12);
  assert_near(ddh_table_eval(&tb, 3.5), -10, 0);
}

/* DC domain: a source behind its resistance and a motor's converter on one bus node, at a
 * chosen bus voltage: i = (V0 - V)/R, the converter's current P_dc / V, the node's net
 * current the difference; the motor's DC power is a transfer (info), the source's a supply;
 * every loss has a group in the energy audit */
static void test_dc_bus(void **state) {
  (void)state;
  rig r = rig_make("nodes:\n"
                   "  bus: {domain: dc, capacitance: 1 mF, initial_voltage: 550 V}\n"
                   "components:\n"
                   "  m: {type: pmsm, torque_constant: 1 Nm/A, resistance: 1 ohm, inductance: "
                   "1 mH, inertia: 0.01 kg.m2, max_torque: 100 Nm, max_speed: 10000 rpm, bus: "
                   "bus}\n"
                   "  src: {type: dc_source, port: bus, voltage: 560 V, resistance: 0.5 ohm}\n"
                   "scenario: {duration: 1 s}\n");
  const ddh_model *m = r.m;
  /* put the motor where its DC power is known: current 2 A, speed 100 rad/s */
  rig_speed(&r, "m", 100.0);
  rig_state(&r, "m", 2, 2.0);
  double i_src = rig_out(&r, "src.current_A");
  assert_near(i_src, (560.0 - 550.0) / 0.5, 1e-12);
  assert_near(rig_out(&r, "src.power_W"), 560.0 * 20.0, 1e-9);
  double pdc = rig_out(&r, "m.dc_power_W");
  assert_near(rig_out(&r, "bus.current_A"), 20.0 - pdc / 550.0, 1e-9);
  assert_near(rig_out(&r, "bus.voltage_V"), 550.0, 0);
  /* ledger kinds: on a bus the motor's DC power is no supply */
  for (int i = 0; i < ddh_energy_item_count(m); i++) {
    const char *n = ddh_energy_item_name(m, i), *k = ddh_energy_item_kind(m, i);
    if (!strcmp(n, "m.electrical_in") || !strcmp(n, "m.regenerated")) {
      assert_string_equal(k, "info");
    } else if (!strcmp(n, "src.supplied")) {
      assert_string_equal(k, "supply");
    } else if (!strcmp(n, "src.absorbed")) {
      assert_string_equal(k, "return");
    } else if (!strcmp(n, "bus.capacitor")) {
      assert_string_equal(k, "store");
    }
  }
  print_message("source 20 A into a 550-V bus; motor P_dc %.2f W draws %.4f A\n", pdc, pdc / 550.0);
  rig_free(&r);
  /* every loss item of every type names its group; no other item has one, and the roles
   * sit on the items the audit reads them from */
  for (int t = 0; t < ddh_nctypes; t++) {
    const ddh_ctype *ct = ddh_ctypes[t];
    for (int k = 0; k < ct->nq; k++) {
      int g = ddh_equant_group(&ct->q[k]), role = ct->q[k].role;
      if (ct->q[k].kind == EQ_LOSS) {
        assert_true(g >= 0 && g < DDH_LOSS_GROUPS);
      } else {
        assert_int_equal(g, -1);
        assert_true(role == 0 || (role >= DDH_QR_DC_IN && role <= DDH_QR_FUEL));
      }
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_dc_bus),
      cmocka_unit_test(test_pump_laminar),
      cmocka_unit_test(test_pump_drag_leakage),
      cmocka_unit_test(test_pump_datasheet),
      cmocka_unit_test(test_gearbox),
      cmocka_unit_test(test_shaft_nodes),
      cmocka_unit_test(test_swing_gear),
      cmocka_unit_test(test_fmu_variable_names),
      cmocka_unit_test(test_two_motors_one_shaft),
      cmocka_unit_test(test_thermal_network), cmocka_unit_test(test_viscosity_temperature),
      cmocka_unit_test(test_viscosity_presets), cmocka_unit_test(test_thermal_lumped),
      cmocka_unit_test(test_thermal_expansion), cmocka_unit_test(test_isothermal_twin),
      cmocka_unit_test(test_winding_temperature), cmocka_unit_test(test_oil_carries_heat),
      cmocka_unit_test(test_cold_seals_wet_motor), cmocka_unit_test(test_sampled_current_loop),
      cmocka_unit_test(test_cooler_thermostat),
      cmocka_unit_test(test_battery_discharge),
      cmocka_unit_test(test_supercapacitor),
      cmocka_unit_test(test_dc_dc),
      cmocka_unit_test(test_brake_chopper),
      cmocka_unit_test(test_genset_load_step),
      cmocka_unit_test(test_ems),
      cmocka_unit_test(test_cylinder),
      cmocka_unit_test(test_boom_kinematics),
      cmocka_unit_test(test_excavator_statics),
      cmocka_unit_test(test_excavator_energy),
      cmocka_unit_test(test_excavator_on_swing),
      cmocka_unit_test(test_excavator_is_a_boom),
      cmocka_unit_test(test_ls_valve),
      cmocka_unit_test(test_ls_pump),
      cmocka_unit_test(test_accumulator),
      cmocka_unit_test(test_fluid),
      cmocka_unit_test(test_orifice_valves_hose),
      cmocka_unit_test(test_table),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

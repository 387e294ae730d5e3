/* test_physics.c - conservation laws, statics with ideal machines, convergence. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include "sim/eval.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static double energy_rel_residual(const char *model, const char *const *sets, double rtol) {
  tu_run r;
  ddh_run_opts o = {.rtol = rtol};
  tu_simulate(&r, model, sets, &o, NULL);
  ddh_energy e;
  assert_int_equal(ddh_energy_get(r.m, r.d, &e), DDH_OK);
  print_message("%s: electrical in %.2f J, regenerated %.2f J, losses %.2f J, stored %.3f J, "
                "residual %.3g J\n",
                model, e.electrical_in, e.regenerated, e.losses, e.stored_change, e.residual);
  assert_true(e.electrical_in > 100);
  double rel = fabs(e.residual) / e.electrical_in;
  tu_free(&r);
  return rel;
}

/* The energy ledger closes: DC bus in = out + losses + stored change (+ tank). */
static void test_energy_balance(void **state) {
  (void)state;
  assert_true(energy_rel_residual("prototype2", NULL, 0) < 1e-3);
  assert_true(energy_rel_residual("prototype2-acc-a-only", NULL, 0) < 1e-3);
  assert_true(energy_rel_residual("prototype1", NULL, 0) < 1e-3);
  assert_true(energy_rel_residual("prototype2-case-4", NULL, 0) < 1e-3);
}

/* Oil mass in the closed circuit (all leakage routed to its own nodes) is conserved: the
 * equations conserve it exactly, the integration to its tolerance. */
static double mass_drift(const char *const *sets, double rtol) {
  tu_run r;
  ddh_run_opts o = {.rtol = rtol};
  tu_simulate(&r, "prototype2", sets, &o, NULL);
  double m1 = ddh_oil_mass(r.m, r.d);
  ddh_reset(r.m, r.d, &o, NULL);
  double m0 = ddh_oil_mass(r.m, r.d);
  double rel = fabs(m1 - m0) / m0;
  print_message("%s rtol %g: oil mass %.9f kg -> %.9f kg, relative change %.3g\n",
                sets ? "drag leakage," : "default,", rtol, m0, m1, rel);
  assert_true(m0 > 1.0 && m0 < 3.0);
  tu_free(&r);
  return rel;
}

static void test_oil_mass(void **state) {
  (void)state;
  const char *drag[] = {"p1.drag_leakage=0.05", "p2.drag_leakage=0.05", NULL};
  assert_true(mass_drift(NULL, 1e-6) < 1e-5);
  assert_true(mass_drift(NULL, 1e-7) < 1e-6);
  assert_true(mass_drift(NULL, 1e-8) < 1e-8);
  assert_true(mass_drift(drag, 1e-7) < 1e-6);
  assert_true(mass_drift(drag, 1e-8) < 1e-8);
}

/* Friction and leakage off: steady lifting obeys statics and the ideal-machine torque. */
static void test_statics_ideal(void **state) {
  (void)state;
  const char *sets[] = {"cylinder.friction_coulomb=0", "cylinder.friction_static=0",
                        "cylinder.friction_viscous=0", "p1.volumetric_efficiency=1",
                        "p2.volumetric_efficiency=1", "p1.hydromechanical_efficiency=1",
                        "p2.hydromechanical_efficiency=1", NULL};
  const char *cols[] = {"line_a.p_Pa", "line_b.p_Pa", "line_c.p_Pa", "motor.shaft_torque_Nm",
                        "cylinder.velocity_m_s", NULL};
  tu_run r;
  tu_simulate(&r, "prototype2", sets, NULL, cols);
  const double a1 = DDH_PI * 0.06 * 0.06 / 4, a3 = a1 - DDH_PI * 0.03 * 0.03 / 4;
  const double pamb = 101325, mg = 150 * 9.81;
  const double d1 = 11e-6, d2 = 8e-6, w = 1000 * 2 * DDH_PI / 60;
  for (double t = 2.5; t <= 5.0; t += 0.5) {
    double pa = tu_at(&r, 0, t), pb = tu_at(&r, 1, t), pc = tu_at(&r, 2, t);
    double force = (pc - pamb) * a1 - (pb - pamb) * a3;
    assert_near(force, mg, 1e-3 * mg);
    double torque = (d1 * (pc - pa) - d2 * (pb - pa)) / (2 * DDH_PI);
    assert_near(tu_at(&r, 3, t), torque, 1e-3 * fabs(torque));
    /* ideal pump, stiff fluid: the piston moves at D1 n / A1 */
    double v = d1 / (2 * DDH_PI) * w / a1;
    assert_near(tu_at(&r, 4, t), v, 2e-3 * v);
  }
  tu_free(&r);
}

/* Default tolerance against a tight reference run. */
static void test_convergence(void **state) {
  (void)state;
  double res[2][4];
  double rtol[2] = {0, 1e-10};
  for (int k = 0; k < 2; k++) {
    tu_run r;
    ddh_run_opts o = {.rtol = rtol[k]};
    tu_simulate(&r, "prototype2", NULL, &o, NULL);
    double pmax;
    int i = 0;
    for (int n = 0; n < ddh_model_node_count(r.m); n++) {
      ddh_node_stats(r.m, r.d, n, NULL, &pmax, NULL, NULL);
      res[k][i++] = pmax;
    }
    double y[64];
    assert_true(ddh_output_count(r.m) <= 64);
    ddh_outputs(r.m, r.d, y);
    res[k][3] = y[ddh_output_index(r.m, "cylinder.position_m")];
    tu_free(&r);
  }
  for (int i = 0; i < 4; i++) {
    print_message("quantity %d: default %.9g, rtol 1e-10 %.9g\n", i, res[0][i], res[1][i]);
    assert_near(res[0][i], res[1][i], 1e-3 * fabs(res[1][i]));
  }
}

/* Lowering the load drives the motor as a generator: energy goes back to the DC bus. */
static void test_regeneration(void **state) {
  (void)state;
  const char *cols[] = {"motor.dc_power_W", NULL};
  tu_run r;
  tu_simulate(&r, "prototype2", NULL, NULL, cols);
  ddh_energy e;
  ddh_energy_get(r.m, r.d, &e);
  assert_true(e.regenerated > 50);
  assert_true(tu_mean(&r, 0, 8, 11) < 0);  /* lowering: generating */
  assert_true(tu_mean(&r, 0, 2, 5) > 0);   /* lifting: motoring */
  tu_free(&r);
}

/* Two data on one model give identical results: the model is not mutated by a run. */
static void test_model_shared(void **state) {
  (void)state;
  ddh_model *m = tu_load("prototype2", NULL);
  ddh_data *a = NULL, *b = NULL;
  ddh_error err = {0};
  assert_int_equal(ddh_data_create(m, &a, &err), DDH_OK);
  assert_int_equal(ddh_data_create(m, &b, &err), DDH_OK);
  ddh_run_opts o = {.t_end = 3};
  assert_int_equal(ddh_simulate(m, a, &o, NULL, NULL, &err), DDH_OK);
  assert_int_equal(ddh_simulate(m, b, &o, NULL, NULL, &err), DDH_OK);
  double ya[64], yb[64];
  ddh_outputs(m, a, ya);
  ddh_outputs(m, b, yb);
  assert_memory_equal(ya, yb, sizeof(double) * (size_t)ddh_output_count(m));
  ddh_data_free(a);
  ddh_data_free(b);
  ddh_model_free(m);
}

/* Two motors on one DC bus fed by an ideal source through a resistance
 * (models/two-zones-bus.yaml: one zone lowers while the other lifts). The bus's own power
 * balance closes in the ledger: what the source delivers, less its resistance loss and the
 * capacitor's charge, is what the two converters draw; and one motor's regenerated power
 * feeds the other instead of returning to the source. */
static void test_dc_bus_two_motors(void **state) {
  (void)state;
  const char *cols[] = {"bus.voltage_V", "z1_motor.dc_power_W", "z2_motor.dc_power_W",
                        "supply.power_W", NULL};
  tu_run r;
  ddh_run_opts o = {.rtol = 1e-8};
  tu_simulate(&r, "two-zones-bus", NULL, &o, cols);
  const ddh_model *m = r.m;
  double supplied = tu_item(m, r.d, "supply.supplied"), absorbed = tu_item(m, r.d, "supply.absorbed");
  double lossR = tu_item(m, r.d, "supply.resistance"), cap = tu_item(m, r.d, "bus.capacitor");
  double in1 = tu_item(m, r.d, "z1_motor.electrical_in"), re1 = tu_item(m, r.d, "z1_motor.regenerated");
  double in2 = tu_item(m, r.d, "z2_motor.electrical_in"), re2 = tu_item(m, r.d, "z2_motor.regenerated");
  double moved = supplied + absorbed + in1 + re1 + in2 + re2;
  double bus_residual = (supplied - absorbed - lossR - cap) - (in1 - re1 + in2 - re2);
  print_message("bus: source %.3f J out, %.3f J back, R loss %.4f J, capacitor %+.5f J; motors "
                "draw %.3f J and regenerate %.3f J; residual %.3g J (%.2g of %.1f J moved)\n",
                supplied, absorbed, lossR, cap, in1 + in2, re1 + re2, bus_residual,
                bus_residual / moved, moved);
  assert_true(fabs(bus_residual) <= 1e-6 * moved);
  /* and the capacitor's item is its charge: C (V^2 - V0^2) / 2 */
  double v0 = r.y[0][0], v1 = r.y[0][r.n - 1];
  assert_near(cap, 0.5 * 2e-3 * (v1 * v1 - v0 * v0), 1e-6 * moved);
  /* the whole model's ledger closes too */
  ddh_energy e;
  assert_int_equal(ddh_energy_get(m, r.d, &e), DDH_OK);
  assert_true(fabs(e.residual) <= 1e-5 * e.electrical_in);
  assert_near(e.electrical_in, supplied, 1e-9 * supplied);
  /* regeneration feeds the other zone: while zone 2 regenerates in its first lowering
   * (1.5 - 5 s), zone 1 motors and the source delivers only the difference */
  double fed = 0, drawn = 0, from_source = 0;
  for (int i = 1; i < r.n; i++) {
    if (r.t[i] < 1.5 || r.t[i] > 5.0) {
      continue;
    }
    double dt = r.t[i] - r.t[i - 1];
    fed += -r.y[2][i] * dt;
    drawn += r.y[1][i] * dt;
    from_source += r.y[3][i] * dt;
  }
  print_message("1.5-5 s: zone 2 regenerates %.1f J, zone 1 draws %.1f J, the source gives "
                "%.1f J; the bus stays within %.2f..%.2f V\n",
                fed, drawn, from_source, tu_min(&r, 0, 0, 14), tu_max(&r, 0, 0, 14));
  assert_true(fed > 50.0);
  assert_true(from_source < drawn - 0.9 * fed);
  /* over the cycle the source takes back little of what the motors regenerate */
  assert_true(absorbed < 0.25 * (re1 + re2));
  tu_free(&r);
}

/* The zonal machine (models/zonal-two-axes.yaml): two units with their drives on one
 * battery bus. The bus's power balance closes (what the battery's terminal gives is what
 * the converters draw and the DC link stores), the battery's charge is its SOC change, and
 * the lowering unit's regenerated power feeds the lifting one: the battery delivers less
 * charge than the two converters move, and takes back little of what they regenerate. */
static void test_zonal_two_axes(void **state) {
  (void)state;
  const char *cols[] = {"bus.voltage_V", "pack.current_A", "boom_motor.dc_power_W",
                        "arm_motor.dc_power_W", "pack.soc_1", NULL};
  tu_run r;
  ddh_run_opts o = {.every = 1e-3};
  tu_simulate(&r, "zonal-two-axes", NULL, &o, cols);
  const ddh_model *m = r.m;
  double sup = tu_item(m, r.d, "pack.supplied"), abs_ = tu_item(m, r.d, "pack.absorbed");
  double loss = tu_item(m, r.d, "pack.resistance"), cap = tu_item(m, r.d, "bus.capacitor");
  double rc = ddh_comp_stored_change(m, r.d, ddh_model_component_index(m, "pack"));
  double in1 = tu_item(m, r.d, "boom_motor.electrical_in"), re1 = tu_item(m, r.d, "boom_motor.regenerated");
  double in2 = tu_item(m, r.d, "arm_motor.electrical_in"), re2 = tu_item(m, r.d, "arm_motor.regenerated");
  double terminal = sup - abs_ - loss - rc, moved = sup + abs_ + in1 + re1 + in2 + re2;
  double bus_residual = terminal - cap - (in1 - re1 + in2 - re2);
  /* charge: the integral of i against Q times the fall of SOC */
  double charge = tu_item(m, r.d, "pack.charge_out");
  double dsoc = r.y[4][0] - r.y[4][r.n - 1];
  /* the currents the converters move, against the battery's */
  double q_batt = 0, q_units = 0;
  for (int i = 1; i < r.n; i++) {
    double dt = r.t[i] - r.t[i - 1], v = r.y[0][i];
    q_batt += fabs(r.y[1][i]) * dt;
    q_units += (fabs(r.y[2][i]) + fabs(r.y[3][i])) / v * dt;
  }
  double reused = 1.0 - abs_ / (re1 + re2);
  ddh_energy e;
  assert_int_equal(ddh_energy_get(m, r.d, &e), DDH_OK);
  print_message("zonal-two-axes: battery %.1f J out, %.1f J back, loss %.2f J; the units draw "
                "%.1f J and regenerate %.1f J, of which %.1f %% the other unit reused; bus "
                "balance %.3g J (%.2g of %.1f J moved); charge %.7f C against Q dSOC %.7f C; "
                "battery %.2f C against the converters' %.2f C; machine residual %.3g %%\n",
                sup, abs_, loss, in1 + in2, re1 + re2, 100 * reused, bus_residual,
                bus_residual / moved, moved, charge, 36000.0 * dsoc, q_batt, q_units,
                100 * e.residual / e.electrical_in);
  assert_true(fabs(bus_residual) <= 1e-6 * moved);
  /* the fixed-step method books the ledger at each stage's last evaluation and moves the
   * non-stiff states (the SOC) by that evaluation's derivative: the charge is the SOC's */
  assert_near(charge, 36000.0 * dsoc, 1e-6 * fabs(charge));
  assert_true(q_batt < 0.8 * q_units);
  assert_true(reused > 0.5);
  assert_true(fabs(e.residual) < 1e-3 * e.electrical_in); /* the machine's ledger: < 0.1 % */
  tu_free(&r);
}

/* A bus with no storage: a diode rectifier feeds prototype2 and cannot take its regenerated
 * power back. A brake chopper holds the bus within its band and burns that power, and the
 * heat is in the ledger; without it (its threshold out of reach) the bus climbs above. */
static double chopper_run(const char *on, double *heat, double *absorbed, double *residual) {
  char path[64];
  snprintf(path, sizeof path, "/tmp/ddh-chopper-%ld.yaml", (long)getpid());
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fprintf(f,
          "name: chopper\nnodes:\n  bus: {domain: dc, capacitance: 2 mF, initial_voltage: 560 V}\n"
          "components:\n"
          "  rect: {type: dc_source, port: bus, voltage: 560 V, resistance: 0.1 ohm, "
          "direction: supply_only}\n"
          "  chopper: {type: brake_chopper, port: bus, resistance: 10 ohm, on_voltage: %s, "
          "band: 10 V, max_power: 10 kW}\n"
          "instances:\n  z: {model: %s/prototype2.yaml, connect: {motor.bus: bus}}\n",
          on, DDH_MODELS);
  fclose(f);
  ddh_model *m = NULL;
  ddh_data *d = NULL;
  ddh_error err;
  if (ddh_model_load(path, NULL, 0, &m, &err) || ddh_data_create(m, &d, &err)) {
    fail_msg("%s", err.msg);
  }
  remove(path);
  ddh_run_opts o = {.rtol = 1e-8};
  assert_int_equal(ddh_simulate(m, d, &o, NULL, NULL, &err), DDH_OK);
  double lo, hi, fin, cav;
  assert_int_equal(ddh_node_stats(m, d, 0, &lo, &hi, &fin, &cav), DDH_OK);
  *heat = tu_item(m, d, "chopper.heat");
  *absorbed = tu_item(m, d, "rect.absorbed");
  ddh_energy e;
  assert_int_equal(ddh_energy_get(m, d, &e), DDH_OK);
  *residual = e.residual / e.electrical_in;
  ddh_data_free(d);
  ddh_model_free(m);
  return hi;
}

static void test_brake_chopper_bus(void **state) {
  (void)state;
  double heat, absorbed, residual, heat0, absorbed0, residual0;
  double vmax = chopper_run("580 V", &heat, &absorbed, &residual);
  double vmax0 = chopper_run("5000 V", &heat0, &absorbed0, &residual0);
  print_message("rectifier bus: highest %.2f V with the chopper (%.1f J burnt), %.2f V without; "
                "residual %.2g of the input\n",
                vmax, heat, vmax0, residual);
  assert_true(vmax <= 590.0);
  assert_true(vmax0 > 600.0);
  assert_true(heat > 50.0);
  assert_true(absorbed == 0.0 && absorbed0 == 0.0);
  assert_true(fabs(residual) < 1e-6);
  assert_true(heat0 == 0.0);
}

/* The last output sample is the end of the run, also when the interval does not divide it
 * (0.3 s into 14 s: 0, 0.3, ..., 13.8, 14; a 15-s interval: 0 and 14). */
static void test_last_sample(void **state) {
  (void)state;
  const double every[] = {0.3, 15.0};
  const int rows[] = {48, 2};
  for (int k = 0; k < 2; k++) {
    tu_run r;
    ddh_run_opts o = {.every = every[k]};
    const char *cols[] = {"cylinder.position_m", NULL};
    tu_simulate(&r, "prototype2", NULL, &o, cols);
    print_message("every %g s: %d rows, the last at %g s\n", every[k], r.n, r.t[r.n - 1]);
    assert_int_equal(r.n, rows[k]);
    assert_near(r.t[r.n - 1], 14.0, 1e-12);
    assert_near(r.t[r.n - 2], k == 0 ? 13.8 : 0.0, 1e-9);
    tu_free(&r);
  }
}

/* Runs that would never end or fill the disk are refused before they start, with the
 * figures (13.11): an output every 1e-300 s, 1e-9 s over 14 s, a fixed step of 1e-9 s over
 * 1e7 s. */
static void test_run_limits(void **state) {
  (void)state;
  ddh_model *m = tu_load("prototype2", NULL);
  ddh_data *d = NULL;
  ddh_error err = {0};
  assert_int_equal(ddh_data_create(m, &d, &err), DDH_OK);
  const double every[] = {1e-300, 1e-9};
  for (int k = 0; k < 2; k++) {
    ddh_run_opts o = {.every = every[k]};
    assert_int_equal(ddh_simulate(m, d, &o, tu_count_sample, &(long){0}, &err), DDH_ERR_RANGE);
    print_message("%s\n", err.msg);
    assert_non_null(strstr(err.msg, "raise the output interval"));
  }
  ddh_data_free(d);
  ddh_model_free(m);
  const char *sets[] = {"solver.method=sdirk", "solver.fixed_step=1e-9", "scenario.duration=1e7",
                        NULL};
  m = tu_load("prototype2", sets);
  assert_int_equal(ddh_data_create(m, &d, &err), DDH_OK);
  ddh_run_opts o = {.every = 1e3};
  assert_int_equal(ddh_simulate(m, d, &o, NULL, NULL, &err), DDH_ERR_RANGE);
  print_message("%s\n", err.msg);
  assert_non_null(strstr(err.msg, "fixed steps"));
  ddh_data_free(d);
  ddh_model_free(m);
}

/* scenario.repeat: the cycle three times over; each cycle moves the piston as the first,
 * but for the drift of the closed circuit's leakage (the same few mm every cycle), and the
 * run is three cycles long */
static void test_repeated_cycle(void **state) {
  (void)state;
  const char *sets[] = {"scenario.repeat=3", NULL};
  const char *cols[] = {"cylinder.position_m", "motor.speed_ref_rad_s", NULL};
  tu_run r;
  tu_simulate(&r, "prototype2", sets, NULL, cols);
  assert_near(r.t[r.n - 1], 42.0, 1e-9);
  double top[3], ref[3];
  for (int k = 0; k < 3; k++) {
    top[k] = tu_max(&r, 0, 14.0 * k, 14.0 * k + 14.0);
    ref[k] = tu_max(&r, 1, 14.0 * k, 14.0 * k + 14.0);
  }
  print_message("repeat: highest position per cycle %.6f, %.6f, %.6f m\n", top[0], top[1], top[2]);
  assert_true(top[0] > 0.25);
  assert_near(top[1], top[0], 1e-2);
  assert_near(top[2] - top[1], top[1] - top[0], 1e-3);
  assert_near(ref[1], ref[0], 1e-12);
  assert_near(ref[2], ref[0], 1e-12);
  tu_free(&r);
}

/* prototype2 with accumulator B's gas exchanging heat with its shell (a thermal time
 * constant). The gas starts at rest, at the shell's temperature: compressed from the
 * precharge p0 to the initial p_i isothermally. A very fast exchange is then the isothermal
 * polytropic (n = 1); a very slow one the adiabatic from that state, which is the polytropic
 * n = 1.4 whose precharge p0' = p_i (p0/p_i)^1.4 gives the same initial gas volume. In
 * between the rod side's peak lies between the two, and the ledger closes with the heat the
 * gas exchanges with its shell. */
static void acc_run(const char *const *sets, double *pmax, double *heat, ddh_energy *e) {
  ddh_model *m = tu_load("prototype2", sets);
  ddh_data *d = NULL;
  ddh_error err = {0};
  ddh_run_opts o = {.rtol = 1e-8};
  if (ddh_data_create(m, &d, &err) || ddh_simulate(m, d, &o, NULL, NULL, &err)) {
    fail_msg("%s", err.msg);
  }
  int nb = -1;
  for (int i = 0; i < ddh_model_node_count(m); i++) {
    nb = strcmp(ddh_model_node_name(m, i), "line_b") == 0 ? i : nb;
  }
  double pmin, pfin, cav;
  ddh_node_stats(m, d, nb, &pmin, pmax, &pfin, &cav);
  *heat = tu_item(m, d, "acc_b.heat_exchange");
  ddh_energy_get(m, d, e);
  ddh_data_free(d);
  ddh_model_free(m);
}

static void test_accumulator_heat(void **state) {
  (void)state;
  double p_ad, p_iso, p_slow, p_fast, p_mid, h, h_mid;
  ddh_energy e;
  ddh_model *m = tu_load("prototype2", NULL);
  double p0 = NAN, pi = NAN;
  assert_int_equal(ddh_model_param(m, "acc_b.precharge", &p0), DDH_OK);
  assert_int_equal(ddh_model_param(m, "line_b.initial_pressure", &pi), DDH_OK);
  ddh_model_free(m);
  char pre[96];
  snprintf(pre, sizeof pre, "acc_b.precharge=%.17g Pa", pi * pow(p0 / pi, 1.4));
  const char *ad[] = {"acc_b.polytropic_index=1.4", pre, NULL};
  const char *iso[] = {"acc_b.polytropic_index=1", NULL};
  const char *slow[] = {"acc_b.thermal_time_constant=1e5 s", NULL};
  const char *fast[] = {"acc_b.thermal_time_constant=1 ms", NULL};
  const char *mid[] = {"acc_b.thermal_time_constant=3 s", NULL};
  acc_run(ad, &p_ad, &h, &e);
  acc_run(iso, &p_iso, &h, &e);
  acc_run(slow, &p_slow, &h, &e);
  acc_run(fast, &p_fast, &h, &e);
  acc_run(mid, &p_mid, &h_mid, &e);
  print_message("accumulator B: rod side peak %.3f kPa adiabatic, %.3f with tau = 1e5 s; %.3f "
                "isothermal, %.3f with tau = 1 ms; %.3f with tau = 3 s, the gas's heat to its "
                "shell %.3f J, residual %.2g J of %.1f J\n",
                p_ad / 1e3, p_slow / 1e3, p_iso / 1e3, p_fast / 1e3, p_mid / 1e3, h_mid,
                e.residual, e.electrical_in);
  assert_near(p_slow, p_ad, 1e-5 * p_ad);
  assert_near(p_fast, p_iso, 1e-4 * p_iso);
  assert_true(p_mid < p_ad && p_mid > p_iso);
  assert_true(fabs(h_mid) > 0.1);
  assert_near(e.residual, 0.0, 1e-5 * e.electrical_in);
}

/* The duty's thermal equilibrium (ddh thermal): prototype2-thermal's oil loses its heat
 * through 3 W/K to 20 degC air, so at equilibrium T - T_a = P / G with P the losses the
 * cycle puts into the oil; the motor's housing likewise with its own 3 W/K. The run settles
 * (below 1 K/h), and the cooling power to hold the oil 4 K lower is P 4 / (T - T_a). */
static void test_thermal_equilibrium(void **state) {
  (void)state;
  ddh_thermal_result r;
  ddh_error err = {0};
  if (ddh_thermal_simulate(tu_model("prototype2-thermal"), NULL, 0, NULL, &r, &err)) {
    fail_msg("%s", err.msg);
  }
  assert_true(r.settled);
  assert_true(r.oil >= 0);
  assert_string_equal(r.node[r.oil].name, "oil");
  const double G = 3.0, Ta = 293.15;
  double rise = r.node[r.oil].t_eq - Ta, hand = r.oil_heat / G;
  print_message("thermal: %d cycles (%.2f h), oil %.3f K above the air (hand P/G = %.1f W / "
                "3 W/K = %.3f K: %+.2f %%), 95 %% after %.2f h; losses %.1f W\n",
                r.cycles, r.time / 3600, rise, r.oil_heat, hand, 100 * (rise / hand - 1),
                r.node[r.oil].t95 / 3600, r.loss_power);
  assert_true(rise > 5.0);
  assert_near(rise, hand, 0.05 * hand);
  assert_true(r.node[r.oil].t95 > 0 && r.node[r.oil].t95 < r.time);
  assert_true(r.cooling == 0.0); /* below 60 degC */
  assert_true(r.oil_heat < r.loss_power);
  double teq = r.node[r.oil].t_eq;
  ddh_thermal_result_free(&r);
  /* held 4 K lower: the cooler takes P 4 / (T - T_a) */
  ddh_thermal_opts o = {.max_cycles = 2000, .rate = 1.0 / 3600.0, .limit = teq - 4.0};
  if (ddh_thermal_simulate(tu_model("prototype2-thermal"), NULL, 0, &o, &r, &err)) {
    fail_msg("%s", err.msg);
  }
  assert_near(r.cooling, r.oil_heat * 4.0 / (r.node[r.oil].t_eq - Ta), 1e-9 * r.oil_heat);
  ddh_thermal_result_free(&r);
  /* a model without a thermal network gets the lumped oil (test_components checks it) */
  assert_int_equal(ddh_thermal_simulate(tu_model("prototype2"), NULL, 0, NULL, &r, &err), DDH_OK);
  assert_int_equal(r.method, 1);
  ddh_thermal_result_free(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_thermal_equilibrium), cmocka_unit_test(test_accumulator_heat),
      cmocka_unit_test(test_repeated_cycle),
      cmocka_unit_test(test_energy_balance),    cmocka_unit_test(test_oil_mass),
      cmocka_unit_test(test_statics_ideal),     cmocka_unit_test(test_convergence),
      cmocka_unit_test(test_regeneration),      cmocka_unit_test(test_model_shared),
      cmocka_unit_test(test_dc_bus_two_motors), cmocka_unit_test(test_last_sample),
      cmocka_unit_test(test_run_limits),        cmocka_unit_test(test_zonal_two_axes),
      cmocka_unit_test(test_brake_chopper_bus),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

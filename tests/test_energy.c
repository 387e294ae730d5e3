/* test_energy.c - the energy audit: a synthetic measured file whose integrals are known in
 * closed form, a simulation exported to CSV and re-read as measurements, phase sums, the
 * ledger, and the model calibrated to the paper's Figure 14. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char out[1 << 16];

/* lift 0-2 s at 0.05 m/s, hold 2-2.5 s, lower 2.5-4.5 s; torque 5 N m, speed +100 rad/s,
 * ramping to -100 rad/s over the hold (written in rpm), position in mm, pressure 20 bar,
 * 100 V x 2 A. Every integrand is linear between samples: the trapezoids are exact. */
static void write_synthetic(const char *path) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fprintf(f, "t_s,T_Nm,n_rpm,x_mm,p1_bar,U_V,I_A\n");
  for (int k = 0; k <= 450; k++) {
    double t = 0.01 * k;
    double x = t <= 2 ? 0.05 * t : (t <= 2.5 ? 0.1 : 0.1 - 0.05 * (t - 2.5));
    double w = t <= 2 ? 100.0 : (t <= 2.5 ? 100.0 - 400.0 * (t - 2) : -100.0);
    fprintf(f, "%.6f,5,%.12g,%.12g,20,100,2\n", t, w * 60 / (2 * DDH_PI), 1e3 * x);
  }
  fclose(f);
}

static void test_synthetic_closed_form(void **state) {
  (void)state;
  char path[] = "/tmp/ddh-synth-XXXXXX";
  int fd = mkstemp(path);
  close(fd);
  write_synthetic(path);
  int rc = tu_sh(out, sizeof out,
                 "%s energy --measured %s --map time=t_s --map torque=T_Nm --map speed=n_rpm:rpm "
                 "--map position=x_mm:mm --map pressure=p1_bar:bar --map voltage=U_V --map "
                 "current=I_A --mass 150kg --piston-diameter 60mm --json",
                 DDH_EXE, path);
  unlink(path);
  if (rc) {
    fail_msg("%s", out);
  }
  const double a1 = DDH_PI * 0.06 * 0.06 / 4, g = 9.81;
  /* the phases follow the shaft (12.6): the lift lasts while it still turns forward (to
   * 2.25 s, decelerating: 5 N m x (100 x 2 + 100 x 0.25 - 200 x 0.25^2) rad), the reversed
   * shaft before the piston moves is holding, the lowering starts with the piston */
  assert_near(tu_json_number(out, "\"lift\"", "E_mech_J"), 1062.5, 1e-6);
  assert_near(tu_json_number(out, "\"hold\"", "E_mech_J"), -62.5, 1e-6);
  assert_near(tu_json_number(out, "\"lower\"", "E_mech_J"), -1000, 1e-6);
  assert_near(tu_json_number(out, "\"lift\"", "E_hydr_J"), 2e6 * a1 * 0.1, 1e-6);
  assert_near(tu_json_number(out, "\"lower\"", "E_hydr_J"), -2e6 * a1 * 0.1, 1e-6);
  assert_near(tu_json_number(out, "\"lift\"", "E_pot_J"), 150 * g * 0.1, 1e-6);
  assert_near(tu_json_number(out, "\"lower\"", "E_pot_J"), -150 * g * 0.1, 1e-6);
  assert_near(tu_json_number(out, "\"lift\"", "electrical_J"), 450, 1e-6);
  assert_near(tu_json_number(out, "\"hold\"", "electrical_J"), 50, 1e-6);
  assert_near(tu_json_number(out, "\"lift\"", "duration_s"), 2.25, 1e-9);
  assert_near(tu_json_number(out, "\"hold\"", "duration_s"), 0.25, 1e-9);
  assert_near(tu_json_number(out, "\"total\"", "E_mech_J"), 0, 1e-6);
  assert_near(tu_json_number(out, "\"lift\"", "efficiency"), 150 * g * 0.1 / 450, 1e-9);
}

/* a load that creeps while the shaft stands still is holding, not lowering (12.6):
 * prototype1-fig14's unheld load creeps at 1.07 mm/s with the shaft stopped; by the piston's
 * speed the lowering lasted 7.77 s at 56.4 %, by the shaft it lasts 5.37 s at 61.8 % */
static void test_creep_is_holding(void **state) {
  (void)state;
  assert_int_equal(tu_sh(out, sizeof out, "%s energy %s --json", DDH_EXE,
                         tu_model("prototype1-fig14")),
                   0);
  double d = tu_json_number(out, "\"lower\"", "duration_s");
  double eff = tu_json_number(out, "\"lower\"", "efficiency");
  print_message("prototype1-fig14 lowering: %.2f s, efficiency %.1f %%\n", d, 100 * eff);
  assert_between(d, 5.2, 5.5);
  assert_between(eff, 0.610, 0.625);
  assert_between(tu_json_number(out, "\"lift\"", "efficiency"), 0.450, 0.458);
}

/* The audit of a simulation, and the same run exported as CSV and audited as measurements. */
static void test_simulation_as_measured(void **state) {
  (void)state;
  char csv[] = "/tmp/ddh-asmeas-XXXXXX";
  int fd = mkstemp(csv);
  close(fd);
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s --every 1ms --out %s --quiet", DDH_EXE,
                         tu_model("prototype2"), csv),
                   0);
  char meas[1 << 14];
  int rc = tu_sh(meas, sizeof meas,
                 "%s energy --measured %s --map time=time_s --map torque=motor.shaft_torque_Nm --map "
                 "speed=motor.speed_rad_s --map position=cylinder.position_m --map "
                 "pressure=line_c.p_Pa --map pressure_rod=line_b.p_Pa --map "
                 "voltage=motor.voltage_V --map current=motor.current_A --model %s --absolute "
                 "--json",
                 DDH_EXE, csv, tu_model("prototype2"));
  unlink(csv);
  if (rc) {
    fail_msg("%s", meas);
  }
  assert_int_equal(tu_sh(out, sizeof out, "%s energy %s --json", DDH_EXE, tu_model("prototype2")),
                   0);
  const char *phases[] = {"\"lift\"", "\"lower\"", "\"total\""};
  const char *keys[] = {"E_mech_J", "E_hydr_J", "E_pot_J", "electrical_J"};
  for (int p = 0; p < 3; p++) {
    for (int k = 0; k < 4; k++) {
      double sim = tu_json_number(out, phases[p], keys[k]), mes = tu_json_number(meas, phases[p], keys[k]);
      print_message("%-8s %-13s simulated %10.3f J, as measured %10.3f J\n", phases[p], keys[k],
                    sim, mes);
      /* lift and lower within 0.5 %; the cycle totals are small differences of large
       * numbers, so they are held to 0.5 % of the lift's value */
      double scale = p < 2 ? fabs(sim) : fabs(tu_json_number(out, "\"lift\"", keys[k]));
      assert_near(mes, sim, 5e-3 * scale);
    }
  }
  /* one boundary for the electrical machine (12.5): E_mech is the shaft's work, so the
   * machine's efficiency and its loss band add up to the whole input (less the rotor's
   * kinetic energy, which the lift ends without), in both modes; measured data report the
   * machine's loss as electrical in less E_mech (it was null) */
  for (int k = 0; k < 2; k++) {
    const char *o = k ? meas : out;
    double el = tu_json_number(o, "\"lift\"", "electrical_J");
    double eff = tu_json_number(o, "\"lift\"", "efficiency_machine");
    double band = tu_json_number(o, "\"lift\"", "electrical_machine");
    print_message("%s: efficiency_machine %.1f %%, machine band %.1f %% (sum %.2f %%)\n",
                  k ? "measured" : "simulated", 100 * eff, 100 * band / el,
                  100 * (eff + band / el));
    assert_near(eff + band / el, 1.0, 2e-3);
  }
}

static void test_phase_sums_and_ledger(void **state) {
  (void)state;
  ddh_model *m = tu_load("prototype2", NULL);
  ddh_audit a;
  ddh_error err = {0};
  assert_int_equal(ddh_audit_simulate(m, NULL, 1e-3, &a, &err), DDH_OK);
  const ddh_audit_phase *t = &a.ph[DDH_PHASE_TOTAL];
  double sum_el = 0, sum_pot = 0, sum_dur = 0, sum_loss = 0;
  for (int q = 0; q < 3; q++) {
    sum_el += a.ph[q].e_electrical;
    sum_pot += a.ph[q].e_pot;
    sum_dur += a.ph[q].duration;
    sum_loss += a.ph[q].loss[DDH_LOSS_PUMP_HM];
  }
  assert_near(sum_el, t->e_electrical, 1e-9);
  assert_near(sum_pot, t->e_pot, 1e-9);
  assert_near(sum_dur, 14.0, 1e-9);
  assert_near(sum_loss, t->loss[DDH_LOSS_PUMP_HM], 1e-9);
  /* the audit's totals are the run's ledger */
  ddh_data *d = NULL;
  assert_int_equal(ddh_data_create(m, &d, &err), DDH_OK);
  assert_int_equal(ddh_simulate(m, d, NULL, NULL, NULL, &err), DDH_OK);
  ddh_energy e;
  ddh_energy_get(m, d, &e);
  assert_near(t->e_dc_in, e.electrical_in, 1e-3);
  assert_near(t->e_regen, e.regenerated, 1e-3);
  assert_near(t->e_pot, e.potential_change, 1e-3);
  /* lifting draws, lowering regenerates */
  assert_true(a.ph[DDH_PHASE_LIFT].e_pot > 400 && a.ph[DDH_PHASE_LOWER].e_pot < -400);
  assert_true(a.ph[DDH_PHASE_LOWER].e_regen > 100);
  assert_between(a.ph[DDH_PHASE_LIFT].eff_total, 0.3, 0.9);
  ddh_data_free(d);
  ddh_model_free(m);
}

/* two-zones-bus: each zone audited on its own, fed by what its converter draws from the bus;
 * the bus balances: what the source delivers is what the zones take, what its resistance
 * loses and what the bus capacitor stores */
/* The machine audit of the two zonal machines: the zones' net draw is what the bus's
 * supplies give less what the bus side loses and stores (its balance), what other zones
 * used at once and what each zone drew again itself are within what the zones regenerated,
 * and the genset's fuel is its fuel mass at its heating value. */
static void test_machine_audit(void **state) {
  (void)state;
  const char *names[] = {"zonal-two-axes", "zonal-two-axes-genset"};
  for (int k = 0; k < 2; k++) {
    ddh_model *m = tu_load(names[k], NULL);
    ddh_machine_audit a;
    ddh_error err = {0};
    if (ddh_machine_audit_simulate(m, NULL, &a, &err)) {
      fail_msg("%s", err.msg);
    }
    assert_int_equal(a.nzones, 2);
    double net = 0.0, moved = a.electrical + a.taken_back + a.fuel, bus_loss = 0.0;
    for (int z = 0; z < a.nzones; z++) {
      net += a.zone[z].dc_in - a.zone[z].dc_out;
      moved += a.zone[z].dc_in + a.zone[z].dc_out;
      assert_true(a.zone[z].cylinder >= 0);
    }
    for (int g = 0; g < DDH_LOSS_GROUPS; g++) {
      bus_loss += a.bus_loss[g];
    }
    double bus = a.electrical - a.taken_back + a.fuel - bus_loss - a.bus_stored - net;
    double split = a.regenerated - a.reused - a.retaken; /* what the zones' net returns left */
    print_message("%s: zones draw %.1f J net; the bus side gives %.1f J and %.1f J of fuel, "
                  "loses %.1f J and stores %.1f J (balance %.3g J); regenerated %.1f J: %.1f "
                  "reused by the other zone, %.1f retaken, %.1f to the sources\n",
                  names[k], net, a.electrical - a.taken_back, a.fuel, bus_loss, a.bus_stored, bus,
                  a.regenerated, a.reused, a.retaken, a.taken_back);
    /* both buses close to 1e-9 (the supercapacitor's store, as the DC node's, is the
     * integral of the power into it) */
    assert_true(fabs(bus) <= 1e-9 * moved);
    assert_true(a.reused > 0.3 * a.regenerated);
    assert_true(split >= -1e-9 * a.regenerated); /* the rest went to the sources or a store */
    if (k == 1) {
      assert_near(a.fuel_mass * 42.6e6, a.fuel, 1e-6 * a.fuel);
      assert_true(a.electrical == 0.0 && isnan(a.soc0));
    } else {
      assert_true(a.soc1 < a.soc0 && isnan(a.fuel_mass));
    }
    ddh_machine_audit_free(&a);
    ddh_model_free(m);
  }
}

static void test_zone_audits(void **state) {
  (void)state;
  ddh_model *m = tu_load("two-zones-bus", NULL);
  assert_int_equal(ddh_zone_count(m), 2);
  assert_int_equal(ddh_component_zone(m, ddh_model_component_index(m, "supply")), -1);
  assert_int_equal(ddh_component_zone(m, ddh_model_component_index(m, "z1_motor")), 0);
  assert_int_equal(ddh_component_zone(m, ddh_model_component_index(m, "z1_payload")), 0);
  assert_int_equal(ddh_component_zone(m, ddh_model_component_index(m, "z2_cylinder")), 1);
  ddh_audit a[2];
  ddh_error err = {0};
  assert_int_equal(ddh_audit_simulate(m, NULL, 1e-3, &a[0], &err), DDH_ERR_NETLIST);
  assert_non_null(strstr(err.msg, "--cylinder"));
  assert_int_equal(ddh_audit_simulate_zone(m, NULL, 1e-3, "z1_acc_a", &a[0], &err), DDH_ERR_KEY);
  assert_int_equal(ddh_audit_simulate_zone(m, NULL, 1e-3, "z1_cylinder", &a[0], &err), DDH_OK);
  assert_int_equal(ddh_audit_simulate_zone(m, NULL, 1e-3, "z2_cylinder", &a[1], &err), DDH_OK);
  assert_int_equal(a[0].zone, 0);
  assert_int_equal(a[1].zone, 1);
  double zones_net = 0.0;
  for (int z = 0; z < 2; z++) {
    const ddh_audit_phase *t = &a[z].ph[DDH_PHASE_TOTAL];
    zones_net += t->e_dc_in - t->e_regen;
    assert_true(t->loss[DDH_LOSS_SUPPLY] == 0.0); /* the source is the bus's, no zone's */
    /* each zone lifts and lowers its 150 kg by its own phases */
    assert_true(a[z].ph[DDH_PHASE_LIFT].e_pot > 400 && a[z].ph[DDH_PHASE_LOWER].e_pot < -400);
    assert_true(a[z].ph[DDH_PHASE_LOWER].e_regen > 100);
  }
  ddh_data *d = NULL;
  assert_int_equal(ddh_data_create(m, &d, &err), DDH_OK);
  assert_int_equal(ddh_simulate(m, d, NULL, NULL, NULL, &err), DDH_OK);
  ddh_energy e;
  assert_int_equal(ddh_energy_get(m, d, &e), DDH_OK);
  double source_net = tu_item(m, d, "supply.supplied") - tu_item(m, d, "supply.absorbed");
  double bus = source_net - tu_item(m, d, "supply.resistance") - tu_item(m, d, "bus.capacitor");
  double motors = tu_item(m, d, "z1_motor.electrical_in") - tu_item(m, d, "z1_motor.regenerated") +
                  tu_item(m, d, "z2_motor.electrical_in") - tu_item(m, d, "z2_motor.regenerated");
  print_message("two-zones-bus: source %.3f J net; to the zones %.3f J, their audits %.3f J; "
                "bus balance %.2e J\n",
                source_net, bus, zones_net, bus - motors);
  assert_true(fabs(bus - motors) < 1e-9 * tu_item(m, d, "supply.supplied"));
  /* the audits sample the same run every 10 ms (their steps end there) */
  assert_true(fabs(zones_net - motors) < 1e-5 * tu_item(m, d, "supply.supplied"));
  ddh_data_free(d);
  ddh_model_free(m);
}

/* prototype1-fig14: the lift's Sankey as measured in the paper (Fig 14) */
/* a table's zero is 0.00, not -0.00 (12.19: prototype2-position's accumulator row) */
static void test_no_negative_zero(void **state) {
  (void)state;
  assert_int_equal(tu_sh(out, sizeof out, "%s energy %s", DDH_EXE,
                         tu_model("prototype2-position")),
                   0);
  assert_non_null(strstr(out, "accumulator"));
  for (const char *p = out; (p = strstr(p, "-0.0")); p++) {
    const char *q = p + 4;
    while (*q == '0') {
      q++;
    }
    if (!(*q >= '1' && *q <= '9')) {
      fail_msg("a negative zero in the table: %.40s", p);
    }
  }
}

static void test_figure14_calibration(void **state) {
  (void)state;
  ddh_model *m = tu_load("prototype1-fig14", NULL);
  ddh_audit a;
  ddh_error err = {0};
  assert_int_equal(ddh_audit_simulate(m, NULL, 1e-3, &a, &err), DDH_OK);
  const ddh_audit_phase *p = &a.ph[DDH_PHASE_LIFT];
  double in = p->e_electrical, hm = 0;
  for (int g = DDH_LOSS_PUMP_VOL; g < DDH_LOSS_GROUPS; g++) {
    hm += p->loss[g];
  }
  double machine = p->loss[DDH_LOSS_MACHINE] / in, hydro = hm / in, eff = p->e_pot / in;
  print_message("lift: electrical machine %.1f %% (paper 20.7), hydro-mechanical %.1f %% (paper "
                "33.4), lifting efficiency %.1f %% (paper ~46)\n",
                100 * machine, 100 * hydro, 100 * eff);
  assert_near(machine, 0.207, 0.01);
  assert_near(hydro, 0.334, 0.01);
  assert_near(eff, 0.459, 0.015);
  ddh_model_free(m);
}

static void test_measured_errors(void **state) {
  (void)state;
  char path[] = "/tmp/ddh-badmeas-XXXXXX";
  int fd = mkstemp(path);
  close(fd);
  FILE *f = fopen(path, "w");
  fprintf(f, "t,T,w,x,p\n0,1,1,0,1\n0.1,1,abc,0,1\n");
  fclose(f);
  const char *map = "--map time=t --map torque=T --map speed=w --map position=x --map pressure=p "
                    "--mass 1kg --piston-diameter 10mm";
  assert_int_equal(tu_sh(out, sizeof out, "%s energy --measured %s %s", DDH_EXE, path, map), 1);
  assert_non_null(strstr(out, ":3: column \"w\": \"abc\" is not a number"));
  assert_int_equal(tu_sh(out, sizeof out, "%s energy --measured %s %s --map current=nope", DDH_EXE,
                         path, map),
                   1);
  assert_non_null(strstr(out, "no column \"nope\""));
  assert_int_equal(tu_sh(out, sizeof out, "%s energy --measured %s --map time=t", DDH_EXE, path), 2);
  assert_int_equal(tu_sh(out, sizeof out, "%s energy --measured %s %s --map speed=w:furlong", DDH_EXE,
                         path, map),
                   1);
  assert_int_equal(tu_sh(out, sizeof out, "%s energy --measured /nonexistent.csv %s", DDH_EXE, map),
                   1);
  unlink(path);
}

/* hostile measured files and options (13.10): a BOM before the first name, a number that
 * overflows to infinity, a speed in Hz (2 pi off as rad/s), one endless field, a negative
 * mass, a rod wider than the piston, a zero threshold */
static void test_measured_hostile(void **state) {
  (void)state;
  char path[] = "/tmp/ddh-hostile-XXXXXX";
  int fd = mkstemp(path);
  close(fd);
  const char *map = "--map time=t --map torque=T --map speed=w:rpm --map position=x "
                    "--map pressure=p:bar --mass 10kg --piston-diameter 50mm";
  FILE *f = fopen(path, "w");
  fprintf(f, "\xEF\xBB\xBFt,T,w,x,p\n0,1,100,0,10\n1,1,100,0.1,10\n2,1,100,0.2,10\n");
  fclose(f);
  assert_int_equal(tu_sh(out, sizeof out, "%s energy --measured %s %s --json", DDH_EXE, path, map),
                   0);
  assert_non_null(strstr(out, "\"source\""));
  assert_null(strstr(out, "inf"));
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s energy --measured %s --map time=t --map torque=T --map speed=w:Hz "
                         "--map position=x --map pressure=p:bar --mass 10kg --piston-diameter 50mm",
                         DDH_EXE, path),
                   1);
  assert_non_null(strstr(out, "names no angle"));
  f = fopen(path, "w");
  fprintf(f, "t,T,w,x,p\n0,1,100,0,10\n1,1,100,0.1,1e999\n");
  fclose(f);
  assert_int_equal(tu_sh(out, sizeof out, "%s energy --measured %s %s --json", DDH_EXE, path, map),
                   1);
  assert_non_null(strstr(out, ":3: column \"p\": \"1e999\" is not a finite number"));
  assert_int_equal(tu_sh(out, sizeof out, "head -c 300000 /dev/zero > %s && %s energy --measured %s %s",
                         path, DDH_EXE, path, map),
                   1);
  assert_non_null(strstr(out, "a field longer than"));
  f = fopen(path, "w");
  fprintf(f, "t,T,w,x,p\n0,1,100,0,10\n1,1,100,0.1,10\n");
  fclose(f);
  const char *bad[] = {"--mass -5kg --piston-diameter 50mm",
                       "--mass 5kg --piston-diameter 50mm --rod-diameter 60mm",
                       "--mass 5kg --piston-diameter 50mm --threshold 0"};
  for (int k = 0; k < 3; k++) {
    assert_int_equal(tu_sh(out, sizeof out,
                           "%s energy --measured %s --map time=t --map torque=T --map speed=w:rpm "
                           "--map position=x --map pressure=p:bar %s",
                           DDH_EXE, path, bad[k]),
                     2);
    assert_true(strlen(out) > 30); /* a message, not only the exit status */
  }
  unlink(path);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_synthetic_closed_form), cmocka_unit_test(test_simulation_as_measured),
      cmocka_unit_test(test_phase_sums_and_ledger), cmocka_unit_test(test_figure14_calibration),
      cmocka_unit_test(test_measured_errors),
      cmocka_unit_test(test_measured_hostile),
      cmocka_unit_test(test_no_negative_zero),
      cmocka_unit_test(test_creep_is_holding),
      cmocka_unit_test(test_zone_audits),
      cmocka_unit_test(test_machine_audit),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

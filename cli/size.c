/* size.c - `ddh size MODEL --speed V`: the DDH design assistant (pump pair, accumulators,
 * motor check) for the model's cylinder, load and motor, from a pump catalog; and
 * `ddh size MODEL --machine`: every cylinder of a machine from its work cycle, its motors,
 * and the battery or genset for a shift. */
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef DDH_DATA_DIR
#define DDH_DATA_DIR "data"
#endif

static const char help[] =
    "usage: ddh size MODEL --speed V [options]\n"
    "       ddh size MODEL --machine [--shift T] [--battery-window W] [options]\n\n"
    "A DDH design assistant for the model's cylinder, load and motor: R_A, the pump pairs on\n"
    "one shaft ranked by |R_Q - R_A| (within their speed ranges first), the accumulators\n"
    "that hold the stroke's volume balance within pressure bands (polytropic, precharge\n"
    "0.9 x the band's low end), the lifting pressure, torque and speed against the pumps'\n"
    "and the motor's limits, and a verdict.\n\n"
    "With --machine: the model's work cycle is run once, and every cylinder is sized so (at\n"
    "the cycle's largest piston speed, in the pressure bands its unit's line A and rod side\n"
    "ran in; the bands below for a cylinder the model gives no DDH unit), every electric\n"
    "motor is checked with its peak and RMS torque and peak speed against its ratings, and\n"
    "the motors' draw from the DC bus over the cycle, repeated for a shift, sizes a battery\n"
    "(capacity at the bus voltage, peak current) and a genset (mean power) with the\n"
    "supercapacitor that buffers the peaks.\n\n"
    "options:\n"
    "  --speed V           required piston speed lifting, e.g. 0.065m/s\n"
    "  --catalog FILE      pump catalog (default " DDH_DATA_DIR "/pumps.yaml)\n"
    "  --a-band LO:HI      line A pressure band, absolute (default 0.18MPa:0.38MPa)\n"
    "  --b-band LO:HI      rod-side pressure band, absolute (default 0.93MPa:1.0MPa)\n"
    "  --polytropic N      gas index (default 1.4)\n"
    "  --efficiency E      pumps' hydro-mechanical efficiency for the torque (default: the\n"
    "                      model's pumps' hydromechanical_efficiency, else 0.9)\n"
    "  --top N             pairs to list (default 5)\n"
    "  --same-series       only pairs of one series (a tandem unit)\n"
    "  --cylinder NAME     the cylinder to size for, where the model has several (a machine's\n"
    "                      zone: its own pumps and motor are checked)\n"
    "  --machine           size the whole machine from its cycle (no --speed)\n"
    "  --shift T           a shift, for the battery and the fuel (default 8h)\n"
    "  --battery-window W  usable share of the battery's charge (default 80%)\n"
    "  --supercap-low F    a supercapacitor's lowest voltage over the bus's (default 0.5)\n"
    "  --set NAME.KEY=VALUE, --json\n"
    "\nexit status: 0 ok, 1 model or run error, 2 usage error, 3 the design does not meet\n"
    "the requirement\n";

static int band(const char *text, double *lo, double *hi) {
  char a[64], b[64];
  ddh_error err = {0};
  if (sscanf(text, "%63[^:]:%63s", a, b) != 2 || ddh_parse_quantity(a, "Pa", lo, &err) ||
      ddh_parse_quantity(b, "Pa", hi, &err) || !(*hi > *lo)) {
    return 1;
  }
  return 0;
}

#define RPM(w) ((w) * 30 / 3.14159265358979323846)

/* the whole machine's sizing, as text or JSON; 0, or 3 when something fails its ratings */
static int print_machine(const cli_model_opts *mo, const ddh_model *m, const ddh_catalog_pump *cat,
                         const ddh_size_machine *s, const ddh_size_machine_opts *o, bool json) {
  if (json) {
    printf("{\"model\": \"%s\", \"cycle_s\": %.10g, \"shift_s\": %.10g, \"cycles\": %.10g, "
           "\"units\": [",
           mo->model, s->cycle.duration, o->shift, s->cycles);
    for (int k = 0; k < s->nunits; k++) {
      const ddh_size_unit *u = &s->unit[k];
      const ddh_size_result *r = &u->size;
      printf("%s{\"cylinder\": \"%s\", \"ddh_unit\": %s, \"speed_m_s\": %.10g, "
             "\"a_band_Pa\": [%.10g, %.10g], \"b_band_Pa\": [%.10g, %.10g]",
             k ? ", " : "", ddh_model_component_name(m, u->cylinder),
             u->has_unit ? "true" : "false", u->speed, u->a_lo, u->a_hi, u->b_lo, u->b_hi);
      if (u->sized) {
        const ddh_size_pair *p = &r->pair[r->best];
        printf(", \"R_A\": %.10g, \"p1\": \"%s\", \"p2\": \"%s\", \"R_Q\": %.10g, "
               "\"speed_rpm\": %.6g, \"accumulator_a_m3\": %.10g, \"accumulator_b_m3\": %.10g, "
               "\"p_cap_Pa\": %.10g, \"torque_Nm\": %.10g, \"ok\": %s, \"verdict\": \"%s\"",
               r->ra, cat[p->p1].name, cat[p->p2].name, p->rq, RPM(p->speed), r->acc_a_volume,
               r->acc_b_volume, r->p_cap, r->torque, r->ok ? "true" : "false", r->verdict);
      } else {
        printf(", \"ok\": true, \"verdict\": \"does not move in the cycle\"");
      }
      printf("}");
    }
    printf("], \"motors\": [");
    for (int k = 0; k < s->nmotors; k++) {
      const ddh_size_motor *mm = &s->motor[k];
      printf("%s{\"motor\": \"%s\", \"peak_torque_Nm\": %.10g, \"rms_torque_Nm\": %.10g, "
             "\"peak_speed_rpm\": %.10g, \"peak_power_W\": %.10g, \"max_torque_Nm\": %.10g, ",
             k ? ", " : "", ddh_model_component_name(m, mm->run.motor), mm->run.peak_torque,
             mm->run.rms_torque, RPM(mm->run.peak_speed), mm->run.peak_power, mm->max_torque);
      printf("\"rated_torque_Nm\": ");
      printf(isnan(mm->rated_torque) ? "null" : "%.10g", mm->rated_torque);
      printf(", \"max_speed_rpm\": %.10g, \"ok\": %s}", RPM(mm->max_speed),
             mm->ok ? "true" : "false");
    }
    printf("], \"demand_J\": %.10g, \"demand_mean_W\": %.10g, \"demand_peak_W\": %.10g, "
           "\"buffer_J\": %.10g, \"shift_energy_J\": %.10g, \"fuel_shift_m3\": %.10g",
           s->demand, s->demand_mean, s->demand_peak, s->buffer, s->shift_energy, s->fuel_shift);
    if (s->bus_voltage > 0) {
      printf(", \"bus_voltage_V\": %.10g, \"battery_capacity_Ah\": %.10g, "
             "\"battery_peak_current_A\": %.10g, \"supercapacitor_F\": %.10g",
             s->bus_voltage, s->battery_capacity / 3600, s->battery_peak_current, s->supercap);
    }
    printf(", \"ok\": %s}\n", s->ok ? "true" : "false");
    return s->ok ? 0 : 3;
  }
  printf("%s: the machine over its %.3g-s cycle; a shift of %.3g h is %.0f cycles\n",
         mo->model, s->cycle.duration, o->shift / 3600, s->cycles);
  printf("DDH units (ddh size --cylinder NAME at the largest speed its reference asks for,\n"
         "accumulators for the travel the cycle uses, in the pressure bands its unit ran in):\n");
  printf("  %-12s %8s %14s %14s %-22s %7s %7s %7s %6s  %s\n", "cylinder", "v [m/s]",
         "line A [MPa]", "rod [MPa]", "pair P1/P2 (R_Q/R_A)", "acc A", "acc B", "T [Nm]", "rpm",
         "verdict");
  for (int k = 0; k < s->nunits; k++) {
    const ddh_size_unit *u = &s->unit[k];
    const ddh_size_result *r = &u->size;
    char a[32], b[32], pair[160];
    snprintf(a, sizeof a, "%.3g-%.3g%s", 1e-6 * u->a_lo, 1e-6 * u->a_hi, u->has_unit ? "" : "*");
    snprintf(b, sizeof b, "%.3g-%.3g%s", 1e-6 * u->b_lo, 1e-6 * u->b_hi, u->has_unit ? "" : "*");
    if (!u->sized) {
      printf("  %-12s %8.3g %14s %14s %-22s %7s %7s %7s %6s  %s\n",
             ddh_model_component_name(m, u->cylinder), u->speed, a, b, "-", "-", "-", "-", "-",
             "does not move in the cycle");
      continue;
    }
    const ddh_size_pair *p = &r->pair[r->best];
    snprintf(pair, sizeof pair, "%s/%s (%.3f/%.3f)", cat[p->p1].name, cat[p->p2].name, p->rq,
             r->ra);
    char acc[2][16];
    const double vol[2] = {r->acc_a_volume, r->acc_b_volume};
    for (int j = 0; j < 2; j++) { /* the standard size, or above the largest */
      double std = ddh_standard_accumulator(vol[j]);
      snprintf(acc[j], sizeof acc[j], std > 0 ? "%.3g L" : ">10 L", 1e3 * std);
    }
    printf("  %-12s %8.3g %14s %14s %-22s %7s %7s %7.1f %6.0f  %s\n",
           ddh_model_component_name(m, u->cylinder), u->speed, a, b, pair, acc[0], acc[1],
           r->torque, RPM(p->speed), r->verdict);
  }
  bool star = false;
  for (int k = 0; k < s->nunits; k++) {
    star |= !s->unit[k].has_unit;
  }
  if (star) {
    printf("  (* no DDH unit in the model: the bands of --a-band and --b-band)\n");
  }
  if (s->nmotors > 0) {
    printf("electric motors over the cycle:\n");
    printf("  %-14s %10s %10s %10s %10s %9s %9s  %s\n", "motor", "peak [Nm]", "RMS [Nm]",
           "max [Nm]", "rated", "peak rpm", "max rpm", "verdict");
  }
  for (int k = 0; k < s->nmotors; k++) {
    const ddh_size_motor *mm = &s->motor[k];
    printf("  %-14s %10.1f %10.1f %10.1f %10.1f %9.0f %9.0f  %s\n",
           ddh_model_component_name(m, mm->run.motor), mm->run.peak_torque, mm->run.rms_torque,
           mm->max_torque, mm->rated_torque, RPM(mm->run.peak_speed), RPM(mm->max_speed),
           mm->ok ? "ok" : "beyond its ratings");
  }
  if (s->nmotors > 0) {
    printf("the motors' draw from the DC bus: %.1f kJ per cycle, mean %.2f kW, peak %.2f kW; "
           "buffer %.1f kJ\n",
           1e-3 * s->demand, 1e-3 * s->demand_mean, 1e-3 * s->demand_peak, 1e-3 * s->buffer);
    printf("for a shift: %.1f kWh", s->shift_energy / 3.6e6);
  }
  if (s->nmotors > 0 && s->bus_voltage > 0) {
    printf("; a battery of %.3g A h at %.0f V (%.0f %% of it used), %.3g A at the peak;\n"
           "  or a genset of %.1f kW (the mean) with a %.3g-F supercapacitor (%.0f .. %.0f V)",
           s->battery_capacity / 3600, s->bus_voltage, 100 * o->soc_window,
           s->battery_peak_current, 1e-3 * s->demand_mean, s->supercap,
           o->v_low * s->bus_voltage, s->bus_voltage);
  }
  if (s->nmotors > 0) {
    printf("\n");
  }
  if (s->fuel_shift > 0) {
    printf("the engines' fuel for a shift: %.1f L\n", 1e3 * s->fuel_shift);
  }
  printf("verdict: %s\n", s->ok ? "ok" : "something is beyond its ratings (above)");
  return s->ok ? 0 : 3;
}

int cmd_size(int argc, char **argv) {
  cli_model_opts mo = {0};
  bool machine = false;
  ddh_size_machine_opts mopt = {.shift = 8 * 3600.0, .soc_window = 0.8, .v_low = 0.5};
  const char *catalog = DDH_DATA_DIR "/pumps.yaml";
  ddh_size_opts o = {.speed = NAN, .a_lo = 0.18e6, .a_hi = 0.38e6, .b_lo = 0.93e6, .b_hi = 1.0e6,
                     .index = 1.4, .eta_hm = NAN};
  int top = 5;
  bool json = false;
  for (int i = 1; i < argc; i++) {
    const char *v;
    int rc = -1;
    ddh_error err = {0};
    if (cli_take_common(argc, argv, &i, &mo, "size", help, &rc)) {
      if (rc >= 0) {
        return rc;
      }
      continue;
    }
    if (strcmp(argv[i], "--json") == 0) {
      json = true;
    } else if (strcmp(argv[i], "--machine") == 0) {
      machine = true;
    } else if ((v = cli_value(argc, argv, &i, "--shift"))) {
      if (ddh_parse_quantity(v, "s", &mopt.shift, &err) || !(mopt.shift > 0)) {
        return cli_usage_error("size", "--shift %s: expected a positive time, e.g. 8h", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--battery-window"))) {
      if (ddh_parse_quantity(v, "1", &mopt.soc_window, &err) ||
          !(mopt.soc_window > 0 && mopt.soc_window <= 1)) {
        return cli_usage_error("size", "--battery-window %s: expected (0, 100] %%, e.g. 80%%", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--supercap-low"))) {
      if (ddh_parse_quantity(v, "1", &mopt.v_low, &err) || !(mopt.v_low >= 0 && mopt.v_low < 1)) {
        return cli_usage_error("size", "--supercap-low %s: expected [0, 1)", v);
      }
    } else if (strcmp(argv[i], "--same-series") == 0) {
      o.same_series = 1;
    } else if ((v = cli_value(argc, argv, &i, "--speed"))) {
      if (ddh_parse_quantity(v, "m/s", &o.speed, &err)) {
        return cli_usage_error("size", "--speed %s", err.msg);
      }
      if (!(o.speed > 0)) {
        return cli_usage_error("size", "--speed %s: expected a positive speed, e.g. 0.065m/s", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--catalog"))) {
      catalog = v;
    } else if ((v = cli_value(argc, argv, &i, "--cylinder"))) {
      o.cylinder = v;
    } else if ((v = cli_value(argc, argv, &i, "--a-band"))) {
      if (band(v, &o.a_lo, &o.a_hi)) {
        return cli_usage_error("size", "--a-band %s: expected LO:HI pressures, LO < HI", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--b-band"))) {
      if (band(v, &o.b_lo, &o.b_hi)) {
        return cli_usage_error("size", "--b-band %s: expected LO:HI pressures, LO < HI", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--polytropic"))) {
      o.index = atof(v);
      if (!(o.index >= 1 && o.index <= 2)) {
        return cli_usage_error("size", "--polytropic %s: expected 1..2", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--efficiency"))) {
      o.eta_hm = atof(v);
      if (!(o.eta_hm > 0 && o.eta_hm <= 1)) {
        return cli_usage_error("size", "--efficiency %s: expected (0, 1]", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--top"))) {
      top = atoi(v);
      if (top < 1 || top > DDH_SIZE_PAIRS) {
        return cli_usage_error("size", "--top %s: expected 1..%d", v, DDH_SIZE_PAIRS);
      }
    } else {
      return cli_usage_error("size", "unknown or incomplete option \"%s\"", argv[i]);
    }
  }
  if (!mo.model || (isnan(o.speed) && !machine)) {
    return cli_usage_error("size", "needs MODEL and --speed (or --machine)");
  }
  if (machine && (!isnan(o.speed) || o.cylinder)) {
    return cli_usage_error("size", "--machine sizes every cylinder at its cycle's speed: "
                                   "without --speed and --cylinder");
  }
  ddh_error err = {0};
  ddh_catalog_pump *cat = NULL;
  int ncat = 0;
  if (ddh_catalog_load(catalog, &cat, &ncat, &err)) {
    return cli_fail(&err);
  }
  ddh_model *m = cli_load(&mo);
  if (!m) {
    free(cat);
    return 1;
  }
  if (machine) {
    ddh_size_machine s;
    mopt.a_lo = o.a_lo;
    mopt.a_hi = o.a_hi;
    mopt.b_lo = o.b_lo;
    mopt.b_hi = o.b_hi;
    mopt.index = o.index;
    mopt.eta_hm = o.eta_hm;
    mopt.same_series = o.same_series;
    int rc = ddh_size_machine_run(m, cat, ncat, &mopt, &s, &err)
                 ? cli_fail(&err)
                 : print_machine(&mo, m, cat, &s, &mopt, json);
    ddh_size_machine_free(&s);
    ddh_model_free(m);
    free(cat);
    return rc;
  }
  ddh_size_result r;
  int rc = 0;
  if (ddh_size(m, cat, ncat, &o, &r, &err)) {
    rc = cli_fail(&err);
  } else if (json) {
    printf("{\"model\": \"%s\", \"cylinder\": \"%s\", \"R_A\": %.10g, \"load_force_N\": %.10g, "
           "\"pairs\": [",
           mo.model, ddh_model_component_name(m, r.cylinder), r.ra, r.load_force);
    int n = r.npairs < top ? r.npairs : top;
    for (int i = 0; i < n; i++) {
      const ddh_size_pair *p = &r.pair[i];
      printf("%s{\"p1\": \"%s\", \"p2\": \"%s\", \"R_Q\": %.10g, \"mismatch\": %.10g, "
             "\"speed_rpm\": %.6g, \"speed_ok\": %s}",
             i ? ", " : "", cat[p->p1].name, cat[p->p2].name, p->rq, p->mismatch,
             p->speed * 30 / 3.14159265358979323846, p->speed_ok ? "true" : "false");
    }
    printf("], \"p_cap_Pa\": %.10g, \"torque_Nm\": %.10g, \"motor_speed_rpm\": %.6g, "
           "\"accumulator_b\": {\"stroke_volume_m3\": %.10g, \"volume_m3\": %.10g, "
           "\"standard_m3\": %.6g, \"precharge_Pa\": %.10g}, \"accumulator_a\": "
           "{\"stroke_volume_m3\": %.10g, \"volume_m3\": %.10g, \"standard_m3\": %.6g, "
           "\"precharge_Pa\": %.10g}, \"ok\": %s, \"verdict\": \"%s\"}\n",
           r.p_cap, r.torque, r.motor_speed * 30 / 3.14159265358979323846, r.dv_b,
           r.acc_b_volume, ddh_standard_accumulator(r.acc_b_volume), r.acc_b_precharge, r.dv_a,
           r.acc_a_volume, ddh_standard_accumulator(r.acc_a_volume), r.acc_a_precharge,
           r.ok ? "true" : "false", r.verdict);
  } else {
    printf("%s, %s: A1 = %.4g cm2, A3 = %.4g cm2, R_A = %.4f, stroke %.4g m, load up to %.4g "
           "N\n",
           mo.model, ddh_model_component_name(m, r.cylinder), 1e4 * r.a1, 1e4 * r.a3, r.ra,
           r.stroke, r.load_force);
    printf("pump pairs on one shaft (%s), for %.4g m/s:\n", catalog, o.speed);
    printf("  %-3s %-12s %-12s %8s %9s %9s  %s\n", "", "P1 (cap)", "P2 (rod)", "R_Q", "|dR|",
           "rpm", "speed range");
    int n = r.npairs < top ? r.npairs : top;
    for (int i = 0; i < n; i++) {
      const ddh_size_pair *p = &r.pair[i];
      printf("  %-3d %-12s %-12s %8.4f %9.4f %9.0f  %s\n", i + 1, cat[p->p1].name,
             cat[p->p2].name, p->rq, p->mismatch, p->speed * 30 / 3.14159265358979323846,
             p->speed_ok ? "ok" : "outside");
    }
    printf("with pair 1:\n");
    printf("  rod side: %.1f cm3 over the stroke -> accumulator B %.3g L (standard %.3g L), "
           "precharge %.3g MPa, band %.3g-%.3g MPa\n",
           1e6 * r.dv_b, 1e3 * r.acc_b_volume, 1e3 * ddh_standard_accumulator(r.acc_b_volume),
           1e-6 * r.acc_b_precharge, 1e-6 * o.b_lo, 1e-6 * o.b_hi);
    printf("  line A:   %.1f cm3 over the stroke -> accumulator A %.3g L (standard %.3g L), "
           "precharge %.3g MPa, band %.3g-%.3g MPa\n",
           1e6 * r.dv_a, 1e3 * r.acc_a_volume, 1e3 * ddh_standard_accumulator(r.acc_a_volume),
           1e-6 * r.acc_a_precharge, 1e-6 * o.a_lo, 1e-6 * o.a_hi);
    printf("  lifting: %.3g MPa on the piston side, %.3g N m at %.0f rpm (motor: rated %.3g, "
           "peak %.3g N m, max %.0f rpm)\n",
           1e-6 * r.p_cap, r.torque, r.motor_speed * 30 / 3.14159265358979323846, r.rated_torque,
           r.max_torque, r.max_speed * 30 / 3.14159265358979323846);
    printf("verdict: %s\n", r.verdict);
  }
  if (!rc && !r.ok) {
    rc = 3; /* the design does not meet the requirement: scripts can tell */
  }
  ddh_model_free(m);
  free(cat);
  return rc;
}

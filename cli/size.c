/* size.c - `ddh size MODEL --speed V`: the DDH design assistant (pump pair, accumulators,
 * motor check) for the model's cylinder, load and motor, from a pump catalog. */
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef DDH_DATA_DIR
#define DDH_DATA_DIR "data"
#endif

static const char help[] =
    "usage: ddh size MODEL --speed V [options]\n\n"
    "A DDH design assistant for the model's cylinder, load and motor: R_A, the pump pairs on\n"
    "one shaft ranked by |R_Q - R_A| (within their speed ranges first), the accumulators\n"
    "that hold the stroke's volume balance within pressure bands (polytropic, precharge\n"
    "0.9 x the band's low end), the lifting pressure, torque and speed against the pumps'\n"
    "and the motor's limits, and a verdict.\n\n"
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
    "  --set NAME.KEY=VALUE, --json\n";

static int band(const char *text, double *lo, double *hi) {
  char a[64], b[64];
  ddh_error err = {0};
  if (sscanf(text, "%63[^:]:%63s", a, b) != 2 || ddh_parse_quantity(a, "Pa", lo, &err) ||
      ddh_parse_quantity(b, "Pa", hi, &err) || !(*hi > *lo)) {
    return 1;
  }
  return 0;
}

int cmd_size(int argc, char **argv) {
  cli_model_opts mo = {0};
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
  if (!mo.model || isnan(o.speed)) {
    return cli_usage_error("size", "needs MODEL and --speed");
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

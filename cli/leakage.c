/* leakage.c - `ddh leakage MODEL`: where to connect the pumps' external leakage lines.
 * The paper's volume balances for Cases I-IV (and their sweep over the volumetric
 * efficiency, its Figure 8), and with --simulate each case run with its drains re-routed. */
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char help[] =
    "usage: ddh leakage MODEL [options]\n\n"
    "Where to connect the pumps' external leakage lines of a two-pump DDH (the paper's\n"
    "Cases I-IV: drains of P1 and P2 to line A or to the rod-side line B).\n\n"
    "options:\n"
    "  --eta E               volumetric efficiency of the balances (default 0.9)\n"
    "  --sweep A:B:STEP      the cycle balance for eta from A to B (the paper's Figure 8)\n"
    "  --simulate            also run each case over the model's scenario and check each\n"
    "                        drain line against the pump's limits (drain_limit continuous,\n"
    "                        on the time average; drain_limit_short on the peak)\n"
    "  --cycles N            repeat the scenario N times (default 5: enough to see whether\n"
    "                        lines A and B settle from cycle to cycle), 1..50\n"
    "  --max-over S          longest stretch a drain may stay above its continuous limit\n"
    "                        (default 5 s, the drive monitor's allowance)\n"
    "  --cylinder NAME       a machine's DDH unit: the one that moves this cylinder (needed\n"
    "                        where the model has several; only its drains are re-routed)\n"
    "  --set NAME.KEY=VALUE  override a parameter (repeatable)\n"
    "  --json | --csv        machine-readable output instead of the text tables\n"
    "  --help                this text\n";

static const char *const drain_letter[2] = {"A", "B"};

/* cm3 for the tables, without printing rounding noise as "-0.00" */
static double cm3(double v) {
  v *= 1e6;
  return fabs(v) < 5e-9 ? 0.0 : v;
}

int cmd_leakage(int argc, char **argv) {
  const char *cylinder = NULL;
  cli_model_opts mo = {0};
  const char *eta_s = NULL, *sweep_s = NULL;
  bool simulate = false, json = false, csv = false;
  int cycles = 5;
  double max_over = 5.0;
  for (int i = 1; i < argc; i++) {
    const char *v;
    int rc = -1;
    if (cli_take_common(argc, argv, &i, &mo, "leakage", help, &rc)) {
      if (rc >= 0) {
        return rc;
      }
      continue;
    }
    if (strcmp(argv[i], "--simulate") == 0) {
      simulate = true;
    } else if (strcmp(argv[i], "--json") == 0) {
      json = true;
    } else if (strcmp(argv[i], "--csv") == 0) {
      csv = true;
    } else if ((v = cli_value(argc, argv, &i, "--eta"))) {
      eta_s = v;
    } else if ((v = cli_value(argc, argv, &i, "--sweep"))) {
      sweep_s = v;
    } else if ((v = cli_value(argc, argv, &i, "--cycles"))) {
      char *end = NULL;
      long n = strtol(v, &end, 10);
      if (end == v || *end || n < 1 || n > DDH_LEAKAGE_MAX_CYCLES) {
        return cli_usage_error("leakage", "--cycles %s: expected a whole number 1..%d", v,
                               DDH_LEAKAGE_MAX_CYCLES);
      }
      cycles = (int)n;
    } else if ((v = cli_value(argc, argv, &i, "--cylinder"))) {
      cylinder = v;
    } else if ((v = cli_value(argc, argv, &i, "--max-over"))) {
      ddh_error e2 = {0};
      if (ddh_parse_quantity(v, "s", &max_over, &e2) || !(max_over > 0)) {
        return cli_usage_error("leakage", "--max-over %s: expected a positive time, e.g. 5s", v);
      }
    } else {
      return cli_usage_error("leakage", "unknown or incomplete option \"%s\"", argv[i]);
    }
  }
  if (!mo.model) {
    return cli_usage_error("leakage", "missing MODEL file");
  }
  if (json && csv) {
    return cli_usage_error("leakage", "--json or --csv, not both");
  }
  ddh_error err = {0};
  double eta = 0.9;
  if (eta_s && (ddh_parse_quantity(eta_s, "", &eta, &err) || !(eta > 0 && eta <= 1))) {
    return cli_usage_error("leakage", "--eta \"%s\": expected a number in (0, 1]", eta_s);
  }
  double s0 = 0, s1 = 0, ds = 0;
  int nsweep = 0;
  if (sweep_s) {
    char extra;
    if (sscanf(sweep_s, "%lf:%lf:%lf%c", &s0, &s1, &ds, &extra) != 3 || !(s0 > 0) ||
        !(s1 <= 1) || !(s1 >= s0) || !(ds > 0)) {
      return cli_usage_error("leakage", "--sweep \"%s\": expected A:B:STEP with 0 < A <= B <= 1",
                             sweep_s);
    }
    nsweep = (int)floor((s1 - s0) / ds + 1e-9) + 1;
    if (nsweep > 100000) {
      return cli_usage_error("leakage", "--sweep: at most 100000 points");
    }
  }
  ddh_model *m = cli_load(&mo);
  if (!m) {
    return 1;
  }
  ddh_ddh_topology t;
  if (ddh_ddh_find_cylinder(m, cylinder, &t, &err)) {
    ddh_model_free(m);
    return cli_fail(&err);
  }
  const char *p1 = ddh_model_component_name(m, t.p1), *p2 = ddh_model_component_name(m, t.p2);
  const char *na = ddh_model_node_name(m, t.node_a), *nb = ddh_model_node_name(m, t.node_b);
  ddh_leakage_volumes v[DDH_LEAKAGE_CASES];
  for (int k = 0; k < DDH_LEAKAGE_CASES; k++) {
    v[k] = ddh_leakage_analytic(&t, k, eta);
  }
  ddh_leakage_run run[DDH_LEAKAGE_CASES];
  int rc = 0;
  for (int k = 0; simulate && k < DDH_LEAKAGE_CASES; k++) {
    if (ddh_leakage_simulate_unit(mo.model, mo.sets, mo.nsets, cylinder, k, cycles, max_over,
                                  &run[k], &err)) {
      ddh_model_free(m);
      return cli_fail(&err);
    }
  }
  if (json) {
    printf("{\n  \"model\": \"%s\",\n  \"geometry\": {\"cylinder\": \"%s\", \"stroke_m\": %.10g, "
           "\"A1_m2\": %.10g, \"R_A\": %.10g, \"R_Q\": %.10g, \"p1\": \"%s\", \"p2\": \"%s\", "
           "\"line_a\": \"%s\", \"line_b\": \"%s\"},\n  \"eta_v\": %.10g,\n  \"cases\": [",
           mo.model, ddh_model_component_name(m, t.cylinder), t.stroke, t.a1, t.ra, t.rq, p1, p2,
           na, nb, eta);
    for (int k = 0; k < DDH_LEAKAGE_CASES; k++) {
      printf("%s\n    {\"case\": \"%s\", \"drains\": {\"%s\": \"%s\", \"%s\": \"%s\"}, "
             "\"dV_up_m3\": %.10g, \"dV_down_m3\": %.10g, \"dV_total_m3\": %.10g",
             k ? "," : "", ddh_leakage_case_name[k], p1,
             ddh_leakage_case_drain[k][0] ? nb : na, p2, ddh_leakage_case_drain[k][1] ? nb : na,
             v[k].up, v[k].down, v[k].total);
      if (simulate) {
        const ddh_leakage_run *r = &run[k];
        printf(",\n     \"simulated\": {\"pumps\": {");
        for (int i = 0; i < 2; i++) {
          const ddh_leakage_pump *p = &r->pump[i];
          printf("%s\"%s\": {\"drain_peak_Pa\": %.10g, \"drain_mean_Pa\": %.10g, "
                 "\"time_above_limit_s\": %.10g, \"longest_above_limit_s\": %.10g, "
                 "\"time_above_short_limit_s\": %.10g, "
                 "\"limit_Pa\": %.10g, \"short_limit_Pa\": %.10g}",
                 i ? ", " : "", i ? p2 : p1, p->p_peak, p->p_mean, p->t_above,
                 p->t_above_longest, p->t_above_short, p->limit, p->limit_short);
        }
        printf("}, \"cycles\": %d, \"drift_per_cycle_Pa\": {\"%s\": [", r->cycles, na);
        for (int c = 0; c < r->cycles; c++) {
          printf("%s%.10g", c ? ", " : "", r->drift_a_cycle[c]);
        }
        printf("], \"%s\": [", nb);
        for (int c = 0; c < r->cycles; c++) {
          printf("%s%.10g", c ? ", " : "", r->drift_b_cycle[c]);
        }
        printf("]}, \"cycle_stable\": %s",
               r->stable < 0 ? "null" : (r->stable ? "true" : "false"));
        printf(", \"drift_Pa\": {\"%s\": %.10g, \"%s\": %.10g}, \"dV_up_m3\": %.10g, "
               "\"dV_down_m3\": %.10g, \"stroke_up_m\": %.10g, \"stroke_down_m\": %.10g, "
               "\"verdict\": \"%s\", \"reason\": \"%s\"}",
               na, r->drift_a, nb, r->drift_b, r->dv_up, r->dv_down, r->stroke_up,
               r->stroke_down, r->ok ? "ok" : "fails", r->reason);
      }
      printf("}");
    }
    printf("\n  ]");
    if (nsweep) {
      printf(",\n  \"sweep\": [");
      for (int i = 0; i < nsweep; i++) {
        double e = s0 + i * ds;
        printf("%s\n    {\"eta_v\": %.6g", i ? "," : "", e);
        for (int k = 0; k < DDH_LEAKAGE_CASES; k++) {
          printf(", \"%s\": %.10g", ddh_leakage_case_name[k], ddh_leakage_analytic(&t, k, e).total);
        }
        printf("}");
      }
      printf("\n  ]");
    }
    printf("\n}\n");
  } else if (csv) {
    if (nsweep) {
      printf("eta_v,case_I_m3,case_II_m3,case_III_m3,case_IV_m3\n");
      for (int i = 0; i < nsweep; i++) {
        double e = s0 + i * ds;
        printf("%.6g", e);
        for (int k = 0; k < DDH_LEAKAGE_CASES; k++) {
          printf(",%.10g", ddh_leakage_analytic(&t, k, e).total);
        }
        printf("\n");
      }
    } else {
      printf("case,drain_%s,drain_%s,dV_up_m3,dV_down_m3,dV_total_m3%s\n", p1, p2,
             simulate ? ",p1_drain_peak_Pa,p1_drain_mean_Pa,p2_drain_peak_Pa,p2_drain_mean_Pa,"
                        "drift_a_Pa,drift_b_Pa,sim_dV_up_m3,sim_dV_down_m3,verdict"
                      : "");
      for (int k = 0; k < DDH_LEAKAGE_CASES; k++) {
        printf("%s,%s,%s,%.10g,%.10g,%.10g", ddh_leakage_case_name[k],
               ddh_leakage_case_drain[k][0] ? nb : na, ddh_leakage_case_drain[k][1] ? nb : na,
               v[k].up, v[k].down, v[k].total);
        if (simulate) {
          const ddh_leakage_run *r = &run[k];
          printf(",%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%s", r->pump[0].p_peak,
                 r->pump[0].p_mean, r->pump[1].p_peak, r->pump[1].p_mean, r->drift_a,
                 r->drift_b, r->dv_up, r->dv_down, r->ok ? "ok" : "fails");
        }
        printf("\n");
      }
    }
  } else {
    printf("%s, %s: l = %.4g m, A1 = %.4g cm2, R_A = %.4f, R_Q = %.4f\n", mo.model,
           ddh_model_component_name(m, t.cylinder), t.stroke, t.a1 * 1e4, t.ra, t.rq);
    printf("P1 = %s (line A %s <-> cap side), P2 = %s (rod side %s <-> line A)\n\n", p1, na, p2,
           nb);
    printf("oil gained by line B over a full-stroke lift and lowering, eta_v = %.3g "
           "(paper eqs 14-25) [cm3]\n",
           eta);
    printf("  case  drains P1,P2      lift     lower     cycle\n");
    for (int k = 0; k < DDH_LEAKAGE_CASES; k++) {
      printf("  %-4s  %s, %s          %8.2f  %8.2f  %8.2f\n", ddh_leakage_case_name[k],
             drain_letter[ddh_leakage_case_drain[k][0]],
             drain_letter[ddh_leakage_case_drain[k][1]], cm3(v[k].up), cm3(v[k].down),
             cm3(v[k].total));
    }
    if (nsweep) {
      printf("\ncycle balance against volumetric efficiency (Figure 8) [cm3]\n");
      printf("  eta_v      I        II       III      IV\n");
      for (int i = 0; i < nsweep; i++) {
        double e = s0 + i * ds;
        printf("  %5.3f", e);
        for (int k = 0; k < DDH_LEAKAGE_CASES; k++) {
          printf(" %8.2f", cm3(ddh_leakage_analytic(&t, k, e).total));
        }
        printf("\n");
      }
    }
    if (simulate) {
      printf("\nsimulated over the scenario: drain-line pressure above ambient [MPa]\n");
      printf("  case  %-8s peak   mean  >limit   %-8s peak   mean  >limit   drift A  drift B  "
             "verdict\n",
             p1, p2);
      for (int k = 0; k < DDH_LEAKAGE_CASES; k++) {
        const ddh_leakage_run *r = &run[k];
        printf("  %-4s  %-8s %5.3f  %5.3f  %5.1f s   %-8s %5.3f  %5.3f  %5.1f s  %+7.3f  %+7.3f  "
               "%s\n",
               ddh_leakage_case_name[k], ddh_leakage_case_drain[k][0] ? nb : na,
               1e-6 * r->pump[0].p_peak, 1e-6 * r->pump[0].p_mean, r->pump[0].t_above,
               ddh_leakage_case_drain[k][1] ? nb : na, 1e-6 * r->pump[1].p_peak,
               1e-6 * r->pump[1].p_mean, r->pump[1].t_above, 1e-6 * r->drift_a,
               1e-6 * r->drift_b, r->ok ? "ok" : "fails");
      }
      printf("  limits (gauge): continuous %.3g MPa on the mean and at most %.3g s in one stretch "
             "above it, short-term %.3g MPa on the peak\n",
             1e-6 * run[0].pump[0].limit, max_over, 1e-6 * run[0].pump[0].limit_short);
      printf("\ndurable operation over %d cycle%s: longest stretch above the continuous limit, "
             "drift of lines A and B per cycle (first -> last) [MPa]\n",
             cycles, cycles == 1 ? "" : "s");
      for (int k = 0; k < DDH_LEAKAGE_CASES; k++) {
        const ddh_leakage_run *r = &run[k];
        int c = r->cycles - 1;
        printf("  %-4s  %s %5.2f s  %s %5.2f s   A %+7.4f -> %+7.4f   B %+7.4f -> %+7.4f   %s\n",
               ddh_leakage_case_name[k], p1, r->pump[0].t_above_longest, p2,
               r->pump[1].t_above_longest, 1e-6 * r->drift_a_cycle[0], 1e-6 * r->drift_a_cycle[c],
               1e-6 * r->drift_b_cycle[0], 1e-6 * r->drift_b_cycle[c],
               r->stable < 0 ? "one cycle: --cycles N to judge"
                             : (r->stable ? "cycle-stable" : "not cycle-stable: the lines climb"));
      }
      printf("  (with the laminar pump model P2's drain flow always comes from one of its own\n"
             "  ports, so Cases I/IV and II/III differ only in which node is judged)\n");
      for (int k = 0; k < DDH_LEAKAGE_CASES; k++) {
        if (!run[k].ok) {
          printf("  case %s: %s\n", ddh_leakage_case_name[k], run[k].reason);
        }
      }
    }
  }
  ddh_model_free(m);
  return rc;
}

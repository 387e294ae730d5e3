/* thermal.c - `ddh thermal MODEL`: the duty cycle's thermal equilibrium (docs/thermal.md):
 * the scenario repeated until the model's thermal nodes settle; the equilibrium
 * temperatures, the time to reach them, the mean loss power and the cooling power that
 * holds the oil under a limit; the temperatures over time as a figure. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char help[] =
    "usage: ddh thermal MODEL [--set NAME.KEY=VALUE]... [--cycles N] [--hours H] [--rate 1K/h]\n"
    "                         [--limit 60degC] [--plot temps.png] [--json]\n\n"
    "Repeat the model's scenario until the temperatures of its thermal nodes settle (none\n"
    "changing faster than --rate over ten minutes of duty), or --cycles (default 2000) or\n"
    "--hours run out; then print each thermal node's equilibrium (with what is left of its\n"
    "rise), the time it took to cover 95 % of its rise, the mean loss power, and the cooling\n"
    "power that would hold the oil (the thermal node its lines name) under --limit.\n"
    "A model without a thermal network (no thermal node) gets a lumped one: all its oil one\n"
    "node at --ambient through --conductance, heated by the hydraulic side's losses (pumps,\n"
    "cylinders, valves, accumulators); each P(T) is one cycle run with the oil at T, and the\n"
    "equilibrium solves T = T_a + P(T)/G (quasi-static: the cycle is short against C/G).\n\n"
    "options:\n"
    "  --cycles N      at most N cycles (default 2000)\n"
    "  --hours H       at most H hours of simulated duty (e.g. 8h, 30min)\n"
    "  --rate R        settled below this change (default 1 K/h: machine standards allow 2)\n"
    "  --limit T       the oil's limit for the cooling power (default 60 degC)\n"
    "  --ambient T     lumped network: the air's temperature (default 20 degC)\n"
    "  --conductance G lumped network: oil to air (default 3 W/K, natural convection from\n"
    "                  about 0.4 m2 of a compact unit)\n"
    "  --heat-capacity C  lumped network: the oil's and what warms with it (default: the\n"
    "                  oil's mass times its specific heat)\n"
    "  --plot FILE     the temperatures over time (PNG, SVG or PDF)\n"
    "  --json          machine-readable result\n";

static double degc(double k) { return k - 273.15; }

static int plot(const char *path, const char *model, const ddh_thermal_result *r,
                ddh_error *err) {
  int n = r->cycles + 1, nl = r->nnodes < DDH_PLOT_LINES ? r->nnodes : DDH_PLOT_LINES;
  double *t = malloc((size_t)n * sizeof *t), *y = malloc((size_t)n * (size_t)nl * sizeof *y);
  if (!t || !y) {
    free(t);
    free(y);
    snprintf(err->msg, sizeof err->msg, "out of memory");
    return 1;
  }
  ddh_plot_panel p = {.ylabel = "temperature [degC]", .nlines = nl};
  for (int c = 0; c < n; c++) {
    t[c] = c * r->cycle / 3600.0;
  }
  for (int j = 0; j < nl; j++) {
    for (int c = 0; c < n; c++) {
      y[(size_t)j * (size_t)n + (size_t)c] = degc(r->trace[(size_t)c * (size_t)r->nnodes + (size_t)j]);
    }
    p.line[j] = (ddh_plot_line){t, y + (size_t)j * (size_t)n, n, r->node[j].name, 0};
  }
  char title[300];
  snprintf(title, sizeof title,
           r->method ? "%s: the lumped oil's temperature, first-order approach"
                     : "%s: temperatures at the end of each cycle",
           model);
  ddh_status st = ddh_plot_panels(path, title, "time [h]", &p, 1, 900, 450, err);
  free(t);
  free(y);
  return st != DDH_OK;
}

int cmd_thermal(int argc, char **argv) {
  cli_model_opts mo = {0};
  ddh_thermal_opts o = {.max_cycles = 2000, .max_time = 0, .rate = 1.0 / 3600.0, .limit = 333.15};
  const char *plot_path = NULL;
  bool json = false;
  ddh_error err = {0};
  for (int i = 1; i < argc; i++) {
    const char *v;
    int rc = -1;
    if (cli_take_common(argc, argv, &i, &mo, "thermal", help, &rc)) {
      if (rc >= 0) {
        return rc;
      }
      continue;
    }
    if (strcmp(argv[i], "--json") == 0) {
      json = true;
    } else if ((v = cli_value(argc, argv, &i, "--cycles"))) {
      char *end = NULL;
      long n = strtol(v, &end, 10);
      if (!end || *end || n < 1 || n > 100000) {
        return cli_usage_error("thermal", "--cycles %s: a whole number from 1 to 100000", v);
      }
      o.max_cycles = (int)n;
    } else if ((v = cli_value(argc, argv, &i, "--hours"))) {
      if (ddh_parse_quantity(v, "s", &o.max_time, &err) || !(o.max_time > 0)) {
        return cli_usage_error("thermal", "--hours %s: a duration above 0, e.g. 8h", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--rate"))) {
      if (ddh_parse_quantity(v, "K/s", &o.rate, &err) || !(o.rate > 0)) {
        return cli_usage_error("thermal", "--rate %s: a rate of change above 0, e.g. 1K/h", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--limit"))) {
      if (ddh_parse_quantity(v, "K", &o.limit, &err) || !(o.limit > 0)) {
        return cli_usage_error("thermal", "--limit %s: a temperature, e.g. 60degC", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--ambient"))) {
      if (ddh_parse_quantity(v, "K", &o.ambient, &err) || !(o.ambient > 0)) {
        return cli_usage_error("thermal", "--ambient %s: a temperature, e.g. 20degC", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--conductance"))) {
      if (ddh_parse_quantity(v, "W/K", &o.conductance, &err) || !(o.conductance > 0)) {
        return cli_usage_error("thermal", "--conductance %s: a conductance above 0, e.g. 3W/K", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--heat-capacity"))) {
      if (ddh_parse_quantity(v, "J/K", &o.heat_capacity, &err) || !(o.heat_capacity > 0)) {
        return cli_usage_error("thermal", "--heat-capacity %s: above 0, e.g. 8kJ/K", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--plot"))) {
      plot_path = v;
    } else if (argv[i][0] == '-') {
      return cli_usage_error("thermal", "unknown option \"%s\"", argv[i]);
    } else if (!mo.model) {
      mo.model = argv[i];
    } else {
      return cli_usage_error("thermal", "one MODEL only (\"%s\")", argv[i]);
    }
  }
  if (!mo.model) {
    return cli_usage_error("thermal", "missing MODEL file");
  }
  if (plot_path && (!ddh_plot_format(plot_path) || cli_check_output("thermal", plot_path, mo.model, NULL))) {
    return plot_path && !ddh_plot_format(plot_path)
               ? cli_usage_error("thermal", "--plot %s: a .png, .svg or .pdf file", plot_path)
               : 2;
  }
  ddh_thermal_result r;
  if (ddh_thermal_simulate(mo.model, mo.sets, mo.nsets, &o, &r, &err)) {
    return cli_fail(&err);
  }
  int rc = 0;
  if (plot_path && plot(plot_path, mo.model, &r, &err)) {
    rc = cli_fail(&err);
  }
  if (!rc && json) {
    printf("{\"model\": \"%s\", \"cycle_s\": %.10g, \"cycles\": %d, \"time_s\": %.10g, "
           "\"settled\": %s, \"ambient_K\": %.10g, \"loss_power_W\": %.10g, "
           "\"oil_heat_W\": %.10g, \"oil\": %s%s%s, \"limit_K\": %.10g, \"cooling_W\": %.10g, "
           "\"method\": \"%s\", \"runs\": %d, ",
           mo.model, r.cycle, r.cycles, r.time, r.settled ? "true" : "false", r.ambient,
           r.loss_power, r.oil_heat, r.oil >= 0 ? "\"" : "",
           r.oil >= 0 ? r.node[r.oil].name : "null", r.oil >= 0 ? "\"" : "", r.limit, r.cooling,
           r.method ? "lumped" : "transient", r.runs);
    if (r.method) {
      printf("\"conductance_W_K\": %.10g, \"heat_capacity_J_K\": %.10g, ", r.conductance,
             r.heat_capacity);
    }
    printf("\"nodes\": {");
    for (int j = 0; j < r.nnodes; j++) {
      char t95[32];
      snprintf(t95, sizeof t95, isnan(r.node[j].t95) ? "null" : "%.10g", r.node[j].t95);
      printf("%s\"%s\": {\"start_K\": %.10g, \"end_K\": %.10g, \"equilibrium_K\": %.10g, "
             "\"t95_s\": %s}",
             j ? ", " : "", r.node[j].name, r.node[j].t_start, r.node[j].t_end, r.node[j].t_eq,
             t95);
    }
    printf("}}\n");
  } else if (!rc) {
    if (r.method) {
      printf("%s: no thermal network; lumped: the oil (%.3g kJ/K) through %.3g W/K to %.2f C;\n"
             "  the equilibrium from %d cycle run%s with the oil held at a temperature%s,\n"
             "  its approach over %d cycles of %.4g s (%.3g h)%s\n",
             mo.model, 1e-3 * r.heat_capacity, r.conductance, degc(r.ambient), r.runs,
             r.runs == 1 ? "" : "s", r.runs == 1 ? " (a constant viscosity)" : "", r.cycles,
             r.cycle, r.time / 3600.0, r.settled ? ", settled" : ", not settled within the limit");
    } else {
      printf("%s: %d cycles of %.4g s (%.3g h)%s\n", mo.model, r.cycles, r.cycle,
             r.time / 3600.0, r.settled ? ", settled" : ", not settled within the limit");
    }
    printf("  %-16s %9s %9s %12s %12s\n", "thermal node", "start", "end", "equilibrium",
           "95 % after");
    for (int j = 0; j < r.nnodes; j++) {
      char t95[32];
      snprintf(t95, sizeof t95, isnan(r.node[j].t95) ? "-" : "%.3g h", r.node[j].t95 / 3600.0);
      printf("  %-16s %7.2f C %7.2f C %10.2f C %12s%s\n", r.node[j].name, degc(r.node[j].t_start),
             degc(r.node[j].t_end), degc(r.node[j].t_eq), t95, j == r.oil ? "  (the oil)" : "");
    }
    printf("  mean loss power %.1f W over the last cycle, %.1f W of it into the oil; ambient "
           "%.2f C\n",
           r.loss_power, r.oil_heat, degc(r.ambient));
    if (r.oil >= 0) {
      printf("  cooling to hold the oil at %.1f C: %.1f W%s\n", degc(r.limit), r.cooling,
             r.cooling > 0 ? "" : " (it stays below)");
    }
    if (plot_path) {
      printf("  wrote %s\n", plot_path);
    }
  }
  ddh_thermal_result_free(&r);
  return rc;
}

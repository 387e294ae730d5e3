/* simulate.c - `ddh simulate MODEL`: run the scenario, print a short summary (or JSON),
 * write the time series as CSV. */
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char help[] =
    "usage: ddh simulate MODEL [options]\n\n"
    "Run the model's scenario and print a summary: pressures, positions, energy ledger.\n\n"
    "options:\n"
    "  --set NAME.KEY=VALUE  override a parameter, with units (repeatable), e.g.\n"
    "                        --set payload.mass=200kg --set p1.drain=line_b\n"
    "                        --set scenario.duration=20s\n"
    "  --out FILE            write the time series as CSV (time_s + one column per output),\n"
    "                        or, when FILE ends in .mat, as a MATLAB MAT-file (one variable\n"
    "                        per output, the channels' names and units, the summary)\n"
    "  --every DT            output interval, e.g. 1ms (default: scenario.output_interval)\n"
    "  --rtol R              relative tolerance (default: solver.rtol, 1e-6)\n"
    "  --t-end T             stop earlier than scenario.duration (not later)\n"
    "  --json                print the summary as JSON instead of text\n"
    "  --quiet               print nothing but errors\n"
    "  --help                this text\n\n"
    "exit status: 0 ok, 1 model or run error, 2 usage error\n";

typedef struct run_ctx {
  ddh_csv *csv;
  ddh_mat *mat;
  int ncyl;
  int *pos;           /* every cylinder's position channel [ncyl] */
  double *pmin, *pmax; /* its range over the run [ncyl] */
  long rows;
  int io_failed;
} run_ctx;

static int on_sample(void *user, double t, const double *y, int ny) {
  (void)ny;
  run_ctx *r = user;
  for (int i = 0; i < r->ncyl; i++) {
    double v = y[r->pos[i]];
    r->pmin[i] = v < r->pmin[i] ? v : r->pmin[i];
    r->pmax[i] = v > r->pmax[i] ? v : r->pmax[i];
  }
  if ((r->csv && ddh_csv_row(r->csv, t, y)) || (r->mat && ddh_mat_row(r->mat, t, y))) {
    r->io_failed = 1;
    return 1;
  }
  r->rows++;
  return 0;
}

static void text_summary(FILE *so, const ddh_model *m, ddh_data *d, const run_ctx *r,
                         const char *out) {
  ddh_solver_stats s;
  ddh_solver_stats_get(d, &s);
  double dur = ddh_time(d);
  char step[48] = "";
  if (!isnan(s.fixed_step)) {
    snprintf(step, sizeof step, " of %.4g us", 1e6 * s.fixed_step);
  }
  fprintf(so, "  %.4g s simulated in %.3g ms (%.0fx real time), %ld %s steps%s, %ld RHS evaluations\n",
         dur, 1e3 * s.wall_s, s.wall_s > 0 ? dur / s.wall_s : 0.0, s.steps,
         ddh_method_name(s.method), step, s.rhs_evals + s.lin_rhs_evals);
  for (int i = 0; i < r->ncyl; i++) {
    const char *name = ddh_output_name(m, r->pos[i]);
    int len = (int)(strchr(name, '.') - name);
    fprintf(so, "  %.*s: position %.4f .. %.4f m\n", len, name, r->pmin[i], r->pmax[i]);
  }
  ddh_ctrl_status cs;
  for (int k = 0; k < ddh_drive_count(m); k++) {
    if (ddh_drive_status_get(m, d, k, &cs) != DDH_OK) {
      continue;
    }
    const char *dn = ddh_drive_name(m, k);
    if (cs.fault) {
      fprintf(so, "  %s: FAULT %s at %.4g s (position then %.4f m), safe state held\n", dn,
             cs.fault_name, cs.t_detect, cs.x_detect);
    } else {
      fprintf(so, "  %s: no fault\n", dn);
    }
    if (cs.homings > 0) {
      fprintf(so, "  sensorless: %d homing%s, last drift %+.2f mm\n", cs.homings,
             cs.homings == 1 ? "" : "s", 1e3 * cs.drift);
    }
    if (cs.balances > 0) {
      fprintf(so, "  balancing: %d run%s (low side back down to balance_to)\n", cs.balances,
             cs.balances == 1 ? "" : "s");
    }
    if (!isnan(cs.warmup_s)) {
      fprintf(so, "  warm-up: %.1f s from %.4g s, %.4g kJ, oil %.2f degC", cs.warmup_s,
              cs.warmup_start, 1e-3 * cs.warmup_J, cs.warmup_from_K - 273.15);
      if (isnan(cs.warmup_to_K)) {
        fprintf(so, ", still warming\n");
      } else {
        fprintf(so, " -> %.2f degC\n", cs.warmup_to_K - 273.15);
      }
    }
  }
  int ndc = 0, nhyd = 0;
  for (int i = 0; i < ddh_model_node_count(m); i++) {
    nhyd += strcmp(ddh_model_node_domain(m, i), "hydraulic") == 0;
  }
  if (nhyd > 0) {
    fprintf(so, "  %-14s %9s %9s %9s\n", "pressure", "min", "max", "final  [MPa, absolute]");
  }
  for (int i = 0; i < ddh_model_node_count(m); i++) {
    double pmin, pmax, pfin, cav;
    ddh_node_stats(m, d, i, &pmin, &pmax, &pfin, &cav);
    if (strcmp(ddh_model_node_domain(m, i), "hydraulic") != 0) {
      ndc++;
      continue;
    }
    double air = ddh_node_air_release_s(m, d, i);
    char note[96] = "";
    if (cav > 0) {
      snprintf(note, sizeof note, "  (cavitating %.3g s)", cav);
    } else if (air > 0) {
      snprintf(note, sizeof note, "  (below air release %.3g s)", air);
    }
    fprintf(so, "  %-14s %9.4f %9.4f %9.4f%s\n", ddh_model_node_name(m, i), pmin * 1e-6,
            pmax * 1e-6, pfin * 1e-6, note);
  }
  /* every datasheet rating exceeded: when, for how long, how far */
  for (int k = 0; k < ddh_rating_count(m); k++) {
    ddh_rating_stat rs;
    if (ddh_rating_get(m, d, k, &rs) == DDH_OK && rs.time_beyond > 0) {
      /* pressures in MPa, viscosities in cSt, anything else in SI */
      bool pa = strcmp(rs.unit, "Pa") == 0, nu = strcmp(rs.unit, "m2/s") == 0;
      double sc = pa ? 1e-6 : nu ? 1e6 : 1.0;
      const char *u = pa ? " MPa" : nu ? " cSt" : "";
      fprintf(so, "  RATING %s.%s %s %.4g%s for %.3g s from %.4g s (%s %.4g%s)\n", rs.component,
              rs.name, rs.above ? "exceeded: above" : "exceeded: below", sc * rs.limit, u,
              rs.time_beyond, rs.first, rs.above ? "highest" : "lowest", sc * rs.worst, u);
    }
  }
  /* the buses in V, the shafts in rpm, the thermal nodes in degC */
  static const char *const other[3][3] = {{"dc", "DC bus", "final  [V]"},
                                          {"rotational", "shaft", "final  [rpm]"},
                                          {"thermal", "temperature", "final  [degC]"}};
  for (int g = 0; ndc > 0 && g < 3; g++) {
    double k = g == 1 ? 30.0 / 3.14159265358979323846 : 1.0, off = g == 2 ? -273.15 : 0.0;
    for (int i = 0, head = 0; i < ddh_model_node_count(m); i++) {
      double vmin, vmax, vfin, cav;
      ddh_node_stats(m, d, i, &vmin, &vmax, &vfin, &cav);
      if (strcmp(ddh_model_node_domain(m, i), other[g][0]) != 0) {
        continue;
      }
      if (!head++) {
        fprintf(so, "  %-14s %9s %9s %9s\n", other[g][1], "min", "max", other[g][2]);
      }
      fprintf(so, "  %-14s %9.2f %9.2f %9.2f\n", ddh_model_node_name(m, i), k * vmin + off,
              k * vmax + off, k * vfin + off);
    }
  }
  ddh_energy e;
  if (ddh_energy_get(m, d, &e) == DDH_OK) {
    int ny = ddh_output_count(m);
    double *y = e.fuel != 0.0 ? malloc(((size_t)ny + 1) * sizeof *y) : NULL;
    bool have = y && ddh_outputs(m, d, y) == DDH_OK;
    for (int i = 0; have && i < ny; i++) { /* the engines' fuel in litres */
      const char *nm = ddh_output_name(m, i), *dot = strrchr(nm, '.');
      if (dot && strcmp(dot, ".fuel_volume_m3") == 0) {
        char mass[200];
        snprintf(mass, sizeof mass, "%.*s.fuel_mass_kg", (int)(dot - nm), nm);
        int k = ddh_output_index(m, mass);
        fprintf(so, "  %.*s: %.4g L of fuel (%.4g kg)\n", (int)(dot - nm), nm, 1e3 * y[i],
                k >= 0 ? y[k] : NAN);
      }
    }
    free(y);
    if (e.fuel != 0.0) {
      fprintf(so, "  energy [J]: fuel %.1f, electrical in %.1f, regenerated %.1f, shaft %.1f,\n"
              "              hydraulic %.1f, potential change %.1f, losses %.1f\n",
              e.fuel, e.electrical_in, e.regenerated, e.shaft, e.hydraulic, e.potential_change,
              e.losses);
    } else {
      fprintf(so, "  energy [J]: electrical in %.1f, regenerated %.1f, shaft %.1f, hydraulic %.1f,\n"
              "              potential change %.1f, losses %.1f\n",
              e.electrical_in, e.regenerated, e.shaft, e.hydraulic, e.potential_change, e.losses);
    }
    fprintf(so, "  losses [J]:");
    int col = 0;
    for (int i = 0; i < ddh_energy_item_count(m); i++) {
      if (strcmp(ddh_energy_item_kind(m, i), "loss") == 0) {
        double v = ddh_energy_item_value(m, d, i);
        if (fabs(v) < 0.05) {
          continue;
        }
        fprintf(so, "%s %s %.1f", col && col % 5 == 0 ? "\n             " : (col ? "," : ""),
               ddh_energy_item_name(m, i), v);
        col++;
      }
    }
    double supplied = e.electrical_in + e.fuel;
    fprintf(so, "\n  balance: residual %.3g J (%.2g %% of the %s input)\n", e.residual,
            supplied > 0 ? 100.0 * e.residual / supplied : 0.0,
            e.fuel != 0.0 ? "fuel and electrical" : "electrical");
  }
  if (out) {
    fprintf(so, "  wrote %s (%ld rows x %d columns)\n", out, r->rows, ddh_output_count(m) + 1);
  }
}

int cmd_simulate(int argc, char **argv) {
  cli_model_opts mo = {0};
  const char *out = NULL, *every = NULL, *rtol = NULL, *tend = NULL;
  bool json = false, quiet = false;
  for (int i = 1; i < argc; i++) {
    const char *v;
    int rc = -1;
    if (cli_take_common(argc, argv, &i, &mo, "simulate", help, &rc)) {
      if (rc >= 0) {
        return rc;
      }
      continue;
    }
    if (strcmp(argv[i], "--json") == 0) {
      json = true;
    } else if (strcmp(argv[i], "--quiet") == 0) {
      quiet = true;
    } else if ((v = cli_value(argc, argv, &i, "--out"))) {
      out = v;
    } else if ((v = cli_value(argc, argv, &i, "--every"))) {
      every = v;
    } else if ((v = cli_value(argc, argv, &i, "--rtol"))) {
      rtol = v;
    } else if ((v = cli_value(argc, argv, &i, "--t-end"))) {
      tend = v;
    } else {
      return cli_usage_error("simulate", "unknown or incomplete option \"%s\"", argv[i]);
    }
  }
  if (!mo.model) {
    return cli_usage_error("simulate", "missing MODEL file");
  }
  if (cli_check_output("simulate", out, mo.model, NULL)) {
    return 2;
  }
  ddh_run_opts ro = {0};
  ddh_error err = {0};
  if (every && ddh_parse_quantity(every, "s", &ro.every, &err)) {
    return cli_usage_error("simulate", "--every %s", err.msg);
  }
  if (tend && ddh_parse_quantity(tend, "s", &ro.t_end, &err)) {
    return cli_usage_error("simulate", "--t-end %s", err.msg);
  }
  if (rtol && (ddh_parse_quantity(rtol, "", &ro.rtol, &err) ||
               !(ro.rtol >= DDH_RTOL_MIN && ro.rtol <= DDH_RTOL_MAX))) {
    return cli_usage_error("simulate", "--rtol \"%s\": expected a number in [%g, %g] (as solver.rtol)",
                           rtol, DDH_RTOL_MIN, DDH_RTOL_MAX);
  }
  if ((every && !(ro.every > 0)) || (tend && !(ro.t_end > 0))) {
    return cli_usage_error("simulate", "--every and --t-end must be positive");
  }
  ddh_model *m = cli_load(&mo);
  if (!m) {
    return 1;
  }
  if (tend && ro.t_end > ddh_model_duration(m) * (1 + 1e-12)) {
    double dur = ddh_model_duration(m);
    ddh_model_free(m);
    return cli_usage_error("simulate",
                           "--t-end %s is after the scenario's end (%g s): it stops a run "
                           "earlier; for a longer run --set scenario.duration=%s",
                           tend, dur, tend);
  }
  ddh_data *d = NULL;
  if (ddh_data_create(m, &d, &err)) {
    ddh_model_free(m);
    return cli_fail(&err);
  }
  run_ctx r = {0};
  const int ny = ddh_output_count(m);
  r.pos = malloc(((size_t)ny + 1) * sizeof *r.pos);
  r.pmin = malloc(((size_t)ny + 1) * sizeof *r.pmin);
  r.pmax = malloc(((size_t)ny + 1) * sizeof *r.pmax);
  if (!r.pos || !r.pmin || !r.pmax) {
    free(r.pos);
    free(r.pmin);
    free(r.pmax);
    ddh_data_free(d);
    ddh_model_free(m);
    fprintf(stderr, "ddh: error: out of memory\n");
    return 1;
  }
  for (int i = 0; i < ny; i++) {
    const char *n = ddh_output_name(m, i);
    size_t l = strlen(n);
    if (l > 11 && strcmp(n + l - 11, ".position_m") == 0) {
      r.pos[r.ncyl] = i;
      r.pmin[r.ncyl] = INFINITY;
      r.pmax[r.ncyl] = -INFINITY;
      r.ncyl++;
    }
  }
  int rc = 0;
  size_t ol = out ? strlen(out) : 0;
  bool mat = ol > 4 && strcmp(out + ol - 4, ".mat") == 0;
  if (out && (mat ? ddh_mat_open(m, out, &r.mat, &err) : ddh_csv_open(m, out, &r.csv, &err))) {
    rc = cli_fail(&err);
  }
  if (!rc && ddh_simulate(m, d, &ro, on_sample, &r, &err)) {
    if (r.io_failed) {
      snprintf(err.msg, sizeof err.msg, "%s: writing the %s failed", out,
               mat ? "MAT-file (out of memory)" : "CSV");
    }
    rc = cli_fail(&err);
  }
  if (r.csv) {
    if (rc) {
      ddh_csv_abort(r.csv);
    } else if (ddh_csv_commit(r.csv, &err)) {
      rc = cli_fail(&err);
    }
  }
  if (r.mat) {
    if (rc) {
      ddh_mat_abort(r.mat);
    } else if (ddh_mat_commit(r.mat, d, &err)) {
      rc = cli_fail(&err);
    }
  }
  if (!rc && !quiet) {
    /* with the CSV on standard output (--out -), the summary goes to standard error */
    FILE *so = out && strcmp(out, "-") == 0 ? stderr : stdout;
    if (json) {
      ddh_summary_json(m, d, so);
    } else {
      const char *desc = ddh_model_description(m);
      fprintf(so, "%s%s%s", mo.model, desc[0] ? ": " : "", desc);
      /* the description is the file's: say what the overrides changed of it */
      for (int i = 0; i < mo.nsets; i++) {
        fprintf(so, "%s%s", i ? ", " : (desc[0] ? "\n  with --set " : " with --set "), mo.sets[i]);
      }
      fputc('\n', so);
      text_summary(so, m, d, &r, out);
    }
  }
  free(r.pos);
  free(r.pmin);
  free(r.pmax);
  ddh_data_free(d);
  ddh_model_free(m);
  return rc;
}

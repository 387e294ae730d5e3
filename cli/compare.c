/* compare.c - `ddh compare A.yaml B.yaml`: two machines on their work cycles, side by side
 * (docs/compare.md): the energy from their sources (fuel, battery), what B saves against
 * A, the losses by kind, the peak powers, and per actuator the work it took and returned
 * and how closely it followed its reference; a figure of the energy over the cycle. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char help[] =
    "usage: ddh compare A.yaml B.yaml [--set-a NAME.KEY=VALUE]... [--set-b ...]... [--rtol R]\n"
    "                   [--every DT] [--plot FILE] [--json]\n\n"
    "Run both models' scenarios (their work cycles) and print them side by side: the energy\n"
    "from each machine's sources (the fuel at its lower heating value and in litres, the\n"
    "electrical supplies net of what they took back, in kWh), what B saves against A in %,\n"
    "the same for what the prime movers and stores delivered to the machines (the energy\n"
    "from the sources less the engines' and the batteries' own losses),\n"
    "the largest power the sources gave over an output interval, the losses by kind, and per\n"
    "actuator (a cylinder or a swing, matched by name) the work it took and returned and its\n"
    "largest and RMS error against the reference its drive or operator follows.\n\n"
    "options:\n"
    "  --set-a, --set-b NAME.KEY=VALUE   an override of A or of B (repeatable)\n"
    "  --rtol R        relative tolerance of both runs (default: each model's)\n"
    "  --every DT      sample interval (default: each model's output interval)\n"
    "  --plot FILE     the energy from the sources over the cycle, both machines (PNG, SVG, PDF)\n"
    "  --json          machine-readable result\n\n"
    "exit status: 0 ok, 1 model or run error, 2 usage error\n";

typedef struct side {
  cli_model_opts mo;
  ddh_model *m;
  ddh_cycle c;
} side;

static double kj(double j) { return 1e-3 * j; }

/* the cylinder named like cylinder k of a, in b; -1 if none */
static int match(const side *a, int k, const side *b) {
  const char *nm = ddh_model_component_name(a->m, a->c.cyl[k].cylinder);
  for (int j = 0; j < b->c.ncyl; j++) {
    if (strcmp(nm, ddh_model_component_name(b->m, b->c.cyl[j].cylinder)) == 0) {
      return j;
    }
  }
  return -1;
}

/* where the side-by-side table goes: text on stdout, or the rows of an HTML table */
typedef struct sink {
  FILE *f;
  bool html;
} sink;

static void cell(const sink *o, const char *fmt, double v) {
  char buf[48];
  snprintf(buf, sizeof buf, fmt, v);
  if (o->html) {
    fprintf(o->f, "<td>%s</td>", isnan(v) ? "-" : buf);
  } else {
    fprintf(o->f, "  %18s", isnan(v) ? "-" : buf);
  }
}

static void row(const sink *o, const char *label, const char *fmt, double a, double b) {
  if (o->html) {
    fputs("<tr><td class=\"l\">", o->f);
    cli_html(o->f, label + strspn(label, " "));
    fputs("</td>", o->f);
  } else {
    fprintf(o->f, "  %-30s", label);
  }
  cell(o, fmt, a);
  cell(o, fmt, b);
  fputs(o->html ? "</tr>\n" : "\n", o->f);
}

/* a heading row (text: a line of its own) */
static void heading(const sink *o, const char *label) {
  if (o->html) {
    fprintf(o->f, "<tr><th class=\"l\" colspan=\"3\">%s</th></tr>\n", label);
  } else {
    fprintf(o->f, "  %s\n", label);
  }
}

/* what B saves against A, of the energy from the sources or (delivered) of what the
 * prime movers and stores delivered to the machines */
static double saving(const side *s) {
  double a = s[0].c.source, b = s[1].c.source;
  return a > 0 ? 100.0 * (a - b) / a : NAN;
}
static double saving_delivered(const side *s) {
  double a = s[0].c.delivered, b = s[1].c.delivered;
  return a > 0 ? 100.0 * (a - b) / a : NAN;
}

static void table(const side *s, const sink *o) {
  if (o->html) {
    fputs("<table><tr><th class=\"l\"></th><th>", o->f);
    cli_html(o->f, ddh_model_name(s[0].m));
    fputs(" (A)</th><th>", o->f);
    cli_html(o->f, ddh_model_name(s[1].m));
    fputs(" (B)</th></tr>\n", o->f);
  } else {
    fprintf(o->f, "ddh compare: %s (A) against %s (B)\n", s[0].mo.model, s[1].mo.model);
    fprintf(o->f, "  %-30s  %18s  %18s\n", "", ddh_model_name(s[0].m), ddh_model_name(s[1].m));
  }
  row(o, "cycle [s]", "%.3f", s[0].c.duration, s[1].c.duration);
  row(o, "energy from the sources [kJ]", "%.1f", kj(s[0].c.source), kj(s[1].c.source));
  row(o, "  fuel [MJ]", "%.4f", s[0].c.fuel > 0 ? 1e-6 * s[0].c.fuel : NAN,
      s[1].c.fuel > 0 ? 1e-6 * s[1].c.fuel : NAN);
  row(o, "  fuel [L]", "%.4f", s[0].c.fuel > 0 ? 1e3 * s[0].c.fuel_volume : NAN,
      s[1].c.fuel > 0 ? 1e3 * s[1].c.fuel_volume : NAN);
  double ea = s[0].c.electrical_in - s[0].c.regenerated;
  double eb = s[1].c.electrical_in - s[1].c.regenerated;
  row(o, "  electrical, net [kWh]", "%.5f", s[0].c.electrical_in > 0 ? ea / 3.6e6 : NAN,
      s[1].c.electrical_in > 0 ? eb / 3.6e6 : NAN);
  row(o, "saving of B against A [%]", "%.1f", NAN, saving(s));
  row(o, "delivered to the machine [kJ]", "%.1f", kj(s[0].c.delivered), kj(s[1].c.delivered));
  row(o, "  saving at the prime movers [%]", "%.1f", NAN, saving_delivered(s));
  row(o, "peak power of the sources [kW]", "%.2f", kj(s[0].c.peak_source_power),
      kj(s[1].c.peak_source_power));
  row(o, "potential energy change [kJ]", "%.2f", kj(s[0].c.potential), kj(s[1].c.potential));
  row(o, "stored energy change [kJ]", "%.2f", kj(s[0].c.stored), kj(s[1].c.stored));
  row(o, "work against the soil etc. [kJ]", "%.2f", kj(s[0].c.boundary), kj(s[1].c.boundary));
  row(o, "ledger residual [kJ]", "%.3f", kj(s[0].c.residual), kj(s[1].c.residual));
  heading(o, "losses [kJ]");
  for (int g = 0; g < DDH_LOSS_GROUPS; g++) {
    if (s[0].c.loss[g] != 0.0 || s[1].c.loss[g] != 0.0) {
      char lab[64];
      snprintf(lab, sizeof lab, "  %s", ddh_loss_group_name[g]);
      row(o, lab, "%.2f", kj(s[0].c.loss[g]), kj(s[1].c.loss[g]));
    }
  }
  heading(o, "actuators");
  for (int k = 0; k < s[0].c.ncyl; k++) {
    const ddh_cycle_cyl *a = &s[0].c.cyl[k];
    int j = match(&s[0], k, &s[1]);
    const ddh_cycle_cyl *b = j >= 0 ? &s[1].c.cyl[j] : NULL;
    char lab[160];
    const char *nm = ddh_model_component_name(s[0].m, a->cylinder);
    snprintf(lab, sizeof lab, "  %s took [kJ]", nm);
    row(o, lab, "%.2f", kj(a->took), b ? kj(b->took) : NAN);
    snprintf(lab, sizeof lab, "  %s returned [kJ]", nm);
    row(o, lab, "%.2f", kj(a->returned), b ? kj(b->returned) : NAN);
    snprintf(lab, sizeof lab, "  %s peak power [kW]", nm);
    row(o, lab, "%.2f", kj(a->peak_power), b ? kj(b->peak_power) : NAN);
    /* a rotary actuator's (a swing's) errors in degrees, a cylinder's in mm */
    const double sc = a->rotary ? 57.29577951308232 : 1e3;
    const char *u = a->rotary ? "deg" : "mm";
    snprintf(lab, sizeof lab, "  %s error max [%s]", nm, u);
    row(o, lab, "%.2f", sc * a->err_max, b ? sc * b->err_max : NAN);
    snprintf(lab, sizeof lab, "  %s error RMS [%s]", nm, u);
    row(o, lab, "%.3f", sc * a->err_rms, b ? sc * b->err_rms : NAN);
  }
  if (o->html) {
    fputs("</table>\n", o->f);
  }
}

static void jnum(double v) {
  if (isfinite(v)) {
    printf("%.10g", v);
  } else {
    printf("null");
  }
}

/* , "key": value */
static void jfield(const char *key, double v) {
  printf(", \"%s\": ", key);
  jnum(v);
}

static void print_json_side(const side *s) {
  const ddh_cycle *c = &s->c;
  printf("{\"model\": \"%s\", \"name\": \"%s\"", s->mo.model, ddh_model_name(s->m));
  jfield("duration_s", c->duration);
  jfield("source_J", c->source);
  jfield("delivered_J", c->delivered);
  jfield("fuel_J", c->fuel);
  jfield("fuel_volume_m3", c->fuel > 0 ? c->fuel_volume : NAN);
  jfield("electrical_in_J", c->electrical_in);
  jfield("regenerated_J", c->regenerated);
  jfield("peak_source_power_W", c->peak_source_power);
  jfield("potential_change_J", c->potential);
  jfield("stored_change_J", c->stored);
  jfield("boundary_J", c->boundary);
  jfield("residual_J", c->residual);
  printf(", \"losses_J\": {");
  for (int g = 0; g < DDH_LOSS_GROUPS; g++) {
    printf("%s\"%s\": ", g ? ", " : "", ddh_loss_group_name[g]);
    jnum(c->loss[g]);
  }
  printf("}, \"actuators\": {");
  for (int k = 0; k < c->ncyl; k++) {
    const ddh_cycle_cyl *a = &c->cyl[k];
    const char *u = a->rotary ? "rad" : "m";
    char key[32];
    printf("%s\"%s\": {\"%s\": ", k ? ", " : "", ddh_model_component_name(s->m, a->cylinder),
           a->rotary ? "travel_rad" : "stroke_m");
    jnum(a->stroke);
    jfield("took_J", a->took);
    jfield("returned_J", a->returned);
    jfield("peak_power_W", a->peak_power);
    snprintf(key, sizeof key, "error_max_%s", u);
    jfield(key, a->err_max);
    snprintf(key, sizeof key, "error_rms_%s", u);
    jfield(key, a->err_rms);
    printf("}");
  }
  printf("}}");
}

static int plot(const char *path, const side *s, ddh_error *err) {
  double *y = malloc(((size_t)s[0].c.nt + (size_t)s[1].c.nt + 1) * sizeof *y);
  if (!y) {
    snprintf(err->msg, sizeof err->msg, "out of memory");
    return 1;
  }
  ddh_plot_panel p = {.ylabel = "energy from the sources [kJ]", .nlines = 2};
  for (int i = 0, o = 0; i < 2; o += s[i].c.nt, i++) {
    for (int k = 0; k < s[i].c.nt; k++) {
      y[o + k] = kj(s[i].c.source_t[k]);
    }
    p.line[i] = (ddh_plot_line){s[i].c.t, y + o, s[i].c.nt, ddh_model_name(s[i].m), 0};
  }
  char title[300];
  snprintf(title, sizeof title, "%s against %s: %.1f %% saved", ddh_model_name(s[1].m),
           ddh_model_name(s[0].m), saving(s));
  ddh_status st = ddh_plot_panels(path, title, "time [s]", &p, 1, 900, 450, err);
  free(y);
  return st != DDH_OK;
}

int cli_compare_html(FILE *f, const cli_model_opts *a, const char *b, const char *svg,
                     ddh_error *err) {
  side s[2];
  memset(s, 0, sizeof s);
  s[0].mo = *a;
  s[1].mo.model = b;
  ddh_status st = DDH_OK;
  for (int i = 0; i < 2 && !st; i++) {
    s[i].m = cli_load(&s[i].mo);
    st = !s[i].m ? DDH_ERR_ARG : ddh_cycle_run(s[i].m, NULL, &s[i].c, err);
    if (!s[i].m) {
      snprintf(err->msg, sizeof err->msg, "%s: cannot be loaded (above)", s[i].mo.model);
    }
  }
  if (!st) {
    fputs("<h2>Against ", f);
    cli_html(f, b);
    fputs("</h2>\n<p>Both machines on their work cycles, as <code>ddh compare</code> gives "
          "them (docs/compare.md): the energy from their sources, what they delivered to the "
          "machine, the losses by kind and, per actuator matched by name, the work it took "
          "and returned and how closely it followed its reference.</p>\n",
          f);
    table(s, &(sink){f, true});
    st = svg && plot(svg, s, err) ? DDH_ERR_IO : DDH_OK;
  }
  for (int i = 0; i < 2; i++) {
    ddh_cycle_free(&s[i].c);
    ddh_model_free(s[i].m);
  }
  return st != DDH_OK;
}

int cmd_compare(int argc, char **argv) {
  side s[2];
  memset(s, 0, sizeof s);
  ddh_run_opts o = {0};
  const char *plot_path = NULL;
  bool json = false;
  int nmodels = 0;
  for (int i = 1; i < argc; i++) {
    const char *v;
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      fputs(help, stdout);
      return 0;
    } else if (strncmp(argv[i], "--set-a", 7) == 0 || strncmp(argv[i], "--set-b", 7) == 0) {
      const int which = argv[i][6] == 'b';
      const char *opt = which ? "--set-b" : "--set-a";
      cli_model_opts *mo = &s[which].mo;
      if (!(v = cli_value(argc, argv, &i, opt))) {
        return cli_usage_error("compare", "%s needs NAME.KEY=VALUE", opt);
      }
      if (mo->nsets >= CLI_MAX_SETS) {
        return cli_usage_error("compare", "more than %d overrides", CLI_MAX_SETS);
      }
      mo->sets[mo->nsets++] = v;
    } else if ((v = cli_value(argc, argv, &i, "--rtol"))) {
      char *end;
      o.rtol = strtod(v, &end);
      if (*end || !(o.rtol > 0 && o.rtol < 1)) {
        return cli_usage_error("compare", "--rtol %s: a number in (0, 1)", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--every"))) {
      double dt;
      ddh_error e = {0};
      if (ddh_parse_quantity(v, "s", &dt, &e) != DDH_OK || !(dt > 0)) {
        return cli_usage_error("compare", "--every %s: a duration above 0, e.g. 10ms", v);
      }
      o.every = dt;
    } else if ((v = cli_value(argc, argv, &i, "--plot"))) {
      plot_path = v;
    } else if (strcmp(argv[i], "--json") == 0) {
      json = true;
    } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
      return cli_usage_error("compare", "unknown option %s", argv[i]);
    } else if (nmodels < 2) {
      s[nmodels++].mo.model = argv[i];
    } else {
      return cli_usage_error("compare", "a third model %s: compare takes two", argv[i]);
    }
  }
  if (nmodels != 2) {
    return cli_usage_error("compare", "two models are needed (ddh compare A.yaml B.yaml)");
  }
  if (plot_path && (cli_check_output("compare", plot_path, s[0].mo.model, s[1].mo.model))) {
    return 2;
  }
  int rc = 0;
  for (int i = 0; i < 2 && !rc; i++) {
    s[i].m = cli_load(&s[i].mo);
    ddh_error err = {0};
    if (!s[i].m) {
      rc = 1;
    } else if (ddh_cycle_run(s[i].m, &o, &s[i].c, &err) != DDH_OK) {
      rc = cli_fail(&err);
    }
  }
  if (!rc) {
    if (json) {
      printf("{\"a\": ");
      print_json_side(&s[0]);
      printf(", \"b\": ");
      print_json_side(&s[1]);
      printf(", \"saving_percent\": ");
      jnum(saving(s));
      printf(", \"saving_delivered_percent\": ");
      jnum(saving_delivered(s));
      printf("}\n");
    } else {
      table(s, &(sink){stdout, false});
    }
    ddh_error err = {0};
    if (plot_path && plot(plot_path, s, &err)) {
      rc = cli_fail(&err);
    } else if (plot_path && !json) {
      printf("wrote %s\n", plot_path);
    }
  }
  for (int i = 0; i < 2; i++) {
    ddh_cycle_free(&s[i].c);
    ddh_model_free(s[i].m);
  }
  return rc;
}

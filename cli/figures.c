/* figures.c - `ddh figures MODEL -o DIR/`: the seed paper's figure set for a model with its
 * DDH topology: speed, torque and pressures (Fig 5), the leakage cases against the
 * volumetric efficiency (Fig 8), the flows in lines A, B, C (Fig 11), the rod side with and
 * without accumulator B (Fig 12), the pressures under the paper's simulation assumptions
 * (Fig 13), and the Sankey of the lift (Fig 14). */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char help[] =
    "usage: ddh figures MODEL -o DIR [--format png|svg|pdf] [--set NAME.KEY=VALUE]...\n\n"
    "Draw the paper's figure set for the model (it needs the paper's DDH topology: a pump P1\n"
    "between line A and the cap side, P2 between the rod side and line A):\n"
    "  fig05-speed-torque-pressure   motor speed, torque, line pressures (Fig 5)\n"
    "  fig08-leakage-cases           line-B balance of Cases I-IV against eta_v (Fig 8)\n"
    "  fig11-flows                   flows in lines A, B, C (Fig 11)\n"
    "  fig12-accumulator-b           rod side with and without accumulator B (Fig 12)\n"
    "  fig13-pressures               pressures with ideal pumps, the paper's assumption (Fig 13)\n"
    "  fig14-sankey                  the lift's Sankey diagram (Fig 14)\n"
    "A machine (a model of several zones, or not one DDH unit) gets its own set instead:\n"
    "  machine-power                 each drive's DC power (regeneration below 0), the bus's\n"
    "                                sources and loads, the bus voltage\n"
    "  machine-storage               batteries' SOC and current, engines' fuel rate and speed\n"
    "  machine-sankey                the machine's energy: supplied, losses by kind, stored\n";

#define MAXCOL 8
typedef struct series {
  int n, cap, ncol;
  int col[MAXCOL];
  double scale[MAXCOL];
  double *t, *y[MAXCOL];
} series;

static int on_sample(void *user, double t, const double *y, int ny) {
  (void)ny;
  series *s = user;
  if (s->n == s->cap) {
    s->cap = s->cap ? 2 * s->cap : 2048;
    double *nt = realloc(s->t, (size_t)s->cap * sizeof(double));
    if (!nt) {
      return 1;
    }
    s->t = nt;
    for (int k = 0; k < s->ncol; k++) {
      double *ny2 = realloc(s->y[k], (size_t)s->cap * sizeof(double));
      if (!ny2) {
        return 1;
      }
      s->y[k] = ny2;
    }
  }
  s->t[s->n] = t;
  for (int k = 0; k < s->ncol; k++) {
    s->y[k][s->n] = s->col[k] >= 0 ? y[s->col[k]] * s->scale[k] : NAN;
  }
  s->n++;
  return 0;
}

static void series_free(series *s) {
  free(s->t);
  for (int k = 0; k < s->ncol; k++) {
    free(s->y[k]);
  }
  memset(s, 0, sizeof *s);
}

/* run the model with extra overrides, recording the named outputs (scaled) */
static int run(const cli_model_opts *mo, const char *const *extra, int nextra,
               const char *const *names, const double *scale, int ncol, series *s,
               ddh_error *err) {
  const char *sets[CLI_MAX_SETS + 8];
  int n = 0;
  for (int i = 0; i < mo->nsets; i++) {
    sets[n++] = mo->sets[i];
  }
  for (int i = 0; i < nextra; i++) {
    sets[n++] = extra[i];
  }
  ddh_model *m = NULL;
  if (ddh_model_load(mo->model, sets, n, &m, err)) {
    return 1;
  }
  memset(s, 0, sizeof *s);
  s->ncol = ncol;
  for (int k = 0; k < ncol; k++) {
    s->col[k] = ddh_output_index(m, names[k]);
    s->scale[k] = scale[k];
  }
  ddh_data *d = NULL;
  int rc = ddh_data_create(m, &d, err) || ddh_simulate(m, d, NULL, on_sample, s, err);
  ddh_data_free(d);
  ddh_model_free(m);
  return rc;
}

/* DIR/NAME.FMT into buf */
/* the figures' paths are the folder and a short name: a longer folder name is refused before
 * anything is made, rather than cut short into some other file's name */
#define FIG_DIR_MAX 1100

static const char *figure(char *buf, size_t n, const char *dir, const char *name, const char *fmt) {
  snprintf(buf, n, "%s/%s.%s", dir, name, fmt);
  return buf;
}

/* one panel of several series from one run */
static ddh_plot_panel panel(const char *ylabel, const series *s, const char *const *labels,
                            int from, int count, int dashed) {
  ddh_plot_panel p;
  memset(&p, 0, sizeof p);
  p.ylabel = ylabel;
  for (int k = 0; k < count && p.nlines < DDH_PLOT_LINES; k++) {
    p.line[p.nlines++] = (ddh_plot_line){s->t, s->y[from + k], s->n, labels[k], dashed};
  }
  return p;
}

/* every output of a run, sampled: rows of ny values */
typedef struct allrows {
  int n, cap, ny;
  double *t, *y;
} allrows;

static int all_sample(void *user, double t, const double *y, int ny) {
  allrows *r = user;
  if (r->n == r->cap) {
    r->cap = r->cap ? 2 * r->cap : 2048;
    double *nt = realloc(r->t, (size_t)r->cap * sizeof *nt);
    if (nt) {
      r->t = nt;
    }
    double *nyy = nt ? realloc(r->y, (size_t)r->cap * (size_t)ny * sizeof *nyy) : NULL;
    if (!nyy) {
      return 1;
    }
    r->y = nyy;
  }
  r->t[r->n] = t;
  memcpy(r->y + (size_t)r->n * (size_t)ny, y, (size_t)ny * sizeof *y);
  r->ny = ny;
  r->n++;
  return 0;
}

/* channel col of every row, scaled, into a new array */
static double *column(const allrows *r, int col, double k) {
  double *v = malloc(((size_t)r->n + 1) * sizeof *v);
  for (int i = 0; v && i < r->n; i++) {
    v[i] = k * r->y[(size_t)i * (size_t)r->ny + (size_t)col];
  }
  return v;
}

/* The channels of output name's owner, "OWNER.quantity_unit": its owner's component index */
static int owner_of(const ddh_model *m, const char *name) {
  const char *dot = strrchr(name, '.');
  char owner[160];
  if (!dot || (size_t)(dot - name) >= sizeof owner) {
    return -1;
  }
  snprintf(owner, sizeof owner, "%.*s", (int)(dot - name), name);
  return ddh_model_component_index(m, owner);
}

static bool ends_with(const char *s, const char *e) {
  size_t a = strlen(s), b = strlen(e);
  return a >= b && strcmp(s + a - b, e) == 0;
}

/* one panel of the channels that `pick` chooses (at most DDH_PLOT_LINES), scaled by k; the
 * arrays go into keep[] for the caller to free */
typedef bool (*chooser)(const ddh_model *m, const char *name, int owner);
static ddh_plot_panel pick_panel(const ddh_model *m, const allrows *r, const char *ylabel,
                                 chooser pick, double k, double **keep, int *nkeep) {
  ddh_plot_panel p;
  memset(&p, 0, sizeof p);
  p.ylabel = ylabel;
  for (int i = 0; i < ddh_output_count(m) && p.nlines < DDH_PLOT_LINES; i++) {
    const char *nm = ddh_output_name(m, i);
    if (pick(m, nm, owner_of(m, nm))) {
      double *v = column(r, i, k);
      if (v) {
        keep[(*nkeep)++] = v;
        p.line[p.nlines++] = (ddh_plot_line){r->t, v, r->n, nm, 0};
      }
    }
  }
  return p;
}

static bool zone_power(const ddh_model *m, const char *nm, int c) {
  (void)m; /* every drive's, in a zone or not (a swing's motor is on the bus alone) */
  return c >= 0 && ends_with(nm, ".dc_power_W");
}
static bool source_power(const ddh_model *m, const char *nm, int c) {
  return c >= 0 && ddh_component_zone(m, c) < 0 && ends_with(nm, ".power_W");
}
static bool bus_voltage(const ddh_model *m, const char *nm, int c) {
  (void)m;
  return c < 0 && ends_with(nm, ".voltage_V");
}
static bool soc(const ddh_model *m, const char *nm, int c) {
  (void)m;
  return c >= 0 && ends_with(nm, ".soc_1");
}
static bool has_channel(const ddh_model *m, int c, const char *quantity) {
  char n[200];
  snprintf(n, sizeof n, "%s.%s", ddh_model_component_name(m, c), quantity);
  return ddh_output_index(m, n) >= 0;
}
static bool battery_current(const ddh_model *m, const char *nm, int c) {
  return c >= 0 && ends_with(nm, ".current_A") && has_channel(m, c, "soc_1");
}
static bool fuel_rate(const ddh_model *m, const char *nm, int c) {
  (void)m;
  return c >= 0 && ends_with(nm, ".fuel_rate_kg_s");
}
static bool engine_speed(const ddh_model *m, const char *nm, int c) {
  return c >= 0 && ends_with(nm, ".speed_rad_s") && has_channel(m, c, "fuel_rate_kg_s");
}

/* A machine's figure set: power per drive and on the bus, storage and genset, the Sankey */
static int machine_figures(const cli_model_opts *mo, ddh_model *m, const char *dir,
                           const char *fmt, int *made, ddh_error *err) {
  allrows r = {0};
  ddh_data *d = NULL;
  int rc = ddh_data_create(m, &d, err) || ddh_simulate(m, d, NULL, all_sample, &r, err);
  ddh_data_free(d);
  double *keep[4 * DDH_PLOT_LINES];
  int nkeep = 0;
  char path[1200], title[400];
  if (!rc) {
    ddh_plot_panel p[3] = {pick_panel(m, &r, "drives' DC power [kW]", zone_power, 1e-3, keep, &nkeep),
                           pick_panel(m, &r, "bus side [kW]", source_power, 1e-3, keep, &nkeep),
                           pick_panel(m, &r, "bus voltage [V]", bus_voltage, 1.0, keep, &nkeep)};
    snprintf(title, sizeof title, "%s: power per drive (below 0: regenerating) and on the bus",
             ddh_model_name(m));
    if (p[0].nlines > 0) { /* (a machine without electric drives has no such figure) */
      rc = ddh_plot_panels(figure(path, sizeof path, dir, "machine-power", fmt), title,
                           "time [s]", p, p[1].nlines ? 3 : 2, 900, 700, err) != DDH_OK;
      *made += !rc;
    }
  }
  if (!rc) {
    ddh_plot_panel q[4];
    int nq = 0;
    ddh_plot_panel cand[4] = {pick_panel(m, &r, "state of charge [%]", soc, 100.0, keep, &nkeep),
                              pick_panel(m, &r, "battery current [A]", battery_current, 1.0,
                                         keep, &nkeep),
                              pick_panel(m, &r, "fuel rate [g/s]", fuel_rate, 1e3, keep, &nkeep),
                              pick_panel(m, &r, "engine speed [rpm]", engine_speed,
                                         30 / 3.14159265358979323846, keep, &nkeep)};
    for (int k = 0; k < 4; k++) {
      if (cand[k].nlines > 0) {
        q[nq++] = cand[k];
      }
    }
    if (nq > 0) {
      snprintf(title, sizeof title, "%s: storage and genset", ddh_model_name(m));
      rc = ddh_plot_panels(figure(path, sizeof path, dir, "machine-storage", fmt), title,
                           "time [s]", q, nq, 900, 180 * nq + 160, err) != DDH_OK;
      *made += !rc;
    }
  }
  for (int k = 0; k < nkeep; k++) {
    free(keep[k]);
  }
  free(r.t);
  free(r.y);
  ddh_machine_audit a;
  if (!rc && ddh_machine_audit_simulate(m, NULL, &a, err) == DDH_OK) {
    double loss[DDH_LOSS_GROUPS] = {0}, stored = a.bus_stored + a.mech_stored;
    for (int z = 0; z < a.nzones; z++) {
      for (int g = 0; g < DDH_LOSS_GROUPS; g++) {
        loss[g] += a.zone[z].loss[g];
      }
      stored += a.zone[z].stored;
    }
    /* the input: what the supplies gave net, with what the stores gave up if they did; the
     * losses by kind, largest first, those under 2 % of the input together */
    double input = a.supplied - a.taken_back + (stored < 0.0 ? -stored : 0.0);
    ddh_sankey_band b[DDH_LOSS_GROUPS + 2];
    int nb = 0;
    double rest = 0.0;
    for (int g = 0; g < DDH_LOSS_GROUPS; g++) {
      double v = a.bus_loss[g] + loss[g];
      if (v >= 0.02 * input) {
        int at = nb++;
        while (at > 0 && b[at - 1].value < v) {
          b[at] = b[at - 1];
          at--;
        }
        b[at] = (ddh_sankey_band){ddh_loss_group_name[g], v};
      } else {
        rest += v;
      }
    }
    if (rest > 1e-3 * input) {
      b[nb++] = (ddh_sankey_band){"other losses", rest};
    }
    if (a.mech_boundary > 1e-3 * input) { /* what the front did against the soil */
      b[nb++] = (ddh_sankey_band){"outside work", a.mech_boundary};
    }
    snprintf(title, sizeof title, "%s: the machine's energy over its cycle", ddh_model_name(m));
    rc = ddh_plot_sankey(figure(path, sizeof path, dir, "machine-sankey", fmt), title,
                         a.fuel > 0 ? "fuel + stores" : "net electrical + stores",
                         input, b, nb, "stored at the end", stored > 0.0 ? stored : 0.0, 900, 560,
                         err) != DDH_OK;
    *made += !rc;
    ddh_machine_audit_free(&a);
  } else if (!rc) {
    rc = 1;
  }
  (void)mo;
  return rc;
}

/* The figure set of a model into dir (format png, svg or pdf); notes on skipped figures go
 * to `note`. Returns 0, or 1 after printing the error. */
int cli_figure_set(const cli_model_opts *mo, const char *dir, const char *fmt, FILE *note,
                   int *made_out) {
  if (strlen(dir) > FIG_DIR_MAX) {
    fprintf(stderr, "ddh: error: a figure folder name of at most %d characters\n", FIG_DIR_MAX);
    return 1;
  }
  ddh_model *m = cli_load(mo);
  if (!m) {
    return 1;
  }
  ddh_error err = {0};
  ddh_ddh_topology t;
  /* a machine (several zones, or no single DDH unit: an excavator's front joins its units
   * into one zone, a conventional machine has none) gets its own set */
  if (ddh_zone_count(m) > 1 || ddh_ddh_find(m, &t, &err) != DDH_OK) {
    int made = 0, rc = machine_figures(mo, m, dir, fmt, &made, &err);
    ddh_model_free(m);
    *made_out = made;
    return rc ? cli_fail(&err) : 0;
  }
  /* names: the motor, the pumps, lines A, B, C and the accumulators on A and B */
  char motor[64] = "", pp1[64], pp2[64], na[64], nb[64], nc[64], acc_a[64] = "", acc_b[64] = "";
  snprintf(pp1, sizeof pp1, "%s", ddh_model_component_name(m, t.p1));
  snprintf(pp2, sizeof pp2, "%s", ddh_model_component_name(m, t.p2));
  snprintf(na, sizeof na, "%s", ddh_model_node_name(m, t.node_a));
  snprintf(nb, sizeof nb, "%s", ddh_model_node_name(m, t.node_b));
  snprintf(nc, sizeof nc, "%s", ddh_model_node_name(m, t.node_c));
  for (int i = 0; i < ddh_model_component_count(m); i++) {
    const char *type = ddh_model_component_type(m, i), *name = ddh_model_component_name(m, i);
    if (!motor[0] && strcmp(type, "pmsm") == 0) {
      snprintf(motor, sizeof motor, "%s", name);
    }
    const char *port = strcmp(type, "accumulator") == 0 ? ddh_model_component_port(m, i, "port") : NULL;
    if (port && strcmp(port, na) == 0 && !acc_a[0]) {
      snprintf(acc_a, sizeof acc_a, "%s", name);
    } else if (port && strcmp(port, nb) == 0 && !acc_b[0]) {
      snprintf(acc_b, sizeof acc_b, "%s", name);
    }
  }
  char c[8][160], path[1200];
  int rc = 0, made = 0;
  series s;
  /* Fig 5: speed, torque, pressures */
  snprintf(c[0], sizeof c[0], "%s.speed_rad_s", motor);
  snprintf(c[1], sizeof c[1], "%s.torque_Nm", motor);
  snprintf(c[2], sizeof c[2], "%s.p_Pa", nc);
  snprintf(c[3], sizeof c[3], "%s.p_Pa", nb);
  snprintf(c[4], sizeof c[4], "%s.p_Pa", na);
  const char *n5[] = {c[0], c[1], c[2], c[3], c[4]};
  const double k5[] = {30 / 3.14159265358979323846, 1, 1e-6, 1e-6, 1e-6};
  if (run(mo, NULL, 0, n5, k5, 5, &s, &err)) {
    ddh_model_free(m);
    return cli_fail(&err);
  }
  {
    char l0[96], l2[3][96];
    snprintf(l0, sizeof l0, "%s", motor);
    snprintf(l2[0], 96, "%s (P1, cap side)", nc);
    snprintf(l2[1], 96, "%s (P2, rod side)", nb);
    snprintf(l2[2], 96, "%s (line A)", na);
    const char *lm[] = {l0}, *lp[] = {l2[0], l2[1], l2[2]};
    ddh_plot_panel p[3] = {panel("speed [rpm]", &s, lm, 0, 1, 0),
                           panel("torque [N m]", &s, lm, 1, 1, 0),
                           panel("pressure [MPa]", &s, lp, 2, 3, 0)};
    /* named after the model: the paper's Fig. 5 is prototype 1 at 400 rpm, this one is
     * whatever the model runs */
    char t5[200];
    snprintf(t5, sizeof t5, "%s: motor speed, torque and pressures (as the paper's Fig. 5)",
             ddh_model_name(m)[0] ? ddh_model_name(m) : mo->model);
    rc |= ddh_plot_panels(figure(path, sizeof path, dir, "fig05-speed-torque-pressure", fmt), t5,
                          "time [s]", p, 3, 900, 720, &err) != DDH_OK;
    made += !rc;
  }
  series_free(&s);
  /* Fig 11: flows in lines A, B, C [L/min] */
  snprintf(c[0], sizeof c[0], "%s.flow_m3_s", acc_a[0] ? acc_a : pp2);
  snprintf(c[1], sizeof c[1], "%s.suction_flow_m3_s", pp2);
  snprintf(c[2], sizeof c[2], "%s.flow_m3_s", pp1);
  const char *n11[] = {c[0], c[1], c[2]};
  const double k11[] = {6e4, 6e4, 6e4};
  if (!rc && !run(mo, NULL, 0, n11, k11, 3, &s, &err)) {
    char l[3][96];
    snprintf(l[0], 96, "A: %s", acc_a[0] ? "into accumulator A" : "P2 into line A");
    snprintf(l[1], 96, "B: out of the rod side (P2)");
    snprintf(l[2], 96, "C: into the cap side (P1)");
    const char *lf[] = {l[0], l[1], l[2]};
    ddh_plot_panel p[1] = {panel("flow [L/min]", &s, lf, 0, 3, 0)};
    rc |= ddh_plot_panels(figure(path, sizeof path, dir, "fig11-flows", fmt), "flows in lines A, B and C (Fig. 11)",
                          "time [s]", p, 1, 900, 420, &err) != DDH_OK;
    made += !rc;
    series_free(&s);
  }
  /* Fig 12: the rod side with accumulator B, and with B shrunk to 1 cm3 */
  if (!rc && acc_b[0]) {
    series with, without;
    char shrink[128];
    snprintf(shrink, sizeof shrink, "%s.volume=1e-6", acc_b);
    const char *ex[] = {shrink};
    snprintf(c[0], sizeof c[0], "%s.p_Pa", nb);
    const char *n12[] = {c[0]};
    const double k12[] = {1e-6};
    if (!run(mo, NULL, 0, n12, k12, 1, &with, &err) &&
        !run(mo, ex, 1, n12, k12, 1, &without, &err)) {
      ddh_plot_panel p;
      memset(&p, 0, sizeof p);
      p.ylabel = "rod-side pressure [MPa]";
      p.line[0] = (ddh_plot_line){without.t, without.y[0], without.n, "accumulator A only", 0};
      p.line[1] = (ddh_plot_line){with.t, with.y[0], with.n, "accumulators A + B", 0};
      p.nlines = 2;
      rc |= ddh_plot_panels(figure(path, sizeof path, dir, "fig12-accumulator-b", fmt),
                            "rod side with accumulator A only and with A + B (Fig. 12)",
                            "time [s]", &p, 1, 900, 420, &err) != DDH_OK;
      made += !rc;
    } else {
      rc = 1;
    }
    series_free(&with);
    series_free(&without);
  } else if (!rc) {
    fprintf(note, "fig12: skipped, the model has no accumulator on the rod side %s\n", nb);
  }
  /* Fig 13: pressures with ideal pumps (the paper's simulation assumption) */
  if (!rc) {
    char e1[128], e2[128];
    snprintf(e1, sizeof e1, "%s.volumetric_efficiency=1", pp1);
    snprintf(e2, sizeof e2, "%s.volumetric_efficiency=1", pp2);
    const char *ideal[] = {e1, e2};
    snprintf(c[0], sizeof c[0], "%s.p_Pa", nc);
    snprintf(c[1], sizeof c[1], "%s.p_Pa", nb);
    snprintf(c[2], sizeof c[2], "%s.p_Pa", na);
    const char *n13[] = {c[0], c[1], c[2]};
    const double k13[] = {1e-6, 1e-6, 1e-6};
    if (!run(mo, ideal, 2, n13, k13, 3, &s, &err)) {
      char l[3][96];
      snprintf(l[0], 96, "p1: %s", nc);
      snprintf(l[1], 96, "p3: %s", nb);
      snprintf(l[2], 96, "p2, p4: %s", na);
      const char *lp[] = {l[0], l[1], l[2]};
      ddh_plot_panel p[2] = {panel("pressure [MPa]", &s, lp, 0, 2, 0),
                             panel("pressure [MPa]", &s, lp + 2, 2, 1, 0)};
      rc |= ddh_plot_panels(figure(path, sizeof path, dir, "fig13-pressures", fmt),
                            "pressures with ideal pumps (Fig. 13)", "time [s]", p, 2, 900, 560,
                            &err) != DDH_OK;
      made += !rc;
      series_free(&s);
    } else {
      fprintf(note, "fig13: skipped, the pumps take no volumetric_efficiency (%s)\n", err.msg);
      err.msg[0] = 0;
    }
  }
  /* Fig 8: the line-B balance of the four cases against eta_v */
  if (!rc) {
    enum { NE = 31 };
    static double eta[NE], dv[4][NE];
    for (int i = 0; i < NE; i++) {
      eta[i] = 0.7 + 0.01 * i;
      for (int k = 0; k < 4; k++) {
        dv[k][i] = 1e6 * ddh_leakage_analytic(&t, k, eta[i]).total;
      }
    }
    ddh_plot_panel p;
    memset(&p, 0, sizeof p);
    p.ylabel = "line-B volume per cycle [cm3]";
    static const char *lab[] = {"Case I", "Case II", "Case III", "Case IV"};
    for (int k = 0; k < 4; k++) {
      p.line[k] = (ddh_plot_line){eta, dv[k], NE, lab[k], 0};
    }
    p.nlines = 4;
    rc |= ddh_plot_panels(figure(path, sizeof path, dir, "fig08-leakage-cases", fmt),
                          "leakage-line cases against the volumetric efficiency (Fig. 8)",
                          "volumetric efficiency [-]", &p, 1, 900, 480, &err) != DDH_OK;
    made += !rc;
  }
  /* Fig 14: the Sankey of the lift */
  if (!rc) {
    ddh_audit a;
    if (ddh_audit_simulate(m, NULL, 1e-3, &a, &err) == DDH_OK) {
      const ddh_audit_phase *ph = &a.ph[DDH_PHASE_LIFT];
      double hm = 0;
      for (int g = DDH_LOSS_PUMP_VOL; g <= DDH_LOSS_ACCUMULATOR; g++) {
        hm += ph->loss[g];
      }
      ddh_sankey_band b[] = {{"electrical machine", ph->loss[DDH_LOSS_MACHINE]},
                             {"hydro-mechanical", hm},
                             {"stored", ph->other}};
      rc |= ddh_plot_sankey(figure(path, sizeof path, dir, "fig14-sankey", fmt), "energy of the lift (Fig. 14)",
                            "electrical input", ph->e_electrical, b, 3, "potential energy",
                            ph->e_pot, 900, 520, &err) != DDH_OK;
      made += !rc;
    } else {
      rc = 1;
    }
  }
  ddh_model_free(m);
  if (rc) {
    return cli_fail(&err);
  }
  *made_out = made;
  return 0;
}

int cmd_figures(int argc, char **argv) {
  cli_model_opts mo = {0};
  const char *dir = NULL, *fmt = "png";
  for (int i = 1; i < argc; i++) {
    const char *v;
    int rc = -1;
    if (cli_take_common(argc, argv, &i, &mo, "figures", help, &rc)) {
      if (rc >= 0) {
        return rc;
      }
      continue;
    }
    if ((v = cli_value(argc, argv, &i, "--out")) || (v = cli_value(argc, argv, &i, "-o"))) {
      dir = v;
    } else if ((v = cli_value(argc, argv, &i, "--format"))) {
      fmt = v;
      if (strcmp(fmt, "png") && strcmp(fmt, "svg") && strcmp(fmt, "pdf")) {
        return cli_usage_error("figures", "--format %s: png, svg or pdf", v);
      }
    } else {
      return cli_usage_error("figures", "unknown or incomplete option \"%s\"", argv[i]);
    }
  }
  if (!mo.model || !dir) {
    return cli_usage_error("figures", "needs MODEL and -o DIR");
  }
  if (strlen(dir) > FIG_DIR_MAX) {
    return cli_usage_error("figures", "-o: a folder name of at most %d characters", FIG_DIR_MAX);
  }
  if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
    fprintf(stderr, "ddh figures: %s: %s\n", dir, strerror(errno));
    return 1;
  }
  int made = 0;
  if (cli_figure_set(&mo, dir, fmt, stdout, &made)) {
    return 1;
  }
  printf("%s: %d figures in %s/\n", mo.model, made, dir);
  return 0;
}

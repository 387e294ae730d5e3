/* energy.c - `ddh energy`: the energy audit per phase (lift, lower, hold) and in total,
 * from a simulation of MODEL or from measured data (--measured FILE.csv with --map), with
 * the losses as in the paper's Sankey diagram (Fig 14). */
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char help[] =
    "usage: ddh energy MODEL [--set NAME.KEY=VALUE]... [--cylinder NAME] [--threshold 1mm/s]\n"
    "                  [--json]\n"
    "       ddh energy MODEL --machine [--shift 8h] [--set ...] [--json]\n"
    "       ddh energy --measured FILE.csv --map KEY=COLUMN[:UNIT]... [--mass 150kg]\n"
    "                  [--piston-diameter 60mm] [--rod-diameter 30mm] [--model MODEL]\n"
    "                  [--absolute] [--threshold 1mm/s] [--json]\n"
    "  --sankey FIG.png|svg|pdf   also draw the lift's Sankey diagram (the paper's Fig 14)\n"
    "  --cylinder NAME            a machine's zone: the cylinder whose motion sets the phases;\n"
    "                             the ledger is its zone's, fed by the DC power its drives\n"
    "                             draw from the bus (needed where the model has several)\n"
    "  --machine                  the whole machine instead: each zone's draw from and return\n"
    "                             to the bus and its losses, the bus with its storage and\n"
    "                             sources, the regenerated energy other zones used at once\n"
    "  --shift DURATION           with --machine: the cycle repeated over a shift (e.g. 8h):\n"
    "                             battery kWh, fuel litres and SOC change per shift\n\n"
    "The energy audit of the paper's section 6 per phase (lift, lower, hold: by the piston's\n"
    "speed) and in total: E_pot = m g dH, E_mech = integral of T Omega, E_hydr = integral\n"
    "of p v A, the electrical input, efficiencies, and the losses as in the Sankey diagram.\n\n"
    "measured data: a CSV with a header row; --map names its columns and their units:\n"
    "  time, torque, speed, position, pressure (cap side)   required\n"
    "  pressure_rod, voltage, current                       optional\n"
    "  e.g. --map time=t_s --map torque=T_Nm --map speed=n:rpm --map position=x:mm\n"
    "       --map pressure=p1:bar --map voltage=U:V --map current=I:A\n"
    "  --mass, --piston-diameter, --rod-diameter give the load and the areas, or --model\n"
    "  takes them from a model file; pressures are taken as gauge unless --absolute.\n";

static const char *const keys[] = {"time", "torque", "speed", "position", "pressure",
                                   "pressure_rod", "voltage", "current"};
static const char *const si[] = {"s", "N.m", "rad/s", "m", "Pa", "Pa", "V", "A"};
#define NKEYS 8

static void row(const char *label, const ddh_audit *a, double (*get)(const ddh_audit_phase *),
                double scale) {
  printf("  %-28s", label);
  for (int q = 0; q < DDH_PHASES; q++) {
    double v = get(&a->ph[q]);
    char b[48];
    printf(" %10s", isnan(v) ? "-" : cli_fixed(b, scale * v, 2));
  }
  printf("\n");
}

#define GETTER(name, expr)                                 \
  static double name(const ddh_audit_phase *p) {           \
    return expr;                                           \
  }
GETTER(g_dur, p->duration)
GETTER(g_travel, p->travel)
GETTER(g_el, p->e_electrical)
GETTER(g_dc, p->e_dc_in)
GETTER(g_rg, p->e_regen)
GETTER(g_mech, p->e_mech)
GETTER(g_hydr, p->e_hydr)
GETTER(g_pot, p->e_pot)
GETTER(g_other, p->other)
GETTER(g_eff, p->eff_total)
GETTER(g_effm, p->eff_machine)
GETTER(g_effh, p->eff_hydromech)
static int loss_k;
static double g_loss(const ddh_audit_phase *p) { return p->loss[loss_k]; }

/* the lift's Sankey: the electrical input split into the machine, hydro-mechanical losses,
 * what was stored meanwhile and the potential energy gained */
typedef struct band {
  const char *name;
  double j;
} band;

static int sankey(const ddh_audit *a, band *b, double *input) {
  const ddh_audit_phase *p = &a->ph[DDH_PHASE_LIFT];
  int n = 0;
  *input = isnan(p->e_electrical) ? p->e_mech : p->e_electrical;
  if (a->simulated) {
    b[n++] = (band){"electrical machine", p->loss[DDH_LOSS_MACHINE]};
    double hm = 0;
    for (int g = DDH_LOSS_PUMP_VOL; g <= DDH_LOSS_ACCUMULATOR; g++) {
      hm += p->loss[g];
    }
    b[n++] = (band){"hydro-mechanical", hm};
    b[n++] = (band){"stored", p->other};
  } else {
    if (!isnan(p->e_electrical)) {
      b[n++] = (band){"electrical machine", p->e_electrical - p->e_mech};
    }
    b[n++] = (band){"hydro-mechanical", p->e_mech - p->e_pot};
  }
  b[n++] = (band){"potential energy", p->e_pot};
  return n;
}

/* a JSON number; JSON has no NaN or infinity: null */
static void jnum(double v) {
  isfinite(v) ? printf("%.10g", v) : printf("null");
}

static void print_json(const char *source, const ddh_audit *a, const char *cylinder) {
  printf("{\n  \"source\": \"%s\",\n", source);
  if (cylinder) { /* a simulation: the cylinder that sets the phases, and its zone */
    printf("  \"cylinder\": \"%s\",\n  \"zone\": %d,\n", cylinder, a->zone); /* names are
                                                                            identifiers */
  }
  printf("  \"phases\": {");
  for (int q = 0; q < DDH_PHASES; q++) {
    const ddh_audit_phase *p = &a->ph[q];
    double v[] = {p->duration, p->travel, p->e_electrical, p->e_dc_in, p->e_regen, p->e_mech,
                  p->e_hydr, p->e_pot, p->other, p->eff_total, p->eff_machine, p->eff_hydromech};
    const char *k[] = {"duration_s", "travel_m", "electrical_J", "dc_in_J", "regenerated_J",
                       "E_mech_J", "E_hydr_J", "E_pot_J", "stored_J", "efficiency",
                       "efficiency_machine", "efficiency_hydromechanical"};
    printf("%s\n    \"%s\": {", q ? "," : "", ddh_phase_name[q]);
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
      printf("%s\"%s\": ", i ? ", " : "", k[i]);
      jnum(v[i]);
    }
    printf(", \"losses_J\": {");
    for (int g = 0; g < DDH_LOSS_GROUPS; g++) {
      printf("%s\"%s\": ", g ? ", " : "", ddh_loss_group_name[g]);
      jnum(p->loss[g]);
    }
    printf("}}");
  }
  band b[8];
  double input;
  int n = sankey(a, b, &input);
  printf("\n  },\n  \"sankey_lift\": {\"input_J\": ");
  jnum(input);
  printf(", \"bands\": [");
  for (int i = 0; i < n; i++) {
    printf("%s{\"name\": \"%s\", \"J\": ", i ? ", " : "", b[i].name);
    jnum(b[i].j);
    printf(", \"share\": ");
    jnum(input != 0 ? b[i].j / input : 0.0);
    printf("}");
  }
  printf("]}\n}\n");
}

static void print_text(const char *what, const ddh_audit *a, double vth) {
  printf("energy audit of %s (%s; lift/lower: piston faster than %.3g mm/s)\n", what,
         a->simulated ? "simulated" : "measured", 1e3 * vth);
  printf("  %-28s %10s %10s %10s %10s\n", "", "lift", "lower", "hold", "total");
  row("duration [s]", a, g_dur, 1);
  row("travel [mm]", a, g_travel, 1e3);
  row("electrical, terminals [J]", a, g_el, 1);
  row("DC bus in [J]", a, g_dc, 1);
  row("DC bus regenerated [J]", a, g_rg, 1);
  row("E_mech = int T Omega [J]", a, g_mech, 1);
  row("E_hydr = int p v A [J]", a, g_hydr, 1);
  row("E_pot = m g dH [J]", a, g_pot, 1);
  if (a->simulated) {
    printf("  losses [J]\n");
    for (loss_k = 0; loss_k < DDH_LOSS_GROUPS; loss_k++) {
      char label[64];
      snprintf(label, sizeof label, "  %s", ddh_loss_group_name[loss_k]);
      row(label, a, g_loss, 1);
    }
    row("stored meanwhile [J]", a, g_other, 1);
  }
  row("efficiency [%]", a, g_eff, 100);
  row("  electrical machine [%]", a, g_effm, 100);
  row("  hydro-mechanical [%]", a, g_effh, 100);
  band b[8];
  double input;
  int n = sankey(a, b, &input);
  printf("lift, as the paper's Sankey (share of the %s input %.1f J):", isnan(a->ph[0].e_electrical) ? "mechanical" : "electrical", input);
  for (int i = 0; i < n; i++) {
    char pc[48];
    printf("%s %s %s %%", i ? "," : "", b[i].name,
           cli_fixed(pc, input != 0 ? 100 * b[i].j / input : 0.0, 1));
  }
  printf("\n");
}

/* the lift's Sankey as a figure */
static int draw_sankey(const char *path, const ddh_audit *a, const char *what) {
  band b[8];
  double input;
  int n = sankey(a, b, &input);
  ddh_sankey_band losses[8];
  int nl = 0;
  for (int i = 0; i < n - 1; i++) {
    losses[nl++] = (ddh_sankey_band){b[i].name, b[i].j};
  }
  char title[300];
  snprintf(title, sizeof title, "energy of the lift: %s", what);
  ddh_error err = {0};
  if (ddh_plot_sankey(path, title,
                      isnan(a->ph[DDH_PHASE_LIFT].e_electrical) ? "mechanical input" : "electrical input",
                      input, losses, nl, "potential energy", b[n - 1].j, 900, 520, &err)) {
    return cli_fail(&err);
  }
  return 0;
}

/* `--machine`: the whole machine's energy, as text or JSON */
static void machine_groups(const double *loss, bool json) {
  for (int g = 0, k = 0; g < DDH_LOSS_GROUPS; g++) {
    if (json) {
      printf("%s\"%s\": %.10g", g ? ", " : "", ddh_loss_group_name[g], loss[g]);
    } else if (fabs(loss[g]) >= 0.05) {
      printf("%s%s %.1f", k++ ? ", " : "", ddh_loss_group_name[g], loss[g]);
    }
  }
}

static int machine(const ddh_model *m, const char *path, double shift, bool json) {
  ddh_machine_audit a;
  ddh_error err = {0};
  if (ddh_machine_audit_simulate(m, NULL, &a, &err)) {
    return cli_fail(&err);
  }
  double cycles = shift > 0 ? shift / a.duration : NAN;
  double net_el = a.electrical - a.taken_back, dsoc = a.soc1 - a.soc0;
  double share = a.regenerated > 0 ? a.reused / a.regenerated : NAN;
  if (json) {
    printf("{\"model\": \"%s\", \"duration_s\": %.10g, \"zones\": [", path, a.duration);
    for (int z = 0; z < a.nzones; z++) {
      const ddh_machine_zone *q = &a.zone[z];
      printf("%s\n  {\"cylinder\": \"%s\", \"dc_in_J\": %.10g, \"dc_out_J\": %.10g, "
             "\"stored_J\": %.10g, \"losses_J\": {",
             z ? "," : "", q->cylinder >= 0 ? ddh_model_component_name(m, q->cylinder) : "",
             q->dc_in, q->dc_out, q->stored);
      machine_groups(q->loss, true);
      printf("}}");
    }
    printf("],\n \"bus\": {\"electrical_J\": %.10g, \"taken_back_J\": %.10g, \"fuel_J\": "
           "%.10g, \"stored_J\": %.10g, \"losses_J\": {",
           a.electrical, a.taken_back, a.fuel, a.bus_stored);
    machine_groups(a.bus_loss, true);
    printf("}},\n \"mechanisms\": {\"stored_J\": %.10g, \"boundary_J\": %.10g},\n"
           " \"regenerated_J\": %.10g, \"reused_J\": %.10g, \"retaken_J\": %.10g, "
           "\"reused_share\": ",
           a.mech_stored, a.mech_boundary, a.regenerated, a.reused, a.retaken);
    printf(isnan(share) ? "null" : "%.10g", share);
    printf(", \"supplied_J\": %.10g, \"residual_J\": %.10g", a.supplied, a.residual);
    printf(", \"soc_start\": ");
    printf(isnan(a.soc0) ? "null" : "%.10g", a.soc0);
    printf(", \"soc_end\": ");
    printf(isnan(a.soc1) ? "null" : "%.10g", a.soc1);
    printf(", \"fuel_kg\": ");
    printf(isnan(a.fuel_mass) ? "null" : "%.10g", a.fuel_mass);
    printf(", \"fuel_L\": ");
    printf(isnan(a.fuel_volume) ? "null" : "%.10g", 1e3 * a.fuel_volume);
    if (shift > 0) {
      printf(",\n \"shift\": {\"duration_s\": %.10g, \"cycles\": %.10g, "
             "\"battery_kWh\": %.10g, \"fuel_L\": ",
             shift, cycles, cycles * net_el / 3.6e6);
      printf(isnan(a.fuel_volume) ? "null" : "%.10g", cycles * 1e3 * a.fuel_volume);
      printf(", \"soc_change\": ");
      printf(isnan(dsoc) ? "null" : "%.10g", cycles * dsoc);
      printf("}");
    }
    printf("}\n");
    ddh_machine_audit_free(&a);
    return 0;
  }
  printf("machine energy of %s (simulated, %.3g s)\n", path, a.duration);
  printf("  supplied [J]: electrical %.1f (taken back %.1f), fuel %.1f\n", a.electrical,
         a.taken_back, a.fuel);
  printf("  %-22s %10s %10s %10s  losses [J]\n", "zone (its cylinder)", "drawn", "returned",
         "stored");
  for (int z = 0; z < a.nzones; z++) {
    const ddh_machine_zone *q = &a.zone[z];
    printf("  %-22s %10.1f %10.1f %10.1f  ",
           q->cylinder >= 0 ? ddh_model_component_name(m, q->cylinder) : "(no cylinder)",
           q->dc_in, q->dc_out, q->stored);
    machine_groups(q->loss, false);
    printf("\n");
  }
  printf("  %-22s %10s %10s %10.1f  ", "bus, storage, sources", "", "", a.bus_stored);
  machine_groups(a.bus_loss, false);
  printf("\n");
  if (a.mech_stored != 0.0 || a.mech_boundary != 0.0) { /* a front its units share */
    printf("  %-22s %10s %10s %10.1f  work against outside forces %.1f J\n", "mechanisms", "",
           "", a.mech_stored, a.mech_boundary);
  }
  if (a.regenerated > 0) {
    printf("  regenerated by the zones %.1f J: other zones used %.1f J of it at once (%.1f %%), "
           "the zones took back %.1f J themselves within %g s, the sources and batteries "
           "took %.1f J\n",
           a.regenerated, a.reused, 100 * share, a.retaken, a.interval, a.taken_back);
  }
  if (!isnan(a.soc0)) {
    printf("  battery state of charge %.3f %% -> %.3f %%\n", 100 * a.soc0, 100 * a.soc1);
  }
  if (!isnan(a.fuel_mass)) {
    printf("  fuel %.4g kg, %.4g L\n", a.fuel_mass, 1e3 * a.fuel_volume);
  }
  printf("  balance: residual %.3g J (%.2g %% of the %.1f J supplied)\n", a.residual,
         a.supplied > 0 ? 100 * a.residual / a.supplied : 0.0, a.supplied);
  if (shift > 0) {
    printf("per shift of %.4g h (%.1f cycles):", shift / 3600, cycles);
    if (a.electrical != 0.0) {
      printf(" battery %.4g kWh", cycles * net_el / 3.6e6);
    }
    if (!isnan(a.fuel_volume)) {
      printf(", fuel %.4g L", cycles * 1e3 * a.fuel_volume);
    }
    if (!isnan(dsoc)) {
      printf(", state of charge %+.2f %%", 100 * cycles * dsoc);
    }
    printf("\n");
  }
  ddh_machine_audit_free(&a);
  return 0;
}

static int parse_q(const char *cmd, const char *text, const char *unit, double *v) {
  ddh_error err = {0};
  if (ddh_parse_quantity(text, unit, v, &err)) {
    return cli_usage_error(cmd, "%s", err.msg);
  }
  return 0;
}

int cmd_energy(int argc, char **argv) {
  const char *cylinder = NULL;
  cli_model_opts mo = {0};
  const char *measured = NULL, *model_for_data = NULL, *sankey_path = NULL;
  const char *col[NKEYS] = {0}, *unit[NKEYS] = {0};
  char mapbuf[NKEYS][256];
  double vth = 1e-3, mass = NAN, dp = NAN, dr = NAN, shift = 0;
  bool json = false, absolute = false, whole = false;
  for (int i = 1; i < argc; i++) {
    const char *v;
    int rc = -1;
    if (cli_take_common(argc, argv, &i, &mo, "energy", help, &rc)) {
      if (rc >= 0) {
        return rc;
      }
      continue;
    }
    if (strcmp(argv[i], "--json") == 0) {
      json = true;
    } else if (strcmp(argv[i], "--machine") == 0) {
      whole = true;
    } else if ((v = cli_value(argc, argv, &i, "--shift"))) {
      if (parse_q("energy", v, "s", &shift)) {
        return 2;
      }
      if (!(shift > 0)) {
        return cli_usage_error("energy", "--shift %s: a duration above 0, e.g. 8h", v);
      }
    } else if (strcmp(argv[i], "--absolute") == 0) {
      absolute = true;
    } else if ((v = cli_value(argc, argv, &i, "--measured"))) {
      measured = v;
    } else if ((v = cli_value(argc, argv, &i, "--sankey"))) {
      sankey_path = v;
    } else if ((v = cli_value(argc, argv, &i, "--model"))) {
      model_for_data = v;
    } else if ((v = cli_value(argc, argv, &i, "--cylinder"))) {
      cylinder = v;
    } else if ((v = cli_value(argc, argv, &i, "--threshold"))) {
      if (parse_q("energy", v, "m/s", &vth)) {
        return 2;
      }
      if (!(vth > 0)) {
        return cli_usage_error("energy", "--threshold %s: a piston speed above 0, e.g. 1mm/s", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--mass"))) {
      if (parse_q("energy", v, "kg", &mass)) {
        return 2;
      }
    } else if ((v = cli_value(argc, argv, &i, "--piston-diameter"))) {
      if (parse_q("energy", v, "m", &dp)) {
        return 2;
      }
    } else if ((v = cli_value(argc, argv, &i, "--rod-diameter"))) {
      if (parse_q("energy", v, "m", &dr)) {
        return 2;
      }
    } else if ((v = cli_value(argc, argv, &i, "--map"))) {
      const char *eq = strchr(v, '=');
      int kk = -1;
      for (int j = 0; eq && j < NKEYS; j++) {
        if (strlen(keys[j]) == (size_t)(eq - v) && strncmp(v, keys[j], (size_t)(eq - v)) == 0) {
          kk = j;
        }
      }
      if (kk < 0 || !eq[1]) {
        return cli_usage_error("energy", "--map %s: expected KEY=COLUMN[:UNIT] with KEY one of "
                               "time, torque, speed, position, pressure, pressure_rod, voltage, "
                               "current", v);
      }
      snprintf(mapbuf[kk], sizeof mapbuf[kk], "%s", eq + 1);
      char *colon = strrchr(mapbuf[kk], ':');
      if (colon) {
        *colon = 0;
        unit[kk] = colon + 1;
      }
      col[kk] = mapbuf[kk];
    } else {
      return cli_usage_error("energy", "unknown or incomplete option \"%s\"", argv[i]);
    }
  }
  if (sankey_path && !ddh_plot_format(sankey_path)) {
    return cli_usage_error("energy", "--sankey %s: a figure is .png, .svg or .pdf", sankey_path);
  }
  if (cli_check_output("energy", sankey_path, mo.model, measured) ||
      cli_check_output("energy", sankey_path, model_for_data, NULL)) {
    return 2;
  }
  ddh_error err = {0};
  ddh_audit a;
  if (shift > 0 && !whole) {
    return cli_usage_error("energy", "--shift goes with --machine");
  }
  if (whole && (measured || cylinder || sankey_path)) {
    return cli_usage_error("energy", "--machine audits a simulated model whole: no --measured, "
                           "--cylinder or --sankey with it");
  }
  if (!measured) {
    if (!mo.model) {
      return cli_usage_error("energy", "missing MODEL file (or --measured FILE.csv)");
    }
    ddh_model *m = cli_load(&mo);
    if (!m) {
      return 1;
    }
    if (whole) {
      int rc = machine(m, mo.model, shift, json);
      ddh_model_free(m);
      return rc;
    }
    ddh_status st = ddh_audit_simulate_zone(m, NULL, vth, cylinder, &a, &err);
    char what[1200];
    if (!st && a.zone >= 0) {
      snprintf(what, sizeof what, "%s, the zone of %s", mo.model,
               ddh_model_component_name(m, a.cylinder));
    } else {
      snprintf(what, sizeof what, "%s", mo.model);
    }
    const char *cname = st ? "" : ddh_model_component_name(m, a.cylinder);
    char cbuf[200];
    snprintf(cbuf, sizeof cbuf, "%s", cname ? cname : "");
    ddh_model_free(m);
    if (st) {
      return cli_fail(&err);
    }
    if (json) {
      print_json("simulation", &a, cbuf);
    } else {
      print_text(what, &a, vth);
    }
    return sankey_path ? draw_sankey(sankey_path, &a, mo.model) : 0;
  }
  /* measured data */
  for (int j = 0; j < 5; j++) {
    if (!col[j]) {
      return cli_usage_error("energy", "--measured needs --map %s=COLUMN[:UNIT]", keys[j]);
    }
  }
  if (model_for_data || mo.model) {
    cli_model_opts m2 = mo;
    m2.model = model_for_data ? model_for_data : mo.model;
    ddh_model *m = cli_load(&m2);
    if (!m) {
      return 1;
    }
    for (int i = 0; i < ddh_model_component_count(m); i++) {
      char key[160];
      const char *n = ddh_model_component_name(m, i);
      const char *t = ddh_model_component_type(m, i);
      if (strcmp(t, "cylinder") == 0) {
        snprintf(key, sizeof key, "%s.piston_diameter", n);
        if (isnan(dp)) {
          ddh_model_param(m, key, &dp);
        }
        snprintf(key, sizeof key, "%s.rod_diameter", n);
        if (isnan(dr)) {
          ddh_model_param(m, key, &dr);
        }
      } else if (strcmp(t, "mass") == 0 && isnan(mass)) {
        snprintf(key, sizeof key, "%s.mass", n);
        ddh_model_param(m, key, &mass);
      }
    }
    ddh_model_free(m);
  }
  if (isnan(mass) || isnan(dp)) {
    return cli_usage_error("energy", "--measured needs --mass and --piston-diameter (or --model)");
  }
  if (col[5] && isnan(dr)) {
    return cli_usage_error("energy", "a rod-side pressure needs --rod-diameter (or --model)");
  }
  if (!(mass > 0) || !(dp > 0) || (!isnan(dr) && !(dr > 0 && dr < dp))) {
    return cli_usage_error("energy",
                           "--mass %g kg, --piston-diameter %g m, --rod-diameter %g m: the mass "
                           "and the piston positive, the rod positive and thinner than the piston",
                           mass, dp, dr);
  }
  const char *names[NKEYS], *units[NKEYS], *sis[NKEYS];
  int idx[NKEYS], nc = 0;
  for (int j = 0; j < NKEYS; j++) {
    idx[j] = -1;
    if (col[j]) {
      idx[j] = nc;
      names[nc] = col[j];
      units[nc] = unit[j] ? unit[j] : "";
      sis[nc] = si[j];
      nc++;
    }
  }
  double *data[NKEYS] = {0};
  int n = 0;
  if (ddh_csv_read(measured, nc, names, units, sis, data, &n, &err)) {
    return cli_fail(&err);
  }
  ddh_series s = {0};
  s.n = n;
  const double **slot[NKEYS] = {&s.t, &s.torque, &s.speed, &s.position, &s.p_cap, &s.p_rod,
                                &s.voltage, &s.current};
  for (int j = 0; j < NKEYS; j++) {
    *slot[j] = idx[j] >= 0 ? data[idx[j]] : NULL;
  }
  s.mass = mass;
  s.gravity = 9.81;
  s.a1 = 0.25 * 3.14159265358979323846 * dp * dp;
  s.a3 = isnan(dr) ? 0 : s.a1 - 0.25 * 3.14159265358979323846 * dr * dr;
  s.p_ambient = absolute ? 101325.0 : 0.0;
  int rc = 0;
  if (ddh_audit_series(&s, vth, &a, &err)) {
    rc = cli_fail(&err);
  } else {
    json ? print_json("measured", &a, NULL) : print_text(measured, &a, vth);
    rc = sankey_path ? draw_sankey(sankey_path, &a, measured) : 0;
  }
  for (int k = 0; k < nc; k++) {
    free(data[k]);
  }
  return rc;
}

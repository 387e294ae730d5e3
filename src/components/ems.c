/* ems.c - the energy management of a hybrid machine: a rule-based controller with its own
 * sample clock that starts and stops a genset by the battery's state of charge and, while
 * it runs, makes its generator a power follower (docs/components/ems.md):
 *   start below start_soc, stop above stop_soc (or when the bus is above max_voltage);
 *   P_gen = clamp(P_load + K (SOC_target - SOC), P_min, P_max),  P_load = V i_batt + P_gen'
 * where P_load is what the bus takes from its sources at the sample (the battery's terminal
 * power and the generator's last command); the generator takes load only once the engine
 * has run up to 90 % of its governed speed. It commands the engine's `running` and the
 * generator's `power_ref` inputs, and holds its state between samples. */
#include "internal.h"

#include <string.h>

#define S ddh_ems
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"battery", P_COMP, offsetof(S, battery), "", "", NAN, 0, 0, PF_REQ,
     "the battery whose state of charge it manages"},
    {"engine", P_COMP, offsetof(S, engine), "", "", NAN, 0, 0, PF_REQ, "the genset's engine"},
    {"generator", P_COMP, offsetof(S, generator), "", "", NAN, 0, 0, PF_REQ,
     "the genset's generator"},
    PR(ts, "sample_time", "s", "ms", 0.1, 1e-4, 100, 0, "its sample period"),
    PR(soc_on, "start_soc", "1", "%", 0.3, 0, 1, 0, "it starts the genset below this SOC"),
    PR(soc_off, "stop_soc", "1", "%", 0.7, 0, 1, 0, "and stops it above this SOC"),
    PR(soc_target, "target_soc", "1", "%", 0.6, 0, 1, 0, "the SOC the power follower steers to"),
    PR(gain, "soc_gain", "W", "kW", 20e3, 0, 1e9, 0,
       "the follower's extra power per unit of SOC below the target"),
    PR(pmin, "min_power", "W", "kW", 0, 0, 1e9, 0, "the genset's lowest power while it runs"),
    PR(pmax, "max_power", "W", "kW", NAN, 0, 1e9, PF_REQ | PF_LOX, "and its highest"),
    PR(vmax, "max_voltage", "V", "V", NAN, 0, 1e5, PF_OPT | PF_LOX,
       "above this bus voltage it stops the genset (regenerated power has nowhere to go)"),
};
#undef PR

static const ddh_chan chans[] = {
    {"running", "1", "genset on (1) or off (0)"},
    {"power_ref", "W", "the generator's power command"},
};
enum { DS_ON, DS_PREF, DS_SOC, DS_N };

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  const S *e = &c->u.ems;
  const struct {
    int idx;
    const ddh_ctype *t;
    const char *key;
  } want[] = {{e->battery, &ddh_type_battery, "battery"},
              {e->engine, &ddh_type_engine, "engine"},
              {e->generator, &ddh_type_generator, "generator"}};
  for (int k = 0; k < 3; k++) {
    if (m->comp[want[k].idx].type != want[k].t) {
      return ddh_fail(err, DDH_ERR_NETLIST, "%s:%d: %s.%s: \"%s\" is a %s, not a %s", c->file,
                      c->line, c->name, want[k].key, m->comp[want[k].idx].name,
                      m->comp[want[k].idx].type->name, want[k].t->name);
    }
  }
  if (!(e->soc_on < e->soc_off)) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s:%d: %s: start_soc (%g %%) must be below stop_soc (%g %%)", c->file,
                    c->line, c->name, 100 * e->soc_on, 100 * e->soc_off);
  }
  if (!(e->pmin <= e->pmax)) {
    return ddh_fail(err, DDH_ERR_RANGE, "%s:%d: %s: min_power (%g W) must be at most max_power (%g W)",
                    c->file, c->line, c->name, e->pmin, e->pmax);
  }
  if (m->comp[e->generator].u.generator.shaft != m->comp[e->engine].u.engine.shaft) {
    return ddh_fail(err, DDH_ERR_NETLIST, "%s:%d: %s: generator \"%s\" is not on engine \"%s\"'s shaft",
                    c->file, c->line, c->name, m->comp[e->generator].name,
                    m->comp[e->engine].name);
  }
  return DDH_OK;
}

static double period(const ddh_comp *c) { return c->u.ems.ts; }

/* it starts with the genset off; its first sample, at t = 0, starts it if the battery is
 * below its start threshold */
static void sample_reset(const ddh_model *m, const ddh_comp *c, double *ds) {
  (void)m;
  (void)c;
  memset(ds, 0, DS_N * sizeof *ds);
}

static void sample(const ddh_model *m, const ddh_comp *c, double t, const double *x, ddh_work *w,
                   double *ds) {
  (void)t;
  const S *e = &c->u.ems;
  const ddh_comp *b = &m->comp[e->battery];
  double soc, i = ddh_battery_reading(m, b, x, &soc);
  double v = ddh_node_p(m, b->u.battery.port, x);
  bool on = ds[DS_ON] > 0.5;
  if (!on && soc < e->soc_on) {
    on = true;
  } else if (on && (soc > e->soc_off || (!isnan(e->vmax) && v > e->vmax))) {
    on = false;
  }
  /* the generator takes load once the engine has run up to 90 % of its governed speed */
  const ddh_engine *en = &m->comp[e->engine].u.engine;
  bool up = ddh_node_p(m, en->shaft, x) >= 0.9 * en->speed_ref;
  double pref = 0.0;
  if (on && up) {
    double load = v * i + ds[DS_PREF]; /* what the bus takes from its sources */
    pref = load + e->gain * (e->soc_target - soc);
    pref = pref < e->pmin ? e->pmin : (pref > e->pmax ? e->pmax : pref);
  }
  ds[DS_ON] = on ? 1.0 : 0.0;
  ds[DS_PREF] = pref;
  ds[DS_SOC] = soc;
  w->in_cmd[e->engine] = on ? 1.0 : 0.0;
  w->in_cmd[e->generator] = pref;
}

static void out(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w,
                double *y) {
  (void)m;
  (void)x;
  const S *e = &c->u.ems;
  y[0] = w->in_cmd[e->engine] > 0.5 ? 1.0 : 0.0;
  y[1] = isnan(w->in_cmd[e->generator]) ? 0.0 : w->in_cmd[e->generator];
}

const ddh_ctype ddh_type_ems = {
    .name = "ems",
    .summary = "energy management: genset on/off by SOC, power follower (own sample clock)",
    .par = params,
    .npar = (int)(sizeof params / sizeof params[0]),
    .ny = 2,
    .y = chans,
    .setup = setup,
    .out = out,
    .nds = DS_N,
    .period = period,
    .sample_reset = sample_reset,
    .sample = sample,
};

/* thermal.c - the duty cycle's thermal equilibrium (ddh_thermal_simulate): the model's
 * scenario repeated (scenario.repeat) cycle after cycle until no thermal node's temperature
 * moves by more than a tolerance over a cycle, or a cycle or time limit; then per thermal
 * node its temperature at the end (and, where the limit came first, the equilibrium
 * extrapolated from the geometric decay of the last cycles' changes) and the time it took to
 * cover 95 % of its rise; the mean loss power, the heat the losses put into the oil's
 * thermal node; and the cooling power that would hold the oil at a limit.
 *
 * Settled, as machine standards put it (IEC 60034-1: a few kelvin an hour at most), when
 * no node's temperature changes faster than a rate (default 1 K/h) over a block of about ten
 * minutes of duty. Late in the approach the slowest time constant tau rules and the change
 * per block falls geometrically, d_k = q d_(k-1), q = exp(-block/tau): what is left of the
 * rise is d_k q / (1 - q), added to the last temperature for the equilibrium (not where q
 * is near 1: a creep of the cycle itself, which an open-loop speed profile has).
 *
 * The oil's node is the thermal node that the most hydraulic nodes name (thermal:). The
 * cooling power assumes what a lumped linear network gives: the oil's losses P leave it
 * through a conductance G to the ambient, so T_eq - T_a = P / G; held at T_lim < T_eq, the
 * conductance takes G (T_lim - T_a) and a cooler the rest, P (T_eq - T_lim)/(T_eq - T_a)
 * (the losses' own change with the viscosity at T_lim is left out).
 *
 * A model without thermal nodes gets a lumped network: its oil one node of heat capacity C
 * (default: the oil's mass times its specific heat) through a conductance G to the air at
 * T_a, heated by the losses of the hydraulic side (pumps, cylinders, valves, hoses,
 * accumulators; not the motor's or the converter's). The cycle is short against C/G, so
 * the oil's temperature hardly moves within one: P(T), the mean of those losses over one
 * cycle run from the model's initial state with all its oil at T (fluid.temperature), is
 * the heat at T, and the equilibrium solves T = T_a + P(T)/G by secant steps (one run for a
 * constant viscosity); the approach is C dT/dt = P(T) - G (T - T_a). Each run starting from
 * the initial state, an open-loop cycle that creeps (leakage) does not drift away. */
#include "sim/data.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ddh_thermal_result_free(ddh_thermal_result *r) {
  if (r) {
    free(r->node);
    free(r->trace);
    r->node = NULL;
    r->trace = NULL;
  }
}

/* the thermal node the most hydraulic nodes name, -1 if none */
static int oil_node(const ddh_model *m) {
  int best = -1, most = 0;
  for (int i = 0; i < m->nnodes; i++) {
    int n = 0;
    for (int j = 0; j < m->nnodes; j++) {
      n += m->node[j].domain == DDH_DOMAIN_HYDRAULIC && m->node[j].thermal == i;
    }
    if (n > most) {
      best = i, most = n;
    }
  }
  return best;
}

/* the losses booked so far into thermal node k (its components' loss items) [J] */
static double losses_into(const ddh_model *m, const ddh_data *d, int k) {
  double s = 0.0;
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *c = &m->comp[i];
    for (int j = 0; c->heat == k && j < c->type->nq; j++) {
      s += m->qkind[c->q + j] == EQ_LOSS ? ddh_energy_item_value(m, d, c->q + j) : 0.0;
    }
  }
  return s;
}

/* ---------- a model without a thermal network: the quasi-static estimate ---------- */

/* the losses that heat the oil: pumps, gearboxes, cylinders, valves, hoses, accumulators
 * (not the electrical machines', converters', storage's, supply's or engines') */
static bool heats_oil(int g) {
  return g == DDH_LOSS_PUMP_VOL || g == DDH_LOSS_PUMP_HM || g == DDH_LOSS_CYLINDER ||
         g == DDH_LOSS_THROTTLING || g == DDH_LOSS_RELIEF || g == DDH_LOSS_ACCUMULATOR;
}

/* one cycle from the model's initial state with all its oil at temperature T [K]: the model
 * as an instance whose every hydraulic node names one thermal node held at T (so that the
 * datasheet coefficients keep their reference viscosity); the mean power of the losses that
 * heat the oil and of all losses [W], its cycle [s], oil mass [kg], specific heat */
typedef struct lump_run {
  double p_oil, p_all, cycle, mass, cp;
  bool walther;
} lump_run;

typedef struct lump_model {
  const char *path;
  const char *const *sets;
  int nsets;
  char *text; /* the wrapping model, "%.17g" where T goes */
} lump_model;

#define LUMP_OIL "ddh_lumped_oil"

static ddh_status lump_prepare(lump_model *lm, ddh_error *err) {
  ddh_model *m = NULL;
  ddh_status st = ddh_model_load(lm->path, lm->sets, lm->nsets, &m, err);
  if (st) {
    return st;
  }
  const char *base = strrchr(lm->path, '/');
  base = base ? base + 1 : lm->path;
  size_t cap = 512 + strlen(base) + (size_t)m->nnodes * (DDH_NAME_MAX + 32);
  lm->text = malloc(cap);
  if (!lm->text) {
    ddh_model_free(m);
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  if (strpbrk(base, "\"\\\n")) {
    ddh_model_free(m);
    return ddh_fail(err, DDH_ERR_ARG, "%s: a model file name without quotes or backslashes, please",
                    lm->path);
  }
  size_t n = (size_t)snprintf(lm->text, cap,
                              "name: lumped\ninstances:\n  unit:\n    model: \"%s\"\n"
                              "    prefix: \"\"\n    set: {",
                              base);
  int k = 0;
  for (int i = 0; i < m->nnodes; i++) {
    if (m->node[i].domain == DDH_DOMAIN_HYDRAULIC) {
      n += (size_t)snprintf(lm->text + n, cap - n, "%s%s.thermal: " LUMP_OIL, k++ ? ", " : "",
                            m->node[i].name);
    }
  }
  snprintf(lm->text + n, cap - n,
           "}\nnodes:\n  " LUMP_OIL ": {domain: thermal}\ncomponents:\n"
           "  " LUMP_OIL "_held: {type: ambient, port: " LUMP_OIL ", temperature: %%.17g K}\n");
  ddh_model_free(m);
  return DDH_OK;
}

static ddh_status lump_cycle(const lump_model *lm, double T, lump_run *o, ddh_error *err) {
  size_t cap = strlen(lm->text) + 64;
  char *text = malloc(cap);
  if (!text) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
  snprintf(text, cap, lm->text, T);
#pragma GCC diagnostic pop
  ddh_spec *s = NULL;
  ddh_model *m = NULL;
  ddh_data *d = NULL;
  ddh_status st = ddh_spec_load_string(text, lm->path, &s, err);
  free(text);
  for (int i = 0; !st && i < lm->nsets; i++) {
    st = ddh_spec_set(s, lm->sets[i], err);
  }
  st = st ? st : ddh_spec_set(s, "scenario.repeat=1", err);
  st = st ? st : ddh_model_compile(s, &m, err);
  ddh_spec_free(s);
  st = st ? st : ddh_data_create(m, &d, err);
  st = st ? st : ddh_simulate(m, d, NULL, NULL, NULL, err);
  if (!st) {
    double oil = 0.0, sum = 0.0;
    for (int i = 0; i < m->ncomps; i++) {
      const ddh_comp *c = &m->comp[i];
      for (int j = 0; j < c->type->nq; j++) {
        if (m->qkind[c->q + j] == EQ_LOSS) {
          double v = ddh_energy_item_value(m, d, c->q + j);
          sum += v;
          oil += heats_oil(ddh_equant_group(&c->type->q[j])) ? v : 0.0;
        }
      }
    }
    o->cycle = m->scen.cycle;
    o->p_oil = oil / o->cycle;
    o->p_all = sum / o->cycle;
    o->mass = ddh_oil_mass(m, d);
    o->cp = m->fluid.specific_heat;
    o->walther = m->fluid.walther;
  }
  ddh_data_free(d);
  ddh_model_free(m);
  return st;
}

/* T = T_a + P(T)/G by secant steps, each P(T) one cycle at T (one, with a constant
 * viscosity); then the lumped oil's approach C dT/dt = P(T) - G (T - T_a), P linear through
 * the last two evaluations, cycle by cycle until it settles at the rate */
static ddh_status lumped(const char *path, const char *const *sets, int nsets,
                         const ddh_thermal_opts *op, ddh_thermal_result *r, ddh_error *err) {
  const double ta = op->ambient > 0 ? op->ambient : 293.15;
  const double g = op->conductance > 0 ? op->conductance : 3.0;
  lump_model lm = {path, sets, nsets, NULL};
  lump_run a, b;
  double xa = ta;
  ddh_status st = lump_prepare(&lm, err);
  st = st ? st : lump_cycle(&lm, xa, &a, err);
  if (st) {
    free(lm.text);
    return st;
  }
  double ha = ta + a.p_oil / g - xa, xb = xa + ha, hb = 0.0;
  int runs = 1;
  b = a;
  while (a.walther) { /* with a constant viscosity P does not depend on T */
    st = lump_cycle(&lm, xb, &b, err);
    if (st) {
      free(lm.text);
      return st;
    }
    runs++;
    hb = ta + b.p_oil / g - xb;
    if (fabs(hb) < 1e-3) {
      break;
    }
    if (runs >= 12 || hb == ha) {
      free(lm.text);
      return ddh_fail(err, DDH_ERR_SOLVER,
                      "%s: the oil's equilibrium T = T_a + P(T)/G did not converge in %d "
                      "cycles (last %.6g K, %.3g K off): is G = %g W/K enough for losses that "
                      "grow with the temperature?",
                      path, runs, xb, hb, g);
    }
    double xn = xb - hb * (xb - xa) / (hb - ha);
    xa = xb, ha = hb, a = b;
    xb = xn;
  }
  free(lm.text);
  const double teq = xb + hb;
  const double c = op->heat_capacity > 0 ? op->heat_capacity : b.mass * b.cp;
  const double slope = runs >= 2 && xb != xa ? (b.p_oil - a.p_oil) / (xb - xa) : 0.0;
  if (!(g - slope > 0)) {
    return ddh_fail(err, DDH_ERR_SOLVER,
                    "%s: the oil's losses grow by %.3g W/K, faster than the conductance %g W/K "
                    "takes them away: no equilibrium", path, slope, g);
  }
  /* settled where the first-order approach (time constant C/(G - dP/dT)) is slower than
   * the rate */
  const double tau = c / (g - slope);
  double need = tau * log(fmax(fabs(teq - ta), 1e-12) / (tau * op->rate));
  int maxc = op->max_cycles;
  if (op->max_time > 0) {
    maxc = (int)fmin(maxc, ceil(op->max_time / b.cycle - 1e-9));
  }
  int cycles = need > 0 ? (int)ceil(need / b.cycle) + 1 : 1;
  cycles = cycles > maxc ? maxc : cycles;
  r->nnodes = 1;
  r->node = calloc(1, sizeof *r->node);
  r->trace = calloc((size_t)cycles + 1, sizeof *r->trace);
  if (!r->node || !r->trace) {
    ddh_thermal_result_free(r);
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  double T = ta;
  r->trace[0] = T;
  const int sub = 20;
  const double h = b.cycle / sub;
  for (int k = 1; k <= cycles; k++) { /* implicit Euler: linear in T */
    for (int s = 0; s < sub; s++) {
      T = (T + h / c * (b.p_oil - slope * xb + g * ta)) / (1.0 + h * (g - slope) / c);
    }
    r->trace[k] = T;
  }
  snprintf(r->node[0].name_buf, sizeof r->node[0].name_buf, "oil");
  r->node[0].name = r->node[0].name_buf;
  r->node[0].t_start = ta;
  r->node[0].t_end = T;
  r->node[0].t_eq = teq;
  r->node[0].t95 = NAN;
  for (int k = 0; k <= cycles; k++) {
    if (fabs(teq - r->trace[k]) <= 0.05 * fabs(teq - ta)) {
      r->node[0].t95 = k * b.cycle;
      break;
    }
  }
  r->method = 1;
  r->runs = runs;
  r->conductance = g;
  r->heat_capacity = c;
  r->cycles = cycles;
  r->cycle = b.cycle;
  r->time = cycles * b.cycle;
  r->settled = cycles < 2 || fabs(r->trace[cycles] - r->trace[cycles - 1]) / b.cycle < op->rate;
  r->oil = 0;
  r->ambient = ta;
  r->loss_power = b.p_all;
  r->oil_heat = b.p_oil + slope * (teq - xb);
  r->limit = op->limit;
  r->cooling = teq > op->limit && teq > ta ? r->oil_heat * (teq - op->limit) / (teq - ta) : 0.0;
  return DDH_OK;
}

ddh_status ddh_thermal_simulate(const char *path, const char *const *sets, int nsets,
                                const ddh_thermal_opts *o, ddh_thermal_result *r,
                                ddh_error *err) {
  memset(r, 0, sizeof *r);
  ddh_thermal_opts def = {.max_cycles = 2000, .max_time = 0, .rate = 1.0 / 3600.0, .limit = 333.15};
  const ddh_thermal_opts *op = o ? o : &def;
  if (!(op->max_cycles >= 1 && op->max_cycles <= 100000) || !(op->rate > 0) ||
      !(op->limit > 0) || !(op->max_time >= 0)) {
    return ddh_fail(err, DDH_ERR_ARG,
                    "ddh_thermal_simulate: max_cycles in [1, 100000], rate and limit above 0, "
                    "max_time 0 or above");
  }
  /* the model with its cycle repeated as often as the limits allow */
  const char **all = calloc((size_t)nsets + 2, sizeof *all);
  if (!all) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  for (int i = 0; i < nsets; i++) {
    all[i] = sets[i];
  }
  ddh_model *m = NULL;
  ddh_status st = ddh_model_load(path, all, nsets, &m, err);
  int cycles = op->max_cycles;
  if (!st && op->max_time > 0) {
    double want = ceil(op->max_time / m->scen.cycle - 1e-9);
    cycles = want < cycles ? (int)want : cycles;
  }
  char rep[64];
  snprintf(rep, sizeof rep, "scenario.repeat=%d", cycles < 1 ? 1 : cycles);
  all[nsets] = rep;
  if (!st) {
    ddh_model_free(m);
    m = NULL;
    st = ddh_model_load(path, all, nsets + 1, &m, err);
  }
  free(all);
  if (st) {
    return st;
  }
  int nth = 0;
  for (int i = 0; i < m->nnodes; i++) {
    nth += m->node[i].domain == DDH_DOMAIN_THERMAL && m->node[i].x >= 0;
  }
  if (nth == 0) { /* no network: the lumped oil */
    ddh_model_free(m);
    return lumped(path, sets, nsets, op, r, err);
  }
  r->nnodes = nth;
  r->cycle = m->scen.cycle;
  r->node = calloc((size_t)nth, sizeof *r->node);
  r->trace = calloc((size_t)(cycles + 1) * (size_t)nth, sizeof *r->trace);
  ddh_data *d = NULL;
  if (!r->node || !r->trace) {
    st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  st = st ? st : ddh_data_create(m, &d, err);
  st = st ? st : ddh_reset(m, d, NULL, err);
  int oil = oil_node(m);
  r->oil = -1;
  for (int i = 0, k = 0; !st && i < m->nnodes; i++) {
    if (m->node[i].domain == DDH_DOMAIN_THERMAL && m->node[i].x >= 0) {
      r->node[k].name = m->node[i].name;
      r->node[k].t_start = ddh_node_p(m, i, d->x);
      r->trace[k] = r->node[k].t_start;
      r->oil = i == oil ? k : r->oil;
      k++;
    }
  }
  /* the ambient: the mean of the held thermal nodes */
  double amb = 0.0;
  int namb = 0;
  for (int i = 0; i < m->nnodes; i++) {
    if (m->node[i].domain == DDH_DOMAIN_THERMAL && m->node[i].x < 0) {
      amb += ddh_node_p(m, i, d ? d->x : NULL);
      namb++;
    }
  }
  r->ambient = namb ? amb / namb : NAN;
  double loss_prev = 0.0, oil_prev = 0.0;
  double *left = calloc((size_t)nth, sizeof *left); /* what is left of each rise [K] */
  if (!left && !st) {
    st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  /* blocks of about ten minutes of duty, or one cycle */
  const int blk = m->scen.cycle >= 600.0 ? 1 : (int)ceil(600.0 / m->scen.cycle);
  int k = 0;
  while (!st && k < cycles) {
    k++;
    st = ddh_advance(m, d, k * m->scen.cycle, err);
    if (st) {
      break;
    }
    ddh_energy e;
    ddh_energy_get(m, d, &e);
    bool settled = k >= 2 * blk;
    for (int i = 0, j = 0; i < m->nnodes; i++) {
      if (m->node[i].domain == DDH_DOMAIN_THERMAL && m->node[i].x >= 0) {
        double T = ddh_node_p(m, i, d->x);
        double *tr = r->trace + (size_t)j;
        tr[(size_t)k * (size_t)nth] = T;
        if (k >= 2 * blk) {
          double d1 = T - tr[(size_t)(k - blk) * (size_t)nth];
          double d0 = tr[(size_t)(k - blk) * (size_t)nth] - tr[(size_t)(k - 2 * blk) * (size_t)nth];
          double q = d0 != 0 ? d1 / d0 : NAN;
          /* a geometric decay leaves d1 q / (1 - q); a creep (q near 1) or noise, nothing
           * that can be told */
          left[j] = q > 0 && q < 0.95 ? d1 * q / (1.0 - q) : 0.0;
          settled = settled && fabs(d1) / (blk * m->scen.cycle) < op->rate;
        }
        j++;
      }
    }
    r->loss_power = (e.losses - loss_prev) / m->scen.cycle;
    loss_prev = e.losses;
    double into = oil >= 0 ? losses_into(m, d, oil) : 0.0;
    r->oil_heat = (into - oil_prev) / m->scen.cycle;
    oil_prev = into;
    if (settled) {
      r->settled = 1;
      break;
    }
  }
  r->cycles = k;
  r->time = k * m->scen.cycle;
  /* the equilibrium: the last temperature and what is left of its rise; the time it
   * covered 95 % of its rise */
  for (int j = 0; !st && j < nth; j++) {
    double tk = r->trace[(size_t)k * (size_t)nth + (size_t)j];
    r->node[j].t_end = tk;
    r->node[j].t_eq = tk + left[j];
    double rise = r->node[j].t_eq - r->node[j].t_start;
    r->node[j].t95 = NAN;
    for (int c = 0; c <= k; c++) {
      double T = r->trace[(size_t)c * (size_t)nth + (size_t)j];
      if (fabs(r->node[j].t_eq - T) <= 0.05 * fabs(rise)) {
        r->node[j].t95 = c * m->scen.cycle;
        break;
      }
    }
  }
  free(left);
  r->limit = op->limit;
  r->cooling = 0.0;
  if (!st && r->oil >= 0 && !isnan(r->ambient)) {
    double teq = r->node[r->oil].t_eq;
    if (teq > op->limit && teq > r->ambient) {
      r->cooling = r->oil_heat * (teq - op->limit) / (teq - r->ambient);
    }
  }
  /* the names point into the model: copy them before it goes */
  for (int j = 0; !st && j < nth; j++) {
    snprintf(r->node[j].name_buf, sizeof r->node[j].name_buf, "%s", r->node[j].name);
    r->node[j].name = r->node[j].name_buf;
  }
  ddh_data_free(d);
  ddh_model_free(m);
  if (st) {
    ddh_thermal_result_free(r);
  }
  return st;
}

/* accumulator.c - gas-charged diaphragm accumulator on a node (no port resistance).
 *   p_g = p0 + d softplus((p - p0)/d),  d = band * p0   (the gas pressure: = p0 when empty)
 *   V_gas = V0 (p0 / p_g)^(1/n),  V_oil = V0 - V_gas,
 *   C = dV_oil/dp = V_gas / (n p_g) * sigmoid((p - p0)/d)
 * The softplus makes "empty" (p below precharge, V_oil = 0) smooth instead of a jump in C.
 * The gas stores E = (p_g V_gas - p0 V0)/(n - 1) (n = 1: p0 V0 ln(V0/V_gas)); the node
 * delivers p dV_oil, the difference (p - p_g) dV_oil is booked as a (tiny) loss.
 * Gas loss (a fault): from gas_loss_at the gas leaks out, p0(t) = p0 (1 - f (1 - e^(-s/tau))),
 * s = t - gas_loss_at. At fixed node pressure the oil volume then grows by
 * dV_oil/dp0 dp0/dt; that growth enters the node balance like a chamber's (so oil mass is
 * conserved), and the energy that leaves with the gas, dE/dt - p_g dV_oil/dt at fixed p,
 * is booked as a boundary flow. */
#include "internal.h"

#define S ddh_accumulator
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"port", P_NODE, offsetof(S, port), "", "", NAN, 0, 0, PF_REQ, "the node it sits on"},
    PR(volume, "volume", "m3", "L", NAN, 0, 10, PF_REQ | PF_LOX, "nominal (gas) volume"),
    PR(max_pressure, "max_pressure", "Pa", "MPa", NAN, 0, 1e9, PF_OPT | PF_LOX,
       "rated maximum pressure (datasheet); time above it is reported. Default: not rated"),
    PR(precharge, "precharge", "Pa", "MPa", NAN, 0, 1e9, PF_REQ | PF_LOX,
       "gas precharge pressure (absolute)"),
    PR(index, "polytropic_index", "", "", 1.4, 1.0, 2.0, 0,
       "polytropic index: 1 isothermal (slow), 1.4 adiabatic (fast)"),
    PR(band, "empty_band", "", "", 2e-3, 0, 0.1, PF_LOX,
       "width of the smooth empty/filling transition, fraction of precharge"),
    PR(gas_loss_at, "gas_loss_at", "s", "s", NAN, 0, 1e7, PF_OPT,
       "the gas starts leaking out at this time (a fault); default: never"),
    PR(gas_loss_fraction, "gas_loss_fraction", "", "", 0.9, 0, 1, PF_LOX | PF_HIX,
       "share of the gas that is lost in the end"),
    PR(gas_loss_time, "gas_loss_time", "s", "s", 0.2, 0, 1e4, PF_LOX,
       "time constant of the gas leak"),
};
#undef PR

static const ddh_equant quants[] = {
    {"gas_store", EQ_INFO, "net hydraulic work into the accumulator", 0},
    {"regularization", EQ_LOSS, "work of the smooth empty transition, (p - p_gas) dV_oil",
     DDH_LG(DDH_LOSS_ACCUMULATOR)},
    {"gas_escape", EQ_BOUNDARY, "energy that left with escaping gas (gas-loss fault)", 0},
};
static const ddh_chan chans[] = {
    {"oil_volume", "m3", "oil volume in the accumulator"},
    {"gas_volume", "m3", "gas volume"},
    {"gas_pressure", "Pa", "gas pressure"},
    {"flow", "m3_s", "oil flow into the accumulator"},
};

static double softplus(double z) { return z > 30 ? z : log1p(exp(z)); }
/* 1 / (1 + e^-z) rounds to exactly 1 beyond z = 37: skip the exp there (the usual case,
 * oil well above the precharge) */
static double sigmoid(double z) { return z > 37.0 ? 1.0 : 1.0 / (1.0 + exp(-z)); }

typedef struct gas {
  double pg, vg, voil, cap;
} gas;

/* the gas precharge at time t [Pa] and its rate [Pa/s] */
static double precharge_at(const S *a, double t, double *rate) {
  if (isnan(a->gas_loss_at) || t <= a->gas_loss_at) {
    *rate = 0.0;
    return a->precharge;
  }
  double e = exp(-(t - a->gas_loss_at) / a->gas_loss_time);
  *rate = -a->precharge * a->gas_loss_fraction * e / a->gas_loss_time;
  return a->precharge * (1.0 - a->gas_loss_fraction * (1.0 - e));
}

static gas state_at(const S *a, double p0, double p) {
  double d = a->band * p0;
  double z = (p - p0) / d;
  gas g;
  g.pg = p0 + d * softplus(z);
  g.vg = a->volume * pow(p0 / g.pg, 1.0 / a->index);
  g.voil = a->volume - g.vg;
  g.cap = g.vg / (a->index * g.pg) * sigmoid(z);
  return g;
}

static double energy_of(const S *a, double p0, const gas *g) {
  if (fabs(a->index - 1.0) < 1e-9) {
    return p0 * a->volume * log(a->volume / g->vg);
  }
  return (g->pg * g->vg - p0 * a->volume) / (a->index - 1.0);
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)m;
  (void)x;
  (void)dx;
  const S *a = &c->u.acc;
  double rate, p0 = precharge_at(a, t, &rate);
  double p = w->p[a->port];
  gas g = state_at(a, p0, p);
  w->vsp[a->port] += g.voil;
  w->cacc[a->port] += g.cap;
  double *s = w->sc + c->s;
  s[0] = g.voil;
  s[1] = g.vg;
  s[2] = g.pg;
  s[3] = g.cap;
  s[5] = 0.0; /* oil inflow at fixed p from the gas leak [m^3/s] */
  s[6] = 0.0; /* energy leaving with the gas [W] */
  if (rate != 0.0) {
    /* derivatives along p0 at fixed p, by central differences */
    double h = 1e-6 * p0;
    gas gp = state_at(a, p0 + h, p), gm = state_at(a, p0 - h, p);
    double dv = (gp.voil - gm.voil) / (2.0 * h);
    double de = (energy_of(a, p0 + h, &gp) - energy_of(a, p0 - h, &gm)) / (2.0 * h);
    s[5] = dv * rate;
    s[6] = g.pg * s[5] - de * rate;
    w->dvdt[a->port] += s[5];
  }
}

static void post(const ddh_model *m, const ddh_comp *c, const double *x, ddh_work *w) {
  (void)m;
  (void)x;
  const S *a = &c->u.acc;
  double *s = w->sc + c->s;
  double q = s[3] * w->pdot[a->port] + s[5];
  double p = w->p[a->port];
  s[4] = q;
  w->qd[c->q] = p * q;
  w->qd[c->q + 1] = (p - s[2]) * q;
  w->qd[c->q + 2] = s[6];
}

static void out(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w,
                double *y) {
  (void)m;
  (void)x;
  const double *s = w->sc + c->s;
  y[0] = s[0];
  y[1] = s[1];
  y[2] = s[2];
  y[3] = s[4];
}

static double stored(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w) {
  (void)m;
  (void)x;
  const S *a = &c->u.acc;
  double rate, p0 = precharge_at(a, w->t, &rate);
  gas g = state_at(a, p0, w->p[a->port]);
  return energy_of(a, p0, &g);
}

static const ddh_rating ratings[] = {
    {"max_pressure", 1, "Pa", "pressure at its port against its rating"}};

static void rate(const ddh_model *m, const ddh_comp *c, const double *x, double *value,
                 double *limit) {
  value[0] = ddh_node_p(m, c->u.acc.port, x);
  limit[0] = c->u.acc.max_pressure;
}

static int breaks(const ddh_model *m, const ddh_comp *c, double *t) {
  (void)m;
  t[0] = c->u.acc.gas_loss_at;
  return 1;
}

const ddh_ctype ddh_type_accumulator = {
    .name = "accumulator",
    .summary = "gas-charged diaphragm accumulator (polytropic, smooth when empty)",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .nq = 3, .q = quants,
    .ny = 4, .y = chans,
    .nscratch = 7,
    .eval = eval, .post = post, .out = out, .stored = stored,
    .nrat = 1, .rat = ratings, .rate = rate,
    .breaks = breaks,
};

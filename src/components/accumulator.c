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
 * is booked as a boundary flow.
 * With a thermal time constant tau (Pourmovahed and Otis' model) the gas is an ideal gas
 * with a temperature state T instead of the polytropic law: p_g V_g = p0 V0 T / T0, and
 *   m c_v dT/dt = -p_g dV_g/dt + m c_v (T_w - T) / tau,   m c_v = p0 V0 / (T0 (kappa - 1)),
 * with the shell at T_w (the heat node's temperature, else shell_temperature). The heat it
 * gives the shell is the loss `heat_exchange`; its store is the internal energy,
 * p0 V0 (T/T0 - 1)/(kappa - 1). Solved with the node's dp/dt: with V_g(p, T) and
 * a = dV_g/dp, b = dV_g/dT, dT/dt = alpha dp/dt + beta, where D = 1 + (kappa - 1) T b / V_g,
 * alpha = -(kappa - 1) T a / (V_g D), beta = (T_w - T) / (tau D); the oil sees the
 * capacitance -(a + b alpha) and a volume growth -b beta at fixed p. tau -> infinity is the
 * adiabatic polytropic (n = kappa), tau -> 0 the isothermal (n = 1). */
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
    PR(tau, "thermal_time_constant", "s", "s", NAN, 0, 1e6, PF_OPT | PF_LOX,
       "the gas's thermal time constant against its shell (about 1-10 s for small bladder "
       "accumulators): the gas's temperature is then a state and polytropic_index is not "
       "used. Default: the polytropic law"),
    PR(kappa, "heat_capacity_ratio", "", "", 1.4, 1.01, 2.0, 0,
       "the gas's c_p / c_v, with a thermal time constant (nitrogen: 1.4)"),
    PR(t_pre, "precharge_temperature", "K", "degC", 293.15, 150, 600, 0,
       "the temperature the precharge is given at"),
    PR(t_shell, "shell_temperature", "K", "degC", 293.15, 150, 600, 0,
       "the shell's temperature, with a thermal time constant and no heat: node (the gas "
       "starts at it)"),
};
#undef PR

static const ddh_equant quants[] = {
    {"gas_store", EQ_INFO, "net hydraulic work into the accumulator", 0},
    {"regularization", EQ_LOSS, "work of the smooth empty transition, (p - p_gas) dV_oil",
     DDH_LG(DDH_LOSS_ACCUMULATOR)},
    {"gas_escape", EQ_BOUNDARY, "energy that left with escaping gas (gas-loss fault)", 0},
    {"heat_exchange", EQ_LOSS, "heat the gas gives its shell (with a thermal time constant)",
     DDH_LG(DDH_LOSS_ACCUMULATOR)},
};
static const char *const xname[] = {"gas_temperature"};
static const double xnom[] = {300.0};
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

/* the ideal gas at temperature T: its precharge pressure p0 T / T0 when empty */
static gas state_thermal(const S *a, double p0, double T, double p) {
  double p0t = p0 * T / a->t_pre, d = a->band * p0t;
  double z = (p - p0t) / d;
  gas g;
  g.pg = p0t + d * softplus(z);
  g.vg = a->volume * p0t / g.pg;
  g.voil = a->volume - g.vg;
  g.cap = 0.0; /* (from the energy balance, in eval) */
  return g;
}

static double shell_temperature(const ddh_comp *c, const ddh_work *w) {
  return c->heat >= 0 ? w->p[c->heat] : c->u.acc.t_shell;
}

/* the gas's thermal model: alpha, beta of dT/dt = alpha dp/dt + beta, the capacitance and
 * the volume growth at fixed p it gives the oil, the heat to the shell [W] */
static void thermal(const S *a, double p0, double T, double p, double tw, gas *g,
                    double *alpha, double *beta, double *growth, double *heat) {
  *g = state_thermal(a, p0, T, p);
  double hp = 1e-6 * g->pg, ht = 1e-6 * T;
  double da = (state_thermal(a, p0, T, p + hp).vg - state_thermal(a, p0, T, p - hp).vg) / (2 * hp);
  double db = (state_thermal(a, p0, T + ht, p).vg - state_thermal(a, p0, T - ht, p).vg) / (2 * ht);
  double k1 = a->kappa - 1.0;
  double D = 1.0 + k1 * T * db / g->vg;
  *alpha = -k1 * T * da / (g->vg * D);
  *beta = (tw - T) / (a->tau * D);
  g->cap = -(da + db * *alpha);
  *growth = -db * *beta;
  *heat = p0 * a->volume / (a->t_pre * k1) * (T - tw) / a->tau;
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
  double *s = w->sc + c->s;
  if (c->nx > 0) { /* the thermal model */
    gas g;
    double alpha, beta, growth, heat;
    thermal(a, p0, x[c->x], p, shell_temperature(c, w), &g, &alpha, &beta, &growth, &heat);
    w->vsp[a->port] += g.voil;
    w->cacc[a->port] += g.cap;
    w->dvdt[a->port] += growth;
    s[0] = g.voil;
    s[1] = g.vg;
    s[2] = g.pg;
    s[3] = g.cap;
    s[5] = growth;
    s[6] = 0.0;
    s[7] = alpha;
    s[8] = beta;
    w->qd[c->q + 3] = heat;
    return;
  }
  gas g = state_at(a, p0, p);
  w->vsp[a->port] += g.voil;
  w->cacc[a->port] += g.cap;
  w->qd[c->q + 3] = 0.0;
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
  if (c->nx > 0) { /* the gas's temperature, with the node's dp/dt */
    w->dx[c->x] = s[7] * w->pdot[a->port] + s[8];
  }
}

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  (void)m;
  if (!isnan(c->u.acc.tau) && !isnan(c->u.acc.gas_loss_at)) {
    return ddh_fail(err, DDH_ERR_KEY,
                    "%s:%d: %s: gas_loss_at and thermal_time_constant: the gas-loss fault is "
                    "one of the polytropic model; give one of them",
                    c->file, c->line, c->name);
  }
  return DDH_OK;
}

static int nx_of(const ddh_model *m, const ddh_comp *c) {
  (void)m;
  return isnan(c->u.acc.tau) ? 0 : 1;
}

/* the gas at the shell's temperature */
static void init(const ddh_model *m, const ddh_comp *c, double *x) {
  if (c->nx > 0) {
    const ddh_node *h = c->heat >= 0 ? &m->node[c->heat] : NULL;
    x[c->x] = !h ? c->u.acc.t_shell : h->fixed ? h->p_fixed : isnan(h->t0) ? 293.15 : h->t0;
  }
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
  if (c->nx > 0) { /* the gas's internal energy */
    return p0 * a->volume * (x[c->x] / a->t_pre - 1.0) / (a->kappa - 1.0);
  }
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
    .nx = 1, .nx_of = nx_of, .xname = xname, .xnom = xnom,
    .nq = 4, .q = quants,
    .ny = 4, .y = chans,
    .nscratch = 9,
    .setup = setup, .init = init, .eval = eval, .post = post, .out = out, .stored = stored,
    .nrat = 1, .rat = ratings, .rate = rate,
    .breaks = breaks,
};

/* accumulator.c - gas-charged diaphragm accumulator on a node (no port resistance).
 *   p_g = p0 + d softplus((p - p0)/d),  d = band * p0   (the gas pressure: = p0 when empty)
 *   V_gas = V0 (p0 / p_g)^(1/n),  V_oil = V0 - V_gas,
 *   C = dV_oil/dp = V_gas / (n p_g) * sigmoid((p - p0)/d)
 * The softplus makes "empty" (p below precharge, V_oil = 0) smooth instead of a jump in C.
 * The gas stores E = (p_g V_gas - p0 V0)/(n - 1) (n = 1: p0 V0 ln(V0/V_gas)); the node
 * delivers p dV_oil, the difference (p - p_g) dV_oil is booked as a (tiny) loss. */
#include "internal.h"

#define S ddh_accumulator
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"port", P_NODE, offsetof(S, port), "", "", NAN, 0, 0, PF_REQ, "the node it sits on"},
    PR(volume, "volume", "m3", "L", NAN, 0, 10, PF_REQ | PF_LOX, "nominal (gas) volume"),
    PR(precharge, "precharge", "Pa", "MPa", NAN, 0, 1e9, PF_REQ | PF_LOX,
       "gas precharge pressure (absolute)"),
    PR(index, "polytropic_index", "", "", 1.4, 1.0, 2.0, 0,
       "polytropic index: 1 isothermal (slow), 1.4 adiabatic (fast)"),
    PR(band, "empty_band", "", "", 2e-3, 0, 0.1, PF_LOX,
       "width of the smooth empty/filling transition, fraction of precharge"),
};
#undef PR

static const ddh_equant quants[] = {
    {"gas_store", EQ_INFO, "net hydraulic work into the accumulator"},
    {"regularization", EQ_LOSS, "work of the smooth empty transition, (p - p_gas) dV_oil"},
};
static const ddh_chan chans[] = {
    {"oil_volume", "m3", "oil volume in the accumulator"},
    {"gas_volume", "m3", "gas volume"},
    {"gas_pressure", "Pa", "gas pressure"},
    {"flow", "m3_s", "oil flow into the accumulator"},
};

static double softplus(double z) { return z > 30 ? z : log1p(exp(z)); }
static double sigmoid(double z) { return 1.0 / (1.0 + exp(-z)); }

typedef struct gas {
  double pg, vg, voil, cap;
} gas;

static gas state_of(const S *a, double p) {
  double d = a->band * a->precharge;
  double z = (p - a->precharge) / d;
  gas g;
  g.pg = a->precharge + d * softplus(z);
  g.vg = a->volume * pow(a->precharge / g.pg, 1.0 / a->index);
  g.voil = a->volume - g.vg;
  g.cap = g.vg / (a->index * g.pg) * sigmoid(z);
  return g;
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)m;
  (void)t;
  (void)x;
  (void)dx;
  const S *a = &c->u.acc;
  gas g = state_of(a, w->p[a->port]);
  w->vsp[a->port] += g.voil;
  w->cacc[a->port] += g.cap;
  double *s = w->sc + c->s;
  s[0] = g.voil;
  s[1] = g.vg;
  s[2] = g.pg;
  s[3] = g.cap;
}

static void post(const ddh_model *m, const ddh_comp *c, const double *x, ddh_work *w) {
  (void)m;
  (void)x;
  const S *a = &c->u.acc;
  double *s = w->sc + c->s;
  double q = s[3] * w->pdot[a->port];
  double p = w->p[a->port];
  s[4] = q;
  w->qd[c->q] = p * q;
  w->qd[c->q + 1] = (p - s[2]) * q;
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
  gas g = state_of(a, w->p[a->port]);
  if (fabs(a->index - 1.0) < 1e-9) {
    return a->precharge * a->volume * log(a->volume / g.vg);
  }
  return (g.pg * g.vg - a->precharge * a->volume) / (a->index - 1.0);
}

const ddh_ctype ddh_type_accumulator = {
    .name = "accumulator",
    .summary = "gas-charged diaphragm accumulator (polytropic, smooth when empty)",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .order = 10,
    .nq = 2, .q = quants,
    .ny = 4, .y = chans,
    .nscratch = 5,
    .eval = eval, .post = post, .out = out, .stored = stored,
};

/* dc_load.c - a load on a DC node that draws a given current or power: the machine's
 * auxiliaries (cab, cooling fans, lights), or a test load (docs/components/dc_load.md).
 *   i = I              constant current, or
 *   i = P / V          constant power (nothing below 1 mV: a collapsed bus feeds nothing)
 * What it draws leaves the model: a boundary item of the ledger, as a tank's outflow is. */
#include "internal.h"

#define S ddh_dcload
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"port", P_NODE, offsetof(S, port), "", "", NAN, 0, 0, PF_REQ | PF_DC, "the DC node it draws from"},
    PR(current, "current", "A", "A", NAN, -1e6, 1e6, PF_OPT, "constant current drawn"),
    PR(power, "power", "W", "kW", NAN, -1e9, 1e9, PF_OPT, "constant power drawn"),
};
#undef PR

static const ddh_equant quants[] = {
    {"consumed", EQ_BOUNDARY, "energy it draws out of the model", 0},
};
static const ddh_chan chans[] = {{"current", "A", "current drawn"}, {"power", "W", "power drawn"}};

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  const S *l = &c->u.dcload;
  if (isnan(l->current) == isnan(l->power)) {
    return ddh_fail(err, DDH_ERR_KEY, "%s:%d: %s: give current or power, one of them", m->path,
                    c->line, c->name);
  }
  return DDH_OK;
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)t;
  (void)x;
  (void)dx;
  const S *l = &c->u.dcload;
  double v = w->p[l->port], set = w->in_cmd[c - m->comp]; /* an input overrides it */
  double cur = isnan(l->current) ? NAN : (isnan(set) ? l->current : set);
  double pw = isnan(l->power) ? NAN : (isnan(set) ? l->power : set);
  double i = !isnan(cur) ? cur : (v > 1e-3 ? pw / v : 0.0);
  w->idc[l->port] -= i;
  w->qd[c->q] = v * i;
  w->sc[c->s] = i;
  w->sc[c->s + 1] = v * i;
}

/* the current or power it draws, set while it runs: the one of the two it was given */
static const ddh_input inputs[] = {
    {"current", "current", "A", "the current it draws (a load given current:)", 0},
    {"power", "power", "W", "the power it draws (a load given power:)", 0},
};

static bool has_input(const S *l, int k) { return k == 0 ? !isnan(l->current) : !isnan(l->power); }

static ddh_status input(const ddh_model *m, const ddh_comp *c, int k, double value,
                        const double *x, double *xq, ddh_work *w) {
  (void)x;
  (void)xq;
  if (!has_input(&c->u.dcload, k)) {
    return DDH_ERR_KEY;
  }
  w->in_cmd[c - m->comp] = value;
  return DDH_OK;
}

static bool input_range(const ddh_model *m, const ddh_comp *c, int k, double *start, double *lo,
                        double *hi) {
  (void)m;
  const S *l = &c->u.dcload;
  *start = k == 0 ? l->current : l->power;
  *lo = k == 0 ? -1e6 : -1e9;
  *hi = -*lo;
  return has_input(l, k);
}

const ddh_ctype ddh_type_dc_load = {
    .name = "dc_load",
    .summary = "load drawing a constant current or power from a DC node (auxiliaries)",
    .par = params,
    .npar = (int)(sizeof params / sizeof params[0]),
    .nq = 1,
    .q = quants,
    .ny = 2,
    .y = chans,
    .nscratch = 2,
    .setup = setup,
    .eval = eval,
    .out = ddh_out_scratch,
    .nin = 2,
    .in = inputs,
    .input = input,
    .input_range = input_range,
};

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
  (void)m;
  (void)t;
  (void)x;
  (void)dx;
  const S *l = &c->u.dcload;
  double v = w->p[l->port];
  double i = !isnan(l->current) ? l->current : (v > 1e-3 ? l->power / v : 0.0);
  w->idc[l->port] -= i;
  w->qd[c->q] = v * i;
  w->sc[c->s] = i;
  w->sc[c->s + 1] = v * i;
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
};

/* dc_source.c - an ideal DC voltage source behind a series resistance, feeding a DC node:
 * a rectified grid, a battery's first approximation, a laboratory supply.
 *   i = (V_0 - V_bus) / R   into the node (with direction: supply_only, never below 0: a diode
 *                           rectifier, which regenerated power cannot flow back through)
 * Its output V_0 i is the model's electrical supply while positive and what the source
 * takes back while negative; R i^2 is its loss (docs/components/dc_source.md). */
#include "internal.h"

#define S ddh_dc_source
static const ddh_param params[] = {
    {"port", P_NODE, offsetof(S, port), "", "", NAN, 0, 0, PF_REQ | PF_DC, "the DC node it feeds"},
    {"voltage", P_REAL, offsetof(S, voltage), "V", "V", NAN, 0, 1e5, PF_REQ | PF_LOX,
     "open-circuit voltage"},
    {"resistance", P_REAL, offsetof(S, resistance), "ohm", "ohm", 0.05, 0, 1e6, PF_LOX,
     "series resistance (cables, internal resistance)"},
    {"direction", P_CHOICE, offsetof(S, one_way), "", "both|supply_only", 0, 0, 0, 0,
     "both: it takes energy back; supply_only: a diode rectifier, it cannot"},
};

static const ddh_equant quants[] = {
    {"supplied", EQ_SUPPLY, "energy the source delivers, V_0 i while i > 0", DDH_QR_DC_IN},
    {"absorbed", EQ_RETURN, "energy the source takes back, -V_0 i while i < 0", DDH_QR_DC_OUT},
    {"resistance", EQ_LOSS, "loss in its series resistance R i^2", DDH_LG(DDH_LOSS_SUPPLY)},
};
static const ddh_chan chans[] = {
    {"current", "A", "current into the DC node"},
    {"power", "W", "power of the ideal source V_0 i (negative: absorbing)"},
};

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)m;
  (void)t;
  (void)x;
  (void)dx;
  const S *p = &c->u.dcsrc;
  double i = (p->voltage - w->p[p->port]) / p->resistance;
  i = p->one_way && i < 0.0 ? 0.0 : i;
  w->idc[p->port] += i;
  double pw = p->voltage * i;
  double *q = w->qd + c->q;
  q[0] = pw > 0.0 ? pw : 0.0;
  q[1] = pw < 0.0 ? -pw : 0.0;
  q[2] = p->resistance * i * i;
  w->sc[c->s] = i;
  w->sc[c->s + 1] = pw;
}

const ddh_ctype ddh_type_dc_source = {
    .name = "dc_source",
    .summary = "ideal DC voltage source behind a series resistance, on a DC node",
    .par = params,
    .npar = (int)(sizeof params / sizeof params[0]),
    .nq = 3,
    .q = quants,
    .ny = 2,
    .y = chans,
    .nscratch = 2,
    .eval = eval,
    .out = ddh_out_scratch,
};

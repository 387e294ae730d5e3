/* dc_dc.c - a DC/DC converter from node a (its input: a battery's or supercapacitor's
 * voltage) to node b (its output: the bus), controlled to hold b at its voltage set-point
 * with a droop, within its current limit:
 *   i_b = clamp((V_ref - V_b) / R_droop, -I_max, I_max)    into b
 *   P_b = V_b i_b,  P_a = P_b / eta + P_idle  (P_b >= 0),  P_b eta + P_idle  (P_b < 0)
 *   i_a = P_a / V_a   drawn from a
 * Power flows both ways (b to a when the bus is above its set-point); P_a - P_b is its
 * loss (docs/components/dc_dc.md). */
#include "internal.h"

#define S ddh_dcdc
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"a", P_NODE, offsetof(S, a), "", "", NAN, 0, 0, PF_REQ | PF_DC,
     "input: the storage side (a battery's or supercapacitor's node)"},
    {"b", P_NODE, offsetof(S, b), "", "", NAN, 0, 0, PF_REQ | PF_DC,
     "output: the side it regulates (the bus)"},
    PR(vref, "voltage", "V", "V", NAN, 0, 1e5, PF_REQ | PF_LOX, "output voltage set-point"),
    PR(droop, "droop_resistance", "ohm", "ohm", 0.1, 0, 1e3, PF_LOX,
     "output droop: volts of sag per amp delivered"),
    PR(imax, "max_current", "A", "A", NAN, 0, 1e6, PF_REQ | PF_LOX, "output current limit"),
    PR(eta, "efficiency", "", "", 0.97, 0, 1, PF_LOX, "power efficiency, both directions"),
    PR(idle, "idle_loss", "W", "W", 0, 0, 1e5, 0, "standing loss"),
};
#undef PR

static const ddh_equant quants[] = {
    {"loss", EQ_LOSS, "conversion loss P_a - P_b", DDH_LG(DDH_LOSS_SUPPLY)},
};
static const ddh_chan chans[] = {
    {"current", "A", "output current into b"},
    {"input_current", "A", "input current drawn from a"},
    {"power", "W", "output power into b (negative: from b to a)"},
};

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  return ddh_two_nodes(m, c, c->u.dcdc.a, c->u.dcdc.b, "a and b", err);
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)m;
  (void)t;
  (void)x;
  (void)dx;
  const S *k = &c->u.dcdc;
  double va = w->p[k->a], vb = w->p[k->b];
  double ib = (k->vref - vb) / k->droop;
  ib = ib > k->imax ? k->imax : (ib < -k->imax ? -k->imax : ib);
  double pb = vb * ib;
  double pa = (pb >= 0.0 ? pb / k->eta : pb * k->eta) + k->idle;
  double ia = va > 1e-3 ? pa / va : 0.0; /* a collapsed input delivers nothing */
  w->idc[k->b] += ib;
  w->idc[k->a] -= ia;
  w->qd[c->q] = va * ia - pb;
  w->sc[c->s] = ib;
  w->sc[c->s + 1] = ia;
  w->sc[c->s + 2] = pb;
}

const ddh_ctype ddh_type_dc_dc = {
    .name = "dc_dc",
    .summary = "DC/DC converter holding its output node at a set-point (droop, current limit)",
    .par = params,
    .npar = (int)(sizeof params / sizeof params[0]),
    .nq = 1,
    .q = quants,
    .ny = 3,
    .y = chans,
    .nscratch = 3,
    .setup = setup,
    .eval = eval,
    .out = ddh_out_scratch,
};

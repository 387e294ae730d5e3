/* brake_chopper.c - a braking resistor switched onto a DC node above a voltage threshold,
 * for regenerated power that nothing can store. Its switch is modelled by its duty cycle
 * averaged over the PWM period, rising smoothly from 0 at the threshold to 1 a band above:
 *   d = smoothstep((V - V_on) / dV),   i = d V / R  drawn,   P = d V^2 / R  its heat
 * (docs/components/brake_chopper.md). */
#include "internal.h"

#define S ddh_chopper
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"port", P_NODE, offsetof(S, port), "", "", NAN, 0, 0, PF_REQ | PF_DC, "the DC node it guards"},
    PR(resistance, "resistance", "ohm", "ohm", NAN, 0, 1e6, PF_REQ | PF_LOX, "braking resistor"),
    PR(von, "on_voltage", "V", "V", NAN, 0, 1e5, PF_REQ | PF_LOX,
     "bus voltage at which it starts to switch in"),
    PR(band, "band", "V", "V", 10, 0, 1e4, PF_LOX,
     "voltage above on_voltage at which it is fully on"),
    PR(pmax, "max_power", "W", "kW", NAN, 0, 1e9, PF_OPT | PF_LOX,
     "the resistor's rated power (a rating: the run reports the time beyond it)"),
};
#undef PR

static const ddh_equant quants[] = {
    {"heat", EQ_LOSS, "energy burnt in the resistor", DDH_LG(DDH_LOSS_BRAKE)},
};
static const ddh_chan chans[] = {
    {"duty", "1", "duty cycle of the switch"},
    {"current", "A", "current drawn from the node"},
    {"power", "W", "power burnt in the resistor"},
};
static const ddh_rating ratings[] = {{"max_power", 1, "W", "power against the resistor's rating"}};

static double duty(const S *k, double v) { return ddh_smoothstep((v - k->von) / k->band); }

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)m;
  (void)t;
  (void)x;
  (void)dx;
  const S *k = &c->u.chopper;
  double v = w->p[k->port], dt = duty(k, v);
  double i = dt * v / k->resistance;
  w->idc[k->port] -= i;
  w->qd[c->q] = v * i;
  w->sc[c->s] = dt;
  w->sc[c->s + 1] = i;
  w->sc[c->s + 2] = v * i;
}

static void rate(const ddh_model *m, const ddh_comp *c, const double *x, double *value,
                 double *limit) {
  const S *k = &c->u.chopper;
  double v = ddh_node_p(m, k->port, x);
  value[0] = duty(k, v) * v * v / k->resistance;
  limit[0] = k->pmax;
}

const ddh_ctype ddh_type_brake_chopper = {
    .name = "brake_chopper",
    .summary = "braking resistor switched onto a DC node above a voltage threshold",
    .par = params,
    .npar = (int)(sizeof params / sizeof params[0]),
    .nq = 1,
    .q = quants,
    .ny = 3,
    .y = chans,
    .nscratch = 3,
    .eval = eval,
    .out = ddh_out_scratch,
    .nrat = 1,
    .rat = ratings,
    .rate = rate,
};

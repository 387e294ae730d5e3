/* supercapacitor.c - a double-layer capacitor bank on a DC node, behind its equivalent
 * series resistance:
 *   i = (v_c - V_bus) / ESR  into the node,   C dv_c/dt = -i
 * ESR i^2 is its loss; its stored energy in the ledger is, as a DC node's capacitance's,
 * the integral of the power into it, -v_c i (C v_c^2 / 2 its `energy` output); its voltage
 * limit is a rating (docs/components/supercapacitor.md). */
#include "internal.h"

#define S ddh_supercap
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"port", P_NODE, offsetof(S, port), "", "", NAN, 0, 0, PF_REQ | PF_DC, "the DC node it buffers"},
    PR(capacitance, "capacitance", "F", "F", NAN, 0, 1e6, PF_REQ | PF_LOX, "capacitance of the bank"),
    PR(esr, "esr", "ohm", "ohm", NAN, 0, 1e3, PF_REQ | PF_LOX, "equivalent series resistance"),
    PR(v0, "initial_voltage", "V", "V", NAN, 0, 1e5, PF_REQ, "its voltage at t = 0"),
    PR(vmax, "max_voltage", "V", "V", NAN, 0, 1e5, PF_OPT | PF_LOX,
     "rated voltage (a rating: the run reports the time beyond it)"),
};
#undef PR

static const char *const xname[] = {"voltage"};
static const double xnom[] = {1.0}; /* V */
static const ddh_equant quants[] = {
    {"esr", EQ_LOSS, "loss in its series resistance ESR i^2", DDH_LG(DDH_LOSS_STORAGE)},
    {"capacitance", EQ_STORE, "energy into its capacitance, the integral of -v_c i", 0},
};
static const ddh_chan chans[] = {
    {"voltage", "V", "voltage of the capacitance"},
    {"current", "A", "current into the DC node (negative: charging)"},
    {"energy", "J", "stored energy C v^2 / 2"},
};
static const ddh_rating ratings[] = {{"max_voltage", 1, "V", "voltage against its rating"}};

static void init(const ddh_model *m, const ddh_comp *c, double *x) {
  (void)m;
  x[c->x] = c->u.supercap.v0;
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)m;
  (void)t;
  const S *s = &c->u.supercap;
  double i = (x[c->x] - w->p[s->port]) / s->esr;
  w->idc[s->port] += i;
  dx[c->x] = -i / s->capacitance;
  w->qd[c->q] = s->esr * i * i;
  w->qd[c->q + 1] = -x[c->x] * i;
  w->sc[c->s] = i;
}

static void out(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w,
                double *y) {
  (void)m;
  double v = x[c->x];
  y[0] = v;
  y[1] = w->sc[c->s];
  y[2] = 0.5 * c->u.supercap.capacitance * v * v;
}


static void rate(const ddh_model *m, const ddh_comp *c, const double *x, double *value,
                 double *limit) {
  (void)m;
  value[0] = x[c->x];
  limit[0] = c->u.supercap.vmax;
}

const ddh_ctype ddh_type_supercapacitor = {
    .name = "supercapacitor",
    .summary = "supercapacitor bank on a DC node: capacitance behind its ESR",
    .par = params,
    .npar = (int)(sizeof params / sizeof params[0]),
    .nx = 1,
    .xname = xname,
    .xnom = xnom,
    .nq = 2,
    .q = quants,
    .ny = 3,
    .y = chans,
    .nscratch = 1,
    .init = init,
    .eval = eval,
    .out = out,
    .nrat = 1,
    .rat = ratings,
    .rate = rate,
};

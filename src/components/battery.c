/* battery.c - a battery on a DC node: an open-circuit voltage of its state of charge, a
 * series resistance and one RC pair (Thevenin model), its capacity in A h:
 *   i = (OCV(SOC) - v_rc - V_bus) / R0         out of the battery, into the node
 *   dSOC/dt = -i / Q,   C1 dv_rc/dt = i - v_rc / R1
 * The ideal source OCV i is the model's supply while discharging and what the battery
 * takes back while charging; R0 i^2 + v_rc^2 / R1 is its loss, C1 v_rc^2 / 2 its stored
 * energy. Its current and state-of-charge limits are ratings: the run reports the time
 * beyond them (docs/components/battery.md). */
#include "internal.h"

#define S ddh_battery
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"port", P_NODE, offsetof(S, port), "", "", NAN, 0, 0, PF_REQ | PF_DC, "the DC node it feeds"},
    PR(capacity, "capacity", "C", "A.h", NAN, 0, 1e9, PF_REQ | PF_LOX, "rated capacity"),
    {"open_circuit_voltage", P_CURVE, offsetof(S, ocv), "1|V", "%|V", NAN, 0, 1e5, PF_LOX,
     "open-circuit voltage against state of charge, [[SOC, V], ...] (or nominal_voltage)"},
    PR(nominal, "nominal_voltage", "V", "V", NAN, 0, 1e5, PF_OPT | PF_LOX,
     "a constant open-circuit voltage, when no curve is given"),
    PR(r0, "series_resistance", "ohm", "ohm", NAN, 0, 1e3, PF_REQ | PF_LOX,
     "ohmic resistance R0 (cells, connectors, cables to the bus)"),
    PR(r1, "rc_resistance", "ohm", "ohm", 0, 0, 1e3, 0,
     "the RC pair's resistance R1 (polarization); 0: no RC pair"),
    PR(c1, "rc_capacitance", "F", "F", 1.0, 0, 1e9, PF_LOX, "the RC pair's capacitance C1"),
    PR(soc0, "initial_soc", "1", "%", 0.8, 0, 1, 0, "state of charge at t = 0"),
    PR(i_dis, "max_discharge_current", "A", "A", NAN, 0, 1e6, PF_OPT | PF_LOX,
     "discharge current limit (a rating: the run reports the time beyond it)"),
    PR(i_chg, "max_charge_current", "A", "A", NAN, 0, 1e6, PF_OPT | PF_LOX,
     "charge current limit (a rating)"),
    PR(soc_min, "min_soc", "1", "%", NAN, 0, 1, PF_OPT, "lowest state of charge (a rating)"),
    PR(soc_max, "max_soc", "1", "%", NAN, 0, 1, PF_OPT, "highest state of charge (a rating)"),
};
#undef PR

static const char *const xname[] = {"soc", "rc_voltage"};
static const double xnom[] = {0.01, 1.0}; /* 1 %, V */
enum { X_SOC, X_VRC };
static const ddh_equant quants[] = {
    {"supplied", EQ_SUPPLY, "chemical energy it delivers, OCV i while i > 0", DDH_QR_DC_IN},
    {"absorbed", EQ_RETURN, "energy it takes back into chemical energy, -OCV i while i < 0",
     DDH_QR_DC_OUT},
    {"resistance", EQ_LOSS, "internal loss R0 i^2 + v_rc^2 / R1", DDH_LG(DDH_LOSS_STORAGE)},
    {"charge_out", EQ_CHARGE, "charge delivered, the integral of i [C] (-Q dSOC)", 0},
};
static const ddh_chan chans[] = {
    {"soc", "1", "state of charge"},
    {"current", "A", "current out of the battery (negative: charging)"},
    {"voltage", "V", "terminal voltage"},
    {"ocv", "V", "open-circuit voltage"},
    {"power", "W", "terminal power (negative: charging)"},
};
static const ddh_rating ratings[] = {
    {"max_discharge_current", 1, "A", "discharge current against its limit"},
    {"max_charge_current", 1, "A", "charge current against its limit"},
    {"min_soc", 0, "1", "state of charge against its lowest"},
    {"max_soc", 1, "1", "state of charge against its highest"},
};

static double ocv_of(const ddh_model *m, const S *b, double soc) {
  return b->ocv >= 0 ? ddh_table_eval(&m->curves[b->ocv], soc) : b->nominal;
}

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  const S *b = &c->u.battery;
  if ((b->ocv >= 0) == !isnan(b->nominal)) {
    return ddh_fail(err, DDH_ERR_KEY,
                    "%s:%d: %s: give the open-circuit voltage as open_circuit_voltage (a curve "
                    "over SOC) or as nominal_voltage, one of them",
                    c->file, c->line, c->name);
  }
  if (b->ocv >= 0) {
    const ddh_table *t = &m->curves[b->ocv];
    if (t->t[0] < 0.0 || t->t[t->n - 1] > 1.0) {
      return ddh_fail(err, DDH_ERR_RANGE,
                      "%s:%d: %s.open_circuit_voltage: the SOC column runs from %g %% to %g %%; "
                      "it must lie in [0 %%, 100 %%]",
                      c->file, c->line, c->name, 100 * t->t[0], 100 * t->t[t->n - 1]);
    }
  }
  return DDH_OK;
}

static void init(const ddh_model *m, const ddh_comp *c, double *x) {
  (void)m;
  x[c->x + X_SOC] = c->u.battery.soc0;
  x[c->x + X_VRC] = 0.0;
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)t;
  const S *b = &c->u.battery;
  double soc = x[c->x + X_SOC], vrc = x[c->x + X_VRC];
  double ocv = ocv_of(m, b, soc);
  double i = (ocv - vrc - w->p[b->port]) / b->r0;
  w->idc[b->port] += i;
  dx[c->x + X_SOC] = -i / b->capacity;
  bool rc = b->r1 > 0.0;
  dx[c->x + X_VRC] = rc ? (i - vrc / b->r1) / b->c1 : 0.0;
  double *q = w->qd + c->q;
  double pw = ocv * i;
  q[0] = pw > 0.0 ? pw : 0.0;
  q[1] = pw < 0.0 ? -pw : 0.0;
  q[2] = b->r0 * i * i + (rc ? vrc * vrc / b->r1 : 0.0);
  q[3] = i;
  double *s = w->sc + c->s;
  s[0] = i;
  s[1] = w->p[b->port];
  s[2] = ocv;
}

static void out(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w,
                double *y) {
  (void)m;
  const double *s = w->sc + c->s;
  y[0] = x[c->x + X_SOC];
  y[1] = s[0];
  y[2] = s[1];
  y[3] = s[2];
  y[4] = s[0] * s[1];
}

/* the RC pair's charge: C1 v_rc^2 / 2 */
static double stored(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w) {
  (void)m;
  (void)w;
  double v = x[c->x + X_VRC];
  return c->u.battery.r1 > 0.0 ? 0.5 * c->u.battery.c1 * v * v : 0.0;
}

/* its current [A] (out of it) and SOC in state x, as a BMS reads them */
double ddh_battery_reading(const ddh_model *m, const ddh_comp *c, const double *x, double *soc) {
  const S *b = &c->u.battery;
  *soc = x[c->x + X_SOC];
  return (ocv_of(m, b, *soc) - x[c->x + X_VRC] - ddh_node_p(m, b->port, x)) / b->r0;
}

static void rate(const ddh_model *m, const ddh_comp *c, const double *x, double *value,
                 double *limit) {
  const S *b = &c->u.battery;
  double soc;
  double i = ddh_battery_reading(m, c, x, &soc);
  value[0] = i;
  limit[0] = b->i_dis;
  value[1] = -i;
  limit[1] = b->i_chg;
  value[2] = soc;
  limit[2] = b->soc_min;
  value[3] = soc;
  limit[3] = b->soc_max;
}

const ddh_ctype ddh_type_battery = {
    .name = "battery",
    .summary = "battery on a DC node: OCV(SOC), R0 and one RC pair, capacity in A h",
    .par = params,
    .npar = (int)(sizeof params / sizeof params[0]),
    .nx = 2,
    .xname = xname,
    .xnom = xnom,
    .nq = 4,
    .q = quants,
    .ny = 5,
    .y = chans,
    .nscratch = 3,
    .setup = setup,
    .init = init,
    .eval = eval,
    .out = out,
    .stored = stored,
    .nrat = 4,
    .rat = ratings,
    .rate = rate,
};

/* gearbox.c - a gear stage between a motor and the pumps on its output shaft.
 *   w_out = w_in / i,  T_in = T_out / i + (1/eta - 1) |T_out / i| tanh(w_in / w_s)
 * The loss opposes motion in both power-flow directions (four-quadrant). */
#include "internal.h"

#define S ddh_gearbox
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"input", P_SHAFT, offsetof(S, input), "", "", NAN, 0, 0, PF_REQ,
     "the motor (pmsm) driving the gearbox"},
    PR(ratio, "ratio", "", "", 1.0, 0, 1e3, PF_LOX, "input speed / output speed"),
    PR(efficiency, "efficiency", "", "", 0.97, 0, 1, PF_LOX, "torque efficiency"),
    PR(inertia, "inertia", "kg.m2", "kg.m2", 0, 0, 10, 0, "inertia, on the input side"),
    PR(speed_smoothing, "speed_smoothing", "rad/s", "rad/s", 1.0, 0, 100, PF_LOX | PF_ANGLE,
       "speed over which the loss's sign(w) is smoothed (tanh)"),
};
#undef PR

static const ddh_equant quants[] = {
    {"loss", EQ_LOSS, "gear mesh and bearing loss", DDH_LG(DDH_LOSS_PUMP_HM)}};
static const ddh_chan chans[] = {{"speed", "rad_s", "output shaft speed"},
                                 {"torque", "Nm", "output torque drawn by the pumps"}};

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  const ddh_comp *in = &m->comp[c->u.gearbox.input];
  if (in->type != &ddh_type_pmsm) {
    return ddh_fail(err, DDH_ERR_NETLIST,
                    "%s:%d: %s.input: \"%s\" is a %s; a gearbox is driven by a pmsm", m->path,
                    c->line, c->name, in->name, in->type->name);
  }
  return DDH_OK;
}

static void pre(const ddh_model *m, const ddh_comp *c, const double *x, ddh_work *w) {
  (void)x;
  w->w[c - m->comp] = w->w[c->u.gearbox.input] / c->u.gearbox.ratio;
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)t;
  (void)x;
  (void)dx;
  const S *g = &c->u.gearbox;
  int ci = (int)(c - m->comp);
  double win = w->w[g->input];
  double tr = w->tq[ci] / g->ratio;
  double tin = tr + (1.0 / g->efficiency - 1.0) * ddh_sabs(tr, 1e-3) *
                        ddh_ssign(win, g->speed_smoothing);
  w->tq[g->input] += tin;
  w->qd[c->q] = (tin - tr) * win;
  w->sc[c->s] = w->w[ci];
  w->sc[c->s + 1] = w->tq[ci];
}


/* its inertia, on the input side, turns with the motor's rotor */
static void attach(ddh_model *m, const ddh_comp *c) {
  m->comp[c->u.gearbox.input].u.pmsm.j_total += c->u.gearbox.inertia;
}

const ddh_ctype ddh_type_gearbox = {
    .name = "gearbox",
    .roles = DDH_ROLE_SHAFT,
    .summary = "gear stage between a motor and its pumps (ratio, efficiency)",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .nq = 1, .q = quants,
    .ny = 2, .y = chans,
    .nscratch = 2,
    .setup = setup, .pre = pre, .eval = eval, .out = ddh_out_scratch,
    .attach = attach,
};

/* gearbox.c - a rigid gear stage between two shafts: it drives its output shaft node
 * kinematically, and draws from its input what the output's load needs, with its loss:
 *   w_out = w_in / i,  T_in = T_out / i + (1/eta - 1) |T_out / i| tanh(w_in / w_s)
 * where T_out is the torque the rest of the output node draws. The output node has no
 * state: its inertia J_o (and all that turns on it) is reflected onto the input, / i^2.
 * The torque that accelerates it passes through the gear too: after the shafts' equations
 * (its post pass) T_out takes J_o dw_out/dt as well, and the input's acceleration a solves
 *   J a + dL(a) = S,   dL = (1/eta - 1) (|T_r + (J_o/i^2) a| - |T_r|) tanh(w_in/w_s)
 * (J, S the inertia and the net torque of the free shaft the input turns with, in the
 * input's terms; a few Newton steps: dL is piecewise linear in a, and J + dL' > eta J).
 * With two gearboxes on one shaft, each takes the other's correction as it stands. The
 * loss opposes motion in both power-flow directions (four-quadrant). */
#include "internal.h"

#define S ddh_gearbox
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"input", P_SHAFT, offsetof(S, input), "", "", NAN, 0, 0, PF_REQ,
     "the shaft driving it: a rotational node, or a motor (pmsm) or gearbox whose shaft it is"},
    {"output", P_NODE, offsetof(S, output), "", "", NAN, 0, 0,
     PF_PORTOPT | PF_ROT | PF_SHAFTNODE | PF_DRIVES,
     "the rotational node it drives (default: its own, NAME_shaft; pumps name the gearbox or "
     "the node)"},
    PR(ratio, "ratio", "", "", 1.0, 0, 1e3, PF_LOX, "input speed / output speed"),
    PR(efficiency, "efficiency", "", "", 0.97, 0, 1, PF_LOX, "torque efficiency"),
    PR(inertia, "inertia", "kg.m2", "kg.m2", 0, 0, 10, 0, "inertia, on the input side"),
    PR(speed_smoothing, "speed_smoothing", "rad/s", "rad/s", 1.0, 0, 100, PF_LOX | PF_ANGLE,
       "speed over which the loss's sign(w) is smoothed (tanh)"),
};
#undef PR

static const ddh_equant quants[] = {
    {"loss", EQ_LOSS, "gear mesh and bearing loss", DDH_LG(DDH_LOSS_PUMP_HM)}};
static const ddh_chan chans[] = {
    {"speed", "rad_s", "output shaft speed"},
    {"torque", "Nm", "output torque: what turns on the output draws, with accelerating it"}};

/* the output turns at the input's speed over the ratio */
static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  const S *g = &c->u.gearbox;
  if (g->input == g->output) {
    return ddh_fail(err, DDH_ERR_NETLIST, "%s:%d: %s: input and output are the same shaft \"%s\"",
                    c->file, c->line, c->name, m->node[g->input].name);
  }
  m->node[g->output].kin_from = g->input;
  m->node[g->output].kin_ratio = g->ratio;
  return DDH_OK;
}

/* evaluated after everything else on its output node: their torques are summed there */
static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)m;
  (void)t;
  (void)x;
  (void)dx;
  const S *g = &c->u.gearbox;
  double win = w->p[g->input];
  double tout = -w->tq[g->output];
  double tr = tout / g->ratio;
  double tin = tr + (1.0 / g->efficiency - 1.0) * ddh_sabs(tr, 1e-3) *
                        ddh_ssign(win, g->speed_smoothing);
  w->tq[g->input] -= tin;
  w->qd[c->q] = (tin - tr) * win;
  w->sc[c->s] = w->p[g->output];
  w->sc[c->s + 1] = tout;
}

/* the loss on the torque that accelerates the output's inertia (above) */
static void post(const ddh_model *m, const ddh_comp *c, const double *x, ddh_work *w) {
  (void)x;
  const S *g = &c->u.gearbox;
  const double jo = ddh_node_inertia(m, w, g->output);
  int r = g->input;
  double rr = 1.0; /* w_input = w_root / rr */
  while (m->node[r].kin_from >= 0) {
    rr *= m->node[r].kin_ratio;
    r = m->node[r].kin_from;
  }
  const ddh_node *rn = &m->node[r];
  if (!(jo > 0.0) || rn->x < 0) {
    return;
  }
  const double k = 1.0 / g->efficiency - 1.0;
  const double win = w->p[g->input], sg = ddh_ssign(win, g->speed_smoothing);
  const double tr = -w->tq[g->output] / g->ratio, beta = jo / (g->ratio * g->ratio);
  const double jr = ddh_node_inertia(m, w, r), jin = jr * rr * rr;
  const double sin_ = w->tq[r] * rr, l0 = ddh_sabs(tr, 1e-3);
  double a = sin_ / jin, dl = 0.0;
  for (int it = 0; it < 8; it++) {
    double u = tr + beta * a;
    dl = k * sg * (ddh_sabs(u, 1e-3) - l0);
    double f = jin * a + dl - sin_;
    double fp = jin + k * sg * beta * u / (ddh_sabs(u, 1e-3) + 1e-3);
    double da = f / fp;
    a -= da;
    if (fabs(da) <= 1e-12 * (fabs(a) + 1e-9)) {
      break;
    }
  }
  dl = k * sg * (ddh_sabs(tr + beta * a, 1e-3) - l0);
  /* the free shaft: its net torque, acceleration and kinetic power, less the loss */
  w->tq[r] -= dl / rr;
  w->pdot[r] = w->tq[r] / jr;
  w->dx[rn->x] = w->pdot[r];
  w->qd[rn->q] = w->p[r] * w->tq[r];
  w->qd[c->q] += dl * win;
  /* its output's torque, and the driven node's (what its driver delivers), with it */
  double ti = jo * (w->pdot[r] / (rr * g->ratio));
  w->sc[c->s + 1] += ti;
  w->tq[g->output] -= ti;
}

/* its inertia, on the input side, turns with the input shaft */
static void attach(ddh_model *m, const ddh_comp *c) {
  m->node[c->u.gearbox.input].j_total += c->u.gearbox.inertia;
}

const ddh_ctype ddh_type_gearbox = {
    .name = "gearbox",
    .roles = DDH_ROLE_SHAFT,
    .summary = "rigid gear stage between two shafts (ratio, efficiency)",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .nq = 1, .q = quants,
    .ny = 2, .y = chans,
    .nscratch = 2,
    .setup = setup, .eval = eval, .post = post, .out = ddh_out_scratch,
    .attach = attach,
};

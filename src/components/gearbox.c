/* gearbox.c - a rigid gear stage between two shafts: it drives its output shaft node
 * kinematically, and draws from its input what the output's load needs, with its loss:
 *   w_out = w_in / i,  T_in = T_out / i + (1/eta - 1) |T_out / i| tanh(w_in / w_s)
 * where T_out is the torque the rest of the output node draws. The output node has no
 * state: its inertia (and all that turns on it) is reflected onto the input, / i^2. The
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
static const ddh_chan chans[] = {{"speed", "rad_s", "output shaft speed"},
                                 {"torque", "Nm", "output torque drawn by the pumps"}};

/* the output turns at the input's speed over the ratio */
static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  const S *g = &c->u.gearbox;
  if (g->input == g->output) {
    return ddh_fail(err, DDH_ERR_NETLIST, "%s:%d: %s: input and output are the same shaft \"%s\"",
                    m->path, c->line, c->name, m->node[g->input].name);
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
    .setup = setup, .eval = eval, .out = ddh_out_scratch,
    .attach = attach,
};

/* generator.c - an electrical machine with its active rectifier, turned by a shaft and
 * feeding a DC node, regulating the node's voltage (the genset's electrical half):
 *   i_cmd = Kp (V_ref - V) + z,   i = clamp(i_cmd, 0, I_max) g(w)        into the node
 *   dz/dt = Ki (V_ref - V) + (i - i_cmd) Ki / Kp                          (back-calculation)
 *   P_e = V i,   P_mech = P_e / eta + P_idle,   T = P_mech / w            drawn from the shaft
 * g(w) = smoothstep(w / w_min) takes its output away as the shaft stops, so it never draws
 * torque it has no speed for (docs/components/generator.md). */
#include "internal.h"

#define S ddh_generator
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"shaft", P_SHAFT, offsetof(S, shaft), "", "", NAN, 0, 0, PF_REQ,
     "the shaft that turns it: a rotational node, or the engine (or gearbox) whose shaft it is"},
    {"bus", P_NODE, offsetof(S, bus), "", "", NAN, 0, 0, PF_REQ | PF_DC, "the DC node it feeds"},
    PR(inertia, "inertia", "kg.m2", "kg.m2", 0, 0, 100, 0, "rotor inertia"),
    PR(vref, "voltage", "V", "V", NAN, 0, 1e5, PF_REQ | PF_LOX, "bus voltage set-point"),
    PR(imax, "max_current", "A", "A", NAN, 0, 1e5, PF_REQ | PF_LOX, "DC current limit"),
    PR(kp, "voltage_kp", "A/V", "A/V", 5.0, 0, 1e5, PF_LOX, "voltage-loop proportional gain"),
    PR(ki, "voltage_ki", "A/(V.s)", "A/(V.s)", 500.0, 0, 1e8, PF_LOX, "voltage-loop integral gain"),
    PR(eta, "efficiency", "", "", 0.93, 0, 1, PF_LOX, "machine and rectifier efficiency"),
    PR(idle, "idle_loss", "W", "W", 0, 0, 1e5, 0, "standing loss while it turns"),
    PR(wmin, "min_speed", "rad/s", "rpm", 50.0, 0, 1e4, PF_LOX | PF_ANGLE,
       "speed below which its output fades out"),
};
#undef PR

static const char *const xname[] = {"voltage_integral"};
static const double xnom[] = {1.0}; /* A */
static const ddh_equant quants[] = {
    {"loss", EQ_LOSS, "machine and rectifier loss P_mech - P_e", DDH_LG(DDH_LOSS_MACHINE)},
    {"delivered", EQ_INFO, "electrical energy into the bus", 0},
};
static const ddh_chan chans[] = {
    {"current", "A", "DC current into the bus"},
    {"power", "W", "electrical power into the bus"},
    {"torque", "Nm", "torque drawn from the shaft"},
};

static void init(const ddh_model *m, const ddh_comp *c, double *x) {
  (void)m;
  x[c->x] = 0.0;
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)t;
  const S *g = &c->u.generator;
  double v = w->p[g->bus], om = w->p[g->shaft];
  double err = g->vref - v, pref = w->in_cmd[c - m->comp];
  /* with a power reference (an energy management's) it delivers that power, its voltage
   * loop held; without one it holds the bus's voltage */
  double icmd = isnan(pref) ? g->kp * err + x[c->x] : (v > 1.0 ? pref / v : 0.0);
  double il = icmd < 0.0 ? 0.0 : (icmd > g->imax ? g->imax : icmd);
  double gw = ddh_smoothstep(om / g->wmin);
  double i = il * gw;
  dx[c->x] = isnan(pref) ? g->ki * err + (il - icmd) * (g->ki / g->kp) : 0.0;
  double pe = v * i, pm = pe / g->eta + g->idle * gw;
  double torque = om > 1e-9 ? pm / om : 0.0;
  w->idc[g->bus] += i;
  w->tq[g->shaft] -= torque;
  w->qd[c->q] = pm - pe;
  w->qd[c->q + 1] = pe;
  w->sc[c->s] = i;
  w->sc[c->s + 1] = pe;
  w->sc[c->s + 2] = torque;
}

/* its voltage loop starts delivering what the bus draws at t = 0 */
static void settle(const ddh_model *m, const ddh_comp *c, double *x, const ddh_work *w) {
  (void)m;
  const S *g = &c->u.generator;
  double others = w->idc[g->bus] - w->sc[c->s]; /* the rest of the bus's net current */
  double need = -others;
  x[c->x] = (need > 0.0 ? need : 0.0) - g->kp * (g->vref - w->p[g->bus]);
}

static void attach(ddh_model *m, const ddh_comp *c) {
  m->node[c->u.generator.shaft].j_total += c->u.generator.inertia;
}

static const ddh_input inputs[] = {
    {"power_ref", "power_ref", "W",
     "electrical power to deliver (an energy management's command); until set it holds the "
     "bus voltage",
     0},
};

static ddh_status input(const ddh_model *m, const ddh_comp *c, int k, double value,
                        const double *x, double *xq, ddh_work *w) {
  (void)k;
  (void)x;
  (void)xq;
  if (value < 0.0) {
    return DDH_ERR_RANGE;
  }
  w->in_cmd[c - m->comp] = value;
  return DDH_OK;
}

static bool input_range(const ddh_model *m, const ddh_comp *c, int k, double *start, double *lo,
                        double *hi) {
  (void)m;
  (void)k;
  *start = 0.0;
  *lo = 0.0;
  *hi = c->u.generator.vref * c->u.generator.imax * 2.0;
  return true;
}

const ddh_ctype ddh_type_generator = {
    .name = "generator",
    .summary = "generator with active rectifier: turned by a shaft, holds a DC node's voltage",
    .par = params,
    .npar = (int)(sizeof params / sizeof params[0]),
    .nx = 1,
    .xname = xname,
    .xnom = xnom,
    .nq = 2,
    .q = quants,
    .ny = 3,
    .y = chans,
    .nscratch = 3,
    .init = init,
    .eval = eval,
    .out = ddh_out_scratch,
    .settle = settle,
    .attach = attach,
    .nin = 1,
    .in = inputs,
    .input = input,
    .input_range = input_range,
};

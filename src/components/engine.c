/* engine.c - a diesel engine on a shaft node with its speed governor and a Willans-line
 * fuel model, the prime mover of a genset:
 *   T_cmd = Kp (w_ref - w) + z,   T_i = clamp(T_cmd, 0, T_max(w))      (the governor)
 *   dz/dt = Ki (w_ref - w) + (T_i - T_cmd) Ki / Kp                     (back-calculation)
 *   T_brake = T_i - T_fric(w),   T_fric = T_f0 tanh(w / w_s) + b w     applied to the shaft
 *   P_fuel = T_i w / eta_i,   mdot_fuel = P_fuel / LHV                  (the Willans line)
 * The fuel's energy at its lower heating value is the model's supply; P_fuel - T_brake w is
 * the engine's loss (combustion and friction) (docs/components/engine.md). */
#include "internal.h"

#define S ddh_engine
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"shaft", P_NODE, offsetof(S, shaft), "", "", NAN, 0, 0, PF_PORTOPT | PF_ROT | PF_SHAFTNODE,
     "the rotational node it drives (default: its own, NAME_shaft; a generator names the "
     "engine or the node)"},
    PR(inertia, "inertia", "kg.m2", "kg.m2", NAN, 0, 100, PF_REQ | PF_LOX,
       "crankshaft and flywheel inertia"),
    {"max_torque", P_CURVE, offsetof(S, tmax), "rad/s|N.m", "rpm|Nm", NAN, 0, 1e5, 0,
     "full-load torque curve [[speed, torque], ...] (the governor's limit)"},
    PR(speed_ref, "governed_speed", "rad/s", "rpm", NAN, 0, 1e4, PF_REQ | PF_LOX | PF_ANGLE,
       "the governor's speed set-point"),
    PR(kp, "governor_kp", "N.m.s", "Nm.s/rad", 1.0, 0, 1e5, PF_LOX | PF_ANGLE,
       "governor proportional gain"),
    PR(ki, "governor_ki", "N.m", "Nm/rad", 20.0, 0, 1e6, PF_LOX | PF_ANGLE,
       "governor integral gain"),
    PR(tf0, "friction_torque", "N.m", "Nm", 0, 0, 1e4, 0, "friction torque (Coulomb part)"),
    PR(bf, "viscous_friction", "N.m.s", "Nm.s/rad", 0, 0, 100, PF_ANGLE,
       "friction torque per speed"),
    PR(eta, "indicated_efficiency", "", "", 0.42, 0, 1, PF_LOX,
       "the Willans line's slope: indicated work per fuel energy"),
    PR(lhv, "lower_heating_value", "J/kg", "MJ/kg", 42.6e6, 1e6, 1e9, 0,
       "the fuel's lower heating value (diesel: 42.6 MJ/kg)"),
    PR(rho_f, "fuel_density", "kg/m3", "kg/m3", 835, 100, 2000, 0,
       "the fuel's density, for litres (diesel: 835 kg/m3)"),
    PR(ws, "speed_smoothing", "rad/s", "rad/s", 1.0, 0, 100, PF_LOX | PF_ANGLE,
       "speed over which friction's sign(w) is smoothed (tanh)"),
};
#undef PR

static const char *const xname[] = {"governor_integral", "fuel_mass"};
static const double xnom[] = {1.0, 1e-3}; /* N m, kg */
enum { X_Z, X_FUEL };
static const ddh_equant quants[] = {
    {"fuel", EQ_SUPPLY, "the fuel's energy at its lower heating value", DDH_QR_FUEL},
    {"loss", EQ_LOSS, "combustion and friction: fuel energy less the brake work",
     DDH_LG(DDH_LOSS_ENGINE)},
    {"brake_work", EQ_INFO, "work it delivers to its shaft", 0},
};
static const ddh_chan chans[] = {
    {"speed", "rad_s", "shaft speed"},
    {"torque", "Nm", "brake torque on the shaft"},
    {"fuel_rate", "kg_s", "fuel mass flow"},
    {"fuel_mass", "kg", "fuel burnt since t = 0"},
    {"fuel_volume", "m3", "fuel burnt since t = 0 (1e3 litres per m3)"},
    {"power", "W", "brake power"},
};

static double tmax_of(const ddh_model *m, const S *e, double w) {
  return e->tmax >= 0 ? ddh_table_eval(&m->curves[e->tmax], w) : 1e30;
}

typedef struct eng_point {
  double ti, tb, tcmd, pfuel;
} eng_point;

static eng_point point(const ddh_model *m, const S *e, double w, double z, bool running) {
  eng_point p;
  p.tcmd = e->kp * (e->speed_ref - w) + z;
  double hi = running ? tmax_of(m, e, w > 0.0 ? w : 0.0) : 0.0; /* stopped: no fuel */
  p.ti = p.tcmd < 0.0 ? 0.0 : (p.tcmd > hi ? hi : p.tcmd);
  p.tb = p.ti - (e->tf0 * ddh_ssign(w, e->ws) + e->bf * w);
  double wp = w > 0.0 ? w : 0.0; /* no fuel turns it backwards */
  p.pfuel = p.ti * wp / e->eta;
  return p;
}

static void init(const ddh_model *m, const ddh_comp *c, double *x) {
  const S *e = &c->u.engine;
  x[c->x + X_Z] = 0.0;
  x[c->x + X_FUEL] = 0.0;
  const ddh_node *n = &m->node[e->shaft];
  if (isnan(n->w0) && n->x >= 0) { /* it starts at its governed speed */
    x[n->x] = e->speed_ref;
  }
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)t;
  const S *e = &c->u.engine;
  double om = w->p[e->shaft];
  bool running = !(w->in_cmd[c - m->comp] < 0.5); /* NaN (not set) or 1: it runs */
  eng_point p = point(m, e, om, x[c->x + X_Z], running);
  /* stopped, the governor holds its integral for the restart */
  dx[c->x + X_Z] = running ? e->ki * (e->speed_ref - om) + (p.ti - p.tcmd) * (e->ki / e->kp) : 0.0;
  dx[c->x + X_FUEL] = p.pfuel / e->lhv;
  w->tq[e->shaft] += p.tb;
  double *q = w->qd + c->q;
  q[0] = p.pfuel;
  q[1] = p.pfuel - p.tb * om;
  q[2] = p.tb * om;
  double *s = w->sc + c->s;
  s[0] = p.tb;
  s[1] = p.pfuel / e->lhv;
}

static void out(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w,
                double *y) {
  (void)m;
  const S *e = &c->u.engine;
  const double *s = w->sc + c->s;
  y[0] = w->p[e->shaft];
  y[1] = s[0];
  y[2] = s[1];
  y[3] = x[c->x + X_FUEL];
  y[4] = x[c->x + X_FUEL] / e->rho_f;
  y[5] = s[0] * w->p[e->shaft];
}

/* the governor starts holding what its shaft draws at t = 0 */
static void settle(const ddh_model *m, const ddh_comp *c, double *x, const ddh_work *w) {
  (void)m;
  const S *e = &c->u.engine;
  double om = w->p[e->shaft];
  double load = w->sc[c->s] - w->tq[e->shaft]; /* what the rest of the shaft draws */
  double fric = e->tf0 * ddh_ssign(om, e->ws) + e->bf * om;
  x[c->x + X_Z] = load + fric - e->kp * (e->speed_ref - om);
}

static void attach(ddh_model *m, const ddh_comp *c) {
  m->node[c->u.engine.shaft].j_total += c->u.engine.inertia;
}

/* started and stopped while it runs (an energy management, a co-simulation) */
static const ddh_input inputs[] = {
    {"running", "running", "1", "1: it runs under its governor; 0: fuel cut, it coasts down", 0},
};

static ddh_status input(const ddh_model *m, const ddh_comp *c, int k, double value,
                        const double *x, double *xq, ddh_work *w) {
  (void)k;
  (void)x;
  (void)xq;
  if (!(value == 0.0 || value == 1.0)) {
    return DDH_ERR_RANGE;
  }
  w->in_cmd[c - m->comp] = value;
  return DDH_OK;
}

static bool input_range(const ddh_model *m, const ddh_comp *c, int k, double *start, double *lo,
                        double *hi) {
  (void)m;
  (void)c;
  (void)k;
  *start = 1.0;
  *lo = 0.0;
  *hi = 1.0;
  return true;
}

const ddh_ctype ddh_type_engine = {
    .name = "engine",
    .roles = DDH_ROLE_SHAFT,
    .summary = "diesel engine on a shaft: full-load curve, speed governor, Willans-line fuel",
    .par = params,
    .npar = (int)(sizeof params / sizeof params[0]),
    .nx = 2,
    .xname = xname,
    .xnom = xnom,
    .nq = 3,
    .q = quants,
    .ny = 6,
    .y = chans,
    .nscratch = 2,
    .init = init,
    .eval = eval,
    .out = out,
    .settle = settle,
    .attach = attach,
    .nin = 1,
    .in = inputs,
    .input = input,
    .input_range = input_range,
};

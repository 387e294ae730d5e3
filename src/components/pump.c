/* pump.c - external gear pump/motor, four quadrants, ports a, b, drain and a shaft.
 *   Q_th = D w (a -> b for w > 0),  Q_int = K_i (p_b - p_a) (b -> a),
 *   Q_ext,a = K_e (p_a - p_d), Q_ext,b = K_e (p_b - p_d) (ports -> drain),
 *   K = K_ref * nu_ref / nu (laminar gaps; nu at the oil's temperature, fluid.c),
 *   drag leakage (the paper's eqs 3-6): k_d D |w| of the displaced flow goes from the
 *   delivery side to the drain instead, Q_d = k_d D w+ (b -> drain), k_d D w- (a -> drain)
 *   T = D (p_b - p_a) + k_d D [(w+/w)(p_d - p_b) + (w-/w)(p_d - p_a)]    (ideal, lossless)
 *     + (T_c + c_p D |p_b - p_a|) tanh(w/w_s) + b w.
 * A datasheet point (eta_v, eta_hm at rated speed and dp) can replace the coefficients:
 *   K_i + K_e = (1 - eta_v) D w_r / dp_r, K_e = f_ext (K_i + K_e); c_p = 1/eta_hm - 1 - ...
 * See docs/components/pump.md. */
#include "internal.h"

#define S ddh_pump
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"shaft", P_SHAFT, offsetof(S, shaft), "", "", NAN, 0, 0, PF_REQ,
     "the shaft that turns it: a rotational node, or the motor (pmsm) or gearbox whose shaft "
     "it is"},
    {"a", P_NODE, offsetof(S, a), "", "", NAN, 0, 0, PF_REQ,
     "port a: suction side when the shaft turns forward"},
    {"b", P_NODE, offsetof(S, b), "", "", NAN, 0, 0, PF_REQ,
     "port b: delivery side when the shaft turns forward"},
    {"drain", P_NODE, offsetof(S, drain), "", "", NAN, 0, 0, PF_REQ,
     "external leakage (case drain) port"},
    PR(displacement, "displacement", "m3/rad", "cm3/rev", NAN, 0, 1e-2, PF_REQ | PF_LOX | PF_ANGLE,
       "geometric displacement"),
    PR(leak_internal, "internal_leakage", "m3/(s.Pa)", "m3/(s.Pa)", NAN, 0, 1e-6, PF_OPT,
       "laminar leakage coefficient a<->b at viscosity_ref"),
    PR(leak_external, "external_leakage", "m3/(s.Pa)", "m3/(s.Pa)", NAN, 0, 1e-6, PF_OPT,
       "laminar leakage coefficient from each port to the drain at viscosity_ref"),
    PR(eta_v, "volumetric_efficiency", "", "", NAN, 0, 1, PF_OPT | PF_LOX,
       "datasheet volumetric efficiency at rated_speed and rated_dp"),
    PR(eta_hm, "hydromechanical_efficiency", "", "", NAN, 0, 1, PF_OPT | PF_LOX,
       "datasheet hydro-mechanical efficiency at rated_speed and rated_dp"),
    PR(rated_speed, "rated_speed", "rad/s", "rpm", NAN, 0, 1e4, PF_OPT | PF_LOX | PF_ANGLE,
       "speed of the datasheet efficiency point"),
    PR(rated_dp, "rated_pressure", "Pa", "MPa", NAN, 0, 1e9, PF_OPT | PF_LOX,
       "pressure difference of the datasheet efficiency point"),
    PR(external_fraction, "external_fraction", "", "", 0.3, 0, 1, 0,
       "share of the datasheet leakage that leaves through the drain"),
    PR(drag_leakage, "drag_leakage", "", "", 0, 0, 0.5, 0,
       "speed-proportional leakage: share of D|w| sent to the drain (the paper's 1 - eta_v)"),
    PR(friction_torque, "friction_torque", "N.m", "Nm", 0, 0, 1e3, 0, "Coulomb torque loss"),
    PR(viscous_friction, "viscous_friction", "N.m.s", "Nm.s/rad", 0, 0, 10, PF_ANGLE,
       "viscous torque loss"),
    PR(pressure_loss, "pressure_torque_loss", "", "", NAN, 0, 10, PF_OPT,
       "torque loss per ideal torque D*|dp| (default 0, or from hydromechanical_efficiency)"),
    PR(viscosity_ref, "viscosity_ref", "m2/s", "cSt", NAN, 0, 1, PF_OPT | PF_LOX,
       "viscosity the leakage coefficients refer to (default: the fluid's)"),
    PR(inertia, "inertia", "kg.m2", "kg.m2", 0, 0, 10, 0, "rotating inertia"),
    PR(min_inlet, "min_inlet_pressure", "Pa", "MPa", 0.08e6, 0, 1e7, 0,
       "datasheet minimum inlet pressure, absolute (gear pumps: about 0.08 MPa); time below it "
       "on the suction side is reported"),
    PR(max_pressure, "max_pressure", "Pa", "MPa", 25e6, 0, 1e9, PF_LOX,
       "datasheet maximum pressure (reported)"),
    PR(max_visc_start, "max_start_viscosity", "m2/s", "cSt", NAN, 0, 1, PF_OPT | PF_LOX,
       "datasheet largest viscosity to start at (gear pumps: about 1000 cSt); time turning "
       "above it is reported"),
    PR(max_visc, "max_viscosity", "m2/s", "cSt", NAN, 0, 1, PF_OPT | PF_LOX,
       "datasheet largest viscosity in operation (gear pumps: a few hundred cSt); time "
       "turning above it beyond the start conditions is reported"),
    PR(start_speed, "start_max_speed", "rad/s", "rpm", 52.35987755982988, 0, 1e5, PF_ANGLE,
       "start conditions (datasheet): up to this speed and start_max_pressure, oil up to "
       "max_start_viscosity is allowed; beyond them, max_viscosity applies"),
    PR(start_dp, "start_max_pressure", "Pa", "MPa", 1e6, 0, 1e9, 0,
       "start conditions: the largest pressure difference across the pump"),
    PR(drain_limit, "drain_limit", "Pa", "MPa", 0.3e6, 0, 1e8, PF_LOX,
       "leakage-line pressure limit above ambient (gauge, as datasheets give it), continuous"),
    PR(drain_limit_short, "drain_limit_short", "Pa", "MPa", 1e6, 0, 1e8, PF_LOX,
       "leakage-line pressure limit above ambient (gauge), short-term"),
    PR(min_speed, "min_speed", "rad/s", "rpm", 0, 0, 1e4, PF_ANGLE, "datasheet minimum speed"),
    PR(max_speed, "max_speed", "rad/s", "rpm", 1e4, 0, 1e5, PF_LOX | PF_ANGLE,
       "datasheet maximum speed"),
    PR(speed_smoothing, "speed_smoothing", "rad/s", "rad/s", 1.0, 0, 100, PF_LOX | PF_ANGLE,
       "speed over which friction's sign(w) is smoothed (tanh)"),
};
#undef PR

static const ddh_equant quants[] = {
    {"leakage", EQ_LOSS, "volumetric loss: internal and external leakage",
     DDH_LG(DDH_LOSS_PUMP_VOL)},
    {"friction", EQ_LOSS, "hydro-mechanical torque loss", DDH_LG(DDH_LOSS_PUMP_HM)},
};
static const ddh_chan chans[] = {
    {"flow", "m3_s", "flow delivered into port b"},
    {"suction_flow", "m3_s", "flow drawn from port a"},
    {"drain_flow", "m3_s", "external leakage into the drain node"},
    {"torque", "Nm", "torque drawn from the shaft"},
    {"speed", "rad_s", "shaft speed"},
    {"dp", "Pa", "p_b - p_a"},
};

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  S *p = &c->u.pump;
  bool sheet_v = !isnan(p->eta_v), sheet_hm = !isnan(p->eta_hm);
  if ((sheet_v || sheet_hm) && (isnan(p->rated_speed) || isnan(p->rated_dp))) {
    return ddh_fail(err, DDH_ERR_KEY,
                    "%s:%d: %s: a datasheet efficiency needs rated_speed and rated_pressure",
                    c->file, c->line, c->name);
  }
  if (sheet_v && (!isnan(p->leak_internal) || !isnan(p->leak_external))) {
    return ddh_fail(err, DDH_ERR_KEY,
                    "%s:%d: %s: give either volumetric_efficiency or the leakage coefficients, "
                    "not both",
                    c->file, c->line, c->name);
  }
  if (sheet_hm && !isnan(p->pressure_loss)) {
    return ddh_fail(err, DDH_ERR_KEY,
                    "%s:%d: %s: give either hydromechanical_efficiency or pressure_torque_loss, "
                    "not both",
                    c->file, c->line, c->name);
  }
  if (sheet_v) {
    double k = (1.0 - p->eta_v) * p->displacement * p->rated_speed / p->rated_dp;
    p->leak_external = p->external_fraction * k;
    p->leak_internal = (1.0 - p->external_fraction) * k;
  }
  if (isnan(p->leak_internal)) {
    p->leak_internal = 0.0;
  }
  if (isnan(p->leak_external)) {
    p->leak_external = 0.0;
  }
  if (sheet_hm) {
    double t_ideal = p->displacement * p->rated_dp;
    double rest = p->friction_torque + p->viscous_friction * p->rated_speed;
    p->pressure_loss = (1.0 / p->eta_hm - 1.0) - rest / t_ideal;
    if (p->pressure_loss < 0) {
      return ddh_fail(err, DDH_ERR_RANGE,
                      "%s:%d: %s: hydromechanical_efficiency %.4g is higher than the friction "
                      "torques allow (needs <= %.4g)",
                      c->file, c->line, c->name, p->eta_hm, t_ideal / (t_ideal + rest));
    }
  }
  if (isnan(p->pressure_loss)) {
    p->pressure_loss = 0.0;
  }
  if (isnan(p->viscosity_ref)) {
    p->viscosity_ref = m->fluid.viscosity;
  }
  double scale = p->viscosity_ref / m->fluid.viscosity;
  p->ki = p->leak_internal * scale;
  p->ke = p->leak_external * scale;
  if (p->a == p->b) {
    return ddh_fail(err, DDH_ERR_NETLIST, "%s:%d: %s: ports a and b name the same node \"%s\"",
                    c->file, c->line, c->name, m->node[p->a].name);
  }
  if (p->drain_limit_short < p->drain_limit) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s:%d: %s: drain_limit_short (%.4g Pa) must be >= drain_limit (%.4g Pa)",
                    c->file, c->line, c->name, p->drain_limit_short, p->drain_limit);
  }
  return DDH_OK;
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)t;
  (void)x;
  (void)dx;
  const S *p = &c->u.pump;
  double om = w->p[p->shaft];
  double pa = w->p[p->a], pb = w->p[p->b], pd = w->p[p->drain];
  double dp = pb - pa;
  double qth = p->displacement * om;
  /* laminar leakage ~ 1/nu, viscous friction ~ nu, at the oil's viscosity between a and b
   * against the fluid's (1 in an isothermal model) */
  double vr = m->fluid.viscosity / (0.5 * (w->nu[p->a] + w->nu[p->b]));
  double qi = p->ki * vr * dp;
  double qea = p->ke * vr * (pa - pd), qeb = p->ke * vr * (pb - pd);
  ddh_flow(w, p->a, p->b, qth - qi);
  ddh_flow(w, p->a, p->drain, qea);
  ddh_flow(w, p->b, p->drain, qeb);
  /* drag leakage from the delivery side: w+ = max(w, 0), w- = max(-w, 0), smoothed;
   * g = (|w|_s)/w written so that it stays finite at w = 0 */
  double g = om / (sqrt(om * om + 1e-6) + 1e-3);
  double kd = p->drag_leakage * p->displacement;
  double fp = 0.5 * (1.0 + g), fm = 0.5 * (g - 1.0); /* w+/w and w-/w */
  double qdp = kd * om * fp, qdm = kd * om * fm;      /* both >= 0 */
  ddh_flow(w, p->b, p->drain, qdp);
  ddh_flow(w, p->a, p->drain, qdm);
  double tdrag = kd * (fp * (pd - pb) + fm * (pd - pa));
  double sgn = ddh_ssign(om, p->speed_smoothing);
  double tloss = (p->friction_torque + p->pressure_loss * p->displacement * ddh_sabs(dp, 1e3)) *
                     sgn +
                 p->viscous_friction / vr * om;
  double torque = p->displacement * dp + tdrag + tloss;
  w->tq[p->shaft] -= torque;
  w->qd[c->q] = qi * dp + qea * (pa - pd) + qeb * (pb - pd);
  w->qd[c->q + 1] = tloss * om;
  double *s = w->sc + c->s;
  s[0] = qth - qi - qeb - qdp;
  s[1] = qth - qi + qea + qdm;
  s[2] = qea + qeb + qdp + qdm;
  s[3] = torque;
  s[4] = om;
  s[5] = dp;
}

/* the datasheet limits, watched over the run: the higher port pressure against
 * max_pressure, the lower (the suction side, whichever way it turns) against the minimum
 * inlet pressure */
static const ddh_rating ratings[] = {
    {"max_pressure", 1, "Pa", "higher port pressure against the datasheet maximum"},
    {"min_inlet_pressure", 0, "Pa", "suction-side pressure against the datasheet minimum"},
    {"max_start_viscosity", 1, "m2/s", "the oil's viscosity while it turns, against the largest "
                                       "to start at"},
    {"max_viscosity", 1, "m2/s", "the oil's viscosity while it turns beyond the start "
                                 "conditions, against the largest in operation"},
};

static void rate(const ddh_model *m, const ddh_comp *c, const double *x, double *value,
                 double *limit) {
  const S *p = &c->u.pump;
  double pa = ddh_node_p(m, p->a, x), pb = ddh_node_p(m, p->b, x);
  value[0] = pa > pb ? pa : pb;
  limit[0] = p->max_pressure;
  value[1] = pa < pb ? pa : pb;
  limit[1] = p->min_inlet;
  /* viscosity counts while the shaft turns (above 10 rpm: not a shaft held still by a speed
   * loop, which trembles by a fraction of a rad/s): the start limit always, the
   * operating limit beyond the start conditions (faster, or against more pressure) */
  double om = fabs(ddh_node_p(m, p->shaft, x));
  bool turning = om > 1.0;
  bool rated = !isnan(p->max_visc_start) || !isnan(p->max_visc);
  double nu = rated && turning
                  ? 0.5 * (ddh_node_viscosity(m, p->a, x) + ddh_node_viscosity(m, p->b, x))
                  : 0.0;
  value[2] = nu;
  value[3] = om > p->start_speed || fabs(pb - pa) > p->start_dp ? nu : 0.0;
  limit[2] = p->max_visc_start;
  limit[3] = p->max_visc;
}

/* its inertia turns with its shaft */
static void attach(ddh_model *m, const ddh_comp *c) {
  m->node[c->u.pump.shaft].j_total += c->u.pump.inertia;
}

const ddh_ctype ddh_type_pump = {
    .name = "pump",
    .roles = DDH_ROLE_PUMP,
    .summary = "external gear pump/motor: displacement, laminar leakage, torque losses",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .nq = 2, .q = quants,
    .ny = 6, .y = chans,
    .nscratch = 6,
    .setup = setup, .eval = eval, .out = ddh_out_scratch,
    .nrat = 4, .rat = ratings, .rate = rate,
    .attach = attach,
};
